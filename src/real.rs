//! The two precisions and the glam types of each.
//!
//! ```
//! use s2l2::{Direction, Frame, Quaternion, Real};
//! // The typed API is generic over these: glam's quaternion is read scalar first.
//! let q = glam::Quat::from_xyzw(0.0, 0.0, 1.0, 0.0);
//! assert_eq!(q.scalar_first(), [0.0, 0.0, 0.0, 1.0]);
//! assert_eq!(glam::DMat3::IDENTITY.columns()[2], glam::DVec3::Z.components());
//! assert_eq!(f32::from_f64(0.5).to_f64(), 0.5);
//! ```

use crate::raw;
use crate::table::shape;

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
    impl Sealed for glam::Quat {}
    impl Sealed for glam::DQuat {}
    impl Sealed for glam::Mat3 {}
    impl Sealed for glam::DMat3 {}
    impl Sealed for glam::Vec3 {}
    impl Sealed for glam::DVec3 {}
}

/// The trait's kernel methods: `fn NAME(params) -> output;` per table entry.
macro_rules! declare_kernels {
    ([] $({
        kernel = $k:ident, form = $f:ident, name = $name:ident, soa = $soa:ident, camel = $c:ident,
        trig = $trig:ident, frame_name = $fname:ident, frame = [$(($p:ident: $ps:tt))+],
        second = [$(($q:ident: $qs:tt))?], output_name = $oname:ident, output = $o:tt,
        lens = [$na:literal $nb:literal $no:literal], summary = $doc:literal,
    })*) => {
        $(
            #[doc(hidden)]
            fn $name($($p: shape!(Self; $ps)),+ $(, $q: shape!(Self; $qs))?) -> shape!(Self; $o);
        )*
    };
}

/// Their implementations: `crate::raw::$t::NAME`.
macro_rules! forward_kernels {
    ([$t:ident] $({
        kernel = $k:ident, form = $f:ident, name = $name:ident, soa = $soa:ident, camel = $c:ident,
        trig = $trig:ident, frame_name = $fname:ident, frame = [$(($p:ident: $ps:tt))+],
        second = [$(($q:ident: $qs:tt))?], output_name = $oname:ident, output = $o:tt,
        lens = [$na:literal $nb:literal $no:literal], summary = $doc:literal,
    })*) => {
        $(
            #[inline]
            fn $name($($p: shape!($t; $ps)),+ $(, $q: shape!($t; $qs))?) -> shape!($t; $o) {
                raw::$t::$name($($p),+ $(, $q)?)
            }
        )*
    };
}

/// `f32` or `f64`, with the raw kernels of that precision.
///
/// ```
/// use s2l2::{sh2, Real};
/// // Works in both precisions; the f32 result is within f32 rounding of the f64 one.
/// fn y0<T: Real>(theta: f64) -> f64 {
///     sh2::theta_phi(T::from_f64(theta), T::from_f64(0.0))[0].re.to_f64()
/// }
/// assert!((y0::<f32>(1.0) - y0::<f64>(1.0)).abs() < 1e-6);
/// ```
pub trait Real:
    crate::math::Float
    + sealed::Sealed
    + crate::table::Flat<Self>
    + Copy
    + Default
    + core::fmt::Debug
    + PartialOrd
    + core::ops::Add<Output = Self>
    + core::ops::Sub<Output = Self>
    + core::ops::Mul<Output = Self>
    + core::ops::Div<Output = Self>
    + core::ops::Neg<Output = Self>
{
    /// The nearest value to `x`.
    ///
    /// ```
    /// use s2l2::Real;
    /// assert_eq!(f32::from_f64(0.1), 0.1_f32); // rounded to nearest
    /// assert_eq!(f32::from_f64(1e300), f32::INFINITY);
    /// ```
    fn from_f64(x: f64) -> Self;
    /// As `f64` (exact).
    ///
    /// ```
    /// use s2l2::Real;
    /// assert_eq!(0.1_f32.to_f64(), 0.100_000_001_490_116_12); // exact widening
    /// ```
    fn to_f64(self) -> f64;
    /// Whether the sign bit is set (true for −0.0).
    ///
    /// ```
    /// use s2l2::Real;
    /// assert!((-0.0_f64).is_sign_negative_() && !0.0_f32.is_sign_negative_());
    /// ```
    fn is_sign_negative_(self) -> bool;
    // The raw kernels of this precision, one method per entry of the kernel table.
    s2l2_macros::for_each_kernel!(declare_kernels);
}

macro_rules! impl_real {
    ($t:ident) => {
        impl Real for $t {
            #[inline]
            fn from_f64(x: f64) -> $t {
                x as $t
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn is_sign_negative_(self) -> bool {
                self.is_sign_negative()
            }
            s2l2_macros::for_each_kernel!(forward_kernels, $t);
        }
    };
}
impl_real!(f32);
impl_real!(f64);

/// `q · 2ᵏ` with the power of two `k` that brings the largest `|q_i|` into
/// `[1, 2)`: exact (no rounding, except components below 2⁻¹⁰²² (f64) or 2⁻¹²⁶
/// (f32) of the largest, which become subnormal and are far under an ulp of
/// it), so a kernel that normalizes by `(q·q)²` gives the same bits for `q` and
/// `c q` for every power of two `c` (up to those subnormal components), and
/// never overflows or underflows. `q = 0` is returned unchanged and `q` with
/// a NaN or infinite component becomes all NaN (the kernels then give NaN).
#[inline]
pub(crate) fn rescale_quaternion<T: Real>(q: [T; 4]) -> [T; 4] {
    if q.iter().any(|x| !x.to_f64().is_finite()) {
        // No rotation: NaN everywhere (an infinite component would otherwise
        // leave outputs that do not read it at 0).
        return [T::from_f64(f64::NAN); 4];
    }
    rescale_pow2(q)
}

/// [`rescale_quaternion`] for any short vector.
#[inline]
pub(crate) fn rescale_pow2<T: Real, const N: usize>(q: [T; N]) -> [T; N] {
    let c = q.map(|x| x.to_f64());
    let m = c.iter().fold(0.0_f64, |m, x| {
        let a = x.abs();
        if a > m {
            a
        } else {
            m
        }
    });
    if !(m > 0.0 && m.is_finite()) || c.iter().any(|x| x.is_nan()) {
        return q;
    }
    // 2^k for k in [-1022, 1023], by its bits.
    let pow2 = |k: i64| f64::from_bits(((k + 1023) as u64) << 52);
    let (c, m) = if m < pow2(-900) {
        (c.map(|x| x * pow2(900)), m * pow2(900))
    } else {
        (c, m)
    };
    // Scale by 2^-e in two steps (2^-1023 itself is subnormal); each
    // intermediate lies between x and its final value, so it rounds no more.
    let e = ((m.to_bits() >> 52) & 0x7ff) as i64 - 1023;
    let (f1, f2) = (pow2(-e / 2), pow2(-e - (-e / 2)));
    c.map(|x| T::from_f64(x * f1 * f2))
}

/// A glam quaternion (`Quat` or `DQuat`), read scalar first: `[w, x, y, z]`.
///
/// ```
/// use s2l2::Quaternion;
/// let q = glam::DQuat::from_rotation_x(1.0);
/// assert_eq!(q.scalar_first(), [q.w, q.x, q.y, q.z]);
/// ```
pub trait Quaternion: sealed::Sealed + Copy {
    /// Its precision.
    type Real: Real;
    /// `[q0, q1, q2, q3] = [w, x, y, z]`.
    ///
    /// ```
    /// use s2l2::Quaternion;
    /// assert_eq!(glam::Quat::from_xyzw(1.0, 2.0, 3.0, 4.0).scalar_first(), [4.0, 1.0, 2.0, 3.0]);
    /// ```
    fn scalar_first(self) -> [Self::Real; 4];
    /// From `[q0, q1, q2, q3]`.
    ///
    /// ```
    /// use s2l2::Quaternion;
    /// let q = glam::DQuat::from_scalar_first([0.5, -0.5, 0.5, 0.5]);
    /// assert_eq!((q.w, q.x, q.y, q.z), (0.5, -0.5, 0.5, 0.5));
    /// assert_eq!(q.scalar_first(), [0.5, -0.5, 0.5, 0.5]);
    /// ```
    fn from_scalar_first(q: [Self::Real; 4]) -> Self;
}

impl Quaternion for glam::Quat {
    type Real = f32;
    #[inline]
    fn scalar_first(self) -> [f32; 4] {
        [self.w, self.x, self.y, self.z]
    }
    #[inline]
    fn from_scalar_first(q: [f32; 4]) -> Self {
        glam::Quat::from_xyzw(q[1], q[2], q[3], q[0])
    }
}

impl Quaternion for glam::DQuat {
    type Real = f64;
    #[inline]
    fn scalar_first(self) -> [f64; 4] {
        [self.w, self.x, self.y, self.z]
    }
    #[inline]
    fn from_scalar_first(q: [f64; 4]) -> Self {
        glam::DQuat::from_xyzw(q[1], q[2], q[3], q[0])
    }
}

/// A glam 3×3 matrix (`Mat3` or `DMat3`) holding a frame: columns `x̂, ŷ, ω̂`.
///
/// ```
/// use s2l2::Frame;
/// // The frame's columns x̂, ŷ, ω̂: a turn by 90° about ẑ maps x̂ to ŷ.
/// let f = glam::DMat3::from_rotation_z(std::f64::consts::FRAC_PI_2);
/// let c = f.columns();
/// assert!((c[0][1] - 1.0).abs() < 1e-16 && c[2] == [0.0, 0.0, 1.0]);
/// ```
pub trait Frame: sealed::Sealed + Copy {
    /// Its precision.
    type Real: Real;
    /// The columns.
    ///
    /// ```
    /// use s2l2::Frame;
    /// let f = glam::Mat3::from_cols_array(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    /// assert_eq!(f.columns()[1], [4.0, 5.0, 6.0]);
    /// ```
    fn columns(self) -> [[Self::Real; 3]; 3];
    /// From columns.
    ///
    /// ```
    /// use s2l2::Frame;
    /// let cols = [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]];
    /// let f = glam::DMat3::from_columns(cols);
    /// assert_eq!(f.x_axis, glam::DVec3::Y);
    /// assert_eq!(f.columns(), cols);
    /// ```
    fn from_columns(cols: [[Self::Real; 3]; 3]) -> Self;
}

impl Frame for glam::Mat3 {
    type Real = f32;
    #[inline]
    fn columns(self) -> [[f32; 3]; 3] {
        self.to_cols_array_2d()
    }
    #[inline]
    fn from_columns(cols: [[f32; 3]; 3]) -> Self {
        glam::Mat3::from_cols_array_2d(&cols)
    }
}

impl Frame for glam::DMat3 {
    type Real = f64;
    #[inline]
    fn columns(self) -> [[f64; 3]; 3] {
        self.to_cols_array_2d()
    }
    #[inline]
    fn from_columns(cols: [[f64; 3]; 3]) -> Self {
        glam::DMat3::from_cols_array_2d(&cols)
    }
}

/// A glam direction vector (`Vec3` or `DVec3`) with its frame and quaternion types.
///
/// ```
/// use s2l2::{Direction, FrameField};
/// // The frame and quaternion types follow the direction's precision.
/// let w = glam::Vec3::new(0.0, 0.6, 0.8);
/// let f: glam::Mat3 = FrameField::Geodesic.frame(w);
/// assert!((f.z_axis - w).length() < 1e-7);
/// assert_eq!(w.components(), [0.0, 0.6, 0.8]);
/// ```
pub trait Direction: sealed::Sealed + Copy {
    /// Its precision.
    type Real: Real;
    /// The matching frame matrix type.
    type Frame: Frame<Real = Self::Real>;
    /// The matching quaternion type.
    type Quat: Quaternion<Real = Self::Real>;
    /// `[x, y, z]`.
    ///
    /// ```
    /// use s2l2::Direction;
    /// assert_eq!(glam::DVec3::new(1.0, -2.0, 0.5).components(), [1.0, -2.0, 0.5]);
    /// ```
    fn components(self) -> [Self::Real; 3];
}

impl Direction for glam::Vec3 {
    type Real = f32;
    type Frame = glam::Mat3;
    type Quat = glam::Quat;
    #[inline]
    fn components(self) -> [f32; 3] {
        self.to_array()
    }
}

impl Direction for glam::DVec3 {
    type Real = f64;
    type Frame = glam::DMat3;
    type Quat = glam::DQuat;
    #[inline]
    fn components(self) -> [f64; 3] {
        self.to_array()
    }
}
