//! The emitted WGSL and GLSL kernels executed as compute shaders through wgpu's
//! Vulkan backend (in CI: Mesa's software driver lavapipe, Debian's
//! `mesa-vulkan-drivers`), on the inputs of every kernel and form that
//! `accuracy::cases` reads from the oracle vectors of `tests/data/`.
//!
//! Each kernel is emitted alone (`emit::emit` of one kernel and form) and wrapped
//! in a compute shader: invocation `n` reads case `n`'s inputs, rounded to f32,
//! from a storage buffer (flat, in the program's input order, matrices row by
//! row), calls the kernel and writes its outputs flat (C's row-major order of
//! `y[5][2]`, `d[5][5][2]`, `r[12]`, `s[4]`, `f[3][3]`) to a second buffer.
//!
//! Budget: the f32 budget of every other language (`accuracy::BUDGET_F32` f32
//! ulps of the output scale) against the f64 program at the same f32-rounded
//! input (`interp::eval_f64`, bit for bit the C f64 kernel), on every row but
//! those of class [`HUGE_ANGLE`] (reported, and required finite). The shading
//! languages are f32 only: the emitters refuse f64 (WGSL has no portable `f64`,
//! and GLSL's `sin`/`cos` take no `double`). An output that is not finite where
//! the f64 one is counts as an infinite error, except where the f32
//! interpreter is not finite either and the form may leave the f32 range
//! (`accuracy::f32_underflow_allowed`).
//!
//! Without a Vulkan adapter the test fails under CI and prints SKIPPED elsewhere
//! (`ci::require`).

mod ci;

use s2l2_codegen::accuracy::{self, Case, BUDGET_F32};
use s2l2_codegen::emit::{self, Lang};
use s2l2_codegen::kernel_docs::all_kernels;
use s2l2_codegen::kernels::{frame_input_names, KernelProgram};
use s2l2_codegen::{interp, Form, Kernel, Precision};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Invocations per workgroup.
const WORKGROUP: usize = 64;

/// Every kernel program that the emitters emit, with its cases.
fn suite() -> Vec<(&'static KernelProgram, Vec<Case>)> {
    let v = s2l2_codegen::verified().unwrap();
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/data");
    let mut out = Vec::new();
    for (k, forms) in all_kernels() {
        for f in forms {
            let kp = v.kernel(k, f).unwrap();
            let cases = accuracy::cases(v, &data, k, f)
                .unwrap_or_else(|e| panic!("{}: no oracle inputs: {e}", kp.fn_name()));
            assert!(!cases.is_empty(), "{}: no cases", kp.fn_name());
            out.push((kp, cases));
        }
    }
    out
}

fn round32(x: &[f64]) -> Vec<f64> {
    x.iter().map(|&x| x as f32 as f64).collect()
}

/// The index expression `[i][j]…` of flat output `i` (row-major in the table's output
/// shape, [`Kernel::output`]; a `mat3`'s `f[c][r]` is C's `f[c][r]`).
fn output_index(k: Kernel, i: usize) -> String {
    let shape = k.output().dims();
    let mut idx = Vec::new();
    let mut r = i;
    for d in shape.iter().rev() {
        idx.push(r % d);
        r /= d;
    }
    idx.iter().rev().map(|j| format!("[{j}]")).collect()
}

/// The shading language's spelling of the argument types.
struct Types {
    vec3: &'static str,
    vec4: &'static str,
    mat3: &'static str,
    /// `array<f32, 12>` / `float[12]` (a constructor).
    f32x12: &'static str,
}

const WGSL: Types = Types {
    vec3: "vec3<f32>",
    vec4: "vec4<f32>",
    mat3: "mat3x3<f32>",
    f32x12: "array<f32, 12>",
};

const GLSL: Types = Types {
    vec3: "vec3",
    vec4: "vec4",
    mat3: "mat3",
    f32x12: "float[12]",
};

/// The kernel's arguments built from `s2l2_in[i + j]` (the flat case inputs).
fn args(kp: &KernelProgram, t: &Types, u: &str) -> Vec<String> {
    let x = |j: usize| format!("s2l2_in[i + {j}{u}]");
    let ctor = |ty: &str, r: std::ops::Range<usize>| {
        format!("{ty}({})", r.map(x).collect::<Vec<_>>().join(", "))
    };
    let nf = frame_input_names(kp.form).len();
    let mut a = match kp.form {
        Form::ThetaPhi | Form::Euler => (0..nf).map(x).collect::<Vec<_>>(),
        Form::Quaternion => vec![ctor(t.vec4, 0..4)],
        Form::Upper
        | Form::GeodesicLower
        | Form::DuffLower
        | Form::ThetaPhiField
        | Form::PhiThetaField => vec![ctor(t.vec3, 0..3)],
        Form::Perspective => vec![ctor(t.vec3, 0..3), ctor(t.vec3, 3..6)],
        // Column c of F is (F_0c, F_1c, F_2c) = x[c], x[3 + c], x[6 + c].
        Form::Matrix => {
            let col = |c: usize| format!("{}({}, {}, {})", t.vec3, x(c), x(3 + c), x(6 + c));
            vec![format!("{}({}, {}, {})", t.mat3, col(0), col(1), col(2))]
        }
    };
    match kp.kernel {
        Kernel::Encode => a.push(ctor(t.vec4, nf..nf + 4)),
        Kernel::Decode => a.push(ctor(t.f32x12, nf..nf + 12)),
        _ => {}
    }
    a
}

/// One kernel alone in `lang`, as `emit` prints it.
fn kernel_source(lang: Lang, kp: &KernelProgram) -> String {
    emit::emit(lang, &[(kp.kernel, vec![kp.form])], Precision::F32)
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Appends the statements that copy the result `v` to `s2l2_out[o + k]`, one per flat
/// output `k` (the same in WGSL and GLSL).
fn store_outputs(kp: &KernelProgram, body: &mut String) {
    for k in 0..kp.kernel.output().len() {
        writeln!(
            body,
            "    s2l2_out[o + {k}u] = v{};",
            output_index(kp.kernel, k)
        )
        .unwrap();
    }
}

/// A WGSL compute shader running kernel `kp` on `n` cases of `n_in` inputs.
fn wgsl_shader(kp: &KernelProgram, kernel: &str, n: usize, n_in: usize) -> String {
    let no = kp.kernel.output().len();
    let mut body = format!(
        "    let v = {}({});\n",
        Lang::Wgsl.fn_name(kp, Precision::F32),
        args(kp, &WGSL, "u").join(", ")
    );
    store_outputs(kp, &mut body);
    format!(
        "{kernel}\n\
         @group(0) @binding(0) var<storage, read> s2l2_in: array<f32>;\n\
         @group(0) @binding(1) var<storage, read_write> s2l2_out: array<f32>;\n\n\
         @compute @workgroup_size({WORKGROUP})\n\
         fn main(@builtin(global_invocation_id) id: vec3<u32>) {{\n\
         \x20   let n = id.x;\n\
         \x20   if n >= {n}u {{\n        return;\n    }}\n\
         \x20   let i = n * {n_in}u;\n\
         \x20   let o = n * {no}u;\n\
         {body}}}\n"
    )
}

/// A GLSL 4.50 compute shader running kernel `kp` on `n` cases of `n_in` inputs.
fn glsl_shader(kp: &KernelProgram, kernel: &str, n: usize, n_in: usize) -> String {
    let no = kp.kernel.output().len();
    let decl = match kp.kernel {
        Kernel::Sh2 => "vec2 v[5]",
        Kernel::WignerD2 => "vec2 v[5][5]",
        Kernel::Encode => "float v[12]",
        Kernel::Decode => "vec4 v",
        Kernel::Frame => "mat3 v",
    };
    let mut a = args(kp, &GLSL, "u");
    a.push("v".into());
    let mut body = format!(
        "    {decl};\n    {}({});\n",
        Lang::Glsl.fn_name(kp, Precision::F32),
        a.join(", ")
    );
    store_outputs(kp, &mut body);
    format!(
        "#version 450\n\
         layout(local_size_x = {WORKGROUP}) in;\n\
         layout(std430, set = 0, binding = 0) readonly buffer S2l2In {{ float s2l2_in[]; }};\n\
         layout(std430, set = 0, binding = 1) buffer S2l2Out {{ float s2l2_out[]; }};\n\
         {kernel}\n\
         void main() {{\n\
         \x20   uint n = gl_GlobalInvocationID.x;\n\
         \x20   if (n >= {n}u) {{\n        return;\n    }}\n\
         \x20   uint i = n * {n_in}u;\n\
         \x20   uint o = n * {no}u;\n\
         {body}}}\n"
    )
}

/// Polls a future to completion on this thread (wgpu's native futures are ready
/// when first polled, or after `Device::poll`).
fn block_on<F: std::future::Future>(f: F) -> F::Output {
    let mut f = std::pin::pin!(f);
    let mut cx = std::task::Context::from_waker(std::task::Waker::noop());
    loop {
        if let std::task::Poll::Ready(v) = f.as_mut().poll(&mut cx) {
            return v;
        }
        std::thread::yield_now();
    }
}

struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    name: String,
}

/// The first Vulkan adapter (software ones included), or why there is none.
fn gpu() -> Result<Gpu, String> {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::VULKAN;
    let instance = wgpu::Instance::new(desc);
    let adapter = block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default()))
        .map_err(|e| e.to_string())?;
    let info = adapter.get_info();
    let f64_note = if adapter.features().contains(wgpu::Features::SHADER_F64) {
        "SHADER_F64 available, unused"
    } else {
        "no SHADER_F64"
    };
    let (device, queue) = block_on(adapter.request_device(&wgpu::DeviceDescriptor::default()))
        .map_err(|e| format!("{}: no device: {e}", info.name))?;
    Ok(Gpu {
        device,
        queue,
        name: format!(
            "{} ({:?}, {}; {f64_note})",
            info.name, info.device_type, info.driver_info
        ),
    })
}

/// Runs a compute shader (entry point `main`, bindings 0: inputs, 1: outputs) on
/// `n` cases; returns the `n · n_out` outputs.
fn dispatch(
    gpu: &Gpu,
    source: wgpu::ShaderSource<'_>,
    input: &[f32],
    n: usize,
    n_out: usize,
) -> Result<Vec<f32>, String> {
    let d = &gpu.device;
    let scope = d.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = d.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: None,
        source,
    });
    let pipeline = d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: None,
        layout: None,
        module: &module,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });
    if let Some(e) = block_on(scope.pop()) {
        return Err(e.to_string());
    }
    let bytes: Vec<u8> = input.iter().flat_map(|x| x.to_le_bytes()).collect();
    let size = (n * n_out * 4) as u64;
    let buffer = |size: u64, usage| {
        d.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size,
            usage,
            mapped_at_creation: false,
        })
    };
    let xin = buffer(
        bytes.len() as u64,
        wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
    );
    gpu.queue.write_buffer(&xin, 0, &bytes);
    let yout = buffer(
        size,
        wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
    );
    let read = buffer(
        size,
        wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
    );
    let bind = d.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: xin.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: yout.as_entire_binding(),
            },
        ],
    });
    let mut enc = d.create_command_encoder(&Default::default());
    {
        let mut pass = enc.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.dispatch_workgroups(n.div_ceil(WORKGROUP) as u32, 1, 1);
    }
    enc.copy_buffer_to_buffer(&yout, 0, &read, 0, size);
    gpu.queue.submit([enc.finish()]);
    let (tx, rx) = std::sync::mpsc::channel();
    read.map_async(wgpu::MapMode::Read, .., move |r| tx.send(r).unwrap());
    d.poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| e.to_string())?;
    rx.recv().unwrap().map_err(|e| format!("map: {e}"))?;
    let view = read.get_mapped_range(..).map_err(|e| e.to_string())?;
    Ok(view
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect())
}

/// The oracle's class of rows with an angle of 10⁶ rad or more (±10¹⁵ among
/// them). The shading languages specify `sin` and `cos` only on [−π, π] (WGSL:
/// absolute error ≤ 2⁻¹¹ there, nothing outside; Vulkan's precision table for
/// GLSL.std.450 `Sin`/`Cos` is the same), and a GPU need not reduce 10¹⁵ rad
/// exactly: these rows are run and reported, and must be finite, but are not
/// held to the budget.
const HUGE_ANGLE: &str = "huge_angle";

/// One kernel's error on the GPU, in f32 ulps of its output scale.
struct Measured {
    name: String,
    rows: usize,
    /// vs the f64 program at the f32-rounded input (the budgeted metric), all
    /// rows but the [`HUGE_ANGLE`] ones.
    ulps: f64,
    /// The same on the [`HUGE_ANGLE`] rows (`None`: the form has none).
    huge: Option<f64>,
    /// vs the f32 interpreter (sequential IEEE f32, the platform's sinf/cosf).
    vs_interp: f64,
    /// Rows not finite where f64 is finite and the f32 interpreter is not either.
    nonfinite: usize,
    /// The case class (`random`, `pole`, …) of the worst row.
    worst_class: String,
}

/// Scores a kernel's GPU outputs (`out[case]`) on its cases; the errors are
/// `accuracy::max_err`, so that a NaN or ±∞ where the reference is finite is an
/// infinite error.
fn measure(kp: &KernelProgram, cases: &[Case], out: &[Vec<f64>]) -> Measured {
    let unit = f32::EPSILON as f64 * accuracy::scale(kp.kernel);
    let (mut ulps, mut vs_interp, mut nonfinite) = (0.0f64, 0.0f64, 0);
    let mut huge: Option<f64> = None;
    let mut worst_class = String::new();
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    for (c, got) in cases.iter().zip(out) {
        let x32 = round32(&c.input);
        let want = interp::eval_f64(&kp.program, &x32);
        let i32v = interp::eval_f32(&kp.program, &x32);
        if !finite(&want) {
            // The rounded input left the domain (see `accuracy::Measured::f32_skipped`).
            continue;
        }
        if !finite(got) && !finite(&i32v) && accuracy::f32_underflow_allowed(kp.form) {
            nonfinite += 1;
            continue;
        }
        let e = accuracy::max_err(got, &want, unit);
        if c.class == HUGE_ANGLE {
            huge = Some(accuracy::worst(huge.unwrap_or(0.0), e));
            continue;
        }
        if e > ulps || worst_class.is_empty() {
            worst_class.clone_from(&c.class);
        }
        ulps = accuracy::worst(ulps, e);
        vs_interp = accuracy::worst(vs_interp, accuracy::max_err(got, &i32v, unit));
    }
    Measured {
        name: kp.fn_name(),
        rows: cases.len(),
        ulps,
        huge,
        vs_interp,
        nonfinite,
        worst_class,
    }
}

/// The budget failures of a language's measurements, as messages: over
/// [`BUDGET_F32`], or a [`HUGE_ANGLE`] row not finite.
fn over_budget(m: &[Measured]) -> Vec<String> {
    let mut out = Vec::new();
    for m in m {
        if m.ulps.is_nan() || m.ulps > BUDGET_F32 {
            out.push(format!(
                "{}: {:.2} f32 ulps (budget {BUDGET_F32})",
                m.name, m.ulps
            ));
        }
        if m.huge.is_some_and(|e| !e.is_finite()) {
            out.push(format!("{}: a non-finite {HUGE_ANGLE} row", m.name));
        }
    }
    out
}

/// Runs every kernel in `lang` on the GPU and returns its measurements.
fn run_language(gpu: &Gpu, lang: Lang, suite: &[(&KernelProgram, Vec<Case>)]) -> Vec<Measured> {
    let t0 = Instant::now();
    let mut out = Vec::new();
    for (kp, cases) in suite {
        let n_in = cases[0].input.len();
        assert!(cases.iter().all(|c| c.input.len() == n_in));
        let input: Vec<f32> = cases
            .iter()
            .flat_map(|c| c.input.iter().map(|&x| x as f32))
            .collect();
        let kernel = kernel_source(lang, kp);
        let n = cases.len();
        let shader;
        let source = match lang {
            Lang::Wgsl => {
                shader = wgsl_shader(kp, &kernel, n, n_in);
                wgpu::ShaderSource::Wgsl(shader.as_str().into())
            }
            Lang::Glsl => {
                shader = glsl_shader(kp, &kernel, n, n_in);
                wgpu::ShaderSource::Glsl {
                    shader: shader.as_str().into(),
                    stage: naga::ShaderStage::Compute,
                    defines: &[],
                }
            }
            _ => unreachable!("not a shading language"),
        };
        let no = kp.kernel.output().len();
        let flat = dispatch(gpu, source, &input, n, no)
            .unwrap_or_else(|e| panic!("{} {}: {e}\n{shader}", lang.name(), kp.fn_name()));
        let rows: Vec<Vec<f64>> = flat
            .chunks_exact(no)
            .map(|r| r.iter().map(|&y| y as f64).collect())
            .collect();
        out.push(measure(kp, cases, &rows));
    }
    println!(
        "{} on {}: {} kernels in {:.1} s",
        lang.name(),
        gpu.name,
        out.len(),
        t0.elapsed().as_secs_f64()
    );
    out
}

fn print_table(lang: Lang, m: &[Measured]) {
    println!(
        "{}: function | rows | f32 ulps vs f64 (budget {BUDGET_F32}) | its worst row's class \
         | vs the f32 interpreter | {HUGE_ANGLE} rows (not budgeted)",
        lang.name()
    );
    for m in m {
        println!(
            "  {:28} {:>5} {:>8.2} {:12} {:>8.2} {:>12}{}",
            m.name,
            m.rows,
            m.ulps,
            m.worst_class,
            m.vs_interp,
            m.huge.map_or("-".into(), |e| format!("{e:.3e}")),
            if m.nonfinite > 0 {
                format!("  ({} f32 non-finite, as the interpreter)", m.nonfinite)
            } else {
                String::new()
            }
        );
    }
}

#[test]
fn wgsl_and_glsl_kernels_run_on_the_gpu_within_the_f32_budget() {
    let gpu = gpu();
    if !ci::require(
        gpu.is_ok(),
        &format!(
            "a Vulkan adapter ({})",
            gpu.as_ref().err().map_or("", |e| e.as_str())
        ),
        "the WGSL and GLSL kernels are not run (apt-get install mesa-vulkan-drivers)",
    ) {
        return;
    }
    let gpu = gpu.unwrap();
    let suite = suite();
    let mut failures = Vec::new();
    for lang in [Lang::Wgsl, Lang::Glsl] {
        let m = run_language(&gpu, lang, &suite);
        print_table(lang, &m);
        failures.extend(
            over_budget(&m)
                .into_iter()
                .map(|f| format!("{}: {f}", lang.name())),
        );
    }
    assert!(failures.is_empty(), "over budget:\n{}", failures.join("\n"));
}

/// The scoring of GPU outputs fails on one NaN row or one row 10 ulps off (the
/// outputs here are the f64 program's, rounded to f32, so that only the mutation
/// scores); needs no GPU.
#[test]
fn gpu_scoring_fails_on_one_nan_or_10_ulps_row() {
    let suite = suite();
    let (kp, cases) = &suite[0];
    let good: Vec<Vec<f64>> = cases
        .iter()
        .map(|c| {
            interp::eval_f64(&kp.program, &round32(&c.input))
                .iter()
                .map(|&y| y as f32 as f64)
                .collect()
        })
        .collect();
    assert!(over_budget(&[measure(kp, cases, &good)]).is_empty());
    let unit = f32::EPSILON as f64 * accuracy::scale(kp.kernel);
    for bad in [f64::NAN, good[3][1] + 10.0 * unit, f64::INFINITY] {
        let mut r = good.clone();
        r[3][1] = bad;
        assert_eq!(over_budget(&[measure(kp, cases, &r)]).len(), 1, "{bad}");
    }
}
