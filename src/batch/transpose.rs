//! Block transposes between array-of-structs items and struct-of-arrays component
//! arrays, with AVX shuffles ([`Lanes`]): the array-of-structs loops move a block of
//! [`BLOCK`] items into component arrays, run the struct-of-arrays loop on them, and
//! move the results back. The transposes only move bits; the arithmetic is the SoA
//! loop's, so every item is still bit for bit the scalar kernel.
//!
//! An item of `S` scalars is read (or written) in groups of `W` consecutive
//! components, `W` the vector width (8 `f32`, 4 `f64`) or half of it: one unaligned
//! vector per item and group, then a `W × W` (or `W/2 × W`) transpose in registers.
//! Groups cover `0..S` from the left; the last one ends at `S` and may overlap the
//! one before it (its overlapping components are written twice, with the same bits).
//! An item shorter than its group (`S < W`: `f32` angles and directions, `f64`
//! directions) is read past its end into the next item, and written past it with
//! bits that the next item's write replaces: a block then touches
//! [`Lanes::reach`] items after its end, which the caller must own.
//!
//! Only x86-64 with `std` (where the AVX levels run) uses this module.
#![cfg_attr(not(all(feature = "std", target_arch = "x86_64")), allow(dead_code))]

/// Items per block of the array-of-structs loops (a multiple of every vector width).
pub(super) const BLOCK: usize = 32;

/// The component arrays of a block, aligned to a cache line so that no vector
/// access to them splits one.
#[cfg(all(feature = "std", target_arch = "x86_64"))]
#[repr(C, align(64))]
pub(super) struct Cols<T, const S: usize>(pub(super) [[T; BLOCK]; S]);

/// A scalar type with block transposes.
pub(super) trait Lanes: Copy {
    /// A value to fill the component arrays with before the first block.
    const ZERO: Self;

    /// The fewest outputs per item for which the array-of-structs loops use the
    /// transposes at AVX2+FMA. For `f32` (8 items a vector) every kernel ran faster with
    /// them (0.27–0.83 of the time of LLVM's own interleaved loads and stores, AVX2,
    /// N = 4096, `s2l2 bench`); for `f64` (4 items a vector) only D² (50 outputs:
    /// 0.41–0.60) did, while the others ran at 0.86–1.27.
    const MIN_OUTPUTS: usize;

    /// Whether the transposes run at `level` for `outputs` scalars per item: at AVX2+FMA
    /// from [`Lanes::MIN_OUTPUTS`] on, at AVX-512 always. At AVX-512 LLVM vectorizes the
    /// item-by-item loop with `vgather`/`vscatter` instructions (one per output
    /// component), which made `f64` there 1.8× slower than at AVX2+FMA (median over
    /// the 37 kernels at N = 4096, `s2l2 bench`, AMD EPYC); with the transposes it is
    /// 0.77× (faster in 36 of 37). The caller is compiled for x86-64 with `std` only.
    fn fast(level: super::Level, outputs: usize) -> bool {
        use super::Level;
        level == Level::Avx512 || (level != Level::Portable && outputs >= Self::MIN_OUTPUTS)
    }

    /// Scalars per AVX vector: the group width of [`groups`].
    const WIDTH: usize;

    /// How many items after a block's last one a transpose of items of `s` scalars
    /// reads or writes (0 unless `s` is shorter than its group).
    fn reach(s: usize) -> usize {
        groups(s, Self::WIDTH)
            .map(|(width, offset)| (offset + width).saturating_sub(s).div_ceil(s.max(1)))
            .max()
            .unwrap_or(0)
    }

    /// Copies [`BLOCK`] items of `S` scalars at `src` into `dst[c][i]`.
    ///
    /// # Safety
    /// The CPU has AVX; `src` is valid for reads of `(BLOCK + reach(S)) * S` scalars.
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    unsafe fn gather<const S: usize>(src: *const Self, dst: &mut [[Self; BLOCK]; S]);

    /// Copies `src[c][i]` into [`BLOCK`] items of `S` scalars at `dst`.
    ///
    /// # Safety
    /// The CPU has AVX; `dst` is valid for writes of `(BLOCK + reach(S)) * S` scalars,
    /// and the `reach(S)` items after the block are written again afterwards.
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    unsafe fn scatter<const S: usize>(src: &[[Self; BLOCK]; S], dst: *mut Self);

    /// [`Lanes::gather`] with AVX-512 permutes, for items of at most [`MAX_512`] scalars:
    /// `S` vector loads per vector of items, then per component two-source permutes and
    /// a blend (3 operations where AVX's transposes take about 12 for `f32`, `S` = 3).
    ///
    /// # Safety
    /// The CPU has AVX-512F; `S ≤ MAX_512`; `src` is valid for reads of `BLOCK * S`.
    #[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
    unsafe fn gather512<const S: usize>(src: *const Self, dst: &mut [[Self; BLOCK]; S]);

    /// [`Lanes::scatter`] with AVX-512 permutes (as [`Lanes::gather512`]).
    ///
    /// # Safety
    /// The CPU has AVX-512F; `S ≤ MAX_512`; `dst` is valid for writes of `BLOCK * S`.
    #[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
    unsafe fn scatter512<const S: usize>(src: &[[Self; BLOCK]; S], dst: *mut Self);
}

/// The most scalars per item of [`Lanes::gather512`] (two pairs of source vectors). Longer
/// items take the AVX transposes at AVX-512 too.
#[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
pub(super) const MAX_512: usize = 4;

/// Copies `S` `f32` at each of the [`BLOCK`] items `item(0..BLOCK)` (anywhere in memory:
/// the taps of the environment-map resampler) into `dst[c][i]`, with the AVX transposes
/// of [`Lanes::gather`].
///
/// # Safety
/// The CPU has AVX; `item(i)` is valid for reads of `S` scalars for `i < BLOCK`.
/// `S` is 4 or at least 8, so that no group reads past an item.
#[cfg(all(feature = "std", target_arch = "x86_64"))]
#[inline]
#[target_feature(enable = "avx")]
pub(crate) unsafe fn gather_items<const S: usize>(
    item: impl Fn(usize) -> *const f32,
    dst: &mut [[f32; BLOCK]; S],
) {
    assert!(S == 4 || S >= 8, "no group past an item");
    // SAFETY: the caller's contract; with `reach(S) = 0` every group ends within `S`.
    unsafe { avx::gather_rows_f32(item, dst) }
}

/// Copies `src[c][i]` into [`BLOCK`] items of `S` `f32` at `dst`, contiguous (rows of the
/// environment-map resampler's `c_m` table), with the AVX transposes of [`Lanes::scatter`].
///
/// # Safety
/// The CPU has AVX; `dst` is valid for writes of `BLOCK * S` scalars.
/// `S` is 4 or at least 8, so that no group writes past the block.
#[cfg(all(feature = "std", target_arch = "x86_64"))]
#[inline]
#[target_feature(enable = "avx")]
pub(crate) unsafe fn scatter_items<const S: usize>(src: &[[f32; BLOCK]; S], dst: *mut f32) {
    assert!(S == 4 || S >= 8, "no group past the block");
    // SAFETY: the caller's contract; with `reach(S) = 0` every group ends within its item.
    unsafe { avx::scatter_f32(src, dst) }
}

/// The groups of an item of `s` scalars for vector width `w`, as `(width, offset)`:
/// full groups from the left, then one group ending at `s` (or starting at 0 if the
/// item is shorter than it), of half width if the rest fits in half a vector.
fn groups(s: usize, w: usize) -> impl Iterator<Item = (usize, usize)> {
    let mut g = 0;
    core::iter::from_fn(move || {
        if g >= s {
            return None;
        }
        let rest = s - g;
        let width = if rest >= w || rest > w / 2 { w } else { w / 2 };
        let offset = if rest >= w { g } else { s.saturating_sub(width) };
        g = if rest >= w { g + w } else { s };
        Some((width, offset))
    })
}

impl Lanes for f32 {
    const ZERO: Self = 0.0;
    const MIN_OUTPUTS: usize = 0;
    const WIDTH: usize = 8;


    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    #[inline]
    #[target_feature(enable = "avx")]
    unsafe fn gather<const S: usize>(src: *const f32, dst: &mut [[f32; BLOCK]; S]) {
        // SAFETY: the caller's contract (AVX; `src` readable as documented).
        unsafe { avx::gather_f32(src, dst) }
    }

    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    #[inline]
    #[target_feature(enable = "avx")]
    unsafe fn scatter<const S: usize>(src: &[[f32; BLOCK]; S], dst: *mut f32) {
        // SAFETY: the caller's contract (AVX; `dst` writable as documented).
        unsafe { avx::scatter_f32(src, dst) }
    }

    #[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
    #[inline]
    #[target_feature(enable = "avx512f")]
    unsafe fn gather512<const S: usize>(src: *const f32, dst: &mut [[f32; BLOCK]; S]) {
        // SAFETY: the caller's contract.
        unsafe { avx512::gather_f32(src, dst) }
    }

    #[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
    #[inline]
    #[target_feature(enable = "avx512f")]
    unsafe fn scatter512<const S: usize>(src: &[[f32; BLOCK]; S], dst: *mut f32) {
        // SAFETY: the caller's contract.
        unsafe { avx512::scatter_f32(src, dst) }
    }
}

impl Lanes for f64 {
    const ZERO: Self = 0.0;
    const MIN_OUTPUTS: usize = 17;
    const WIDTH: usize = 4;


    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    #[inline]
    #[target_feature(enable = "avx")]
    unsafe fn gather<const S: usize>(src: *const f64, dst: &mut [[f64; BLOCK]; S]) {
        // SAFETY: the caller's contract (AVX; `src` readable as documented).
        unsafe { avx::gather_f64(src, dst) }
    }

    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    #[inline]
    #[target_feature(enable = "avx")]
    unsafe fn scatter<const S: usize>(src: &[[f64; BLOCK]; S], dst: *mut f64) {
        // SAFETY: the caller's contract (AVX; `dst` writable as documented).
        unsafe { avx::scatter_f64(src, dst) }
    }

    #[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
    #[inline]
    #[target_feature(enable = "avx512f")]
    unsafe fn gather512<const S: usize>(src: *const f64, dst: &mut [[f64; BLOCK]; S]) {
        // SAFETY: the caller's contract.
        unsafe { avx512::gather_f64(src, dst) }
    }

    #[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
    #[inline]
    #[target_feature(enable = "avx512f")]
    unsafe fn scatter512<const S: usize>(src: &[[f64; BLOCK]; S], dst: *mut f64) {
        // SAFETY: the caller's contract.
        unsafe { avx512::scatter_f64(src, dst) }
    }
}

/// The AVX-512 permutes of [`Lanes::gather512`] and [`Lanes::scatter512`]. A vector of
/// `L` items of `S ≤ 4` scalars is `S` consecutive vectors `v[0..S]`; component `c` of
/// item `i` is scalar `f = i·S + c`, lane `f % L` of `v[f / L]`. Each output vector takes
/// its lanes from the pair `(v[0], v[1])` by one two-source permute and, for `S > 2`,
/// from `(v[2], v[3])` (or `v[2]` twice) by another, merged by a blend.
///
/// Its intrinsics are stable since Rust 1.89, above the MSRV: the module exists only where
/// `build.rs` found such a compiler (`s2l2_avx512`).
#[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
#[allow(clippy::incompatible_msrv)]
mod avx512 {
    use super::BLOCK;
    use core::arch::x86_64::*;

    /// Lane `l` of the permute from pair `p` that gives gathered lane `l`, where lane `l`
    /// wants scalar `f(l)`: its lane and (bit log₂ L) which vector of the pair; and the
    /// mask of the lanes whose scalar is in the second pair.
    #[inline(always)]
    fn plan<const L: usize>(f: impl Fn(usize) -> usize, p: usize) -> ([i64; L], u16) {
        let mut mask = 0u16;
        let idx = core::array::from_fn(|l| {
            let (v, lane) = (f(l) / L, f(l) % L);
            if v >= 2 {
                mask |= 1 << l;
            }
            if v / 2 == p {
                (lane + (v % 2) * L) as i64
            } else {
                0
            }
        });
        (idx, mask)
    }

    macro_rules! permutes {
        ($pick:ident, $gather:ident, $scatter:ident, $t:ty, $l:literal, $v:ty, $load:ident, $store:ident,
         $perm:ident, $blend:ident, $mask:ty, $idx:expr) => {
            /// Lanes `f(0..L)` of the `S` vectors `v` (`S ≤ 4`).
            #[inline]
            #[target_feature(enable = "avx512f")]
            fn $pick<const S: usize>(v: &[$v; S], f: impl Fn(usize) -> usize) -> $v {
                let (i0, mask) = plan::<$l>(&f, 0);
                let lo = $perm(v[0], $idx(i0), v[1.min(S - 1)]);
                if S <= 2 {
                    return lo;
                }
                let (i1, _) = plan::<$l>(&f, 1);
                let hi = $perm(v[2.min(S - 1)], $idx(i1), v[3.min(S - 1)]);
                $blend(mask as $mask, lo, hi)
            }

            /// # Safety
            /// As [`super::Lanes::gather512`].
            #[inline]
            #[target_feature(enable = "avx512f")]
            pub(super) unsafe fn $gather<const S: usize>(src: *const $t, dst: &mut [[$t; BLOCK]; S]) {
                for j in (0..BLOCK).step_by($l) {
                    // SAFETY: items j..j + L are `S · L` scalars from `src + j·S`, within
                    // the block (the caller's bound).
                    let v: [$v; S] =
                        core::array::from_fn(|k| unsafe { $load(src.add(j * S + k * $l)) });
                    for (c, d) in dst.iter_mut().enumerate() {
                        let r = $pick(&v, |i| i * S + c);
                        // SAFETY: `d[j..j + L]` is in bounds.
                        unsafe { $store(d.as_mut_ptr().add(j), r) };
                    }
                }
            }

            /// # Safety
            /// As [`super::Lanes::scatter512`].
            #[inline]
            #[target_feature(enable = "avx512f")]
            pub(super) unsafe fn $scatter<const S: usize>(src: &[[$t; BLOCK]; S], dst: *mut $t) {
                for j in (0..BLOCK).step_by($l) {
                    // SAFETY: `src[c][j..j + L]` is in bounds.
                    let c: [$v; S] =
                        core::array::from_fn(|k| unsafe { $load(src[k].as_ptr().add(j)) });
                    for k in 0..S {
                        // Scalar `f = k·L + l` of the items is component f % S of item f / S.
                        let r = $pick(&c, |l| {
                            let f = k * $l + l;
                            (f % S) * $l + f / S
                        });
                        // SAFETY: as in the gather, for writes.
                        unsafe { $store(dst.add(j * S + k * $l), r) };
                    }
                }
            }
        };
    }

    #[inline(always)]
    fn idx32(i: [i64; 16]) -> __m512i {
        let i: [i32; 16] = i.map(|x| x as i32);
        // SAFETY: 64 bytes, read unaligned.
        unsafe { _mm512_loadu_si512(i.as_ptr().cast()) }
    }

    #[inline(always)]
    fn idx64(i: [i64; 8]) -> __m512i {
        // SAFETY: 64 bytes, read unaligned.
        unsafe { _mm512_loadu_si512(i.as_ptr().cast()) }
    }

    permutes!(pick_f32, gather_f32, scatter_f32, f32, 16, __m512, _mm512_loadu_ps, _mm512_storeu_ps,
        _mm512_permutex2var_ps, _mm512_mask_blend_ps, __mmask16, idx32);
    permutes!(pick_f64, gather_f64, scatter_f64, f64, 8, __m512d, _mm512_loadu_pd, _mm512_storeu_pd,
        _mm512_permutex2var_pd, _mm512_mask_blend_pd, __mmask8, idx64);
}

/// The AVX shuffles. Every transpose here is its own inverse, so one function serves
/// gather and scatter.
#[cfg(all(feature = "std", target_arch = "x86_64"))]
mod avx {
    use super::{groups, Lanes, BLOCK};
    use core::arch::x86_64::*;

    /// 8 × 8: `r[i][c]` → `t[c][i]` (unpack, in-lane shuffle, lane permute: 24 shuffles).
    #[inline]
    #[target_feature(enable = "avx")]
    fn tr8(r: [__m256; 8]) -> [__m256; 8] {
        let t: [__m256; 8] = core::array::from_fn(|k| {
            let (a, b) = (r[k / 2 * 2], r[k / 2 * 2 + 1]);
            if k % 2 == 0 {
                _mm256_unpacklo_ps(a, b)
            } else {
                _mm256_unpackhi_ps(a, b)
            }
        });
        // s[4h + c]: components c (low lane) and c + 4 (high lane) of rows 4h..4h+4.
        let s: [__m256; 8] = core::array::from_fn(|k| {
            let (h, c) = (k / 4, k % 4);
            let (a, b) = (t[4 * h + c / 2], t[4 * h + 2 + c / 2]);
            if c % 2 == 0 {
                _mm256_shuffle_ps::<0x44>(a, b)
            } else {
                _mm256_shuffle_ps::<0xEE>(a, b)
            }
        });
        core::array::from_fn(|c| {
            let (a, b) = (s[c % 4], s[4 + c % 4]);
            if c < 4 {
                _mm256_permute2f128_ps::<0x20>(a, b)
            } else {
                _mm256_permute2f128_ps::<0x31>(a, b)
            }
        })
    }

    /// 4 × 4 in each 128-bit lane: `r[i]` holds rows i (low) and i + 4 (high) of 4
    /// components; `t[c]` holds component c of rows 0..8 (8 shuffles).
    #[inline]
    #[target_feature(enable = "avx")]
    fn tr4x2(r: [__m256; 4]) -> [__m256; 4] {
        let t0 = _mm256_unpacklo_ps(r[0], r[1]);
        let t1 = _mm256_unpackhi_ps(r[0], r[1]);
        let t2 = _mm256_unpacklo_ps(r[2], r[3]);
        let t3 = _mm256_unpackhi_ps(r[2], r[3]);
        [
            _mm256_shuffle_ps::<0x44>(t0, t2),
            _mm256_shuffle_ps::<0xEE>(t0, t2),
            _mm256_shuffle_ps::<0x44>(t1, t3),
            _mm256_shuffle_ps::<0xEE>(t1, t3),
        ]
    }

    /// 4 × 4 `f64`: `r[i][c]` → `t[c][i]` (8 shuffles).
    #[inline]
    #[target_feature(enable = "avx")]
    fn tr4d(r: [__m256d; 4]) -> [__m256d; 4] {
        let t0 = _mm256_unpacklo_pd(r[0], r[1]);
        let t1 = _mm256_unpackhi_pd(r[0], r[1]);
        let t2 = _mm256_unpacklo_pd(r[2], r[3]);
        let t3 = _mm256_unpackhi_pd(r[2], r[3]);
        [
            _mm256_permute2f128_pd::<0x20>(t0, t2),
            _mm256_permute2f128_pd::<0x20>(t1, t3),
            _mm256_permute2f128_pd::<0x31>(t0, t2),
            _mm256_permute2f128_pd::<0x31>(t1, t3),
        ]
    }

    /// 2 × 2 in each lane, `f64`: `r[0]` holds rows 0 | 2, `r[1]` rows 1 | 3, of 2
    /// components; `t[c]` holds component c of rows 0..4 (2 shuffles).
    #[inline]
    #[target_feature(enable = "avx")]
    fn tr2x2d(r: [__m256d; 2]) -> [__m256d; 2] {
        [
            _mm256_unpacklo_pd(r[0], r[1]),
            _mm256_unpackhi_pd(r[0], r[1]),
        ]
    }

    /// # Safety
    /// As [`super::Lanes::gather`].
    #[inline]
    #[target_feature(enable = "avx")]
    pub(super) unsafe fn gather_f32<const S: usize>(src: *const f32, dst: &mut [[f32; BLOCK]; S]) {
        // SAFETY: item i starts at `src + i·S`; its groups end at most `reach(S)` items
        // past the block (the caller's bound).
        unsafe { gather_rows_f32(|i| src.add(i * S), dst) }
    }

    /// # Safety
    /// The CPU has AVX; for `i < BLOCK`, `item(i)` is valid for reads of the scalars
    /// that item's groups cover (`S` where `reach(S) = 0`).
    #[inline]
    #[target_feature(enable = "avx")]
    pub(super) unsafe fn gather_rows_f32<const S: usize>(
        item: impl Fn(usize) -> *const f32,
        dst: &mut [[f32; BLOCK]; S],
    ) {
        for j in (0..BLOCK).step_by(8) {
            let items: [*const f32; 8] = core::array::from_fn(|i| item(j + i));
            for (w, off) in groups(S, f32::WIDTH) {
                // SAFETY: row i's group is components `off..off + w` of item j + i
                // (the caller's bound).
                let row = |i: usize| unsafe { items[i].add(off) };
                let t: [__m256; 8] = if w == 8 {
                    // SAFETY: as `row`.
                    tr8(core::array::from_fn(|i| unsafe { _mm256_loadu_ps(row(i)) }))
                } else {
                    let r = core::array::from_fn(|i| {
                        // SAFETY: as `row`.
                        unsafe { _mm256_loadu2_m128(row(i + 4), row(i)) }
                    });
                    let t = tr4x2(r);
                    core::array::from_fn(|c| t[c % 4])
                };
                for (c, v) in t.iter().enumerate().take(w) {
                    if off + c < S {
                        // SAFETY: `dst[off + c][j..j + 8]` is in bounds.
                        unsafe { _mm256_storeu_ps(dst[off + c].as_mut_ptr().add(j), *v) };
                    }
                }
            }
        }
    }

    /// # Safety
    /// As [`super::Lanes::scatter`].
    #[inline]
    #[target_feature(enable = "avx")]
    pub(super) unsafe fn scatter_f32<const S: usize>(src: &[[f32; BLOCK]; S], dst: *mut f32) {
        for j in (0..BLOCK).step_by(8) {
            for (w, off) in groups(S, f32::WIDTH) {
                // SAFETY: as in `gather_f32`, for writes.
                let row = |i: usize| unsafe { dst.add((j + i) * S + off) };
                // Components past S (an item shorter than its group) are zeros; their
                // lanes land in the next item, which is written after this one.
                let col = |c: usize| {
                    if off + c < S {
                        // SAFETY: `src[off + c][j..j + 8]` is in bounds.
                        unsafe { _mm256_loadu_ps(src[off + c].as_ptr().add(j)) }
                    } else {
                        _mm256_setzero_ps()
                    }
                };
                if w == 8 {
                    let r = tr8(core::array::from_fn(col));
                    for (i, v) in r.iter().enumerate() {
                        // SAFETY: as `row`; rows are written in item order.
                        unsafe { _mm256_storeu_ps(row(i), *v) };
                    }
                } else {
                    let r = tr4x2(core::array::from_fn(col));
                    for (i, v) in r.iter().enumerate() {
                        // SAFETY: as `row`.
                        unsafe { _mm_storeu_ps(row(i), _mm256_castps256_ps128(*v)) };
                    }
                    for (i, v) in r.iter().enumerate() {
                        // SAFETY: as `row`; the high halves are rows 4..8, after 0..4.
                        unsafe { _mm_storeu_ps(row(i + 4), _mm256_extractf128_ps::<1>(*v)) };
                    }
                }
            }
        }
    }

    /// # Safety
    /// As [`super::Lanes::gather`].
    #[inline]
    #[target_feature(enable = "avx")]
    pub(super) unsafe fn gather_f64<const S: usize>(src: *const f64, dst: &mut [[f64; BLOCK]; S]) {
        for j in (0..BLOCK).step_by(4) {
            for (w, off) in groups(S, f64::WIDTH) {
                // SAFETY: as in `gather_f32`.
                let row = |i: usize| unsafe { src.add((j + i) * S + off) };
                let t: [__m256d; 4] = if w == 4 {
                    // SAFETY: as `row`.
                    tr4d(core::array::from_fn(|i| unsafe { _mm256_loadu_pd(row(i)) }))
                } else {
                    let r = core::array::from_fn(|i| {
                        // SAFETY: as `row` (rows i and i + 2).
                        unsafe { _mm256_loadu2_m128d(row(i + 2), row(i)) }
                    });
                    let t = tr2x2d(r);
                    [t[0], t[1], t[0], t[1]]
                };
                for (c, v) in t.iter().enumerate().take(w) {
                    if off + c < S {
                        // SAFETY: `dst[off + c][j..j + 4]` is in bounds.
                        unsafe { _mm256_storeu_pd(dst[off + c].as_mut_ptr().add(j), *v) };
                    }
                }
            }
        }
    }

    /// # Safety
    /// As [`super::Lanes::scatter`].
    #[inline]
    #[target_feature(enable = "avx")]
    pub(super) unsafe fn scatter_f64<const S: usize>(src: &[[f64; BLOCK]; S], dst: *mut f64) {
        for j in (0..BLOCK).step_by(4) {
            for (w, off) in groups(S, f64::WIDTH) {
                // SAFETY: as in `gather_f32`, for writes.
                let row = |i: usize| unsafe { dst.add((j + i) * S + off) };
                let col = |c: usize| {
                    if off + c < S {
                        // SAFETY: `src[off + c][j..j + 4]` is in bounds.
                        unsafe { _mm256_loadu_pd(src[off + c].as_ptr().add(j)) }
                    } else {
                        _mm256_setzero_pd()
                    }
                };
                if w == 4 {
                    let r = tr4d(core::array::from_fn(col));
                    for (i, v) in r.iter().enumerate() {
                        // SAFETY: as `row`; rows are written in item order.
                        unsafe { _mm256_storeu_pd(row(i), *v) };
                    }
                } else {
                    // r[0] = rows 0 | 2, r[1] = rows 1 | 3.
                    let r = tr2x2d([col(0), col(1)]);
                    // SAFETY (all four): as `row`, in item order 0, 1, 2, 3.
                    unsafe {
                        _mm_storeu_pd(row(0), _mm256_castpd256_pd128(r[0]));
                        _mm_storeu_pd(row(1), _mm256_castpd256_pd128(r[1]));
                        _mm_storeu_pd(row(2), _mm256_extractf128_pd::<1>(r[0]));
                        _mm_storeu_pd(row(3), _mm256_extractf128_pd::<1>(r[1]));
                    }
                }
            }
        }
    }
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;

    #[test]
    fn groups_cover_every_component_from_the_left() {
        let g: Vec<_> = groups(12, 8).collect();
        assert_eq!(g, [(8, 0), (4, 8)]);
        assert_eq!(groups(9, 8).collect::<Vec<_>>(), [(8, 0), (4, 5)]);
        assert_eq!(groups(50, 8).last(), Some((4, 46)));
        assert_eq!(groups(3, 8).collect::<Vec<_>>(), [(4, 0)]);
        assert_eq!(groups(3, 4).collect::<Vec<_>>(), [(4, 0)]);
        assert_eq!(groups(9, 4).collect::<Vec<_>>(), [(4, 0), (4, 4), (2, 7)]);
        let reaches = [
            f32::reach(2),
            f32::reach(3),
            f32::reach(4),
            f64::reach(3),
            f64::reach(12),
        ];
        assert_eq!(reaches, [1, 1, 0, 1, 0]);
    }

    /// Gather then scatter one block of every item size of the kernel table (and a
    /// few more): the component arrays hold the items' scalars, the block comes back
    /// bit for bit, and nothing after the block's `reach` items is written.
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    macro_rules! round_trip {
        ($t:ident, $($s:literal)*) => {$({
            const S: usize = $s;
            let reach = <$t as Lanes>::reach(S);
            assert!(reach <= 8);
            let len = (BLOCK + 8) * S; // room for any reach up to 8 items
            let src: Vec<$t> = (0..len).map(|k| k as $t + 0.25).collect();
            let mut cols = Cols([[<$t as Lanes>::ZERO; BLOCK]; S]);
            let mut dst = vec![-1.0 as $t; len];
            // SAFETY: AVX is detected; both buffers hold the block and 8 items more.
            unsafe {
                <$t as Lanes>::gather(src.as_ptr(), &mut cols.0);
                <$t as Lanes>::scatter(&cols.0, dst.as_mut_ptr());
            }
            for i in 0..BLOCK {
                for c in 0..S {
                    assert_eq!(cols.0[c][i], src[i * S + c], "{} S = {S}: item {i} component {c}", stringify!($t));
                }
            }
            assert_eq!(dst[..BLOCK * S], src[..BLOCK * S], "{} S = {S}", stringify!($t));
            let untouched = (BLOCK + reach) * S;
            assert!(dst[untouched..].iter().all(|&x| x == -1.0), "{} S = {S} wrote past its reach {reach}", stringify!($t));
        })*};
    }

    #[test]
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    fn gather_and_scatter_move_a_block_and_stay_within_reach() {
        if !std::is_x86_feature_detected!("avx") {
            return;
        }
        round_trip!(f32, 1 2 3 4 5 7 8 9 10 12 16 17 50);
        round_trip!(f64, 1 2 3 4 5 7 8 9 10 12 16 17 50);
    }

    /// The AVX-512 permutes: one block of every item size up to [`MAX_512`] gathered into
    /// the component arrays and scattered back bit for bit, nothing after the block written.
    #[test]
    #[cfg(all(feature = "std", s2l2_avx512, target_arch = "x86_64"))]
    fn avx512_gather_and_scatter_move_a_block() {
        if !super::super::Level::Avx512.is_supported() {
            return;
        }
        macro_rules! check {
            ($t:ident, $($s:literal)*) => {$({
                const S: usize = $s;
                let len = (BLOCK + 1) * S;
                let src: Vec<$t> = (0..len).map(|k| k as $t + 0.25).collect();
                let mut cols = [[0.0 as $t; BLOCK]; S];
                let mut dst = vec![-1.0 as $t; len];
                // SAFETY: AVX-512F is detected; S ≤ MAX_512; both buffers hold the block.
                unsafe {
                    <$t as Lanes>::gather512(src.as_ptr(), &mut cols);
                    <$t as Lanes>::scatter512(&cols, dst.as_mut_ptr());
                }
                for i in 0..BLOCK {
                    for c in 0..S {
                        assert_eq!(cols[c][i], src[i * S + c], "{} S = {S}: item {i} component {c}", stringify!($t));
                    }
                }
                assert_eq!(dst[..BLOCK * S], src[..BLOCK * S], "{} S = {S}", stringify!($t));
                assert!(dst[BLOCK * S..].iter().all(|&x| x == -1.0), "{} S = {S}", stringify!($t));
            })*};
        }
        assert_eq!(MAX_512, 4);
        check!(f32, 1 2 3 4);
        check!(f64, 1 2 3 4);
    }

    /// `gather_items` reads items from anywhere (here each its own allocation, taken in
    /// reverse order) into the component arrays, and reads within each item (every
    /// allowed `S` has reach 0).
    #[test]
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    fn gather_items_reads_scattered_items() {
        if !std::is_x86_feature_detected!("avx") {
            return;
        }
        macro_rules! check {
            ($($s:literal)*) => {$({
                const S: usize = $s;
                assert_eq!(f32::reach(S), 0);
                let items: Vec<Box<[f32; S]>> = (0..BLOCK)
                    .map(|i| Box::new(core::array::from_fn(|c| (i * 100 + c) as f32)))
                    .collect();
                let mut cols = [[0.0f32; BLOCK]; S];
                // SAFETY: AVX is detected; each item holds S floats.
                unsafe { gather_items(|i| items[BLOCK - 1 - i].as_ptr(), &mut cols) };
                for i in 0..BLOCK {
                    for c in 0..S {
                        assert_eq!(cols[c][i], items[BLOCK - 1 - i][c], "S = {S}: item {i}, {c}");
                    }
                }
            })*};
        }
        check!(4 8 9 10 12 13 16 17 50);
    }
}
