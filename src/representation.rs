//! The S2L2 representation (Eqs. 8, 9, 28–30): 12 numbers per Stokes vector,
//! independent of the frame it was written in.
//!
//! `r0 = s0`, `r_{2m+5} + i r_{2m+6} = √(4π/5) conj(₂Y₂ₘ(F)) (s1 + i s2)` for
//! m = −2…2, `r11 = s3`; decoding in any frame at the same direction inverts it
//! exactly (Eq. 18) and `|r_{1..10}| = |(s1, s2)|` (Eq. 19). Rotating the light by
//! `R` maps `r ↦ R_S2L2(R) r` (Eqs. 25, 28), an orthogonal matrix, so the
//! Euclidean [`distance`] is rotation invariant.
//!
//! The fast functions accept any input (see each form's notes); the `try_` functions
//! reject frames that are not rotations or do not sit at the given direction.
//!
//! ```
//! use glam::DQuat;
//! use s2l2::representation as rep;
//! let q = DQuat::from_rotation_z(1.0) * DQuat::from_rotation_y(0.6);
//! let s = [1.0, 0.3, -0.4, 0.2];
//! let r = rep::encode_quaternion(q, s);
//! // r0 = s0, r11 = s3, |r1…r10| = |(s1, s2)| (Eq. 19), and decoding inverts it.
//! let lin: f64 = r[1..11].iter().map(|v| v * v).sum();
//! assert_eq!((r[0], r[11]), (1.0, 0.2));
//! assert!((lin.sqrt() - 0.5).abs() < 1e-15);
//! let back = rep::decode_quaternion(q, r);
//! assert!((0..4).all(|k| (back[k] - s[k]).abs() < 1e-15));
//! ```

use crate::frame::{check_frame_at, check_quaternion, check_rotation, FrameError};
use crate::frame_field::FrameField;
use crate::real::{rescale_quaternion, Direction, Frame, Quaternion, Real};

/// Encodes `s = [s0, s1, s2, s3]` given in the frame `f` (columns x̂, ŷ, ω̂).
///
/// ```
/// use glam::{DMat3, DQuat};
/// use s2l2::representation as rep;
/// let q = DQuat::from_rotation_x(0.3) * DQuat::from_rotation_y(2.0);
/// let s = [2.0, 0.6, 0.8, -1.0];
/// let r = rep::encode_frame(DMat3::from_quat(q), s);
/// assert!(rep::distance(&r, &rep::encode_quaternion(q, s)) < 1e-15);
/// let lin: f64 = r[1..11].iter().map(|v| v * v).sum();
/// assert!((lin - 1.0).abs() < 1e-15); // 0.6² + 0.8²
/// ```
#[inline]
#[must_use]
pub fn encode_frame<M: Frame>(f: M, s: [M::Real; 4]) -> [M::Real; 12] {
    M::Real::encode_matrix(f.columns(), s)
}

/// Encodes a Stokes vector given in the frame `R(q)` (any non-zero finite `q`,
/// meaning `q/|q|`, at every magnitude; `q = 0` or non-finite gives NaN).
///
/// ```
/// use glam::DQuat;
/// use s2l2::representation as rep;
/// let q = DQuat::from_rotation_y(1.0);
/// let s = [1.0, 0.5, 0.0, 0.0];
/// // Any non-zero scale of q, and −q, is the same frame: the same bits for powers of two.
/// assert_eq!(rep::encode_quaternion(q, s), rep::encode_quaternion(q * 2.0_f64.powi(-600), s));
/// assert!(rep::distance(&rep::encode_quaternion(q, s), &rep::encode_quaternion(-q, s)) < 1e-15);
/// ```
#[inline]
#[must_use]
pub fn encode_quaternion<Q: Quaternion>(q: Q, s: [Q::Real; 4]) -> [Q::Real; 12] {
    Q::Real::encode_quaternion(rescale_quaternion(q.scalar_first()), s)
}

/// Encodes a Stokes vector given in the frame `R_z(φ) R_y(θ) R_z(ψ)`.
///
/// ```
/// use glam::DQuat;
/// use s2l2::representation as rep;
/// let (phi, theta, psi) = (-0.5_f64, 2.2, 0.9);
/// let q = DQuat::from_rotation_z(phi) * DQuat::from_rotation_y(theta) * DQuat::from_rotation_z(psi);
/// let s = [1.0, -0.2, 0.7, 0.1];
/// assert!(rep::distance(&rep::encode_euler(phi, theta, psi, s), &rep::encode_quaternion(q, s)) < 1e-15);
/// ```
#[inline]
#[must_use]
pub fn encode_euler<T: Real>(phi: T, theta: T, psi: T, s: [T; 4]) -> [T; 12] {
    T::encode_euler(phi, theta, psi, s)
}

/// Encodes a Stokes vector given in the θφ frame at `(θ, φ)`.
///
/// ```
/// use s2l2::representation as rep;
/// let s = [1.0, 0.4, 0.1, 0.0];
/// // The θφ frame at (θ, φ) is R_z(φ) R_y(θ): Euler angles (φ, θ, 0).
/// let (a, b) = (rep::encode_theta_phi(0.8, 2.5, s), rep::encode_euler(2.5, 0.8, 0.0, s));
/// assert!(rep::distance(&a, &b) < 1e-15);
/// ```
#[inline]
#[must_use]
pub fn encode_theta_phi<T: Real>(theta: T, phi: T, s: [T; 4]) -> [T; 12] {
    T::encode_theta_phi(theta, phi, s)
}

/// Which emitted direction-plus-field kernel serves `field` at `w`, if any:
/// geodesic (except at its singular south pole, whose frame the field defines
/// separately) and Duff (upper or lower hemisphere by the sign of z, as Mitsuba).
enum FieldKernel {
    Upper,
    GeodesicLower,
    DuffLower,
    Frame,
}

fn field_kernel<T: Real>(field: FrameField, w: [T; 3]) -> FieldKernel {
    let lower = w[2].is_sign_negative_();
    match field {
        FrameField::Geodesic | FrameField::Duff if !lower => FieldKernel::Upper,
        // Within ~1e-9 rad of the south pole (the geodesic field's singular point)
        // the lower-hemisphere quaternion is so small that (q·q)² underflows f32:
        // there the frame path (which defines the pole's frame) is used.
        FrameField::Geodesic if w[0] * w[0] + w[1] * w[1] > T::from_f64(1e-18) => {
            FieldKernel::GeodesicLower
        }
        FrameField::Duff => FieldKernel::DuffLower,
        _ => FieldKernel::Frame,
    }
}

/// Encodes a Stokes vector given in the frame of `field` at the unit direction `w`.
///
/// The geodesic and Duff fields use kernels emitted per field (trig- and
/// sqrt-free: the field's quaternion is a polynomial in ω, see
/// `docs/derivations.md`); the other fields build the frame and use the matrix form.
///
/// ```
/// use glam::DVec3;
/// use s2l2::{representation as rep, FrameField};
/// let w = DVec3::new(0.48, -0.6, -0.64); // lower hemisphere: the geodesic lower-half kernel
/// let s = [1.0, 0.3, -0.3, 0.0];
/// let a = rep::encode_direction(w, FrameField::Geodesic, s);
/// let b = rep::encode_frame(FrameField::Geodesic.frame(w), s);
/// assert!(rep::distance(&a, &b) < 1e-15);
/// ```
#[inline]
#[must_use]
pub fn encode_direction<D: Direction>(w: D, field: FrameField, s: [D::Real; 4]) -> [D::Real; 12] {
    let c = w.components();
    match field_kernel(field, c) {
        FieldKernel::Upper => D::Real::encode_upper(c, s),
        FieldKernel::GeodesicLower => D::Real::encode_geodesic_lower(c, s),
        FieldKernel::DuffLower => D::Real::encode_duff_lower(c, s),
        FieldKernel::Frame => D::Real::encode_matrix(field.columns(c), s),
    }
}

/// Decodes `r` into the Stokes vector in the frame `f`.
///
/// ```
/// use glam::DMat3;
/// use s2l2::representation as rep;
/// let f = DMat3::from_rotation_x(1.2) * DMat3::from_rotation_z(0.3);
/// let s = [1.0, 0.25, -0.5, 0.125];
/// let back = rep::decode_frame(f, rep::encode_frame(f, s));
/// assert!((0..4).all(|k| (back[k] - s[k]).abs() < 1e-15));
/// ```
#[inline]
#[must_use]
pub fn decode_frame<M: Frame>(f: M, r: [M::Real; 12]) -> [M::Real; 4] {
    M::Real::decode_matrix(f.columns(), r)
}

/// Decodes `r` into the frame `R(q)`.
///
/// ```
/// use glam::DQuat;
/// use s2l2::representation as rep;
/// // Decoding in the frame F R_z(ψ) at the same direction turns (s1, s2) by −2ψ.
/// let (q, psi) = (DQuat::from_rotation_y(0.7), 0.3_f64);
/// let r = rep::encode_quaternion(q, [1.0, 1.0, 0.0, 0.0]);
/// let s = rep::decode_quaternion(q * DQuat::from_rotation_z(psi), r);
/// assert!((s[1] - (2.0 * psi).cos()).abs() < 1e-15 && (s[2] + (2.0 * psi).sin()).abs() < 1e-15);
/// ```
#[inline]
#[must_use]
pub fn decode_quaternion<Q: Quaternion>(q: Q, r: [Q::Real; 12]) -> [Q::Real; 4] {
    Q::Real::decode_quaternion(rescale_quaternion(q.scalar_first()), r)
}

/// Decodes `r` into the frame `R_z(φ) R_y(θ) R_z(ψ)`.
///
/// ```
/// use s2l2::representation as rep;
/// let r = rep::encode_euler(0.2, 1.0, 0.0, [1.0, 0.0, 1.0, 0.0]);
/// // ψ = π/4: s1 + i s2 = i becomes e^{−iπ/2} i = 1.
/// let s = rep::decode_euler(0.2, 1.0, std::f64::consts::FRAC_PI_4, r);
/// assert!((s[1] - 1.0).abs() < 1e-15 && s[2].abs() < 1e-15);
/// ```
#[inline]
#[must_use]
pub fn decode_euler<T: Real>(phi: T, theta: T, psi: T, r: [T; 12]) -> [T; 4] {
    T::decode_euler(phi, theta, psi, r)
}

/// Decodes `r` into the θφ frame at `(θ, φ)`.
///
/// ```
/// use s2l2::representation as rep;
/// // At the north pole the θφ frame is R_z(φ): decoding at φ = π/2 turns (s1, s2) by −π.
/// let r = rep::encode_theta_phi(0.0, 0.0, [1.0, 0.6, 0.8, 0.0]);
/// let s = rep::decode_theta_phi(0.0, std::f64::consts::FRAC_PI_2, r);
/// assert!((s[1] + 0.6).abs() < 1e-15 && (s[2] + 0.8).abs() < 1e-15);
/// ```
#[inline]
#[must_use]
pub fn decode_theta_phi<T: Real>(theta: T, phi: T, r: [T; 12]) -> [T; 4] {
    T::decode_theta_phi(theta, phi, r)
}

/// Decodes `r` into the frame of `field` at the unit direction `w` (kernels as
/// in [`encode_direction`]).
///
/// ```
/// use glam::DVec3;
/// use s2l2::{representation as rep, stokes, FrameField};
/// let w = DVec3::new(0.0, 0.8, -0.6);
/// let s = [1.0, 0.5, 0.2, -0.1];
/// let r = rep::encode_direction(w, FrameField::Duff, s);
/// // Decoding in another field gives that field's Stokes numbers.
/// let tp = rep::decode_direction(w, FrameField::ThetaPhi, r);
/// let want = stokes::rotate(s, FrameField::Duff.frame(w), FrameField::ThetaPhi.frame(w));
/// assert!((0..4).all(|k| (tp[k] - want[k]).abs() < 1e-15));
/// ```
#[inline]
#[must_use]
pub fn decode_direction<D: Direction>(w: D, field: FrameField, r: [D::Real; 12]) -> [D::Real; 4] {
    let c = w.components();
    match field_kernel(field, c) {
        FieldKernel::Upper => D::Real::decode_upper(c, r),
        FieldKernel::GeodesicLower => D::Real::decode_geodesic_lower(c, r),
        FieldKernel::DuffLower => D::Real::decode_duff_lower(c, r),
        FieldKernel::Frame => D::Real::decode_matrix(field.columns(c), r),
    }
}

/// [`encode_frame`], rejecting a frame that is not a rotation.
///
/// ```
/// use glam::DMat3;
/// use s2l2::{frame::FrameError, representation as rep};
/// let s = [1.0, 0.0, 0.0, 0.0];
/// assert_eq!(rep::try_encode_frame(DMat3::IDENTITY, s), Ok(rep::encode_frame(DMat3::IDENTITY, s)));
/// let shear = DMat3::from_cols_array(&[1.0, 0.0, 0.0, 0.1, 1.0, 0.0, 0.0, 0.0, 1.0]);
/// assert_eq!(rep::try_encode_frame(shear, s), Err(FrameError::NotOrthonormal));
/// ```
pub fn try_encode_frame<M: Frame>(f: M, s: [M::Real; 4]) -> Result<[M::Real; 12], FrameError> {
    check_rotation(f.columns())?;
    Ok(encode_frame(f, s))
}

/// [`encode_frame`] for a frame at the direction `w`, rejecting a frame that is
/// not a rotation or whose third column is not `w`, and a non-unit `w`.
///
/// ```
/// use glam::DVec3;
/// use s2l2::{frame::FrameError, representation as rep, FrameField};
/// let (w, s) = (DVec3::new(0.0, 0.6, 0.8), [1.0, 0.2, 0.0, 0.0]);
/// assert!(rep::try_encode_frame_at(w, FrameField::Duff.frame(w), s).is_ok());
/// // A frame of another direction is rejected.
/// let other = FrameField::Duff.frame(DVec3::Z);
/// assert_eq!(rep::try_encode_frame_at(w, other, s), Err(FrameError::NotAligned));
/// ```
pub fn try_encode_frame_at<D: Direction>(
    w: D,
    f: D::Frame,
    s: [D::Real; 4],
) -> Result<[D::Real; 12], FrameError> {
    check_frame_at(f.columns(), w.components())?;
    Ok(encode_frame(f, s))
}

/// [`decode_frame`], rejecting a frame that is not a rotation.
///
/// ```
/// use glam::DMat3;
/// use s2l2::{frame::FrameError, representation as rep};
/// let r = rep::encode_frame(DMat3::IDENTITY, [1.0, 0.5, 0.0, 0.0]);
/// assert_eq!(rep::try_decode_frame(DMat3::IDENTITY, r), Ok([1.0, 0.5, 0.0, 0.0]));
/// assert_eq!(rep::try_decode_frame(DMat3::IDENTITY * f64::NAN, r), Err(FrameError::NotFinite));
/// ```
pub fn try_decode_frame<M: Frame>(f: M, r: [M::Real; 12]) -> Result<[M::Real; 4], FrameError> {
    check_rotation(f.columns())?;
    Ok(decode_frame(f, r))
}

/// [`encode_quaternion`], rejecting `q = 0` and non-finite components of `q`.
///
/// ```
/// use glam::DQuat;
/// use s2l2::{frame::FrameError, representation as rep};
/// let s = [1.0, 0.0, 0.5, 0.0];
/// assert_eq!(rep::try_encode_quaternion(DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0), s), Err(FrameError::ZeroQuaternion));
/// let q = DQuat::from_rotation_x(0.4);
/// assert_eq!(rep::try_encode_quaternion(q * 8.0, s), Ok(rep::encode_quaternion(q, s)));
/// ```
pub fn try_encode_quaternion<Q: Quaternion>(
    q: Q,
    s: [Q::Real; 4],
) -> Result<[Q::Real; 12], FrameError> {
    check_quaternion(q.scalar_first())?;
    Ok(encode_quaternion(q, s))
}

/// [`decode_quaternion`], rejecting `q = 0` and non-finite components of `q`.
///
/// ```
/// use glam::DQuat;
/// use s2l2::{frame::FrameError, representation as rep};
/// let r = rep::encode_quaternion(DQuat::IDENTITY, [1.0, 0.5, 0.0, 0.0]);
/// let inf = DQuat::from_xyzw(f64::INFINITY, 0.0, 0.0, 1.0);
/// assert_eq!(rep::try_decode_quaternion(inf, r), Err(FrameError::NotFinite));
/// assert_eq!(rep::try_decode_quaternion(DQuat::IDENTITY, r), Ok([1.0, 0.5, 0.0, 0.0]));
/// ```
pub fn try_decode_quaternion<Q: Quaternion>(
    q: Q,
    r: [Q::Real; 12],
) -> Result<[Q::Real; 4], FrameError> {
    check_quaternion(q.scalar_first())?;
    Ok(decode_quaternion(q, r))
}

/// [`rotation`], rejecting `q = 0` and non-finite components of `q`.
///
/// ```
/// use glam::DQuat;
/// use s2l2::{frame::FrameError, representation as rep};
/// let m = rep::try_rotation(DQuat::IDENTITY).unwrap();
/// assert!((0..12).all(|i| (0..12).all(|j| m[i][j] == if i == j { 1.0 } else { 0.0 })));
/// assert_eq!(rep::try_rotation(DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0)), Err(FrameError::ZeroQuaternion));
/// ```
pub fn try_rotation<Q: Quaternion>(r: Q) -> Result<[[Q::Real; 12]; 12], FrameError> {
    check_quaternion(r.scalar_first())?;
    Ok(rotation(r))
}

/// [`rotate`], rejecting `q = 0` and non-finite components of `q`.
///
/// ```
/// use glam::DQuat;
/// use s2l2::representation as rep;
/// let (q, v) = (DQuat::from_rotation_y(0.5), [0.5; 12]);
/// assert_eq!(rep::try_rotate(q, v), Ok(rep::rotate(q, v)));
/// assert!(rep::try_rotate(DQuat::from_xyzw(f64::NAN, 0.0, 0.0, 1.0), v).is_err());
/// ```
pub fn try_rotate<Q: Quaternion>(r: Q, v: [Q::Real; 12]) -> Result<[Q::Real; 12], FrameError> {
    check_quaternion(r.scalar_first())?;
    Ok(rotate(r, v))
}

/// `R_S2L2(R)` (Eq. 29): the 12×12 orthogonal matrix with
/// `S2L2(R_S s) = R_S2L2(R) S2L2(s)`; the 10×10 block is `R²ˣ²(D²_{mm′}(R))`
/// with `R²ˣ²(x + iy) = [[x, −y], [y, x]]`.
///
/// ```
/// use glam::DQuat;
/// use s2l2::representation as rep;
/// let rot = DQuat::from_rotation_x(0.9) * DQuat::from_rotation_z(0.4);
/// let m = rep::rotation(rot);
/// // Orthogonal: M Mᵀ = I.
/// for i in 0..12 {
///     for j in 0..12 {
///         let d: f64 = (0..12).map(|k| m[i][k] * m[j][k]).sum();
///         assert!((d - if i == j { 1.0 } else { 0.0 }).abs() < 1e-14);
///     }
/// }
/// // Rotating the light (the same Stokes numbers in the frame R F) is M r.
/// let (f, s) = (DQuat::from_rotation_y(1.3), [1.0, 0.3, -0.6, 0.2]);
/// let r = rep::encode_quaternion(f, s);
/// let mr: [f64; 12] = core::array::from_fn(|i| (0..12).map(|k| m[i][k] * r[k]).sum());
/// assert!(rep::distance(&mr, &rep::encode_quaternion(rot * f, s)) < 1e-14);
/// ```
#[must_use]
pub fn rotation<Q: Quaternion>(r: Q) -> [[Q::Real; 12]; 12] {
    let d = Q::Real::wigner_d2_quaternion(rescale_quaternion(r.scalar_first()));
    let zero = Q::Real::from_f64(0.0);
    let mut m = [[zero; 12]; 12];
    m[0][0] = Q::Real::from_f64(1.0);
    m[11][11] = m[0][0];
    for (i, row) in d.iter().enumerate() {
        for (j, &[re, im]) in row.iter().enumerate() {
            let (a, b) = (1 + 2 * i, 1 + 2 * j);
            m[a][b] = re;
            m[a][b + 1] = -im;
            m[a + 1][b] = im;
            m[a + 1][b + 1] = re;
        }
    }
    m
}

/// `R_S2L2(R) r` without forming the matrix.
///
/// ```
/// use glam::DQuat;
/// use s2l2::representation as rep;
/// let (rot, f, s) = (DQuat::from_rotation_z(2.0), DQuat::from_rotation_x(0.7), [1.0, 0.0, 0.9, 0.0]);
/// let moved = rep::rotate(rot, rep::encode_quaternion(f, s));
/// assert!(rep::distance(&moved, &rep::encode_quaternion(rot * f, s)) < 1e-14);
/// // The metric is rotation invariant.
/// let (a, b) = ([0.1; 12], [0.3; 12]);
/// let d = rep::distance(&rep::rotate(rot, a), &rep::rotate(rot, b));
/// assert!((d - rep::distance(&a, &b)).abs() < 1e-15);
/// ```
#[must_use]
pub fn rotate<Q: Quaternion>(r: Q, v: [Q::Real; 12]) -> [Q::Real; 12] {
    let d = Q::Real::wigner_d2_quaternion(rescale_quaternion(r.scalar_first()));
    let mut out = v;
    for (i, row) in d.iter().enumerate() {
        let (mut re, mut im) = (Q::Real::from_f64(0.0), Q::Real::from_f64(0.0));
        for (j, &[dr, di]) in row.iter().enumerate() {
            let (x, y) = (v[1 + 2 * j], v[2 + 2 * j]);
            re = re + dr * x - di * y;
            im = im + dr * y + di * x;
        }
        out[1 + 2 * i] = re;
        out[2 + 2 * i] = im;
    }
    out
}

/// `d_S2L2(a, b) = ‖a − b‖₂`, the rotation-invariant metric. Total: finite for
/// finite input of any magnitude (the differences are rescaled by a power of two
/// when their squares would overflow or underflow), `+∞` when a difference is
/// infinite, NaN when an entry is NaN.
///
/// ```
/// let a = [1e300; 12];
/// let d = s2l2::representation::distance(&a, &[0.0; 12]);
/// assert!((d / (1e300 * 12f64.sqrt()) - 1.0).abs() < 1e-15);
/// ```
#[must_use]
pub fn distance<T: Real>(a: &[T; 12], b: &[T; 12]) -> T {
    let d: [T; 12] = core::array::from_fn(|i| a[i] - b[i]);
    let sum = |d: &[T; 12]| d.iter().fold(T::from_f64(0.0), |s, &x| s + x * x);
    let s = sum(&d);
    let sf = s.to_f64();
    // Fast path when no square overflowed or lost bits to underflow (2⁻⁶⁰…2⁶⁰ is
    // safe in f32 and f64); otherwise rescale exactly and undo the scale after.
    let all_zero = || d.iter().all(|x| x.to_f64() == 0.0);
    if (8.7e-19..=1.2e18).contains(&sf) || sf.is_nan() || (sf == 0.0 && all_zero()) {
        return s.sqrt_();
    }
    if d.iter().any(|x| x.to_f64().is_infinite()) {
        return T::from_f64(f64::INFINITY);
    }
    let m = d.iter().fold(0.0_f64, |m, x| m.max(x.to_f64().abs()));
    let scaled = crate::real::rescale_pow2(d);
    let ms = scaled.iter().fold(0.0_f64, |m, x| m.max(x.to_f64().abs()));
    // The scale 2ᵏ = ms/m is exact; the result is ‖scaled‖ / 2ᵏ.
    T::from_f64(sum(&scaled).sqrt_().to_f64() * (m / ms))
}
