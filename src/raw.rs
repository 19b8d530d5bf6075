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

/// Every kernel in every form, in one precision, with any further `kernels!`
/// options (`crate::batch` adds `inline = always`).
macro_rules! all_kernels {
    ($precision:ident $(, $opt:ident = $($val:ident)::+)*) => {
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
            math = crate::math
            $(, $opt = $($val)::+)*
        );
    };
}
pub(crate) use all_kernels;

/// The frame fields' kernels, in one precision with doc examples through `$path`.
macro_rules! frame_kernels {
    ($precision:ident, $($path:ident)::+) => {
        s2l2_macros::kernels!(
            precision = $precision,
            frame(
                upper,
                geodesic_lower,
                duff_lower,
                theta_phi_field,
                phi_theta_field,
                perspective
            ),
            math = crate::math,
            examples = $($path)::+
        );
    };
}

/// `f64` kernels.
pub mod f64 {
    all_kernels!(f64, examples = s2l2::raw::f64);
    frame_kernels!(f64, s2l2::raw::f64);
}

/// `f32` kernels.
pub mod f32 {
    all_kernels!(f32, examples = s2l2::raw::f32);
    frame_kernels!(f32, s2l2::raw::f32);
}
