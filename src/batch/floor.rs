//! The streaming floor ([`Batch::stream_floor`]): the batch loops with a trivial body, the
//! memory-bound pass that `s2l2 bench` compares each kernel with.

use super::dispatch::{dispatch, Job, Level};
use super::layout::check_each;
use super::loops::{Kern, Soa};
use super::{Batch, BatchError};

/// The streaming floor for component counts that no kernel has: slice copies in blocks.
struct Floor<'a, 'b, 'c, 'd, T> {
    a: &'a [&'b [T]],
    b: &'a [&'b [T]],
    o: &'c mut [&'d mut [T]],
}

impl<T: Copy + core::ops::Add<Output = T>> Job for Floor<'_, '_, '_, '_, T> {
    #[inline(always)]
    fn run(self, _: Level) {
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
    ///
    /// For the `s2l2` CLI (`s2l2 bench`) and the crate's benches: hidden from the docs and
    /// not part of the library's supported API.
    #[doc(hidden)]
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
                    _ if a.len() + b.len() > 0 => dispatch(self.level(), Floor { a, b, o }),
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
            (3, 3, 9),
            (3, 0, 3),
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
