//! Batch kernels: every kernel of the crate over slices, with run-time CPU
//! dispatch and (feature `rayon`) parallel execution.
//!
//! ```
//! use s2l2::batch::Batch;
//! let q = [[1.0f32, 0.0, 0.0, 0.0]; 3]; // quaternions, scalar first
//! let s = [[1.0f32, 0.5, 0.0, 0.0]; 3]; // Stokes vectors in the frames R(q)
//! let mut r = [[0.0f32; 12]; 3];
//! Batch::<f32>::new().encode_quaternion(&q, &s, &mut r)?;
//! assert_eq!(r[0], s2l2::raw::f32::encode_quaternion(q[0], s[0]));
//! # Ok::<(), s2l2::batch::BatchError>(())
//! ```
//!
//! ## What is computed
//!
//! Item `i` of every output is bit for bit the scalar kernel of the same name
//! ([`crate::raw`]) at item `i` of the inputs, at every dispatch [`Level`]: the
//! loops call the same generated code as the scalar API (the `kernels!` macro,
//! here asked for `inline = always` so that each `#[target_feature]` clone of a
//! loop compiles the kernel with that clone's instructions). Rust never contracts
//! `a * b + c` into a fused multiply-add, so the AVX2+FMA and AVX-512 clones round
//! exactly as the portable one.
//!
//! The frame-field and direction-plus-field functions are bit for bit
//! [`crate::FrameField::columns`] and [`crate::representation::encode_direction`] /
//! `decode_direction`, but not through them: the field is matched once per call,
//! and each field has its own loop. The frame fields are `columns`' formulas with
//! their `if`s as selects (`src/batch/fields.rs`); the geodesic and Duff direction
//! forms evaluate both emitted hemisphere kernels (`encode_upper` and
//! `encode_geodesic_lower` / `encode_duff_lower`) and select by the sign bit of z,
//! the other fields go through their frame and the matrix form. The few inputs
//! where these formulas would differ from the scalar functions — the geodesic
//! field within ~1e-9 rad of the south pole, perspective and cube-map directions
//! with ω ∥ u or `u × ω` outside the normal range, non-finite inputs there — are
//! flagged per item and recomputed by the scalar function in a second pass over
//! each block of items, so the main pass stays branch-free and vectorizes.
//!
//! The θφ and Euler forms are the emitted kernels with `math =
//! crate::math::poly`: their `sin_cos` is the crate's branch-free polynomial
//! (`src/math/sincos.rs`) without its range test, which is what
//! [`crate::math::sin_cos`] computes for |x| ≤ [`crate::math::SIN_COS_POLY_LIMIT`]
//! (2²⁰ rad). Items with an angle beyond it, ±∞ or NaN (where the scalar
//! `sin_cos` is the std or libm function) are flagged and recomputed by the
//! scalar kernel ([`crate::raw`]) in the same second pass.
//!
//! ## Layouts
//!
//! Each kernel comes in two layouts, both writing into slices the caller owns (no
//! allocation):
//! - **array of structs** (`sh2_quaternion`, `encode_quaternion`, …): one slice
//!   per argument, whose items are arrays (`[T; 4]` quaternions scalar first,
//!   `[T; 4]` Stokes vectors, `[[T; 3]; 3]` frame columns, `[T; 3]` directions,
//!   `[T; 2]` (θ, φ), `[T; 3]` (φ, θ, ψ)) or glam values (`Quat`/`DQuat`,
//!   `Mat3`/`DMat3`, `Vec3`/`DVec3`; see [`AsArray`]); outputs are the scalar
//!   kernels' arrays.
//! - **struct of arrays** (`…_soa`): one slice per component, in the order of
//!   the array-of-structs item (a matrix is 9 slices, column by column:
//!   `F_00, F_10, F_20, F_01, …`); outputs likewise, ₂Y₂ₘ as 10 slices
//!   `re(m = −2), im(m = −2), …, im(m = 2)`, D² as 50 slices row m′ by row m′.
//!
//! All slices of one call must have the same length, or the call returns
//! [`BatchError::Length`] and writes nothing. Length 0 is valid and writes nothing.
//!
//! At the AVX levels (x86-64, `std`) the array-of-structs calls move their items in
//! blocks of 32 through in-register transposes into component arrays and run the
//! struct-of-arrays loop on them: every kernel at AVX-512; at AVX2+FMA the `f32`
//! kernels and `f64` D² (for the other `f64` kernels the compiler's own interleaved
//! loads and stores were as fast there; at AVX-512 it makes them of `vscatter`
//! instructions, which were slower). At AVX-512, items of up to 4 scalars (directions,
//! quaternions, Stokes vectors, (θ, φ)) move by two-source permutes of 512-bit vectors
//! instead of the AVX transposes. Arrays and glam values take this path; the bits are the
//! same either way.
//!
//! Struct-of-arrays slices that start a multiple of 4 KiB apart (the components of one
//! buffer at a stride of `N` items, with `N · size_of::<T>()` a multiple of 4096: `N =
//! 4096` in `f32`, for one) make the CPU's loads and stores of one item alias in L1 (4K
//! aliasing); with many outputs such calls run several times slower (D² from quaternions,
//! 50 outputs, 4.6–4.8× at AVX-512 on an AMD EPYC: `cargo run --release -p s2l2 --example
//! soa_aliasing`). Give each component its own allocation, or pad the stride by a cache
//! line.
//!
//! ## Dispatch
//!
//! [`Batch::new`] picks the best [`Level`] of this CPU (`is_x86_feature_detected!`,
//! std only; without `std` and off x86 it is [`Level::Portable`]), for both layouts.
//! [`Batch::with_level`] forces one (and refuses a level the CPU lacks). The
//! AVX-512 clones are compiled when the compiler is Rust ≥ 1.89 (where the AVX-512
//! target features were stabilized; `build.rs` checks; with the MSRV 1.88 the
//! levels are portable and AVX2+FMA).

#[macro_use]
mod examples;

mod compute;
mod dispatch;
mod fields;
mod floor;
mod handle;
mod kernels;
mod layout;
mod loops;
mod methods;
mod transpose;

#[doc(hidden)]
pub use compute::OpMix;
pub use dispatch::Level;
/// For the environment-map resampler (std only), which runs its bands through this dispatch.
#[cfg(feature = "std")]
pub(crate) use dispatch::{dispatch, Job};
/// For the resampler's tap gathers and its `c_m` table (x86-64 with std only).
#[cfg(all(feature = "std", target_arch = "x86_64"))]
pub(crate) use transpose::{gather_items, scatter_items};
pub use handle::Batch;
#[cfg(feature = "rayon")]
pub use handle::PAR_CHUNK;
pub use layout::{AsArray, BatchError, FromArray};
