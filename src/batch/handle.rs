//! The [`Batch`] handle: a precision, a dispatch level and (feature `rayon`) whether
//! calls are split across threads.

use core::marker::PhantomData;

use super::dispatch::{dispatch, Level, ParJob};
use super::layout::BatchError;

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
    /// The fastest level of this CPU ([`Level::detect`]) for every method (both
    /// layouts), one thread.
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

    /// A given level for every method (both layouts); [`BatchError::Unsupported`] if this
    /// CPU or build lacks it.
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

    /// Runs a job (either layout) at [`Batch::level`].
    pub(super) fn exec<J: ParJob>(&self, job: J) {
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
