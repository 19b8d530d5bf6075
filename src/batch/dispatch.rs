//! Dispatch levels: the CPU code paths ([`Level`]), their run-time detection, and the
//! `#[target_feature]` clones through which a batch job runs at a level.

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

/// One batch call, ready to run: the loop is in `run`, always inlined into the
/// `#[target_feature]` clones below, which pass the level they run at (for code that
/// picks intrinsics by level: the array-of-structs block transposes). The
/// environment-map resampler's bands are jobs too.
pub(crate) trait Job: Sized {
    fn run(self, level: Level);
}

/// A [`Job`] that can be cut in two (for rayon).
pub(super) trait ParJob: Job + Send {
    #[cfg_attr(not(feature = "rayon"), allow(dead_code))]
    fn len(&self) -> usize;
    #[cfg_attr(not(feature = "rayon"), allow(dead_code))]
    fn split_at(self, mid: usize) -> (Self, Self);
}

/// Runs `job` at `level`. The `#[target_feature]` clones exist only with `std`, the
/// only build where [`Level::is_supported`] can hold for them (run-time detection):
/// without it they would be dead code, and on soft-float targets (`x86_64-unknown-none`)
/// LLVM cannot compile their vector float code at all.
///
/// Callers pass only a supported `level`: a [`Batch`](super::Batch)'s (checked when it is
/// made) or one the resampler took from [`Level::detect`] or checked itself.
pub(crate) fn dispatch<J: Job>(level: Level, job: J) {
    match level {
        #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
        // SAFETY: callers pass `Avx2Fma` only if `is_supported` said so.
        Level::Avx2Fma => unsafe { run_avx2(job) },
        #[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
        // SAFETY: callers pass `Avx512` only if `is_supported` said so.
        Level::Avx512 => unsafe { run_avx512(job) },
        _ => job.run(level),
    }
}

/// The item (a function) given, compiled with [`Level::Avx2Fma`]'s instructions, where
/// that level can exist (the one place that names them).
macro_rules! avx2_clone {
    ($($item:tt)*) => {
        #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
        #[target_feature(enable = "avx2,fma")]
        $($item)*
    };
}
pub(super) use avx2_clone;

/// The item (a function) given, compiled with [`Level::Avx512`]'s instructions, where
/// that level can exist (the one place that names them).
macro_rules! avx512_clone {
    ($($item:tt)*) => {
        #[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
        #[target_feature(enable = "avx512f,avx512vl,avx512dq,avx512bw,avx2,fma")]
        $($item)*
    };
}
pub(super) use avx512_clone;

avx2_clone! {
    unsafe fn run_avx2<J: Job>(job: J) {
        job.run(Level::Avx2Fma);
    }
}

avx512_clone! {
    unsafe fn run_avx512<J: Job>(job: J) {
        job.run(Level::Avx512);
    }
}
