//! The exact coefficient field `K = Q(i)(√2, √3, √5, …)`.
//!
//! An element is a finite sum `Σ_b (x_b + i y_b) √b` over square-free radicands
//! `b ≥ 1` with rational `x_b, y_b`. Square roots of distinct square-free integers
//! are linearly independent over `Q(i)`, so this representation is canonical and
//! equality is decided exactly by comparing the maps.

use super::rational::Rational;
use std::collections::BTreeMap;
use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

/// An element of `K`.
#[derive(Clone, PartialEq, Eq, Hash, Default)]
pub struct Num {
    terms: BTreeMap<u64, (Rational, Rational)>,
}

fn gcd_u(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

/// Splits `n ≥ 1` as `s² · b` with `b` square-free; returns `(s, b)`.
pub fn square_free_split(n: u64) -> (u64, u64) {
    assert!(n >= 1, "s2l2-codegen: square root of zero radicand");
    let (mut s, mut b, mut rest) = (1u64, 1u64, n);
    let mut p = 2u64;
    while p * p <= rest {
        let mut e = 0;
        while rest % p == 0 {
            rest /= p;
            e += 1;
        }
        s *= p.pow(e / 2);
        if e % 2 == 1 {
            b *= p;
        }
        p += 1;
    }
    (s, b * rest)
}

impl Num {
    /// Zero.
    pub fn zero() -> Num {
        Num::default()
    }

    /// A rational number.
    pub fn rat(r: Rational) -> Num {
        Num::term(1, r, Rational::ZERO)
    }

    /// The integer `n`.
    pub fn int(n: i128) -> Num {
        Num::rat(Rational::int(n))
    }

    /// `p / q`.
    pub fn frac(p: i128, q: i128) -> Num {
        Num::rat(Rational::new(p, q))
    }

    /// The imaginary unit.
    pub fn i() -> Num {
        Num::term(1, Rational::ZERO, Rational::ONE)
    }

    /// `(x + i y) √b` for a square-free `b`.
    fn term(b: u64, x: Rational, y: Rational) -> Num {
        let mut terms = BTreeMap::new();
        if !(x.is_zero() && y.is_zero()) {
            terms.insert(b, (x, y));
        }
        Num { terms }
    }

    /// `√r` of a non-negative rational `r`.
    pub fn sqrt_rat(r: Rational) -> Num {
        assert!(
            r.num() >= 0,
            "s2l2-codegen: square root of a negative rational"
        );
        if r.is_zero() {
            return Num::zero();
        }
        // √(p/q) = √(p q) / q.
        let (s, b) = square_free_split((r.num() * r.den()) as u64);
        Num::term(b, Rational::new(s as i128, r.den()), Rational::ZERO)
    }

    /// Whether this is zero.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The canonical terms `(b, x, y)` of `Σ_b (x + i y) √b`, by increasing
    /// square-free radicand `b` (`b = 1`: no radical); `x` or `y` may be zero, not both.
    pub fn terms(&self) -> impl Iterator<Item = (u64, Rational, Rational)> + '_ {
        self.terms.iter().map(|(&b, &(x, y))| (b, x, y))
    }

    /// Complex conjugate.
    pub fn conj(&self) -> Num {
        let mut out = self.clone();
        for v in out.terms.values_mut() {
            v.1 = -v.1;
        }
        out
    }

    /// Real part (an element of `K ∩ R`).
    pub fn re(&self) -> Num {
        let mut out = Num::zero();
        for (&b, &(x, _)) in &self.terms {
            out = out + Num::term(b, x, Rational::ZERO);
        }
        out
    }

    /// Imaginary part (an element of `K ∩ R`).
    pub fn im(&self) -> Num {
        let mut out = Num::zero();
        for (&b, &(_, y)) in &self.terms {
            out = out + Num::term(b, y, Rational::ZERO);
        }
        out
    }

    /// For a real element with a single radicand, `(c, b)` with `self = c √b`.
    pub fn as_single_real(&self) -> Option<(Rational, u64)> {
        match self.terms.len() {
            0 => Some((Rational::ZERO, 1)),
            1 => {
                let (&b, &(x, y)) = self.terms.iter().next()?;
                y.is_zero().then_some((x, b))
            }
            _ => None,
        }
    }

    /// Whether the element is a rational number (no radical, no imaginary part).
    pub fn as_rational(&self) -> Option<Rational> {
        match self.as_single_real() {
            Some((c, 1)) => Some(c),
            Some((c, _)) if c.is_zero() => Some(c),
            _ => None,
        }
    }

    /// Multiplicative inverse of an element with a single radicand:
    /// `((x + iy)√b)⁻¹ = (x − iy)√b / ((x² + y²) b)`. Returns `None` for zero or
    /// for a sum over several radicands (never needed by the derivations).
    pub fn inv(&self) -> Option<Num> {
        if self.terms.len() != 1 {
            return None;
        }
        let (&b, &(x, y)) = self.terms.iter().next()?;
        let d = (x * x + y * y) * Rational::int(b as i128);
        Some(Num::term(b, x / d, -y / d))
    }

    /// `self * r` for a rational `r`.
    pub fn scale(&self, r: Rational) -> Num {
        self.clone() * Num::rat(r)
    }
}

impl Add for Num {
    type Output = Num;
    fn add(mut self, o: Num) -> Num {
        for (b, (x, y)) in o.terms {
            let e = self
                .terms
                .entry(b)
                .or_insert((Rational::ZERO, Rational::ZERO));
            e.0 = e.0 + x;
            e.1 = e.1 + y;
            if e.0.is_zero() && e.1.is_zero() {
                self.terms.remove(&b);
            }
        }
        self
    }
}

impl Neg for Num {
    type Output = Num;
    fn neg(mut self) -> Num {
        for v in self.terms.values_mut() {
            *v = (-v.0, -v.1);
        }
        self
    }
}

impl Sub for Num {
    type Output = Num;
    fn sub(self, o: Num) -> Num {
        self + (-o)
    }
}

impl Mul for Num {
    type Output = Num;
    fn mul(self, o: Num) -> Num {
        &self * &o
    }
}

impl Mul for &Num {
    type Output = Num;
    fn mul(self, o: &Num) -> Num {
        let mut out = Num::zero();
        for (&b1, &(x1, y1)) in &self.terms {
            for (&b2, &(x2, y2)) in &o.terms {
                // √b1 √b2 = g √(b1 b2 / g²) with g = gcd(b1, b2).
                let g = gcd_u(b1, b2);
                let b = (b1 / g) * (b2 / g);
                let gr = Rational::int(g as i128);
                let re = (x1 * x2 - y1 * y2) * gr;
                let im = (x1 * y2 + y1 * x2) * gr;
                out = out + Num::term(b, re, im);
            }
        }
        out
    }
}

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.terms.is_empty() {
            return write!(f, "0");
        }
        let mut first = true;
        for (&b, &(x, y)) in &self.terms {
            let rad = if b == 1 {
                String::new()
            } else {
                format!("√{b}")
            };
            for (c, unit) in [(x, ""), (y, "i")] {
                if c.is_zero() {
                    continue;
                }
                if !first {
                    write!(f, " + ")?;
                }
                first = false;
                let sep = if rad.is_empty() && unit.is_empty() {
                    ""
                } else {
                    "·"
                };
                write!(f, "({c}){sep}{unit}{rad}")?;
            }
        }
        Ok(())
    }
}

impl fmt::Debug for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radicals_multiply_exactly() {
        let r2 = Num::sqrt_rat(Rational::int(2));
        let r3 = Num::sqrt_rat(Rational::int(3));
        let r6 = Num::sqrt_rat(Rational::int(6));
        assert_eq!(&r2 * &r2, Num::int(2));
        assert_eq!(&r2 * &r3, r6);
        assert_eq!(&r6 * &r3, Num::sqrt_rat(Rational::int(18)));
        assert_eq!(Num::sqrt_rat(Rational::int(18)), Num::int(3) * r2.clone());
        assert_eq!(
            Num::sqrt_rat(Rational::new(1, 2)),
            r2.scale(Rational::new(1, 2))
        );
        assert_eq!(Num::i() * Num::i(), Num::int(-1));
        assert_eq!((Num::i() + Num::int(1)).conj(), Num::int(1) - Num::i());
        assert_eq!(square_free_split(72), (6, 2));
    }
}
