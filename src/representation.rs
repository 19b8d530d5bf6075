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

use crate::frame::{check_frame_at, check_quaternion, check_rotation, FrameError};
use crate::frame_field::FrameField;
use crate::real::{rescale_quaternion, Direction, Frame, Quaternion, Real};

/// Encodes `s = [s0, s1, s2, s3]` given in the frame `f` (columns x̂, ŷ, ω̂).
#[inline]
#[must_use]
pub fn encode_frame<M: Frame>(f: M, s: [M::Real; 4]) -> [M::Real; 12] {
    M::Real::encode_matrix(f.columns(), s)
}

/// Encodes a Stokes vector given in the frame `R(q)` (any non-zero finite `q`,
/// meaning `q/|q|`, at every magnitude; `q = 0` or non-finite gives NaN).
#[inline]
#[must_use]
pub fn encode_quaternion<Q: Quaternion>(q: Q, s: [Q::Real; 4]) -> [Q::Real; 12] {
    Q::Real::encode_quaternion(rescale_quaternion(q.scalar_first()), s)
}

/// Encodes a Stokes vector given in the frame `R_z(φ) R_y(θ) R_z(ψ)`.
#[inline]
#[must_use]
pub fn encode_euler<T: Real>(phi: T, theta: T, psi: T, s: [T; 4]) -> [T; 12] {
    T::encode_euler(phi, theta, psi, s)
}

/// Encodes a Stokes vector given in the θφ frame at `(θ, φ)`.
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
#[inline]
#[must_use]
pub fn decode_frame<M: Frame>(f: M, r: [M::Real; 12]) -> [M::Real; 4] {
    M::Real::decode_matrix(f.columns(), r)
}

/// Decodes `r` into the frame `R(q)`.
#[inline]
#[must_use]
pub fn decode_quaternion<Q: Quaternion>(q: Q, r: [Q::Real; 12]) -> [Q::Real; 4] {
    Q::Real::decode_quaternion(rescale_quaternion(q.scalar_first()), r)
}

/// Decodes `r` into the frame `R_z(φ) R_y(θ) R_z(ψ)`.
#[inline]
#[must_use]
pub fn decode_euler<T: Real>(phi: T, theta: T, psi: T, r: [T; 12]) -> [T; 4] {
    T::decode_euler(phi, theta, psi, r)
}

/// Decodes `r` into the θφ frame at `(θ, φ)`.
#[inline]
#[must_use]
pub fn decode_theta_phi<T: Real>(theta: T, phi: T, r: [T; 12]) -> [T; 4] {
    T::decode_theta_phi(theta, phi, r)
}

/// Decodes `r` into the frame of `field` at the unit direction `w` (kernels as
/// in [`encode_direction`]).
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
pub fn try_encode_frame<M: Frame>(f: M, s: [M::Real; 4]) -> Result<[M::Real; 12], FrameError> {
    check_rotation(f.columns())?;
    Ok(encode_frame(f, s))
}

/// [`encode_frame`] for a frame at the direction `w`, rejecting a frame that is
/// not a rotation or whose third column is not `w`, and a non-unit `w`.
pub fn try_encode_frame_at<D: Direction>(
    w: D,
    f: D::Frame,
    s: [D::Real; 4],
) -> Result<[D::Real; 12], FrameError> {
    check_frame_at(f.columns(), w.components())?;
    Ok(encode_frame(f, s))
}

/// [`decode_frame`], rejecting a frame that is not a rotation.
pub fn try_decode_frame<M: Frame>(f: M, r: [M::Real; 12]) -> Result<[M::Real; 4], FrameError> {
    check_rotation(f.columns())?;
    Ok(decode_frame(f, r))
}

/// [`encode_quaternion`], rejecting `q = 0` and non-finite components of `q`.
pub fn try_encode_quaternion<Q: Quaternion>(
    q: Q,
    s: [Q::Real; 4],
) -> Result<[Q::Real; 12], FrameError> {
    check_quaternion(q.scalar_first())?;
    Ok(encode_quaternion(q, s))
}

/// [`decode_quaternion`], rejecting `q = 0` and non-finite components of `q`.
pub fn try_decode_quaternion<Q: Quaternion>(
    q: Q,
    r: [Q::Real; 12],
) -> Result<[Q::Real; 4], FrameError> {
    check_quaternion(q.scalar_first())?;
    Ok(decode_quaternion(q, r))
}

/// [`rotation`], rejecting `q = 0` and non-finite components of `q`.
pub fn try_rotation<Q: Quaternion>(r: Q) -> Result<[[Q::Real; 12]; 12], FrameError> {
    check_quaternion(r.scalar_first())?;
    Ok(rotation(r))
}

/// [`rotate`], rejecting `q = 0` and non-finite components of `q`.
pub fn try_rotate<Q: Quaternion>(r: Q, v: [Q::Real; 12]) -> Result<[Q::Real; 12], FrameError> {
    check_quaternion(r.scalar_first())?;
    Ok(rotate(r, v))
}

/// `R_S2L2(R)` (Eq. 29): the 12×12 orthogonal matrix with
/// `S2L2(R_S s) = R_S2L2(R) S2L2(s)`; the 10×10 block is `R²ˣ²(D²_{mm′}(R))`
/// with `R²ˣ²(x + iy) = [[x, −y], [y, x]]`.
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
