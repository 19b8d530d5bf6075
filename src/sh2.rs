//! Spin-2 spherical harmonics of degree 2, ₂Y₂ₘ(F), m = −2…2.
//!
//! `₂Y₂ₘ(F) = ₂Y₂ₘ(θ, φ) e^{−2iψ}` for `F = R_z(φ) R_y(θ) R_z(ψ)` (Eqs. 3–5), with
//! Goldberg's ₂Y₂ₘ(θ, φ) (Condon–Shortley phase). The value is the complex Stokes
//! component `s1 + i s2`, in the frame `F`, of the spin-2 field ₂Y₂ₘ. Index `i`
//! of the returned array is `m = i − 2`.
//!
//! Singularities: none. Every form is a polynomial in (half-angle) sines and
//! cosines, quaternion components or matrix entries; at the poles (θ = 0, π) and
//! in gimbal lock the value is the limit, since it depends on the frame only.
//!
//! ```
//! use glam::DQuat;
//! // Sum rule: Σₘ |₂Y₂ₘ(F)|² = 5/(4π) for every frame F.
//! let q = DQuat::from_rotation_z(0.4) * DQuat::from_rotation_y(2.1) * DQuat::from_rotation_z(-1.3);
//! let sum: f64 = s2l2::sh2::quaternion(q).iter().map(|y| y.norm_sqr()).sum();
//! assert!((sum - 5.0 / (4.0 * std::f64::consts::PI)).abs() < 1e-15);
//! ```

use crate::frame::{check_quaternion, FrameError};
use crate::real::{rescale_quaternion, Frame, Quaternion, Real};
use num_complex::Complex;

#[inline]
fn cx<T: Real>(a: [[T; 2]; 5]) -> [Complex<T>; 5] {
    a.map(|[re, im]| Complex::new(re, im))
}

/// ₂Y₂ₘ of the θφ frame `F_θφ(θ, φ) = R_z(φ) R_y(θ)` (Eq. 3).
///
/// ```
/// let y = s2l2::sh2::theta_phi(0.0_f64, 0.0);
/// assert!((y[0].re - 0.630_783_130_505_040_012).abs() < 1e-15); // √(5/(4π))
/// ```
#[inline]
#[must_use]
pub fn theta_phi<T: Real>(theta: T, phi: T) -> [Complex<T>; 5] {
    cx(T::sh2_theta_phi(theta, phi))
}

/// ₂Y₂ₘ of `F = R_z(φ) R_y(θ) R_z(ψ)` (Eq. 4).
///
/// ```
/// use s2l2::{sh2, Complex};
/// // Turning the frame by ψ about ω multiplies ₂Y₂ₘ by e^{−2iψ} (spin weight 2).
/// let (phi, theta, psi) = (0.7_f64, 1.1, 0.4);
/// let y = sh2::euler(phi, theta, psi);
/// let y0 = sh2::theta_phi(theta, phi);
/// for m in 0..5 {
///     assert!((y[m] - y0[m] * Complex::from_polar(1.0, -2.0 * psi)).norm() < 1e-15);
/// }
/// ```
#[inline]
#[must_use]
pub fn euler<T: Real>(phi: T, theta: T, psi: T) -> [Complex<T>; 5] {
    cx(T::sh2_euler(phi, theta, psi))
}

/// ₂Y₂ₘ of `F = R(q)` (Eq. 7, corrected: see `docs/errata.md`). Any non-zero
/// finite `q` is the rotation `q/|q|`, at every magnitude from the smallest
/// subnormal to the largest float (`q` is first scaled by a power of two, which
/// is exact, so `q` and `2ᵏ q` give the same bits); `q = 0` or a NaN or infinite
/// component gives NaN (see [`try_quaternion`]).
///
/// ```
/// use glam::DQuat;
/// use s2l2::sh2;
/// let (phi, theta, psi) = (0.7_f64, 1.1, 0.4);
/// let q = DQuat::from_rotation_z(phi) * DQuat::from_rotation_y(theta) * DQuat::from_rotation_z(psi);
/// let (a, b) = (sh2::quaternion(q), sh2::euler(phi, theta, psi));
/// // q and −q are the same frame; q need not be unit.
/// let c = sh2::quaternion(-q * 3.0);
/// for m in 0..5 {
///     assert!((a[m] - b[m]).norm() < 1e-15 && (a[m] - c[m]).norm() < 1e-15);
/// }
/// ```
#[inline]
#[must_use]
pub fn quaternion<Q: Quaternion>(q: Q) -> [Complex<Q::Real>; 5] {
    cx(Q::Real::sh2_quaternion(rescale_quaternion(
        q.scalar_first(),
    )))
}

/// [`quaternion`], rejecting `q = 0` ([`FrameError::ZeroQuaternion`]) and
/// non-finite components ([`FrameError::NotFinite`]).
///
/// ```
/// use glam::DQuat;
/// use s2l2::frame::FrameError;
/// let zero = DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0);
/// assert_eq!(s2l2::sh2::try_quaternion(zero), Err(FrameError::ZeroQuaternion));
/// assert_eq!(s2l2::sh2::try_quaternion(DQuat::IDENTITY * 1e300), Ok(s2l2::sh2::quaternion(DQuat::IDENTITY)));
/// ```
pub fn try_quaternion<Q: Quaternion>(q: Q) -> Result<[Complex<Q::Real>; 5], FrameError> {
    check_quaternion(q.scalar_first())?;
    Ok(quaternion(q))
}

/// ₂Y₂ₘ of a frame matrix (columns `x̂, ŷ, ω̂`), read directly from the columns:
/// `√π ₂Y₂ₘ = Σ_jk A⁽ᵐ⁾_jk w_j w_k` with `w = x̂ + iŷ` (ω̂ is not read). Exact for
/// rotation matrices; a non-orthonormal input is not projected.
///
/// ```
/// use glam::{DMat3, DQuat};
/// use s2l2::sh2;
/// let q = DQuat::from_rotation_z(0.3) * DQuat::from_rotation_y(1.2);
/// let (a, b) = (sh2::matrix(DMat3::from_quat(q)), sh2::quaternion(q));
/// for m in 0..5 {
///     assert!((a[m] - b[m]).norm() < 1e-15);
/// }
/// // At the global frame only m = −2 is non-zero.
/// let y = sh2::matrix(DMat3::IDENTITY);
/// assert!(y[1..].iter().all(|v| v.norm() < 1e-16) && y[0].re > 0.63);
/// ```
#[inline]
#[must_use]
pub fn matrix<M: Frame>(f: M) -> [Complex<M::Real>; 5] {
    cx(M::Real::sh2_matrix(f.columns()))
}
