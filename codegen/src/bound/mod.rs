//! Rounding-error bounds computed by the generator: for a kernel program in a
//! precision, an upper bound `B_j` of `|y_j − Y_j|` per output `j` over the
//! form's input domain ([`domain`]), where `y` is the emitted program (every
//! `+ − × ÷ √` rounded to nearest-even, relative error `≤ u`, `u = 2⁻⁵³` or
//! `2⁻²⁴`, plus an absolute `η` for a product or quotient below the normal range;
//! no FMA; constants as emitted, each with its own rounding error) and `Y` the
//! same program in real arithmetic on the exact constants — which the kernel
//! proofs show equal to the exact kernel.
//!
//! Method: forward error analysis ([`forward`]) with interval enclosures of the
//! exact values, on a grid of boxes that covers the domain, contracted to its
//! norm constraint (q·q or ω·ω within 2⁻¹⁰ of 1) and subdivided adaptively
//! ([`refine`]); the bound is the largest over the final boxes. The bound arithmetic is outward-rounded `f64` (every endpoint and
//! every bound moved one ulp outward/upward after each operation), not exact
//! rationals: the `i128` rationals of [`crate::exact`] overflow within a few
//! products of 53-bit numbers. The Gappa scripts (`emit::gappa`) state the same
//! domain and claim these bounds where Gappa can prove them.

pub mod constant;
pub mod domain;
pub mod forward;
pub mod interval;
pub mod model;
pub mod refine;
pub mod table;
pub mod trig;

pub use domain::{supported, unbounded_reason, Domain};

use crate::kernels::KernelProgram;
use crate::Precision;
use forward::{Fail, Forward};

/// The subdivision's limits ([`refine`]): within 5% of the point target, at most
/// 30 bisections of an initial box and 8 000 box evaluations per entry (about
/// 0.1–0.8 s per entry in release; the bounds tighten slowly beyond).
pub const LIMITS: refine::Limits = refine::Limits {
    tol: 0.05,
    depth: 30,
    evals: 8_000,
};

/// The limits of the angle forms ([`domain::uses_sin_cos`]): [`LIMITS`] with
/// 32 000 evaluations (about 3.5 s per entry in release). Their boxes split
/// two or three angles over a whole period each, and the Euler forms' bounds
/// were still falling at 8 000 (sh2_euler f64: 33.6 ulps at 8 000, 23.4 at
/// 32 000, 17.9 at 128 000; sh2_theta_phi: 9.53 at each).
pub const ANGLE_LIMITS: refine::Limits = refine::Limits {
    evals: 32_000,
    ..LIMITS
};

/// The limits of the forms that keep off a singular axis
/// ([`domain::has_axis_floor`]): 48 bisections and 128 000 evaluations (about
/// 1 s per entry). Near the axis the boxes must be about as small as their
/// distance from it, down to 2⁻¹⁵: 30 bisections do not reach it.
pub const AXIS_LIMITS: refine::Limits = refine::Limits {
    tol: LIMITS.tol,
    depth: 48,
    evals: 128_000,
};

/// The limits [`compute`] uses for a form: per piece of the domain
/// ([`domain::pieces`]; the perspective frame's 32 pieces take [`LIMITS`] each).
pub fn limits(form: crate::Form) -> refine::Limits {
    if domain::uses_sin_cos(form) {
        ANGLE_LIMITS
    } else if domain::has_axis_floor(form) {
        AXIS_LIMITS
    } else {
        LIMITS
    }
}
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// The bounded entries ([`supported`]), in table order, each in f64 then f32: the
/// list that the bound tests and the Gappa certification walk.
pub fn entries() -> Result<Vec<(&'static KernelProgram, Precision)>, String> {
    let v = crate::verified()?;
    let mut out = Vec::new();
    for k in crate::Kernel::ALL {
        for &f in k.forms() {
            if supported(k, f) {
                let kp = v
                    .kernel(k, f)
                    .ok_or_else(|| format!("no kernel program {k:?} {f:?}"))?;
                out.push((kp, Precision::F64));
                out.push((kp, Precision::F32));
            }
        }
    }
    Ok(out)
}

/// The generator's bound of one kernel program in one precision.
#[derive(Clone, Debug, PartialEq)]
pub struct Bound {
    /// `≥ |y_j − Y_j|` over the domain, per output, absolute.
    pub abs: Vec<f64>,
    /// The boxes evaluated (initial grid and subdivision).
    pub boxes: usize,
    /// For a domain with a separation (the perspective frame), per output `K_j`
    /// with `|y_j − Y_j| ≤ K_j / |u × ω|` on the whole domain: the largest over
    /// the pieces `[lo, hi]` of `|u × ω|²` of the piece's bound times `√hi`
    /// (a point of the piece has `|u × ω| ≤ √hi`). Empty otherwise.
    pub scaled: Vec<f64>,
}

impl Bound {
    /// The largest bound over the outputs, in ulps of the output scale
    /// (`ε · scale`, ε = 2u: the unit of `docs/accuracy.md`).
    pub fn max_ulps(&self, kp: &KernelProgram, p: Precision) -> f64 {
        let unit = model::Model::of(p).eps * crate::accuracy::scale(kp.kernel);
        self.abs
            .iter()
            .fold(0.0, |m, &b| crate::accuracy::worst(m, b / unit))
    }
}

/// Computes the bound of a supported kernel program (see the module docs).
pub fn compute(kp: &KernelProgram, p: Precision) -> Result<Bound, String> {
    compute_with(kp, p, limits(kp.form))
}

/// [`compute`] with other subdivision limits.
pub fn compute_with(
    kp: &KernelProgram,
    p: Precision,
    limits: refine::Limits,
) -> Result<Bound, String> {
    let d = domain::of(kp).ok_or_else(|| {
        format!(
            "{}: no error-bound domain yet ({})",
            kp.fn_name(),
            unbounded_reason(kp.kernel, kp.form).unwrap_or_default()
        )
    })?;
    // The perspective frame's domain is analyzed in pieces of |u × ω|², one per
    // power of two (each with its own known range: see `domain::pieces`); the
    // bound is their largest.
    let sep = domain::separation_nodes(kp, &d);
    let base: Vec<_> = domain::known_nodes(kp, &d)
        .into_iter()
        .filter(|(i, _)| !sep.contains(i))
        .collect();
    let pieces = domain::pieces(&d);
    let n = kp.program.outputs.len();
    let (mut abs, mut boxes) = (vec![0.0f64; n], 0);
    let mut scaled = Vec::new();
    for piece in &pieces {
        let mut known = base.clone();
        if let Some(range) = piece {
            known.extend(sep.iter().map(|&i| (i, *range)));
        }
        let r = one_piece(kp, p, &d, known, limits)?;
        for (a, b) in abs.iter_mut().zip(&r.abs) {
            *a = crate::accuracy::worst(*a, *b);
        }
        if let Some(range) = piece {
            scaled.resize(n, 0.0);
            let root = interval::sqrt_up(range.hi);
            for (k, b) in scaled.iter_mut().zip(&r.abs) {
                *k = crate::accuracy::worst(*k, interval::mul_up(*b, root));
            }
        }
        boxes += r.evals;
    }
    Ok(Bound { abs, boxes, scaled })
}

/// The refinement of one piece of a domain (`known`: the nodes' exact ranges).
fn one_piece(
    kp: &KernelProgram,
    p: Precision,
    d: &Domain,
    known: Vec<(crate::ir::Id, interval::Interval)>,
    limits: refine::Limits,
) -> Result<refine::Refined, String> {
    let fwd = Forward::new(&kp.program, p, known);
    let r = refine::refine(&fwd, d, &kp.program.outputs, domain::boxes(d), limits).map_err(
        |(f, b)| {
            let (what, id) = match f {
                Fail::Overflow(i) => ("may overflow", i),
                Fail::ZeroDivisor(i) => ("divides by an enclosure of 0", i),
                Fail::NegativeSqrt(i) => ("takes the square root of a negative enclosure", i),
                Fail::Trig(i) => ("takes sin/cos of a node that is not a sin_cos", i),
                Fail::Outside(i) => ("leaves the domain (refine drops such boxes)", i),
            };
            format!(
                "{} {}: node {id} {what} on the box {b:?}",
                kp.fn_name(),
                p.name()
            )
        },
    )?;
    Ok(r)
}

/// [`compute`], once per kernel program of [`crate::verified`] and precision in a
/// process (keyed by function name: not for other builds of the same kernel); a
/// thread asking for an entry being computed waits for it.
pub fn cached(kp: &KernelProgram, p: Precision) -> Result<Bound, String> {
    type Cell = Arc<OnceLock<Result<Bound, String>>>;
    static CACHE: OnceLock<Mutex<HashMap<(String, Precision), Cell>>> = OnceLock::new();
    let cell = CACHE
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .entry((kp.fn_name(), p))
        .or_default()
        .clone();
    cell.get_or_init(|| compute(kp, p)).clone()
}

#[cfg(test)]
mod tests {
    use super::interval::Interval;
    use super::*;
    use crate::exact::Rational;
    use crate::ir::{Const, Program};

    /// `x·y + c` with `x, y ∈ [0.5, 1]` and `c = 1/3`: the bound is
    /// `ρ(x·y) + |c − k| + ρ(x·y + c)` = `2⁻⁵⁴ + 2⁻⁵⁴/3 + 2⁻⁵³` (binades [0.5, 1) and [1, 2)).
    #[test]
    fn a_small_program_by_hand() {
        let mut p = Program::new(&["x", "y"]);
        let (x, y) = (p.input(0), p.input(1));
        let xy = p.mul(x, y);
        let c = p.constant(Const {
            c: Rational::new(1, 3),
            b: 1,
            inv_sqrt_pi: false,
        });
        let s = p.add(xy, c);
        p.outputs.push(s);
        let f = Forward::new(&p, Precision::F64, Vec::new());
        let mut st = Vec::new();
        let b = [Interval::new(0.5, 1.0), Interval::new(0.5, 1.0)];
        f.run(&b, &mut st).unwrap();
        let want = 2f64.powi(-54) + 2f64.powi(-54) / 3.0 + 2f64.powi(-53);
        let got = st[s].e;
        assert!(
            got >= want && got < want * (1.0 + 1e-12),
            "{got:e} vs {want:e}"
        );
        // Doubling is exact: x + x has no rounding error of its own.
        let d = p.add(x, x);
        p.outputs.push(d);
        let f = Forward::new(&p, Precision::F64, Vec::new());
        f.run(&b, &mut st).unwrap();
        assert_eq!(st[d].e, 0.0);
    }

    /// `sin x` and `cos(x/2)` for x ∈ [0.5, 1]: sin x ∈ [0.479, 0.842] (binade
    /// [1/2, 1), ulp 2⁻⁵³), so its bound is the model's 1 ulp = 2⁻⁵³; cos(x/2) ∈
    /// [0.877, 0.969] adds `η` for the halving; both exact values enclosed.
    #[test]
    fn sin_cos_enters_with_the_model_error() {
        let mut p = Program::new(&["x"]);
        let sc = p.node(crate::ir::Node::SinCos {
            input: 0,
            half: false,
        });
        let s = p.node(crate::ir::Node::Sin(sc));
        let hc = p.node(crate::ir::Node::SinCos {
            input: 0,
            half: true,
        });
        let c = p.node(crate::ir::Node::Cos(hc));
        p.outputs.extend([s, c]);
        let f = Forward::new(&p, Precision::F64, Vec::new());
        let mut st = Vec::new();
        f.run(&[Interval::new(0.5, 1.0)], &mut st).unwrap();
        assert_eq!(st[s].e, 2f64.powi(-53));
        assert!(st[s].v.lo <= 0.5f64.sin() && 1f64.sin() <= st[s].v.hi);
        assert!(st[s].v.lo > 0.479 && st[s].v.hi < 0.8415);
        // 2⁻⁵³ + η, rounded up.
        assert_eq!(st[c].e, 2f64.powi(-53).next_up());
        assert!(st[c].v.lo <= 0.5f64.cos() && 0.25f64.cos() <= st[c].v.hi);
        // f32: 0.502 ulps of 2⁻²⁴.
        let f = Forward::new(&p, Precision::F32, Vec::new());
        f.run(&[Interval::new(0.5, 1.0)], &mut st).unwrap();
        assert!(st[s].e >= 0.502 * 2f64.powi(-24) && st[s].e < 0.5021 * 2f64.powi(-24));
    }

    #[test]
    fn a_reciprocal_of_an_enclosure_of_zero_fails() {
        let mut p = Program::new(&["x"]);
        let x = p.input(0);
        let r = p.node(crate::ir::Node::Recip(x));
        p.outputs.push(r);
        let f = Forward::new(&p, Precision::F32, Vec::new());
        let mut st = Vec::new();
        assert_eq!(
            f.run(&[Interval::new(-1.0, 1.0)], &mut st),
            Err(Fail::ZeroDivisor(r))
        );
        f.run(&[Interval::new(1.0, 2.0)], &mut st).unwrap();
        // 1/x on [1, 2]: only the rounding of a result in [0.5, 1] (1 exact), ≤ 2⁻²⁵.
        assert_eq!(st[r].e, 2f64.powi(-25));
    }
}
