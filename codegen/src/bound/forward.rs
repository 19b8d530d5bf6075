//! Forward rounding-error analysis of a straight-line program over one box of
//! inputs. For every live node it computes an interval `V` that contains the
//! node's exact value (the program in real arithmetic on the exact constants)
//! and a bound `E ≥ |r − e|` of the distance between the rounded value `r` (the
//! emitted program, every `+ − × ÷ √` rounded to nearest, no FMA, constants as
//! emitted) and the exact one `e`; so `r ∈ R = V ± E`. With `x` the exact result
//! of the operation on the rounded operands and `ρ` its rounding error
//! ([`Model::rounding`] of `max |x|` over the box):
//!
//! * `a ± b`: `E = E_a + E_b + ρ`; `ρ = 0` for `a + a` and where Sterbenz's lemma
//!   makes the difference exact;
//! * `a · b`: `E = |a|E_b + |b|E_a + E_aE_b + ρ` (`|a| = max |V_a|`); `ρ = 0` for a
//!   product by an exact `±2^k`, `k ≥ 0` (`≤ η` for `k < 0`);
//! * `1/a`: `E = E_a / (min |R_a| · min |V_a|) + ρ` (0 ∉ `R_a`);
//! * `√a`: `E = min(√E_a, E_a / (√min R_a + √min V_a)) + ρ` (`R_a ≥ 0`);
//! * `−a`: exact. Inputs are exact; constants carry their own rounding error.
//! * `sin`, `cos` of `x` (or of `x · 0.5`, exact but below the normal range,
//!   where it is within `η`): `V` the rigorous enclosure of [`trig`] at the exact
//!   argument, `E = E_arg + k · ulp` of the largest exact result at the rounded
//!   argument, `k` the model's `sin_cos` ulps ([`Model::sin_cos`]; proved for
//!   f32, assumed for f64).
//!
//! A node of known exact range (a domain's `Σ xᵢ²`, the perspective frame's
//! `|u × ω|²` in one piece) is intersected with it, and each computed `c` whose
//! square it sums with others is capped at `|c| ≤ √hi`; a box whose enclosure of
//! `c` misses the cap holds no point of the domain ([`Fail::Outside`]).
//!
//! The rounded values' ranges `R` are tracked too (`V ± E` intersected with the
//! rounding of the operation's range on the rounded operands; rounding is
//! monotone), and `ρ` is taken over them.
//!
//! All of it in outward-rounded `f64` ([`super::interval`]).

use super::constant::{self, Constant};
use super::interval::{add_up, div_up, mul_down, mul_up, sqrt_down, sqrt_up, Interval};
use super::model::{Model, Op};
use super::trig;
use crate::ir::{Id, Node, Program};
use crate::Precision;

/// A node's enclosure: exact value in `v`, rounded value in `r` and within `e`
/// of the exact one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Contains the exact value.
    pub v: Interval,
    /// `≥ |rounded − exact|`.
    pub e: f64,
    /// Contains the rounded value: `V ± E`, intersected with the rounding of
    /// the enclosure of the operation on the rounded operands (rounding is
    /// monotone).
    pub r: Interval,
}

/// Why a box has no bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fail {
    /// A value may overflow the precision.
    Overflow(Id),
    /// A divisor's enclosure contains 0.
    ZeroDivisor(Id),
    /// A square root's argument may be negative.
    NegativeSqrt(Id),
    /// A `sin`/`cos` of something other than a `sin_cos` node.
    Trig(Id),
    /// The box holds no point of the domain: a node's enclosure misses the
    /// range its cap allows (not an error: the box needs no bound).
    Outside(Id),
}

/// The analysis of one program in one precision (constants analyzed once).
pub struct Forward<'a> {
    program: &'a Program,
    order: Vec<Id>,
    consts: Vec<Option<Constant>>,
    /// Exponent `k` of the constants that are exactly `±2^k` (error 0).
    pow2: Vec<Option<i32>>,
    model: Model,
    /// Whether the precision is f32 (else f64).
    f32: bool,
    /// Nodes whose exact values are known to lie in intervals (the domain's
    /// sums of squares: the norm, the distance from a singular axis).
    known: Vec<(Id, Interval)>,
    /// `|c| ≤ cap` for the computed nodes `c` whose squares sum to a known node
    /// (`Σ cᵢ² ≤ hi` gives `|cᵢ| ≤ √hi`: the perspective frame's `u × ω`
    /// components, from `|u × ω|²`); inputs are left to the boxes.
    caps: Vec<Option<f64>>,
}

/// `k` if `x = ±2^k`.
fn power_of_two(x: f64) -> Option<i32> {
    let a = x.abs();
    (a.is_normal() && a.to_bits() & ((1u64 << 52) - 1) == 0)
        .then(|| ((a.to_bits() >> 52) as i32) - 1023)
}

/// The number of squares in a node that is a sum of squares of inputs (`x·x`,
/// `a + b`); `None` for any other node.
fn input_squares(p: &Program, id: Id) -> Option<usize> {
    let terms = p.squared_terms(id)?;
    let inputs = terms.iter().all(|&t| matches!(p.nodes[t], Node::Input(_)));
    inputs.then_some(terms.len())
}

impl<'a> Forward<'a> {
    /// Prepares the analysis; `known` states nodes' exact ranges (intersected
    /// with their computed enclosures).
    pub fn new(program: &'a Program, p: Precision, known: Vec<(Id, Interval)>) -> Forward<'a> {
        let live = program.live();
        let order: Vec<Id> = (0..program.nodes.len()).filter(|&i| live[i]).collect();
        let mut consts = vec![None; program.nodes.len()];
        let mut pow2 = vec![None; program.nodes.len()];
        for &i in &order {
            if let Node::Const(c) = &program.nodes[i] {
                let k = constant::analyze(c, p);
                if k.error == 0.0 {
                    pow2[i] = power_of_two(k.value);
                }
                consts[i] = Some(k);
            }
        }
        let mut caps: Vec<Option<f64>> = vec![None; program.nodes.len()];
        for &(id, range) in &known {
            let Some(terms) = program.squared_terms(id) else {
                continue;
            };
            for c in terms {
                if !matches!(program.nodes[c], Node::Input(_)) {
                    let cap = sqrt_up(range.hi.max(0.0));
                    caps[c] = Some(caps[c].map_or(cap, |x: f64| x.min(cap)));
                }
            }
        }
        Forward {
            program,
            order,
            consts,
            pow2,
            model: Model::of(p),
            f32: p == Precision::F32,
            known,
            caps,
        }
    }

    /// The rounding error of a result whose exact value (on the rounded
    /// operands) lies in `x`.
    fn rho(&self, id: Id, x: Interval, op: Op) -> Result<f64, Fail> {
        self.model.rounding(x.mag(), op).ok_or(Fail::Overflow(id))
    }

    /// Round to nearest in the precision (of an `f64` bound).
    fn rn(&self, x: f64) -> f64 {
        if self.f32 {
            x as f32 as f64
        } else {
            x
        }
    }

    /// The state of a rounded operation: exact value in `v`, rounded value
    /// within `e` of it, operation on the rounded operands in `x`.
    fn state(&self, v: Interval, e: f64, x: Interval) -> State {
        let r = Interval::new(self.rn(x.lo), self.rn(x.hi));
        let w = v.widen(e);
        State {
            v,
            e,
            r: r.intersect(w).unwrap_or(w),
        }
    }

    /// Runs the analysis on a box (`inputs` in the program's input order);
    /// `states` is overwritten, one per node (dead nodes keep `[0, 0] ± 0`).
    pub fn run(&self, inputs: &[Interval], states: &mut Vec<State>) -> Result<(), Fail> {
        let zero = State {
            v: Interval::point(0.0),
            e: 0.0,
            r: Interval::point(0.0),
        };
        states.clear();
        states.resize(self.program.nodes.len(), zero);
        for &i in &self.order {
            let s = match self.program.nodes[i] {
                Node::Input(k) => State {
                    v: inputs[k],
                    e: 0.0,
                    r: inputs[k],
                },
                Node::Const(_) => {
                    let c = self.consts[i].expect("analyzed");
                    State {
                        v: c.exact,
                        e: c.error,
                        r: Interval::point(c.value),
                    }
                }
                Node::Add(a, b) | Node::Sub(a, b) => {
                    let add = matches!(self.program.nodes[i], Node::Add(..));
                    let (sa, sb) = (states[a], states[b]);
                    let (ra, rb) = (sa.r, sb.r);
                    let (v, x) = if add {
                        (sa.v.plus(sb.v), ra.plus(rb))
                    } else {
                        (sa.v.minus(sb.v), ra.minus(rb))
                    };
                    // Sterbenz: y/2 ≤ x ≤ 2y (same sign) makes x − y exact.
                    let other = if add { rb.negate() } else { rb };
                    let sterbenz = |p: Interval, q: Interval| {
                        p.lo > 0.0 && q.lo > 0.0 && q.hi <= 2.0 * p.lo && p.hi <= 2.0 * q.lo
                    };
                    let exact = (add && a == b)
                        || sterbenz(ra, other)
                        || sterbenz(ra.negate(), other.negate());
                    let rho = if exact {
                        self.model
                            .rounding(x.mag(), Op::Sum)
                            .ok_or(Fail::Overflow(i))?;
                        0.0
                    } else {
                        self.rho(i, x, Op::Sum)?
                    };
                    self.state(v, add_up(add_up(sa.e, sb.e), rho), x)
                }
                Node::Mul(a, b) => {
                    let (sa, sb) = (states[a], states[b]);
                    let v = if a == b { sa.v.sqr() } else { sa.v.times(sb.v) };
                    let x = if a == b { sa.r.sqr() } else { sa.r.times(sb.r) };
                    let prop = add_up(
                        add_up(mul_up(sa.v.mag(), sb.e), mul_up(sb.v.mag(), sa.e)),
                        mul_up(sa.e, sb.e),
                    );
                    let rho = match self.pow2[a].or(self.pow2[b]) {
                        Some(k) => {
                            self.model
                                .rounding(x.mag(), Op::Sum)
                                .ok_or(Fail::Overflow(i))?;
                            if k >= 0 {
                                0.0
                            } else {
                                self.model.eta
                            }
                        }
                        None => self.rho(i, x, Op::Product)?,
                    };
                    self.state(v, add_up(prop, rho), x)
                }
                Node::Neg(a) => State {
                    v: states[a].v.negate(),
                    e: states[a].e,
                    r: states[a].r.negate(),
                },
                Node::Recip(a) => {
                    let sa = states[a];
                    let ra = sa.r;
                    let v = sa.v.recip().ok_or(Fail::ZeroDivisor(i))?;
                    let x = ra.recip().ok_or(Fail::ZeroDivisor(i))?;
                    let prop = div_up(sa.e, mul_down(ra.mig(), sa.v.mig()));
                    self.state(v, add_up(prop, self.rho(i, x, Op::Product)?), x)
                }
                Node::Sqrt(a) => {
                    let sa = states[a];
                    let ra = sa.r;
                    let v = sa.v.sqrt().ok_or(Fail::NegativeSqrt(i))?;
                    let x = ra.sqrt().ok_or(Fail::NegativeSqrt(i))?;
                    let den = (sqrt_down(ra.lo) + sqrt_down(sa.v.lo)).next_down();
                    let mut prop = sqrt_up(sa.e);
                    if den > 0.0 {
                        prop = prop.min(div_up(sa.e, den));
                    }
                    self.state(v, add_up(prop, self.rho(i, x, Op::Sqrt)?), x)
                }
                Node::SinCos { input, half } => {
                    // The argument: the input, or its half (`x · 0.5`, exact
                    // unless subnormal: then within η).
                    let x = inputs[input];
                    if half {
                        let v = x.times(Interval::point(0.5));
                        State {
                            v,
                            e: self.model.eta,
                            r: v.widen(self.model.eta),
                        }
                    } else {
                        State { v: x, e: 0.0, r: x }
                    }
                }
                Node::Sin(a) | Node::Cos(a) => {
                    let arg = states[a];
                    if !matches!(self.program.nodes[a], Node::SinCos { .. }) {
                        return Err(Fail::Trig(i));
                    }
                    let sin = matches!(self.program.nodes[i], Node::Sin(_));
                    let pick = |(s, c): (Interval, Interval)| if sin { s } else { c };
                    // The exact value at the exact argument; the computed one is
                    // within the model's ulps of the exact value at the rounded
                    // argument, which is within `arg.e` of it (|sin'|, |cos'| ≤ 1).
                    let v = pick(trig::sin_cos(arg.v));
                    let at_rounded = pick(trig::sin_cos(arg.r));
                    let model = self.model.sin_cos(at_rounded.mag());
                    State {
                        v,
                        e: add_up(arg.e, model),
                        r: at_rounded.widen(model),
                    }
                }
            };
            let s = match self.caps[i] {
                // |c| ≤ cap on the domain: the exact value in [−cap, cap] (a box
                // that misses it holds no point of the domain), the rounded one
                // within `e` of it.
                Some(cap) => {
                    let v =
                        s.v.intersect(Interval::new(-cap, cap))
                            .ok_or(Fail::Outside(i))?;
                    let w = v.widen(s.e);
                    State {
                        v,
                        e: s.e,
                        r: s.r.intersect(w).unwrap_or(w),
                    }
                }
                None => s,
            };
            let s = match self.known.iter().find(|(k, _)| *k == i) {
                Some(&(_, range)) => {
                    // The stated range holds for the exact value (a hypothesis of
                    // the domain); the computed enclosure holds too.
                    let v = s.v.intersect(range).unwrap_or(range);
                    let w = v.widen(s.e);
                    let mut r = s.r.intersect(w).unwrap_or(w);
                    // A sum of n squares of inputs rounded: each of its 2n − 1
                    // roundings loses at most a factor (1 − u), or η below the
                    // normal range, so the rounded sum is at least
                    // (lo − n·η)(1 − u)^(2n − 1) — positive where the exact one
                    // is bounded away from 0 (however small against the box).
                    // (Squares of computed nodes carry their errors: only `V ± E`.)
                    if let Some(n) = input_squares(self.program, i) {
                        let n = n as f64;
                        let mut lo = range.lo - n * self.model.eta;
                        for _ in 0..(2.0 * n - 1.0) as usize {
                            lo = mul_down(lo, 1.0 - self.model.u);
                        }
                        if lo > r.lo {
                            r = Interval::new(lo.min(r.hi), r.hi);
                        }
                    }
                    State { v, e: s.e, r }
                }
                _ => s,
            };
            if !(s.v.is_finite() && s.e.is_finite() && s.r.is_finite()) {
                return Err(Fail::Overflow(i));
            }
            states[i] = s;
        }
        Ok(())
    }
}
