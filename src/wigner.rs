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

use crate::frame::{check_quaternion, FrameError};
use crate::real::{rescale_quaternion, Frame, Quaternion, Real};
use num_complex::Complex;

/// D² as complex numbers.
pub type Matrix<T> = [[Complex<T>; 5]; 5];

#[inline]
fn cx<T: Real>(a: [[[T; 2]; 5]; 5]) -> Matrix<T> {
    a.map(|row| row.map(|[re, im]| Complex::new(re, im)))
}

/// D² of `R_z(φ) R_y(θ) R_z(ψ)`.
///
/// ```
/// let d = s2l2::wigner::euler(0.0_f64, 0.0, 0.0);
/// assert_eq!(d[2][2].re, 1.0);
/// ```
#[inline]
#[must_use]
pub fn euler<T: Real>(phi: T, theta: T, psi: T) -> Matrix<T> {
    cx(T::wigner_d2_euler(phi, theta, psi))
}

/// D² of `R(q)`; any non-zero finite `q` is the rotation `q/|q|` at every
/// magnitude (exact power-of-two rescaling, as [`crate::sh2::quaternion`]);
/// `q = 0` or a non-finite component gives NaN (see [`try_quaternion`]).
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
#[inline]
#[must_use]
pub fn matrix<M: Frame>(r: M) -> Matrix<M::Real> {
    cx(M::Real::wigner_d2_matrix(r.columns()))
}
