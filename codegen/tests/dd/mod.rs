//! A reference evaluation of a program in double-double arithmetic (~106-bit
//! significands, error-free transforms with `fma`) on the exact constants (their
//! 36-digit expansions, `exact::decimal::literal`): the exact program's value at
//! a floating-point input to about 1e-30 relative, far below the rounding errors
//! it measures. Not rigorous (a reference, as the 50-digit oracle is); independent
//! of `s2l2_codegen::bound`.

use s2l2_codegen::bound::constant::floor_scaled;
use s2l2_codegen::emit::exact_decimal;
use s2l2_codegen::exact::decimal;
use s2l2_codegen::ir::{Const, Node, Program};

/// `hi + lo` with `|lo| ≤ ulp(hi)/2`.
#[derive(Clone, Copy, Debug)]
pub struct Dd {
    hi: f64,
    lo: f64,
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bp = s - a;
    (s, (a - (s - bp)) + (b - bp))
}

fn norm(hi: f64, lo: f64) -> Dd {
    let (h, l) = two_sum(hi, lo);
    Dd { hi: h, lo: l }
}

impl Dd {
    fn of(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }

    /// The nearest `f64`.
    pub fn value(self) -> f64 {
        self.hi + self.lo
    }

    fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        norm(s, e + self.lo + o.lo)
    }

    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    fn mul(self, o: Dd) -> Dd {
        let p = self.hi * o.hi;
        let e = self.hi.mul_add(o.hi, -p);
        norm(p, e + self.hi * o.lo + self.lo * o.hi)
    }

    fn recip(self) -> Dd {
        // One Newton step from the f64 reciprocal: y + y(1 − x·y).
        let y = Dd::of(1.0 / self.hi);
        let r = Dd::of(1.0).add(self.mul(y).neg());
        y.add(y.mul(r))
    }

    fn sqrt(self) -> Dd {
        if self.hi <= 0.0 {
            return Dd::of(self.hi.sqrt());
        }
        let s = Dd::of(self.hi.sqrt());
        let r = self.add(s.mul(s).neg());
        s.add(Dd::of(r.hi / (2.0 * s.hi)))
    }
}

/// π/2 = P1 + P2 + P3 + O(10⁻⁴⁹) (each the nearest `f64` to what is left).
const PIO2: [f64; 3] = [
    f64::from_bits(0x3FF9_21FB_5444_2D18),
    f64::from_bits(0x3C91_A626_3314_5C07),
    f64::from_bits(0xB91F_1976_B7ED_8FBC),
];

impl Dd {
    /// `x · k` for an integer-valued `k` (exact: two-product).
    fn times_int(x: f64, k: f64) -> Dd {
        let p = x * k;
        Dd {
            hi: p,
            lo: x.mul_add(k, -p),
        }
    }

    fn div_int(self, k: f64) -> Dd {
        self.mul(Dd::of(k).recip())
    }
}

/// `(sin x, cos x)` in double-double for |x| ≤ 2²⁰: `x − k·π/2` with π/2 to
/// ~160 bits (each `k·Pᵢ` exact), then the Taylor series to degree 29/28 on
/// |r| ≤ π/4 (remainder < 10⁻³⁵).
pub fn sin_cos(x: f64) -> (Dd, Dd) {
    assert!(x.abs() <= 1_048_576.0, "{x}");
    let k = (x / PIO2[0]).round();
    let mut r = Dd::of(x);
    for p in PIO2 {
        r = r.add(Dd::times_int(p, k).neg());
    }
    let r2 = r.mul(r);
    let (mut s, mut ts) = (r, r);
    let (mut c, mut tc) = (Dd::of(1.0), Dd::of(1.0));
    for n in 1..=14 {
        let (a, b) = ((2 * n - 1) as f64, (2 * n) as f64);
        tc = tc.mul(r2).div_int(a * b).neg();
        ts = ts.mul(r2).div_int(b * (b + 1.0)).neg();
        c = c.add(tc);
        s = s.add(ts);
    }
    match (k as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, s.neg()),
        2 => (s.neg(), c.neg()),
        _ => (c.neg(), s),
    }
}

/// The exact constant `c·√b/√π^j` in double-double.
pub fn constant(c: &Const) -> Dd {
    let lit = decimal::literal(c.c, c.b, c.inv_sqrt_pi as u32, 36);
    if lit == "0.0" {
        return Dd::of(0.0);
    }
    let hi: f64 = lit.parse().unwrap();
    let (mant, exp) = lit.split_once('e').unwrap();
    let exp: i64 = exp.parse().unwrap();
    let digits: String = mant.chars().filter(|c| c.is_ascii_digit()).collect();
    let t = exp - (digits.len() as i64 - 1);
    let d: i128 = digits.parse().unwrap();
    // |k| − |hi| ≈ (d − ⌊|hi|/10^t⌋) · 10^t (to one unit: ~1e-35 relative).
    let n = floor_scaled(&exact_decimal(hi), (-t) as usize) as i128;
    let res = (d - n) as f64 * 10f64.powi(t as i32);
    let sign = if hi < 0.0 { -1.0 } else { 1.0 };
    norm(hi, sign * res)
}

/// A program ready for evaluation: its live nodes and its constants in
/// double-double (computed once: the decimal expansions are slow).
pub struct Exact<'a> {
    p: &'a Program,
    live: Vec<bool>,
    consts: Vec<Dd>,
}

impl<'a> Exact<'a> {
    /// Prepares `p`.
    pub fn new(p: &'a Program) -> Exact<'a> {
        let live = p.live();
        let consts = p
            .nodes
            .iter()
            .zip(&live)
            .map(|(n, &l)| match n {
                Node::Const(c) if l => constant(c),
                _ => Dd::of(0.0),
            })
            .collect();
        Exact { p, live, consts }
    }

    /// The exact program's outputs at `inputs`, in double-double.
    pub fn eval(&self, inputs: &[f64]) -> Vec<Dd> {
        let mut v = vec![Dd::of(0.0); self.p.nodes.len()];
        // The cosine of each `sin_cos` node (its sine is in `v`).
        let mut cs = v.clone();
        for (i, n) in self.p.nodes.iter().enumerate() {
            if !self.live[i] {
                continue;
            }
            v[i] = match *n {
                Node::Input(k) => Dd::of(inputs[k]),
                Node::Const(_) => self.consts[i],
                Node::Add(a, b) => v[a].add(v[b]),
                Node::Sub(a, b) => v[a].add(v[b].neg()),
                Node::Mul(a, b) => v[a].mul(v[b]),
                Node::Neg(a) => v[a].neg(),
                Node::Recip(a) => v[a].recip(),
                Node::Sqrt(a) => v[a].sqrt(),
                // The exact argument: x, or x/2 (exact in f64 but below the
                // normal range, where it is negligible here).
                Node::SinCos { input, half } => {
                    let x = if half {
                        inputs[input] * 0.5
                    } else {
                        inputs[input]
                    };
                    let (s, c) = sin_cos(x);
                    cs[i] = c;
                    s
                }
                Node::Sin(a) => v[a],
                Node::Cos(a) => cs[a],
            };
        }
        self.p.outputs.iter().map(|&o| v[o]).collect()
    }
}

/// `|a − b|` of two double-doubles, `a = hi + lo` given by its parts.
#[allow(dead_code)] // only codegen/tests/bounds.rs's reference check
pub fn distance(hi: f64, lo: f64, b: Dd) -> f64 {
    norm(hi, lo).add(b.neg()).value().abs()
}

/// `|computed − reference| / unit` through `accuracy::err` (NaN-proof: a NaN or
/// an infinity computed is an infinite error), the difference in double-double.
pub fn error(computed: f64, reference: Dd, unit: f64) -> f64 {
    let d = Dd::of(computed).add(reference.neg()).value();
    s2l2_codegen::accuracy::err(d, 0.0, unit)
}
