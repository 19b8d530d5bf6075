//! Closed intervals of reals with `f64` endpoints, outward rounded: every
//! operation computes its endpoints in round-to-nearest and moves an end one ulp
//! outward (`next_down` / `next_up`) where the rounding went inward (told by the
//! exact residual: two-sum, `fma`), so the result contains the exact interval
//! result and exact ends stay exact. Also the directed arithmetic of error bounds.

/// `[lo, hi]` with `lo ≤ hi`, both finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

/// Below this magnitude a product's residual may not be representable, so
/// the exactness tests below are not trusted (the result is widened).
const TINY: f64 = 1e-290;

/// `(lo, hi)` bounds of an exact value `x + r` from its rounding `x` and the sign of
/// the exact residual `r`: the ulp beside `x` on the side of `r`, or `x` when `r = 0`.
fn beside(x: f64, r: f64) -> (f64, f64) {
    if r > 0.0 {
        (x, x.next_up())
    } else if r < 0.0 {
        (x.next_down(), x)
    } else {
        (x, x)
    }
}

/// `(lo, hi)` bounds of `a · b` (equal when the product is exact).
fn mul_dir(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    if !p.is_finite() || p.abs() < TINY {
        return if p == 0.0 && (a == 0.0 || b == 0.0) {
            (0.0, 0.0)
        } else {
            (p.next_down(), p.next_up())
        };
    }
    let r = a.mul_add(b, -p);
    beside(p, r)
}

/// `(lo, hi)` bounds of `a + b` (two-sum: exact residual).
fn add_dir(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    if !s.is_finite() {
        return (s.next_down(), s.next_up());
    }
    let bp = s - a;
    let r = (a - (s - bp)) + (b - bp);
    beside(s, r)
}

/// `(lo, hi)` bounds of `a / b` (`b ≠ 0`).
fn div_dir(a: f64, b: f64) -> (f64, f64) {
    let q = a / b;
    if !q.is_finite() || q.abs() < TINY || a.abs() < TINY {
        return if a == 0.0 {
            (0.0, 0.0)
        } else {
            (q.next_down(), q.next_up())
        };
    }
    // a − q·b, exact: its sign (with b's) says on which side a/b lies.
    let r = (-q).mul_add(b, a);
    let r = if b < 0.0 { -r } else { r };
    beside(q, r)
}

/// `(lo, hi)` bounds of `√a` (`a ≥ 0`).
fn sqrt_dir(a: f64) -> (f64, f64) {
    let s = a.sqrt();
    if a == 0.0 {
        return (0.0, 0.0);
    }
    if a < TINY {
        return (s.next_down().max(0.0), s.next_up());
    }
    let r = (-s).mul_add(s, a);
    beside(s, r)
}

/// `a + b` rounded up.
pub fn add_up(a: f64, b: f64) -> f64 {
    add_dir(a, b).1
}

/// `a · b` rounded up.
pub fn mul_up(a: f64, b: f64) -> f64 {
    mul_dir(a, b).1
}

/// `a / b` rounded up (`b ≠ 0`).
pub fn div_up(a: f64, b: f64) -> f64 {
    div_dir(a, b).1
}

/// `a · b` rounded down.
pub fn mul_down(a: f64, b: f64) -> f64 {
    mul_dir(a, b).0
}

/// `√a` rounded down, for `a ≥ 0`.
pub fn sqrt_down(a: f64) -> f64 {
    sqrt_dir(a).0
}

/// `√a` rounded up, for `a ≥ 0`.
pub fn sqrt_up(a: f64) -> f64 {
    sqrt_dir(a).1
}

impl Interval {
    /// `[lo, hi]`; panics unless `lo ≤ hi`.
    pub fn new(lo: f64, hi: f64) -> Interval {
        assert!(lo <= hi, "s2l2-codegen: empty interval [{lo}, {hi}]");
        Interval { lo, hi }
    }

    /// `[x, x]`.
    pub fn point(x: f64) -> Interval {
        Interval { lo: x, hi: x }
    }

    /// Whether both ends are finite.
    pub fn is_finite(self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }

    /// `max |x|` over the interval.
    pub fn mag(self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// `min |x|` over the interval (0 when it contains 0).
    pub fn mig(self) -> f64 {
        if self.lo <= 0.0 && self.hi >= 0.0 {
            0.0
        } else {
            self.lo.abs().min(self.hi.abs())
        }
    }

    /// Whether 0 is in the interval.
    pub fn contains_zero(self) -> bool {
        self.lo <= 0.0 && self.hi >= 0.0
    }

    /// `{x + y}`.
    pub fn plus(self, o: Interval) -> Interval {
        Interval::new(add_dir(self.lo, o.lo).0, add_dir(self.hi, o.hi).1)
    }

    /// `{x − y}`.
    pub fn minus(self, o: Interval) -> Interval {
        Interval::new(add_dir(self.lo, -o.hi).0, add_dir(self.hi, -o.lo).1)
    }

    /// `{−x}` (exact).
    pub fn negate(self) -> Interval {
        Interval {
            lo: -self.hi,
            hi: -self.lo,
        }
    }

    /// `{x · y}`.
    pub fn times(self, o: Interval) -> Interval {
        let p = [
            mul_dir(self.lo, o.lo),
            mul_dir(self.lo, o.hi),
            mul_dir(self.hi, o.lo),
            mul_dir(self.hi, o.hi),
        ];
        let lo = p.iter().map(|x| x.0).fold(f64::INFINITY, f64::min);
        let hi = p.iter().map(|x| x.1).fold(f64::NEG_INFINITY, f64::max);
        Interval::new(lo, hi)
    }

    /// `{x²}` (tighter than `mul` with itself).
    pub fn sqr(self) -> Interval {
        let (m, n) = (self.mig(), self.mag());
        Interval::new(mul_dir(m, m).0, mul_dir(n, n).1)
    }

    /// `{1 / x}`, `None` when the interval contains 0.
    pub fn recip(self) -> Option<Interval> {
        (!self.contains_zero())
            .then(|| Interval::new(div_dir(1.0, self.hi).0, div_dir(1.0, self.lo).1))
    }

    /// `{√x}`, `None` when the interval has negative numbers.
    pub fn sqrt(self) -> Option<Interval> {
        (self.lo >= 0.0).then(|| Interval::new(sqrt_down(self.lo), sqrt_up(self.hi)))
    }

    /// `[lo − e, hi + e]` for `e ≥ 0`.
    pub fn widen(self, e: f64) -> Interval {
        if e == 0.0 {
            self
        } else {
            Interval::new(add_dir(self.lo, -e).0, add_dir(self.hi, e).1)
        }
    }

    /// The intersection, `None` when empty.
    pub fn intersect(self, o: Interval) -> Option<Interval> {
        let (lo, hi) = (self.lo.max(o.lo), self.hi.min(o.hi));
        (lo <= hi).then_some(Interval { lo, hi })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outward_rounding_contains_the_exact_result() {
        // 0.1 + 0.2 is not exact in f64: the exact sum of the two f64 numbers,
        // 0.3000000000000000166…, rounds up to 0.30000000000000004, so the ends
        // are that and the f64 below it.
        let s = Interval::point(0.1).plus(Interval::point(0.2));
        assert_eq!(s.hi, 0.30000000000000004);
        assert_eq!(s.lo, 0.30000000000000004f64.next_down());
        let p = Interval::new(-1.0, 2.0).times(Interval::new(-3.0, 0.5));
        assert!(p.lo <= -6.0 && p.hi >= 3.0 && p.lo > -6.01 && p.hi < 3.01);
        assert_eq!(Interval::new(-1.0, 2.0).sqr().lo, 0.0);
        assert!(Interval::new(-2.0, -1.0).sqr().lo <= 1.0);
        assert!(Interval::new(-1.0, 1.0).recip().is_none());
        let r = Interval::new(2.0, 4.0).recip().unwrap();
        assert!(r.lo <= 0.25 && r.hi >= 0.5);
        assert_eq!(Interval::new(0.0, 1.0).mig(), 0.0);
        assert_eq!(Interval::new(-3.0, -1.0).mig(), 1.0);
        assert_eq!(mul_up(0.0, 1.0), 0.0);
        // (1/3 in f64)·3 = 1 − 2⁻⁵⁴ rounds up to 1: the upward bound is 1.
        assert_eq!(mul_up(1.0 / 3.0, 3.0), 1.0);
        assert_eq!(mul_down(1.0 / 3.0, 3.0), 1.0f64.next_down());
        // Exact ends stay exact.
        assert_eq!(Interval::new(-1.0, 1.0).sqr(), Interval::new(0.0, 1.0));
        assert_eq!(
            Interval::new(0.5, 1.0).times(Interval::new(0.5, 1.0)).hi,
            1.0
        );
        assert!(div_up(1.0, 3.0) > 1.0 / 3.0 && div_up(1.0, 3.0) == (1.0f64 / 3.0).next_up());
        assert_eq!(div_up(1.0, 4.0), 0.25);
        assert_eq!(add_up(0.1, 0.2), 0.30000000000000004);
        assert_eq!(sqrt_up(4.0), 2.0);
        // RN(√2) = 1.4142135623730951 is above √2.
        assert_eq!(sqrt_up(2.0), std::f64::consts::SQRT_2);
        assert_eq!(sqrt_down(2.0), std::f64::consts::SQRT_2.next_down());
        assert!(Interval::new(0.0, 1.0)
            .intersect(Interval::new(2.0, 3.0))
            .is_none());
    }
}
