//! The compute floor ([`Batch::compute_floor`]): a kernel's operation mix with no
//! memory traffic, the compute-bound pass that `s2l2 bench` compares each kernel with.
//!
//! Each operation class (add, mul, div, sqrt, sin/cos) has its own independent chains
//! of vectors of the level's width: 6 chains of adds and 6 of muls, enough to fill two
//! pipes of latency 3 (AMD Zen 3, where this was tuned: 2 adds or muls per cycle alone)
//! while both sets fit in AVX2's 16 vector registers (8 chains measured slower there when
//! both run, by spills); 4 of the others. On a core with latency-4 adds (recent Intel)
//! 6 chains fill 3/4 of the pipes, and the floor is that much too high in add-only or
//! mul-only stretches.
//!
//! Negations are not timed: in the compiled kernels LLVM folds them into the adjacent
//! operation (`a + (−b)` into `a − b`, `−(c · x)` into `(−c) · x` for a constant `c`),
//! and leaving them out keeps the floor a lower bound.
//!
//! The counts of one call are cut into segments in which a fixed set of classes runs
//! side by side (the classes still owing operations), so classes on different pipes
//! overlap as far as the core lets them, and each segment's loop body is straight-line
//! code of that set (one monomorphized loop per set). The order of operations does not
//! change the floor: every class's total, and nothing else, is what the kernel's counts
//! fix.
//!
//! The chains stay finite and normal: `x + a` with a tiny `a`, `x · 1`, `1 / x` from
//! 1.5 (alternating 1.5, 2/3), `√x` from 2 (reaching 1 after some 50 steps: a core whose
//! square root is faster on such inputs would make the floor low there), and `cos x − sin x` by the
//! crate's `sin_cos` polynomial (so each sin/cos step also does one subtraction, ~3% of
//! the polynomial's own operations). The constants pass through
//! [`core::hint::black_box`], so the compiler folds none of it.

use super::dispatch::{Job, Level, ParJob};
use super::Batch;
use core::hint::black_box;

/// Live operations per item of a kernel: what [`Batch::compute_floor`] runs per item
/// (`s2l2 bench` takes them from the generator's programs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpMix {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Negations.
    pub neg: usize,
    /// Divisions.
    pub div: usize,
    /// Square roots.
    pub sqrt: usize,
    /// `sin_cos` calls (the crate's polynomial, as the batch loops evaluate it).
    pub sincos: usize,
}

/// Chains per class, in the order add, mul, div, sqrt, sincos.
const CHAINS: [usize; 5] = [6, 6, 4, 4, 4];
/// Items per block, in units of a vector's lanes: a multiple of every class's chains,
/// so that its iterations cover the block exactly.
const BLOCK_VECTORS: usize = 12;

/// The chains of every class.
#[derive(Clone, Copy)]
struct Chains<T, const L: usize> {
    add: [[T; L]; 6],
    mul: [[T; L]; 6],
    div: [[T; L]; 4],
    sqrt: [[T; L]; 4],
    sc: [[T; L]; 4],
}

/// What the loop needs of a precision: the crate's arithmetic (`Real`) and its
/// `sin_cos` polynomial (`Poly`, as the batch loops evaluate it).
trait Prec: crate::Real + crate::math::Poly + Send + Sync {}
impl<T: crate::Real + crate::math::Poly + Send + Sync> Prec for T {}

/// `cos x − sin x` by the polynomial: the sin/cos chains' step.
#[inline(always)]
fn cos_minus_sin<T: Prec>(x: T) -> T {
    let (s, c) = crate::math::poly::sin_cos(x);
    c - s
}

/// `iters` steps of the classes in `M` (bit k: class k in [`CHAINS`]' order).
#[inline(always)]
fn segment<T: Prec, const L: usize, const M: u8>(x: &mut Chains<T, L>, iters: usize, k: [T; 3]) {
    let [a, one, num] = k;
    let mut c = *x;
    /// One step of `op` on every lane of every chain of a class.
    #[inline(always)]
    fn step<T: Copy, const L: usize, const C: usize>(v: &mut [[T; L]; C], op: impl Fn(T) -> T) {
        // One loop over the lanes of all chains: the loop vectorizer takes the long
        // bodies (sin/cos) that the SLP vectorizer of unrolled chains does not.
        for e in v.as_flattened_mut() {
            *e = op(*e);
        }
    }
    for _ in 0..iters {
        if M & 1 != 0 {
            step(&mut c.add, |e| e + a);
        }
        if M & 2 != 0 {
            step(&mut c.mul, |e| e * one);
        }
        if M & 4 != 0 {
            step(&mut c.div, |e| num / e);
        }
        if M & 8 != 0 {
            step(&mut c.sqrt, crate::math::poly::sqrt);
        }
        if M & 16 != 0 {
            step(&mut c.sc, cos_minus_sin);
        }
    }
    *x = c;
}

/// One compute-floor call: `blocks` blocks of `BLOCK_VECTORS · L` items.
struct Mix<T, const L: usize> {
    mix: OpMix,
    blocks: usize,
    _t: core::marker::PhantomData<T>,
}

/// The segments of a mix: `(mask, iterations per block)`, the classes still owing
/// iterations run side by side up to the next class's total (bit k of a mask: class k
/// in [`CHAINS`]' order). At most five; unused entries are `(0, 0)`.
fn schedule(m: OpMix) -> [(u8, usize); 5] {
    let counts = [m.add, m.mul, m.div, m.sqrt, m.sincos];
    // Iterations per block of each class: its operations over its chains' vectors.
    let per_block: [usize; 5] = core::array::from_fn(|i| counts[i] * BLOCK_VECTORS / CHAINS[i]);
    let mut out = [(0, 0); 5];
    let mut done = 0;
    for slot in &mut out {
        let Some(next) = per_block.iter().copied().filter(|&p| p > done).min() else {
            break;
        };
        let mask = (0..5).fold(0u8, |m, i| m | (u8::from(per_block[i] > done) << i));
        *slot = (mask, next - done);
        done = next;
    }
    out
}

impl<T: Prec, const L: usize> Job for Mix<T, L> {
    #[inline(always)]
    fn run(self, _: Level) {
        let v = |x: f64| [[T::from_f64(x); L]; 6];
        let w = |x: f64| [[T::from_f64(x); L]; 4];
        let mut x = Chains {
            add: v(1.0),
            mul: v(1.0),
            div: w(1.5),
            sqrt: w(2.0),
            sc: w(0.5),
        };
        let k = [T::from_f64(black_box(2e-7)), T::from_f64(black_box(1.0)), T::from_f64(black_box(1.0))];
        for (mask, per_block) in schedule(self.mix) {
            let iters = per_block * self.blocks;
            macro_rules! masks {
                ($($m:literal)*) => {
                    match mask {
                        0 => {}
                        $($m => segment::<T, L, $m>(&mut x, iters, k),)*
                        _ => unreachable!("a mask of five classes"),
                    }
                };
            }
            masks!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29
                30 31);
        }
        black_box(&x);
    }
}

impl<T: Prec, const L: usize> ParJob for Mix<T, L> {
    fn len(&self) -> usize {
        self.blocks * BLOCK_VECTORS * L
    }
    fn split_at(self, mid: usize) -> (Self, Self) {
        let b = (mid / (BLOCK_VECTORS * L)).min(self.blocks);
        let part = |blocks| Mix {
            mix: self.mix,
            blocks,
            _t: core::marker::PhantomData,
        };
        (part(b), part(self.blocks - b))
    }
}

macro_rules! compute_floor {
    ($t:ty) => {
        impl Batch<$t> {
            /// The compute floor of a kernel with operation counts `mix` over `n` items:
            /// the same operations with no memory traffic, as independent chains at this
            /// handle's dispatch level (vectors of its width) and threads, so that only
            /// the core's throughput for that mix bounds it (see `src/batch/compute.rs`).
            /// Runs the mix
            /// for `n` rounded up to a whole block (12 vectors of the level's width);
            /// returns that item count.
            ///
            /// ```
            /// use s2l2::batch::{Batch, OpMix};
            /// let mix = OpMix { add: 30, mul: 40, ..OpMix::default() };
            /// let items = Batch::<f32>::new().compute_floor(mix, 1000);
            /// assert!(items >= 1000 && items < 1000 + 12 * 16);
            /// ```
            ///
            /// For the `s2l2` CLI (`s2l2 bench`): hidden from the docs and not part of
            /// the library's supported API.
            #[doc(hidden)]
            pub fn compute_floor(&self, mix: OpMix, n: usize) -> usize {
                const SIZE: usize = core::mem::size_of::<$t>();
                macro_rules! go {
                    ($bytes:literal) => {{
                        const L: usize = $bytes / SIZE;
                        let blocks = n.div_ceil(BLOCK_VECTORS * L);
                        let job = Mix::<$t, L> {
                            mix,
                            blocks,
                            _t: core::marker::PhantomData,
                        };
                        self.exec(job);
                        blocks * BLOCK_VECTORS * L
                    }};
                }
                match self.level() {
                    super::Level::Portable => go!(16),
                    super::Level::Avx2Fma => go!(32),
                    super::Level::Avx512 => go!(64),
                }
            }
        }
    };
}
compute_floor!(f32);
compute_floor!(f64);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_class_and_the_empty_mix_run() {
        let b = Batch::<f64>::new();
        assert_eq!(b.compute_floor(OpMix::default(), 0), 0);
        let one = |i: usize| {
            let mut c = [0; 6];
            c[i] = 3;
            OpMix {
                add: c[0],
                mul: c[1],
                neg: c[2],
                div: c[3],
                sqrt: c[4],
                sincos: c[5],
            }
        };
        for i in 0..6 {
            assert!(b.compute_floor(one(i), 100) >= 100);
            assert!(Batch::<f32>::new().compute_floor(one(i), 100) >= 100);
        }
    }

    /// Every class gets exactly its count per item: iterations × chains × lanes over a
    /// block's items.
    #[test]
    fn the_schedule_runs_each_count_exactly() {
        for m in [
            OpMix { add: 35, mul: 77, neg: 4, div: 1, ..OpMix::default() },
            OpMix { add: 3, mul: 27, sincos: 2, ..OpMix::default() },
            OpMix { add: 8, mul: 18, div: 1, sqrt: 1, ..OpMix::default() },
            OpMix { add: 5, mul: 5, div: 5, sqrt: 5, sincos: 5, neg: 0 },
            OpMix { neg: 9, ..OpMix::default() },
        ] {
            let mut per_class = [0; 5];
            for (mask, iters) in schedule(m) {
                for (k, c) in per_class.iter_mut().enumerate() {
                    if mask & (1 << k) != 0 {
                        *c += iters * CHAINS[k];
                    }
                }
            }
            let want = [m.add, m.mul, m.div, m.sqrt, m.sincos].map(|c| c * BLOCK_VECTORS);
            assert_eq!(per_class, want, "{m:?}");
        }
        // Segments shrink: each mask is a subset of the one before.
        let s = schedule(OpMix { add: 35, mul: 77, div: 1, ..OpMix::default() });
        assert_eq!(s.map(|x| x.0), [0b111, 0b011, 0b010, 0, 0]);
    }

    #[test]
    fn splitting_keeps_every_block() {
        let m = Mix::<f32, 8> {
            mix: OpMix::default(),
            blocks: 10,
            _t: core::marker::PhantomData,
        };
        let (a, b) = m.split_at(3 * BLOCK_VECTORS * 8 + 5);
        assert_eq!((a.blocks, b.blocks), (3, 7));
    }
}
