//! Multi-language kernel emission: Rust, C99, CUDA, GLSL 450, WGSL, NumPy, the
//! Python array API standard and Dr.Jit, and Gappa scripts that certify each kernel's rounding-error bound ([`gappa`]).
//!
//! Every language has one expression printer here (a submodule: each node of a
//! kernel's straight-line [`Program`](crate::ir::Program) becomes one statement)
//! and one tera template in `codegen/templates/kernels/` (file header and the
//! per-kernel function wrapper). No formula is written in a template: the
//! template only places the statements that the printer made from the proved
//! program.
//!
//! Constants are printed as the *exact* decimal expansion of their correctly
//! rounded `f32`/`f64` value (Rust: the 40-digit literal of
//! [`rust_tokens::const_text`]), so every conforming parser yields the
//! intended bits, whatever its rounding of inexact literals.

mod array_api;
mod c;
mod drjit;
pub mod gappa;
mod glsl;
mod numpy;
mod rust;
pub mod rust_tokens;
mod wgsl;

use crate::derive::Form;
use crate::ir::{Const, Node};
use crate::kernels::{Kernel, KernelProgram};
use crate::table::{Entry, Param, Shape};
use crate::Precision;
use crate::Verified;
use rust_tokens::const_text;
use std::collections::BTreeMap;

/// A target language.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Lang {
    /// Rust functions over plain arrays (the `s2l2-macros` printer).
    Rust,
    /// A C99 header of `static inline` functions.
    C,
    /// A CUDA header of `static inline __host__ __device__` functions.
    Cuda,
    /// GLSL 4.50 functions (f32 only).
    Glsl,
    /// WGSL functions (f32 only).
    Wgsl,
    /// A NumPy module of vectorized functions.
    Numpy,
    /// A Python module over any array API library (NumPy ≥ 2, JAX, CuPy, …).
    ArrayApi,
    /// A Python module over Dr.Jit's JIT arrays (Mitsuba 3; differentiable).
    Drjit,
    /// A Gappa script certifying the rounding-error bound of each kernel ([`gappa`]).
    Gappa,
}

impl Lang {
    /// Every language.
    pub const ALL: [Lang; 9] = [
        Lang::Rust,
        Lang::C,
        Lang::Cuda,
        Lang::Glsl,
        Lang::Wgsl,
        Lang::Numpy,
        Lang::ArrayApi,
        Lang::Drjit,
        Lang::Gappa,
    ];

    /// Option/CLI name: `rust`, `c`, `cuda`, `glsl`, `wgsl`, `numpy`, `array-api`,
    /// `drjit`, `gappa`.
    pub fn name(self) -> &'static str {
        match self {
            Lang::Rust => "rust",
            Lang::C => "c",
            Lang::Cuda => "cuda",
            Lang::Glsl => "glsl",
            Lang::Wgsl => "wgsl",
            Lang::Numpy => "numpy",
            Lang::ArrayApi => "array-api",
            Lang::Drjit => "drjit",
            Lang::Gappa => "gappa",
        }
    }

    /// Parses [`Lang::name`] (`array_api` for `array-api` too).
    pub fn parse(s: &str) -> Option<Lang> {
        Lang::ALL
            .into_iter()
            .find(|l| l.name() == s || norm(l.name()) == s)
    }

    /// Every [`Lang::name`], for messages: `rust, c, …, drjit or gappa`.
    pub fn names() -> String {
        let n: Vec<&str> = Lang::ALL.iter().map(|l| l.name()).collect();
        format!("{} or {}", n[..n.len() - 1].join(", "), n[n.len() - 1])
    }

    /// The usual file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Lang::Rust => "rs",
            Lang::C => "h",
            Lang::Cuda => "cuh",
            Lang::Glsl => "glsl",
            Lang::Wgsl => "wgsl",
            Lang::Numpy | Lang::ArrayApi | Lang::Drjit => "py",
            Lang::Gappa => "g",
        }
    }

    /// Whether the language has `f64` kernels.
    pub fn has_f64(self) -> bool {
        !matches!(self, Lang::Glsl | Lang::Wgsl)
    }

    /// The name of a kernel's function in this language and precision:
    /// `sh2_quaternion` (Rust, the Python languages), `s2l2_sh2_quaternion_f64` (C, CUDA: both
    /// precisions can be included together), `s2l2_sh2_quaternion` (GLSL, WGSL).
    pub fn fn_name(self, kp: &KernelProgram, p: Precision) -> String {
        match self {
            Lang::Rust | Lang::Numpy | Lang::ArrayApi | Lang::Drjit | Lang::Gappa => kp.fn_name(),
            Lang::C | Lang::Cuda => format!("s2l2_{}_{}", kp.fn_name(), p.name()),
            Lang::Glsl | Lang::Wgsl => format!("s2l2_{}", kp.fn_name()),
        }
    }
}

fn norm(s: &str) -> String {
    s.replace('-', "_")
}

/// Parses a kernel list, the grammar of `s2l2 emit --kernels` and `s2l2-codegen
/// --emit … --kernels`: comma-separated items `KERNEL` (every form) or
/// `KERNEL:FORM[+FORM…]`; kernel and form names accept `-` or `_`; a kernel given
/// twice gets the union of its forms, in order.
pub fn parse_kernels(spec: &str) -> Result<Vec<(Kernel, Vec<Form>)>, String> {
    let mut out: Vec<(Kernel, Vec<Form>)> = Vec::new();
    for item in spec.split(',') {
        let item = item.trim();
        if item.is_empty() {
            return Err(format!("empty item in --kernels {spec:?}"));
        }
        let (k, forms) = match item.split_once(':') {
            Some((k, f)) => (k, Some(f)),
            None => (item, None),
        };
        let kernel = Kernel::parse(&norm(k)).ok_or_else(|| {
            let all: Vec<&str> = Kernel::ALL.iter().map(|k| k.name()).collect();
            format!("unknown kernel {k:?} (expected one of {})", all.join(", "))
        })?;
        let forms = match forms {
            None => kernel.forms().to_vec(),
            Some(f) => f
                .split('+')
                .map(|f| {
                    Form::parse(&norm(f))
                        .filter(|x| kernel.forms().contains(x))
                        .ok_or_else(|| {
                            let all: Vec<&str> = kernel.forms().iter().map(|f| f.name()).collect();
                            format!(
                                "kernel {} has no form {f:?} (available: {})",
                                kernel.name(),
                                all.join(", ")
                            )
                        })
                })
                .collect::<Result<Vec<_>, _>>()?,
        };
        match out.iter_mut().find(|(k, _)| *k == kernel) {
            Some((_, fs)) => {
                for f in forms {
                    if !fs.contains(&f) {
                        fs.push(f);
                    }
                }
            }
            None => out.push((kernel, forms)),
        }
    }
    Ok(out)
}

/// Emits the requested kernels (each in the given forms, in the given order) as
/// one source file of `lang` in `precision`.
///
/// Errors: a kernel without one of the forms, an empty request, or `f64` for
/// GLSL/WGSL (their kernels are `f32` only).
pub fn emit(
    lang: Lang,
    kernels: &[(Kernel, Vec<Form>)],
    precision: Precision,
) -> Result<String, String> {
    if precision == Precision::F64 && !lang.has_f64() {
        return Err(format!(
            "s2l2 emit: {} kernels are f32 only (`--precision f32`); f64 is available for every other language",
            lang.name()
        ));
    }
    let v = crate::verified()?;
    let mut kps = Vec::new();
    for (k, forms) in kernels {
        for &f in forms {
            let kp = v
                .kernel(*k, f)
                .ok_or_else(|| format!("kernel `{}` has no form `{}`", k.name(), f.name()))?;
            kps.push(kp);
        }
    }
    if kps.is_empty() {
        return Err("s2l2 emit: no kernel requested".into());
    }
    let mut ctx = header_context(v, &kps, lang, precision)?;
    if lang == Lang::Gappa {
        let mut header: Vec<String> = ctx
            .get("header")
            .and_then(|h| tera::from_value(h.clone()).ok())
            .unwrap_or_default();
        header.push(String::new());
        header.push(
            "Claimed bounds: the generator's (s2l2_codegen::bound) where Gappa's own best bound \
             plus 2^-5 is not larger, else Gappa's plus 2^-5"
                .into(),
        );
        header.push("(codegen/gappa/bounds.txt; docs/gappa.md shows both):".into());
        let mut claims = Vec::new();
        for kp in &kps {
            if !gappa::supported(kp.kernel, kp.form) {
                claims.push(gappa::Claim::Find);
                continue;
            }
            let c = gappa::claimed(kp, precision)?;
            let gappa_own: Vec<String> = (0..c.len())
                .filter(|&j| !c[j].claims_generator())
                .map(|j| j.to_string())
                .collect();
            header.push(format!(
                "  {}: {}",
                kp.fn_name(),
                if gappa_own.is_empty() {
                    "every output claims the generator's bound".to_string()
                } else {
                    format!("outputs {} claim Gappa's bound", gappa_own.join(", "))
                }
            ));
            claims.push(gappa::Claim::Bounds(
                c.iter().map(|x| x.claim().0.clone()).collect(),
            ));
        }
        return gappa::script(&header, &kps, precision, &claims);
    }
    let printed = printed(lang, &kps, precision);
    ctx.insert("kernels", &printed);
    let template = match lang {
        Lang::Rust => include_str!("../../templates/kernels/rust.tera"),
        Lang::C => include_str!("../../templates/kernels/c.tera"),
        Lang::Cuda => include_str!("../../templates/kernels/cuda.tera"),
        Lang::Glsl => include_str!("../../templates/kernels/glsl.tera"),
        Lang::Wgsl => include_str!("../../templates/kernels/wgsl.tera"),
        Lang::Numpy => include_str!("../../templates/kernels/numpy.tera"),
        Lang::ArrayApi => include_str!("../../templates/kernels/array_api.tera"),
        Lang::Drjit => include_str!("../../templates/kernels/drjit.tera"),
        Lang::Gappa => unreachable!("gappa scripts are printed above"),
    };
    render(template, &ctx)
}

/// The template fields of each kernel's function: `name`, `doc` (lines),
/// `params`, and per language `body` (statements), `ret` (WGSL), `code` (Rust).
fn printed(
    lang: Lang,
    kps: &[&KernelProgram],
    precision: Precision,
) -> Vec<BTreeMap<&'static str, tera::Value>> {
    kps.iter()
        .map(|kp| {
            let mut m = match lang {
                Lang::Rust => rust::function(kp, precision),
                Lang::C | Lang::Cuda => c::function(kp, precision, lang),
                Lang::Glsl => glsl::function(kp),
                Lang::Wgsl => wgsl::function(kp),
                Lang::Numpy => numpy::function(kp, precision),
                Lang::ArrayApi => array_api::function(kp, precision),
                Lang::Drjit => drjit::function(kp, precision),
                Lang::Gappa => unreachable!("gappa scripts have no functions"),
            };
            m.insert("name", lang.fn_name(kp, precision).into());
            m.insert(
                "doc",
                tera::to_value(doc_lines(kp, lang, precision)).expect("doc"),
            );
            m
        })
        .collect()
}

/// The signature (declaration) of each requested kernel's function, e.g.
/// `void s2l2_sh2_quaternion_f32(const float q[4], float y[5][2]);`.
pub fn signatures(
    lang: Lang,
    kernels: &[(Kernel, Vec<Form>)],
    precision: Precision,
) -> Result<Vec<String>, String> {
    if lang == Lang::Gappa {
        return Err("gappa scripts have no function signatures".into());
    }
    let v = crate::verified()?;
    let mut kps = Vec::new();
    for (k, forms) in kernels {
        for &f in forms {
            kps.push(
                v.kernel(*k, f)
                    .ok_or_else(|| format!("kernel `{}` has no form `{}`", k.name(), f.name()))?,
            );
        }
    }
    let s = |m: &BTreeMap<&str, tera::Value>, key: &str| {
        m.get(key)
            .and_then(|x| x.as_str())
            .unwrap_or_default()
            .to_string()
    };
    Ok(printed(lang, &kps, precision)
        .iter()
        .zip(&kps)
        .map(|(m, kp)| {
            let (name, params) = (s(m, "name"), s(m, "params"));
            match lang {
                Lang::Rust => {
                    let code = s(m, "code");
                    let l = code
                        .lines()
                        .find(|l| l.starts_with("pub fn"))
                        .unwrap_or_default();
                    format!("{};", l.trim_end_matches(" {"))
                }
                Lang::C => format!("void {name}({params});"),
                Lang::Cuda => format!("__host__ __device__ void {name}({params});"),
                Lang::Glsl => format!("void {name}({params});"),
                Lang::Gappa => unreachable!("returned above"),
                Lang::Wgsl => format!("fn {name}({params}) -> {}", s(m, "ret")),
                Lang::Numpy | Lang::ArrayApi => format!(
                    "{name}({params}) -> array of shape (..., {})",
                    output_dims(kp).join(", ")
                ),
                Lang::Drjit => format!(
                    "{name}({params}) -> tuples of arrays {}",
                    output_dims(kp).join("×")
                ),
            }
        })
        .collect())
}

/// Renders a template (no autoescaping).
pub(crate) fn render(template: &str, ctx: &tera::Context) -> Result<String, String> {
    tera::Tera::one_off(template, ctx, false).map_err(|e| format!("tera: {e:?}"))
}

/// The context shared by every language's template: `version`, `lang`,
/// `precision`, `header` (the header's lines: conventions, proofs, pointers),
/// `needs_math` (some kernel calls sin/cos), `guard` (an include guard).
fn header_context(
    v: &Verified,
    kps: &[&KernelProgram],
    lang: Lang,
    p: Precision,
) -> Result<tera::Context, String> {
    let mut proofs = Vec::new();
    for kp in kps {
        let id = format!("kernel.{}", kp.fn_name());
        let proof = v
            .proofs
            .iter()
            .find(|pr| pr.id == id)
            .ok_or_else(|| format!("no proof {id}"))?;
        if !(proof.holds && proof.expected) {
            return Err(format!("proof {id} does not hold"));
        }
        proofs.push(id);
    }
    let n_proved = v.proofs.iter().filter(|p| p.holds && p.expected).count();
    let mut ctx = tera::Context::new();
    ctx.insert("version", env!("CARGO_PKG_VERSION"));
    ctx.insert("lang", lang.name());
    ctx.insert("precision", p.name());
    ctx.insert("n_proved", &n_proved);
    ctx.insert("n_checks", &v.proofs.len());
    ctx.insert("proofs", &proofs);
    ctx.insert("proof_lines", &wrap(&format!("{}.", proofs.join(", ")), 88));
    ctx.insert("n_kernels", &kps.len());
    let header = render(include_str!("../../templates/kernels/header.tera"), &ctx)?;
    let header: Vec<String> = header
        .trim_end()
        .lines()
        .map(|l| l.trim_end().to_string())
        .collect();
    ctx.insert("header", &header);
    ctx.insert(
        "needs_math",
        &kps.iter().any(|kp| {
            let live = kp.program.live();
            kp.program
                .nodes
                .iter()
                .zip(&live)
                .any(|(n, l)| *l && matches!(n, Node::SinCos { .. }))
        }),
    );
    ctx.insert(
        "guard",
        &format!("S2L2_KERNELS_{}_H", p.name().to_uppercase()),
    );
    Ok(ctx)
}

/// A kernel's documentation in a precision, word-wrapped, plus its proof id.
fn doc_lines(kp: &KernelProgram, lang: Lang, p: Precision) -> Vec<String> {
    let mut text = rust_tokens::doc(kp, p);
    text.push_str(&format!(
        "\n\n Proof: `kernel.{}`. {}",
        kp.fn_name(),
        signature_doc(kp, lang)
    ));
    let mut out = Vec::new();
    for para in text.split("\n\n") {
        if !out.is_empty() {
            out.push(String::new());
        }
        out.extend(wrap(para.trim(), 88));
    }
    out
}

/// How the outputs are laid out, in words.
fn signature_doc(kp: &KernelProgram, lang: Lang) -> String {
    let glsl_like = matches!(lang, Lang::Glsl | Lang::Wgsl | Lang::Drjit);
    let numpy = matches!(lang, Lang::Numpy | Lang::ArrayApi);
    let lead = if numpy { "..., " } else { "" };
    match kp.kernel {
        Kernel::Sh2 if glsl_like => "Output: `y[m + 2] = (re, im)` of ₂Y₂ₘ.".into(),
        Kernel::Sh2 => format!("Output: `y[{lead}m + 2, 0..2] = (re, im)` of ₂Y₂ₘ."),
        Kernel::WignerD2 if glsl_like => {
            "Output: `d[m′ + 2][m + 2] = (re, im)` of D²_{m′m}.".into()
        }
        Kernel::WignerD2 => {
            format!("Output: `d[{lead}m′ + 2, m + 2, 0..2] = (re, im)` of D²_{{m′m}}.")
        }
        Kernel::Encode => "Output: the S2L2 vector `r[0..12]`.".into(),
        Kernel::Decode => "Output: the Stokes vector `s[0..4]`.".into(),
        Kernel::Frame if glsl_like => {
            "Output: the frame as a 3×3 matrix with columns `(x̂, ŷ, ω̂)`: `f[c][r] = F_rc`.".into()
        }
        Kernel::Frame => format!("Output: the frame's columns `f[{lead}c, r] = F_rc` (x̂, ŷ, ω̂)."),
    }
}

/// Greedy word wrap.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for w in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + w.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(w);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// How an input scalar is reached from the function's parameters.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Access {
    /// A scalar parameter.
    Scalar(String),
    /// `array[i]`.
    Elem(&'static str, usize),
    /// `array[i][j]`.
    Elem2(&'static str, usize, usize),
}

/// The kernel's entry of the table, which gives its parameters and result.
pub(crate) fn entry(kp: &KernelProgram) -> Entry {
    Entry {
        kernel: kp.kernel,
        form: kp.form,
    }
}

/// The output's dimensions, outermost first, as text (`["5", "2"]` for ₂Y₂ₘ).
pub(crate) fn output_dims(kp: &KernelProgram) -> Vec<String> {
    entry(kp)
        .output()
        .dims()
        .iter()
        .map(|d| d.to_string())
        .collect()
}

/// The output's dimensions as a Python tuple: `(5, 2)`, `(12,)` (the Python printers).
pub(crate) fn output_tail(kp: &KernelProgram) -> String {
    match output_dims(kp).as_slice() {
        [one] => format!("({one},)"),
        dims => format!("({})", dims.join(", ")),
    }
}

/// The input parameters of a kernel, in order ([`Entry::params`]; the output
/// parameter, if any, follows).
pub(crate) fn params(kp: &KernelProgram) -> Vec<Param> {
    entry(kp).params()
}

/// How each program input is reached, in input order, from the table's parameters:
/// a scalar by its name (the program's input name), `array[i]`, and a frame's columns
/// as `cols[c][r] = F_rc` (input `3r + c`).
pub(crate) fn input_access(kp: &KernelProgram) -> Vec<Access> {
    let mut access = Vec::new();
    for q in params(kp) {
        match q.shape {
            Shape::Scalar => {
                assert_eq!(
                    kp.program.inputs[access.len()],
                    q.name,
                    "{}: the table's scalar parameter is the program's input",
                    kp.fn_name()
                );
                access.push(Access::Scalar(q.name.to_string()));
            }
            Shape::Array(n) => access.extend((0..n).map(|i| Access::Elem(q.name, i))),
            Shape::Columns => access.extend((0..9).map(|i| Access::Elem2(q.name, i % 3, i / 3))),
            shape => unreachable!("{shape:?} is not an input shape"),
        }
    }
    assert_eq!(access.len(), kp.program.inputs.len(), "{}", kp.fn_name());
    access
}

/// The multi-index of flat output `i` in the output's [`Shape::dims`] (row-major).
pub(crate) fn output_index(shape: Shape, i: usize) -> Vec<usize> {
    let dims = shape.dims();
    let mut idx = vec![0; dims.len()];
    let mut r = i;
    for d in (0..dims.len()).rev() {
        idx[d] = r % dims[d];
        r /= dims[d];
    }
    idx
}

/// The correctly rounded value of a constant in a precision, as `f64`.
pub(crate) fn const_value(c: &Const, p: Precision) -> f64 {
    let t = const_text(c);
    match p {
        Precision::F64 => t.parse::<f64>().expect("literal"),
        Precision::F32 => t.parse::<f32>().expect("literal") as f64,
    }
}

/// `(m, e)` with `|x| = m · 2^e` and `m` odd, of a finite non-zero `x`.
pub fn odd_dyadic(x: f64) -> (u64, i64) {
    assert!(
        x.is_finite() && x != 0.0,
        "s2l2-codegen: {x} is not finite and non-zero"
    );
    let bits = x.abs().to_bits();
    let (exp, frac) = ((bits >> 52) as i64, bits & ((1u64 << 52) - 1));
    let (m, e) = if exp == 0 {
        (frac, -1074i64)
    } else {
        (frac | (1u64 << 52), exp - 1075)
    };
    (m >> m.trailing_zeros(), e + i64::from(m.trailing_zeros()))
}

/// The exact decimal expansion of a finite `f64`, positional, with at least
/// one digit after the point (`0.5`, `1.0`, `-0.630783130505040…`).
pub fn exact_decimal(x: f64) -> String {
    assert!(x.is_finite(), "s2l2-codegen: non-finite constant");
    let sign = if x.is_sign_negative() { "-" } else { "" };
    if x == 0.0 {
        return format!("{sign}0.0");
    }
    let (m, e) = odd_dyadic(x);
    // x = m · 2^e. Base-10⁹ digits of m · 2^e (e ≥ 0) or m · 5^(−e) (e < 0).
    let mut big: Vec<u64> = vec![m % 1_000_000_000, m / 1_000_000_000];
    let (factor, times) = if e >= 0 { (2u64, e) } else { (5u64, -e) };
    for _ in 0..times {
        let mut carry = 0u64;
        for d in big.iter_mut() {
            let t = *d * factor + carry;
            *d = t % 1_000_000_000;
            carry = t / 1_000_000_000;
        }
        if carry > 0 {
            big.push(carry);
        }
    }
    while big.len() > 1 && big.last() == Some(&0) {
        big.pop();
    }
    let mut digits = big.last().expect("digit").to_string();
    for d in big.iter().rev().skip(1) {
        digits.push_str(&format!("{d:09}"));
    }
    if e >= 0 {
        return format!("{sign}{digits}.0");
    }
    let k = (-e) as usize;
    if digits.len() <= k {
        digits = format!("{}{digits}", "0".repeat(k + 1 - digits.len()));
    }
    let (int, frac) = digits.split_at(digits.len() - k);
    let frac = frac.trim_end_matches('0');
    format!("{sign}{int}.{}", if frac.is_empty() { "0" } else { frac })
}

/// The live nodes of a program, with their ids.
pub(crate) fn live_nodes(kp: &KernelProgram) -> Vec<(usize, &Node)> {
    let live = kp.program.live();
    kp.program
        .nodes
        .iter()
        .enumerate()
        .filter(|(i, _)| live[*i])
        .collect()
}

/// One operation of a node, language-neutral, for the statement printers.
pub(crate) enum Op<'a> {
    /// An input scalar.
    Input(&'a Access),
    /// A constant, as its correctly rounded value.
    Const(f64),
    /// `t_a + t_b`.
    Add(usize, usize),
    /// `t_a − t_b`.
    Sub(usize, usize),
    /// `t_a · t_b`.
    Mul(usize, usize),
    /// `−t_a`.
    Neg(usize),
    /// `1 / t_a`.
    Recip(usize),
    /// `√t_a`.
    Sqrt(usize),
    /// The argument of a sin/cos pair: an input, or that input times 0.5.
    Arg(&'a Access, bool),
    /// `sin t_a` (of an [`Op::Arg`] node).
    Sin(usize),
    /// `cos t_a` (of an [`Op::Arg`] node).
    Cos(usize),
}

/// The statements of a kernel as `(node id, operation)`, in order.
pub(crate) fn ops<'a>(
    kp: &'a KernelProgram,
    access: &'a [Access],
    p: Precision,
) -> Vec<(usize, Op<'a>)> {
    live_nodes(kp)
        .into_iter()
        .map(|(i, n)| {
            let op = match *n {
                Node::Input(k) => Op::Input(&access[k]),
                Node::Const(ref c) => Op::Const(const_value(c, p)),
                Node::Add(a, b) => Op::Add(a, b),
                Node::Sub(a, b) => Op::Sub(a, b),
                Node::Mul(a, b) => Op::Mul(a, b),
                Node::Neg(a) => Op::Neg(a),
                Node::Recip(a) => Op::Recip(a),
                Node::Sqrt(a) => Op::Sqrt(a),
                Node::SinCos { input, half } => Op::Arg(&access[input], half),
                Node::Sin(a) => Op::Sin(a),
                Node::Cos(a) => Op::Cos(a),
            };
            (i, op)
        })
        .collect()
}

/// The C-like text of an access: `theta`, `q[0]`, `cols[1][2]`.
pub(crate) fn c_access(a: &Access) -> String {
    match a {
        Access::Scalar(n) => n.clone(),
        Access::Elem(n, i) => format!("{n}[{i}]"),
        Access::Elem2(n, i, j) => format!("{n}[{i}][{j}]"),
    }
}

/// A C-like right-hand side (`lit` prints a constant, `sin`/`cos` name the
/// functions, `half` is the literal 0.5, `one` the literal 1).
pub(crate) struct CLike<'a> {
    pub lit: &'a dyn Fn(f64) -> String,
    pub sin: &'a str,
    pub cos: &'a str,
    pub sqrt: &'a str,
    pub half: &'a str,
    pub one: &'a str,
    pub access: &'a dyn Fn(&Access) -> String,
}

impl CLike<'_> {
    /// The expression of an operation.
    pub fn expr(&self, op: &Op) -> String {
        let t = |i: &usize| format!("t{i}");
        match op {
            Op::Input(a) => (self.access)(a),
            Op::Const(x) => (self.lit)(*x),
            Op::Add(a, b) => format!("{} + {}", t(a), t(b)),
            Op::Sub(a, b) => format!("{} - {}", t(a), t(b)),
            Op::Mul(a, b) => format!("{} * {}", t(a), t(b)),
            Op::Neg(a) => format!("-{}", t(a)),
            Op::Recip(a) => format!("{} / {}", self.one, t(a)),
            Op::Sqrt(a) => format!("{}({})", self.sqrt, t(a)),
            Op::Arg(a, false) => (self.access)(a),
            Op::Arg(a, true) => format!("{} * {}", (self.access)(a), self.half),
            Op::Sin(a) => format!("{}({})", self.sin, t(a)),
            Op::Cos(a) => format!("{}({})", self.cos, t(a)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_decimals() {
        assert_eq!(exact_decimal(0.5), "0.5");
        assert_eq!(exact_decimal(1.0), "1.0");
        assert_eq!(exact_decimal(-2.0), "-2.0");
        assert_eq!(exact_decimal(0.0), "0.0");
        assert_eq!(exact_decimal(1e22), "10000000000000000000000.0");
        assert_eq!(
            exact_decimal(0.1),
            "0.1000000000000000055511151231257827021181583404541015625"
        );
        assert_eq!(
            exact_decimal(0.1f32 as f64),
            "0.100000001490116119384765625"
        );
        for x in [
            0.6307831305050401,
            1.0 / 3.0,
            -7.5e-5,
            123.456,
            5e-324,
            1.7e308,
        ] {
            assert_eq!(exact_decimal(x).parse::<f64>().unwrap(), x);
        }
    }

    #[test]
    fn output_indices() {
        assert_eq!(output_index(Shape::Complex5x5, 0), vec![0, 0, 0]);
        assert_eq!(output_index(Shape::Complex5x5, 13), vec![1, 1, 1]);
        assert_eq!(output_index(Shape::Complex5, 9), vec![4, 1]);
        assert_eq!(output_index(Shape::Array(12), 11), vec![11]);
        assert_eq!(output_index(Shape::Columns, 5), vec![1, 2]);
    }
}

#[cfg(test)]
mod parse_kernels_tests {
    use super::*;

    #[test]
    fn kernel_specs() {
        let k = parse_kernels("sh2:quaternion+matrix,wigner-d2,encode:duff-lower").unwrap();
        assert_eq!(k[0], (Kernel::Sh2, vec![Form::Quaternion, Form::Matrix]));
        assert_eq!(k[1], (Kernel::WignerD2, Kernel::WignerD2.forms().to_vec()));
        assert_eq!(k[2], (Kernel::Encode, vec![Form::DuffLower]));
        assert!(parse_kernels("sh3").unwrap_err().contains("unknown kernel"));
        assert!(parse_kernels("wigner-d2:theta-phi")
            .unwrap_err()
            .contains("has no form"));
        assert!(parse_kernels("sh2,,encode")
            .unwrap_err()
            .contains("empty item"));
    }
}
