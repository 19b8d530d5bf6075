//! Test inputs of every kernel and form, read at run time from the oracle vectors
//! of `tests/data/` (never at build time: the proc-macro does not need them), and
//! the f32/f64 error of each kernel program measured with [`crate::interp`].
//!
//! Error unit (as `tests/oracle.rs`): ulps of the output scale, `max |error| /
//! (ε · scale)` with scale = √(5/(4π)) for ₂Y₂ₘ and 1 otherwise, ε = 2⁻⁵² (f64)
//! or 2⁻²³ (f32). The f32 error compares the f32 evaluation with the f64 one at
//! the same f32-rounded input, so that input rounding is not counted.

use crate::derive::Form;
use crate::interp;
use crate::kernels::{Kernel, KernelProgram};
use crate::Verified;
use std::path::Path;

/// f64 budget, in ulps of the output scale (vs the oracle).
pub const BUDGET_F64: f64 = 4.0;
/// f32 budget, in f32 ulps of the output scale (vs f64 at the f32-rounded input).
pub const BUDGET_F32: f64 = 4.0;

/// The Stokes vector of the encode/decode cases (as `tests/oracle.rs`).
pub const STOKES: [f64; 4] = [0.5, 0.6, -0.8, 0.25];

/// One test input of a kernel program.
#[derive(Clone, Debug)]
pub struct Case {
    /// Case class of the oracle row (`random`, `pole`, …).
    pub class: String,
    /// Flat inputs in the order of the program's inputs (matrices row by row).
    pub input: Vec<f64>,
    /// The 50-digit oracle's outputs rounded to f64, where there is an oracle
    /// (every frame form; not the direction-plus-field forms).
    pub oracle: Option<Vec<f64>>,
}

/// Output scale of a kernel: max |₂Y₂ₘ| = √(5/(4π)); 1 for D² and S2L2 vectors.
pub fn scale(k: Kernel) -> f64 {
    match k {
        Kernel::Sh2 => (5.0 / (4.0 * std::f64::consts::PI)).sqrt(),
        _ => 1.0,
    }
}

/// An oracle row: (class, inputs, outputs).
pub type Row = (String, Vec<f64>, Vec<f64>);

/// Rows of `tests/data/{name}.csv` (`data` is `tests/data`) with `n_in` input columns.
pub fn load(data: &Path, name: &str, n_in: usize) -> Result<Vec<Row>, String> {
    let path = data.join(format!("{name}.csv"));
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut rows = Vec::new();
    for (i, l) in text.lines().enumerate() {
        if l.starts_with('#') || l.trim().is_empty() {
            continue;
        }
        let mut f = l.split(',');
        let class = f.next().unwrap_or_default().to_string();
        let nums = f
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<Vec<f64>, _>>()
            .map_err(|e| format!("{}:{}: {e}", path.display(), i + 1))?;
        if nums.len() <= n_in {
            return Err(format!("{}:{}: too few columns", path.display(), i + 1));
        }
        rows.push((class, nums[..n_in].to_vec(), nums[n_in..].to_vec()));
    }
    Ok(rows)
}

fn n_frame_inputs(form: Form) -> usize {
    crate::kernels::frame_input_names(form).len()
}

/// S2L2 of [`STOKES`] from ₂Y₂ₘ values (Eq. 8): `r = √(4π/5) conj(Y) (s1 + i s2)`.
pub fn encode_from_oracle(y: &[f64]) -> Vec<f64> {
    let k = (4.0 * std::f64::consts::PI / 5.0).sqrt();
    let (s1, s2) = (STOKES[1], STOKES[2]);
    let mut r = vec![STOKES[0]];
    for m in 0..5 {
        let (yr, yi) = (k * y[2 * m], -k * y[2 * m + 1]);
        r.extend([yr * s1 - yi * s2, yr * s2 + yi * s1]);
    }
    r.push(STOKES[3]);
    r
}

/// The cases of a kernel in a form, from the oracle files in `data`
/// (`tests/data`): the oracle rows themselves (₂Y₂ₘ, D²); for encode and
/// decode, the ₂Y₂ₘ rows with [`STOKES`] (encode, against Eq. 8 of the oracle's
/// ₂Y₂ₘ; decode of that S2L2 vector, against [`STOKES`]); for the
/// direction-plus-field forms, the directions ω̂ (third column) of the ₂Y₂ₘ
/// matrix rows on the form's hemisphere, without oracle (and for decode the
/// S2L2 vector that the f64 encode program gives for [`STOKES`]).
pub fn cases(v: &Verified, data: &Path, k: Kernel, f: Form) -> Result<Vec<Case>, String> {
    let frame = match f {
        Form::Upper | Form::GeodesicLower | Form::DuffLower => None,
        Form::ThetaPhiField | Form::PhiThetaField | Form::Perspective => {
            return sqrt_field_cases(data, f);
        }
        _ => Some(f),
    };
    let Some(frame) = frame else {
        let upper = f == Form::Upper;
        let rows = load(data, "sh2_matrix", 9)?;
        let encode = v
            .kernel(Kernel::Encode, f)
            .ok_or_else(|| format!("no encode_{}", f.name()))?;
        let mut out = Vec::new();
        for (class, x, _) in rows {
            let w = vec![x[2], x[5], x[8]];
            if w[2].is_sign_negative() == upper {
                continue;
            }
            let input = match k {
                Kernel::Sh2 | Kernel::WignerD2 | Kernel::Frame => w,
                Kernel::Encode => [w, STOKES.to_vec()].concat(),
                Kernel::Decode => {
                    let r =
                        interp::eval_f64(&encode.program, &[w.clone(), STOKES.to_vec()].concat());
                    [w, r].concat()
                }
            };
            out.push(Case {
                class,
                input,
                oracle: None,
            });
        }
        return Ok(out);
    };
    let n_in = n_frame_inputs(frame);
    let file_kernel = match k {
        Kernel::WignerD2 => Kernel::WignerD2,
        _ => Kernel::Sh2,
    };
    let rows = load(
        data,
        &format!("{}_{}", file_kernel.name(), frame.name()),
        n_in,
    )?;
    Ok(rows
        .into_iter()
        .map(|(class, x, y)| {
            let (input, oracle) = match k {
                Kernel::Sh2 | Kernel::WignerD2 | Kernel::Frame => (x, y),
                Kernel::Encode => ([x, STOKES.to_vec()].concat(), encode_from_oracle(&y)),
                Kernel::Decode => ([x, encode_from_oracle(&y)].concat(), STOKES.to_vec()),
            };
            Case {
                class,
                input,
                oracle: Some(oracle),
            }
        })
        .collect())
}

/// The cases of a kernel in a form from its own 50-digit oracle file,
/// `tests/data/KERNEL_FORM.csv` (`tests/reference/oracle.py` for ₂Y₂ₘ and D²,
/// `oracle_kernels.py` for encode, decode and the frame kernels): inputs in the
/// program's order (matrices row by row, then the second input), the oracle's
/// outputs in the program's output order. An error when the file is missing.
pub fn oracle_cases(data: &Path, k: Kernel, f: Form) -> Result<Vec<Case>, String> {
    let n_in = crate::kernels::input_names(k, f).len();
    let rows = load(data, &format!("{}_{}", k.name(), f.name()), n_in)?;
    Ok(rows
        .into_iter()
        .map(|(class, input, y)| Case {
            class,
            input,
            oracle: Some(y),
        })
        .collect())
}

/// Whether a form's frame input is a direction ω (taken as given, not normalized).
pub fn is_direction(f: Form) -> bool {
    Form::FIELDS.contains(&f) || Form::SQRT_FIELDS.contains(&f)
}

/// `|ω|² − 1` of a direction input (the first three of `x`), with the squares
/// split exactly (`fma`), so that a defect of one ulp is seen.
pub fn unit_defect(x: &[f64]) -> f64 {
    let (mut hi, mut lo) = (-1.0_f64, 0.0_f64);
    for &c in &x[..3] {
        let p = c * c;
        lo += c.mul_add(c, -p);
        let s = hi + p;
        // Two-sum: the rounding error of hi + p, exactly.
        let bp = s - hi;
        lo += (hi - (s - bp)) + (p - bp);
        hi = s;
    }
    hi + lo
}

/// Directions whose `abs(|ω|² − 1)` is above this are measured beyond
/// [`off_unit_allowance`]; below it (the rounding of a unit vector) in plain ulps.
pub const ROUNDING_DEFECT: f64 = 4.0 * f64::EPSILON;

/// The allowance per unit of `abs(|ω|² − 1)`: the kernels take ω as given
/// (documented: "ω is not normalized") and the oracle is the field at ω/|ω|, so the
/// two differ by O(η). Under ω → λω the upper quaternion (1 + z, −y, x, 0) turns by
/// √((1 − z)/(1 + z)) δλ ≤ δλ = η/2 rad, and ₂Y₂ₘ, D² and the S2L2 vectors of unit
/// Stokes inputs change by at most 2 per radian, so 4 bounds the first order with room;
/// `tests/oracle.rs` checks the measured sensitivity against it.
pub const OFF_UNIT_PER_ETA: f64 = 4.0;

/// The absolute error allowed beyond the budget for a direction with defect `eta`:
/// [`OFF_UNIT_PER_ETA`] times the part of `abs(eta)` above [`ROUNDING_DEFECT`] (0 for
/// a unit vector rounded to f64, and continuous in `eta`).
pub fn off_unit_allowance(eta: f64) -> f64 {
    OFF_UNIT_PER_ETA * (eta.abs() - ROUNDING_DEFECT).max(0.0)
}

/// The kernels' known limits, listed with their reasons rather than hidden: where
/// an intermediate square of a direction-form kernel leaves the normal range of a
/// precision (`min`: its smallest normal number) while the field is defined (the
/// `oracle` row is not NaN), so that the kernel loses accuracy or returns NaN. `x`
/// is the case's input (ω first, in the precision's values). `None` elsewhere.
pub fn exemption(k: Kernel, f: Form, x: &[f64], min: f64, oracle: &[f64]) -> Option<&'static str> {
    if !is_direction(f) || oracle.iter().any(|v| v.is_nan()) {
        return None;
    }
    let r2 = x[0] * x[0] + x[1] * x[1];
    match f {
        // (q·q)² ≈ 16ρ⁴ (₂Y₂ₘ-based kernels) and q·q ≈ 4ρ² (frame) next to the south pole.
        Form::GeodesicLower
            if (k == Kernel::Frame && 4.0 * r2 < min)
                || (k != Kernel::Frame && 16.0 * r2 * r2 < min) =>
        {
            Some("geodesic lower branch: q·q or (q·q)² underflows next to the south pole")
        }
        Form::ThetaPhiField | Form::PhiThetaField if 2.0 * r2 < min => {
            Some("θφ/φθ fields: x² + y² below the normal range next to a pole")
        }
        Form::Perspective => {
            let (w, u) = (&x[..3], &x[3..6]);
            let c = [
                u[1] * w[2] - u[2] * w[1],
                u[2] * w[0] - u[0] * w[2],
                u[0] * w[1] - u[1] * w[0],
            ];
            let n2: f64 = c.iter().map(|v| v * v).sum();
            (2.0 * n2 < min)
                .then_some("perspective: |u × ω|² below the normal range (u nearly ∥ ω)")
        }
        _ => None,
    }
}

/// The cases of the square-root frame kernels: every direction ω̂ of the ₂Y₂ₘ
/// matrix rows (both hemispheres) except the field's singular set (the poles;
/// ω ∥ u), with the up vectors ẑ, ŷ and (0.3, −0.5, 0.8) in turn for the
/// perspective field.
fn sqrt_field_cases(data: &Path, f: Form) -> Result<Vec<Case>, String> {
    const UPS: [[f64; 3]; 3] = [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [0.3, -0.5, 0.8]];
    let rows = load(data, "sh2_matrix", 9)?;
    let mut out = Vec::new();
    for (i, (class, x, _)) in rows.into_iter().enumerate() {
        let w = vec![x[2], x[5], x[8]];
        let input = if f == Form::Perspective {
            let u = UPS[i % 3];
            let c = [
                u[1] * w[2] - u[2] * w[1],
                u[2] * w[0] - u[0] * w[2],
                u[0] * w[1] - u[1] * w[0],
            ];
            if c.iter().map(|e| e * e).sum::<f64>() < 1e-24 {
                continue;
            }
            [w, u.to_vec()].concat()
        } else {
            if w[0] * w[0] + w[1] * w[1] < 1e-24 {
                continue;
            }
            w
        };
        out.push(Case {
            class,
            input,
            oracle: None,
        });
    }
    Ok(out)
}

/// Error of a computed number against its reference, in units of `unit` (> 0):
/// `|computed − reference| / unit` where both are finite; 0 where they are the
/// same non-finite value (both NaN, or the same infinity); `+∞` otherwise (NaN or
/// ±∞ where the reference is finite, a finite number where the reference is NaN
/// or ±∞, NaN against ±∞). Never NaN, so a NaN output cannot score as no error.
pub fn err(computed: f64, reference: f64, unit: f64) -> f64 {
    if computed.is_finite() && reference.is_finite() {
        (computed - reference).abs() / unit
    } else if computed == reference || (computed.is_nan() && reference.is_nan()) {
        0.0
    } else {
        f64::INFINITY
    }
}

/// The larger of two errors; NaN if either is NaN (`f64::max` would drop it).
pub fn worst(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// Max [`err`] over the components (0 for none); the lengths must agree.
pub fn max_err(computed: &[f64], reference: &[f64], unit: f64) -> f64 {
    assert_eq!(
        computed.len(),
        reference.len(),
        "s2l2-codegen: output lengths differ"
    );
    computed
        .iter()
        .zip(reference)
        .map(|(&c, &r)| err(c, r, unit))
        .fold(0.0, worst)
}

/// The measured error of one kernel program.
#[derive(Clone, Debug)]
pub struct Measured {
    /// `sh2_quaternion`, …
    pub name: String,
    /// Which kernel.
    pub kernel: Kernel,
    /// Which form.
    pub form: Form,
    /// Number of cases.
    pub rows: usize,
    /// Max f64 error vs the oracle, ulps of scale (`None`: no oracle for the form).
    pub f64_ulps: Option<f64>,
    /// Max f32 error vs f64 at the f32-rounded input, f32 ulps of scale.
    pub f32_ulps: f64,
    /// Cases skipped for the f32 error because the f64 value at the rounded
    /// input is not finite (the rounded input left the domain: a subnormal
    /// quaternion rounded to 0, or the geodesic field's south pole).
    pub f32_skipped: usize,
    /// Cases where f64 is finite but f32 is not: the f32 range was left (only
    /// allowed by [`f32_underflow_allowed`]); not counted in `f32_ulps`.
    pub f32_nonfinite: usize,
}

/// Whether a form may leave the f32 range inside its domain: the geodesic
/// field's lower branch, whose quaternion `(x² + y², −y(1 − z), x(1 − z), 0)`
/// has magnitude ≈ 2ρ (ρ = |(x, y)|, the angle to the south pole, the field's
/// singular point), so that `(q·q)² ≈ 16ρ⁴` underflows f32 for ρ ≲ 2·10⁻¹⁰.
pub fn f32_underflow_allowed(f: Form) -> bool {
    f == Form::GeodesicLower
}

/// The f32 error of a program on `cases`: `(max ulps, skipped, non-finite)`
/// (see [`Measured`]).
pub fn f32_error(kp: &KernelProgram, cases: &[Case]) -> (f64, usize, usize) {
    let rows = cases.iter().map(|c| {
        let x32: Vec<f64> = c.input.iter().map(|&x| x as f32 as f64).collect();
        (
            interp::eval_f32(&kp.program, &x32),
            interp::eval_f64(&kp.program, &x32),
        )
    });
    f32_ulps(scale(kp.kernel), rows)
}

/// The f32 metric of [`f32_error`] on `(f32 output, f64 output at the same
/// f32-rounded input)` rows of a kernel of output scale `scale`: rows whose f64
/// output is not finite are skipped, rows whose f32 output is not (with a finite
/// f64 one) are counted as non-finite, the others give the max [`max_err`] in f32
/// ulps of `scale`.
pub fn f32_ulps(
    scale: f64,
    rows: impl IntoIterator<Item = (Vec<f64>, Vec<f64>)>,
) -> (f64, usize, usize) {
    let mut ulps: f64 = 0.0;
    let (mut skipped, mut nonfinite) = (0, 0);
    for (got, want) in rows {
        if !want.iter().all(|x| x.is_finite()) {
            skipped += 1;
        } else if !got.iter().all(|x| x.is_finite()) {
            nonfinite += 1;
        } else {
            ulps = worst(ulps, max_err(&got, &want, f32::EPSILON as f64 * scale));
        }
    }
    (ulps, skipped, nonfinite)
}

/// The f64 metric of [`measure_program`] on `(output, oracle)` rows of a kernel of
/// output scale `scale`: the max [`max_err`] in ulps of `scale`, `None` without
/// rows (a form without oracle).
pub fn f64_ulps(scale: f64, rows: impl IntoIterator<Item = (Vec<f64>, Vec<f64>)>) -> Option<f64> {
    rows.into_iter()
        .map(|(got, want)| max_err(&got, &want, f64::EPSILON * scale))
        .reduce(worst)
}

/// Measures every kernel program of `v` on the oracle vectors in `data`
/// (`tests/data`).
pub fn measure(v: &Verified, data: &Path) -> Result<Vec<Measured>, String> {
    v.kernels
        .iter()
        .map(|kp| measure_program(v, data, kp))
        .collect()
}

/// Measures one kernel program (of `v` or a candidate built beside it) on the
/// oracle vectors in `data`.
pub fn measure_program(v: &Verified, data: &Path, kp: &KernelProgram) -> Result<Measured, String> {
    let cases = cases(v, data, kp.kernel, kp.form)?;
    let f64_ulps = f64_ulps(
        scale(kp.kernel),
        cases.iter().filter_map(|c| {
            let o = c.oracle.clone()?;
            Some((interp::eval_f64(&kp.program, &c.input), o))
        }),
    );
    let (f32_ulps, f32_skipped, f32_nonfinite) = f32_error(kp, &cases);
    Ok(Measured {
        name: kp.fn_name(),
        kernel: kp.kernel,
        form: kp.form,
        rows: cases.len(),
        f64_ulps,
        f32_ulps,
        f32_skipped,
        f32_nonfinite,
    })
}

/// Whether a measurement is within the f32 and f64 budgets.
pub fn within_budget(m: &Measured) -> bool {
    m.f32_ulps <= BUDGET_F32
        && m.f64_ulps.is_none_or(|e| e <= BUDGET_F64)
        && (m.f32_nonfinite == 0 || f32_underflow_allowed(m.form))
}

/// The measurements over budget, as messages.
pub fn over_budget(m: &[Measured]) -> Vec<String> {
    m.iter()
        .filter(|m| !within_budget(m))
        .map(|m| {
            format!(
                "{}: f64 {} ulps (budget {BUDGET_F64}), f32 {:.2} ulps (budget {BUDGET_F32}), {} f32 non-finite",
                m.name,
                m.f64_ulps.map_or("-".into(), |e| format!("{e:.2}")),
                m.f32_ulps,
                m.f32_nonfinite
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The f64 ₂Y₂ₘ quaternion oracle rows as `(output, oracle)` pairs with the
    /// output equal to the oracle, so that only the mutation scores.
    fn exact_rows() -> Vec<(Vec<f64>, Vec<f64>)> {
        let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data");
        let rows = load(&data, "sh2_quaternion", 4).unwrap();
        assert!(rows.len() > 10);
        rows.into_iter().map(|(_, _, y)| (y.clone(), y)).collect()
    }

    /// Whether the harness (`within_budget` on the f64 and f32 metrics) passes
    /// rows, used as both the f64 rows against the oracle and the f32 rows
    /// against f64, one at a time.
    fn passes(rows: &[(Vec<f64>, Vec<f64>)], f64_rows: bool) -> bool {
        let s = scale(Kernel::Sh2);
        let exact = exact_rows();
        let (r64, r32) = if f64_rows {
            (rows, &exact[..])
        } else {
            (&exact[..], rows)
        };
        let (f32_ulps, f32_skipped, f32_nonfinite) = f32_ulps(s, r32.iter().cloned());
        within_budget(&Measured {
            name: "sh2_quaternion".into(),
            kernel: Kernel::Sh2,
            form: Form::Quaternion,
            rows: rows.len(),
            f64_ulps: f64_ulps(s, r64.iter().cloned()),
            f32_ulps,
            f32_skipped,
            f32_nonfinite,
        })
    }

    /// `exact_rows` with component 3 of row 5 replaced by `f(oracle, unit)`
    /// (`unit`: one ulp of the output scale in the precision of the check).
    fn mutated(f: impl Fn(f64, f64) -> f64, unit: f64) -> Vec<(Vec<f64>, Vec<f64>)> {
        let mut rows = exact_rows();
        let y = rows[5].1[3];
        rows[5].0[3] = f(y, unit * scale(Kernel::Sh2));
        rows
    }

    #[test]
    fn the_budget_check_fails_on_one_nan_or_10_ulps_row() {
        for (f64_rows, unit) in [(true, f64::EPSILON), (false, f32::EPSILON as f64)] {
            assert!(passes(&exact_rows(), f64_rows));
            assert!(passes(&mutated(|y, u| y + 2.0 * u, unit), f64_rows));
            assert!(!passes(&mutated(|y, u| y + 10.0 * u, unit), f64_rows));
            assert!(!passes(&mutated(|y, u| y - 10.0 * u, unit), f64_rows));
            assert!(!passes(&mutated(|_, _| f64::NAN, unit), f64_rows));
        }
        // An infinite f64 output is an infinite error.
        assert!(!passes(&mutated(|_, _| f64::INFINITY, f64::EPSILON), true));
    }

    #[test]
    fn err_is_infinite_where_exactly_one_side_is_not_finite() {
        let (nan, inf) = (f64::NAN, f64::INFINITY);
        assert_eq!(err(1.5, 1.0, 0.25), 2.0);
        assert_eq!(err(nan, nan, 1.0), 0.0);
        assert_eq!(err(inf, inf, 1.0), 0.0);
        assert_eq!(err(-inf, -inf, 1.0), 0.0);
        for (c, r) in [
            (nan, 1.0),
            (1.0, nan),
            (inf, 1.0),
            (1.0, -inf),
            (inf, -inf),
            (nan, inf),
            (-inf, nan),
        ] {
            assert_eq!(err(c, r, 1.0), inf, "{c} vs {r}");
        }
        assert!(worst(nan, 1.0).is_nan() && worst(1.0, nan).is_nan());
        assert_eq!(worst(1.0, 2.0), 2.0);
        assert_eq!(max_err(&[1.0, nan, 1.0], &[1.0, 0.0, 1.0], 1.0), inf);
        assert_eq!(max_err(&[], &[], 1.0), 0.0);
    }
}
