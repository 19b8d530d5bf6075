//! The one place where the kernels get their transcendental functions.
//!
//! The emitted θφ and Euler kernels call [`sin_cos`]; quaternion and matrix
//! kernels use only `+ − × ÷`. With the `std` feature the standard library's
//! correctly argument-reduced `sin_cos` is used (accurate for huge angles such as
//! 1e15 rad).

/// Floats with a simultaneous sine and cosine.
pub trait SinCos: Copy {
    /// `(sin x, cos x)`.
    fn sin_cos_(self) -> (Self, Self);
}

#[cfg(feature = "std")]
impl SinCos for f32 {
    #[inline]
    fn sin_cos_(self) -> (f32, f32) {
        f32::sin_cos(self)
    }
}

#[cfg(feature = "std")]
impl SinCos for f64 {
    #[inline]
    fn sin_cos_(self) -> (f64, f64) {
        f64::sin_cos(self)
    }
}

/// `(sin x, cos x)`. NaN or ±∞ in gives NaN out.
#[inline]
#[must_use]
pub fn sin_cos<T: SinCos>(x: T) -> (T, T) {
    x.sin_cos_()
}
