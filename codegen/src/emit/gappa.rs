//! The Gappa printer: a kernel as a Gappa script that states, over a stated input
//! domain, `|y − Y| ≤ B` per output, where `y` is the emitted program with every
//! `+ − × ÷ √` rounded to nearest-even in the precision (`float<ieee_64,ne>` /
//! `float<ieee_32,ne>`, no FMA, negation exact, constants as their rounded values
//! as emitted) and `Y` is the same program in exact arithmetic on the exact
//! constants (each enclosed in a 36-digit interval: `1/√π` has no Gappa literal).
//!
//! Domains: those of [`crate::bound::domain`] (the generator's bounds hold on the
//! same sets): quaternion components in [−1, 1] with the exact q·q in
//! [1 − 2⁻¹⁰, 1 + 2⁻¹⁰]; frame-matrix entries, Stokes and S2L2 components in
//! [−1, 1]; directions in the box [−1, 1]² × [0, 1] (upper) or × [−1, 0] (Duff's
//! lower branch) with ω·ω in [1 − 2⁻¹⁰, 1 + 2⁻¹⁰]. In the angle forms each
//! `sin`/`cos` result of `sin_cos` is a free variable within the model's error
//! ([`crate::bound::model::sin_cos_ulps`] ulps of 1, plus `η` for a halved
//! angle) of its exact value, itself any number in [−1, 1] (no angle appears:
//! Gappa has no `sin`). The θφ/φθ fields and the geodesic lower branch keep
//! x² + y² ≥ 2⁻³⁰, split by a hint at every power of two; the lower branch's
//! divisor `s·(s + (1 − z)²)` enters through a rewriting hint that Gappa checks
//! (`factor_hints`). The perspective frame keeps |u × ω|² ≥ 2⁻³⁰, split
//! likewise.
//!
//! The claimed bound `B` of each output is the generator's ([`crate::bound`], as
//! committed in `codegen/bounds/generator.txt`, rounded up to a 12-bit mantissa)
//! where Gappa's own best bound (`in ?`, the committed `codegen/gappa/bounds.txt`)
//! plus a margin ([`GAPPA_SLACK`]) is not larger; where Gappa's own analysis is
//! looser than the generator's, Gappa cannot prove the generator's bound and the
//! script claims Gappa's plus the margin ([`Claimed`]; both are shown in
//! `docs/gappa.md`).

use super::{live_nodes, Access};
use crate::bound::interval::Interval;
use crate::derive::Form;
use crate::exact::decimal;
use crate::ir::{Const, Node};
use crate::kernels::{Kernel, KernelProgram};
use crate::Precision;
use std::collections::{BTreeMap, BTreeSet};

/// The committed bounds: `kernel form precision output bound` per line (`#` comments).
pub const BOUNDS: &str = include_str!("../../gappa/bounds.txt");

/// Whether a kernel form has a Gappa script (those with a domain in
/// [`crate::bound::domain`]: trig-free, no singular denominator in it).
pub fn supported(kernel: Kernel, form: Form) -> bool {
    crate::bound::supported(kernel, form)
}

/// What the script's goal claims about each output's error.
#[derive(Clone, Debug, PartialEq)]
pub enum Claim {
    /// `|y − Y| in ?`: Gappa finds (and prints) its best bound.
    Find,
    /// `|y − Y| <= B` with `B` the given Gappa numbers (`3b-54`), one per output.
    Bounds(Vec<String>),
}

/// Gappa's own committed bounds of a kernel form in a precision (`in ?`,
/// `codegen/gappa/bounds.txt`), in output order, as many as the file has (none for
/// an entry it lacks); malformed lines are skipped here and refused by [`committed`].
pub fn committed_entry(kernel: Kernel, form: Form, p: Precision) -> Vec<String> {
    entry_fields(kernel, form, p)
        .filter(|f| f.len() == 2)
        .map(|f| f[1].to_string())
        .collect()
}

/// The fields after `KERNEL FORM PRECISION` of an entry's lines in
/// `codegen/gappa/bounds.txt` (`OUTPUT BOUND`, or `scaled OUTPUT K`).
fn entry_fields(
    kernel: Kernel,
    form: Form,
    p: Precision,
) -> impl Iterator<Item = Vec<&'static str>> {
    BOUNDS
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| l.split_whitespace().collect::<Vec<&str>>())
        .filter(move |f| {
            f.len() >= 3 && f[0] == kernel.name() && f[1] == form.name() && f[2] == p.name()
        })
        .map(|f| f[3..].to_vec())
}

/// Gappa's own committed bounds of an entry (`in ?`, `codegen/gappa/bounds.txt`),
/// one per output, in output order.
pub fn committed(kp: &KernelProgram, p: Precision) -> Result<Vec<String>, String> {
    let mut n = 0;
    for line in BOUNDS.lines() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() == 6 && f[3] == "scaled" {
            value(f[5])?;
            continue;
        }
        if f.len() != 5 {
            return Err(format!("gappa/bounds.txt: bad line {line:?}"));
        }
        if f[0] == kp.kernel.name() && f[1] == kp.form.name() && f[2] == p.name() {
            let i: usize = f[3].parse().map_err(|_| format!("bad index in {line:?}"))?;
            if i != n {
                return Err(format!(
                    "gappa/bounds.txt: outputs out of order at {line:?}"
                ));
            }
            value(f[4])?;
            n += 1;
        }
    }
    if n != kp.program.outputs.len() {
        return Err(format!(
            "gappa/bounds.txt has {n} bounds for {} {} (expected {}): regenerate with \
             S2L2_WRITE_GAPPA=1 cargo test --release -p s2l2-codegen --test gappa -- --include-ignored",
            kp.fn_name(),
            p.name(),
            kp.program.outputs.len()
        ));
    }
    Ok(committed_entry(kp.kernel, kp.form, p))
}

/// The margin a claim keeps above Gappa's own committed bound: `2⁻⁵` (3%).
/// Gappa is not deterministic where it stops at its iteration limit (the
/// geodesic lower branch's nested splits print `maximum number of iterations
/// reached`): six runs of encode_geodesic_lower f32's output 9 found 1.0908e-4
/// three times and 1.1010e-4 three times, 0.9% apart. A claim at Gappa's own
/// bound, or a generator's bound barely above it, could then fail on the next
/// run.
pub const GAPPA_SLACK: f64 = 1.0 / 32.0;

/// The claim of one output: the generator's bound and Gappa's own.
#[derive(Clone, Debug, PartialEq)]
pub struct Claimed {
    /// The generator's bound ([`crate::bound`]) rounded up to a 12-bit mantissa.
    pub generator: (String, f64),
    /// Gappa's own best bound, committed (`codegen/gappa/bounds.txt`).
    pub gappa: (String, f64),
    /// `gappa` times `1 +` [`GAPPA_SLACK`], rounded up to a 12-bit mantissa:
    /// what a claim must be at least.
    pub margin: (String, f64),
}

impl Claimed {
    /// The claim of an output from the generator's bound (absolute) and Gappa's own
    /// (a Gappa number).
    pub fn new(generator: f64, gappa: &str) -> Result<Claimed, String> {
        let own = value(gappa)?;
        Ok(Claimed {
            generator: round_up(&dyadic(generator))?,
            gappa: (gappa.to_string(), own),
            margin: round_up(&dyadic(crate::bound::interval::mul_up(
                own,
                1.0 + GAPPA_SLACK,
            )))?,
        })
    }

    /// Whether the script claims the generator's bound (Gappa's own, with its
    /// margin, is not larger).
    pub fn claims_generator(&self) -> bool {
        self.generator.1 >= self.margin.1
    }

    /// The claimed bound: the generator's, or Gappa's (with its margin) where
    /// Gappa cannot prove it.
    pub fn claim(&self) -> &(String, f64) {
        if self.claims_generator() {
            &self.generator
        } else {
            &self.margin
        }
    }
}

/// The claims of an entry, one per output: the generator's committed bounds
/// (`codegen/bounds/generator.txt`, [`crate::bound::table`], kept equal to
/// [`crate::bound::compute`] by `s2l2-codegen --check`) against the committed
/// Gappa bounds.
pub fn claimed(kp: &KernelProgram, p: Precision) -> Result<Vec<Claimed>, String> {
    let ours = crate::bound::table::committed(kp.kernel, kp.form, p)?
        .ok_or_else(|| format!("{} has no error-bound domain", kp.fn_name()))?;
    let found = committed(kp, p)?;
    if ours.abs.len() != found.len() {
        return Err(format!(
            "{}: {} generator bounds for {} outputs: rerun `cargo run --release -p s2l2-codegen -- --write`",
            kp.fn_name(),
            ours.abs.len(),
            found.len()
        ));
    }
    ours.abs
        .iter()
        .zip(found)
        .map(|(&g, f)| Claimed::new(g, &f))
        .collect()
}

/// Gappa's own committed scaled bounds `K_j` of an entry (`|error| ≤ K_j / |u × ω|`,
/// the `scaled` lines of `codegen/gappa/bounds.txt`), in output order; none for
/// an entry without a separation.
pub fn committed_scaled(kernel: Kernel, form: Form, p: Precision) -> Vec<String> {
    entry_fields(kernel, form, p)
        .filter(|f| f.len() == 3 && f[0] == "scaled")
        .map(|f| f[2].to_string())
        .collect()
}

/// The claims of an entry's scaled bounds `K_j` (the perspective frame): the
/// generator's (the table's `scaled` lines) where Gappa's own is not larger, else
/// Gappa's; empty without a separation.
pub fn scaled_claimed(kp: &KernelProgram, p: Precision) -> Result<Vec<Claimed>, String> {
    let ours = crate::bound::table::committed(kp.kernel, kp.form, p)?
        .ok_or_else(|| format!("{} has no error-bound domain", kp.fn_name()))?;
    let found = committed_scaled(kp.kernel, kp.form, p);
    if ours.scaled.len() != found.len() {
        return Err(format!(
            "{}: {} scaled generator bounds, {} of Gappa's: rerun S2L2_WRITE_GAPPA=1 cargo test \
             --release -p s2l2-codegen --test gappa -- --include-ignored",
            kp.fn_name(),
            ours.scaled.len(),
            found.len()
        ));
    }
    ours.scaled
        .iter()
        .zip(found)
        .map(|(&g, f)| Claimed::new(g, &f))
        .collect()
}

/// The per-piece claims that certify the scaled bounds: on the piece
/// `|u × ω|² ∈ [lo, hi]` each output within `K_j / √hi` rounded down (then
/// within `K_j / |u × ω|` at every point of the piece), `K_j` the claim of
/// [`scaled_claimed`] (or, with `Find`, Gappa's own per piece).
pub fn piece_claims(
    kp: &KernelProgram,
    p: Precision,
    find: bool,
) -> Result<Vec<(Interval, Claim)>, String> {
    let d = crate::bound::domain::of(kp).ok_or("no domain")?;
    let claims = if find {
        Vec::new()
    } else {
        scaled_claimed(kp, p)?
    };
    Ok(crate::bound::domain::pieces(&d)
        .into_iter()
        .flatten()
        .map(|piece| {
            let claim = if find {
                Claim::Find
            } else {
                let root = crate::bound::interval::sqrt_up(piece.hi);
                Claim::Bounds(
                    claims
                        .iter()
                        .map(|c| dyadic((c.claim().1 / root).next_down().max(0.0)))
                        .collect(),
                )
            };
            (piece, claim)
        })
        .collect())
}

/// Gappa's own scaled bound of one output from its bounds on the pieces:
/// `max found_k · √hi_k`, enlarged by `2⁻²⁰` (so that the per-piece claims of
/// [`piece_claims`], rounded down, stay above what Gappa found) and rounded up
/// to a 12-bit mantissa.
pub fn scaled_from_pieces(found: &[(Interval, f64)]) -> Result<(String, f64), String> {
    use crate::bound::interval::{mul_up, sqrt_up};
    let k = found.iter().fold(0.0f64, |k, (piece, b)| {
        k.max(mul_up(mul_up(*b, sqrt_up(piece.hi)), 1.0 + 2f64.powi(-20)))
    });
    round_up(&dyadic(k))
}

/// The Gappa name of an input: `q0`, `cols1_2`, `theta`.
fn input_name(a: &Access) -> String {
    match a {
        Access::Scalar(n) => n.clone(),
        Access::Elem(n, i) => format!("{n}{i}"),
        Access::Elem2(n, i, j) => format!("{n}{i}_{j}"),
    }
}

/// A finite `f64` as an exact Gappa number `m b e` (`m · 2^e`).
pub fn dyadic(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let (m, e) = super::odd_dyadic(x);
    format!("{}{m}b{e}", if x < 0.0 { "-" } else { "" })
}

/// A rigorous 36-digit enclosure `[lo, hi]` of a constant's exact value: the
/// literal is truncated (`decimal::literal`), so the value lies within two units of
/// its last digit.
fn enclosure(c: &Const) -> (String, String) {
    let lit = decimal::literal(c.c, c.b, c.inv_sqrt_pi as u32, 36);
    if lit == "0.0" {
        return ("0".into(), "0".into());
    }
    let (mant, exp) = lit.split_once('e').expect("scientific literal");
    let exp: i64 = exp.parse().expect("exponent");
    let neg = mant.starts_with('-');
    let digits: String = mant.chars().filter(|c| c.is_ascii_digit()).collect();
    let unit_exp = exp - (digits.len() as i64 - 1);
    // |value| ∈ [digits − 2, digits + 2] · 10^unit_exp.
    let n: u128 = digits.parse().expect("digits");
    let (a, b) = (n - 2, n + 2);
    let t = |v: u128, s: &str| format!("{s}{v}e{unit_exp}");
    if neg {
        (t(b, "-"), t(a, "-"))
    } else {
        (t(a, ""), t(b, ""))
    }
}

/// A dyadic interval end as a Gappa number (`-1`, `0`, `1023b-10`).
fn end_text(x: f64) -> String {
    if x == x.trunc() && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        dyadic(x)
    }
}

/// The domain hypotheses of a kernel (over the inputs and the exact nodes `e…`),
/// with a one-line description: [`crate::bound::domain::of`], its norm
/// constraint on the program's own exact `Σ xᵢ²` node where it has one (q·q),
/// else on the expression.
pub(crate) fn domain(
    kp: &KernelProgram,
    access: &[Access],
    prefix: &str,
    piece: Option<Interval>,
) -> (Vec<String>, String) {
    let d = crate::bound::domain::of(kp).expect("supported");
    let mut hyps = Vec::new();
    for (k, (a, x)) in access.iter().zip(&d.inputs).enumerate() {
        // The angles enter only through `sin_cos` (its hypotheses, below).
        if d.angles.contains(&k) {
            continue;
        }
        hyps.push(format!(
            "{prefix}{} in [{}, {}]",
            input_name(a),
            end_text(x.lo),
            end_text(x.hi)
        ));
    }
    // `x0 * x0 + x1 * x1 + …` of the inputs, where the program has no such node.
    let squares = |vars: &[usize]| {
        vars.iter()
            .map(|&i| {
                let n = format!("{prefix}{}", input_name(&access[i]));
                format!("{n} * {n}")
            })
            .collect::<Vec<String>>()
            .join(" + ")
    };
    if let Some((vars, shell)) = &d.norm {
        let range = format!("[{}, {}]", end_text(shell.lo), end_text(shell.hi));
        match crate::bound::domain::norm_node(kp, &d) {
            Some(node) => hyps.push(format!("{prefix}e{node} in {range}")),
            None => hyps.push(format!("{} in {range}", squares(vars))),
        }
    }
    if let Some((vars, lo)) = &d.floor {
        let range = format!(
            "[{}, {}]",
            dyadic(*lo),
            d.norm
                .as_ref()
                .map_or("1".to_string(), |(_, s)| end_text(s.hi))
        );
        let nodes = crate::bound::domain::floor_nodes(kp, &d);
        if nodes.is_empty() {
            hyps.push(format!("{} in {range}", squares(vars)));
        }
        for node in nodes {
            hyps.push(format!("{prefix}e{node} in {range}"));
        }
    }
    if let Some((_, range)) = &d.separation {
        // The program computes |u × ω|² (checked when the domain is used); a
        // piece's script states the piece.
        let range = piece.as_ref().unwrap_or(range);
        for node in crate::bound::domain::separation_nodes(kp, &d) {
            hyps.push(format!(
                "{prefix}e{node} in [{}, {}]",
                dyadic(range.lo),
                dyadic(range.hi)
            ));
        }
    }
    (hyps, d.text)
}

/// Gappa's split hints: the exact `x² + y²` of a domain with a floor
/// (`x² + y² ≥ 2⁻³⁰`), or the perspective frame's `|u × ω|² ≥ 2⁻³⁰`, at every
/// power of two inside its range, so that each piece has a bounded ratio of
/// largest to smallest distance from the singular set (one box gives Gappa only
/// a useless bound near it), nested with the form's own splits
/// ([`split_terms`]); without either, each of the form's splits alone.
fn split_hints(kp: &KernelProgram, prefix: &str) -> Vec<String> {
    let terms = split_terms(kp.form, prefix);
    let Some(d) = crate::bound::domain::of(kp) else {
        return Vec::new();
    };
    // The nodes that keep off a singular set, with the ranges to split (a
    // floor's up to 1, where its ratio of largest to smallest distance from the
    // axis is small anyway).
    let mut pieces: Vec<(usize, Interval)> = Vec::new();
    if let Some((_, lo)) = &d.floor {
        let nodes = crate::bound::domain::floor_nodes(kp, &d);
        pieces.extend(nodes.into_iter().map(|i| (i, Interval::new(*lo, 1.0))));
    }
    if let Some((_, range)) = &d.separation {
        let nodes = crate::bound::domain::separation_nodes(kp, &d);
        pieces.extend(nodes.into_iter().map(|i| (i, *range)));
    }
    if pieces.is_empty() {
        return terms.into_iter().map(|t| format!("$ {t};")).collect();
    }
    pieces
        .into_iter()
        .map(|(i, range)| {
            let k0 = range.lo.log2().round() as i32;
            let points: Vec<String> = (k0 + 1..)
                .take_while(|&k| 2f64.powi(k) < range.hi)
                .map(|k| format!("1b{k}"))
                .collect();
            let mut t = vec![format!("{prefix}e{i} in ({})", points.join(", "))];
            t.extend(terms.iter().cloned());
            format!("$ {};", t.join(", "))
        })
        .collect()
}

/// The form's own bisections: `z` in 16 parts (the half-sphere direction forms;
/// 8 for the geodesic lower branch, nested in its 29 pieces of `x² + y²`),
/// `q0` and `q1` in 4 each (the quaternion forms). They tighten Gappa's own
/// bounds (encode_upper f64: 1.07e-13 to 3.1e-14; sh2_quaternion f64: 1.9e-14
/// to 1.3e-14; decode_geodesic_lower f64: 4.3e-13 with 4 parts, 3.4e-13 with
/// 8, 1.1e-12 with 16; measured once) at 2–4 times its run time; the
/// generator's subdivision is still far finer.
fn split_terms(form: Form, prefix: &str) -> Vec<String> {
    match form {
        Form::Upper | Form::DuffLower => vec![format!("{prefix}w2 in 16")],
        Form::GeodesicLower => vec![format!("{prefix}w2 in 8")],
        Form::Quaternion => vec![format!("{prefix}q0 in 4"), format!("{prefix}q1 in 4")],
        _ => Vec::new(),
    }
}

/// Gappa's rewriting hints for a domain with a floor: each factor of a divisor
/// (the operand of a reciprocal, through its products) that `x² + y²` divides
/// exactly, `e_n -> e_s * (Q)` with `e_s` the program's exact `x² + y²` and `Q`
/// the quotient as a polynomial in the inputs ([`Poly::div_sum_of_squares`]).
/// The geodesic lower branch divides by `q·q = s² + s(1 − z)² = s·(s + (1 − z)²)`:
/// with the hint Gappa bounds it below by `s` instead of `s²`. Gappa checks
/// that both sides are equal as polynomials and warns when it cannot
/// (`are not trivially equal`), which the certification refuses.
///
/// [`Poly::div_sum_of_squares`]: crate::exact::Poly::div_sum_of_squares
fn factor_hints(kp: &KernelProgram, access: &[Access], prefix: &str) -> Vec<String> {
    let Some(d) = crate::bound::domain::of(kp) else {
        return Vec::new();
    };
    let Some((vars, _)) = &d.floor else {
        return Vec::new();
    };
    let floor = crate::bound::domain::floor_nodes(kp, &d);
    let Some(&s) = floor.first() else {
        return Vec::new();
    };
    let prog = &kp.program;
    let var = |k: usize| crate::exact::Var::named(&prog.inputs[k]);
    let (vx, vy) = (var(vars[0]), var(vars[1]));
    let gappa_name: BTreeMap<&str, String> = prog
        .inputs
        .iter()
        .zip(access)
        .map(|(n, a)| (n.as_str(), format!("{prefix}{}", input_name(a))))
        .collect();
    let e_s = format!("{prefix}e{s}");
    let mut out = Vec::new();
    let mut seen = BTreeSet::new();
    for (_, n) in live_nodes(kp) {
        let Node::Recip(a) = *n else { continue };
        let mut stack = vec![a];
        while let Some(i) = stack.pop() {
            if !seen.insert(i) {
                continue;
            }
            if let Node::Mul(l, r) = prog.nodes[i] {
                stack.extend([l, r]);
                continue;
            }
            if floor.contains(&i) {
                continue;
            }
            let q = prog
                .polynomial(i)
                .and_then(|p| p.div_sum_of_squares(vx, vy));
            if let Some(q) = q.and_then(|q| in_powers(&q, (vx, vy), &e_s, &gappa_name)) {
                out.push(format!("{prefix}e{i} -> {e_s} * ({q});"));
            }
        }
    }
    out
}

/// A polynomial in powers of `s = x² + y²`, `s·(…) + R` with `s` the exact node
/// `e_s` (Gappa then keeps the quotient's `s` correlated with the divisor's,
/// which tightens its bounds: frame_geodesic_lower f64 1.7e-14 → 8.6e-15).
fn in_powers(
    p: &crate::exact::Poly,
    (x, y): (crate::exact::Var, crate::exact::Var),
    e_s: &str,
    names: &BTreeMap<&str, String>,
) -> Option<String> {
    let (q, r) = p.div_rem_sum_of_squares(x, y);
    if q.is_zero() {
        return gappa_poly(&r, names);
    }
    let head = match in_powers(&q, (x, y), e_s, names)?.as_str() {
        "1" => e_s.to_string(),
        inner => format!("{e_s} * ({inner})"),
    };
    Some(if r.is_zero() {
        head
    } else {
        format!("{head} + ({})", gappa_poly(&r, names)?)
    })
}

/// A polynomial in the inputs as a Gappa expression (`None` for a coefficient
/// that is not rational or a variable that is not an input).
fn gappa_poly(p: &crate::exact::Poly, names: &BTreeMap<&str, String>) -> Option<String> {
    let mut terms = Vec::new();
    for (m, c) in p.terms() {
        let r = c.as_rational()?;
        let mut factors = Vec::new();
        for (slot, &e) in m.iter().enumerate() {
            let name = names.get(crate::exact::Var(slot as u8).name());
            for _ in 0..e {
                factors.push(name?.clone());
            }
        }
        let (num, den) = (r.num(), r.den());
        let coeff = if den == 1 {
            format!("{}", num.abs())
        } else {
            format!("{}/{den}", num.abs())
        };
        let body = if factors.is_empty() {
            coeff
        } else if num.abs() == 1 && den == 1 {
            factors.join(" * ")
        } else {
            format!("{coeff} * {}", factors.join(" * "))
        };
        terms.push((num < 0, body));
    }
    let mut text = String::new();
    for (k, (neg, body)) in terms.into_iter().enumerate() {
        text.push_str(match (k, neg) {
            (0, false) => "",
            (0, true) => "-",
            (_, false) => " + ",
            (_, true) => " - ",
        });
        text.push_str(&body);
    }
    (!text.is_empty()).then_some(text)
}

/// The domain's description in a script of precision `p` (the angle forms add
/// their `sin_cos` model).
fn domain_text(kp: &KernelProgram, text: String, p: Precision) -> String {
    if crate::bound::domain::uses_sin_cos(kp.form) {
        format!("{text}; {}", crate::bound::domain::sin_cos_text(p))
    } else {
        text
    }
}

/// The rounded and exact names of the nodes: inputs by name, constants `c…`
/// (rounded) and `k…` (exact), others `r…` and `e…` (no aliases).
fn names(kp: &KernelProgram, access: &[Access], prefix: &str) -> (Vec<String>, Vec<String>) {
    let mut rn = vec![String::new(); kp.program.nodes.len()];
    let mut en = rn.clone();
    for (i, n) in live_nodes(kp) {
        (rn[i], en[i]) = match n {
            Node::Input(k) => {
                let x = format!("{prefix}{}", input_name(&access[*k]));
                (x.clone(), x)
            }
            Node::Const(_) => (format!("{prefix}c{i}"), format!("{prefix}k{i}")),
            _ => (format!("{prefix}r{i}"), format!("{prefix}e{i}")),
        };
    }
    (rn, en)
}

/// One kernel's definitions, hypotheses and goals (names prefixed by `prefix`).
fn kernel_parts(
    kp: &KernelProgram,
    p: Precision,
    claim: &Claim,
    prefix: &str,
    piece: Option<Interval>,
) -> (Vec<String>, Vec<String>, Vec<String>, String) {
    let access = super::input_access(kp);
    let (mut hyps, what) = domain(kp, &access, prefix, piece);
    let mut defs = Vec::new();
    let mut exact = Vec::new();
    let live = live_nodes(kp);
    let (rn, en) = names(kp, &access, prefix);
    let (r, e) = (|i: usize| rn[i].clone(), |i: usize| en[i].clone());
    for (i, n) in live {
        let (rounded, ex) = match *n {
            Node::Input(_) => continue,
            Node::Const(ref c) => {
                let (lo, hi) = enclosure(c);
                hyps.push(format!("{} in [{lo}, {hi}]", e(i)));
                defs.push(format!("{} = {};", r(i), dyadic(super::const_value(c, p))));
                continue;
            }
            Node::Add(a, b) => (
                format!("{} rnd= {} + {};", r(i), r(a), r(b)),
                format!("{} = {} + {};", e(i), e(a), e(b)),
            ),
            Node::Sub(a, b) => (
                format!("{} rnd= {} - {};", r(i), r(a), r(b)),
                format!("{} = {} - {};", e(i), e(a), e(b)),
            ),
            Node::Mul(a, b) => (
                format!("{} rnd= {} * {};", r(i), r(a), r(b)),
                format!("{} = {} * {};", e(i), e(a), e(b)),
            ),
            Node::Neg(a) => (
                format!("{} = -{};", r(i), r(a)),
                format!("{} = -{};", e(i), e(a)),
            ),
            Node::Recip(a) => (
                format!("{} rnd= 1 / {};", r(i), r(a)),
                format!("{} = 1 / {};", e(i), e(a)),
            ),
            Node::Sqrt(a) => (
                format!("{} rnd= sqrt({});", r(i), r(a)),
                format!("{} = sqrt({});", e(i), e(a)),
            ),
            // `sin_cos` has no Gappa operator: its rounded results are free
            // variables within the model's error of the exact ones, which lie in
            // [−1, 1] (the hypotheses; Gappa proves the rest of the program).
            Node::SinCos { .. } => continue,
            Node::Sin(a) | Node::Cos(a) => {
                let Node::SinCos { half, .. } = kp.program.nodes[a] else {
                    unreachable!("{}: sin/cos of a non-sin_cos node", kp.fn_name())
                };
                let m = crate::bound::model::Model::of(p);
                let mut err = m.sin_cos(1.0);
                if half {
                    err = crate::bound::interval::add_up(err, m.eta);
                }
                hyps.push(format!("{} in [-1, 1]", e(i)));
                hyps.push(format!(
                    "{} - {} in [-{}, {}]",
                    r(i),
                    e(i),
                    dyadic(err),
                    dyadic(err)
                ));
                continue;
            }
        };
        defs.push(rounded);
        exact.push(ex);
    }
    defs.push(String::new());
    defs.extend(exact);
    let goals = kp
        .program
        .outputs
        .iter()
        .enumerate()
        .map(|(j, &o)| {
            let bound = match claim {
                Claim::Find => "in ?".to_string(),
                Claim::Bounds(b) => format!("<= {}", b[j]),
            };
            format!("|{} - {}| {bound}", r(o), e(o))
        })
        .collect();
    (defs, hyps, goals, domain_text(kp, what, p))
}

/// The Gappa script of the given kernels (one proposition; with several kernels
/// their names are prefixed `f0_`, `f1_`, …).
pub fn script(
    header: &[String],
    kps: &[&KernelProgram],
    p: Precision,
    claims: &[Claim],
) -> Result<String, String> {
    script_with(header, kps, p, claims, None)
}

/// The Gappa script of one kernel on one piece of its separation
/// (`bound::domain::pieces`: `|u × ω|²` in `piece`, no split hint on it).
pub fn piece_script(
    kp: &KernelProgram,
    p: Precision,
    claim: &Claim,
    piece: Interval,
) -> Result<String, String> {
    script_with(&[], &[kp], p, std::slice::from_ref(claim), Some(piece))
}

fn script_with(
    header: &[String],
    kps: &[&KernelProgram],
    p: Precision,
    claims: &[Claim],
    piece: Option<Interval>,
) -> Result<String, String> {
    for kp in kps {
        if !supported(kp.kernel, kp.form) {
            return Err(format!(
                "s2l2 emit --lang gappa: {} has no Gappa model yet ({})",
                kp.fn_name(),
                crate::bound::unbounded_reason(kp.kernel, kp.form).unwrap_or_default()
            ));
        }
    }
    let fmt = match p {
        Precision::F64 => "ieee_64",
        Precision::F32 => "ieee_32",
    };
    let mut out = String::new();
    for l in header {
        out.push_str(if l.is_empty() { "#" } else { "# " });
        out.push_str(l);
        out.push('\n');
    }
    out.push_str(&format!(
        "#\n# Gappa script: r* is the emitted program, every + - * / sqrt rounded to nearest-even in \
         {} (no FMA,\n# negation exact, constants the emitted rounded values); e* is the same program \
         in exact arithmetic on\n# the exact constants k* (36-digit enclosures). Check: `gappa FILE` \
         (exit 0: every claim proved).\n\n@rnd = float<{fmt}, ne>;\n",
        p.name()
    ));
    let (mut hyps, mut goals, mut hints) = (Vec::new(), Vec::new(), Vec::new());
    for (j, kp) in kps.iter().enumerate() {
        let prefix = if kps.len() == 1 {
            String::new()
        } else {
            format!("f{j}_")
        };
        let (defs, h, g, what) = kernel_parts(kp, p, &claims[j], &prefix, piece);
        out.push_str(&format!(
            "\n# {} ({}). Domain: {what}.\n",
            kp.fn_name(),
            p.name()
        ));
        for d in defs {
            out.push_str(&d);
            out.push('\n');
        }
        hyps.extend(h);
        goals.extend(g);
        hints.extend(
            split_hints(kp, &prefix)
                .into_iter()
                .filter(|_| piece.is_none()),
        );
        hints.extend(factor_hints(kp, &super::input_access(kp), &prefix));
    }
    out.push_str("\n{\n  ");
    out.push_str(&hyps.join("\n  /\\ "));
    out.push_str("\n  ->\n  ");
    out.push_str(&goals.join("\n  /\\ "));
    out.push_str("\n}\n");
    for h in hints {
        out.push_str(&h);
        out.push('\n');
    }
    Ok(out)
}

/// Parses Gappa's `Results:` lines (`|r1 - e1| in [0, 3b-54 {…}]`) as the goal's
/// left side (`|r1 - e1|`) and its upper end rounded up to a 12-bit mantissa,
/// `(text, value)`. Gappa prints a goal shared by several outputs once.
pub fn parse_found(stdout: &str) -> Result<BTreeMap<String, (String, f64)>, String> {
    let mut out = BTreeMap::new();
    for line in stdout.lines() {
        let line = line.trim();
        if !line.starts_with('|') {
            continue;
        }
        let (lhs, rest) = line
            .split_once(" in [")
            .ok_or_else(|| format!("gappa: unexpected result {line:?}"))?;
        let inner = rest
            .split_once(',')
            .map(|(_, r)| r.trim())
            .ok_or_else(|| format!("gappa: unexpected result {line:?}"))?;
        let hi = inner.split([' ', ']']).next().unwrap_or_default();
        out.insert(lhs.to_string(), round_up(hi)?);
    }
    Ok(out)
}

/// The goal's left side of each output, `|r7 - e7|`, in output order (as
/// [`script`] prints them for a single kernel).
pub fn goal_lhs(kp: &KernelProgram) -> Vec<String> {
    let (rn, en) = names(kp, &super::input_access(kp), "");
    kp.program
        .outputs
        .iter()
        .map(|&o| format!("|{} - {}|", rn[o], en[o]))
        .collect()
}

/// Splits a script of [`script`] into one script per goal, each with only the
/// definitions its goal and the hypotheses need (all hypotheses are kept, and the
/// rewriting hints about what is kept). Sound:
/// the conjunction holds when every part holds, and an unused definition changes
/// nothing; Gappa is much faster on the parts (it bounds every defined term).
pub fn split(script: &str) -> Vec<String> {
    let (head, prop) = script.split_once("\n{\n").expect("a proposition");
    let (prop, hints) = prop.split_once("\n}\n").expect("the proposition's end");
    let (hyps, goals) = prop.split_once("\n  ->\n").expect("hypotheses -> goals");
    let goals: Vec<&str> = goals
        .trim_end()
        .trim_end_matches('}')
        .lines()
        .map(|l| l.trim().trim_start_matches("/\\").trim())
        .filter(|l| !l.is_empty())
        .collect();
    let mut defs: BTreeMap<&str, &str> = BTreeMap::new();
    for l in head.lines() {
        if let Some((name, rhs)) = l.split_once(" rnd= ").or_else(|| l.split_once(" = ")) {
            if !name.starts_with('@') && !name.contains(' ') {
                defs.insert(name, rhs);
            }
        }
    }
    let idents = |t: &str| -> Vec<String> {
        t.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .filter(|w| w.starts_with(|c: char| c.is_ascii_alphabetic()))
            .map(str::to_string)
            .collect()
    };
    goals
        .iter()
        .map(|g| {
            let mut need = BTreeSet::new();
            let mut stack = idents(g);
            stack.extend(idents(hyps));
            while let Some(v) = stack.pop() {
                if let Some(rhs) = defs.get(v.as_str()) {
                    if need.insert(v) {
                        stack.extend(idents(rhs));
                    }
                }
            }
            let kept: Vec<&str> = head
                .lines()
                .filter(|l| {
                    let name = l.split(' ').next().unwrap_or_default();
                    !defs.contains_key(name) || need.contains(name)
                })
                .collect();
            // A rewriting hint `e… -> …` only where its left side is kept (Gappa
            // cannot check one about an undefined name).
            let hints: String = hints
                .lines()
                .filter(|h| {
                    h.split_once(" -> ")
                        .is_none_or(|(lhs, _)| !defs.contains_key(lhs) || need.contains(lhs))
                })
                .map(|h| format!("{h}\n"))
                .collect();
            format!("{}\n{{\n{hyps}\n  ->\n  {g}\n}}\n{hints}", kept.join("\n"))
        })
        .collect()
}

/// `m b e` (or an integer) rounded up to a 12-bit mantissa.
fn round_up(text: &str) -> Result<(String, f64), String> {
    let (m, e) = match text.split_once('b') {
        Some((m, e)) => (m, e),
        None => (text, "0"),
    };
    let bad = || format!("gappa: unexpected bound {text:?}");
    let mut m: u128 = m.parse().map_err(|_| bad())?;
    let mut e: i64 = e.parse().map_err(|_| bad())?;
    if m == 0 {
        return Ok(("0".into(), 0.0));
    }
    while m >= 1 << 12 {
        m = m.div_ceil(2);
        e += 1;
    }
    while m.is_multiple_of(2) {
        m /= 2;
        e += 1;
    }
    Ok((format!("{m}b{e}"), m as f64 * 2f64.powi(e as i32)))
}

/// The value of a Gappa number `m b e`.
pub fn value(text: &str) -> Result<f64, String> {
    round_up(text).map(|(_, v)| v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers() {
        assert_eq!(dyadic(0.5), "1b-1");
        assert_eq!(dyadic(-3.0), "-3b0");
        assert_eq!(dyadic(0.0), "0");
        assert_eq!(round_up("8191b-60").unwrap().0, "1b-47");
        assert_eq!(round_up("4097b-60").unwrap().0, "2049b-59");
        assert_eq!(value("3b-54").unwrap(), 3.0 * 2f64.powi(-54));
        let r = parse_found("Results:\n  |r1 - e1| in [0, 3b-54 {1.66533e-16, 2^(-52.415)}]\n")
            .unwrap();
        assert_eq!(r["|r1 - e1|"].0, "3b-54");
    }

    #[test]
    fn splits() {
        let s = "@rnd = float<ieee_64, ne>;\nr1 rnd= x * x;\nr2 rnd= y * y;\ne1 = x * x;\ne2 = y * y;\n\n{\n  x in [0, 1]\n  /\\ y in [0, 1]\n  ->\n  |r1 - e1| <= 1\n  /\\ |r2 - e2| <= 1\n}\n";
        let parts = split(s);
        assert_eq!(parts.len(), 2);
        assert!(parts[0].contains("r1 rnd=") && !parts[0].contains("r2 rnd="));
        assert!(
            parts[1].ends_with("->\n  |r2 - e2| <= 1\n}\n"),
            "{}",
            parts[1]
        );
    }

    #[test]
    fn enclosures() {
        let c = Const {
            c: crate::exact::Rational::new(1, 2),
            b: 5,
            inv_sqrt_pi: true,
        };
        // √(5/(4π)) = 0.63078313050504001206178738059142098664849… (mpmath, 50 digits)
        let (lo, hi) = enclosure(&c);
        assert_eq!(lo, "630783130505040012061787380591420984e-36");
        assert_eq!(hi, "630783130505040012061787380591420988e-36");
    }
}
