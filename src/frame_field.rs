//! Frame fields (Appendix A and E): a direction ω ↦ a frame `F = [x̂, ŷ, ω̂]`.
//!
//! | field | formula | singular set | value returned there |
//! |---|---|---|---|
//! | [`FrameField::ThetaPhi`] | `R_z(φ) R_y(θ)` (Eq. 1a): x̂ = ∂ω/∂θ, ŷ = ∂ω/∂φ / sin θ | both poles | the limit along φ = 0: `R_y(0)`, `R_y(π)` |
//! | [`FrameField::PhiTheta`] | `R_z(φ) R_y(θ) R_z(π/2)` (Eq. 1b, 37) | both poles | the limit along φ = 0 |
//! | [`FrameField::Geodesic`] | `R_z(φ) R_y(θ) R_z(−φ)` (Eq. 1c, 35): parallel transport of F_g from ẑ | south pole (winding 2) | `R_y(π)` (limit along φ = 0) |
//! | [`FrameField::Duff`] | Duff et al. 2017 = Mitsuba 3 `coordinate_system` (Eq. 1d, 36) | the equator z = ±0 (sign of z decides, as in Mitsuba) | itself (total) |
//! | [`FrameField::Perspective`] | x̂ = normalize(u × ω), ŷ = ω × x̂ (Eq. 33, Mitsuba-perspective) | ω = ±u | the Duff frame |
//! | [`FrameField::CubeMap`] | Eq. 34: perspective with u = −ŷ_g on the top (+z) face, +ŷ_g on the bottom face, ẑ_g elsewhere | the boundaries of the top and bottom faces | face by the rule below |
//!
//! Cube-map faces: ω is on the top face when `z > 0`, `z ≥ |x|` and `z ≥ |y|`, on the bottom
//! face when `z < 0`, `−z ≥ |x|` and `−z ≥ |y|` (edges and corners belong to the top/bottom
//! faces), and on a side face otherwise.
//!
//! All fields are trig-free. ω is expected to be a unit vector (the fields do not normalize
//! it); for finite input the result is finite, never NaN. The third column of every frame is ω.
//!
//! ```
//! use glam::{DMat3, DVec3};
//! use s2l2::FrameField;
//! let w = DVec3::new(0.48, -0.6, 0.64); // a unit direction
//! for f in [FrameField::ThetaPhi, FrameField::PhiTheta, FrameField::Geodesic, FrameField::Duff,
//!           FrameField::Perspective { up: [0.0, 1.0, 0.0] }, FrameField::CubeMap] {
//!     let m: DMat3 = f.frame(w);
//!     // The third column is ω, and the frame is a rotation (orthonormal, right-handed).
//!     assert_eq!(m.z_axis, w);
//!     assert!((m.transpose() * m).abs_diff_eq(DMat3::IDENTITY, 1e-15), "{f:?}");
//!     assert!((m.determinant() - 1.0).abs() < 1e-15, "{f:?}");
//! }
//! ```

use crate::real::{Direction, Frame, Quaternion, Real};

/// A frame field. A small closed set; see the module table for formulas and singularities.
///
/// ```
/// use s2l2::FrameField;
/// // The values on the singular sets (module table), exactly.
/// let (n, s) = ([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]);
/// let r_y_pi = [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]; // R_y(π), columns
/// assert_eq!(FrameField::ThetaPhi.columns(n), [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], n]);
/// assert_eq!(FrameField::ThetaPhi.columns(s), r_y_pi);
/// assert_eq!(FrameField::Geodesic.columns(s), r_y_pi);
/// // The perspective field at ω = ±up is the Duff frame.
/// let p = FrameField::Perspective { up: [0.0, 0.0, 2.0] };
/// assert_eq!(p.columns(s), FrameField::Duff.columns(s));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum FrameField {
    /// θφ field (Eq. 1a).
    ThetaPhi,
    /// φθ field (Eq. 1b, 37): the θφ frame turned by π/2 about ω.
    PhiTheta,
    /// Geodesic field (Eq. 1c, 35).
    Geodesic,
    /// Duff et al.'s field, bit-compatible with Mitsuba 3 (Eq. 1d, 36).
    Duff,
    /// Mitsuba-perspective field with up vector `up` (Eq. 33); `up` need not be unit.
    Perspective {
        /// The camera's up vector.
        up: [f64; 3],
    },
    /// Cube-map field (Eq. 34; the top face is the +z face).
    CubeMap,
}

type V<T> = [T; 3];

/// `a × b`, in this operation order (the crate's one copy: the frame fields, the batch
/// loops' fields and the environment maps all call it, so they round alike).
#[inline(always)]
pub(crate) fn cross<T: Real>(a: V<T>, b: V<T>) -> V<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `a · b`, summed left to right (the crate's one copy, as [`cross`]).
#[inline(always)]
pub(crate) fn dot<T: Real>(a: V<T>, b: V<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn zero<T: Real>() -> T {
    T::from_f64(0.0)
}

fn one<T: Real>() -> T {
    T::from_f64(1.0)
}

/// `(ρ, cos φ, sin φ)` of ω's projection `(x, y)`, with φ = 0 where `ρ = 0` (the poles).
fn azimuth<T: Real>(x: T, y: T) -> (T, T, T) {
    let rho = (x * x + y * y).sqrt_();
    if rho > zero() {
        (rho, x / rho, y / rho)
    } else {
        (rho, one(), zero())
    }
}

/// θφ frame columns `[x̂, ŷ, ω]` (poles: φ = 0).
fn theta_phi<T: Real>(w: V<T>) -> [V<T>; 3] {
    let [x, y, z] = w;
    let (rho, c, s) = azimuth(x, y);
    // At a pole (ρ = 0) x̂ = (z, 0, 0): R_y(0) or R_y(π).
    let xh = if rho > zero() {
        [z * c, z * s, -rho]
    } else {
        [z, zero(), zero()]
    };
    [xh, [-s, c, zero()], w]
}

/// Geodesic frame: the minimal rotation taking ẑ to ω, `I + [k]× + [k]×²/(1 + z)`
/// with `k = ẑ × ω`. Written with `x²/(1 + z) = (1 − z) cos²φ` (exact on the unit
/// sphere), so that the rounding of ω is not amplified near the south pole; at the
/// poles (`ρ = 0`) φ = 0 is used, which gives `R_y(π)` at the south pole. The diagonal
/// is `1 − (1 − z) cos²φ` where z's sign bit is clear and `sin²φ + z cos²φ` (equal on
/// the unit sphere) where it is set: there `1 − z` is near 2 and would double the
/// rounding of `cos²φ` (f32 frames off orthonormal by up to 1.3e−6 otherwise).
fn geodesic<T: Real>(w: V<T>) -> [V<T>; 3] {
    let [x, y, z] = w;
    let (_, c, s) = azimuth(x, y);
    let t = one::<T>() - z;
    let xy = -(t * c * s);
    let (cc, ss) = (c * c, s * s);
    let (xx, yy) = if z.is_sign_negative_() {
        (ss + z * cc, cc + z * ss)
    } else {
        (one::<T>() - t * cc, one::<T>() - t * ss)
    };
    [[xx, xy, -x], [xy, yy, -y], w]
}

/// Duff et al. / Mitsuba 3 `coordinate_system(ω)`, operation for operation:
/// `sign = copysign(1, z)`, `a = −1/(sign + z)`, `b = x y a`,
/// `s = (mulsign(x² a, z) + 1, mulsign(b, z), mulsign_neg(x, z))`,
/// `t = (b, fma(y, y a, sign), −y)`.
fn duff<T: Real>(w: V<T>) -> [V<T>; 3] {
    let [x, y, z] = w;
    let neg = z.is_sign_negative_();
    let sign = if neg { -one::<T>() } else { one() };
    let a = -(one::<T>() / (sign + z));
    let b = x * y * a;
    let mulsign = |v: T| if neg { -v } else { v };
    let s = [
        mulsign(x * x * a) + one(),
        mulsign(b),
        if neg { x } else { -x },
    ];
    let t = [b, y.mul_add_(y * a, sign), -y];
    [s, t, w]
}

/// `x̂ = normalize(u × ω)`, `ŷ = ω × x̂`; the Duff frame where `u × ω = 0` (or
/// is not finite). `u` and `u × ω` are rescaled by powers of two (exact), so any
/// finite non-zero `u` works without overflow or underflow, and `u × ω` is
/// projected onto the plane ⊥ ω (a rounding-level correction, which matters
/// near ω = ±u, where the rounding of `u × ω` is large against it), so the
/// frame is orthonormal everywhere off the singular set.
fn perspective<T: Real>(w: V<T>, up: V<T>) -> [V<T>; 3] {
    let up = crate::real::rescale_pow2(up);
    let c0 = crate::real::rescale_pow2(cross(up, w));
    let d = dot(c0, w);
    let c = crate::real::rescale_pow2([c0[0] - d * w[0], c0[1] - d * w[1], c0[2] - d * w[2]]);
    let n = dot(c, c).sqrt_();
    let usable = n > zero() && n.to_f64().is_finite();
    if !usable {
        return duff(w);
    }
    let xh = [c[0] / n, c[1] / n, c[2] / n];
    [xh, cross(w, xh), w]
}

/// The cube-map up vector of Eq. 34 at ω (the face rule of the module docs), written with
/// selects of computed values so that the batch loops (`batch::fields`) and the resampler's
/// f32 paths (`envmap::resample::texels`), which call it too, vectorize. `|x|` is `x` or `−x` by its
/// sign (−0 stays −0, which compares equal to +0); NaN compares false, giving a side face.
#[inline(always)]
pub(crate) fn cube_up<T: Real>(w: V<T>) -> V<T> {
    let sel = |c: bool, a: T, b: T| if c { a } else { b };
    let [x, y, z] = w;
    let ax = sel(x < zero(), -x, x);
    let ay = sel(y < zero(), -y, y);
    let nz = -z;
    let top = z > zero() && z >= ax && z >= ay;
    let bottom = z < zero() && nz >= ax && nz >= ay;
    [
        zero(),
        sel(top, -one::<T>(), sel(bottom, one(), zero())),
        sel(top || bottom, zero(), one()),
    ]
}

impl FrameField {
    /// The frame columns `[x̂, ŷ, ω]` at a unit direction `w` (arrays).
    ///
    /// ```
    /// use s2l2::FrameField;
    /// let (t, p) = (1.1_f64, -2.3_f64);
    /// let w = [t.sin() * p.cos(), t.sin() * p.sin(), t.cos()];
    /// let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|k| (a[k] - b[k]).abs() < 1e-15);
    /// // θφ (Eq. 1a): x̂ = ∂ω/∂θ, ŷ = ∂ω/∂φ / sin θ.
    /// let [x, y, _] = FrameField::ThetaPhi.columns(w);
    /// assert!(close(x, [t.cos() * p.cos(), t.cos() * p.sin(), -t.sin()]));
    /// assert!(close(y, [-p.sin(), p.cos(), 0.0]));
    /// // φθ is the perspective field with up ẑ (and θφ turned by π/2: x̂ = ŷ_θφ).
    /// let [a, b, _] = FrameField::Perspective { up: [0.0, 0.0, 1.0] }.columns(w);
    /// assert_eq!(FrameField::PhiTheta.columns(w)[0], y);
    /// assert!(close(a, y) && close(b, x.map(|c| -c)));
    /// ```
    #[must_use]
    pub fn columns<T: Real>(self, w: [T; 3]) -> [[T; 3]; 3] {
        match self {
            FrameField::ThetaPhi => theta_phi(w),
            FrameField::PhiTheta => {
                let [xh, yh, w] = theta_phi(w);
                [yh, xh.map(|c| -c), w]
            }
            FrameField::Geodesic => geodesic(w),
            FrameField::Duff => duff(w),
            FrameField::Perspective { up } => {
                perspective(w, crate::real::rescale_pow2(up).map(T::from_f64))
            }
            FrameField::CubeMap => perspective(w, cube_up(w)),
        }
    }

    /// The frame at a unit direction, as a glam matrix (`Mat3` for `Vec3`, `DMat3` for `DVec3`).
    ///
    /// ```
    /// use glam::DVec3;
    /// use s2l2::FrameField;
    /// let f = FrameField::Geodesic.frame(DVec3::Z);
    /// assert_eq!(f, glam::DMat3::IDENTITY);
    /// ```
    #[must_use]
    pub fn frame<D: Direction>(self, w: D) -> D::Frame {
        D::Frame::from_columns(self.columns(w.components()))
    }

    /// The frame as a unit quaternion (see [`crate::frame::to_quaternion`]).
    ///
    /// ```
    /// use glam::{DQuat, DVec3};
    /// use s2l2::FrameField;
    /// // The geodesic frame at ω(θ, φ) is R_z(φ) R_y(θ) R_z(−φ) (Eq. 35), scalar part ≥ 0.
    /// let (t, p) = (2.5_f64, -0.7_f64);
    /// let w = DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos());
    /// let r = DQuat::from_rotation_z(p) * DQuat::from_rotation_y(t) * DQuat::from_rotation_z(-p);
    /// let q = FrameField::Geodesic.quaternion(w);
    /// assert!(q.abs_diff_eq(r, 1e-15) && q.w >= 0.0);
    /// ```
    #[must_use]
    pub fn quaternion<D: Direction>(self, w: D) -> D::Quat {
        D::Quat::from_scalar_first(crate::frame::to_quaternion(self.columns(w.components())))
    }

    /// The frame as ZYZ Euler angles `(φ, θ, ψ)` (see [`crate::frame::to_euler`]).
    ///
    /// ```
    /// use glam::DVec3;
    /// use s2l2::FrameField;
    /// let (t, p) = (0.8_f64, 2.0_f64);
    /// let w = DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos());
    /// // θφ is R_z(φ) R_y(θ): angles (φ, θ, 0); geodesic is R_z(φ) R_y(θ) R_z(−φ).
    /// let (a, b, c) = FrameField::ThetaPhi.euler(w);
    /// assert!((a - p).abs() < 1e-14 && (b - t).abs() < 1e-14 && c.abs() < 1e-14);
    /// let (a, b, c) = FrameField::Geodesic.euler(w);
    /// assert!((a - p).abs() < 1e-14 && (b - t).abs() < 1e-14 && (c + p).abs() < 1e-14);
    /// ```
    #[must_use]
    pub fn euler<D: Direction>(self, w: D) -> (D::Real, D::Real, D::Real) {
        crate::frame::to_euler(self.columns(w.components()))
    }
}

/// The command-line and spec names of the fields, in declaration order: `theta_phi`,
/// `phi_theta`, `geodesic`, `duff`, `perspective` (written `perspective=X,Y,Z` with its up
/// vector) and `cubemap`.
impl FrameField {
    /// Every name [`FrameField::from_str`](core::str::FromStr::from_str) accepts without a
    /// value, in declaration order.
    pub const NAMES: [&'static str; 6] = [
        "theta_phi",
        "phi_theta",
        "geodesic",
        "duff",
        "perspective",
        "cubemap",
    ];

    /// The name of the field (for [`FrameField::Perspective`], without its up vector).
    ///
    /// ```
    /// use s2l2::FrameField;
    /// assert_eq!(FrameField::CubeMap.name(), "cubemap");
    /// assert_eq!(FrameField::Perspective { up: [0.0, 1.0, 0.0] }.name(), "perspective");
    /// ```
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            FrameField::ThetaPhi => Self::NAMES[0],
            FrameField::PhiTheta => Self::NAMES[1],
            FrameField::Geodesic => Self::NAMES[2],
            FrameField::Duff => Self::NAMES[3],
            FrameField::Perspective { .. } => Self::NAMES[4],
            FrameField::CubeMap => Self::NAMES[5],
        }
    }
}

/// The name; the perspective field as `perspective=X,Y,Z` (each component in shortest
/// round-trip form), so that parsing the text gives the field back.
///
/// ```
/// use s2l2::FrameField;
/// let p = FrameField::Perspective { up: [0.0, -1.0, 0.5] };
/// assert_eq!(p.to_string(), "perspective=0,-1,0.5");
/// assert_eq!(p.to_string().parse::<FrameField>(), Ok(p));
/// assert_eq!(FrameField::ThetaPhi.to_string(), "theta_phi");
/// ```
impl core::fmt::Display for FrameField {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            FrameField::Perspective { up: [x, y, z] } => write!(f, "perspective={x},{y},{z}"),
            field => f.write_str(field.name()),
        }
    }
}

/// Why a text is not a frame field ([`FrameField`]'s `FromStr`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParseFrameFieldError {
    /// Not one of [`FrameField::NAMES`] nor `perspective=X,Y,Z`.
    Unknown,
    /// `perspective=X,Y,Z` whose value is not three finite numbers, not all zero.
    BadUp,
}

impl core::fmt::Display for ParseFrameFieldError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::Unknown => {
                "unknown frame field (expected theta_phi, phi_theta, geodesic, duff, \
                 perspective, perspective=X,Y,Z or cubemap)"
            }
            Self::BadUp => {
                "the up vector of perspective=X,Y,Z must be three finite numbers separated \
                 by commas, not all zero"
            }
        })
    }
}

impl core::error::Error for ParseFrameFieldError {}

/// Parses a name of [`FrameField::NAMES`] or its kebab-case alias (`theta-phi`;
/// `perspective` has the up vector `0,0,1`) or
/// `perspective=X,Y,Z` (an up vector of three finite numbers, not all zero, need not be unit;
/// white space around each number is allowed).
///
/// ```
/// use s2l2::frame_field::ParseFrameFieldError;
/// use s2l2::FrameField;
/// assert_eq!("geodesic".parse(), Ok(FrameField::Geodesic));
/// assert_eq!("theta_phi".parse(), Ok(FrameField::ThetaPhi));
/// assert_eq!("theta-phi".parse(), Ok(FrameField::ThetaPhi));
/// assert_eq!("perspective".parse(), Ok(FrameField::Perspective { up: [0.0, 0.0, 1.0] }));
/// assert_eq!("perspective=1, 0,2".parse(), Ok(FrameField::Perspective { up: [1.0, 0.0, 2.0] }));
/// assert_eq!("mitsuba".parse::<FrameField>(), Err(ParseFrameFieldError::Unknown));
/// assert_eq!("perspective=0,0,0".parse::<FrameField>(), Err(ParseFrameFieldError::BadUp));
/// assert_eq!("perspective=1,2".parse::<FrameField>(), Err(ParseFrameFieldError::BadUp));
/// ```
impl core::str::FromStr for FrameField {
    type Err = ParseFrameFieldError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if let Some(up) = s.strip_prefix("perspective=") {
            return parse_up(up).map(|up| FrameField::Perspective { up });
        }
        Ok(match s {
            "theta_phi" | "theta-phi" => FrameField::ThetaPhi,
            "phi_theta" | "phi-theta" => FrameField::PhiTheta,
            "geodesic" => FrameField::Geodesic,
            "duff" => FrameField::Duff,
            "perspective" => FrameField::Perspective {
                up: [0.0, 0.0, 1.0],
            },
            "cubemap" => FrameField::CubeMap,
            _ => return Err(ParseFrameFieldError::Unknown),
        })
    }
}

/// `X,Y,Z`: three finite numbers, not all zero.
fn parse_up(s: &str) -> Result<[f64; 3], ParseFrameFieldError> {
    let mut parts = s.split(',');
    let mut up = [0.0f64; 3];
    for c in &mut up {
        let part = parts.next().ok_or(ParseFrameFieldError::BadUp)?;
        *c = part
            .trim()
            .parse()
            .map_err(|_| ParseFrameFieldError::BadUp)?;
    }
    let finite = up.iter().all(|c| c.is_finite());
    if parts.next().is_some() || !finite || up == [0.0; 3] {
        return Err(ParseFrameFieldError::BadUp);
    }
    Ok(up)
}
