//! Doctests for emitted functions (the `kernels!` option `examples = path`):
//! one per kernel and form, calling the function through `path` on a fixed
//! input and asserting an identity that holds for every frame, so a broken
//! kernel fails its own example.
//!
//! - `sh2`: Σ_m |₂Y₂ₘ(F)|² = 5/(4π) (the addition theorem);
//! - `wigner_d2`: D² D²† = I (unitarity);
//! - `encode`: r0 = s0, r11 = s3 and Σ_{k=1}^{10} r_k² = s1² + s2² (Eq. 8 keeps the norm);
//! - `decode`: decode ∘ encode = id at the same frame (so it also needs
//!   `path::encode_<form>`);
//! - `frame`: ω̂ = ω, and x̂, ŷ, ω̂ orthonormal and right-handed at a unit ω.

use crate::derive::Form;
use crate::kernels::{Kernel, KernelProgram};
use crate::Precision;

/// The unit direction of the direction forms (z > 0 or z < 0 as the form needs).
fn omega(form: Form) -> &'static str {
    match form {
        Form::GeodesicLower | Form::DuffLower => "[0.36, 0.48, -0.8]",
        _ => "[0.36, 0.48, 0.8]",
    }
}

/// The arguments of the frame part of a kernel in `form`: a fixed, generic
/// input (no pole, no symmetry axis; the quaternion not normalized).
fn frame_args(form: Form) -> &'static str {
    match form {
        Form::ThetaPhi => "0.7, -1.2",
        Form::Euler => "0.3, 0.7, -1.2",
        Form::Quaternion => "[1.0, 2.0, -0.5, 0.25]",
        // The columns of an exact rational rotation.
        Form::Matrix => "[[2.0 / 3.0, 2.0 / 3.0, 1.0 / 3.0], [-2.0 / 3.0, 1.0 / 3.0, 2.0 / 3.0], [1.0 / 3.0, -2.0 / 3.0, 2.0 / 3.0]]",
        Form::Upper
        | Form::GeodesicLower
        | Form::DuffLower
        | Form::ThetaPhiField
        | Form::PhiThetaField => omega(form),
        Form::Perspective => "[0.36, 0.48, 0.8], [0.0, 0.0, 1.0]",
    }
}

/// The body lines of the example of `kp` through `path`.
fn body(kp: &KernelProgram, t: &str, path: &str) -> Vec<String> {
    let f = format!("{path}::{}", kp.fn_name());
    let args = frame_args(kp.form);
    let tol = format!("let tol = 64.0 * {t}::EPSILON;");
    match kp.kernel {
        Kernel::Sh2 => vec![
            format!("let y = {f}({args});"),
            "// Σ_m |₂Y₂ₘ(F)|² = 5/(4π) for every frame F.".into(),
            format!("let sum: {t} = y.iter().map(|[re, im]| re * re + im * im).sum();"),
            tol,
            format!("assert!((sum - 5.0 / (4.0 * core::{t}::consts::PI)).abs() < tol);"),
        ],
        Kernel::WignerD2 => vec![
            format!("let d = {f}({args});"),
            "// D² is unitary: Σ_m D_am conj(D_bm) = δ_ab.".into(),
            tol,
            "for a in 0..5 {".into(),
            "    for b in 0..5 {".into(),
            format!("        let (mut re, mut im) = (0.0 as {t}, 0.0 as {t});"),
            "        for m in 0..5 {".into(),
            "            let ([p, q], [u, v]) = (d[a][m], d[b][m]);".into(),
            "            re += p * u + q * v;".into(),
            "            im += q * u - p * v;".into(),
            "        }".into(),
            "        let delta = if a == b { 1.0 } else { 0.0 };".into(),
            "        assert!((re - delta).abs() < tol && im.abs() < tol);".into(),
            "    }".into(),
            "}".into(),
        ],
        Kernel::Encode => vec![
            format!("let s: [{t}; 4] = [1.0, 0.3, -0.4, 0.2];"),
            format!("let r = {f}({args}, s);"),
            "// r0 = s0, r11 = s3, and the linear part keeps its norm s1² + s2².".into(),
            "assert_eq!((r[0], r[11]), (s[0], s[3]));".into(),
            format!("let lin: {t} = r[1..11].iter().map(|x| x * x).sum();"),
            tol,
            "assert!((lin - (s[1] * s[1] + s[2] * s[2])).abs() < tol);".into(),
        ],
        Kernel::Decode => vec![
            format!("let s: [{t}; 4] = [1.0, 0.3, -0.4, 0.2];"),
            format!("let r = {path}::encode_{}({args}, s);", kp.form.name()),
            "// decode inverts encode at the same frame.".into(),
            format!("let back = {f}({args}, r);"),
            tol,
            "assert!(back.iter().zip(s).all(|(b, s)| (b - s).abs() < tol));".into(),
        ],
        Kernel::Frame => {
            let w = omega(kp.form);
            vec![
                format!("let [x, y, w] = {f}({args});"),
                format!("assert_eq!(w, {w});"),
                format!("let dot = |a: [{t}; 3], b: [{t}; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];"),
                "let z = [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]];".into(),
                "// Orthonormal and right-handed: x̂ × ŷ = ω̂.".into(),
                tol,
                "assert!((dot(x, x) - 1.0).abs() < tol && (dot(y, y) - 1.0).abs() < tol);".into(),
                "assert!(dot(x, y).abs() < tol && dot(x, w).abs() < tol && dot(y, w).abs() < tol);".into(),
                "assert!((0..3).all(|i| (z[i] - w[i]).abs() < tol));".into(),
            ]
        }
    }
}

/// The `# Example` section (doc-comment text, lines prefixed by one space) of
/// the function of `kp` in precision `p`, called through the module path `path`.
pub fn example(kp: &KernelProgram, p: Precision, path: &str) -> String {
    let mut s = String::from("\n\n # Example\n\n ```\n");
    for line in body(kp, p.name(), path) {
        s.push(' ');
        s.push_str(&line);
        s.push('\n');
    }
    s.push_str(" ```");
    s
}

/// The kernels an example of `kernel` in `form` calls besides itself: the
/// decode example round-trips through `encode` in the same form.
pub fn needs(kernel: Kernel, form: Form) -> Option<(Kernel, Form)> {
    (kernel == Kernel::Decode).then_some((Kernel::Encode, form))
}
