//! # s2l2 — frame-free polarized spherical harmonics
//!
//! Verified kernels for the degree-2 spin-2 spherical harmonics ₂Y₂ₘ and the
//! Wigner matrix D², the building blocks of the S2L2 representation of Stokes
//! vectors (Yi et al., "Frame-Free Directional Mueller Calculus using Polarized
//! Spherical Harmonics", TOG 2025, supplement Appendix B–C).
//!
//! Every kernel is emitted at compile time by [`s2l2_macros::kernels!`] from an
//! exact symbolic derivation, and the emitted program is proved equal to it; the
//! test tree compares it with an independent 50-digit oracle.
//!
//! ## Conventions (see `docs/conventions.md`)
//! - A frame `F` is a rotation whose columns are `(x̂, ŷ, ω̂)`; ZYZ Euler angles
//!   `(φ, θ, ψ)` mean `F = R_z(φ) R_y(θ) R_z(ψ)`; a quaternion is scalar first
//!   (`q0 + q1 i + q2 j + q3 k`) and acts actively, `F = R(q)`.
//! - `₂Y₂ₘ(F) := ₂Y₂ₘ(θ, φ) e^{−2iψ}` with Goldberg's ₂Y₂ₘ(θ, φ).
//! - `D²_{m′m}(R)` is the Wikipedia/Sakurai matrix, for which
//!   `₂Y₂ₘ(R F) = Σ_{m′} conj(D²_{mm′}(R)) ₂Y₂ₘ′(F)` (Eq. 26).
//!
//! ```
//! use glam::DQuat;
//! let y = s2l2::sh2::quaternion(DQuat::IDENTITY);
//! // At the identity frame only m = −2 is non-zero: √(5/(4π)).
//! assert!((y[0].re - (5.0 / (4.0 * std::f64::consts::PI)).sqrt()).abs() < 1e-15);
//! ```

#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]

// glam is enabled only by `std` or `libm` (it needs one for its math): with
// neither, this is the build's one error, and every item below is left out so
// that nothing else fails.
#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "s2l2 needs a math library: enable the `std` feature (the default) or, for no_std, \
     `libm` (`default-features = false, features = [\"libm\"]`)"
);

/// Each item only where a math library is (`std` or `libm`).
macro_rules! with_math {
    ($($item:item)*) => {
        $(#[cfg(any(feature = "std", feature = "libm"))] $item)*
    };
}

with_math! {
    pub mod batch;
    pub mod frame;
    pub mod frame_field;
    pub mod math;
    pub mod mueller;
    pub mod raw;
    mod real;
    pub mod representation;
    pub mod sh2;
    pub mod stokes;
    pub mod table;
    pub mod wigner;

    pub use frame_field::FrameField;
    pub use num_complex::Complex;
    pub use real::{Direction, Frame, Quaternion, Real};
}

#[cfg(feature = "std")]
pub mod envmap;

/// The README's examples, run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
