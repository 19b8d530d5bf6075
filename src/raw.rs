//! The emitted kernels over plain arrays, one module per precision.
//!
//! Outputs are `[re, im]` pairs: ₂Y₂ₘ for m = −2…2, and D²_{m′m} with rows
//! m′ = −2…2 and columns m = −2…2; S2L2 vectors are `[r0, …, r11]` and Stokes
//! vectors `[s0, s1, s2, s3]`. These are exactly what
//! [`s2l2_macros::kernels!`] emits into any crate; the typed API
//! ([`crate::sh2`], [`crate::wigner`], [`crate::representation`]) wraps them.

/// Every kernel in every form, in one precision, with the math module (default
/// `crate::math`) and any further `kernels!` options (`crate::batch` gives
/// `math = crate::math::poly, inline = always`).
macro_rules! all_kernels {
    ($precision:ident, math = $($m:ident)::+ $(, $opt:ident = $val:ident)*) => {
        s2l2_macros::kernels!(
            precision = $precision,
            sh2(theta_phi, euler, quaternion, matrix),
            wigner_d2(euler, quaternion, matrix),
            encode(
                theta_phi,
                euler,
                quaternion,
                matrix,
                upper,
                geodesic_lower,
                duff_lower
            ),
            decode(
                theta_phi,
                euler,
                quaternion,
                matrix,
                upper,
                geodesic_lower,
                duff_lower
            ),
            math = $($m)::+
            $(, $opt = $val)*
        );
    };
    ($precision:ident $(, $opt:ident = $val:ident)*) => {
        crate::raw::all_kernels!($precision, math = crate::math $(, $opt = $val)*);
    };
}
pub(crate) use all_kernels;

/// `f64` kernels.
pub mod f64 {
    all_kernels!(f64);
}

/// `f32` kernels.
pub mod f32 {
    all_kernels!(f32);
}
