//! Argument layouts: the flat-array views of array-of-structs items ([`AsArray`],
//! [`FromArray`]), slice splitting, the length checks and their [`BatchError`].

use core::fmt;

use super::dispatch::Level;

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
    /// [`Batch::with_level`](super::Batch::with_level) was asked for a level this CPU or build lacks.
    Unsupported(Level),
    /// [`Batch::soa`](super::Batch::soa) or [`Batch::aos`](super::Batch::aos): an
    /// argument with the wrong number of component slices (struct of arrays), or a
    /// flat buffer whose length is not a multiple of the item size (array of structs).
    Arity {
        /// The argument (`"a"`, `"b"`, `"o"`).
        argument: &'static str,
        /// The number of slices, or the item size, the kernel needs.
        expected: usize,
        /// The number of slices, or the buffer length, given.
        found: usize,
    },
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
            BatchError::Arity {
                argument,
                expected,
                found,
            } => write!(
                f,
                "batch arity mismatch: {argument} has {found} (slices, or scalars not a multiple \
                 of the item size {expected}); the kernel needs {expected}"
            ),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for BatchError {}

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
    /// Whether the item's memory is `N` scalars, no padding, so that the batch loops
    /// may read it as scalars: component `c` of the flat array at slot `SLOT[c]`.
    #[doc(hidden)]
    const FLAT: bool = false;
    /// Where each component of the flat array lies in the item's memory (with `FLAT`).
    #[doc(hidden)]
    const SLOT: [usize; N] = {
        let mut slot = [0; N];
        let mut c = 0;
        while c < N {
            slot[c] = c;
            c += 1;
        }
        slot
    };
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
    /// As [`AsArray::FLAT`]: whether the item's memory is the flat array itself.
    #[doc(hidden)]
    const FLAT: bool = false;
    /// From the flat array.
    fn from_array(a: [T; N]) -> Self;
}

macro_rules! layouts {
    ($t:ident, $q:ty, $m:ty, $v:ty) => {
        impl<const N: usize> sealed::Sealed for [$t; N] {}
        impl<const N: usize> AsArray<$t, N> for [$t; N] {
            const FLAT: bool = true;
            #[inline(always)]
            fn as_array(self) -> [$t; N] {
                self
            }
        }
        impl<const N: usize> FromArray<$t, N> for [$t; N] {
            const FLAT: bool = true;
            #[inline(always)]
            fn from_array(a: [$t; N]) -> Self {
                a
            }
        }
        impl sealed::Sealed for [[$t; 3]; 3] {}
        impl AsArray<$t, 9> for [[$t; 3]; 3] {
            const FLAT: bool = true;
            #[inline(always)]
            fn as_array(self) -> [$t; 9] {
                let [[a, b, c], [d, e, f], [g, h, i]] = self;
                [a, b, c, d, e, f, g, h, i]
            }
        }
        impl FromArray<$t, 9> for [[$t; 3]; 3] {
            const FLAT: bool = true;
            #[inline(always)]
            fn from_array(x: [$t; 9]) -> Self {
                let [a, b, c, d, e, f, g, h, i] = x;
                [[a, b, c], [d, e, f], [g, h, i]]
            }
        }
        impl sealed::Sealed for [[$t; 2]; 5] {}
        impl AsArray<$t, 10> for [[$t; 2]; 5] {
            const FLAT: bool = true;
            #[inline(always)]
            fn as_array(self) -> [$t; 10] {
                // SAFETY: arrays have no padding; both are 10 contiguous `$t`.
                unsafe { core::mem::transmute::<[[$t; 2]; 5], [$t; 10]>(self) }
            }
        }
        impl FromArray<$t, 10> for [[$t; 2]; 5] {
            const FLAT: bool = true;
            #[inline(always)]
            fn from_array(x: [$t; 10]) -> Self {
                // SAFETY: arrays have no padding; both are 10 contiguous `$t`.
                unsafe { core::mem::transmute::<[$t; 10], [[$t; 2]; 5]>(x) }
            }
        }
        impl sealed::Sealed for [[[$t; 2]; 5]; 5] {}
        impl AsArray<$t, 50> for [[[$t; 2]; 5]; 5] {
            const FLAT: bool = true;
            #[inline(always)]
            fn as_array(self) -> [$t; 50] {
                // SAFETY: arrays have no padding; both are 50 contiguous `$t`.
                unsafe { core::mem::transmute::<[[[$t; 2]; 5]; 5], [$t; 50]>(self) }
            }
        }
        impl FromArray<$t, 50> for [[[$t; 2]; 5]; 5] {
            const FLAT: bool = true;
            #[inline(always)]
            fn from_array(x: [$t; 50]) -> Self {
                // SAFETY: arrays have no padding; both are 50 contiguous `$t`.
                unsafe { core::mem::transmute::<[$t; 50], [[[$t; 2]; 5]; 5]>(x) }
            }
        }
        impl sealed::Sealed for $q {}
        impl AsArray<$t, 4> for $q {
            // glam: `x, y, z, w` (checked by size where read), scalar first here.
            const FLAT: bool = true;
            const SLOT: [usize; 4] = [3, 0, 1, 2];
            #[inline(always)]
            fn as_array(self) -> [$t; 4] {
                [self.w, self.x, self.y, self.z]
            }
        }
        impl sealed::Sealed for $m {}
        impl AsArray<$t, 9> for $m {
            // glam `#[repr(C)]`: columns of `x, y, z` (checked by size where read).
            const FLAT: bool = true;
            #[inline(always)]
            fn as_array(self) -> [$t; 9] {
                self.to_cols_array()
            }
        }
        impl sealed::Sealed for $v {}
        impl AsArray<$t, 3> for $v {
            // glam `#[repr(C)]`: columns of `x, y, z` (checked by size where read).
            const FLAT: bool = true;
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
pub(super) trait Split: Sized {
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

pub(super) fn check_each(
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
pub(super) fn check(n: usize, argument: &'static str, lens: &[usize]) -> Result<(), BatchError> {
    check_each(n, argument, lens.iter().copied())
}

/// Checks that a struct-of-arrays argument has `expected` component slices.
pub(super) fn arity(
    argument: &'static str,
    expected: usize,
    found: usize,
) -> Result<(), BatchError> {
    if expected == found {
        Ok(())
    } else {
        Err(BatchError::Arity {
            argument,
            expected,
            found,
        })
    }
}

/// The item count of a flat array-of-structs buffer of `len` scalars in items of
/// `size` (> 0) scalars.
pub(super) fn items(argument: &'static str, size: usize, len: usize) -> Result<usize, BatchError> {
    if len.is_multiple_of(size) {
        Ok(len / size)
    } else {
        Err(BatchError::Arity {
            argument,
            expected: size,
            found: len,
        })
    }
}

pub(super) fn lens<S: AsRef<[T]>, T, const N: usize>(s: &[S; N]) -> [usize; N] {
    core::array::from_fn(|i| s[i].as_ref().len())
}

/// The first input length of a struct-of-arrays call (its first slice; 0 if none).
pub(super) fn first(lens: &[usize]) -> usize {
    lens.first().copied().unwrap_or(0)
}
