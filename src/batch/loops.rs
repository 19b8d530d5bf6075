//! The loops of a batch call: the [`Kern`] interface they call, the struct-of-arrays
//! loops (one per arity, on separate slices) and the array-of-structs block loops, each
//! with its pass that recomputes the rare items.

use core::marker::PhantomData;

use super::dispatch::{Job, Level, ParJob};
use super::layout::{AsArray, FromArray, Split};
use super::transpose::{Lanes, BLOCK};
#[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
use super::transpose::MAX_512;

/// A kernel on flattened inputs `a` (frame), `b` (Stokes or S2L2 vector).
///
/// A kernel whose fast formula does not hold on a few inputs (`RARE`) flags
/// them with `rare`; the loops then compute those items with `eval_rare` (the
/// scalar API) in a second pass over each block, so that the main pass stays
/// branch-free.
pub(super) trait Kern<T, const NA: usize, const NB: usize, const NO: usize>:
    Copy + Send + Sync
{
    /// Whether `rare` can ever be true.
    const RARE: bool = false;
    fn eval(&self, a: [T; NA], b: [T; NB]) -> [T; NO];
    /// [`Kern::eval`], each output handed to `out(k, value)` (`k` its index in the
    /// output array) as soon as it is computed, so that a loop can store it there
    /// (the emitted kernels' `output = sink` form); the same bits.
    #[inline(always)]
    fn eval_into(&self, a: [T; NA], b: [T; NB], out: &mut impl FnMut(usize, T)) {
        for (k, v) in self.eval(a, b).into_iter().enumerate() {
            out(k, v);
        }
    }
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

/// The loops of a kernel with more outputs than this (D²: 50) store each output as
/// soon as it is computed ([`Kern::eval_into`]), into the output slices (the
/// struct-of-arrays loop) or the block's component arrays (the array-of-structs
/// block loops); with all of them held to the end of the item, the D² loops spilled
/// most of the vector registers (`wigner_d2:quaternion` f32 struct of arrays: 65
/// spill stores and 65 reloads per 16-item loop at AVX-512, 9 and 9 now). Kernels
/// with fewer outputs return them and then store them: there, stores in between
/// lengthened the live ranges of the inputs (decode: +6–10% instructions), and the
/// struct-of-arrays sink path, which knows the slices apart (see `items` in
/// `soa_arity!`), let LLVM turn an output that copies an input (a frame's ω̂,
/// encode's `r0 = s0`) into a `memcpy` pass of its own, which reads the input again.
const SINK_OUTPUTS: usize = 16;

/// Struct-of-arrays call: `NA` + `NB` input slices, `NO` output slices, all of one length.
pub(super) struct Soa<'a, T, K, const NA: usize, const NB: usize, const NO: usize> {
    pub(super) k: K,
    pub(super) a: [&'a [T]; NA],
    pub(super) b: [&'a [T]; NB],
    pub(super) o: [&'a mut [T]; NO],
}

/// Implements [`Job`] for one arity of [`Soa`] with a loop whose slices are separate
/// parameters, so that the compiler knows they do not alias (`&mut [T]` and `&[T]`
/// parameters are `noalias`) and vectorizes it without run-time checks.
macro_rules! soa_arity {
    ($f:ident, $na:literal, $nb:literal, $no:literal; [$($a:ident)*]; [$($b:ident)*]; [$o0:ident $($o:ident)*]) => {
        #[inline(always)]
        #[allow(clippy::too_many_arguments)]
        fn $f<T: Copy, K: Kern<T, $na, $nb, $no>>(
            level: Level,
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
                $f::pass(level, k, $($a,)* $($b,)* $o0, $($o,)*);
                return;
            }
            let mut start = 0;
            while start < n {
                let end = n.min(start + RARE_BLOCK);
                $(let $a = &$a[start..end];)*
                $(let $b = &$b[start..end];)*
                $(let $o = &mut $o[start..end];)*
                let $o0 = &mut $o0[start..end];
                $f::pass(level, k, $($a,)* $($b,)* $o0, $($o,)*);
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
            use super::super::dispatch::{avx2_clone, avx512_clone, Level};

            /// The branch-free pass over equal-length slices at `level`: [`items`],
            /// inlined, or for a kernel of more than [`super::SINK_OUTPUTS`] outputs
            /// through a function of its own per level.
            #[inline(always)]
            #[allow(clippy::too_many_arguments)]
            pub(super) fn pass<T: Copy, K: super::Kern<T, $na, $nb, $no>>(
                level: Level,
                k: &K,
                $($a: &[T],)*
                $($b: &[T],)*
                $o0: &mut [T],
                $($o: &mut [T],)*
            ) {
                if $no <= super::SINK_OUTPUTS {
                    return items(k, $($a,)* $($b,)* $o0, $($o,)*);
                }
                match level {
                    #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
                    // SAFETY: the dispatch runs a job at `Avx2Fma` only where it is supported.
                    Level::Avx2Fma => unsafe { sink_avx2(k, $($a,)* $($b,)* $o0, $($o,)*) },
                    #[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
                    // SAFETY: the dispatch runs a job at `Avx512` only where it is supported.
                    Level::Avx512 => unsafe { sink_avx512(k, $($a,)* $($b,)* $o0, $($o,)*) },
                    _ => sink_portable(k, $($a,)* $($b,)* $o0, $($o,)*),
                }
            }

            #[inline(never)]
            #[allow(clippy::too_many_arguments)]
            fn sink_portable<T: Copy, K: super::Kern<T, $na, $nb, $no>>(
                k: &K,
                $($a: &[T],)*
                $($b: &[T],)*
                $o0: &mut [T],
                $($o: &mut [T],)*
            ) {
                items(k, $($a,)* $($b,)* $o0, $($o,)*)
            }

            avx2_clone! {
                #[inline(never)]
                #[allow(clippy::too_many_arguments)]
                unsafe fn sink_avx2<T: Copy, K: super::Kern<T, $na, $nb, $no>>(
                    k: &K,
                    $($a: &[T],)*
                    $($b: &[T],)*
                    $o0: &mut [T],
                    $($o: &mut [T],)*
                ) {
                    items(k, $($a,)* $($b,)* $o0, $($o,)*)
                }
            }

            avx512_clone! {
                #[inline(never)]
                #[allow(clippy::too_many_arguments)]
                unsafe fn sink_avx512<T: Copy, K: super::Kern<T, $na, $nb, $no>>(
                    k: &K,
                    $($a: &[T],)*
                    $($b: &[T],)*
                    $o0: &mut [T],
                    $($o: &mut [T],)*
                ) {
                    items(k, $($a,)* $($b,)* $o0, $($o,)*)
                }
            }

            /// The loop over equal-length slices: each item's outputs returned by
            /// the kernel, then stored, or for a kernel of more than
            /// [`super::SINK_OUTPUTS`] outputs each stored as soon as the kernel
            /// computes it ([`super::Kern::eval_into`]). Those stores go through the
            /// kernel's sink closure, so the compiler knows the slices apart only from
            /// the `noalias` parameters of a function that is not inlined (the
            /// per-level functions above; `#[inline]` was not enough for the portable
            /// one): inlined, the loop would need a run-time overlap check for every
            /// pair of slices, and is not vectorized.
            #[inline(always)]
            #[allow(clippy::too_many_arguments)]
            fn items<T: Copy, K: super::Kern<T, $na, $nb, $no>>(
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
                    if $no <= super::SINK_OUTPUTS {
                        let y = k.eval([$($a[i]),*], [$($b[i]),*]);
                        $o0[i] = y[0];
                        let mut c = 1;
                        $(
                            $o[i] = y[c];
                            c += 1;
                        )*
                        let _ = c;
                        continue;
                    }
                    k.eval_into([$($a[i]),*], [$($b[i]),*], &mut |c, v| {
                        // `c` is a constant at each call: one of these stores is left.
                        if c == 0 {
                            $o0[i] = v;
                        }
                        let mut j = 1;
                        $(
                            if c == j {
                                $o[i] = v;
                            }
                            j += 1;
                        )*
                        let _ = j;
                    });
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
            fn run(self, level: Level) {
                let [$($a),*] = self.a;
                let [$($b),*] = self.b;
                let [$o0, $($o),*] = self.o;
                $f(level, &self.k, $($a,)* $($b,)* $o0, $($o,)*)
            }
        }
    };
}

/// One loop per distinct arity of the kernel table (generated from it).
macro_rules! soa_arities {
    ([] $({ name = $f:ident, lens = [$na:literal $nb:literal $no:literal], a = [$($a:ident)*], b = [$($b:ident)*], o = [$o0:ident $($o:ident)*], })*) => {
        $(soa_arity!($f, $na, $nb, $no; [$($a)*]; [$($b)*]; [$o0 $($o)*]);)*
    };
}
s2l2_macros::for_each_arity!(soa_arities);
// The x̂-only frame fields (`Batch::frame_field_x_soa`): an arity no table entry has.
soa_arity!(soa_x_only, 3, 0, 3; [a0 a1 a2]; []; [o0 o1 o2]);

/// Array-of-structs call with one input slice.
pub(super) struct Aos1<'a, K, A, O, T, const NA: usize, const NO: usize> {
    pub(super) k: K,
    pub(super) a: &'a [A],
    pub(super) o: &'a mut [O],
    pub(super) _t: PhantomData<fn() -> T>,
}

impl<K, A, O, T, const NA: usize, const NO: usize> ParJob for Aos1<'_, K, A, O, T, NA, NO>
where
    K: Kern<T, NA, 0, NO>,
    A: AsArray<T, NA>,
    O: FromArray<T, NO>,
    T: Lanes,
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
    T: Lanes,
    [T; 0]: AsArray<T, 0>,
{
    #[inline(always)]
    fn run(self, level: Level) {
        aos1_loop(&self.k, self.a, self.o, level);
    }
}

#[inline(always)]
fn aos1_loop<K, A, O, T, const NA: usize, const NO: usize>(k: &K, a: &[A], o: &mut [O], level: Level)
where
    K: Kern<T, NA, 0, NO>,
    A: AsArray<T, NA>,
    O: FromArray<T, NO>,
    T: Lanes,
    [T; 0]: AsArray<T, 0>,
{
    aos_blocks::<K, A, [T; 0], O, T, NA, 0, NO>(k, a, None, o, level);
}

/// The array-of-structs loop, in blocks of [`BLOCK`] items. At AVX2 and above, where
/// every argument's memory is its scalars ([`AsArray::FLAT`]), a block is
/// transposed into component arrays ([`Lanes::gather`]), run through the same
/// branch-free loop as the struct-of-arrays layout, and transposed back
/// ([`Lanes::scatter`]). Otherwise (and for the last items) [`aos_direct`] for up to
/// [`SINK_OUTPUTS`] outputs per item, [`aos_transposed`] for more (D²); `NO` is a constant, so the
/// choice is made at compile time. After each block, the rare pass while its inputs
/// are in L1; the tail item by item.
///
/// Instructions per item (cachegrind, AVX2 level, N = 4096, f32), before the block
/// transposes: encode-quaternion 81.8 with generic block transposes → 44.1 direct,
/// sh2-matrix 76.9 → 33.6; D²-quaternion 266 with generic block transposes, 382
/// direct, 253 with [`aos_transposed`]'s direct reads.
#[inline(always)]
fn aos_blocks<K, A, B, O, T, const NA: usize, const NB: usize, const NO: usize>(
    k: &K,
    a: &[A],
    b: Option<&[B]>,
    o: &mut [O],
    level: Level,
) where
    K: Kern<T, NA, NB, NO>,
    A: AsArray<T, NA>,
    B: AsArray<T, NB>,
    O: FromArray<T, NO>,
    T: Lanes,
{
    let n = o.len();
    let a = &a[..n];
    let b = b.map(|b| &b[..n]);
    let mut start = transposed_blocks(k, a, b, o, level);
    while start + BLOCK <= n {
        let ab = &a[start..start + BLOCK];
        let bb = b.map(|b| &b[start..start + BLOCK]);
        let ob = &mut o[start..start + BLOCK];
        if NO <= SINK_OUTPUTS {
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

/// The leading blocks of [`aos_blocks`] that the block transposes can run (see there);
/// returns the number of items done (0 where they cannot run).
#[inline(always)]
fn transposed_blocks<K, A, B, O, T, const NA: usize, const NB: usize, const NO: usize>(
    k: &K,
    a: &[A],
    b: Option<&[B]>,
    o: &mut [O],
    level: Level,
) -> usize
where
    K: Kern<T, NA, NB, NO>,
    A: AsArray<T, NA>,
    B: AsArray<T, NB>,
    O: FromArray<T, NO>,
    T: Lanes,
{
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    {
        use super::transpose::Cols;
        use core::mem::size_of;
        // Items of exactly `N` scalars `T` (in the order `AsArray::SLOT` gives).
        let flat = |is_flat: bool, size: usize, n: usize| is_flat && size == n * size_of::<T>();
        let n = o.len();
        let mut start = 0;
        if !(T::fast(level, NO)
            && flat(A::FLAT, size_of::<A>(), NA)
            && flat(O::FLAT, size_of::<O>(), NO)
            && (NB == 0 || flat(B::FLAT, size_of::<B>(), NB)))
        {
            return 0;
        }
        let reach = T::reach(NA).max(T::reach(NB)).max(T::reach(NO));
        let mut ca = Cols([[T::ZERO; BLOCK]; NA]);
        let mut cb = Cols([[T::ZERO; BLOCK]; NB]);
        let mut co = Cols([[T::ZERO; BLOCK]; NO]);
        let (ca, cb, co) = (&mut ca.0, &mut cb.0, &mut co.0);
        while start + BLOCK + reach <= n {
            let ab = &a[start..start + BLOCK];
            let bb = b.map(|b| &b[start..start + BLOCK]);
            // SAFETY: the level has AVX (`T::fast`), and AVX-512F where it is
            // `Avx512`; every argument is `n` items of exactly `N` scalars (`flat`), and
            // the block with its `reach` items after it lies within them.
            unsafe {
                gather::<T, NA>(level, a[start..].as_ptr().cast::<T>(), ca);
                if let Some(b) = b {
                    gather::<T, NB>(level, b[start..].as_ptr().cast::<T>(), cb);
                }
            }
            for i in 0..BLOCK {
                let x = core::array::from_fn(|c| ca[A::SLOT[c]][i]);
                let y = if NB == 0 {
                    core::array::from_fn(|_| x[0])
                } else {
                    core::array::from_fn(|c| cb[B::SLOT[c]][i])
                };
                if NO > SINK_OUTPUTS {
                    k.eval_into(x, y, &mut |c, v| co[c][i] = v);
                } else {
                    let r = k.eval(x, y);
                    for c in 0..NO {
                        co[c][i] = r[c];
                    }
                }
            }
            // SAFETY: as above; the `reach` items after the block are written again
            // by the next block or the tail.
            unsafe { scatter::<T, NO>(level, co, o[start..].as_mut_ptr().cast::<T>()) };
            rare_pass(k, ab, bb, &mut o[start..start + BLOCK]);
            start += BLOCK;
        }
        start
    }
    #[cfg(not(all(feature = "std", target_arch = "x86_64")))]
    {
        let _ = (k, a, b, o, level);
        0
    }
}

/// [`Lanes::gather`], or at AVX-512 for items of at most [`MAX_512`] scalars
/// [`Lanes::gather512`].
///
/// # Safety
/// As [`Lanes::gather`]; the CPU has AVX-512F where `level` is `Avx512`.
#[cfg(all(feature = "std", target_arch = "x86_64"))]
#[inline(always)]
unsafe fn gather<T: Lanes, const S: usize>(level: Level, src: *const T, dst: &mut [[T; BLOCK]; S]) {
    #[cfg(s2l2_avx512)]
    if level == Level::Avx512 && S <= MAX_512 {
        // SAFETY: the caller's contract (`BLOCK · S` scalars are within it).
        return unsafe { T::gather512(src, dst) };
    }
    let _ = level;
    // SAFETY: the caller's contract.
    unsafe { T::gather(src, dst) }
}

/// [`Lanes::scatter`], or at AVX-512 for items of at most [`MAX_512`] scalars
/// [`Lanes::scatter512`].
///
/// # Safety
/// As [`Lanes::scatter`]; the CPU has AVX-512F where `level` is `Avx512`.
#[cfg(all(feature = "std", target_arch = "x86_64"))]
#[inline(always)]
unsafe fn scatter<T: Lanes, const S: usize>(level: Level, src: &[[T; BLOCK]; S], dst: *mut T) {
    #[cfg(s2l2_avx512)]
    if level == Level::Avx512 && S <= MAX_512 {
        // SAFETY: the caller's contract (`BLOCK · S` scalars are within it).
        return unsafe { T::scatter512(src, dst) };
    }
    let _ = level;
    // SAFETY: the caller's contract.
    unsafe { T::scatter(src, dst) }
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
        k.eval_into(x, second(b, i, x), &mut |c, v| lo[c][i] = v);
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
pub(super) struct Aos2<'a, K, A, B, O, T, const NA: usize, const NB: usize, const NO: usize> {
    pub(super) k: K,
    pub(super) a: &'a [A],
    pub(super) b: &'a [B],
    pub(super) o: &'a mut [O],
    pub(super) _t: PhantomData<fn() -> T>,
}

impl<K, A, B, O, T, const NA: usize, const NB: usize, const NO: usize> ParJob
    for Aos2<'_, K, A, B, O, T, NA, NB, NO>
where
    K: Kern<T, NA, NB, NO>,
    A: AsArray<T, NA>,
    B: AsArray<T, NB>,
    O: FromArray<T, NO>,
    T: Lanes,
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
    T: Lanes,
{
    #[inline(always)]
    fn run(self, level: Level) {
        aos2_loop(&self.k, self.a, self.b, self.o, level);
    }
}

#[inline(always)]
fn aos2_loop<K, A, B, O, T, const NA: usize, const NB: usize, const NO: usize>(
    k: &K,
    a: &[A],
    b: &[B],
    o: &mut [O],
    level: Level,
) where
    K: Kern<T, NA, NB, NO>,
    A: AsArray<T, NA>,
    B: AsArray<T, NB>,
    O: FromArray<T, NO>,
    T: Lanes,
{
    aos_blocks::<K, A, B, O, T, NA, NB, NO>(k, a, Some(b), o, level);
}
