//! The emitted kernels over plain arrays, one module per precision.
//!
//! Outputs are `[re, im]` pairs: ₂Y₂ₘ for m = −2…2, and D²_{m′m} with rows
//! m′ = −2…2 and columns m = −2…2; S2L2 vectors are `[r0, …, r11]`, Stokes
//! vectors `[s0, s1, s2, s3]` and frames their columns `[x̂, ŷ, ω̂]`. These are
//! exactly what [`s2l2_macros::kernels!`] emits into any crate (here with
//! `examples = s2l2::raw::…`, so each function's docs carry a doctest of an
//! identity of its kernel); the typed API ([`crate::sh2`], [`crate::wigner`],
//! [`crate::representation`], [`crate::FrameField`]) wraps them. The raw
//! frame-field kernels are the formulas without the typed API's limits: NaN
//! on the field's singular set (see each function).

/// Every kernel of the generator's table in every form, in one precision, with
/// the math module (default `crate::math`) and any further `kernels!` options
/// (`crate::batch` gives `math = crate::math::poly, inline = always`).
macro_rules! all_kernels {
    ($precision:ident, math = $($m:ident)::+ $(, $opt:ident = $($val:ident)::+)*) => {
        s2l2_macros::kernels!(
            precision = $precision,
            all,
            math = $($m)::+
            $(, $opt = $($val)::+)*
        );
    };
    ($precision:ident $(, $opt:ident = $($val:ident)::+)*) => {
        crate::raw::all_kernels!($precision, math = crate::math $(, $opt = $($val)::+)*);
    };
}
pub(crate) use all_kernels;

/// `f64` kernels.
///
/// ```
/// use s2l2::raw::f64 as raw;
/// // The same frame in three forms gives the same ₂Y₂ₘ: θφ, Euler (ψ = 0), quaternion.
/// let (t, p) = (0.9, -2.1);
/// let a = raw::sh2_theta_phi(t, p);
/// let b = raw::sh2_euler(p, t, 0.0);
/// let (h, g) = (t / 2.0, p / 2.0); // q = (cos g, 0, 0, sin g)(cos h, 0, sin h, 0)
/// let q = [g.cos() * h.cos(), -g.sin() * h.sin(), g.cos() * h.sin(), g.sin() * h.cos()];
/// let c = raw::sh2_quaternion(q);
/// for m in 0..5 {
///     for k in 0..2 {
///         assert!((a[m][k] - b[m][k]).abs() < 1e-15 && (a[m][k] - c[m][k]).abs() < 1e-15);
///     }
/// }
/// ```
pub mod f64 {
    all_kernels!(f64, examples = s2l2::raw::f64);
}

/// `f32` kernels (the same programs as [`crate::raw::f64`], rounded in `f32`).
///
/// ```
/// let q = [0.8f64, -0.1, 0.5, 0.3];
/// let r32 = s2l2::raw::f32::encode_quaternion(q.map(|x| x as f32), [1.0, 0.5, -0.25, 0.1]);
/// let r64 = s2l2::raw::f64::encode_quaternion(q, [1.0, 0.5, -0.25, 0.1]);
/// assert!(r32.iter().zip(r64).all(|(a, b)| (*a as f64 - b).abs() < 1e-6));
/// ```
pub mod f32 {
    all_kernels!(f32, examples = s2l2::raw::f32);
}
