//! The emitted kernels of every language, compiled (or parsed and validated) and
//! run on the oracle vectors of `tests/data/`, with the Rust kernels' budgets:
//! f64 ≤ 4 ulps of the output scale vs the oracle (the direction forms, which
//! have no oracle: vs the f64 program interpreter), f32 ≤ 4 f32 ulps vs the same
//! language's f64 kernel at the f32-rounded input. Each language must also agree
//! with the interpreter of the program (`s2l2_codegen::interp`), an independent
//! check of its printer.
//!
//! C: `cc -std=c99 -Wall -Werror -O2 -lm`. CUDA: `nvcc` where present, and
//! always as C++ (`c++ -std=c++14 -Wall -Werror`, `__host__`/`__device__`
//! defined empty). Rust: `rustc -D warnings`. NumPy: `python3`. A missing `cc`,
//! `c++` or numpy fails the test under CI and skips it with a message elsewhere
//! (`ci::require`); glslang is optional. GLSL and WGSL: parsed and validated by
//! naga here, and run on a Vulkan device by `tests/gpu.rs`. CUDA on an NVIDIA
//! GPU: `scripts/cuda-check.sh` (the ignored `cuda_kernels_on_an_nvidia_gpu`);
//! its GPU driver also runs here as C++ with a CPU shim.

mod ci;

use s2l2_codegen::accuracy::{self, Case, BUDGET_F32, BUDGET_F64};
use s2l2_codegen::emit::{self, Lang};
use s2l2_codegen::kernel_docs::all_kernels;
use s2l2_codegen::kernels::{frame_input_names, KernelProgram};
use s2l2_codegen::{interp, Form, Kernel, Precision};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("s2l2-emit-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every kernel program with its cases.
struct Suite {
    kps: Vec<&'static KernelProgram>,
    cases: Vec<Vec<Case>>,
}

fn suite() -> &'static Suite {
    static S: OnceLock<Suite> = OnceLock::new();
    S.get_or_init(|| {
        let v = s2l2_codegen::verified().unwrap();
        let data = root().join("tests/data");
        let mut kps = Vec::new();
        let mut cases = Vec::new();
        for (k, forms) in all_kernels() {
            for f in forms {
                let kp = v.kernel(k, f).unwrap();
                // The entry's own 50-digit oracle (a missing file fails the test).
                cases.push(accuracy::oracle_cases(&data, k, f).unwrap());
                kps.push(kp);
            }
        }
        Suite { kps, cases }
    })
}

fn round32(x: &[f64]) -> Vec<f64> {
    x.iter().map(|&x| x as f32 as f64).collect()
}

/// One evaluation asked of a driver: kernel program `kp`, case, and which of
/// (f64 at the input, f64 at the f32-rounded input, f32 at the rounded input).
#[derive(Clone, Copy, PartialEq)]
enum Variant {
    F64,
    F64Rounded,
    F32,
}

const VARIANTS: [Variant; 3] = [Variant::F64, Variant::F64Rounded, Variant::F32];

/// Results of one language: `[kp][case][variant]`.
type Results = Vec<Vec<[Vec<f64>; 3]>>;

/// Driver input: one line per (kp, case, variant): `id n x1 … xn`, with
/// `id = 2·kp + (variant is f32)`.
fn driver_input(s: &Suite) -> String {
    let mut out = String::new();
    for (i, cases) in s.cases.iter().enumerate() {
        for c in cases {
            for v in VARIANTS {
                let x = if v == Variant::F64 {
                    c.input.clone()
                } else {
                    round32(&c.input)
                };
                let id = 2 * i + (v == Variant::F32) as usize;
                write!(out, "{id} {}", x.len()).unwrap();
                for x in x {
                    write!(out, " {x:e}").unwrap();
                }
                out.push('\n');
            }
        }
    }
    out
}

fn parse_value(t: &str, f32: bool) -> f64 {
    if t.to_ascii_lowercase().contains("nan") {
        return f64::NAN;
    }
    if f32 {
        t.parse::<f32>()
            .unwrap_or_else(|_| panic!("bad number {t}")) as f64
    } else {
        t.parse::<f64>()
            .unwrap_or_else(|_| panic!("bad number {t}"))
    }
}

/// Parses a driver's output (one line per line of [`driver_input`]).
fn parse_driver_output(s: &Suite, text: &str) -> Results {
    let mut lines = text.lines();
    s.cases
        .iter()
        .map(|cases| {
            cases
                .iter()
                .map(|_| {
                    VARIANTS.map(|v| {
                        let l = lines.next().expect("a line per evaluation");
                        l.split_whitespace()
                            .map(|t| parse_value(t, v == Variant::F32))
                            .collect()
                    })
                })
                .collect()
        })
        .collect()
}

fn ulps(a: &[f64], b: &[f64], eps: f64, scale: f64) -> f64 {
    accuracy::max_err(a, b, eps * scale)
}

/// The max absolute error of `got` against the oracle row `want` beyond the
/// off-unit allowance of a direction input (`accuracy::off_unit_allowance`;
/// NaN-proof: never NaN, infinite where exactly one side is not finite).
fn beyond_allowance(kp: &KernelProgram, input: &[f64], got: &[f64], want: &[f64]) -> f64 {
    let allow = if accuracy::is_direction(kp.form) {
        accuracy::off_unit_allowance(accuracy::unit_defect(input))
    } else {
        0.0
    };
    got.iter()
        .zip(want)
        .map(|(&g, &r)| (accuracy::err(g, r, 1.0) - allow).max(0.0))
        .fold(0.0, accuracy::worst)
}

/// Checks a language's results against the budgets and the interpreter.
/// `f32_budget` may be larger than the kernels' budget only where a language's
/// own `sin`/`cos` (NumPy's SIMD f32 ones) are not those of the interpreter.
/// `exact`: the language must agree with the interpreter bit for bit (same
/// operations, same libm).
fn assess(
    lang: &str,
    s: &Suite,
    r: &Results,
    exact: bool,
    f32_budget: &dyn Fn(&KernelProgram) -> f64,
) {
    let mut failures = Vec::new();
    println!("{lang}: function | f64 vs oracle (–: vs interpreter) | f32 | vs interpreter f64, f32 (ulps)");
    for (i, kp) in s.kps.iter().enumerate() {
        let scale = accuracy::scale(kp.kernel);
        let (e32, f64eps) = (f32::EPSILON as f64, f64::EPSILON);
        let (mut w64, mut w32, mut d64, mut d32) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let mut oracle = false;
        let mut nonfinite = 0;
        let mut mismatches = 0;
        for (c, out) in s.cases[i].iter().zip(&r[i]) {
            let [o64, o64r, o32] = out;
            let i64 = interp::eval_f64(&kp.program, &c.input);
            let x32 = round32(&c.input);
            let i64r = interp::eval_f64(&kp.program, &x32);
            let i32v = interp::eval_f32(&kp.program, &x32);
            let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
            let exempt = |x: &[f64], min: f64| {
                c.oracle
                    .as_ref()
                    .is_some_and(|o| accuracy::exemption(kp.kernel, kp.form, x, min, o).is_some())
            };
            match &c.oracle {
                // The kernels' known limits (`accuracy::exemption`) are not measured.
                Some(_) if exempt(&c.input, f64::MIN_POSITIVE) => {}
                Some(o) => {
                    oracle = true;
                    // Directions off unit length: beyond `accuracy::off_unit_allowance`.
                    let e = beyond_allowance(kp, &c.input, o64, o);
                    w64 = accuracy::worst(w64, e / (f64eps * scale));
                }
                None if finite(&i64) => w64 = accuracy::worst(w64, ulps(o64, &i64, f64eps, scale)),
                None => {}
            }
            if finite(&i64) {
                d64 = accuracy::worst(d64, ulps(o64, &i64, f64eps, scale));
            }
            if exact {
                let same = |a: &[f64], b: &[f64]| {
                    a.iter()
                        .zip(b)
                        .all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()))
                };
                if !same(o64, &i64) || !same(o32, &i32v) {
                    mismatches += 1;
                }
            }
            if exempt(&x32, f32::MIN_POSITIVE as f64) {
                continue;
            }
            if finite(&i64r) && finite(o64r) {
                if !finite(o32) && finite(&i32v) == finite(o32) {
                    // Out of the f32 range (the interpreter agrees): see
                    // `accuracy::f32_underflow_allowed`.
                    nonfinite += 1;
                    continue;
                }
                w32 = accuracy::worst(w32, ulps(o32, o64r, e32, scale));
                d32 = accuracy::worst(d32, ulps(o32, &i32v, e32, scale));
            }
            // Rows whose inputs are f32 values: f32 also against the oracle directly.
            if let (Some(o), true) = (&c.oracle, x32 == c.input) {
                let e = beyond_allowance(kp, &c.input, o32, o);
                w32 = accuracy::worst(w32, e / (e32 * scale));
            }
        }
        println!(
            "  {:28} {:>8.2}{} {:>8.2} {:>8.2} {:>8.2}{}",
            kp.fn_name(),
            w64,
            if oracle { " " } else { "–" },
            w32,
            d64,
            d32,
            if nonfinite > 0 {
                format!("  ({nonfinite} f32 non-finite)")
            } else {
                String::new()
            }
        );
        if mismatches > 0 {
            failures.push(format!(
                "{}: {mismatches} cases differ from the interpreter",
                kp.fn_name()
            ));
        }
        if nonfinite > 0 && !accuracy::f32_underflow_allowed(kp.form) {
            failures.push(format!(
                "{}: {nonfinite} non-finite f32 results",
                kp.fn_name()
            ));
        }
        if w64 > BUDGET_F64 {
            failures.push(format!("{}: f64 {w64:.2} ulps", kp.fn_name()));
        }
        if w32 > f32_budget(kp) {
            failures.push(format!("{}: f32 {w32:.2} ulps", kp.fn_name()));
        }
    }
    assert!(
        failures.is_empty(),
        "{lang} over budget:\n{}",
        failures.join("\n")
    );
}

fn kernel_budget(_: &KernelProgram) -> f64 {
    BUDGET_F32
}

/// Whether a program is available, by running `prog --version`.
fn have(prog: &str) -> bool {
    Command::new(prog)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

fn run(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{cmd:?} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
            .chars()
            .take(20_000)
            .collect::<String>()
    );
    String::from_utf8(out.stdout).unwrap()
}

fn write(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

fn all(lang: Lang, p: Precision) -> String {
    emit::emit(lang, &all_kernels(), p).unwrap_or_else(|e| panic!("{e}"))
}

/// Writes every kernel in `lang` as `dir/s2l2_kernels_f64.EXT` and `…_f32.EXT` (`h` for C,
/// `cuh` for CUDA) and returns the two file names, f64 first.
fn write_headers(dir: &Path, lang: Lang) -> [String; 2] {
    let ext = if lang == Lang::Cuda { "cuh" } else { "h" };
    [Precision::F64, Precision::F32].map(|p| {
        let name = format!("s2l2_kernels_{}.{ext}", p.name());
        write(&dir.join(&name), &all(lang, p));
        name
    })
}

/// The C (or C++) statement of one `case` of the driver.
fn c_case(kp: &KernelProgram, lang: Lang, p: Precision) -> String {
    let t = if p == Precision::F64 {
        "double"
    } else {
        "float"
    };
    let nf = frame_input_names(kp.form).len();
    let x = |i: usize| format!("({t})x[{i}]");
    let xs = |r: std::ops::Range<usize>| r.map(x).collect::<Vec<_>>().join(", ");
    let mut decl = String::new();
    let mut args = Vec::new();
    match kp.form {
        Form::ThetaPhi | Form::Euler => args.extend((0..nf).map(x)),
        Form::Quaternion => {
            decl += &format!("const {t} q[4] = {{{}}}; ", xs(0..4));
            args.push("q".to_string());
        }
        Form::Upper
        | Form::GeodesicLower
        | Form::DuffLower
        | Form::ThetaPhiField
        | Form::PhiThetaField => {
            decl += &format!("const {t} w[3] = {{{}}}; ", xs(0..3));
            args.push("w".to_string());
        }
        Form::Perspective => {
            decl += &format!("const {t} w[3] = {{{}}}; ", xs(0..3));
            decl += &format!("const {t} u[3] = {{{}}}; ", xs(3..6));
            args.push("w".to_string());
            args.push("u".to_string());
        }
        Form::Matrix => {
            let cols: Vec<String> = (0..3)
                .map(|c| format!("{{{}, {}, {}}}", x(c), x(3 + c), x(6 + c)))
                .collect();
            decl += &format!("const {t} cols[3][3] = {{{}}}; ", cols.join(", "));
            args.push("cols".to_string());
        }
    }
    match kp.kernel {
        Kernel::Encode => {
            decl += &format!("const {t} s[4] = {{{}}}; ", xs(nf..nf + 4));
            args.push("s".into());
        }
        Kernel::Decode => {
            decl += &format!("const {t} r[12] = {{{}}}; ", xs(nf..nf + 12));
            args.push("r".into());
        }
        _ => {}
    }
    let shape = match kp.kernel {
        Kernel::Sh2 => "[5][2]",
        Kernel::WignerD2 => "[5][5][2]",
        Kernel::Encode => "[12]",
        Kernel::Decode => "[4]",
        Kernel::Frame => "[3][3]",
    };
    args.push("o".into());
    format!(
        "{{ {decl}{t} o{shape}; {}({}); put_{}((const {t} *)o, {}); }}",
        lang.fn_name(kp, p),
        args.join(", "),
        p.name(),
        kp.kernel.output().len()
    )
}

/// A C driver (also valid C++) for both precisions of every kernel.
fn c_driver(s: &Suite, lang: Lang, headers: [&str; 2]) -> String {
    let mut cases = String::new();
    for (i, kp) in s.kps.iter().enumerate() {
        for (j, p) in [Precision::F64, Precision::F32].into_iter().enumerate() {
            writeln!(
                cases,
                "        case {}: {} break;",
                2 * i + j,
                c_case(kp, lang, p)
            )
            .unwrap();
        }
    }
    format!(
        r#"#include <stdio.h>
#include "{}"
#include "{}"

static void put_f64(const double *o, int n) {{
    for (int i = 0; i < n; i++) printf("%s%.17g", i ? " " : "", o[i]);
    printf("\n");
}}

static void put_f32(const float *o, int n) {{
    for (int i = 0; i < n; i++) printf("%s%.9g", i ? " " : "", (double)o[i]);
    printf("\n");
}}

int main(int argc, char **argv) {{
    if (argc != 2) return 2;
    FILE *f = fopen(argv[1], "r");
    if (!f) return 2;
    int id, n;
    double x[32];
    while (fscanf(f, "%d %d", &id, &n) == 2) {{
        if (n > 32) return 2;
        for (int i = 0; i < n; i++)
            if (fscanf(f, "%lf", &x[i]) != 1) return 2;
        switch (id) {{
{cases}        default: return 3;
        }}
    }}
    fclose(f);
    return 0;
}}
"#,
        headers[0], headers[1]
    )
}

#[test]
fn c_kernels_match_the_oracle() {
    if !ci::require(
        have("cc"),
        "a C compiler (`cc`)",
        "the C kernels are not compiled",
    ) {
        return;
    }
    let s = suite();
    let dir = tmp("c");
    let [h64, h32] = write_headers(&dir, Lang::C);
    write(
        &dir.join("driver.c"),
        &c_driver(s, Lang::C, [h64.as_str(), h32.as_str()]),
    );
    write(&dir.join("input.txt"), &driver_input(s));
    run(Command::new("cc")
        .args(["-std=c99", "-Wall", "-Werror", "-O2", "-o"])
        .arg(dir.join("driver"))
        .arg(dir.join("driver.c"))
        .arg("-lm"));
    let out = run(Command::new(dir.join("driver")).arg(dir.join("input.txt")));
    let r = parse_driver_output(s, &out);
    assess("C", s, &r, true, &kernel_budget);
    // The f32 and f64 headers together, and a header alone with -Wpedantic.
    for h in [&h64, &h32] {
        write(
            &dir.join("one.c"),
            &format!("#include \"{h}\"\n#include \"{h}\"\nint main(void) {{ return 0; }}\n"),
        );
        run(Command::new("cc")
            .args([
                "-std=c99",
                "-Wall",
                "-Wextra",
                "-Wpedantic",
                "-Werror",
                "-fsyntax-only",
            ])
            .arg(dir.join("one.c")));
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn cuda_kernels_compile_and_match_the_oracle_as_cpp() {
    let s = suite();
    let dir = tmp("cuda");
    let [h64, h32] = write_headers(&dir, Lang::Cuda);
    let driver = c_driver(s, Lang::Cuda, [h64.as_str(), h32.as_str()]);
    if have("nvcc") {
        write(&dir.join("driver.cu"), &driver);
        run(Command::new("nvcc")
            .args(["-O2", "-Werror", "all-warnings", "-o"])
            .arg(dir.join("driver_nvcc"))
            .arg(dir.join("driver.cu")));
        println!("CUDA: compiled with nvcc");
    } else {
        println!(
            "CUDA: no nvcc here; compiled and run as C++ with __host__/__device__ defined empty"
        );
    }
    if !ci::require(
        have("c++"),
        "a C++ compiler (`c++`)",
        "the CUDA kernels are not compiled as C++",
    ) {
        return;
    }
    write(
        &dir.join("driver.cpp"),
        &format!("#define __host__\n#define __device__\n{driver}"),
    );
    for h in [&h64, &h32] {
        run(Command::new("c++")
            .args(["-std=c++14", "-Wall", "-Werror", "-fsyntax-only"])
            .args(["-D__host__=", "-D__device__=", "-x", "c++"])
            .arg(dir.join(h)));
    }
    run(Command::new("c++")
        .args(["-std=c++14", "-Wall", "-Werror", "-O2", "-o"])
        .arg(dir.join("driver"))
        .arg(dir.join("driver.cpp")));
    write(&dir.join("input.txt"), &driver_input(s));
    let out = run(Command::new(dir.join("driver")).arg(dir.join("input.txt")));
    assess(
        "CUDA (as C++)",
        s,
        &parse_driver_output(s, &out),
        true,
        &kernel_budget,
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Rows per block of the CUDA driver's kernels.
const CUDA_THREADS: usize = 128;

/// A CUDA-free stand-in for the CUDA runtime calls of [`cuda_gpu_driver`]:
/// with `-DS2L2_CUDA_SHIM` the driver is plain C++, and each launch runs its
/// grid serially on the CPU (`scripts/cuda-check.sh shim`).
const CUDA_SHIM: &str = r#"// CUDA-free stand-in for the CUDA runtime calls of driver.cu (written by
// codegen/tests/emit.rs): with -DS2L2_CUDA_SHIM, driver.cu is plain C++ and each
// launch runs its grid serially on the CPU. Checks the host code without a GPU.
#include <stdlib.h>
#include <string.h>
#define __global__
#define __host__
#define __device__
struct s2l2_dim3 { unsigned x; };
static s2l2_dim3 threadIdx, blockIdx, blockDim;
typedef int cudaError_t;
enum { cudaSuccess = 0, cudaErrorMemoryAllocation = 2 };
enum cudaMemcpyKind { cudaMemcpyHostToDevice, cudaMemcpyDeviceToHost };
static cudaError_t cudaMalloc(void **p, size_t n) { *p = malloc(n); return *p ? cudaSuccess : cudaErrorMemoryAllocation; }
static cudaError_t cudaMemcpy(void *d, const void *s, size_t n, cudaMemcpyKind) { memcpy(d, s, n); return cudaSuccess; }
static cudaError_t cudaFree(void *p) { free(p); return cudaSuccess; }
static cudaError_t cudaDeviceSynchronize() { return cudaSuccess; }
static cudaError_t cudaGetLastError() { return cudaSuccess; }
static const char *cudaGetErrorString(cudaError_t) { return "shim: allocation failed"; }
#define S2L2_LAUNCH(k, blocks, threads, ...) \
    do { \
        blockDim.x = (threads); \
        for (blockIdx.x = 0; blockIdx.x < (unsigned)(blocks); blockIdx.x++) \
            for (threadIdx.x = 0; threadIdx.x < (unsigned)(threads); threadIdx.x++) \
                k(__VA_ARGS__); \
    } while (0)
"#;

/// A CUDA driver that runs every kernel, f64 and f32, on the GPU: it reads
/// [`driver_input`]'s lines, launches one `__global__` function per line id
/// (one thread per row) and prints one output line per input line, as
/// [`c_driver`] does on the host, so that [`parse_driver_output`] and
/// [`assess`] read it.
fn cuda_gpu_driver(s: &Suite) -> String {
    let mut kernels = String::new();
    let mut cases = String::new();
    let mut n_out = Vec::new();
    for (i, kp) in s.kps.iter().enumerate() {
        for (j, p) in [Precision::F64, Precision::F32].into_iter().enumerate() {
            let id = 2 * i + j;
            // The host driver's statement, writing to this row's outputs `y`.
            let call = c_case(kp, Lang::Cuda, p)
                .replace("put_f64(", "put_f64(y, ")
                .replace("put_f32(", "put_f32(y, ");
            writeln!(
                kernels,
                "__global__ void run_{id}(const double *xs, double *ys, int n) {{\n\
                 \x20   int row = (int)(blockIdx.x * blockDim.x + threadIdx.x);\n\
                 \x20   if (row >= n) return;\n\
                 \x20   const double *x = xs + (size_t)row * MAX_IN;\n\
                 \x20   double *y = ys + (size_t)row * MAX_OUT;\n\
                 \x20   {call}\n}}\n"
            )
            .unwrap();
            writeln!(
                cases,
                "        case {id}: S2L2_LAUNCH(run_{id}, blocks, {CUDA_THREADS}, dx, dy, n); break;"
            )
            .unwrap();
            n_out.push(kp.kernel.output().len().to_string());
        }
    }
    let n_ids = n_out.len();
    let n_out = n_out.join(", ");
    format!(
        r#"// Generated by codegen/tests/emit.rs (scripts/cuda-check.sh): every emitted
// CUDA kernel, f64 (id even) and f32 (id odd), run on the GPU, one thread per row.
// Input lines `id n x1 ... xn`; one output line per input line, in input order.
#include <stdio.h>
#include <stdlib.h>
#ifdef S2L2_CUDA_SHIM
#include "cuda_shim.h"
#else
#include <cuda_runtime.h>
#define S2L2_LAUNCH(k, blocks, threads, ...) k<<<(blocks), (threads)>>>(__VA_ARGS__)
#endif
#include "s2l2_kernels_f64.cuh"
#include "s2l2_kernels_f32.cuh"

#define MAX_IN 32
#define MAX_OUT 50
#define N_IDS {n_ids}

static const int n_out[N_IDS] = {{{n_out}}};

#define CHECK(call) \
    do {{ \
        cudaError_t e_ = (call); \
        if (e_ != cudaSuccess) {{ \
            fprintf(stderr, "%s:%d: %s: %s\n", __FILE__, __LINE__, #call, cudaGetErrorString(e_)); \
            exit(4); \
        }} \
    }} while (0)

static __device__ void put_f64(double *y, const double *o, int n) {{
    for (int i = 0; i < n; i++) y[i] = o[i];
}}

static __device__ void put_f32(double *y, const float *o, int n) {{
    for (int i = 0; i < n; i++) y[i] = (double)o[i];
}}

{kernels}
static void launch(int id, int n, const double *dx, double *dy) {{
    int blocks = (n + {CUDA_THREADS} - 1) / {CUDA_THREADS};
    switch (id) {{
{cases}        default: exit(3);
    }}
}}

int main(int argc, char **argv) {{
    if (argc != 2) return 2;
    FILE *f = fopen(argv[1], "r");
    if (!f) return 2;
    size_t rows = 0, cap = 1024;
    int *ids = (int *)malloc(cap * sizeof(int));
    double *xs = (double *)calloc(cap * MAX_IN, sizeof(double));
    int id, n;
    while (fscanf(f, "%d %d", &id, &n) == 2) {{
        if (n > MAX_IN || id < 0 || id >= N_IDS) return 2;
        if (rows == cap) {{
            cap *= 2;
            ids = (int *)realloc(ids, cap * sizeof(int));
            xs = (double *)realloc(xs, cap * MAX_IN * sizeof(double));
        }}
        ids[rows] = id;
        for (int i = 0; i < n; i++)
            if (fscanf(f, "%lf", &xs[rows * MAX_IN + i]) != 1) return 2;
        rows++;
    }}
    fclose(f);
    double *ys = (double *)calloc(rows * MAX_OUT + 1, sizeof(double));
    double *hx = (double *)calloc(rows * MAX_IN + 1, sizeof(double));
    double *hy = (double *)calloc(rows * MAX_OUT + 1, sizeof(double));
    size_t *where = (size_t *)malloc((rows + 1) * sizeof(size_t));
    for (int k = 0; k < N_IDS; k++) {{
        int m = 0;
        for (size_t r = 0; r < rows; r++)
            if (ids[r] == k) {{
                for (int i = 0; i < MAX_IN; i++) hx[(size_t)m * MAX_IN + i] = xs[r * MAX_IN + i];
                where[m++] = r;
            }}
        if (m == 0) continue;
        double *dx, *dy;
        CHECK(cudaMalloc((void **)&dx, (size_t)m * MAX_IN * sizeof(double)));
        CHECK(cudaMalloc((void **)&dy, (size_t)m * MAX_OUT * sizeof(double)));
        CHECK(cudaMemcpy(dx, hx, (size_t)m * MAX_IN * sizeof(double), cudaMemcpyHostToDevice));
        launch(k, m, dx, dy);
        CHECK(cudaGetLastError());
        CHECK(cudaDeviceSynchronize());
        CHECK(cudaMemcpy(hy, dy, (size_t)m * MAX_OUT * sizeof(double), cudaMemcpyDeviceToHost));
        CHECK(cudaFree(dx));
        CHECK(cudaFree(dy));
        for (int j = 0; j < m; j++)
            for (int i = 0; i < MAX_OUT; i++) ys[where[j] * MAX_OUT + i] = hy[(size_t)j * MAX_OUT + i];
    }}
    for (size_t r = 0; r < rows; r++) {{
        const double *y = ys + r * MAX_OUT;
        for (int i = 0; i < n_out[ids[r]]; i++) {{
            if (ids[r] % 2) printf("%s%.9g", i ? " " : "", (double)(float)y[i]);
            else printf("%s%.17g", i ? " " : "", y[i]);
        }}
        printf("\n");
    }}
    return 0;
}}
"#
    )
}

/// The GPU driver of `scripts/cuda-check.sh` compiled as C++ with the CUDA shim
/// (each launch run serially on the CPU): bit for bit the interpreter, so that
/// its launches, row indexing and output order are those of the host driver.
#[test]
fn cuda_gpu_driver_runs_as_cpp_with_the_shim() {
    if !ci::require(
        have("c++"),
        "a C++ compiler (`c++`)",
        "the CUDA GPU driver is not checked",
    ) {
        return;
    }
    let s = suite();
    let dir = tmp("cuda-shim");
    write_headers(&dir, Lang::Cuda);
    write(&dir.join("driver.cu"), &cuda_gpu_driver(s));
    write(&dir.join("cuda_shim.h"), CUDA_SHIM);
    write(&dir.join("input.txt"), &driver_input(s));
    // The flags of `scripts/cuda-check.sh shim`.
    run(Command::new("c++")
        .args(["-std=c++14", "-Wall", "-Werror", "-O1", "-DS2L2_CUDA_SHIM"])
        .args(["-x", "c++", "-o"])
        .arg(dir.join("driver_shim"))
        .arg(dir.join("driver.cu")));
    let out = run(Command::new(dir.join("driver_shim")).arg(dir.join("input.txt")));
    assess(
        "CUDA GPU driver (as C++, CPU shim)",
        s,
        &parse_driver_output(s, &out),
        true,
        &kernel_budget,
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `scripts/cuda-check.sh` (ignored here: it needs `S2L2_CUDA_DIR` and
/// `S2L2_CUDA_STEP`): `prepare` writes the CUDA headers (f64, f32), the GPU
/// driver, the CUDA shim and the driver input to the directory; `assess` reads
/// the driver's `output.txt` there (written on the GPU by the script) and
/// checks it with [`assess`] (f64 vs the oracle, f32 vs the driver's f64 at the
/// f32-rounded input, both ≤ 4 ulps; not bit for bit the interpreter: nvcc
/// contracts `a * b + c` into FMA by default).
#[test]
#[ignore = "run by scripts/cuda-check.sh"]
fn cuda_kernels_on_an_nvidia_gpu() {
    let (Some(dir), Ok(step)) = (
        std::env::var_os("S2L2_CUDA_DIR"),
        std::env::var("S2L2_CUDA_STEP"),
    ) else {
        println!(
            "not run: S2L2_CUDA_DIR and S2L2_CUDA_STEP unset (scripts/cuda-check.sh sets them)"
        );
        return;
    };
    let dir = PathBuf::from(dir);
    let s = suite();
    match step.as_str() {
        "prepare" => {
            std::fs::create_dir_all(&dir).unwrap();
            write_headers(&dir, Lang::Cuda);
            write(&dir.join("driver.cu"), &cuda_gpu_driver(s));
            write(&dir.join("cuda_shim.h"), CUDA_SHIM);
            write(&dir.join("input.txt"), &driver_input(s));
            println!("prepared {}", dir.display());
        }
        "assess" => {
            let out = std::fs::read_to_string(dir.join("output.txt"))
                .unwrap_or_else(|e| panic!("{}/output.txt: {e}", dir.display()));
            let lang = std::env::var("S2L2_CUDA_LABEL").unwrap_or_else(|_| "CUDA".into());
            assess(
                &lang,
                s,
                &parse_driver_output(s, &out),
                false,
                &kernel_budget,
            );
        }
        _ => panic!("S2L2_CUDA_STEP is {step}: prepare or assess"),
    }
}

/// The Rust arguments of a kernel call on `x: &[f64]` (cast to `t`).
fn rust_args(kp: &KernelProgram, t: &str) -> String {
    let nf = frame_input_names(kp.form).len();
    let x = |i: usize| format!("x[{i}] as {t}");
    let arr = |r: std::ops::Range<usize>| format!("[{}]", r.map(x).collect::<Vec<_>>().join(", "));
    let mut args = match kp.form {
        Form::ThetaPhi | Form::Euler => (0..nf).map(x).collect::<Vec<_>>(),
        Form::Quaternion => vec![arr(0..4)],
        Form::Upper | Form::GeodesicLower | Form::DuffLower => vec![arr(0..3)],
        Form::ThetaPhiField | Form::PhiThetaField => vec![arr(0..3)],
        Form::Perspective => vec![arr(0..3), arr(3..6)],
        Form::Matrix => vec![format!(
            "[{}]",
            (0..3)
                .map(|c| format!("[{}, {}, {}]", x(c), x(3 + c), x(6 + c)))
                .collect::<Vec<_>>()
                .join(", ")
        )],
    };
    match kp.kernel {
        Kernel::Encode => args.push(arr(nf..nf + 4)),
        Kernel::Decode => args.push(arr(nf..nf + 12)),
        _ => {}
    }
    args.join(", ")
}

#[test]
fn rust_kernels_compile_and_match_the_oracle() {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let s = suite();
    let dir = tmp("rust");
    write(&dir.join("k64.rs"), &all(Lang::Rust, Precision::F64));
    write(&dir.join("k32.rs"), &all(Lang::Rust, Precision::F32));
    let mut arms = String::new();
    for (i, kp) in s.kps.iter().enumerate() {
        for (j, (m, t)) in [("k64", "f64"), ("k32", "f32")].into_iter().enumerate() {
            writeln!(
                arms,
                "            {} => flat(&{m}::{}({})),",
                2 * i + j,
                kp.fn_name(),
                rust_args(kp, t)
            )
            .unwrap();
        }
    }
    let main = format!(
        r#"mod k64 {{
    include!("k64.rs");
}}
mod k32 {{
    include!("k32.rs");
}}

fn flat<T: std::fmt::Debug>(o: &T) -> String {{
    format!("{{o:?}}").replace(['[', ']', ','], " ").split_whitespace().collect::<Vec<_>>().join(" ")
}}

fn main() {{
    let path = std::env::args().nth(1).unwrap();
    let text = std::fs::read_to_string(path).unwrap();
    let mut out = String::new();
    for line in text.lines() {{
        let mut it = line.split_whitespace();
        let id: usize = it.next().unwrap().parse().unwrap();
        let _n: usize = it.next().unwrap().parse().unwrap();
        let x: Vec<f64> = it.map(|v| v.parse().unwrap()).collect();
        let s = match id {{
{arms}            _ => panic!("unknown id"),
        }};
        out.push_str(&s);
        out.push('\n');
    }}
    print!("{{out}}");
}}
"#
    );
    write(&dir.join("main.rs"), &main);
    run(Command::new(&rustc)
        .args([
            "--edition",
            "2021",
            "-D",
            "warnings",
            "-C",
            "opt-level=1",
            "-o",
        ])
        .arg(dir.join("driver"))
        .arg(dir.join("main.rs")));
    write(&dir.join("input.txt"), &driver_input(s));
    let out = run(Command::new(dir.join("driver")).arg(dir.join("input.txt")));
    assess(
        "Rust",
        s,
        &parse_driver_output(s, &out),
        true,
        &kernel_budget,
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// The NumPy arguments of a kernel call on the rows of `X` (shape `(n, inputs)`).
fn numpy_args(kp: &KernelProgram) -> String {
    let nf = frame_input_names(kp.form).len();
    let mut args: Vec<String> = match kp.form {
        Form::ThetaPhi | Form::Euler => (0..nf).map(|i| format!("X[:, {i}]")).collect(),
        Form::Quaternion => vec!["X[:, 0:4]".into()],
        Form::Upper | Form::GeodesicLower | Form::DuffLower => vec!["X[:, 0:3]".into()],
        Form::ThetaPhiField | Form::PhiThetaField => vec!["X[:, 0:3]".into()],
        Form::Perspective => vec!["X[:, 0:3]".into(), "X[:, 3:6]".into()],
        // cols[n, c, r] = X[n, 3 r + c].
        Form::Matrix => vec!["X[:, 0:9].reshape(-1, 3, 3).transpose(0, 2, 1)".into()],
    };
    if matches!(kp.kernel, Kernel::Encode | Kernel::Decode) {
        args.push(format!("X[:, {nf}:]"));
    }
    args.join(", ")
}

fn have_numpy() -> bool {
    Command::new("python3")
        .args(["-c", "import numpy"])
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn numpy_kernels_match_the_oracle() {
    if !ci::require(
        have_numpy(),
        "python3 with numpy",
        "the NumPy kernels are not run (python3 -m pip install numpy)",
    ) {
        return;
    }
    let s = suite();
    let dir = tmp("numpy");
    write(&dir.join("k64.py"), &all(Lang::Numpy, Precision::F64));
    write(&dir.join("k32.py"), &all(Lang::Numpy, Precision::F32));
    let mut calls = String::new();
    for (i, kp) in s.kps.iter().enumerate() {
        let mut rows = String::new();
        let mut rows32 = String::new();
        for c in &s.cases[i] {
            let line = |x: &[f64]| {
                x.iter()
                    .map(|v| format!("{v:e}"))
                    .collect::<Vec<_>>()
                    .join(" ")
                    + "\n"
            };
            rows.push_str(&line(&c.input));
            rows32.push_str(&line(&round32(&c.input)));
        }
        write(&dir.join(format!("in{i}.txt")), &rows);
        write(&dir.join(format!("in{i}_32.txt")), &rows32);
        writeln!(
            calls,
            "run({i}, lambda m, X: m.{}({}))",
            kp.fn_name(),
            numpy_args(kp)
        )
        .unwrap();
    }
    let script = format!(
        r#"import sys, importlib.util
import numpy as np

def load(name):
    spec = importlib.util.spec_from_file_location(name, sys.argv[1] + "/" + name + ".py")
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m

k64, k32 = load("k64"), load("k32")
np.seterr(all="ignore")

def run(i, f):
    X = np.loadtxt(sys.argv[1] + "/in%d.txt" % i, ndmin=2)
    X32 = np.loadtxt(sys.argv[1] + "/in%d_32.txt" % i, ndmin=2)
    for m, x, dt, fmt in ((k64, X, np.float64, "%.17g"), (k64, X32, np.float64, "%.17g"), (k32, X32, np.float32, "%.9g")):
        y = f(m, x)
        assert y.dtype == dt, (i, y.dtype)
        np.savetxt(sys.argv[1] + "/out%d_%s_%d.txt" % (i, dt.__name__, x is X32), y.reshape(len(x), -1), fmt=fmt)

{calls}
# Shapes: no batch, and broadcast batches.
assert k64.sh2_quaternion([1.0, 0.0, 0.0, 0.0]).shape == (5, 2)
assert k32.wigner_d2_matrix(np.eye(3)).shape == (5, 5, 2)
assert k64.sh2_theta_phi(np.zeros((3, 1)), np.zeros(4)).shape == (3, 4, 5, 2)
assert k64.encode_quaternion(np.ones((2, 3, 4)), [1.0, 0.0, 0.0, 0.0]).shape == (2, 3, 12)
assert k64.decode_upper(np.array([0.0, 0.0, 1.0]), np.zeros((7, 12))).shape == (7, 4)
print("ok")
"#
    );
    write(&dir.join("run.py"), &script);
    let out = run(Command::new("python3").arg(dir.join("run.py")).arg(&dir));
    assert!(out.contains("ok"));
    let read = |i: usize, t: &str, rounded: bool, f32: bool| -> Vec<Vec<f64>> {
        let text =
            std::fs::read_to_string(dir.join(format!("out{i}_{t}_{}.txt", rounded as u8))).unwrap();
        text.lines()
            .map(|l| l.split_whitespace().map(|v| parse_value(v, f32)).collect())
            .collect()
    };
    let r: Results = (0..s.kps.len())
        .map(|i| {
            let (a, b, c) = (
                read(i, "float64", false, false),
                read(i, "float64", true, false),
                read(i, "float32", true, true),
            );
            a.into_iter()
                .zip(b)
                .zip(c)
                .map(|((a, b), c)| [a, b, c])
                .collect()
        })
        .collect();
    // NumPy's f32 sin/cos are its own SIMD implementations (up to a few ulps),
    // not the platform's sinf/cosf: the angle forms get a wider f32 budget.
    let budget = |kp: &KernelProgram| {
        if matches!(kp.form, Form::ThetaPhi | Form::Euler) {
            4.0 * BUDGET_F32
        } else {
            BUDGET_F32
        }
    };
    assess("NumPy", s, &r, false, &budget);
    std::fs::remove_dir_all(&dir).ok();
}

fn naga_validate(module: &naga::Module) -> Result<(), String> {
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(module)
    .map(|_| ())
    .map_err(|e| format!("{e:?}"))
}

#[test]
fn wgsl_kernels_parse_and_validate() {
    let src = all(Lang::Wgsl, Precision::F32);
    let module =
        naga::front::wgsl::parse_str(&src).unwrap_or_else(|e| panic!("{}", e.emit_to_string(&src)));
    assert_eq!(module.functions.len(), suite().kps.len());
    naga_validate(&module).unwrap();
    // The checked-in sample is the same text.
    let sample =
        std::fs::read_to_string(root().join("docs/kernels/s2l2_kernels.wgsl")).unwrap_or_default();
    assert!(
        sample == src,
        "docs/kernels/s2l2_kernels.wgsl is stale: cargo run -p s2l2-codegen -- --write"
    );
}

#[test]
fn glsl_kernels_parse_and_validate() {
    let src = all(Lang::Glsl, Precision::F32);
    let shader = format!("#version 450\n{src}\nlayout(local_size_x = 1) in;\nvoid main() {{}}\n");
    let module = naga::front::glsl::Frontend::default()
        .parse(
            &naga::front::glsl::Options::from(naga::ShaderStage::Compute),
            &shader,
        )
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&shader)));
    assert!(module.functions.len() >= suite().kps.len());
    naga_validate(&module).unwrap();
}

#[test]
fn f64_is_refused_for_shading_languages() {
    for lang in [Lang::Glsl, Lang::Wgsl] {
        let e = emit::emit(
            lang,
            &[(Kernel::Sh2, vec![Form::Quaternion])],
            Precision::F64,
        )
        .unwrap_err();
        assert!(e.contains("f32 only"), "{e}");
    }
    let e = emit::emit(
        Lang::C,
        &[(Kernel::WignerD2, vec![Form::ThetaPhi])],
        Precision::F64,
    )
    .unwrap_err();
    assert!(e.contains("no form"), "{e}");
}

#[test]
fn emission_is_exactly_what_was_asked() {
    let c = emit::emit(
        Lang::C,
        &[(Kernel::Sh2, vec![Form::Quaternion])],
        Precision::F32,
    )
    .unwrap();
    assert!(c.contains("s2l2_sh2_quaternion_f32(const float q[4], float y[5][2])"));
    assert!(!c.contains("wigner") && !c.contains("#include <math.h>"));
    assert!(c.contains("kernel.sh2_quaternion"));
    assert!(c.contains(env!("CARGO_PKG_VERSION")));
    let c = emit::emit(
        Lang::C,
        &[(Kernel::Encode, vec![Form::Euler])],
        Precision::F64,
    )
    .unwrap();
    assert!(c.contains("#include <math.h>") && c.contains("sin(") && !c.contains("sinf("));
    let py = emit::emit(
        Lang::Numpy,
        &[(Kernel::Decode, vec![Form::Matrix])],
        Precision::F64,
    )
    .unwrap();
    assert!(py.contains("def decode_matrix(cols, r):"));
}

#[test]
fn every_kernel_is_within_budget_in_the_interpreter() {
    let v = s2l2_codegen::verified().unwrap();
    let m = accuracy::measure(v, &root().join("tests/data")).unwrap();
    assert_eq!(m.len(), v.kernels.len());
    for x in &m {
        println!(
            "{:28} f64 {:>6} f32 {:.2}",
            x.name,
            x.f64_ulps.map_or("-".into(), |e| format!("{e:.2}")),
            x.f32_ulps
        );
        assert!(x.rows > 0, "{}: no cases", x.name);
    }
    let over = accuracy::over_budget(&m);
    assert!(over.is_empty(), "{}", over.join("\n"));
}

/// `1.5f` → `1.5`: drops an `f` suffix that follows a digit.
fn drop_f_suffix(s: &str) -> String {
    let c: Vec<char> = s.chars().collect();
    let mut out = String::new();
    for (i, &ch) in c.iter().enumerate() {
        let after_digit = i > 0 && c[i - 1].is_ascii_digit();
        let ends = c
            .get(i + 1)
            .is_none_or(|n| !n.is_alphanumeric() && *n != '_');
        if ch == 'f' && after_digit && ends {
            continue;
        }
        out.push(ch);
    }
    out
}

/// The statements `tN = …` of a source, normalized across C, GLSL and WGSL.
fn statements(src: &str, prefix: &str) -> Vec<String> {
    src.lines()
        .filter_map(|l| l.trim_start().strip_prefix(prefix))
        .filter(|l| l.starts_with('t'))
        .map(|l| {
            drop_f_suffix(
                &l.replace("sinf(", "sin(")
                    .replace("cosf(", "cos(")
                    .replace("sqrtf(", "sqrt("),
            )
        })
        .collect()
}

/// GLSL and WGSL statements must be those of the C f32 kernels (run above), one
/// for one, up to the declaration keyword and the `f` suffix (they also run, on
/// a Vulkan device, in `tests/gpu.rs`); inputs index `vec4`/`vec3`/`mat3` exactly as C indexes `q[4]`,
/// `w[3]` and `cols[3][3]` (a `mat3` is column-major: `cols[c][r] = F_rc`).
#[test]
fn shading_language_statements_are_the_tested_c_statements() {
    let c = statements(&all(Lang::C, Precision::F32), "const float ");
    assert!(c.len() > 1000);
    assert_eq!(statements(&all(Lang::Glsl, Precision::F32), "float "), c);
    assert_eq!(statements(&all(Lang::Wgsl, Precision::F32), "let "), c);
    // CUDA is C with other qualifiers.
    assert_eq!(
        statements(&all(Lang::Cuda, Precision::F32), "const float "),
        c
    );
}

/// Where glslang is installed, the GLSL also compiles to SPIR-V with a compute
/// shader that calls a function of each kernel (optional: naga is the check).
#[test]
fn glsl_compiles_with_glslang_where_present() {
    if !have("glslangValidator") {
        println!("SKIPPED: glslangValidator not found (optional; naga validated the GLSL)");
        return;
    }
    let dir = tmp("glslang");
    let shader = format!(
        "#version 450\n{}\nlayout(local_size_x = 1) in;\n\
         layout(std430, binding = 0) buffer B {{ float o[]; }};\n\
         void main() {{\n\
         vec2 y[5]; s2l2_sh2_quaternion(vec4(1.0, 0.0, 0.0, 0.0), y);\n\
         vec2 d[5][5]; s2l2_wigner_d2_matrix(mat3(1.0), d);\n\
         float r[12]; s2l2_encode_upper(vec3(0.0, 0.0, 1.0), vec4(1.0), r);\n\
         vec4 s; s2l2_decode_euler(0.1, 0.2, 0.3, r, s);\n\
         o[0] = y[1].x + d[2][3].y + r[5] + s.y;\n}}\n",
        all(Lang::Glsl, Precision::F32)
    );
    write(&dir.join("k.comp"), &shader);
    run(Command::new("glslangValidator")
        .arg("-V")
        .arg(dir.join("k.comp"))
        .arg("-o")
        .arg(dir.join("k.spv")));
    std::fs::remove_dir_all(&dir).ok();
}

/// The interpreter's own results, laid out as a driver's.
fn interpreter_results(s: &Suite) -> Results {
    s.kps
        .iter()
        .zip(&s.cases)
        .map(|(kp, cases)| {
            cases
                .iter()
                .map(|c| {
                    let x32 = round32(&c.input);
                    [
                        interp::eval_f64(&kp.program, &c.input),
                        interp::eval_f64(&kp.program, &x32),
                        interp::eval_f32(&kp.program, &x32),
                    ]
                })
                .collect()
        })
        .collect()
}

#[test]
fn assess_fails_on_one_nan_or_10_ulps_row() {
    let s = suite();
    let good = interpreter_results(s);
    assess("interpreter", s, &good, true, &kernel_budget);
    // A kernel with an oracle (so that the f64 column is against it), row 3, output 1.
    let i = s.cases.iter().position(|c| c[0].oracle.is_some()).unwrap();
    let unit = accuracy::scale(s.kps[i].kernel);
    for (variant, eps) in [(0, f64::EPSILON), (2, f32::EPSILON as f64)] {
        for nan in [true, false] {
            let mut r = good.clone();
            let x = &mut r[i][3][variant][1];
            *x = if nan {
                f64::NAN
            } else {
                *x + 10.0 * eps * unit
            };
            let run = std::panic::catch_unwind(|| {
                assess("mutated", s, &r, false, &kernel_budget);
            });
            assert!(run.is_err(), "variant {variant}, NaN {nan}: passed");
        }
    }
}
