//! Rigorous enclosures of `sin` and `cos` over an interval, for the exact values
//! of the angle forms' `sin_cos` nodes ([`super::forward`]): no platform `sin`
//! is trusted. A point `x` is reduced by `k·π/2` (`k` the nearest integer to
//! `x/(π/2)`) with π/2 enclosed between two adjacent `f64`s, and the reduced
//! interval (|r| ≤ π/4 + its width) goes through the Taylor series to degree
//! 25/24 in outward-rounded interval arithmetic, plus the Lagrange remainder
//! (< 1/27! resp. 1/26! for |r| ≤ 1). Over an interval `[a, b]` the enclosure is
//! the hull of the ends' and of every extremum (±1) whose critical point
//! `π/2 + jπ` (sin) or `jπ` (cos) may lie in it (tested on enclosures of the
//! critical points, so a near miss counts as a hit). Meant for the analysis's
//! boxes (|x| ≲ 8); valid, only wider, for any finite `x` up to 2⁵⁰.

use super::interval::Interval;

/// π/2 rounded down and up: adjacent `f64`s around it.
const PIO2_LO: f64 = f64::from_bits(0x3FF9_21FB_5444_2D18);
const PIO2_HI: f64 = f64::from_bits(0x3FF9_21FB_5444_2D19);
/// Terms of the series after the first (sin: `r³/3!` … `r²⁵/25!`).
const TERMS: u32 = 12;
/// Bounds of the remainders for |r| ≤ 1: `1/27! < 1e-28`, `1/26! < 1e-26`.
const SIN_REST: f64 = 1e-28;
const COS_REST: f64 = 1e-26;

fn pio2() -> Interval {
    Interval::new(PIO2_LO, PIO2_HI)
}

fn hull(a: Interval, b: Interval) -> Interval {
    Interval::new(a.lo.min(b.lo), a.hi.max(b.hi))
}

/// `(sin r, cos r)` for an interval `r` with |r| ≤ 1, by the Taylor series.
fn taylor(r: Interval) -> (Interval, Interval) {
    assert!(r.mag() <= 1.0, "reduced argument {r:?}");
    let r2 = r.sqr();
    let (mut s, mut ps) = (r, r);
    let (mut c, mut pc) = (Interval::point(1.0), Interval::point(1.0));
    for n in 1..=TERMS {
        let (k1, k2) = ((2 * n - 1) as f64, (2 * n) as f64);
        // pc = r^(2n)/(2n)!, ps = r^(2n+1)/(2n+1)!
        let dc = Interval::point(k1 * k2).recip().expect("non-zero");
        pc = pc.times(r2).times(dc);
        let ds = Interval::point(k2 * (k2 + 1.0)).recip().expect("non-zero");
        ps = ps.times(r2).times(ds);
        if n % 2 == 1 {
            c = c.minus(pc);
            s = s.minus(ps);
        } else {
            c = c.plus(pc);
            s = s.plus(ps);
        }
    }
    (s.widen(SIN_REST), c.widen(COS_REST))
}

/// `(sin x, cos x)` enclosed, for a finite `x` with |x| ≤ 2⁵⁰.
pub fn sin_cos_point(x: f64) -> (Interval, Interval) {
    assert!(x.is_finite() && x.abs() <= 2f64.powi(50), "{x}");
    let k = (x / PIO2_LO).round();
    let r = Interval::point(x).minus(Interval::point(k).times(pio2()));
    let (s, c) = taylor(r);
    match (k as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, s.negate()),
        2 => (s.negate(), c.negate()),
        _ => (c.negate(), s),
    }
}

/// Whether `(2j + odd)·π/2` may lie in `x` for some integer `j` of that parity
/// class, and its `(−1)^j` when it does: `(max hit?, min hit?)`.
fn extrema(x: Interval, odd: bool) -> (bool, bool) {
    let pi = std::f64::consts::PI;
    let (j0, j1) = ((x.lo / pi).floor() - 1.0, (x.hi / pi).ceil() + 1.0);
    let (mut max, mut min) = (false, false);
    let mut j = j0;
    while j <= j1 {
        let m = 2.0 * j + if odd { 1.0 } else { 0.0 };
        let crit = Interval::point(m).times(pio2());
        if crit.hi >= x.lo && crit.lo <= x.hi {
            if (j as i64).rem_euclid(2) == 0 {
                max = true;
            } else {
                min = true;
            }
        }
        j += 1.0;
    }
    (max, min)
}

/// `(sin, cos)` over an interval of angles: each contains the exact range.
pub fn sin_cos(x: Interval) -> (Interval, Interval) {
    let (sa, ca) = sin_cos_point(x.lo);
    let (sb, cb) = sin_cos_point(x.hi);
    let (mut s, mut c) = (hull(sa, sb), hull(ca, cb));
    let unit = Interval::new(-1.0, 1.0);
    for (v, odd) in [(&mut s, true), (&mut c, false)] {
        let (max, min) = extrema(x, odd);
        if max {
            v.hi = 1.0;
        }
        if min {
            v.lo = -1.0;
        }
        *v = v.intersect(unit).unwrap_or(unit);
    }
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contains(i: Interval, x: f64, slack: f64) -> bool {
        i.lo - slack <= x && x <= i.hi + slack
    }

    #[test]
    fn points_enclose_and_are_tight() {
        // π/2 = 1.5707963267948966192… lies between the adjacent ends
        // 1.5707963267948965579… (the correctly rounded FRAC_PI_2) and
        // 1.5707963267948967799….
        assert_eq!(PIO2_LO, std::f64::consts::FRAC_PI_2);
        assert_eq!(PIO2_HI, PIO2_LO.next_up());
        for i in -4000..=4000 {
            let x = i as f64 * 0.002_137;
            let (s, c) = sin_cos_point(x);
            // The platform's sin/cos are within an ulp or two of the exact values.
            assert!(
                contains(s, x.sin(), 4e-16) && contains(c, x.cos(), 4e-16),
                "{x}"
            );
            assert!(
                s.hi - s.lo < 1e-14 && c.hi - c.lo < 1e-14,
                "{x}: {s:?} {c:?}"
            );
        }
        // sin 0 = 0 exactly enclosed, and a known value to 30 digits:
        // sin(1) = 0.841470984807896506652502321630…
        let (s0, c0) = sin_cos_point(0.0);
        assert!(contains(s0, 0.0, 0.0) && contains(c0, 1.0, 0.0));
        let (s1, _) = sin_cos_point(1.0);
        assert!(s1.lo <= 0.841_470_984_807_896_5 && 0.841_470_984_807_896_6 <= s1.hi);
    }

    #[test]
    fn intervals_enclose_every_sample_and_their_extrema() {
        for (a, b) in [
            (-8.0, 8.0),
            (1.0, 2.0),
            (-0.25, 0.25),
            (3.0, 3.5),
            (6.0, 6.5),
            (-4.0, -1.5),
        ] {
            let (s, c) = sin_cos(Interval::new(a, b));
            for k in 0..=1000 {
                let x = a + (b - a) * k as f64 / 1000.0;
                assert!(
                    contains(s, x.sin(), 4e-16) && contains(c, x.cos(), 4e-16),
                    "{x}"
                );
            }
            // Not wider than the sampled range by more than a hair (the extrema
            // are attained where the interval holds a critical point).
            let (smin, smax) = (0..=1000)
                .map(|k| (a + (b - a) * k as f64 / 1000.0).sin())
                .fold((1.0f64, -1.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
            assert!(
                s.lo >= smin - 1e-5 && s.hi <= smax + 1e-5,
                "[{a}, {b}]: {s:?}"
            );
        }
        // [1, 2] holds π/2: sin reaches 1; cos is monotone there.
        let (s, c) = sin_cos(Interval::new(1.0, 2.0));
        assert_eq!(s.hi, 1.0);
        assert!(c.hi < 0.55 && c.lo < -0.41 && c.lo > -0.42);
    }
}
