//! The one place where the crate gets its floating-point functions.
//!
//! The emitted θφ and Euler kernels call [`sin_cos`]; quaternion and matrix
//! kernels use only `+ − × ÷`. Frame fields and conversions use the other
//! functions of [`Float`]. With the `std` feature (the default) the standard
//! library is used (its `sin_cos` is correctly argument-reduced, accurate for
//! 1e15 rad). Without `std`, the `libm` feature supplies the same functions from
//! the pure-Rust [`libm`](https://docs.rs/libm) crate (also correctly argument
//! reduced; `fma` is the correctly rounded software fused multiply-add), so the
//! crate builds on `no_std` targets:
//! `s2l2 = { default-features = false, features = ["libm"] }`. When both are
//! enabled, `std` wins. Building with neither is a compile error.

/// The floating-point functions the crate needs, for `f32` and `f64`.
pub trait Float: Copy {
    /// `(sin x, cos x)`.
    fn sin_cos_(self) -> (Self, Self);
    /// Square root.
    fn sqrt_(self) -> Self;
    /// `atan2(self, x)`.
    fn atan2_(self, x: Self) -> Self;
    /// Fused multiply-add `self · a + b` (one rounding).
    fn mul_add_(self, a: Self, b: Self) -> Self;
}

macro_rules! impl_float {
    ($t:ident) => {
        #[cfg(feature = "std")]
        impl Float for $t {
            #[inline]
            fn sin_cos_(self) -> ($t, $t) {
                $t::sin_cos(self)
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
                libm::$sincos(self)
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

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("s2l2 needs its math from `std` (default feature) or `libm` (for no_std)");

/// `(sin x, cos x)`. NaN or ±∞ in gives NaN out.
#[inline]
#[must_use]
pub fn sin_cos<T: Float>(x: T) -> (T, T) {
    x.sin_cos_()
}
