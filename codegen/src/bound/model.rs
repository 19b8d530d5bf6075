//! The rounding model of one precision: round to nearest (ties to even), unit
//! roundoff `u` (2⁻⁵³ for f64, 2⁻²⁴ for f32), and the absolute error `η` of a
//! product or quotient that lands below the normal range (half the smallest
//! subnormal: 2⁻¹⁰⁷⁵ for f64, taken as 2⁻¹⁰⁷⁴, the smallest positive f64; 2⁻¹⁵⁰
//! for f32). Sums and differences are exact below the normal range; square roots
//! never land there.

use crate::Precision;

/// The rounding of one precision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model {
    /// Unit roundoff: the relative error of a rounding in the normal range.
    pub u: f64,
    /// Upper bound of the absolute error of a product or quotient rounded
    /// below the normal range.
    pub eta: f64,
    /// The largest finite number of the precision (a larger value overflows).
    pub max: f64,
    /// The unit of `docs/accuracy.md`: ε = 2u (one ulp of 1).
    pub eps: f64,
    /// The error of `sin_cos` in ulps of the exact result ([`sin_cos_ulps`]).
    pub trig_ulps: f64,
    /// The smallest positive (subnormal) number: the ulp below the normal range.
    pub tiny: f64,
}

/// The error model of `sin_cos(x)` for |x| ≤ 2²⁰ (the crate's polynomial,
/// `s2l2::math::sin_cos`): each of `sin x`, `cos x` within this many ulps of
/// the exact value `t` (`ulp(t) = 2^(⌊log₂|t|⌋ − 52)` resp. `− 23`, at least
/// the smallest subnormal).
///
/// * f32: 0.502, **proved** by the exhaustive test over every `f32` of the
///   range (`tests/sincos.rs`, measured 0.5009 against `f64`, whose own error,
///   < 2⁻²⁹ ulp of f32, the margin covers).
/// * f64: 1, **assumed**: measured 0.774 against mpmath on 6416 inputs with the
///   reduction's hardest cases (`tests/sincos.rs`); no proof of the polynomial's
///   rounding is made here.
///
/// The emitted C, CUDA, GLSL, WGSL and NumPy kernels call the platform's
/// `sin`/`cos`: the bound holds for them where those meet the same accuracy.
pub const fn sin_cos_ulps(p: Precision) -> f64 {
    match p {
        Precision::F64 => 1.0,
        Precision::F32 => 0.502,
    }
}

/// Whether the precision's `sin_cos` error model is proved (else assumed).
pub const fn sin_cos_proved(p: Precision) -> bool {
    matches!(p, Precision::F32)
}

/// What kind of operation a rounding follows (which error terms it has).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// `+`, `−`: relative only (exact below the normal range).
    Sum,
    /// `×`, `÷`: relative, or `η` below the normal range.
    Product,
    /// `√`: relative only.
    Sqrt,
}

impl Model {
    /// The model of a precision.
    pub fn of(p: Precision) -> Model {
        match p {
            Precision::F64 => Model {
                u: 2f64.powi(-53),
                eta: f64::from_bits(1),
                max: f64::MAX,
                eps: f64::EPSILON,
                trig_ulps: sin_cos_ulps(p),
                tiny: f64::from_bits(1),
            },
            Precision::F32 => Model {
                u: 2f64.powi(-24),
                eta: 2f64.powi(-150),
                max: f32::MAX as f64,
                eps: f32::EPSILON as f64,
                trig_ulps: sin_cos_ulps(p),
                tiny: 2f64.powi(-149),
            },
        }
    }

    /// An upper bound of `|RN(x) − x|` over every real `x` with `|x| ≤ m`:
    /// `u · 2^⌊log₂ m⌋` (half an ulp of the largest binade reached; `u · m/2`
    /// when `m` is a power of two; exact power-of-two arithmetic), and at least
    /// `η` for [`Op::Product`]. `None`
    /// when `m` reaches the overflow threshold (or is not finite).
    pub fn rounding(&self, m: f64, op: Op) -> Option<f64> {
        if m.is_nan() || m >= self.max {
            return None;
        }
        if m == 0.0 {
            return Some(0.0);
        }
        // 2^⌊log₂ m⌋: the exponent bits of m (m ≥ the smallest normal f64 here;
        // below it the relative term is below η and 2⁻¹⁰²² bounds it).
        let mut binade = if m >= f64::MIN_POSITIVE {
            f64::from_bits(m.to_bits() & 0xfff0_0000_0000_0000)
        } else {
            f64::MIN_POSITIVE
        };
        // m = 2^e exactly: |x| < m rounds within u·2^(e−1), and m itself is exact.
        if binade == m && m >= 2.0 * f64::MIN_POSITIVE {
            binade *= 0.5;
        }
        // A product of two powers of two: exact unless it is subnormal.
        let rel = binade * self.u;
        let rel = if rel < f64::MIN_POSITIVE {
            rel.next_up()
        } else {
            rel
        };
        Some(match op {
            Op::Product => rel.max(self.eta),
            Op::Sum | Op::Sqrt => rel,
        })
    }
}

impl Model {
    /// An upper bound of `sin_cos`'s error on a result whose exact value `t`
    /// has `|t| ≤ m`: [`Model::trig_ulps`] ulps of the largest binade reached.
    pub fn sin_cos(&self, m: f64) -> f64 {
        // ulp(t) ≤ 2^⌊log₂ m⌋ · 2u for |t| ≤ m (2u = ε), at least the tiny ulp.
        let binade = if m >= f64::MIN_POSITIVE {
            f64::from_bits(m.to_bits() & 0xfff0_0000_0000_0000)
        } else {
            f64::MIN_POSITIVE
        };
        let ulp = (binade * self.eps).max(self.tiny);
        super::interval::mul_up(ulp, self.trig_ulps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_an_ulp_of_the_binade() {
        let m = Model::of(Precision::F64);
        // |x| ≤ 1.5: binade [1, 2), half-ulp 2⁻⁵³.
        assert_eq!(m.rounding(1.5, Op::Sum), Some(2f64.powi(-53)));
        assert_eq!(m.rounding(0.75, Op::Sum), Some(2f64.powi(-54)));
        assert_eq!(m.rounding(0.0, Op::Product), Some(0.0));
        // |x| ≤ 1: below 1 the binade [1/2, 1); 1 itself is exact.
        assert_eq!(m.rounding(1.0, Op::Sum), Some(2f64.powi(-54)));
        assert_eq!(m.rounding(1e-310, Op::Product), Some(f64::from_bits(1)));
        assert_eq!(m.rounding(f64::INFINITY, Op::Sum), None);
        let s = Model::of(Precision::F32);
        assert_eq!(s.rounding(3.0, Op::Sum), Some(2f64.powi(-23)));
        assert_eq!(s.rounding(1e-40, Op::Product), Some(2f64.powi(-150)));
        assert_eq!(s.rounding(1e39, Op::Sum), None);
    }

    #[test]
    fn sin_cos_ulps_of_the_binade() {
        let m = Model::of(Precision::F64);
        // |t| ≤ 1: t = 1 has ulp 2⁻⁵²; [0.5, 0.75]: 2⁻⁵³.
        assert_eq!(m.sin_cos(1.0), 2f64.powi(-52));
        assert_eq!(m.sin_cos(0.75), 2f64.powi(-53));
        // At the bottom: the smallest subnormal (widened by the directed product).
        let t = m.sin_cos(0.0);
        assert!(t >= f64::from_bits(1) && t <= f64::from_bits(2), "{t:e}");
        let s = Model::of(Precision::F32);
        assert!(
            s.sin_cos(0.9) >= 0.502 * 2f64.powi(-24) && s.sin_cos(0.9) < 0.503 * 2f64.powi(-24)
        );
        assert!(s.sin_cos(1e-45) >= 0.502 * 2f64.powi(-149));
    }
}
