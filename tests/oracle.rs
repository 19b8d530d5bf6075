//! Every kernel, form and precision against the independent 50-digit oracle
//! (`tests/reference/oracle.py`: Goldberg's and Wigner's general sums with mpmath).
//!
//! Error unit: ulps of the output scale (max |₂Y₂ₘ| = √(5/(4π)), max |D| = 1),
//! i.e. `max |kernel − oracle| / (ε · scale)` with ε = 2⁻⁵² (f64) or 2⁻²³ (f32).
//! f32 is compared with the f64 kernel evaluated at the same (f32-rounded) input,
//! so that input rounding — which for a 1e15 rad angle is ~10⁸ rad — is not
//! counted as kernel error; the f64 kernel is itself within its budget of the oracle.
//!
//! `S2L2_WRITE_ACCURACY=1 cargo test --release --test oracle` rewrites
//! `docs/accuracy.md` from the same measurements.

mod common;
use common::*;
use std::collections::BTreeMap;

// The budgets, the encode/decode Stokes vector and Eq. 8 on oracle values are the
// generator's (`s2l2_codegen::accuracy`), so that docs/kernels and this test agree.
use s2l2_codegen::accuracy::{encode_from_oracle, BUDGET_F32, BUDGET_F64, STOKES};

struct Measured {
    rows: usize,
    f64_ulps: f64,
    f32_ulps: f64,
}

/// The (kernel, inputs, oracle outputs) cases of one oracle row: the row itself,
/// and for ₂Y₂ₘ rows also encode (against Eq. 8 applied to the oracle ₂Y₂ₘ) and
/// decode (of that S2L2 vector, against `STOKES`).
fn cases(kernel: &'static str, row: &Row) -> Vec<(&'static str, Vec<f64>, Vec<f64>)> {
    let mut v = vec![(kernel, row.input.clone(), row.output.clone())];
    if kernel == "sh2" {
        let r = encode_from_oracle(&row.output);
        let mut enc_in = row.input.clone();
        enc_in.extend(STOKES);
        let mut dec_in = row.input.clone();
        dec_in.extend(&r);
        v.push(("encode", enc_in, r));
        v.push(("decode", dec_in, STOKES.to_vec()));
    }
    v
}

fn measure() -> BTreeMap<(String, String, String), Measured> {
    let mut out = BTreeMap::new();
    for (file, file_kernel, form) in FILES {
        for row0 in load(file) {
            for (kernel, input, output) in cases(file_kernel, &row0) {
                let row = Row {
                    class: row0.class.clone(),
                    input,
                    output,
                };
                let s = scale(kernel);
                let got = eval_f64(kernel, form, &row.input);
                let e64 = max_abs_diff(&got, &row.output) / (f64::EPSILON * s);
                let x32: Vec<f32> = row.input.iter().map(|&x| x as f32).collect();
                let got32: Vec<f64> = eval_f32(kernel, form, &x32)
                    .into_iter()
                    .map(f64::from)
                    .collect();
                let ref64 = eval_f64(
                    kernel,
                    form,
                    &x32.iter().map(|&x| f64::from(x)).collect::<Vec<_>>(),
                );
                let e32 = if ref64.iter().all(|x| x.is_finite()) {
                    max_abs_diff(&got32, &ref64) / (f32::EPSILON as f64 * s)
                } else {
                    0.0 // the f32-rounded input left the domain (e.g. a subnormal quaternion rounded to 0)
                };
                let m = out
                    .entry((kernel.to_string(), form.to_string(), row.class.clone()))
                    .or_insert(Measured {
                        rows: 0,
                        f64_ulps: 0.0,
                        f32_ulps: 0.0,
                    });
                m.rows += 1;
                assert!(
                    e64.is_finite(),
                    "{file} {}: non-finite f64 error for {:?}",
                    row.class,
                    row.input
                );
                m.f64_ulps = m.f64_ulps.max(e64);
                m.f32_ulps = m.f32_ulps.max(e32);
            }
        }
    }
    out
}

#[test]
fn kernels_match_the_oracle_within_budget() {
    let m = measure();
    let mut failures = Vec::new();
    for ((k, f, c), v) in &m {
        if v.f64_ulps > BUDGET_F64 || v.f32_ulps > BUDGET_F32 {
            failures.push(format!(
                "{k}/{f}/{c}: f64 {:.2} ulps, f32 {:.2} ulps",
                v.f64_ulps, v.f32_ulps
            ));
        }
    }
    let props = s2l2_properties();
    for (name, e64, e32) in &props {
        assert!(
            *e64 < 4e-15 && *e32 < 4e-6,
            "{name}: f64 {e64:e}, f32 {e32:e}"
        );
    }
    if std::env::var_os("S2L2_WRITE_ACCURACY").is_some() {
        write_accuracy(&m, &props);
    }
    assert!(failures.is_empty(), "over budget:\n{}", failures.join("\n"));
}

/// Max absolute errors (f64, f32) of the S2L2 properties on 20 000 random cases:
/// decode ∘ encode = id, frame independence (the same light in frames F and
/// F R_z(ψ)), and rotation invariance of d_S2L2.
fn s2l2_properties() -> Vec<(&'static str, f64, f64)> {
    use glam::DQuat;
    use s2l2::representation::{decode_quaternion, distance, encode_quaternion};
    let mut rng = common::Rng(20261213);
    let (mut inv, mut fi, mut ri) = ([0.0_f64; 2], [0.0_f64; 2], [0.0_f64; 2]);
    for _ in 0..20_000 {
        let (q, p, r) = (rng.quat(), rng.quat(), rng.quat());
        let s = [rng.next(), rng.next(), rng.next(), rng.next()];
        let t = [rng.next(), rng.next(), rng.next(), rng.next()];
        let psi = 4.0 * rng.next();
        let (c, sn) = ((2.0 * psi).cos(), (2.0 * psi).sin());
        let s_rot = [s[0], c * s[1] + sn * s[2], c * s[2] - sn * s[1], s[3]];
        let q_rot = q * DQuat::from_rotation_z(psi);
        // f64
        let d = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
        };
        inv[0] = inv[0].max(d(&decode_quaternion(q, encode_quaternion(q, s)), &s));
        fi[0] = fi[0].max(d(
            &encode_quaternion(q_rot, s_rot),
            &encode_quaternion(q, s),
        ));
        let d0 = distance(&encode_quaternion(q, s), &encode_quaternion(p, t));
        let d1 = distance(&encode_quaternion(r * q, s), &encode_quaternion(r * p, t));
        ri[0] = ri[0].max((d0 - d1).abs());
        // f32 (inputs rounded to f32 first; errors measured in f64)
        let (q32, p32, r32, qr32) = (q.as_quat(), p.as_quat(), r.as_quat(), q_rot.as_quat());
        let f = |a: [f64; 4]| a.map(|x| x as f32);
        let (s32, t32, sr32) = (f(s), f(t), f(s_rot));
        let up = |a: &[f32]| a.iter().map(|&x| x as f64).collect::<Vec<_>>();
        let s32d = up(&s32);
        inv[1] = inv[1].max(d(
            &up(&decode_quaternion(q32, encode_quaternion(q32, s32))),
            &s32d,
        ));
        fi[1] = fi[1].max(d(
            &up(&encode_quaternion(qr32, sr32)),
            &up(&encode_quaternion(q32, s32)),
        ));
        let e0 = distance(&encode_quaternion(q32, s32), &encode_quaternion(p32, t32)) as f64;
        let e1 = distance(
            &encode_quaternion(r32 * q32, s32),
            &encode_quaternion(r32 * p32, t32),
        ) as f64;
        ri[1] = ri[1].max((e0 - e1).abs());
    }
    vec![
        ("decode ∘ encode = id (Eq. 18)", inv[0], inv[1]),
        (
            "frame independence: S2L2 in F and in F R_z(ψ)",
            fi[0],
            fi[1],
        ),
        (
            "rotation invariance: abs(d_S2L2(Rs, Rt) − d_S2L2(s, t))",
            ri[0],
            ri[1],
        ),
    ]
}

fn write_accuracy(m: &BTreeMap<(String, String, String), Measured>, props: &[(&str, f64, f64)]) {
    let mut s = String::from(
        "# Accuracy\n\n\
         Generated by `S2L2_WRITE_ACCURACY=1 cargo test --release --test oracle` (do not edit by hand).\n\n\
         Each kernel and form against the independent oracle of `tests/reference/oracle.py` (Goldberg's and \
         Wigner's general sums evaluated with mpmath at 50 digits, vectors in `tests/data/`). Errors are the \
         maximum absolute error over the class, in ulps of the output scale: `max |error| / (ε · scale)` with \
         scale = √(5/(4π)) for ₂Y₂ₘ and 1 for D² and for S2L2 vectors (encode, decode), ε = 2⁻⁵² (f64) or 2⁻²³ (f32). \
         Encode is compared with Eq. (8) applied (in f64) to the oracle's ₂Y₂ₘ for the Stokes vector \
         (0.5, 0.6, −0.8, 0.25), and decode of that S2L2 vector with the Stokes vector itself. The f32 column compares the \
         f32 kernel with the f64 kernel at the same f32-rounded input, so input rounding is not counted.\n\n\
         Budgets (enforced by the test): f64 ≤ 4 ulps, f32 ≤ 4 ulps.\n\n",
    );
    s.push_str("| kernel | form | class | rows | f64 (ulps) | f32 (ulps) |\n|---|---|---|---:|---:|---:|\n");
    let mut worst: BTreeMap<(String, String), (f64, f64)> = BTreeMap::new();
    for ((k, f, c), v) in m {
        s.push_str(&format!(
            "| {k} | {f} | {c} | {} | {:.2} | {:.2} |\n",
            v.rows, v.f64_ulps, v.f32_ulps
        ));
        let w = worst.entry((k.clone(), f.clone())).or_insert((0.0, 0.0));
        w.0 = w.0.max(v.f64_ulps);
        w.1 = w.1.max(v.f32_ulps);
    }
    s.push_str("\n## Worst case per kernel and form\n\n| kernel | form | f64 (ulps) | f32 (ulps) |\n|---|---|---:|---:|\n");
    for ((k, f), (a, b)) in worst {
        s.push_str(&format!("| {k} | {f} | {a:.2} | {b:.2} |\n"));
    }
    s.push_str(
        "\n## S2L2 properties\n\nMaximum absolute error over 20 000 random cases (unit quaternions, Stokes components \
         in [−1, 1), ψ in [−4, 4); f32 cases use the same inputs rounded to f32, errors measured in f64). \
         The frame-independence case writes the same light in F and in F R_z(ψ) (the Stokes numbers rotated \
         by Eq. 2 in f64 before rounding), so its f32 error includes that input rounding.\n\n\
         | property | f64 | f32 |\n|---|---:|---:|\n",
    );
    for (name, a, b) in props {
        s.push_str(&format!("| {name} | {a:.2e} | {b:.2e} |\n"));
    }
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/accuracy.md");
    std::fs::write(path, s).unwrap();
}
