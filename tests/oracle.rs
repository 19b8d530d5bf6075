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

#[derive(Default)]
struct Measured {
    rows: usize,
    f64_ulps: f64,
    f32_ulps: f64,
}

impl Measured {
    /// Adds one row's `(f64, f32)` errors (NaN-propagating max).
    fn add(&mut self, (e64, e32): (f64, f64)) {
        self.rows += 1;
        self.f64_ulps = worst(self.f64_ulps, e64);
        self.f32_ulps = worst(self.f32_ulps, e32);
    }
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

/// A kernel's outputs on one input: f64 at the input, f32 at the f32-rounded
/// input, and f64 at that rounded input (the f32 reference).
struct Outputs {
    f64: Vec<f64>,
    f32: Vec<f64>,
    f64_at_f32: Vec<f64>,
}

fn evaluate(kernel: &str, form: &str, input: &[f64]) -> Outputs {
    let x32: Vec<f32> = input.iter().map(|&x| x as f32).collect();
    Outputs {
        f64: eval_f64(kernel, form, input),
        f32: eval_f32(kernel, form, &x32)
            .into_iter()
            .map(f64::from)
            .collect(),
        f64_at_f32: eval_f64(
            kernel,
            form,
            &x32.iter().map(|&x| f64::from(x)).collect::<Vec<_>>(),
        ),
    }
}

/// The `(f64, f32)` errors of one case in ulps of the output scale: f64 against
/// the oracle, f32 against f64 at the f32-rounded input. Where that reference is
/// not finite (the rounded input left the domain, e.g. a subnormal quaternion
/// rounded to 0) f32 must give the same non-finite values (`common::err`).
fn errors(kernel: &str, oracle: &[f64], o: &Outputs) -> (f64, f64) {
    let s = scale(kernel);
    (
        max_err(&o.f64, oracle, f64::EPSILON * s),
        max_err(&o.f32, &o.f64_at_f32, f32::EPSILON as f64 * s),
    )
}

type Measurements = BTreeMap<(String, String, String), Measured>;

fn measure() -> Measurements {
    let mut out = Measurements::new();
    for (file, file_kernel, form) in FILES {
        for row in load(file) {
            for (kernel, input, oracle) in cases(file_kernel, &row) {
                let e = errors(kernel, &oracle, &evaluate(kernel, form, &input));
                assert!(
                    e.0.is_finite(),
                    "{file} {}: non-finite f64 error for {input:?}",
                    row.class,
                );
                out.entry((kernel.to_string(), form.to_string(), row.class.clone()))
                    .or_default()
                    .add(e);
            }
        }
    }
    out
}

/// The classes over budget, as messages.
fn over_budget(m: &Measurements) -> Vec<String> {
    m.iter()
        // Written so that a NaN error is over budget.
        .filter(|(_, v)| {
            let within = v.f64_ulps <= BUDGET_F64 && v.f32_ulps <= BUDGET_F32;
            !within
        })
        .map(|((k, f, c), v)| {
            format!(
                "{k}/{f}/{c}: f64 {:.2} ulps, f32 {:.2} ulps",
                v.f64_ulps, v.f32_ulps
            )
        })
        .collect()
}

#[test]
fn kernels_match_the_oracle_within_budget() {
    let m = measure();
    let failures = over_budget(&m);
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

/// A named change of one row's outputs.
type Mutation = (&'static str, fn(&mut Outputs));

/// The budget check fails when one row of one class has a NaN or ±∞ output, or
/// one output 10 ulps (of the output scale) off, in f64 or in f32; and when the
/// f32 kernel is finite where its f64 reference is not.
#[test]
fn the_budget_check_fails_on_one_nan_or_one_row_10_ulps_off() {
    let (kernel, form) = ("wigner_d2", "quaternion");
    let rows = load("wigner_d2_quaternion");
    let mutations: [Mutation; 7] = [
        ("none", |_| {}),
        ("f64 NaN", |o| o.f64[7] = f64::NAN),
        ("f64 +inf", |o| o.f64[7] = f64::INFINITY),
        ("f64 10 ulps", |o| o.f64[7] += 10.0 * f64::EPSILON),
        ("f32 NaN", |o| o.f32[7] = f64::NAN),
        ("f32 10 ulps", |o| o.f32[7] += 10.0 * f32::EPSILON as f64),
        ("f32 finite, f64 NaN", |o| o.f64_at_f32[7] = f64::NAN),
    ];
    for (name, mutate) in mutations {
        let mut m = Measurements::new();
        for (i, row) in rows.iter().enumerate() {
            let mut o = evaluate(kernel, form, &row.input);
            if i == 3 {
                mutate(&mut o);
            }
            m.entry((kernel.into(), form.into(), row.class.clone()))
                .or_default()
                .add(errors(kernel, &row.output, &o));
        }
        assert_eq!(over_budget(&m).is_empty(), name == "none", "{name}");
    }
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
        let d = |a: &[f64], b: &[f64]| max_err(a, b, 1.0);
        inv[0] = worst(
            inv[0],
            d(&decode_quaternion(q, encode_quaternion(q, s)), &s),
        );
        fi[0] = worst(
            fi[0],
            d(&encode_quaternion(q_rot, s_rot), &encode_quaternion(q, s)),
        );
        let d0 = distance(&encode_quaternion(q, s), &encode_quaternion(p, t));
        let d1 = distance(&encode_quaternion(r * q, s), &encode_quaternion(r * p, t));
        ri[0] = worst(ri[0], err(d0, d1, 1.0));
        // f32 (inputs rounded to f32 first; errors measured in f64)
        let (q32, p32, r32, qr32) = (q.as_quat(), p.as_quat(), r.as_quat(), q_rot.as_quat());
        let f = |a: [f64; 4]| a.map(|x| x as f32);
        let (s32, t32, sr32) = (f(s), f(t), f(s_rot));
        let up = |a: &[f32]| a.iter().map(|&x| x as f64).collect::<Vec<_>>();
        let s32d = up(&s32);
        inv[1] = worst(
            inv[1],
            d(
                &up(&decode_quaternion(q32, encode_quaternion(q32, s32))),
                &s32d,
            ),
        );
        fi[1] = worst(
            fi[1],
            d(
                &up(&encode_quaternion(qr32, sr32)),
                &up(&encode_quaternion(q32, s32)),
            ),
        );
        let e0 = distance(&encode_quaternion(q32, s32), &encode_quaternion(p32, t32)) as f64;
        let e1 = distance(
            &encode_quaternion(r32 * q32, s32),
            &encode_quaternion(r32 * p32, t32),
        ) as f64;
        ri[1] = worst(ri[1], err(e0, e1, 1.0));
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

fn write_accuracy(m: &Measurements, props: &[(&str, f64, f64)]) {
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
        w.0 = common::worst(w.0, v.f64_ulps);
        w.1 = common::worst(w.1, v.f32_ulps);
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
