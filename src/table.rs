//! The kernel table at run time: every kernel of [`crate::raw`] in every form as
//! one [`Entry`], with its arities and a flat evaluation.
//!
//! It is generated from the generator's table (`s2l2_macros::for_each_kernel!`,
//! which reads `s2l2_codegen::table`), as are the raw kernels, the [`crate::Real`]
//! methods and the [`crate::batch`] methods, so the four can never disagree: a
//! form added to the generator appears in all of them. Tools that enumerate
//! kernels (the CLI's bench, the criterion benches, the tests) walk
//! [`Entry::ALL`] instead of keeping a list.
//!
//! ```
//! use s2l2::table::Entry;
//! let e: Entry = "encode_quaternion".parse().unwrap();
//! assert_eq!((e.kernel(), e.form()), ("encode", "quaternion"));
//! assert_eq!((e.frame_len(), e.second_len(), e.output_len()), (4, 4, 12));
//! // Flat evaluation: the frame's scalars, then the second input; bit for bit the raw kernel.
//! let (q, s) = ([0.8f64, -0.1, 0.5, 0.3], [1.0, 0.5, -0.25, 0.1]);
//! let mut r = [0.0; 12];
//! e.eval(&q, &s, &mut r).unwrap();
//! assert_eq!(r, s2l2::raw::f64::encode_quaternion(q, s));
//! ```

use core::fmt;
use core::str::FromStr;

use crate::Real;

/// The Rust type of a shape of `for_each_kernel!` over the scalar type `$t`.
macro_rules! shape {
    ($t:ty; [scalar]) => {
        $t
    };
    ($t:ty; [array $n:literal]) => {
        [$t; $n]
    };
    ($t:ty; [columns]) => {
        [[$t; 3]; 3]
    };
    ($t:ty; [complex5]) => {
        [[$t; 2]; 5]
    };
    ($t:ty; [complex5x5]) => {
        [[[$t; 2]; 5]; 5]
    };
}
pub(crate) use shape;

pub(crate) use flat::Flat;

/// Slices whose lengths do not match an [`Entry`]'s arities.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LengthError {
    /// `frame`, `second` or `out`.
    pub argument: &'static str,
    /// The length the entry needs.
    pub expected: usize,
    /// The length given.
    pub got: usize,
}

impl fmt::Display for LengthError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "`{}` has {} scalars; the kernel needs {}",
            self.argument, self.got, self.expected
        )
    }
}

#[cfg(feature = "std")]
impl std::error::Error for LengthError {}

/// A name given to [`Entry::from_str`] that is no entry's [`Entry::name`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnknownEntry;

impl fmt::Display for UnknownEntry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("unknown kernel; expected one of: ")?;
        for (i, e) in Entry::ALL.iter().enumerate() {
            let sep = if i == 0 { "" } else { ", " };
            write!(f, "{sep}{}", e.name())?;
        }
        Ok(())
    }
}

#[cfg(feature = "std")]
impl std::error::Error for UnknownEntry {}

macro_rules! is_angles {
    (angles) => {
        true
    };
    (none) => {
        false
    };
}

macro_rules! entries {
    ([] $({
        kernel = $k:ident, form = $f:ident, name = $name:ident, soa = $soa:ident, camel = $c:ident,
        trig = $trig:ident, frame_name = $fname:ident, frame = [$(($p:ident: $ps:tt))+],
        second = [$(($q:ident: $qs:tt))?], output_name = $oname:ident, output = $o:tt,
        lens = [$na:literal $nb:literal $no:literal], summary = $doc:literal,
    })*) => {
        /// A kernel in one form: the functions of [`crate::raw`] (and the
        /// [`crate::batch`] methods of the same names), in the generator's order.
        /// Names are the functions' names (`sh2_quaternion`, `frame_perspective`).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Entry {
            $(#[doc = $doc] $c,)*
        }

        impl Entry {
            /// Every entry, in the generator's order (`sh2`, `wigner_d2`,
            /// `encode`, `decode`, `frame`; forms in each kernel's order).
            pub const ALL: &'static [Entry] = &[$(Entry::$c),*];

            /// The function name, `KERNEL_FORM`.
            #[must_use]
            pub fn name(self) -> &'static str {
                match self { $(Entry::$c => stringify!($name),)* }
            }

            /// The kernel: `sh2`, `wigner_d2`, `encode`, `decode` or `frame`.
            #[must_use]
            pub fn kernel(self) -> &'static str {
                match self { $(Entry::$c => stringify!($k),)* }
            }

            /// The form: `theta_phi`, `euler`, `quaternion`, `matrix`, `upper`, …
            #[must_use]
            pub fn form(self) -> &'static str {
                match self { $(Entry::$c => stringify!($f),)* }
            }

            /// One sentence on what it computes.
            #[must_use]
            pub fn summary(self) -> &'static str {
                match self { $(Entry::$c => $doc,)* }
            }

            /// Whether its inputs are angles (θφ and Euler forms, through `sin_cos`).
            #[must_use]
            pub fn has_angles(self) -> bool {
                match self { $(Entry::$c => is_angles!($trig),)* }
            }

            /// Scalars of the frame input (θφ 2, Euler 3, quaternion 4,
            /// matrix 9 column by column, direction 3).
            #[must_use]
            pub fn frame_len(self) -> usize {
                match self { $(Entry::$c => $na,)* }
            }

            /// Scalars of the second input: 4 (encode: Stokes), 12 (decode:
            /// S2L2), 3 (perspective frame: up vector), else 0.
            #[must_use]
            pub fn second_len(self) -> usize {
                match self { $(Entry::$c => $nb,)* }
            }

            /// Scalars of the output (₂Y₂ₘ 10, D² 50, S2L2 12, Stokes 4, frame 9
            /// column by column), in the raw kernel's array order.
            #[must_use]
            pub fn output_len(self) -> usize {
                match self { $(Entry::$c => $no,)* }
            }

            /// Evaluates the raw kernel ([`crate::raw`]) on one item given as flat
            /// scalars: `frame` ([`Entry::frame_len`]), `second`
            /// ([`Entry::second_len`]) and `out` ([`Entry::output_len`]), each in
            /// the order of the raw kernel's arrays. Bit for bit the raw kernel.
            ///
            /// # Errors
            ///
            /// [`LengthError`] when a slice has the wrong length (nothing is written).
            pub fn eval<T: Real>(self, frame: &[T], second: &[T], out: &mut [T]) -> Result<(), LengthError> {
                for (argument, expected, got) in [
                    ("frame", self.frame_len(), frame.len()),
                    ("second", self.second_len(), second.len()),
                    ("out", self.output_len(), out.len()),
                ] {
                    if expected != got {
                        return Err(LengthError { argument, expected, got });
                    }
                }
                match self {
                    $(Entry::$c => {
                        let mut it = frame.iter().copied();
                        $(let $p: shape!(T; $ps) = Flat::take(&mut it);)+
                        $(let $q: shape!(T; $qs) = Flat::take(&mut second.iter().copied());)?
                        Flat::put(T::$name($($p),+ $(, $q)?), &mut out.iter_mut());
                    })*
                }
                Ok(())
            }
        }
    };
}
s2l2_macros::for_each_kernel!(entries);

impl fmt::Display for Entry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Entry {
    type Err = UnknownEntry;

    /// Parses [`Entry::name`].
    fn from_str(s: &str) -> Result<Entry, UnknownEntry> {
        Entry::ALL
            .iter()
            .copied()
            .find(|e| e.name() == s)
            .ok_or(UnknownEntry)
    }
}

/// The sealed trait behind [`Entry::eval`] (a supertrait of [`Real`]).
mod flat {
    /// A value of a kernel shape read from, or written to, consecutive scalars.
    pub trait Flat<T>: Sized {
        /// Reads the value from the next scalars of `it` (which has enough).
        fn take(it: &mut impl Iterator<Item = T>) -> Self;
        /// Writes the value to the next scalars of `out` (which has enough).
        fn put<'a>(self, out: &mut impl Iterator<Item = &'a mut T>)
        where
            T: 'a;
    }

    macro_rules! flat_scalar {
        ($t:ty) => {
            impl Flat<$t> for $t {
                #[inline(always)]
                fn take(it: &mut impl Iterator<Item = $t>) -> $t {
                    it.next().unwrap_or_default()
                }
                #[inline(always)]
                fn put<'a>(self, out: &mut impl Iterator<Item = &'a mut $t>) {
                    if let Some(o) = out.next() {
                        *o = self;
                    }
                }
            }
        };
    }
    flat_scalar!(f32);
    flat_scalar!(f64);

    impl<T, U: Flat<T>, const N: usize> Flat<T> for [U; N] {
        #[inline(always)]
        fn take(it: &mut impl Iterator<Item = T>) -> Self {
            core::array::from_fn(|_| U::take(it))
        }
        #[inline(always)]
        fn put<'a>(self, out: &mut impl Iterator<Item = &'a mut T>)
        where
            T: 'a,
        {
            for u in self {
                u.put(out);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_are_checked() {
        let e = Entry::DecodeMatrix;
        let mut out = [0.0f32; 4];
        let err = e.eval(&[0.0; 9], &[0.0; 11], &mut out).unwrap_err();
        assert_eq!((err.argument, err.expected, err.got), ("second", 12, 11));
    }
}
