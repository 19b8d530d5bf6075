//! Stokes frame calculus: re-expressing a Stokes vector `s = [s0, s1, s2, s3]`
//! in another frame at the same direction (the rotator of Eq. 2).
//!
//! With `F₂ = F₁ R_z(ψ)`, `s1 + i s2 ↦ e^{−2iψ} (s1 + i s2)`; `cos ψ = x̂₁·x̂₂`,
//! `sin ψ = ŷ₁·x̂₂`, so no trigonometric function is evaluated. This equals
//! Mitsuba 3's `mueller.rotate_stokes_basis` applied to `s`.
//!
//! ```
//! use glam::DMat3;
//! // A frame turned by 90° about ω: (s1, s2) ↦ (−s1, −s2), s0 and s3 unchanged.
//! let f = DMat3::from_rotation_y(0.5);
//! let g = f * DMat3::from_rotation_z(std::f64::consts::FRAC_PI_2);
//! let s = s2l2::stokes::rotate([1.0, 0.6, 0.3, 0.1], f, g);
//! assert!((s[1] + 0.6).abs() < 1e-15 && (s[2] + 0.3).abs() < 1e-15);
//! assert_eq!((s[0], s[3]), (1.0, 0.1));
//! ```

use crate::frame::{check_frame_at, FrameError};
use crate::real::{Frame, Real};

/// `(cos 2ψ, sin 2ψ)` of the turn `ψ` about ω̂ that takes frame `a` to frame `b`
/// (both at the same direction), normalized so that non-unit columns cancel
/// (any finite non-zero scale of the columns, even 1e±300: `(c, s)` are rescaled
/// by a power of two when `c² + s²` would overflow or underflow). NaN when
/// `x̂_b` has no component in the `(x̂_a, ŷ_a)` plane (`c = s = 0`) or an entry
/// is not finite; [`try_rotate`] rejects those frames.
///
/// ```
/// use glam::DMat3;
/// let psi = 0.35_f64;
/// let a = DMat3::from_rotation_x(1.0);
/// let b = a * DMat3::from_rotation_z(psi);
/// let (c, s) = s2l2::stokes::double_angle(a.to_cols_array_2d(), (b * 1e200).to_cols_array_2d());
/// assert!((c - (2.0 * psi).cos()).abs() < 1e-15 && (s - (2.0 * psi).sin()).abs() < 1e-15);
/// ```
#[must_use]
pub fn double_angle<T: Real>(a: [[T; 3]; 3], b: [[T; 3]; 3]) -> (T, T) {
    let dot = |u: [T; 3], v: [T; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let (mut c, mut s) = (dot(a[0], b[0]), dot(a[1], b[0]));
    let mut n = c * c + s * s;
    let nf = n.to_f64();
    // Outside [2⁻⁶⁰, 2⁶⁰] (safe in f32 and f64), rescale exactly.
    if !(8.7e-19..=1.2e18).contains(&nf) {
        [c, s] = crate::real::rescale_pow2([c, s]);
        n = c * c + s * s;
    }
    ((c * c - s * s) / n, (T::from_f64(2.0) * c * s) / n)
}

/// `s` (given in `from`) expressed in `to`. Both frames must share ω̂; the fast
/// function does not check it (see [`try_rotate`]).
///
/// ```
/// use glam::DMat3;
/// // F₂ = F₁ R_z(π/4): s1 + i s2 ↦ e^{−iπ/2} (s1 + i s2), so (s1, s2) ↦ (s2, −s1).
/// let f1 = DMat3::from_rotation_x(-0.8);
/// let f2 = f1 * DMat3::from_rotation_z(std::f64::consts::FRAC_PI_4);
/// let s = s2l2::stokes::rotate([1.0, 0.5, 0.25, 0.0], f1, f2);
/// assert!((s[1] - 0.25).abs() < 1e-15 && (s[2] + 0.5).abs() < 1e-15);
/// ```
#[must_use]
pub fn rotate<M: Frame>(s: [M::Real; 4], from: M, to: M) -> [M::Real; 4] {
    let (c2, s2) = double_angle(from.columns(), to.columns());
    [s[0], c2 * s[1] + s2 * s[2], c2 * s[2] - s2 * s[1], s[3]]
}

/// [`rotate`], rejecting frames that are not rotations or do not share ω̂.
///
/// ```
/// use glam::DMat3;
/// use s2l2::{frame::FrameError, stokes};
/// let s = [1.0, 0.5, 0.0, 0.0];
/// let f = DMat3::IDENTITY;
/// assert_eq!(stokes::try_rotate(s, f, f * DMat3::from_rotation_z(0.3)), Ok(stokes::rotate(s, f, f * DMat3::from_rotation_z(0.3))));
/// // Frames at different directions are rejected.
/// assert_eq!(stokes::try_rotate(s, f, DMat3::from_rotation_x(0.3)), Err(FrameError::NotAligned));
/// ```
pub fn try_rotate<M: Frame>(s: [M::Real; 4], from: M, to: M) -> Result<[M::Real; 4], FrameError> {
    let (a, b) = (from.columns(), to.columns());
    check_frame_at(a, a[2])?;
    check_frame_at(b, a[2])?;
    Ok(rotate(s, from, to))
}
