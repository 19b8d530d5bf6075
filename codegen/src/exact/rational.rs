//! Exact rationals over `i128` with overflow checking.
//!
//! Every operation panics with a clear message on overflow instead of wrapping:
//! an exact derivation must never silently lose a digit. The coefficients of the
//! degree-2 derivations stay far below the `i128` range.

use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A reduced fraction `num / den` with `den > 0`.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rational {
    num: i128,
    den: i128,
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

fn checked(op: &str, v: Option<i128>) -> i128 {
    v.unwrap_or_else(|| panic!("s2l2-codegen: i128 overflow in exact rational {op}"))
}

impl Rational {
    /// Zero.
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    /// One.
    pub const ONE: Rational = Rational { num: 1, den: 1 };

    /// `num / den`, reduced. Panics when `den == 0`.
    pub fn new(num: i128, den: i128) -> Rational {
        assert!(den != 0, "s2l2-codegen: rational with zero denominator");
        let g = gcd(num, den).max(1);
        let (mut n, mut d) = (num / g, den / g);
        if d < 0 {
            n = checked("negation", n.checked_neg());
            d = checked("negation", d.checked_neg());
        }
        Rational { num: n, den: d }
    }

    /// The integer `n`.
    pub fn int(n: i128) -> Rational {
        Rational { num: n, den: 1 }
    }

    /// Numerator (sign carrier).
    pub fn num(self) -> i128 {
        self.num
    }

    /// Denominator (always positive).
    pub fn den(self) -> i128 {
        self.den
    }

    /// Whether this is zero.
    pub fn is_zero(self) -> bool {
        self.num == 0
    }

    /// Multiplicative inverse. Panics on zero.
    pub fn recip(self) -> Rational {
        Rational::new(self.den, self.num)
    }

    /// `self^e` for a non-negative integer exponent.
    pub fn pow(self, e: u32) -> Rational {
        (0..e).fold(Rational::ONE, |acc, _| acc * self)
    }
}

impl Add for Rational {
    type Output = Rational;
    fn add(self, o: Rational) -> Rational {
        let g = gcd(self.den, o.den);
        let l = self.den / g;
        let num = checked(
            "addition",
            self.num
                .checked_mul(o.den / g)
                .and_then(|a| o.num.checked_mul(l).and_then(|b| a.checked_add(b))),
        );
        Rational::new(num, checked("addition", l.checked_mul(o.den)))
    }
}

impl Neg for Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        Rational {
            num: checked("negation", self.num.checked_neg()),
            den: self.den,
        }
    }
}

impl Sub for Rational {
    type Output = Rational;
    fn sub(self, o: Rational) -> Rational {
        self + (-o)
    }
}

impl Mul for Rational {
    type Output = Rational;
    fn mul(self, o: Rational) -> Rational {
        let g1 = gcd(self.num, o.den).max(1);
        let g2 = gcd(o.num, self.den).max(1);
        let num = checked("multiplication", (self.num / g1).checked_mul(o.num / g2));
        let den = checked("multiplication", (self.den / g2).checked_mul(o.den / g1));
        Rational::new(num, den)
    }
}

impl Div for Rational {
    type Output = Rational;
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn div(self, o: Rational) -> Rational {
        self * o.recip()
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, o: &Rational) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

impl Ord for Rational {
    fn cmp(&self, o: &Rational) -> Ordering {
        (self.num * o.den).cmp(&(o.num * self.den))
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

impl fmt::Debug for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_is_exact_and_reduced() {
        let a = Rational::new(2, 6);
        assert_eq!(a, Rational::new(1, 3));
        assert_eq!(a + Rational::new(1, 6), Rational::new(1, 2));
        assert_eq!(a * Rational::new(-3, 1), Rational::int(-1));
        assert_eq!(Rational::new(1, -2).den(), 2);
        assert_eq!((a - a), Rational::ZERO);
        assert_eq!(Rational::new(3, 4).pow(3), Rational::new(27, 64));
        assert!(Rational::new(1, 3) < Rational::new(1, 2));
    }

    #[test]
    #[should_panic(expected = "overflow")]
    fn overflow_panics() {
        let big = Rational::int(i128::MAX / 2);
        let _ = big * big;
    }
}
