//! The frame fields as branch-free formulas for the batch loops, one type per field.
//!
//! Each is operation for operation the formula of [`crate::FrameField::columns`]
//! (src/frame_field.rs), with its `if`s written as selects of values computed on
//! both sides, so that a loop over them vectorizes; the results are bit for bit
//! those of `columns`. The perspective and cube-map fields scale `u × ω` by a
//! power of two as `columns` does, here by exponent bits in the input precision
//! (the same exact scaling): where that scaling would leave the normal range, or
//! an input is not finite, or `u × ω` vanishes (ω ∥ u), the item is *rare*
//! ([`Frames::rare`]) and the loop computes it with `columns` itself.

use crate::frame_field::{cross, cube_up, dot, FrameField};
use crate::real::Real;

type V<T> = [T; 3];

/// `if c { a } else { b }` on values already computed (a select, not a branch).
#[inline(always)]
pub(super) fn sel<T: Copy>(c: bool, a: T, b: T) -> T {
    if c {
        a
    } else {
        b
    }
}

#[inline(always)]
fn k<T: Real>(x: f64) -> T {
    T::from_f64(x)
}

/// `(ρ, cos φ, sin φ)`, φ = 0 where ρ = 0 (as `frame_field::azimuth`).
#[inline(always)]
fn azimuth<T: Real>(x: T, y: T) -> (T, T, T) {
    let rho = (x * x + y * y).sqrt_();
    let pos = rho > k(0.0);
    (rho, sel(pos, x / rho, k(1.0)), sel(pos, y / rho, k(0.0)))
}

/// The precision-specific part: powers of two by exponent bits.
pub(super) trait Pow2: Real {
    /// The range of `max |cᵢ|` whose scaling [`Pow2::inv_pow2`] handles like
    /// `rescale_pow2` (normal numbers, with margin).
    const LO: Self;
    /// See [`Pow2::LO`].
    const HI: Self;
    /// `2^−e` with `e` the binary exponent of the normal number `m` (`m·2^−e ∈ [1, 2)`).
    fn inv_pow2(m: Self) -> Self;
}

impl Pow2 for f32 {
    const LO: f32 = 7.888_609e-31; // 2^-100
    const HI: f32 = 1.267_650_6e30; // 2^100
    #[inline(always)]
    fn inv_pow2(m: f32) -> f32 {
        let e = ((m.to_bits() >> 23) & 0xff) as i32 - 127;
        f32::from_bits(((127 - e) as u32) << 23)
    }
}

impl Pow2 for f64 {
    const LO: f64 = 1.499_697_784_861_248_3e-271; // 2^-900
    const HI: f64 = 8.452_712_498_170_644e270; // 2^900
    #[inline(always)]
    fn inv_pow2(m: f64) -> f64 {
        let e = ((m.to_bits() >> 52) & 0x7ff) as i64 - 1023;
        f64::from_bits(((1023 - e) as u64) << 52)
    }
}

/// `crate::real::rescale_pow2` for a 3-vector whose largest magnitude lies in
/// `[LO, HI)` and that has no NaN (then the same exact scaling); the flag says so.
#[inline(always)]
#[allow(clippy::eq_op)] // `x == x`: the NaN test that vectorizes
fn rescale<T: Pow2>(c: V<T>) -> (V<T>, bool) {
    let a = c.map(|x| sel(x < k(0.0), -x, x));
    let mut m: T = k(0.0);
    for x in a {
        m = sel(x > m, x, m);
    }
    // `x == x` is false for NaN; `m < HI` is false for ∞.
    let ok = m >= T::LO && m < T::HI && c[0] == c[0] && c[1] == c[1] && c[2] == c[2];
    let p = T::inv_pow2(sel(ok, m, k(1.0)));
    (c.map(|x| x * p), ok)
}

/// The Mitsuba-perspective frame for the rescaled up vector `up` (as
/// `frame_field::perspective`); the flag is false where `columns` must be used.
#[inline(always)]
fn perspective<T: Pow2>(w: V<T>, up: V<T>) -> ([V<T>; 3], bool) {
    let (c0, ok0) = rescale(cross(up, w));
    let d = dot(c0, w);
    let (c, ok1) = rescale([c0[0] - d * w[0], c0[1] - d * w[1], c0[2] - d * w[2]]);
    // With the largest |cᵢ| in [1, 2), n is in [1, 2√3]: `columns`' Duff fallback
    // (n = 0 or not finite) is never taken.
    let n = dot(c, c).sqrt_();
    let xh = [c[0] / n, c[1] / n, c[2] / n];
    ([xh, cross(w, xh), w], ok0 && ok1)
}

/// A frame field as a batch formula.
pub(super) trait Frames<T: Pow2>: Copy + Send + Sync {
    /// Whether some items may be [`Frames::rare`].
    const RARE: bool;
    /// The frame columns `[x̂, ŷ, ω]`, equal to `columns` where not rare.
    fn cols(&self, w: V<T>) -> [V<T>; 3];
    /// Whether `cols` may differ from `columns` at `w` (then `columns` is used).
    #[inline(always)]
    fn rare(&self, _w: V<T>) -> bool {
        false
    }
    /// The field.
    fn field(&self) -> FrameField;
}

/// θφ (Eq. 1a); poles: φ = 0.
#[derive(Clone, Copy)]
pub(super) struct ThetaPhi;

#[inline(always)]
fn theta_phi<T: Real>(w: V<T>) -> [V<T>; 3] {
    let [x, y, z] = w;
    let (rho, c, s) = azimuth(x, y);
    let pos = rho > k(0.0);
    let xh = [
        sel(pos, z * c, z),
        sel(pos, z * s, k(0.0)),
        sel(pos, -rho, k(0.0)),
    ];
    [xh, [-s, c, k(0.0)], w]
}

impl<T: Pow2> Frames<T> for ThetaPhi {
    const RARE: bool = false;
    #[inline(always)]
    fn cols(&self, w: V<T>) -> [V<T>; 3] {
        theta_phi(w)
    }
    fn field(&self) -> FrameField {
        FrameField::ThetaPhi
    }
}

/// φθ (Eq. 1b): the θφ frame's (ŷ, −x̂).
#[derive(Clone, Copy)]
pub(super) struct PhiTheta;

impl<T: Pow2> Frames<T> for PhiTheta {
    const RARE: bool = false;
    #[inline(always)]
    fn cols(&self, w: V<T>) -> [V<T>; 3] {
        let [xh, yh, w] = theta_phi(w);
        [yh, xh.map(|c| -c), w]
    }
    fn field(&self) -> FrameField {
        FrameField::PhiTheta
    }
}

/// Geodesic (Eq. 1c), `x²/(1 + z)` written as `(1 − z) cos²φ`; poles: φ = 0. The
/// diagonal as the scalar function's: `sin²φ + z cos²φ` where z's sign bit is set.
#[derive(Clone, Copy)]
pub(super) struct Geodesic;

impl<T: Pow2> Frames<T> for Geodesic {
    const RARE: bool = false;
    #[inline(always)]
    fn cols(&self, w: V<T>) -> [V<T>; 3] {
        let [x, y, z] = w;
        let (_, c, s) = azimuth(x, y);
        let t = k::<T>(1.0) - z;
        let xy = -(t * c * s);
        let (cc, ss) = (c * c, s * s);
        let neg = z.is_sign_negative_();
        let xx = sel(neg, ss + z * cc, k::<T>(1.0) - t * cc);
        let yy = sel(neg, cc + z * ss, k::<T>(1.0) - t * ss);
        [[xx, xy, -x], [xy, yy, -y], w]
    }
    fn field(&self) -> FrameField {
        FrameField::Geodesic
    }
}

/// Duff et al. / Mitsuba 3 `coordinate_system` (Eq. 1d), hemisphere by the sign bit of z.
#[derive(Clone, Copy)]
pub(super) struct Duff;

impl<T: Pow2> Frames<T> for Duff {
    const RARE: bool = false;
    #[inline(always)]
    fn cols(&self, w: V<T>) -> [V<T>; 3] {
        let [x, y, z] = w;
        let neg = z.is_sign_negative_();
        let sign = sel(neg, k(-1.0), k(1.0));
        let a = -(k::<T>(1.0) / (sign + z));
        let b = x * y * a;
        let mulsign = |v: T| sel(neg, -v, v);
        let s = [mulsign(x * x * a) + k(1.0), mulsign(b), sel(neg, x, -x)];
        let t = [b, y.mul_add_(y * a, sign), -y];
        [s, t, w]
    }
    fn field(&self) -> FrameField {
        FrameField::Duff
    }
}

/// Mitsuba-perspective (Eq. 33) with a fixed up vector.
#[derive(Clone, Copy)]
pub(super) struct Perspective<T> {
    /// `up` as `columns` uses it: rescaled in f64, rounded, rescaled again.
    up: V<T>,
    /// The field's own `up` (for `columns` on rare items).
    orig: [f64; 3],
}

impl<T: Pow2> Perspective<T> {
    pub(super) fn new(up: [f64; 3]) -> Self {
        Perspective {
            up: crate::real::rescale_pow2(crate::real::rescale_pow2(up).map(T::from_f64)),
            orig: up,
        }
    }
}

impl<T: Pow2 + Send + Sync> Frames<T> for Perspective<T> {
    const RARE: bool = true;
    #[inline(always)]
    fn cols(&self, w: V<T>) -> [V<T>; 3] {
        perspective(w, self.up).0
    }
    #[inline(always)]
    fn rare(&self, w: V<T>) -> bool {
        !perspective(w, self.up).1
    }
    fn field(&self) -> FrameField {
        FrameField::Perspective { up: self.orig }
    }
}

/// Cube map (Eq. 34): perspective with the face's up vector.
#[derive(Clone, Copy)]
pub(super) struct CubeMap;

impl<T: Pow2> Frames<T> for CubeMap {
    const RARE: bool = true;
    #[inline(always)]
    fn cols(&self, w: V<T>) -> [V<T>; 3] {
        perspective(w, cube_up(w)).0
    }
    #[inline(always)]
    fn rare(&self, w: V<T>) -> bool {
        !perspective(w, cube_up(w)).1
    }
    fn field(&self) -> FrameField {
        FrameField::CubeMap
    }
}
