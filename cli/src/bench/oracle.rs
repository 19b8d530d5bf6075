//! The reference values of `s2l2 bench`'s error column, from the 50-digit oracle
//! files in `tests/data` (`tests/reference/oracle.py`: Goldberg's and Wigner's
//! general sums in mpmath, not the closed forms under test).
//!
//! - `sh2`, `wigner_d2` in the four frame forms: the oracle rows themselves.
//! - `encode`/`decode` in those forms: Eq. 8 applied to the oracle ₂Y₂ₘ rows of
//!   the same form (`r = √(4π/5) conj(Y) (s1 + i s2)`, for the fixed Stokes vector
//!   [`STOKES`]), and decoding that `r` back to [`STOKES`].
//! - The direction forms and frame fields: the θφ oracle rows (θ, φ), at
//!   ω = (sin θ cos φ, sin θ sin φ, cos θ); the field's frame at ω is the θφ frame
//!   turned by ψ about ω, with ψ = −φ for the geodesic field (and Duff's, z ≥ 0), and
//!   for Duff's field at z < 0 the frame of the unit quaternion
//!   (−cos(θ/2) sin φ, sin(θ/2), 0, cos(θ/2) cos φ) (`docs/derivations.md`), so
//!   `₂Y₂ₘ(F) = ₂Y₂ₘ(θ, φ) e^{−2iψ}`; frames are compared with these analytic
//!   frames. These references are computed in f64 from the oracle values (a few
//!   f64 ulps). Rows at a field's singular points are skipped (θφ field at the
//!   poles, geodesic within 1e−9 rad of the south pole), and for the θφ frames
//!   the rows with sin θ < 0 (whose θφ frame is that of (−θ, φ + π)).
//!
//! f32 kernels are compared with the f64 batch kernel at the same f32-rounded
//! inputs (as `tests/oracle.rs` does), so that input rounding is not counted as
//! kernel error; the f64 kernels are within a few f64 ulps of the oracle.

use super::cases::{Case, Input, Reference, Second};
// Eq. 8 from ₂Y₂ₘ (10 numbers, re/im for m = −2…2) for [`STOKES`].
use s2l2::FrameField;
use s2l2_codegen::accuracy::encode_from_oracle as encode_from_y;

/// The Stokes vector of the encode/decode rows (that of `tests/oracle.rs`).
pub use s2l2_codegen::accuracy::STOKES;

/// One reference row: inputs `a` (frame, in the case's layout order), `b`, and the
/// expected output.
pub struct Row {
    /// Frame input.
    pub a: Vec<f64>,
    /// Second input.
    pub b: Vec<f64>,
    /// Expected output.
    pub out: Vec<f64>,
}

fn data_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data")
}

/// `(input, output)` numbers of one oracle row.
type Numbers = (Vec<f64>, Vec<f64>);

/// `(input, output)` rows of `tests/data/NAME.csv` with `n_in` input columns
/// (the generator's oracle reader, without the case class).
fn load(name: &str, n_in: usize) -> Result<Vec<Numbers>, String> {
    let rows = s2l2_codegen::accuracy::load(&data_dir(), name, n_in)?;
    Ok(rows.into_iter().map(|(_, x, y)| (x, y)).collect())
}

fn form_file(input: Input) -> (&'static str, usize) {
    match input {
        Input::ThetaPhi => ("theta_phi", 2),
        Input::Euler => ("euler", 3),
        Input::Quaternion => ("quaternion", 4),
        Input::Matrix => ("matrix", 9),
        _ => ("theta_phi", 2),
    }
}

/// Row-major F (the oracle files) → column by column (the batch layout).
fn to_columns(m: &[f64]) -> Vec<f64> {
    (0..9).map(|i| m[3 * (i % 3) + i / 3]).collect()
}

type M3 = [[f64; 3]; 3];

/// Columns of R(q) for a unit quaternion (scalar first).
pub(super) fn quat_columns(q: [f64; 4]) -> M3 {
    let [w, x, y, z] = q;
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y + w * z),
            2.0 * (x * z - w * y),
        ],
        [
            2.0 * (x * y - w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z + w * x),
        ],
        [
            2.0 * (x * z + w * y),
            2.0 * (y * z - w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// Columns of R_z(φ) R_y(θ) R_z(ψ).
fn euler_columns(phi: f64, theta: f64, psi: f64) -> M3 {
    let (sp, cp) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (ss, cs) = psi.sin_cos();
    // R_z(φ) R_y(θ) applied to (cos ψ, sin ψ, 0) and (−sin ψ, cos ψ, 0).
    let xh = [cp * ct, sp * ct, -st];
    let yh = [-sp, cp, 0.0];
    let w = [cp * st, sp * st, ct];
    let c = |a: f64, b: f64| {
        [
            a * xh[0] + b * yh[0],
            a * xh[1] + b * yh[1],
            a * xh[2] + b * yh[2],
        ]
    };
    [c(cs, ss), c(-ss, cs), w]
}

/// The analytic frame of `field` at (θ, φ) (see the module docs), with ψ relative to
/// the θφ frame; `None` at the field's singular points.
fn field_frame(field: FrameField, theta: f64, phi: f64) -> Option<(M3, f64, f64)> {
    let w = [
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    ];
    let rho2 = w[0] * w[0] + w[1] * w[1];
    let tp = euler_columns(phi, theta, 0.0);
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    match field {
        // (θ, φ) with sin θ < 0 is the direction (−θ, φ + π), whose θφ frame is turned by π.
        FrameField::ThetaPhi => (rho2 > 0.0 && theta.sin() > 0.0).then_some((tp, 1.0, 0.0)),
        FrameField::Geodesic if w[2].is_sign_negative() && rho2 <= 1e-18 => None,
        FrameField::Duff if w[2].is_sign_negative() => {
            let (sh, ch) = (0.5 * theta).sin_cos();
            let f = quat_columns([-ch * phi.sin(), sh, 0.0, ch * phi.cos()]);
            // x̂_F = cos ψ x̂_θφ + sin ψ ŷ_θφ.
            Some((f, dot(f[0], tp[0]), dot(f[0], tp[1])))
        }
        FrameField::Geodesic | FrameField::Duff => {
            Some((euler_columns(phi, theta, -phi), phi.cos(), -phi.sin()))
        }
        _ => None,
    }
}

/// The reference rows of a case.
pub fn rows(case: &Case) -> Result<Vec<Row>, String> {
    let mut out = Vec::new();
    match case.reference {
        Reference::Oracle => {
            let (form, n_in) = form_file(case.input);
            let kernel = if case.kernel == "wigner_d2" {
                "wigner_d2"
            } else {
                "sh2"
            };
            for (x, y) in load(&format!("{kernel}_{form}"), n_in)? {
                let a = if case.input == Input::Matrix {
                    to_columns(&x)
                } else {
                    x
                };
                let (b, o) = match case.second {
                    Second::None | Second::Up => (vec![], y),
                    Second::Stokes => (STOKES.to_vec(), encode_from_y(&y)),
                    Second::S2l2 => (encode_from_y(&y), STOKES.to_vec()),
                };
                out.push(Row { a, b, out: o });
            }
        }
        Reference::None => {}
        Reference::Field(field) => {
            for (x, y) in load("sh2_theta_phi", 2)? {
                let (theta, phi) = (x[0], x[1]);
                let w = vec![
                    theta.sin() * phi.cos(),
                    theta.sin() * phi.sin(),
                    theta.cos(),
                ];
                let lower = w[2].is_sign_negative();
                match case.input {
                    Input::Upper if lower => continue,
                    Input::Lower if !lower => continue,
                    _ => {}
                }
                let Some((f, c, s)) = field_frame(field, theta, phi) else {
                    continue;
                };
                // e^{−2iψ} = (cos ψ − i sin ψ)².
                let (er, ei) = (c * c - s * s, -2.0 * c * s);
                let yf: Vec<f64> = (0..5)
                    .flat_map(|m| {
                        let (yr, yi) = (y[2 * m], y[2 * m + 1]);
                        [yr * er - yi * ei, yr * ei + yi * er]
                    })
                    .collect();
                let (b, o) = match case.second {
                    // The frame column by column (the x̂-only cases: its first column).
                    Second::None | Second::Up => {
                        (vec![], f.iter().flatten().take(case.no).copied().collect())
                    }
                    Second::Stokes => (STOKES.to_vec(), encode_from_y(&yf)),
                    Second::S2l2 => (encode_from_y(&yf), STOKES.to_vec()),
                };
                out.push(Row { a: w, b, out: o });
            }
        }
    }
    Ok(out)
}
