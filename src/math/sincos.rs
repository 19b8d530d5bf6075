//! `sin_cos` as a branch-free polynomial for |x| ≤ [`SIN_COS_POLY_LIMIT`].
//!
//! Reduction by π/2 with k = round(x · 2/π) (|k| ≤ 2²⁰·2/π < 2²⁰), then the
//! FreeBSD msun kernels on [−π/4, π/4] and a select of the quadrant by the low
//! bits of k. Every step is `+ − ×` and bit operations (no branch, no fused
//! multiply-add, no table), so a loop over it autovectorizes, and every
//! compilation of it (any target feature set) rounds identically.
//!
//! - `f64`: Cody–Waite with π/2 = P1 + P2 + P3 + P4 (P1…P3 of 33 bits, so that
//!   k·Pᵢ is exact; P4 the next 53 bits: π/2 to ~150 bits), the reduced argument
//!   kept as a double-double `hi + lo` (Knuth's two-sum), and `__kernel_sin` /
//!   `__kernel_cos` (degree 13 / 14, with the tail `lo`).
//! - `f32`: the argument widened to `f64`, reduced with P1 + P2 + (P3 + P4
//!   rounded), `__kernel_sindf` / `__kernel_cosdf` (degree 9 / 8, error
//!   < 2⁻³⁴), one rounding to `f32` at the end.
//!
//! Max error, measured by `tests/sincos.rs` (f64: against mpmath, the inputs of
//! `tests/reference/sincos.py`; f32: against `f64` std, every 1021st `f32` of
//! the range and the hard cases, or with `--ignored` every `f32`): see
//! [`SIN_COS_POLY_LIMIT`].
//
// The kernel coefficients are those of FreeBSD msun k_sin.c, k_cos.c,
// k_sinf.c, k_cosf.c (as in the `libm` crate):
// ====================================================
// Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//
// Developed at SunPro, a Sun Microsystems, Inc. business.
// Permission to use, copy, modify, and distribute this
// software is freely granted, provided that this notice
// is preserved.
// ====================================================

/// The largest |x| (radians) where [`crate::math::sin_cos`] is the crate's own
/// polynomial (for `f32` and `f64`); beyond it (and for ±∞, NaN) it is the
/// standard library's or `libm`'s `sin_cos`. 2²⁰.
///
/// Within it the results are the same bits with `std` and with `libm`, and
/// with any target features. Max error (`tests/sincos.rs`): 0.501 ulp in `f32`
/// (every `f32` of the range, against `f64` std), 0.774 ulp in `f64` (against
/// mpmath, on 6416 inputs with the reduction's hardest cases).
pub const SIN_COS_POLY_LIMIT: f64 = 1_048_576.0;

/// 1.5 · 2⁵²: `x + TO_INT − TO_INT` rounds |x| < 2⁵¹ to an integer (ties to
/// even), and the low mantissa bits of `x + TO_INT` are that integer mod 2⁵¹.
const TO_INT: f64 = 6_755_399_441_055_744.0;
/// 2/π rounded.
const INV_PIO2: f64 = f64::from_bits(0x3FE4_5F30_6DC9_C883);
/// π/2 = P1 + P2 + P3 + P4 + O(2⁻¹⁵⁰); P1…P3 have 33 significant bits.
const P1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
const P2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
const P3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
const P4: f64 = f64::from_bits(0x397B_839A_2520_49C1);
/// P3 + P4 rounded (the `f32` reduction's third part).
const P3T: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);

#[inline(always)]
fn sel(c: bool, a: f64, b: f64) -> f64 {
    if c {
        a
    } else {
        b
    }
}

/// `k = round(x · 2/π)` as a float, and `k mod 4`.
#[inline(always)]
fn quadrant(x: f64) -> (f64, u64) {
    let t = x * INV_PIO2 + TO_INT;
    (t - TO_INT, t.to_bits() & 3)
}

/// `(sin, cos)` of `x` from those of `x − k·π/2` and `n = k mod 4`.
#[inline(always)]
fn rotate(s: f64, c: f64, n: u64) -> (f64, f64) {
    let swap = n & 1 != 0;
    let a = sel(swap, c, s);
    let b = sel(swap, s, c);
    (
        f64::from_bits(a.to_bits() ^ ((n & 2) << 62)),
        f64::from_bits(b.to_bits() ^ (((n + 1) & 2) << 62)),
    )
}

/// `(s, e)` with `s + e = a + b` exactly (Knuth's two-sum, any magnitudes).
#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let ap = s - b;
    let bp = s - ap;
    (s, (a - ap) + (b - bp))
}

/// sin(x + y) for |x| ≲ π/4, |y| ≤ ulp(x)/2 (msun `__kernel_sin`, its `iy ≠ 0`
/// formula for every y: it keeps sin(−0) = −0).
#[inline(always)]
#[allow(clippy::excessive_precision)] // the published msun digits
fn k_sin(x: f64, y: f64) -> f64 {
    const S1: f64 = -1.666_666_666_666_663_243_48e-1;
    const S2: f64 = 8.333_333_333_322_489_461_24e-3;
    const S3: f64 = -1.984_126_982_985_794_931_34e-4;
    const S4: f64 = 2.755_731_370_707_006_767_89e-6;
    const S5: f64 = -2.505_076_025_340_686_341_95e-8;
    const S6: f64 = 1.589_690_995_211_550_102_21e-10;
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// cos(x + y) for |x| ≲ π/4 (msun `__kernel_cos`).
#[inline(always)]
#[allow(clippy::excessive_precision)] // the published msun digits
fn k_cos(x: f64, y: f64) -> f64 {
    const C1: f64 = 4.166_666_666_666_660_190_37e-2;
    const C2: f64 = -1.388_888_888_887_410_957_49e-3;
    const C3: f64 = 2.480_158_728_947_672_941_78e-5;
    const C4: f64 = -2.755_731_435_139_066_330_35e-7;
    const C5: f64 = 2.087_572_321_298_174_827_90e-9;
    const C6: f64 = -1.135_964_755_778_819_482_65e-11;
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// `(sin x, cos x)` for |x| ≤ [`SIN_COS_POLY_LIMIT`] (meaningless beyond).
#[inline(always)]
pub(crate) fn sin_cos_f64(x: f64) -> (f64, f64) {
    let (k, n) = quadrant(x);
    // |k| < 2²⁰ and P1…P3 have 33 bits: the products are exact; x − k·P1 is
    // exact (Sterbenz: k·P1 is within a factor 2 of x, or 0).
    let r1 = x - k * P1;
    let (s2, e2) = two_sum(r1, -(k * P2));
    let (s3, e3) = two_sum(s2, -(k * P3));
    let lo = (e2 + e3) - k * P4;
    let hi = s3 + lo;
    let lo = lo - (hi - s3);
    // hi = 0 only for x = ±0 (π/2 is irrational): keep the sign of zero.
    let s = sel(x == 0.0, x, k_sin(hi, lo));
    rotate(s, k_cos(hi, lo), n)
}

/// `(sin x, cos x)` for |x| ≤ [`SIN_COS_POLY_LIMIT`] (meaningless beyond).
#[inline(always)]
#[allow(clippy::excessive_precision)] // the published msun digits
pub(crate) fn sin_cos_f32(x: f32) -> (f32, f32) {
    const S1: f64 = -0.166_666_666_416_265_235_595;
    const S2: f64 = 0.008_333_329_385_889_463_175_6;
    const S3: f64 = -0.000_198_393_348_360_966_317_347;
    const S4: f64 = 0.000_002_718_311_493_989_821_906_4;
    const C0: f64 = -0.499_999_997_251_031_003_120;
    const C1: f64 = 0.041_666_623_323_739_063_189_4;
    const C2: f64 = -0.001_388_676_377_460_992_946_92;
    const C3: f64 = 0.000_024_390_448_796_277_409_065_4;
    let xd = f64::from(x);
    let (k, n) = quadrant(xd);
    let r = ((xd - k * P1) - k * P2) - k * P3T;
    let z = r * r;
    let w = z * z;
    let v = z * r;
    let s = (r + v * (S1 + z * S2)) + v * w * (S3 + z * S4);
    let c = ((1.0 + z * C0) + w * C1) + (w * z) * (C2 + z * C3);
    let s = sel(xd == 0.0, xd, s);
    let (s, c) = rotate(s, c, n);
    (s as f32, c as f32)
}

/// Whether |x| ≤ [`SIN_COS_POLY_LIMIT`] (false for NaN), by bits (vectorizes).
#[inline(always)]
pub(crate) fn in_range_f64(x: f64) -> bool {
    x.to_bits() & !(1 << 63) <= SIN_COS_POLY_LIMIT.to_bits()
}

/// Whether |x| ≤ [`SIN_COS_POLY_LIMIT`] (false for NaN), by bits (vectorizes).
#[inline(always)]
pub(crate) fn in_range_f32(x: f32) -> bool {
    x.to_bits() & !(1 << 31) <= (SIN_COS_POLY_LIMIT as f32).to_bits()
}

/// The polynomial for a precision.
pub(crate) trait Poly: Copy {
    /// `(sin, cos)` by the polynomial; only meaningful where [`Poly::in_range`].
    fn sin_cos_poly(self) -> (Self, Self);
    /// Whether |self| ≤ [`SIN_COS_POLY_LIMIT`].
    fn in_range(self) -> bool;
}

impl Poly for f64 {
    #[inline(always)]
    fn sin_cos_poly(self) -> (f64, f64) {
        sin_cos_f64(self)
    }
    #[inline(always)]
    fn in_range(self) -> bool {
        in_range_f64(self)
    }
}

impl Poly for f32 {
    #[inline(always)]
    fn sin_cos_poly(self) -> (f32, f32) {
        sin_cos_f32(self)
    }
    #[inline(always)]
    fn in_range(self) -> bool {
        in_range_f32(self)
    }
}

/// The math module of the batch loops' emitted kernels (`kernels!(math = …)`):
/// `sin_cos` is the polynomial alone, without the range test; the loops
/// recompute items with an angle outside the range by the scalar kernel.
/// `sqrt` (the `*_field` and perspective frames) is the correctly rounded one.
pub(crate) mod poly {
    pub(crate) use crate::math::sqrt;

    /// The polynomial `(sin x, cos x)`, for |x| ≤ `SIN_COS_POLY_LIMIT` only.
    #[inline(always)]
    pub(crate) fn sin_cos<T: super::Poly>(x: T) -> (T, T) {
        x.sin_cos_poly()
    }
}
