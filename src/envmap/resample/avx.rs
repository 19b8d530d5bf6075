//! The S2L2 tap sum of a fast lane (its four taps through [`super::add_s2l2`], summed from
//! +0 in registers and stored once, as [`super::Ctx::set_lane`] does) with
//! AVX vectors, for one or three channels: the same multiplications and additions of the
//! same operands in the same order, so the same bits. A channel's four floats sit in one
//! 128-bit lane, so `(s0, s2, s1, s3)` is one in-lane permute and the tap's
//! `a = (w, gr, gr, w)`, `b = (0, −gi, gi, 0)` two blends of broadcasts. From the portable
//! loop LLVM makes about 37 instructions per tap of three channels, most of them
//! shuffles; this is 18 vector operations (3 broadcasts, 2 blends, a sign flip, 2 loads,
//! 2 permutes, 4 multiplications, 4 additions; x86-64 only, where the AVX levels run). Both
//! AVX levels run it: three channels in one masked 16-float AVX-512 vector (1 load,
//! 1 permute, 2 multiplications, 2 additions per tap) ran slower on this project's AMD
//! host (a `Plan`'s sums of the equirect → cube case, best of 6: 27.8 against 20.3 ns per
//! texel).

use core::arch::x86_64::*;

/// `out[..L] = Σ_k (a_k ⊙ s_k + b_k ⊙ sw_k)` over the four taps `px` (their `L` floats),
/// the sum taken from +0 tap by tap; `L` is 4 or 12 (one or three channels). `out` is
/// written, never read.
///
/// # Safety
/// The CPU has AVX.
#[target_feature(enable = "avx")]
#[inline]
pub(super) unsafe fn sum_s2l2<const L: usize>(
    out: &mut [f32],
    px: [&[f32; L]; 4],
    wt: [f32; 4],
    gr: [f32; 4],
    gi: [f32; 4],
) {
    assert!(L == 4 || L == 12, "one or three channels");
    let out = &mut out[..L];
    // `-0.0` in lanes 1 and 5: the sign flip of `−gi` (bit for bit Rust's negation).
    let signs = _mm256_setr_ps(0.0, -0.0, 0.0, 0.0, 0.0, -0.0, 0.0, 0.0);
    let zero = _mm256_setzero_ps();
    // Floats 0..8 (three channels only) and L − 4..L.
    let (mut head, mut tail) = (_mm256_setzero_ps(), _mm_setzero_ps());
    for k in 0..4 {
        let s = px[k];
        let a = _mm256_blend_ps::<0b0110_0110>(_mm256_set1_ps(wt[k]), _mm256_set1_ps(gr[k]));
        let b = _mm256_xor_ps(
            _mm256_blend_ps::<0b0110_0110>(zero, _mm256_set1_ps(gi[k])),
            signs,
        );
        if L == 12 {
            // SAFETY: `s` holds 12 floats.
            let v = unsafe { _mm256_loadu_ps(s.as_ptr()) };
            let sw = _mm256_permute_ps::<0b11_01_10_00>(v);
            let t = _mm256_add_ps(_mm256_mul_ps(a, v), _mm256_mul_ps(b, sw));
            head = _mm256_add_ps(head, t);
        }
        // SAFETY: `s` holds `L ≥ 4` floats.
        let v = unsafe { _mm_loadu_ps(s.as_ptr().add(L - 4)) };
        let sw = _mm_permute_ps::<0b11_01_10_00>(v);
        let (a, b) = (_mm256_castps256_ps128(a), _mm256_castps256_ps128(b));
        let t = _mm_add_ps(_mm_mul_ps(a, v), _mm_mul_ps(b, sw));
        tail = _mm_add_ps(tail, t);
    }
    let o = out.as_mut_ptr();
    // SAFETY: `out` holds `L` floats.
    unsafe {
        if L == 12 {
            _mm256_storeu_ps(o, head);
        }
        _mm_storeu_ps(o.add(L - 4), tail);
    }
}
