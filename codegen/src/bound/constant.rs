//! A constant of a program: its emitted rounded value `c` in a precision, an
//! upper bound of its own rounding error `|c − k|` against the exact constant
//! `k = c·√b/√π^j`, and an enclosure of `k`. Computed from exact decimals: the
//! exact expansion of `c` (`emit::exact_decimal`) against a 36-digit truncated
//! expansion of `k` (`exact::decimal::literal`, within 2 units of its last digit,
//! as in the Gappa scripts); 0 when `k` is a dyadic rational equal to `c`.

use super::interval::{mul_up, Interval};
use crate::emit::{const_value, exact_decimal, odd_dyadic};
use crate::exact::{decimal, Rational};
use crate::ir::Const;
use crate::Precision;

/// A constant as the analysis sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Constant {
    /// The emitted value in the precision (exactly, as an `f64`).
    pub value: f64,
    /// `≥ |value − k|`.
    pub error: f64,
    /// Contains `k`.
    pub exact: Interval,
}

/// `x` as an exact rational, where it fits `i128`.
fn dyadic(x: f64) -> Option<Rational> {
    if x == 0.0 {
        return Some(Rational::ZERO);
    }
    let (m, e) = odd_dyadic(x);
    let m = if x < 0.0 { -(m as i128) } else { m as i128 };
    if e >= 0 {
        (e < 64).then(|| Rational::int(m << e))
    } else {
        (-e < 120).then(|| Rational::new(m, 1i128 << -e))
    }
}

/// `⌊|x| · 10^n⌋` of an exact positional decimal `x` (`emit::exact_decimal`).
pub fn floor_scaled(x: &str, n: usize) -> u128 {
    let x = x.trim_start_matches('-');
    let (int, frac) = x.split_once('.').unwrap_or((x, ""));
    let mut digits = int.to_string();
    digits.extend(frac.chars().chain(std::iter::repeat('0')).take(n));
    let digits = digits.trim_start_matches('0');
    if digits.is_empty() {
        0
    } else {
        digits.parse().expect("at most 38 digits")
    }
}

/// The analysis of a constant in a precision.
pub fn analyze(c: &Const, p: Precision) -> Constant {
    let value = const_value(c, p);
    let exact_here = Constant {
        value,
        error: 0.0,
        exact: Interval::point(value),
    };
    if c.c.is_zero() {
        return exact_here;
    }
    if c.b == 1 && !c.inv_sqrt_pi && dyadic(value) == Some(c.c) {
        return exact_here;
    }
    assert!(
        (value < 0.0) == (c.c.num() < 0),
        "s2l2-codegen: a constant rounded to the other sign"
    );
    let lit = decimal::literal(c.c, c.b, c.inv_sqrt_pi as u32, 36);
    let (mant, exp) = lit.split_once('e').expect("scientific literal");
    let exp: i64 = exp.parse().expect("exponent");
    let digits: String = mant.chars().filter(|c| c.is_ascii_digit()).collect();
    let d: u128 = digits.parse().expect("digits");
    // |k| ∈ [d − 2, d + 2] · 10^t.
    let t = exp - (digits.len() as i64 - 1);
    assert!(t <= 0, "s2l2-codegen: constant above 10^35");
    // ⌊|c| / 10^t⌋ = n: |c| ∈ [n, n + 1] · 10^t, so |c| − |k| ∈ [n − d − 2, n − d + 3] · 10^t.
    let n = floor_scaled(&exact_decimal(value), (-t) as usize) as i128;
    let d = d as i128;
    let units = (n - d - 2).unsigned_abs().max((n - d + 3).unsigned_abs());
    let ten_t: f64 = format!("1e{t}")
        .parse::<f64>()
        .expect("power of ten")
        .next_up();
    let error = mul_up((units as f64).next_up(), ten_t);
    Constant {
        value,
        error,
        exact: Interval::point(value).widen(error),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_errors_of_constants() {
        let c = |c: Rational, b: u64, pi: bool| Const {
            c,
            b,
            inv_sqrt_pi: pi,
        };
        // Exact dyadic constants have no error.
        let two = analyze(&c(Rational::int(-2), 1, false), Precision::F32);
        assert_eq!((two.value, two.error), (-2.0, 0.0));
        // 1/3 in f64: RN(1/3) = 1/3 − 1/(3·2⁵⁴), an error of 1.85e-17.
        let third = analyze(&c(Rational::new(1, 3), 1, false), Precision::F64);
        let exact_err = 1.0 / 3.0 * 2f64.powi(-54);
        assert!(third.error >= exact_err && third.error < exact_err * (1.0 + 1e-12));
        assert!(third.exact.lo < third.value && third.exact.hi > third.value);
        // √(5/(4π)) in f32: within half an f32 ulp, and within the f32 error.
        let y = analyze(&c(Rational::new(1, 2), 5, true), Precision::F32);
        let k = 0.630_783_130_505_04_f64;
        // (k is within 6e-17 of the exact value; the bound is exact to ~1e-35.)
        assert!(((y.value - k).abs() - y.error).abs() < 1e-16);
        assert!(y.error <= 2f64.powi(-25) && y.error > 1e-10);
        assert_eq!(floor_scaled("-12.5", 3), 12500);
        assert_eq!(floor_scaled("0.0001", 2), 0);
    }
}
