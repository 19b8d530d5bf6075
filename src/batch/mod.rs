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
//! ## Dispatch
//!
//! [`Batch::new`] picks the best [`Level`] of this CPU (`is_x86_feature_detected!`,
//! std only; without `std` and off x86 it is [`Level::Portable`]).
//! [`Batch::with_level`] forces one (and refuses a level the CPU lacks). The
//! AVX-512 clones are compiled when the compiler is Rust ≥ 1.89 (where the AVX-512
//! target features were stabilized; `build.rs` checks; with the MSRV 1.88 the
//! levels are portable and AVX2+FMA).

use core::fmt;
use core::marker::PhantomData;

use crate::frame_field::FrameField;

#[macro_use]
mod examples;
mod fields;

/// A code path of the batch loops.
///
/// ```
/// use s2l2::batch::Level;
/// // The portable path runs everywhere; the detected level is one the CPU has.
/// assert!(Level::Portable.is_supported());
/// assert!(Level::detect().is_supported());
/// assert_eq!(Level::Avx2Fma.name(), "avx2+fma");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Level {
    /// The target's baseline instructions (SSE2 on x86-64).
    Portable,
    /// AVX2 and FMA (x86 and x86-64).
    Avx2Fma,
    /// AVX-512 F/VL/DQ/BW plus AVX2 and FMA (x86-64, built with Rust ≥ 1.89).
    Avx512,
}

impl Level {
    /// Every level, slowest first.
    ///
    /// ```
    /// use s2l2::batch::Level;
    /// let names = Level::ALL.map(Level::name);
    /// assert_eq!(names, ["portable", "avx2+fma", "avx512"]);
    /// ```
    pub const ALL: [Level; 3] = [Level::Portable, Level::Avx2Fma, Level::Avx512];

    /// A short name: `portable`, `avx2+fma`, `avx512`.
    ///
    /// ```
    /// assert_eq!(s2l2::batch::Level::Avx512.name(), "avx512");
    /// ```
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Level::Portable => "portable",
            Level::Avx2Fma => "avx2+fma",
            Level::Avx512 => "avx512",
        }
    }

    /// Whether this build and this CPU can run the level (always for
    /// [`Level::Portable`]; never for the x86 levels without `std`, which detects them).
    ///
    /// ```
    /// use s2l2::batch::Level;
    /// assert!(Level::Portable.is_supported());
    /// // AVX-512 implies AVX2+FMA here (the avx512 level uses both).
    /// assert!(!Level::Avx512.is_supported() || Level::Avx2Fma.is_supported());
    /// ```
    #[must_use]
    pub fn is_supported(self) -> bool {
        match self {
            Level::Portable => true,
            Level::Avx2Fma => avx2_supported(),
            Level::Avx512 => avx512_supported(),
        }
    }

    /// The fastest supported level.
    ///
    /// ```
    /// use s2l2::batch::Level;
    /// let best = Level::detect();
    /// assert!(best.is_supported());
    /// // No supported level is faster.
    /// assert!(Level::ALL.iter().skip_while(|&&l| l != best).skip(1).all(|l| !l.is_supported()));
    /// ```
    #[must_use]
    pub fn detect() -> Level {
        if Level::Avx512.is_supported() {
            Level::Avx512
        } else if Level::Avx2Fma.is_supported() {
            Level::Avx2Fma
        } else {
            Level::Portable
        }
    }
}

#[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
fn avx2_supported() -> bool {
    std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
}

#[cfg(not(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64"))))]
fn avx2_supported() -> bool {
    false
}

#[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
fn avx512_supported() -> bool {
    avx2_supported()
        && std::is_x86_feature_detected!("avx512f")
        && std::is_x86_feature_detected!("avx512vl")
        && std::is_x86_feature_detected!("avx512dq")
        && std::is_x86_feature_detected!("avx512bw")
}

#[cfg(not(all(feature = "std", s2l2_avx512, target_arch = "x86_64")))]
fn avx512_supported() -> bool {
    false
}

/// Why a batch call did nothing.
///
/// ```
/// use s2l2::batch::{Batch, BatchError};
/// let q = [[1.0f32, 0.0, 0.0, 0.0]; 3];
/// let mut y = [[[0.0f32; 2]; 5]; 2]; // one item short
/// let e = Batch::<f32>::new().sh2_quaternion(&q, &mut y).unwrap_err();
/// assert_eq!(e, BatchError::Length { argument: "y", component: 0, expected: 3, found: 2 });
/// assert_eq!(e.to_string(), "batch length mismatch: y[0] has 2 items, expected 3");
/// assert_eq!(y, [[[0.0; 2]; 5]; 2]); // nothing written
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BatchError {
    /// A slice whose length differs from the first input's.
    Length {
        /// The argument (`"q"`, `"s"`, `"r"`, …).
        argument: &'static str,
        /// The component within a struct-of-arrays argument (0 for a single slice).
        component: usize,
        /// The length of the first input.
        expected: usize,
        /// This slice's length.
        found: usize,
    },
    /// [`Batch::with_level`] was asked for a level this CPU or build lacks.
    Unsupported(Level),
}

impl fmt::Display for BatchError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BatchError::Length {
                argument,
                component,
                expected,
                found,
            } => write!(
                f,
                "batch length mismatch: {argument}[{component}] has {found} items, expected {expected}"
            ),
            BatchError::Unsupported(l) => {
                write!(f, "dispatch level {} is not supported here", l.name())
            }
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for BatchError {}

/// A handle that runs batch kernels of precision `T` (`f32` or `f64`) at one
/// dispatch [`Level`], sequentially or (feature `rayon`) in parallel. It is
/// `Copy` and holds no buffers: make one and reuse it.
///
/// ```
/// use s2l2::batch::Batch;
/// let bt = Batch::<f64>::new();
/// let tp = [[0.5, 1.0], [2.0, -0.3]]; // (θ, φ)
/// let mut y = [[[0.0; 2]; 5]; 2];
/// bt.sh2_theta_phi(&tp, &mut y)?;
/// assert_eq!(y[1], s2l2::raw::f64::sh2_theta_phi(2.0, -0.3));
/// # Ok::<(), s2l2::batch::BatchError>(())
/// ```
#[derive(Debug)]
pub struct Batch<T> {
    level: Level,
    parallel: bool,
    _t: PhantomData<fn() -> T>,
}

impl<T> Clone for Batch<T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for Batch<T> {}

impl<T> Default for Batch<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T> Batch<T> {
    /// The fastest level of this CPU ([`Level::detect`]), one thread.
    ///
    /// ```
    /// use s2l2::batch::{Batch, Level};
    /// assert_eq!(Batch::<f32>::new().level(), Level::detect());
    /// ```
    #[must_use]
    pub fn new() -> Self {
        Batch {
            level: Level::detect(),
            parallel: false,
            _t: PhantomData,
        }
    }

    /// A given level; [`BatchError::Unsupported`] if this CPU or build lacks it.
    ///
    /// ```
    /// use s2l2::batch::{Batch, BatchError, Level};
    /// // Every level gives the same bits; forcing one is for testing and timing.
    /// for level in Level::ALL {
    ///     match Batch::<f64>::with_level(level) {
    ///         Ok(b) => assert_eq!(b.level(), level),
    ///         Err(e) => assert_eq!(e, BatchError::Unsupported(level)),
    ///     }
    /// }
    /// ```
    pub fn with_level(level: Level) -> Result<Self, BatchError> {
        if level.is_supported() {
            Ok(Batch {
                level,
                parallel: false,
                _t: PhantomData,
            })
        } else {
            Err(BatchError::Unsupported(level))
        }
    }

    /// The level in use.
    ///
    /// ```
    /// use s2l2::batch::{Batch, Level};
    /// let b = Batch::<f64>::with_level(Level::Portable)?;
    /// assert_eq!(b.level(), Level::Portable);
    /// # Ok::<(), s2l2::batch::BatchError>(())
    /// ```
    #[must_use]
    pub fn level(&self) -> Level {
        self.level
    }

    /// Splits calls longer than [`PAR_CHUNK`] items across rayon's thread pool
    /// (results are identical to the sequential ones).
    ///
    /// ```
    /// use s2l2::batch::{Batch, PAR_CHUNK};
    /// let n = 3 * PAR_CHUNK + 5;
    /// let q: Vec<[f32; 4]> = (0..n).map(|i| [1.0, i as f32 * 1e-4, 0.5, -0.25]).collect();
    /// let (mut seq, mut par) = (vec![[[0.0f32; 2]; 5]; n], vec![[[0.0f32; 2]; 5]; n]);
    /// Batch::<f32>::new().sh2_quaternion(&q, &mut seq)?;
    /// Batch::<f32>::new().parallel(true).sh2_quaternion(&q, &mut par)?;
    /// assert_eq!(seq, par);
    /// # Ok::<(), s2l2::batch::BatchError>(())
    /// ```
    #[cfg(feature = "rayon")]
    #[must_use]
    pub fn parallel(mut self, on: bool) -> Self {
        self.parallel = on;
        self
    }

    fn exec<J: ParJob>(&self, job: J) {
        #[cfg(feature = "rayon")]
        if self.parallel {
            par(self.level, job);
            return;
        }
        let _ = self.parallel;
        dispatch(self.level, job);
    }
}

/// Items per rayon task in [`Batch::parallel`] mode (calls up to this length
/// run on the calling thread).
///
/// ```
/// assert!(s2l2::batch::PAR_CHUNK.is_power_of_two());
/// ```
#[cfg(feature = "rayon")]
pub const PAR_CHUNK: usize = 16384;

#[cfg(feature = "rayon")]
fn par<J: ParJob>(level: Level, job: J) {
    let n = job.len();
    if n <= PAR_CHUNK {
        dispatch(level, job);
    } else {
        let (a, b) = job.split_at(n / 2);
        rayon::join(|| par(level, a), || par(level, b));
    }
}

/// One batch call, ready to run: the loop is in `run`, always inlined into the
/// `#[target_feature]` clones below.
trait Job: Sized {
    fn run(self);
}

/// A [`Job`] that can be cut in two (for rayon).
trait ParJob: Job + Send {
    #[cfg_attr(not(feature = "rayon"), allow(dead_code))]
    fn len(&self) -> usize;
    #[cfg_attr(not(feature = "rayon"), allow(dead_code))]
    fn split_at(self, mid: usize) -> (Self, Self);
}

/// Runs `job` at `level`. The `#[target_feature]` clones exist only with `std`, the
/// only build where [`Level::is_supported`] can hold for them (run-time detection):
/// without it they would be dead code, and on soft-float targets (`x86_64-unknown-none`)
/// LLVM cannot compile their vector float code at all.
fn dispatch<J: Job>(level: Level, job: J) {
    match level {
        #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
        // SAFETY: a `Batch` holds `Avx2Fma` only if `is_supported` said so.
        Level::Avx2Fma => unsafe { run_avx2(job) },
        #[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
        // SAFETY: a `Batch` holds `Avx512` only if `is_supported` said so.
        Level::Avx512 => unsafe { run_avx512(job) },
        _ => job.run(),
    }
}

#[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
#[target_feature(enable = "avx2,fma")]
unsafe fn run_avx2<J: Job>(job: J) {
    job.run();
}

#[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
#[target_feature(enable = "avx512f,avx512vl,avx512dq,avx512bw,avx2,fma")]
unsafe fn run_avx512<J: Job>(job: J) {
    job.run();
}

/// A kernel on flattened inputs `a` (frame), `b` (Stokes or S2L2 vector).
///
/// A kernel whose fast formula does not hold on a few inputs (`RARE`) flags
/// them with `rare`; the loops then compute those items with `eval_rare` (the
/// scalar API) in a second pass over each block, so that the main pass stays
/// branch-free.
trait Kern<T, const NA: usize, const NB: usize, const NO: usize>: Copy + Send + Sync {
    /// Whether `rare` can ever be true.
    const RARE: bool = false;
    fn eval(&self, a: [T; NA], b: [T; NB]) -> [T; NO];
    #[inline(always)]
    fn rare(&self, _a: [T; NA]) -> bool {
        false
    }
    #[inline(always)]
    fn eval_rare(&self, a: [T; NA], b: [T; NB]) -> [T; NO] {
        self.eval(a, b)
    }
}

/// Items per block of the rare-item pass of the struct-of-arrays loops.
const RARE_BLOCK: usize = 256;

mod sealed {
    pub trait Sealed {}
}

/// An input item read as a flat array: `[T; N]` itself, `[[T; 3]; 3]` frame
/// columns (column by column), glam quaternions scalar first `[w, x, y, z]`,
/// glam matrices column by column, glam vectors `[x, y, z]`.
///
/// ```
/// use s2l2::batch::AsArray;
/// let q = glam::Quat::from_xyzw(0.1, 0.2, 0.3, 0.9);
/// assert_eq!(q.as_array(), [0.9, 0.1, 0.2, 0.3]); // scalar first
/// let cols = [[1.0f64, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
/// assert_eq!(cols.as_array(), glam::DMat3::from_cols_array_2d(&cols).as_array());
/// ```
pub trait AsArray<T, const N: usize>: sealed::Sealed + Copy + Send + Sync {
    /// The flat array.
    fn as_array(self) -> [T; N];
}

/// An output item built from a flat array (the inverse of the layouts of [`AsArray`]).
///
/// ```
/// use s2l2::batch::{AsArray, FromArray};
/// let flat: [f32; 9] = core::array::from_fn(|k| k as f32);
/// let cols = <[[f32; 3]; 3]>::from_array(flat);
/// assert_eq!(cols[1], [3.0, 4.0, 5.0]); // column by column
/// assert_eq!(cols.as_array(), flat);
/// let y = <[[f64; 2]; 5]>::from_array(core::array::from_fn(|k| k as f64));
/// assert_eq!(y[2], [4.0, 5.0]); // [re, im] pairs
/// ```
pub trait FromArray<T, const N: usize>: sealed::Sealed + Copy + Send + Sync {
    /// From the flat array.
    fn from_array(a: [T; N]) -> Self;
}

macro_rules! layouts {
    ($t:ident, $q:ty, $m:ty, $v:ty) => {
        impl<const N: usize> sealed::Sealed for [$t; N] {}
        impl<const N: usize> AsArray<$t, N> for [$t; N] {
            #[inline(always)]
            fn as_array(self) -> [$t; N] {
                self
            }
        }
        impl<const N: usize> FromArray<$t, N> for [$t; N] {
            #[inline(always)]
            fn from_array(a: [$t; N]) -> Self {
                a
            }
        }
        impl sealed::Sealed for [[$t; 3]; 3] {}
        impl AsArray<$t, 9> for [[$t; 3]; 3] {
            #[inline(always)]
            fn as_array(self) -> [$t; 9] {
                let [[a, b, c], [d, e, f], [g, h, i]] = self;
                [a, b, c, d, e, f, g, h, i]
            }
        }
        impl FromArray<$t, 9> for [[$t; 3]; 3] {
            #[inline(always)]
            fn from_array(x: [$t; 9]) -> Self {
                let [a, b, c, d, e, f, g, h, i] = x;
                [[a, b, c], [d, e, f], [g, h, i]]
            }
        }
        impl sealed::Sealed for [[$t; 2]; 5] {}
        impl FromArray<$t, 10> for [[$t; 2]; 5] {
            #[inline(always)]
            fn from_array(x: [$t; 10]) -> Self {
                // SAFETY: arrays have no padding; both are 10 contiguous `$t`.
                unsafe { core::mem::transmute::<[$t; 10], [[$t; 2]; 5]>(x) }
            }
        }
        impl sealed::Sealed for [[[$t; 2]; 5]; 5] {}
        impl FromArray<$t, 50> for [[[$t; 2]; 5]; 5] {
            #[inline(always)]
            fn from_array(x: [$t; 50]) -> Self {
                // SAFETY: arrays have no padding; both are 50 contiguous `$t`.
                unsafe { core::mem::transmute::<[$t; 50], [[[$t; 2]; 5]; 5]>(x) }
            }
        }
        impl sealed::Sealed for $q {}
        impl AsArray<$t, 4> for $q {
            #[inline(always)]
            fn as_array(self) -> [$t; 4] {
                [self.w, self.x, self.y, self.z]
            }
        }
        impl sealed::Sealed for $m {}
        impl AsArray<$t, 9> for $m {
            #[inline(always)]
            fn as_array(self) -> [$t; 9] {
                self.to_cols_array()
            }
        }
        impl sealed::Sealed for $v {}
        impl AsArray<$t, 3> for $v {
            #[inline(always)]
            fn as_array(self) -> [$t; 3] {
                self.to_array()
            }
        }
    };
}
layouts!(f32, glam::Quat, glam::Mat3, glam::Vec3);
layouts!(f64, glam::DQuat, glam::DMat3, glam::DVec3);

/// Splits every slice of an array at `mid`.
trait Split: Sized {
    fn split(self, mid: usize) -> (Self, Self);
}

impl<T> Split for &[T] {
    fn split(self, mid: usize) -> (Self, Self) {
        self.split_at(mid)
    }
}

impl<T> Split for &mut [T] {
    fn split(self, mid: usize) -> (Self, Self) {
        self.split_at_mut(mid)
    }
}

impl<S: Split, const N: usize> Split for [S; N] {
    fn split(self, mid: usize) -> (Self, Self) {
        let mut second: [Option<S>; N] = [const { None }; N];
        let mut i = 0;
        let first = self.map(|s| {
            let (a, b) = s.split(mid);
            second[i] = Some(b);
            i += 1;
            a
        });
        (first, second.map(|b| b.expect("every component was split")))
    }
}

/// Struct-of-arrays call: `NA` + `NB` input slices, `NO` output slices, all of one length.
struct Soa<'a, T, K, const NA: usize, const NB: usize, const NO: usize> {
    k: K,
    a: [&'a [T]; NA],
    b: [&'a [T]; NB],
    o: [&'a mut [T]; NO],
}

/// Implements [`Job`] for one arity of [`Soa`] with a loop whose slices are separate
/// parameters, so that the compiler knows they do not alias (`&mut [T]` and `&[T]`
/// parameters are `noalias`) and vectorizes it without run-time checks.
macro_rules! soa_arity {
    ($f:ident, $na:literal, $nb:literal, $no:literal; [$($a:ident)*]; [$($b:ident)*]; [$o0:ident $($o:ident)*]) => {
        #[inline(always)]
        #[allow(clippy::too_many_arguments)]
        fn $f<T: Copy, K: Kern<T, $na, $nb, $no>>(
            k: &K,
            $($a: &[T],)*
            $($b: &[T],)*
            $o0: &mut [T],
            $($o: &mut [T],)*
        ) {
            let n = $o0.len();
            $(let $a = &$a[..n];)*
            $(let $b = &$b[..n];)*
            $(let $o = &mut $o[..n];)*
            if !K::RARE {
                $f::body(k, $($a,)* $($b,)* $o0, $($o,)*);
                return;
            }
            let mut start = 0;
            while start < n {
                let end = n.min(start + RARE_BLOCK);
                $(let $a = &$a[start..end];)*
                $(let $b = &$b[start..end];)*
                $(let $o = &mut $o[start..end];)*
                let $o0 = &mut $o0[start..end];
                $f::body(k, $($a,)* $($b,)* $o0, $($o,)*);
                let mut any = false;
                for i in 0..end - start {
                    any |= k.rare([$($a[i]),*]);
                }
                if any {
                    for i in 0..end - start {
                        if k.rare([$($a[i]),*]) {
                            let y = k.eval_rare([$($a[i]),*], [$($b[i]),*]);
                            $o0[i] = y[0];
                            let mut c = 1;
                            $(
                                $o[i] = y[c];
                                c += 1;
                            )*
                            let _ = c;
                        }
                    }
                }
                start = end;
            }
        }

        mod $f {
            /// The branch-free pass over equal-length slices.
            #[inline(always)]
            #[allow(clippy::too_many_arguments)]
            pub(super) fn body<T: Copy, K: super::Kern<T, $na, $nb, $no>>(
                k: &K,
                $($a: &[T],)*
                $($b: &[T],)*
                $o0: &mut [T],
                $($o: &mut [T],)*
            ) {
                let n = $o0.len();
                $(let $a = &$a[..n];)*
                $(let $b = &$b[..n];)*
                $(let $o = &mut $o[..n];)*
                for i in 0..n {
                    let y = k.eval([$($a[i]),*], [$($b[i]),*]);
                    $o0[i] = y[0];
                    let mut c = 1;
                    $(
                        $o[i] = y[c];
                        c += 1;
                    )*
                    let _ = c;
                }
            }
        }

        impl<T: Copy + Send + Sync, K: Kern<T, $na, $nb, $no>> ParJob for Soa<'_, T, K, $na, $nb, $no> {
            fn len(&self) -> usize {
                self.o[0].len()
            }
            fn split_at(self, mid: usize) -> (Self, Self) {
                let (a0, a1) = self.a.split(mid);
                let (b0, b1) = self.b.split(mid);
                let (o0, o1) = self.o.split(mid);
                (
                    Soa { k: self.k, a: a0, b: b0, o: o0 },
                    Soa { k: self.k, a: a1, b: b1, o: o1 },
                )
            }
        }

        impl<T: Copy + Send + Sync, K: Kern<T, $na, $nb, $no>> Job for Soa<'_, T, K, $na, $nb, $no> {
            #[inline(always)]
            fn run(self) {
                let [$($a),*] = self.a;
                let [$($b),*] = self.b;
                let [$o0, $($o),*] = self.o;
                $f(&self.k, $($a,)* $($b,)* $o0, $($o,)*)
            }
        }
    };
}

soa_arity!(soa_2_0_10, 2, 0, 10; [a0 a1]; []; [o0 o1 o2 o3 o4 o5 o6 o7 o8 o9]);
soa_arity!(soa_3_0_10, 3, 0, 10; [a0 a1 a2]; []; [o0 o1 o2 o3 o4 o5 o6 o7 o8 o9]);
soa_arity!(soa_4_0_10, 4, 0, 10; [a0 a1 a2 a3]; []; [o0 o1 o2 o3 o4 o5 o6 o7 o8 o9]);
soa_arity!(soa_9_0_10, 9, 0, 10; [a0 a1 a2 a3 a4 a5 a6 a7 a8]; []; [o0 o1 o2 o3 o4 o5 o6 o7 o8 o9]);
soa_arity!(soa_3_0_50, 3, 0, 50; [a0 a1 a2]; []; [o0 o1 o2 o3 o4 o5 o6 o7 o8 o9 o10 o11 o12 o13 o14 o15 o16 o17 o18 o19 o20 o21 o22 o23 o24 o25 o26 o27 o28 o29 o30 o31 o32 o33 o34 o35 o36 o37 o38 o39 o40 o41 o42 o43 o44 o45 o46 o47 o48 o49]);
soa_arity!(soa_4_0_50, 4, 0, 50; [a0 a1 a2 a3]; []; [o0 o1 o2 o3 o4 o5 o6 o7 o8 o9 o10 o11 o12 o13 o14 o15 o16 o17 o18 o19 o20 o21 o22 o23 o24 o25 o26 o27 o28 o29 o30 o31 o32 o33 o34 o35 o36 o37 o38 o39 o40 o41 o42 o43 o44 o45 o46 o47 o48 o49]);
soa_arity!(soa_9_0_50, 9, 0, 50; [a0 a1 a2 a3 a4 a5 a6 a7 a8]; []; [o0 o1 o2 o3 o4 o5 o6 o7 o8 o9 o10 o11 o12 o13 o14 o15 o16 o17 o18 o19 o20 o21 o22 o23 o24 o25 o26 o27 o28 o29 o30 o31 o32 o33 o34 o35 o36 o37 o38 o39 o40 o41 o42 o43 o44 o45 o46 o47 o48 o49]);
soa_arity!(soa_3_0_9, 3, 0, 9; [a0 a1 a2]; []; [o0 o1 o2 o3 o4 o5 o6 o7 o8]);
soa_arity!(soa_2_4_12, 2, 4, 12; [a0 a1]; [b0 b1 b2 b3]; [o0 o1 o2 o3 o4 o5 o6 o7 o8 o9 o10 o11]);
soa_arity!(soa_3_4_12, 3, 4, 12; [a0 a1 a2]; [b0 b1 b2 b3]; [o0 o1 o2 o3 o4 o5 o6 o7 o8 o9 o10 o11]);
soa_arity!(soa_4_4_12, 4, 4, 12; [a0 a1 a2 a3]; [b0 b1 b2 b3]; [o0 o1 o2 o3 o4 o5 o6 o7 o8 o9 o10 o11]);
soa_arity!(soa_9_4_12, 9, 4, 12; [a0 a1 a2 a3 a4 a5 a6 a7 a8]; [b0 b1 b2 b3]; [o0 o1 o2 o3 o4 o5 o6 o7 o8 o9 o10 o11]);
soa_arity!(soa_2_12_4, 2, 12, 4; [a0 a1]; [b0 b1 b2 b3 b4 b5 b6 b7 b8 b9 b10 b11]; [o0 o1 o2 o3]);
soa_arity!(soa_3_12_4, 3, 12, 4; [a0 a1 a2]; [b0 b1 b2 b3 b4 b5 b6 b7 b8 b9 b10 b11]; [o0 o1 o2 o3]);
soa_arity!(soa_4_12_4, 4, 12, 4; [a0 a1 a2 a3]; [b0 b1 b2 b3 b4 b5 b6 b7 b8 b9 b10 b11]; [o0 o1 o2 o3]);
soa_arity!(soa_9_12_4, 9, 12, 4; [a0 a1 a2 a3 a4 a5 a6 a7 a8]; [b0 b1 b2 b3 b4 b5 b6 b7 b8 b9 b10 b11]; [o0 o1 o2 o3]);

/// Array-of-structs call with one input slice.
struct Aos1<'a, K, A, O, T, const NA: usize, const NO: usize> {
    k: K,
    a: &'a [A],
    o: &'a mut [O],
    _t: PhantomData<fn() -> T>,
}

impl<K, A, O, T, const NA: usize, const NO: usize> ParJob for Aos1<'_, K, A, O, T, NA, NO>
where
    K: Kern<T, NA, 0, NO>,
    A: AsArray<T, NA>,
    O: FromArray<T, NO>,
    T: Copy,
    [T; 0]: AsArray<T, 0>,
{
    fn len(&self) -> usize {
        self.o.len()
    }
    fn split_at(self, mid: usize) -> (Self, Self) {
        let (a0, a1) = self.a.split_at(mid);
        let (o0, o1) = self.o.split_at_mut(mid);
        (
            Aos1 {
                k: self.k,
                a: a0,
                o: o0,
                _t: PhantomData,
            },
            Aos1 {
                k: self.k,
                a: a1,
                o: o1,
                _t: PhantomData,
            },
        )
    }
}

impl<K, A, O, T, const NA: usize, const NO: usize> Job for Aos1<'_, K, A, O, T, NA, NO>
where
    K: Kern<T, NA, 0, NO>,
    A: AsArray<T, NA>,
    O: FromArray<T, NO>,
    T: Copy,
    [T; 0]: AsArray<T, 0>,
{
    #[inline(always)]
    fn run(self) {
        aos1_loop(&self.k, self.a, self.o);
    }
}

#[inline(always)]
fn aos1_loop<K, A, O, T, const NA: usize, const NO: usize>(k: &K, a: &[A], o: &mut [O])
where
    K: Kern<T, NA, 0, NO>,
    A: AsArray<T, NA>,
    O: FromArray<T, NO>,
    T: Copy,
    [T; 0]: AsArray<T, 0>,
{
    aos_blocks::<K, A, [T; 0], O, T, NA, 0, NO>(k, a, None, o);
}

/// Items per block of the array-of-structs loops.
const BLOCK: usize = 32;

/// The array-of-structs loop, in blocks of [`BLOCK`] items: [`aos_direct`] for up to
/// 16 outputs per item (sh2, encode, decode, frames), [`aos_transposed`] for more
/// (D²); `NO` is a constant, so the choice is made at compile time. After each block,
/// the rare pass while its inputs are in L1; the tail item by item. Instructions per
/// item (cachegrind, AVX2 level, N = 4096, f32): encode-quaternion 81.8 with block
/// transposes → 44.1 direct, sh2-matrix 76.9 → 33.6; D²-quaternion 266 with block
/// transposes, 382 direct, 253 with [`aos_transposed`]'s direct reads.
#[inline(always)]
fn aos_blocks<K, A, B, O, T, const NA: usize, const NB: usize, const NO: usize>(
    k: &K,
    a: &[A],
    b: Option<&[B]>,
    o: &mut [O],
) where
    K: Kern<T, NA, NB, NO>,
    A: AsArray<T, NA>,
    B: AsArray<T, NB>,
    O: FromArray<T, NO>,
    T: Copy,
{
    let n = o.len();
    let a = &a[..n];
    let b = b.map(|b| &b[..n]);
    let mut start = 0;
    while start + BLOCK <= n {
        let ab = &a[start..start + BLOCK];
        let bb = b.map(|b| &b[start..start + BLOCK]);
        let ob = &mut o[start..start + BLOCK];
        if NO <= 16 {
            aos_direct(k, ab, bb, ob);
        } else {
            aos_transposed(k, ab, bb, ob);
        }
        rare_pass(k, ab, bb, ob);
        start += BLOCK;
    }
    for i in start..n {
        let x = a[i].as_array();
        let y = second(b, i, x);
        o[i] = O::from_array(if K::RARE && k.rare(x) {
            k.eval_rare(x, y)
        } else {
            k.eval(x, y)
        });
    }
}

/// One block, item by item: LLVM vectorizes it with interleaved loads and stores
/// (shuffles). The match on `b` is outside the loop.
#[inline(always)]
fn aos_direct<K, A, B, O, T, const NA: usize, const NB: usize, const NO: usize>(
    k: &K,
    a: &[A],
    b: Option<&[B]>,
    o: &mut [O],
) where
    K: Kern<T, NA, NB, NO>,
    A: AsArray<T, NA>,
    B: AsArray<T, NB>,
    O: FromArray<T, NO>,
    T: Copy,
{
    match b {
        Some(b) => {
            for ((x, y), d) in a.iter().zip(b).zip(o.iter_mut()) {
                *d = O::from_array(k.eval(x.as_array(), y.as_array()));
            }
        }
        None => {
            for (x, d) in a.iter().zip(o.iter_mut()) {
                let x = x.as_array();
                *d = O::from_array(k.eval(x, core::array::from_fn(|_| x[0])));
            }
        }
    }
}

/// One block of [`BLOCK`] items for many outputs: read item by item (interleaved
/// loads), written to local component arrays (which do not alias, so the loop
/// vectorizes like the SoA loop) and transposed out. For D² (50 outputs) LLVM
/// vectorizes [`aos_direct`]'s 50-way interleaved stores poorly.
#[inline(always)]
fn aos_transposed<K, A, B, O, T, const NA: usize, const NB: usize, const NO: usize>(
    k: &K,
    a: &[A],
    b: Option<&[B]>,
    o: &mut [O],
) where
    K: Kern<T, NA, NB, NO>,
    A: AsArray<T, NA>,
    B: AsArray<T, NB>,
    O: FromArray<T, NO>,
    T: Copy,
{
    let mut lo: [[T; BLOCK]; NO] = [[a[0].as_array()[0]; BLOCK]; NO];
    for i in 0..BLOCK {
        let x = a[i].as_array();
        let y = k.eval(x, second(b, i, x));
        for c in 0..NO {
            lo[c][i] = y[c];
        }
    }
    for (i, d) in o.iter_mut().enumerate() {
        *d = O::from_array(core::array::from_fn(|c| lo[c][i]));
    }
}

/// Recomputes, with the kernel's rare path, the items of a block that need it (the
/// block's inputs are still in L1; most blocks have none).
#[inline(always)]
fn rare_pass<K, A, B, O, T, const NA: usize, const NB: usize, const NO: usize>(
    k: &K,
    a: &[A],
    b: Option<&[B]>,
    o: &mut [O],
) where
    K: Kern<T, NA, NB, NO>,
    A: AsArray<T, NA>,
    B: AsArray<T, NB>,
    O: FromArray<T, NO>,
    T: Copy,
{
    if !K::RARE {
        return;
    }
    let mut any = false;
    for x in a {
        any |= k.rare(x.as_array());
    }
    if any {
        for (i, d) in o.iter_mut().enumerate() {
            let x = a[i].as_array();
            if k.rare(x) {
                *d = O::from_array(k.eval_rare(x, second(b, i, x)));
            }
        }
    }
}

/// Item `i`'s second input, or (one-input kernels, `NB = 0`) a placeholder.
#[inline(always)]
fn second<B, T, const NA: usize, const NB: usize>(b: Option<&[B]>, i: usize, x: [T; NA]) -> [T; NB]
where
    B: AsArray<T, NB>,
    T: Copy,
{
    match b {
        Some(b) => b[i].as_array(),
        None => core::array::from_fn(|_| x[0]),
    }
}

/// Array-of-structs call with two input slices.
struct Aos2<'a, K, A, B, O, T, const NA: usize, const NB: usize, const NO: usize> {
    k: K,
    a: &'a [A],
    b: &'a [B],
    o: &'a mut [O],
    _t: PhantomData<fn() -> T>,
}

impl<K, A, B, O, T, const NA: usize, const NB: usize, const NO: usize> ParJob
    for Aos2<'_, K, A, B, O, T, NA, NB, NO>
where
    K: Kern<T, NA, NB, NO>,
    A: AsArray<T, NA>,
    B: AsArray<T, NB>,
    O: FromArray<T, NO>,
    T: Copy,
{
    fn len(&self) -> usize {
        self.o.len()
    }
    fn split_at(self, mid: usize) -> (Self, Self) {
        let (a0, a1) = self.a.split_at(mid);
        let (b0, b1) = self.b.split_at(mid);
        let (o0, o1) = self.o.split_at_mut(mid);
        (
            Aos2 {
                k: self.k,
                a: a0,
                b: b0,
                o: o0,
                _t: PhantomData,
            },
            Aos2 {
                k: self.k,
                a: a1,
                b: b1,
                o: o1,
                _t: PhantomData,
            },
        )
    }
}

impl<K, A, B, O, T, const NA: usize, const NB: usize, const NO: usize> Job
    for Aos2<'_, K, A, B, O, T, NA, NB, NO>
where
    K: Kern<T, NA, NB, NO>,
    A: AsArray<T, NA>,
    B: AsArray<T, NB>,
    O: FromArray<T, NO>,
    T: Copy,
{
    #[inline(always)]
    fn run(self) {
        aos2_loop(&self.k, self.a, self.b, self.o);
    }
}

#[inline(always)]
fn aos2_loop<K, A, B, O, T, const NA: usize, const NB: usize, const NO: usize>(
    k: &K,
    a: &[A],
    b: &[B],
    o: &mut [O],
) where
    K: Kern<T, NA, NB, NO>,
    A: AsArray<T, NA>,
    B: AsArray<T, NB>,
    O: FromArray<T, NO>,
    T: Copy,
{
    aos_blocks::<K, A, B, O, T, NA, NB, NO>(k, a, Some(b), o);
}

/// The streaming floor for component counts that no kernel has: slice copies in blocks.
struct Floor<'a, 'b, 'c, 'd, T> {
    a: &'a [&'b [T]],
    b: &'a [&'b [T]],
    o: &'c mut [&'d mut [T]],
}

impl<T: Copy + core::ops::Add<Output = T>> Job for Floor<'_, '_, '_, '_, T> {
    #[inline(always)]
    fn run(self) {
        const BLOCK: usize = 512;
        let n = self.o.first().map_or(0, |o| o.len());
        let (na, no) = (self.a.len() + self.b.len(), self.o.len());
        let x = |j: usize| {
            if j < self.a.len() {
                self.a[j]
            } else {
                self.b[j - self.a.len()]
            }
        };
        let mut start = 0;
        while start < n {
            let end = n.min(start + BLOCK);
            for (k, o) in self.o.iter_mut().enumerate() {
                let o = &mut o[start..end];
                o.copy_from_slice(&x(k % na)[start..end]);
                let mut j = k + no;
                while j < na {
                    for (d, y) in o.iter_mut().zip(&x(j)[start..end]) {
                        *d = *d + *y;
                    }
                    j += no;
                }
            }
            start = end;
        }
    }
}

/// The floor as a kernel: output `k` is input `k mod (NA + NB)` plus the inputs
/// `k + NO`, `k + 2·NO`, … (so that every input is read and every output written).
#[derive(Clone, Copy)]
struct Stream;

impl<
        T: Copy + core::ops::Add<Output = T> + Send + Sync,
        const NA: usize,
        const NB: usize,
        const NO: usize,
    > Kern<T, NA, NB, NO> for Stream
{
    #[inline(always)]
    fn eval(&self, a: [T; NA], b: [T; NB]) -> [T; NO] {
        let x = |j: usize| if j < NA { a[j] } else { b[j - NA] };
        core::array::from_fn(|k| {
            let mut v = x(k % (NA + NB));
            let mut j = k + NO;
            while j < NA + NB {
                v = v + x(j);
                j += NO;
            }
            v
        })
    }
}

impl<T: crate::Real + Send + Sync> Batch<T> {
    /// A plain streaming pass over the same bytes as a struct-of-arrays batch call
    /// with inputs `a`, `b` and outputs `o`: the memory floor that `s2l2 bench`
    /// compares each kernel with. Output slice `k` gets input `k mod inputs` plus
    /// the inputs `k + outputs`, `k + 2·outputs`, … (inputs numbered `a` then
    /// `b`), so every input byte is read and every output byte written once. For
    /// the component counts of the batch kernels it runs the same loop as they do
    /// (same slices, same dispatch level, same threads), with this trivial body
    /// instead of the kernel; for other counts, a blocked loop of slice copies.
    ///
    /// ```
    /// use s2l2::batch::Batch;
    /// let (a0, a1, b0) = ([1.0f32, 2.0], [10.0, 20.0], [100.0, 200.0]);
    /// let (mut o0, mut o1) = ([0.0f32; 2], [0.0; 2]);
    /// Batch::<f32>::new().stream_floor(&[&a0, &a1], &[&b0], &mut [&mut o0, &mut o1])?;
    /// // o0 = a0 + b0 (inputs 0 and 2), o1 = a1 (input 1): every input read once.
    /// assert_eq!((o0, o1), ([101.0, 202.0], [10.0, 20.0]));
    /// # Ok::<(), s2l2::batch::BatchError>(())
    /// ```
    pub fn stream_floor(
        &self,
        a: &[&[T]],
        b: &[&[T]],
        o: &mut [&mut [T]],
    ) -> Result<(), BatchError> {
        let n = a.first().or(b.first()).map_or(0, |s| s.len());
        check_each(n, "a", a.iter().map(|s| s.len()))?;
        check_each(n, "b", b.iter().map(|s| s.len()))?;
        check_each(n, "o", o.iter().map(|s| s.len()))?;
        macro_rules! arities {
            ($(($na:literal, $nb:literal, $no:literal)),*) => {
                match (a.len(), b.len(), o.len()) {
                    $(($na, $nb, $no) => {
                        let o: &mut [&mut [T]; $no] = o.try_into().expect("length matched");
                        self.exec(Soa {
                            k: Stream,
                            a: <[&[T]; $na]>::try_from(a).expect("length matched"),
                            b: <[&[T]; $nb]>::try_from(b).expect("length matched"),
                            o: o.each_mut().map(|s| &mut **s),
                        });
                    })*
                    _ if a.len() + b.len() > 0 => dispatch(self.level, Floor { a, b, o }),
                    _ => {}
                }
            };
        }
        arities!(
            (2, 0, 10),
            (3, 0, 10),
            (4, 0, 10),
            (9, 0, 10),
            (3, 0, 50),
            (4, 0, 50),
            (9, 0, 50),
            (3, 0, 9),
            (2, 4, 12),
            (3, 4, 12),
            (4, 4, 12),
            (9, 4, 12),
            (2, 12, 4),
            (3, 12, 4),
            (4, 12, 4),
            (9, 12, 4)
        );
        Ok(())
    }
}

fn check_each(
    n: usize,
    argument: &'static str,
    lens: impl Iterator<Item = usize>,
) -> Result<(), BatchError> {
    for (component, found) in lens.enumerate() {
        if found != n {
            return Err(BatchError::Length {
                argument,
                component,
                expected: n,
                found,
            });
        }
    }
    Ok(())
}

/// Checks that every length equals `n`.
fn check(n: usize, argument: &'static str, lens: &[usize]) -> Result<(), BatchError> {
    for (component, &found) in lens.iter().enumerate() {
        if found != n {
            return Err(BatchError::Length {
                argument,
                component,
                expected: n,
                found,
            });
        }
    }
    Ok(())
}

fn lens<S: AsRef<[T]>, T, const N: usize>(s: &[S; N]) -> [usize; N] {
    core::array::from_fn(|i| s[i].as_ref().len())
}

/// The first input length of a struct-of-arrays call (its first slice; 0 if none).
fn first(lens: &[usize]) -> usize {
    lens.first().copied().unwrap_or(0)
}

/// A `Kern` from an expression in `a`, `b`.
macro_rules! kern {
    ($name:ident, $t:ident, $na:literal, $nb:literal, $no:literal, |$a:pat_param, $b:pat_param| $e:expr) => {
        #[derive(Clone, Copy)]
        pub(super) struct $name;
        impl super::Kern<$t, $na, $nb, $no> for $name {
            #[inline(always)]
            fn eval(&self, $a: [$t; $na], $b: [$t; $nb]) -> [$t; $no] {
                $e
            }
        }
    };
    // An angle form: `$e` in terms of a kernel module `$m`, the batch one
    // (`emitted`: the sin_cos polynomial only) in the main pass; items with an
    // angle outside the polynomial's range or not finite are rare and computed
    // with `crate::raw` (whose sin_cos falls back to std/libm there).
    ($name:ident, $t:ident, $na:literal, $nb:literal, $no:literal, angles, |$m:ident, $a:pat_param, $b:pat_param| $e:expr) => {
        #[derive(Clone, Copy)]
        pub(super) struct $name;
        impl super::Kern<$t, $na, $nb, $no> for $name {
            const RARE: bool = true;
            #[inline(always)]
            fn eval(&self, $a: [$t; $na], $b: [$t; $nb]) -> [$t; $no] {
                use self::emitted as $m;
                $e
            }
            #[inline(always)]
            fn rare(&self, a: [$t; $na]) -> bool {
                let mut out = false;
                for x in a {
                    out |= !crate::math::Poly::in_range(x);
                }
                out
            }
            fn eval_rare(&self, $a: [$t; $na], $b: [$t; $nb]) -> [$t; $no] {
                use crate::raw::$t as $m;
                $e
            }
        }
    };
}

/// Flattens nested kernel outputs.
macro_rules! flat {
    ($t:ident, $n:literal, $x:expr) => {{
        let x = $x;
        // SAFETY: arrays have no padding; both sides are `$n` contiguous `$t`.
        unsafe { core::mem::transmute::<_, [$t; $n]>(x) }
    }};
}

/// The kernels of one precision, flattened: the emitted kernels (`inline = always`),
/// the frame fields and the direction-plus-field encode/decode.
macro_rules! precision_kernels {
    ($t:ident, $v:ty) => {
        #[allow(clippy::excessive_precision, clippy::unreadable_literal)]
        mod emitted {
            crate::raw::all_kernels!($t, math = crate::math::poly, inline = always);
        }
        use super::fields::{sel, Frames};
        use crate::frame_field::FrameField;
        use emitted as e;

        #[inline(always)]
        fn cols(a: [$t; 9]) -> [[$t; 3]; 3] {
            let [a, b, c, d, f, g, h, i, j] = a;
            [[a, b, c], [d, f, g], [h, i, j]]
        }

        kern!(Sh2ThetaPhi, $t, 2, 0, 10, angles, |m, [t, p], _| flat!($t, 10, m::sh2_theta_phi(t, p)));
        kern!(Sh2Euler, $t, 3, 0, 10, angles, |m, [p, t, s], _| flat!($t, 10, m::sh2_euler(p, t, s)));
        kern!(Sh2Quaternion, $t, 4, 0, 10, |q, _| flat!(
            $t,
            10,
            e::sh2_quaternion(q)
        ));
        kern!(Sh2Matrix, $t, 9, 0, 10, |m, _| flat!(
            $t,
            10,
            e::sh2_matrix(cols(m))
        ));
        kern!(WignerD2Euler, $t, 3, 0, 50, angles, |m, [p, t, s], _| flat!($t, 50, m::wigner_d2_euler(p, t, s)));
        kern!(WignerD2Quaternion, $t, 4, 0, 50, |q, _| flat!(
            $t,
            50,
            e::wigner_d2_quaternion(q)
        ));
        kern!(WignerD2Matrix, $t, 9, 0, 50, |m, _| flat!(
            $t,
            50,
            e::wigner_d2_matrix(cols(m))
        ));
        kern!(EncodeThetaPhi, $t, 2, 4, 12, angles, |m, [t, p], s| m::encode_theta_phi(t, p, s));
        kern!(EncodeEuler, $t, 3, 4, 12, angles, |m, [p, t, y], s| m::encode_euler(p, t, y, s));
        kern!(EncodeQuaternion, $t, 4, 4, 12, |q, s| e::encode_quaternion(
            q, s
        ));
        kern!(EncodeMatrix, $t, 9, 4, 12, |m, s| e::encode_matrix(
            cols(m),
            s
        ));
        kern!(EncodeUpper, $t, 3, 4, 12, |w, s| e::encode_upper(w, s));
        kern!(EncodeGeodesicLower, $t, 3, 4, 12, |w, s| {
            e::encode_geodesic_lower(w, s)
        });
        kern!(EncodeDuffLower, $t, 3, 4, 12, |w, s| e::encode_duff_lower(
            w, s
        ));
        kern!(DecodeThetaPhi, $t, 2, 12, 4, angles, |m, [t, p], r| m::decode_theta_phi(t, p, r));
        kern!(DecodeEuler, $t, 3, 12, 4, angles, |m, [p, t, y], r| m::decode_euler(p, t, y, r));
        kern!(DecodeQuaternion, $t, 4, 12, 4, |q, r| e::decode_quaternion(
            q, r
        ));
        kern!(DecodeMatrix, $t, 9, 12, 4, |m, r| e::decode_matrix(
            cols(m),
            r
        ));
        kern!(DecodeUpper, $t, 3, 12, 4, |w, r| e::decode_upper(w, r));
        kern!(DecodeGeodesicLower, $t, 3, 12, 4, |w, r| {
            e::decode_geodesic_lower(w, r)
        });
        kern!(DecodeDuffLower, $t, 3, 12, 4, |w, r| e::decode_duff_lower(
            w, r
        ));

        /// The frame of a field (the branch-free formulas of [`super::fields`]).
        #[derive(Clone, Copy)]
        pub(super) struct Field<F>(pub(super) F);
        impl<F: Frames<$t>> super::Kern<$t, 3, 0, 9> for Field<F> {
            const RARE: bool = F::RARE;
            #[inline(always)]
            fn eval(&self, w: [$t; 3], _: [$t; 0]) -> [$t; 9] {
                flat!($t, 9, self.0.cols(w))
            }
            #[inline(always)]
            fn rare(&self, w: [$t; 3]) -> bool {
                self.0.rare(w)
            }
            fn eval_rare(&self, w: [$t; 3], _: [$t; 0]) -> [$t; 9] {
                flat!($t, 9, self.0.field().columns(w))
            }
        }

        /// Encode in a field's frames through the matrix form (as
        /// `representation::encode_direction` for the fields other than geodesic and Duff).
        #[derive(Clone, Copy)]
        pub(super) struct EncodeFrame<F>(pub(super) F);
        impl<F: Frames<$t>> super::Kern<$t, 3, 4, 12> for EncodeFrame<F> {
            const RARE: bool = F::RARE;
            #[inline(always)]
            fn eval(&self, w: [$t; 3], s: [$t; 4]) -> [$t; 12] {
                e::encode_matrix(self.0.cols(w), s)
            }
            #[inline(always)]
            fn rare(&self, w: [$t; 3]) -> bool {
                self.0.rare(w)
            }
            fn eval_rare(&self, w: [$t; 3], s: [$t; 4]) -> [$t; 12] {
                crate::representation::encode_direction(<$v>::from_array(w), self.0.field(), s)
            }
        }

        /// Decode through the matrix form.
        #[derive(Clone, Copy)]
        pub(super) struct DecodeFrame<F>(pub(super) F);
        impl<F: Frames<$t>> super::Kern<$t, 3, 12, 4> for DecodeFrame<F> {
            const RARE: bool = F::RARE;
            #[inline(always)]
            fn eval(&self, w: [$t; 3], r: [$t; 12]) -> [$t; 4] {
                e::decode_matrix(self.0.cols(w), r)
            }
            #[inline(always)]
            fn rare(&self, w: [$t; 3]) -> bool {
                self.0.rare(w)
            }
            fn eval_rare(&self, w: [$t; 3], r: [$t; 12]) -> [$t; 4] {
                crate::representation::decode_direction(<$v>::from_array(w), self.0.field(), r)
            }
        }

        /// Whether the geodesic direction forms leave the emitted lower-hemisphere
        /// kernel for the frame path (as `representation::field_kernel`: within
        /// ~1e-9 rad of the south pole, and NaN x or y, on the lower hemisphere).
        #[inline(always)]
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must count as rare
        fn geodesic_rare(w: [$t; 3]) -> bool {
            w[2].is_sign_negative() && !(w[0] * w[0] + w[1] * w[1] > 1e-18)
        }

        /// Both hemispheres' emitted kernels, selected per item by the sign bit of z
        /// (`upper` for z ≥ +0, `lower` for z ≤ −0).
        macro_rules! hemispheres {
            ($name:ident, $nb:literal, $no:literal, $upper:ident, $lower:ident, $field:ident, $scalar:ident, $rare:expr) => {
                #[derive(Clone, Copy)]
                pub(super) struct $name;
                impl super::Kern<$t, 3, $nb, $no> for $name {
                    const RARE: bool = $rare;
                    #[inline(always)]
                    fn eval(&self, w: [$t; 3], x: [$t; $nb]) -> [$t; $no] {
                        let lower = w[2].is_sign_negative();
                        let u = e::$upper(w, x);
                        let l = e::$lower(w, x);
                        core::array::from_fn(|i| sel(lower, l[i], u[i]))
                    }
                    #[inline(always)]
                    fn rare(&self, w: [$t; 3]) -> bool {
                        $rare && geodesic_rare(w)
                    }
                    fn eval_rare(&self, w: [$t; 3], x: [$t; $nb]) -> [$t; $no] {
                        crate::representation::$scalar(<$v>::from_array(w), FrameField::$field, x)
                    }
                }
            };
        }
        hemispheres!(EncodeGeodesic, 4, 12, encode_upper, encode_geodesic_lower, Geodesic, encode_direction, true);
        hemispheres!(EncodeDuff, 4, 12, encode_upper, encode_duff_lower, Duff, encode_direction, false);
        hemispheres!(DecodeGeodesic, 12, 4, decode_upper, decode_geodesic_lower, Geodesic, decode_direction, true);
        hemispheres!(DecodeDuff, 12, 4, decode_upper, decode_duff_lower, Duff, decode_direction, false);
    };
}

mod k32 {
    precision_kernels!(f32, glam::Vec3);
}

mod k64 {
    precision_kernels!(f64, glam::DVec3);
}

/// A single-input kernel's two methods (struct of arrays, array of structs).
macro_rules! one_input {
    ($t:ident, $soa:ident, $aos:ident, $k:expr, $na:literal, $no:literal, $a:ident, $o:ident: $ot:ty, $doc:literal) => {
        #[doc = concat!($doc, " Struct of arrays: `", stringify!($a), "` is ", stringify!($na),
            " slices, `", stringify!($o), "` ", stringify!($no), " slices (see the module docs).")]
        #[doc = ""]
        #[doc = ex_soa!($t, $soa, $aos, $a, $na, [], $o, $no)]
        pub fn $soa(&self, $a: [&[$t]; $na], $o: [&mut [$t]; $no]) -> Result<(), BatchError> {
            let n = first(&lens(&$a));
            check(n, stringify!($a), &lens(&$a))?;
            check(n, stringify!($o), &$o.each_ref().map(|s| s.len()))?;
            self.exec(Soa { k: $k, a: $a, b: [], o: $o });
            Ok(())
        }

        #[doc = concat!($doc, " Array of structs.")]
        #[doc = ""]
        #[doc = ex_aos!($t, $aos, $a, [])]
        pub fn $aos<A: AsArray<$t, $na>>(&self, $a: &[A], $o: &mut [$ot]) -> Result<(), BatchError> {
            check($a.len(), stringify!($o), &[$o.len()])?;
            self.exec(Aos1 { k: $k, a: $a, o: $o, _t: PhantomData });
            Ok(())
        }
    };
}

/// A two-input kernel's two methods.
macro_rules! two_inputs {
    ($t:ident, $soa:ident, $aos:ident, $k:expr, $na:literal, $nb:literal, $no:literal,
     $a:ident, $b:ident, $o:ident, $doc:literal) => {
        #[doc = concat!($doc, " Struct of arrays: `", stringify!($a), "` is ", stringify!($na),
            " slices, `", stringify!($b), "` ", stringify!($nb), ", `", stringify!($o), "` ",
            stringify!($no), " (see the module docs).")]
        #[doc = ""]
        #[doc = ex_soa!($t, $soa, $aos, $a, $na, [$b $nb], $o, $no)]
        pub fn $soa(
            &self,
            $a: [&[$t]; $na],
            $b: [&[$t]; $nb],
            $o: [&mut [$t]; $no],
        ) -> Result<(), BatchError> {
            let n = first(&lens(&$a));
            check(n, stringify!($a), &lens(&$a))?;
            check(n, stringify!($b), &lens(&$b))?;
            check(n, stringify!($o), &$o.each_ref().map(|s| s.len()))?;
            self.exec(Soa { k: $k, a: $a, b: $b, o: $o });
            Ok(())
        }

        #[doc = concat!($doc, " Array of structs.")]
        #[doc = ""]
        #[doc = ex_aos!($t, $aos, $a, [$b])]
        pub fn $aos<A: AsArray<$t, $na>>(
            &self,
            $a: &[A],
            $b: &[[$t; $nb]],
            $o: &mut [[$t; $no]],
        ) -> Result<(), BatchError> {
            check($a.len(), stringify!($b), &[$b.len()])?;
            check($a.len(), stringify!($o), &[$o.len()])?;
            self.exec(Aos2 { k: $k, a: $a, b: $b, o: $o, _t: PhantomData });
            Ok(())
        }
    };
}

/// Runs `$body` with `$g` bound to the batch formula of `$field` (the match on
/// the field is made once per call, outside the loop).
macro_rules! by_field {
    ($field:expr, $t:ident, |$g:ident| $body:expr) => {
        match $field {
            FrameField::ThetaPhi => {
                let $g = fields::ThetaPhi;
                $body
            }
            FrameField::PhiTheta => {
                let $g = fields::PhiTheta;
                $body
            }
            FrameField::Geodesic => {
                let $g = fields::Geodesic;
                $body
            }
            FrameField::Duff => {
                let $g = fields::Duff;
                $body
            }
            FrameField::Perspective { up } => {
                let $g = fields::Perspective::<$t>::new(up);
                $body
            }
            FrameField::CubeMap => {
                let $g = fields::CubeMap;
                $body
            }
        }
    };
}

/// Runs `$body` with `$kv` bound to the direction-plus-field kernel of `$field`:
/// the two emitted hemisphere kernels for the geodesic and Duff fields (as
/// `representation::encode_direction`), the field's frame and the matrix form otherwise.
macro_rules! by_direction {
    ($field:expr, $t:ident, $k:ident, $geo:ident, $duff:ident, $frame:ident, |$kv:ident| $body:expr) => {
        match $field {
            FrameField::Geodesic => {
                let $kv = $k::$geo;
                $body
            }
            FrameField::Duff => {
                let $kv = $k::$duff;
                $body
            }
            other => by_field!(other, $t, |g| {
                let $kv = $k::$frame(g);
                $body
            }),
        }
    };
}

macro_rules! batch_methods {
    ($t:ident, $k:ident) => {
        impl Batch<$t> {
            one_input!($t, sh2_theta_phi_soa, sh2_theta_phi, $k::Sh2ThetaPhi, 2, 10, theta_phi, y: [[$t; 2]; 5],
                "₂Y₂ₘ (m = −2…2) of the θφ frames at (θ, φ).");
            one_input!($t, sh2_euler_soa, sh2_euler, $k::Sh2Euler, 3, 10, euler, y: [[$t; 2]; 5],
                "₂Y₂ₘ of the frames R_z(φ) R_y(θ) R_z(ψ) given as (φ, θ, ψ).");
            one_input!($t, sh2_quaternion_soa, sh2_quaternion, $k::Sh2Quaternion, 4, 10, q, y: [[$t; 2]; 5],
                "₂Y₂ₘ of the frames R(q) (scalar first).");
            one_input!($t, sh2_matrix_soa, sh2_matrix, $k::Sh2Matrix, 9, 10, f, y: [[$t; 2]; 5],
                "₂Y₂ₘ of frames given by their columns.");
            one_input!($t, wigner_d2_euler_soa, wigner_d2_euler, $k::WignerD2Euler, 3, 50, euler, d: [[[$t; 2]; 5]; 5],
                "D² of the rotations R_z(φ) R_y(θ) R_z(ψ).");
            one_input!($t, wigner_d2_quaternion_soa, wigner_d2_quaternion, $k::WignerD2Quaternion, 4, 50, q, d: [[[$t; 2]; 5]; 5],
                "D² of the rotations R(q).");
            one_input!($t, wigner_d2_matrix_soa, wigner_d2_matrix, $k::WignerD2Matrix, 9, 50, f, d: [[[$t; 2]; 5]; 5],
                "D² of rotations given by their columns.");
            two_inputs!($t, encode_theta_phi_soa, encode_theta_phi, $k::EncodeThetaPhi, 2, 4, 12, theta_phi, s, r,
                "S2L2 encode of Stokes vectors in the θφ frames at (θ, φ).");
            two_inputs!($t, encode_euler_soa, encode_euler, $k::EncodeEuler, 3, 4, 12, euler, s, r,
                "S2L2 encode of Stokes vectors in the frames R_z(φ) R_y(θ) R_z(ψ).");
            two_inputs!($t, encode_quaternion_soa, encode_quaternion, $k::EncodeQuaternion, 4, 4, 12, q, s, r,
                "S2L2 encode of Stokes vectors in the frames R(q).");
            two_inputs!($t, encode_matrix_soa, encode_matrix, $k::EncodeMatrix, 9, 4, 12, f, s, r,
                "S2L2 encode of Stokes vectors in frames given by their columns.");
            two_inputs!($t, encode_upper_soa, encode_upper, $k::EncodeUpper, 3, 4, 12, w, s, r,
                "S2L2 encode, upper hemisphere (z ≥ +0) of the geodesic and Duff fields.");
            two_inputs!($t, encode_geodesic_lower_soa, encode_geodesic_lower, $k::EncodeGeodesicLower, 3, 4, 12, w, s, r,
                "S2L2 encode, lower hemisphere (z ≤ −0) of the geodesic field (NaN at the south pole).");
            two_inputs!($t, encode_duff_lower_soa, encode_duff_lower, $k::EncodeDuffLower, 3, 4, 12, w, s, r,
                "S2L2 encode, lower hemisphere (z ≤ −0) of Duff's field.");
            two_inputs!($t, decode_theta_phi_soa, decode_theta_phi, $k::DecodeThetaPhi, 2, 12, 4, theta_phi, r, s,
                "S2L2 decode into the θφ frames at (θ, φ).");
            two_inputs!($t, decode_euler_soa, decode_euler, $k::DecodeEuler, 3, 12, 4, euler, r, s,
                "S2L2 decode into the frames R_z(φ) R_y(θ) R_z(ψ).");
            two_inputs!($t, decode_quaternion_soa, decode_quaternion, $k::DecodeQuaternion, 4, 12, 4, q, r, s,
                "S2L2 decode into the frames R(q).");
            two_inputs!($t, decode_matrix_soa, decode_matrix, $k::DecodeMatrix, 9, 12, 4, f, r, s,
                "S2L2 decode into frames given by their columns.");
            two_inputs!($t, decode_upper_soa, decode_upper, $k::DecodeUpper, 3, 12, 4, w, r, s,
                "S2L2 decode, upper hemisphere of the geodesic and Duff fields.");
            two_inputs!($t, decode_geodesic_lower_soa, decode_geodesic_lower, $k::DecodeGeodesicLower, 3, 12, 4, w, r, s,
                "S2L2 decode, lower hemisphere of the geodesic field.");
            two_inputs!($t, decode_duff_lower_soa, decode_duff_lower, $k::DecodeDuffLower, 3, 12, 4, w, r, s,
                "S2L2 decode, lower hemisphere of Duff's field.");

            /// The frames of `field` at unit directions (as [`FrameField::columns`]).
            /// Struct of arrays: `w` is 3 slices, `f` 9 (column by column).
            ///
            /// ```
            /// use s2l2::{batch::Batch, FrameField};
            #[doc = concat!("let (x, y, z) = ([0.0", stringify!($t), ", 0.6], [0.0, 0.0], [1.0, -0.8]);")]
            #[doc = concat!("let mut f: [Vec<", stringify!($t), ">; 9] = Default::default();")]
            /// f.iter_mut().for_each(|c| c.resize(2, 0.0));
            /// let [a, b, c, d, e, g, h, i, j] = &mut f;
            #[doc = concat!("Batch::<", stringify!($t), ">::new()")]
            ///     .frame_field_soa(FrameField::Geodesic, [&x, &y, &z], [a, b, c, d, e, g, h, i, j])?;
            /// // Item 1 is column by column the scalar frame at (0.6, 0, −0.8).
            /// let want = FrameField::Geodesic.columns([x[1], y[1], z[1]]);
            /// assert!((0..9).all(|k| f[k][1] == want[k / 3][k % 3]));
            /// # Ok::<(), s2l2::batch::BatchError>(())
            /// ```
            pub fn frame_field_soa(
                &self,
                field: FrameField,
                w: [&[$t]; 3],
                f: [&mut [$t]; 9],
            ) -> Result<(), BatchError> {
                let n = first(&lens(&w));
                check(n, "w", &lens(&w))?;
                check(n, "f", &f.each_ref().map(|s| s.len()))?;
                by_field!(field, $t, |g| self.exec(Soa { k: $k::Field(g), a: w, b: [], o: f }));
                Ok(())
            }

            /// The frames of `field` at unit directions. Array of structs.
            ///
            /// ```
            /// use s2l2::{batch::Batch, FrameField};
            #[doc = concat!("let w = [[0.0", stringify!($t), ", 0.0, -1.0], [0.6, 0.0, 0.8]];")]
            #[doc = concat!("let mut f = [[[0.0", stringify!($t), "; 3]; 3]; 2];")]
            #[doc = concat!("Batch::<", stringify!($t), ">::new().frame_field(FrameField::Duff, &w, &mut f)?;")]
            /// assert_eq!(f[0], FrameField::Duff.columns(w[0])); // the south pole, as Mitsuba
            /// assert_eq!(f[1][2], w[1]); // the third column is ω
            /// # Ok::<(), s2l2::batch::BatchError>(())
            /// ```
            pub fn frame_field<V: AsArray<$t, 3>>(
                &self,
                field: FrameField,
                w: &[V],
                f: &mut [[[$t; 3]; 3]],
            ) -> Result<(), BatchError> {
                check(w.len(), "f", &[f.len()])?;
                by_field!(field, $t, |g| self.exec(Aos1 { k: $k::Field(g), a: w, o: f, _t: PhantomData }));
                Ok(())
            }

            /// S2L2 encode of Stokes vectors given in the frames of `field` at unit
            /// directions (as [`crate::representation::encode_direction`]). Struct of arrays.
            ///
            /// ```
            /// use s2l2::{batch::Batch, FrameField};
            #[doc = concat!("let (x, y, z) = ([0.36", stringify!($t), ", 0.0], [0.48, 0.6], [0.8, -0.8]);")]
            #[doc = concat!("let (s0, s1, s2, s3) = ([1.0", stringify!($t), ", 2.0], [0.3, -1.0], [-0.4, 0.5], [0.2, 0.0]);")]
            #[doc = concat!("let mut r: [Vec<", stringify!($t), ">; 12] = core::array::from_fn(|_| vec![0.0; 2]);")]
            #[doc = concat!("Batch::<", stringify!($t), ">::new().encode_direction_soa(")]
            ///     FrameField::Duff,
            ///     [&x, &y, &z],
            ///     [&s0, &s1, &s2, &s3],
            ///     r.each_mut().map(|v| &mut v[..]),
            /// )?;
            /// // Item 1 is bit for bit the scalar encode at (0, 0.6, −0.8).
            /// let want = s2l2::representation::encode_direction(
            #[doc = concat!("    ", ex_vec!($t), "::new(x[1], y[1], z[1]),")]
            ///     FrameField::Duff,
            ///     [s0[1], s1[1], s2[1], s3[1]],
            /// );
            /// assert!((0..12).all(|k| r[k][1] == want[k]));
            /// # Ok::<(), s2l2::batch::BatchError>(())
            /// ```
            pub fn encode_direction_soa(
                &self,
                field: FrameField,
                w: [&[$t]; 3],
                s: [&[$t]; 4],
                r: [&mut [$t]; 12],
            ) -> Result<(), BatchError> {
                let n = first(&lens(&w));
                check(n, "w", &lens(&w))?;
                check(n, "s", &lens(&s))?;
                check(n, "r", &r.each_ref().map(|x| x.len()))?;
                by_direction!(field, $t, $k, EncodeGeodesic, EncodeDuff, EncodeFrame, |k| self.exec(Soa { k, a: w, b: s, o: r }));
                Ok(())
            }

            /// S2L2 encode in the frames of `field` at unit directions. Array of structs.
            ///
            /// ```
            /// use s2l2::{batch::Batch, FrameField};
            #[doc = concat!("let w = [[0.0", stringify!($t), ", 0.0, 1.0], [0.0, 0.0, -1.0]];")]
            #[doc = concat!("let s = [[1.0", stringify!($t), ", 0.5, 0.0, 0.1]; 2];")]
            #[doc = concat!("let mut r = [[0.0", stringify!($t), "; 12]; 2];")]
            #[doc = concat!("Batch::<", stringify!($t), ">::new().encode_direction(FrameField::CubeMap, &w, &s, &mut r)?;")]
            /// // The cube map's frame, then the matrix form (as `representation::encode_direction`).
            #[doc = concat!("let want = s2l2::raw::", stringify!($t), "::encode_matrix(FrameField::CubeMap.columns(w[1]), s[1]);")]
            /// assert_eq!(r[1], want);
            /// # Ok::<(), s2l2::batch::BatchError>(())
            /// ```
            pub fn encode_direction<V: AsArray<$t, 3>>(
                &self,
                field: FrameField,
                w: &[V],
                s: &[[$t; 4]],
                r: &mut [[$t; 12]],
            ) -> Result<(), BatchError> {
                check(w.len(), "s", &[s.len()])?;
                check(w.len(), "r", &[r.len()])?;
                by_direction!(field, $t, $k, EncodeGeodesic, EncodeDuff, EncodeFrame, |k| self.exec(Aos2 { k, a: w, b: s, o: r, _t: PhantomData }));
                Ok(())
            }

            /// S2L2 decode into the frames of `field` at unit directions (as
            /// [`crate::representation::decode_direction`]). Struct of arrays.
            ///
            /// ```
            /// use s2l2::{batch::Batch, FrameField};
            #[doc = concat!("let (x, y, z) = ([0.0", stringify!($t), ", 0.6], [0.0, 0.0], [1.0, -0.8]);")]
            #[doc = concat!("let r: [[", stringify!($t), "; 12]; 2] = [[0.5; 12], core::array::from_fn(|k| k as ", stringify!($t), " / 10.0)];")]
            #[doc = concat!("let rs: [Vec<", stringify!($t), ">; 12] = core::array::from_fn(|k| vec![r[0][k], r[1][k]]);")]
            #[doc = concat!("let mut s: [Vec<", stringify!($t), ">; 4] = core::array::from_fn(|_| vec![0.0; 2]);")]
            #[doc = concat!("Batch::<", stringify!($t), ">::new().decode_direction_soa(")]
            ///     FrameField::ThetaPhi,
            ///     [&x, &y, &z],
            ///     rs.each_ref().map(|v| &v[..]),
            ///     s.each_mut().map(|v| &mut v[..]),
            /// )?;
            /// // Item i is bit for bit the scalar decode (item 0 at the north pole).
            /// for i in 0..2 {
            #[doc = concat!("    let w = ", ex_vec!($t), "::new(x[i], y[i], z[i]);")]
            ///     let want = s2l2::representation::decode_direction(w, FrameField::ThetaPhi, r[i]);
            ///     assert!((0..4).all(|k| s[k][i] == want[k]));
            /// }
            /// # Ok::<(), s2l2::batch::BatchError>(())
            /// ```
            pub fn decode_direction_soa(
                &self,
                field: FrameField,
                w: [&[$t]; 3],
                r: [&[$t]; 12],
                s: [&mut [$t]; 4],
            ) -> Result<(), BatchError> {
                let n = first(&lens(&w));
                check(n, "w", &lens(&w))?;
                check(n, "r", &lens(&r))?;
                check(n, "s", &s.each_ref().map(|x| x.len()))?;
                by_direction!(field, $t, $k, DecodeGeodesic, DecodeDuff, DecodeFrame, |k| self.exec(Soa { k, a: w, b: r, o: s }));
                Ok(())
            }

            /// S2L2 decode into the frames of `field` at unit directions. Array of structs.
            ///
            /// ```
            /// use s2l2::{batch::Batch, FrameField};
            #[doc = concat!("let w = [[0.0", stringify!($t), ", 0.6, -0.8]];")]
            #[doc = concat!("let s = [[1.0", stringify!($t), ", 0.25, -0.5, 0.1]];")]
            #[doc = concat!("let (mut r, mut back) = ([[0.0", stringify!($t), "; 12]], [[0.0; 4]]);")]
            #[doc = concat!("let bt = Batch::<", stringify!($t), ">::new();")]
            /// bt.encode_direction(FrameField::ThetaPhi, &w, &s, &mut r)?;
            /// bt.decode_direction(FrameField::ThetaPhi, &w, &r, &mut back)?;
            /// // Decoding in the same frames inverts the encode (Eq. 18).
            /// assert!((0..4).all(|k| (back[0][k] - s[0][k]).abs() < 1e-6));
            /// # Ok::<(), s2l2::batch::BatchError>(())
            /// ```
            pub fn decode_direction<V: AsArray<$t, 3>>(
                &self,
                field: FrameField,
                w: &[V],
                r: &[[$t; 12]],
                s: &mut [[$t; 4]],
            ) -> Result<(), BatchError> {
                check(w.len(), "r", &[r.len()])?;
                check(w.len(), "s", &[s.len()])?;
                by_direction!(field, $t, $k, DecodeGeodesic, DecodeDuff, DecodeFrame, |k| self.exec(Aos2 { k, a: w, b: r, o: s, _t: PhantomData }));
                Ok(())
            }
        }
    };
}

batch_methods!(f32, k32);
batch_methods!(f64, k64);
