//! The one place where the crate gets its floating-point functions.
//!
//! The emitted θφ and Euler kernels call [`sin_cos`]; quaternion and matrix
//! kernels use only `+ − × ÷`. Frame fields and conversions use the other
//! functions of [`Float`]. For |x| ≤ [`SIN_COS_POLY_LIMIT`] (2²⁰ rad) [`sin_cos`]
//! is the crate's own branch-free polynomial (`src/math/sincos.rs`: Cody–Waite
//! reduction by π/2, the FreeBSD msun kernels; max error 0.774 ulp in `f64`,
//! 0.501 ulp in `f32`), the same bits with and without `std`, so that the
//! batch loops ([`crate::batch`]) can vectorize it and still give the scalar
//! kernels' bits. Beyond that (and for ±∞, NaN), and for the other functions,
//! with the `std` feature (the default) the standard library is used (its
//! `sin_cos` is correctly argument-reduced, accurate for 1e15 rad). Without
//! `std`, the `libm` feature supplies the same functions from the pure-Rust
//! [`libm`](https://docs.rs/libm) crate (also correctly argument reduced; `fma`
//! is the correctly rounded software fused multiply-add), so the crate builds on
//! `no_std` targets:
//! `s2l2 = { default-features = false, features = ["libm"] }`. When both are
//! enabled, `std` wins. Building with neither is a compile error (`src/lib.rs`).
//!
//! ```
//! let (s, c) = s2l2::math::sin_cos(std::f64::consts::FRAC_PI_6);
//! assert!((s - 0.5).abs() < 1e-16 && (c - 0.75f64.sqrt()).abs() < 1e-16);
//! ```

mod sincos;
pub use sincos::SIN_COS_POLY_LIMIT;
pub(crate) use sincos::{poly, Poly};

/// The floating-point functions the crate needs, for `f32` and `f64`.
///
/// ```
/// use s2l2::math::Float;
/// // Generic code over f32 and f64 with the crate's math (std or libm).
/// fn hypot<T: Float + core::ops::Add<Output = T> + core::ops::Mul<Output = T>>(a: T, b: T) -> T {
///     (a * a + b * b).sqrt_()
/// }
/// assert_eq!(hypot(3.0_f32, 4.0), 5.0);
/// assert_eq!(hypot(5.0_f64, 12.0), 13.0);
/// ```
pub trait Float: Copy {
    /// `(sin x, cos x)`: the crate's polynomial for |x| ≤ [`SIN_COS_POLY_LIMIT`],
    /// otherwise the `std` or `libm` function.
    ///
    /// ```
    /// use s2l2::math::Float;
    /// assert_eq!(0.0_f64.sin_cos_(), (0.0, 1.0));
    /// // Argument-reduced exactly: sin(1e15) = 0.858272793170235835… (mpmath, 30 digits).
    /// assert!((1e15_f64.sin_cos_().0 - 0.858_272_793_170_235_8).abs() < 2e-16);
    /// ```
    fn sin_cos_(self) -> (Self, Self);
    /// Square root.
    ///
    /// ```
    /// use s2l2::math::Float;
    /// assert_eq!(2.0_f64.sqrt_(), std::f64::consts::SQRT_2); // correctly rounded
    /// assert!((-1.0_f32).sqrt_().is_nan());
    /// ```
    fn sqrt_(self) -> Self;
    /// `atan2(self, x)`.
    ///
    /// ```
    /// use s2l2::math::Float;
    /// assert_eq!(1.0_f64.atan2_(1.0), std::f64::consts::FRAC_PI_4);
    /// assert_eq!(0.0_f64.atan2_(-1.0), std::f64::consts::PI);
    /// ```
    fn atan2_(self, x: Self) -> Self;
    /// Fused multiply-add `self · a + b` (one rounding).
    ///
    /// ```
    /// use s2l2::math::Float;
    /// // One rounding: 0.1 · 10 − 1 is the representation error of 0.1 (2⁻⁵⁴), not 0.
    /// assert_eq!(0.1_f64.mul_add_(10.0, -1.0), 2f64.powi(-54));
    /// ```
    fn mul_add_(self, a: Self, b: Self) -> Self;
}

macro_rules! impl_float {
    ($t:ident) => {
        #[cfg(feature = "std")]
        impl Float for $t {
            #[inline]
            fn sin_cos_(self) -> ($t, $t) {
                if sincos::Poly::in_range(self) {
                    sincos::Poly::sin_cos_poly(self)
                } else {
                    $t::sin_cos(self)
                }
            }
            #[inline]
            fn sqrt_(self) -> $t {
                $t::sqrt(self)
            }
            #[inline]
            fn atan2_(self, x: $t) -> $t {
                $t::atan2(self, x)
            }
            #[inline]
            fn mul_add_(self, a: $t, b: $t) -> $t {
                $t::mul_add(self, a, b)
            }
        }
    };
}
impl_float!(f32);
impl_float!(f64);

macro_rules! impl_float_libm {
    ($t:ident, $sincos:ident, $sqrt:ident, $atan2:ident, $fma:ident) => {
        #[cfg(all(feature = "libm", not(feature = "std")))]
        impl Float for $t {
            #[inline]
            fn sin_cos_(self) -> ($t, $t) {
                if sincos::Poly::in_range(self) {
                    sincos::Poly::sin_cos_poly(self)
                } else {
                    libm::$sincos(self)
                }
            }
            #[inline]
            fn sqrt_(self) -> $t {
                libm::$sqrt(self)
            }
            #[inline]
            fn atan2_(self, x: $t) -> $t {
                libm::$atan2(self, x)
            }
            #[inline]
            fn mul_add_(self, a: $t, b: $t) -> $t {
                libm::$fma(self, a, b)
            }
        }
    };
}
impl_float_libm!(f32, sincosf, sqrtf, atan2f, fmaf);
impl_float_libm!(f64, sincos, sqrt, atan2, fma);

/// `(sin x, cos x)`. NaN or ±∞ in gives NaN out.
///
/// ```
/// let (s, c) = s2l2::math::sin_cos(0.5_f32);
/// assert!((s * s + c * c - 1.0).abs() < 1e-7);
/// let (s, c) = s2l2::math::sin_cos(f64::INFINITY);
/// assert!(s.is_nan() && c.is_nan());
/// ```
#[inline]
#[must_use]
pub fn sin_cos<T: Float>(x: T) -> (T, T) {
    x.sin_cos_()
}

/// `√x`, correctly rounded (IEEE 754); NaN for x < −0, `sqrt(−0) = −0`.
///
/// ```
/// assert_eq!(s2l2::math::sqrt(2.0_f64), std::f64::consts::SQRT_2);
/// assert_eq!(s2l2::math::sqrt(-0.0_f32).to_bits(), (-0.0_f32).to_bits());
/// assert!(s2l2::math::sqrt(-1.0_f32).is_nan());
/// ```
#[inline]
#[must_use]
pub fn sqrt<T: Float>(x: T) -> T {
    x.sqrt_()
}
