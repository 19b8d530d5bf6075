//! The Wigner matrix D²_{m′m}(R), rows m′ = −2…2, columns m = −2…2.
//!
//! Convention: Wikipedia/Sakurai, `D_{m′m}(α, β, γ) = e^{−im′α} d²_{m′m}(β) e^{−imγ}`
//! for the active rotation `R_z(α) R_y(β) R_z(γ)`; it is a representation,
//! `D(R₁R₂) = D(R₁) D(R₂)`, and the one for which Eqs. (25)–(27) of the
//! supplement hold as printed: `₂Y₂ₘ(R F) = Σ_{m′} conj(D_{mm′}(R)) ₂Y₂ₘ′(F)`.
//! Mike Boyle's `spherical` package returns `conj(D)` of this matrix (see
//! `docs/conventions.md`).
//!
//! Singularities: none (polynomial in every form).
//!
//! ```
//! use glam::DQuat;
//! use s2l2::{sh2, wigner};
//! // Eq. 26: ₂Y₂ₘ(R F) = Σ_{m′} conj(D²_{mm′}(R)) ₂Y₂ₘ′(F).
//! let r = DQuat::from_rotation_x(0.8) * DQuat::from_rotation_z(-0.3);
//! let f = DQuat::from_rotation_y(1.4) * DQuat::from_rotation_z(0.2);
//! let (d, y) = (wigner::quaternion(r), sh2::quaternion(f));
//! let yr = sh2::quaternion(r * f);
//! for m in 0..5 {
//!     let rhs: s2l2::Complex<f64> = (0..5).map(|k| d[m][k].conj() * y[k]).sum();
//!     assert!((yr[m] - rhs).norm() < 1e-14);
//! }
//! ```

use crate::frame::{check_quaternion, FrameError};
use crate::real::{rescale_quaternion, Frame, Quaternion, Real};
use num_complex::Complex;

/// D² as complex numbers.
///
/// ```
/// // Rows m′, columns m; D² of the identity is the identity matrix.
/// let d: s2l2::wigner::Matrix<f64> = s2l2::wigner::quaternion(glam::DQuat::IDENTITY);
/// for i in 0..5 {
///     for j in 0..5 {
///         assert_eq!(d[i][j].re, if i == j { 1.0 } else { 0.0 });
///         assert_eq!(d[i][j].im, 0.0);
///     }
/// }
/// ```
pub type Matrix<T> = [[Complex<T>; 5]; 5];

#[inline]
fn cx<T: Real>(a: [[[T; 2]; 5]; 5]) -> Matrix<T> {
    a.map(|row| row.map(|[re, im]| Complex::new(re, im)))
}

/// D² of `R_z(φ) R_y(θ) R_z(ψ)`.
///
/// ```
/// use s2l2::{wigner, Complex};
/// // D_{m′m}(α, β, γ) = e^{−im′α} d²_{m′m}(β) e^{−imγ}: the Euler angles factor out.
/// let (a, b, g) = (0.7_f64, 1.3, -0.4);
/// let (d, d0) = (wigner::euler(a, b, g), wigner::euler(0.0, b, 0.0));
/// for i in 0..5 {
///     for j in 0..5 {
///         let (mp, m) = (i as f64 - 2.0, j as f64 - 2.0);
///         let phase = Complex::from_polar(1.0, -mp * a - m * g);
///         assert!((d[i][j] - phase * d0[i][j]).norm() < 1e-15);
///     }
/// }
/// // d²_{00}(β) = (3 cos²β − 1)/2.
/// assert!((d0[2][2].re - (3.0 * b.cos().powi(2) - 1.0) / 2.0).abs() < 1e-15);
/// ```
#[inline]
#[must_use]
pub fn euler<T: Real>(phi: T, theta: T, psi: T) -> Matrix<T> {
    cx(T::wigner_d2_euler(phi, theta, psi))
}

/// D² of `R(q)`; any non-zero finite `q` is the rotation `q/|q|` at every
/// magnitude (exact power-of-two rescaling, as [`crate::sh2::quaternion`]);
/// `q = 0` or a non-finite component gives NaN (see [`try_quaternion`]).
///
/// ```
/// use glam::DQuat;
/// use s2l2::wigner;
/// // A representation: D(R₁ R₂) = D(R₁) D(R₂).
/// let (r1, r2) = (DQuat::from_rotation_y(0.9), DQuat::from_rotation_z(2.0) * DQuat::from_rotation_x(0.5));
/// let (a, b, ab) = (wigner::quaternion(r1), wigner::quaternion(r2), wigner::quaternion(r1 * r2));
/// for i in 0..5 {
///     for j in 0..5 {
///         let p: s2l2::Complex<f64> = (0..5).map(|k| a[i][k] * b[k][j]).sum();
///         assert!((p - ab[i][j]).norm() < 1e-14);
///     }
/// }
/// ```
#[inline]
#[must_use]
pub fn quaternion<Q: Quaternion>(q: Q) -> Matrix<Q::Real> {
    cx(Q::Real::wigner_d2_quaternion(rescale_quaternion(
        q.scalar_first(),
    )))
}

/// [`quaternion`], rejecting `q = 0` and non-finite components.
///
/// ```
/// use glam::DQuat;
/// let d = s2l2::wigner::try_quaternion(DQuat::IDENTITY).unwrap();
/// assert_eq!(d[0][0].re, 1.0);
/// assert!(s2l2::wigner::try_quaternion(DQuat::from_xyzw(f64::NAN, 0.0, 0.0, 1.0)).is_err());
/// ```
pub fn try_quaternion<Q: Quaternion>(q: Q) -> Result<Matrix<Q::Real>, FrameError> {
    check_quaternion(q.scalar_first())?;
    Ok(quaternion(q))
}

/// D² of a rotation matrix, as `⟨T_{m′}, R T_m Rᵀ⟩` with the spherical tensors
/// `T_m` (quadratic in the entries; exact for rotations, not projected otherwise).
///
/// ```
/// use glam::{DMat3, DQuat};
/// use s2l2::wigner;
/// let q = DQuat::from_rotation_x(0.4) * DQuat::from_rotation_y(-1.1);
/// let (a, b) = (wigner::matrix(DMat3::from_quat(q)), wigner::quaternion(q));
/// // Unitary, and the same matrix as the quaternion form.
/// for i in 0..5 {
///     let n: f64 = a[i].iter().map(|z| z.norm_sqr()).sum();
///     assert!((n - 1.0).abs() < 1e-14);
///     for j in 0..5 {
///         assert!((a[i][j] - b[i][j]).norm() < 1e-15);
///     }
/// }
/// ```
#[inline]
#[must_use]
pub fn matrix<M: Frame>(r: M) -> Matrix<M::Real> {
    cx(M::Real::wigner_d2_matrix(r.columns()))
}
