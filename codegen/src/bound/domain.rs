//! The input domain of each supported kernel form, stated once: the Gappa scripts
//! print it (`emit::gappa`) and the generator's analysis covers it
//! ([`super::compute`]). Every input lies in an interval; the frame inputs of the
//! quaternion and direction forms also satisfy `Σ xᵢ² ∈ [1 − 2⁻¹⁰, 1 + 2⁻¹⁰]`
//! (q·q, resp. ω·ω; the runtime accepts directions within 1e-12 (f64) or 1e-6
//! (f32) of unit length, inside this tolerance).
//!
//! * quaternion: q ∈ [−1, 1]⁴ with the norm constraint;
//! * matrix: every entry in [−1, 1] (orthonormality is not assumed);
//! * upper / duff_lower: ω ∈ [−1, 1]² × [0, 1] / × [−1, 0] with the norm constraint;
//!   geodesic_lower likewise, with x² + y² ≥ 2⁻³⁰ (its quaternion vanishes at the
//!   south pole), as the θφ/φθ fields on the whole sphere;
//! * perspective: ω with the norm constraint, u ∈ [−1, 1]³, |u × ω|² ≥ 2⁻³⁰ (the
//!   frame is singular where u ∥ ω), analyzed per power of two of |u × ω|²
//!   ([`pieces`]);
//! * theta_phi / euler (the angle forms): every angle in [−2²⁰, 2²⁰] (the range
//!   of the crate's `sin_cos` polynomial, [`ANGLE_LIMIT`]). The angles enter only
//!   through `sin_cos`, so the analysis covers one period of each: [−4, 4] ⊃
//!   [−π, π], or [−8, 8] ⊃ [−2π, 2π] for an angle that is also halved; every
//!   `(sin, cos)` value the range reaches is reached there. The `sin_cos` error
//!   is the model's ([`super::model::sin_cos_ulps`]);
//! * encode: s ∈ [−1, 1]⁴; decode: r ∈ [−1, 1]¹².
//!
//! For the analysis, the constrained inputs are split into a grid of boxes; boxes
//! that miss the norm shell are dropped and the others are contracted to it.

use super::interval::{sqrt_down, sqrt_up, Interval};
use crate::derive::Form;
use crate::ir::Node;
use crate::kernels::{frame_input_names, Kernel, KernelProgram};
use std::collections::BTreeSet;

/// The tolerance of the norm constraint: `Σ xᵢ² ∈ [1 − 2⁻¹⁰, 1 + 2⁻¹⁰]`.
pub const NORM_TOL: f64 = 1.0 / 1024.0;

/// The squared distance from the z axis that the fields through `√(x² + y²)`
/// keep: x² + y² ≥ 2⁻³⁰ (sin θ ≥ 2⁻¹⁵ ≈ 3.1e-5, 6.3″ from a pole). The analysis
/// needs boxes about as small as their distance from the axis there.
pub const AXIS_FLOOR: f64 = 1.0 / 1_073_741_824.0;

/// Whether a form's domain keeps off a singular axis ([`AXIS_FLOOR`]): the
/// fields through `√(x² + y²)` (both poles) and the geodesic lower branch (its
/// quaternion `(x² + y², −y(1 − z), x(1 − z), 0)` vanishes at the south pole).
pub fn has_axis_floor(form: Form) -> bool {
    matches!(
        form,
        Form::ThetaPhiField | Form::PhiThetaField | Form::GeodesicLower
    )
}

/// The largest |angle| of the angle forms' domain: 2²⁰ (`SIN_COS_POLY_LIMIT`).
pub const ANGLE_LIMIT: f64 = 1_048_576.0;

/// A kernel form's input domain.
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    /// Each input's interval (dyadic ends), in the program's input order: the
    /// domain as stated.
    pub inputs: Vec<Interval>,
    /// The intervals the analysis's boxes cover: `inputs`, except the angles'
    /// one period (see the module docs).
    pub cover: Vec<Interval>,
    /// The inputs that enter only through `sin_cos` (the angles).
    pub angles: Vec<usize>,
    /// `Σ xᵢ²` over these inputs lies in the interval.
    pub norm: Option<(Vec<usize>, Interval)>,
    /// `Σ xᵢ²` over these inputs is at least this (the distance² from a
    /// singular axis: x² + y² ≥ [`AXIS_FLOOR`] for the fields through
    /// `√(x² + y²)`).
    pub floor: Option<(Vec<usize>, f64)>,
    /// A polynomial of the inputs and its range: the perspective frame's
    /// `|u × ω|²` in `[2⁻³⁰, 3 (1 + 2⁻¹⁰)]`, which keeps `u` off ω's axis (the
    /// frame is singular where `u ∥ ω`). The program's nodes that compute it
    /// exactly take the range ([`known_nodes`]); boxes are not contracted to it.
    pub separation: Option<(crate::exact::Poly, Interval)>,
    /// How many equal parts the analysis's initial grid splits each input into
    /// (inputs with more than one are the ones [`super::refine`] bisects).
    pub parts: Vec<usize>,
    /// One-line description.
    pub text: String,
}

/// Whether a kernel form has a domain here (no square root, no singular
/// denominator inside it).
pub fn supported(kernel: Kernel, form: Form) -> bool {
    let _ = kernel;
    matches!(
        form,
        Form::Quaternion
            | Form::Matrix
            | Form::Upper
            | Form::GeodesicLower
            | Form::DuffLower
            | Form::ThetaPhi
            | Form::Euler
            | Form::ThetaPhiField
            | Form::PhiThetaField
            | Form::Perspective
    )
}

/// The largest |u × ω|² of the perspective domain: `|u|² |ω|² ≤ 3 (1 + 2⁻¹⁰)`.
pub const SEPARATION_MAX: f64 = 3.0 * (1.0 + NORM_TOL);

/// The perspective frame's `|u × ω|²` as a polynomial of its inputs.
pub fn separation_poly() -> crate::exact::Poly {
    use crate::exact::Poly;
    let v = |n: &str| Poly::var(n);
    let (x, y, z, ux, uy, uz) = (v("x"), v("y"), v("z"), v("ux"), v("uy"), v("uz"));
    let c = [
        &(&uy * &z) - &(&uz * &y),
        &(&uz * &x) - &(&ux * &z),
        &(&ux * &y) - &(&uy * &x),
    ];
    c.iter()
        .map(|c| c.pow(2))
        .fold(Poly::zero(), |a, b| &a + &b)
}

/// Whether a form's bound rests on the `sin_cos` error model.
pub fn uses_sin_cos(form: Form) -> bool {
    matches!(form, Form::ThetaPhi | Form::Euler)
}

/// What an angle form's bound takes of `sin_cos` in a precision (shown beside
/// the domain wherever its bound is): the model's ulps, proved or assumed.
pub fn sin_cos_text(p: crate::Precision) -> String {
    format!(
        "sin_cos within {} ulp of the exact values ({})",
        super::model::sin_cos_ulps(p),
        if super::model::sin_cos_proved(p) {
            "proved by the exhaustive f32 test"
        } else {
            "assumed"
        }
    )
}

/// Why a kernel form has no bound yet (`None` for a [`supported`] one, which
/// every form is now): shown wherever the bounds are.
pub fn unbounded_reason(kernel: Kernel, form: Form) -> Option<&'static str> {
    (!supported(kernel, form)).then_some("no domain yet")
}

/// The domain of a supported kernel form.
pub fn of(kp: &KernelProgram) -> Option<Domain> {
    if !supported(kp.kernel, kp.form) {
        return None;
    }
    let n_frame = frame_input_names(kp.form).len();
    let n = kp.program.inputs.len();
    let unit = Interval::new(-1.0, 1.0);
    let mut inputs = vec![unit; n];
    let mut parts = vec![1; n];
    let mut cover = vec![unit; n];
    let mut angles = Vec::new();
    let mut floor = None;
    let mut separation = None;
    let shell = Interval::new(1.0 - NORM_TOL, 1.0 + NORM_TOL);
    let (norm, mut text): (Option<(Vec<usize>, Interval)>, String) = match kp.form {
        Form::Quaternion => {
            parts[..4].fill(4);
            (
                Some(((0..4).collect(), shell)),
                "q0..q3 in [-1, 1], q.q in [1 - 2^-10, 1 + 2^-10]".to_string(),
            )
        }
        Form::Matrix => (None, "frame entries in [-1, 1]".to_string()),
        Form::Upper | Form::DuffLower | Form::GeodesicLower => {
            let upper = kp.form == Form::Upper;
            inputs[2] = if upper {
                Interval::new(0.0, 1.0)
            } else {
                Interval::new(-1.0, 0.0)
            };
            parts[..3].copy_from_slice(&[8, 8, 4]);
            let (floor_text, pole) = if has_axis_floor(kp.form) {
                floor = Some((vec![0, 1], AXIS_FLOOR));
                (", x^2 + y^2 >= 2^-30", ", outside 2^-15 of the south pole")
            } else {
                ("", "")
            };
            (
                Some(((0..3).collect(), shell)),
                format!(
                    "w in [-1, 1]^2 x {}, w.w in [1 - 2^-10, 1 + 2^-10]{floor_text} (the {} unit \
                     half-sphere, within the tolerance{pole})",
                    if upper { "[0, 1]" } else { "[-1, 0]" },
                    if upper { "upper" } else { "lower" }
                ),
            )
        }
        _ if has_axis_floor(kp.form) => {
            parts[..3].copy_from_slice(&[8, 8, 8]);
            floor = Some((vec![0, 1], AXIS_FLOOR));
            (
                Some(((0..3).collect(), shell)),
                "w in [-1, 1]^3, w.w in [1 - 2^-10, 1 + 2^-10], x^2 + y^2 >= 2^-30 (the unit \
                 sphere, within the tolerance, outside 2^-15 of the poles)"
                    .to_string(),
            )
        }
        Form::Perspective => {
            parts.copy_from_slice(&[4, 4, 4, 4, 4, 4]);
            separation = Some((separation_poly(), Interval::new(AXIS_FLOOR, SEPARATION_MAX)));
            (
                Some(((0..3).collect(), shell)),
                "w in [-1, 1]^3, w.w in [1 - 2^-10, 1 + 2^-10]; u in [-1, 1]^3, (u x w).(u x w) \
                 >= 2^-30 (for a unit u: at least 2^-15 from the line of w; the error grows as \
                 1/norm(u x w) towards it, and the bound is the one next to 2^-30)"
                    .to_string(),
            )
        }
        Form::ThetaPhi | Form::Euler => {
            let names = frame_input_names(kp.form);
            for (k, iv) in inputs.iter_mut().enumerate().take(n_frame) {
                let (uses, halved) = angle_uses(kp, k)?;
                debug_assert!(uses > 0, "{} {k}", kp.fn_name());
                *iv = Interval::new(-ANGLE_LIMIT, ANGLE_LIMIT);
                let period = if halved { 8.0 } else { 4.0 };
                cover[k] = Interval::new(-period, period);
                parts[k] = if halved { 16 } else { 8 };
                angles.push(k);
            }
            (None, format!("{} in [-2^20, 2^20]", names.join(", ")))
        }
        _ => unreachable!("supported"),
    };
    for k in (0..n).filter(|k| !angles.contains(k)) {
        cover[k] = inputs[k];
    }
    debug_assert!(norm.as_ref().is_none_or(|(v, _)| v.len() <= n_frame));
    match kp.kernel {
        Kernel::Encode => text.push_str("; s in [-1, 1]^4"),
        Kernel::Decode => text.push_str("; r in [-1, 1]^12"),
        _ => {}
    }
    Some(Domain {
        inputs,
        cover,
        angles,
        norm,
        floor,
        separation,
        parts,
        text,
    })
}

/// How often input `k` is the argument of a `sin_cos` node, and whether one
/// of them halves it; `None` when the input is also used otherwise (the period
/// argument of the module docs would not hold).
fn angle_uses(kp: &KernelProgram, k: usize) -> Option<(usize, bool)> {
    let live = kp.program.live();
    let (mut uses, mut halved) = (0, false);
    for (i, n) in kp.program.nodes.iter().enumerate() {
        match *n {
            Node::SinCos { input, half } if input == k && live[i] => {
                uses += 1;
                halved |= half;
            }
            // `sin_cos` names its input by index, so a live `Input` node is one
            // that arithmetic or an output uses (`Program::live`).
            Node::Input(j) if j == k && live[i] => return None,
            _ => {}
        }
    }
    Some((uses, halved))
}

/// The set of inputs `i` such that node `id` is exactly `Σ_i x_i²` (sums of
/// squares of distinct inputs), if it is.
pub fn square_sum(kp: &KernelProgram, id: usize) -> Option<BTreeSet<usize>> {
    let terms = kp.program.squared_terms(id)?;
    let mut set = BTreeSet::new();
    for t in terms {
        let Node::Input(i) = kp.program.nodes[t] else {
            return None;
        };
        if !set.insert(i) {
            return None;
        }
    }
    Some(set)
}

/// The live node of the program that is exactly the norm's `Σ xᵢ²`, if any (the
/// quaternion forms compute q·q).
pub fn norm_node(kp: &KernelProgram, d: &Domain) -> Option<usize> {
    let (vars, _) = d.norm.as_ref()?;
    sum_nodes(kp, vars).first().copied()
}

/// The live nodes of the program that are exactly `Σ_{i ∈ vars} x_i²`.
fn sum_nodes(kp: &KernelProgram, vars: &[usize]) -> Vec<usize> {
    let want: BTreeSet<usize> = vars.iter().copied().collect();
    let live = kp.program.live();
    (0..kp.program.nodes.len())
        .filter(|&i| live[i] && square_sum(kp, i).as_ref() == Some(&want))
        .collect()
}

/// The live nodes that are exactly the floor's `x² + y²` (none without a floor).
pub fn floor_nodes(kp: &KernelProgram, d: &Domain) -> Vec<usize> {
    d.floor
        .as_ref()
        .map_or(Vec::new(), |(vars, _)| sum_nodes(kp, vars))
}

/// The live nodes that compute the domain's separation polynomial exactly (the
/// perspective frame's `|u × ω|²`; none without one).
pub fn separation_nodes(kp: &KernelProgram, d: &Domain) -> Vec<usize> {
    let Some((poly, _)) = &d.separation else {
        return Vec::new();
    };
    let live = kp.program.live();
    (0..kp.program.nodes.len())
        .filter(|&i| live[i] && !matches!(kp.program.nodes[i], Node::Input(_)))
        .filter(|&i| kp.program.polynomial(i).as_ref() == Some(poly))
        .collect()
}

/// The program's nodes with an exact range that the domain states: the norm's
/// `Σ xᵢ²` (q·q in the quaternion forms), the floor's `x² + y²` and the
/// separation's `|u × ω|²`, where the program computes them exactly so.
pub fn known_nodes(kp: &KernelProgram, d: &Domain) -> Vec<(usize, Interval)> {
    let mut out = Vec::new();
    if let Some((vars, shell)) = &d.norm {
        out.extend(sum_nodes(kp, vars).into_iter().map(|i| (i, *shell)));
    }
    if let Some((_, lo)) = &d.floor {
        let hi = d.norm.as_ref().map_or(f64::MAX, |(_, s)| s.hi);
        let range = Interval::new(*lo, hi);
        out.extend(floor_nodes(kp, d).into_iter().map(|i| (i, range)));
    }
    if let Some((_, range)) = &d.separation {
        out.extend(separation_nodes(kp, d).into_iter().map(|i| (i, *range)));
    }
    out
}

/// The pieces the analysis covers one by one: for a domain with a separation,
/// its range cut at every power of two (`[2⁻³⁰, 2⁻²⁹], …, [2, 3 (1 + 2⁻¹⁰)]`),
/// each the known range of `|u × ω|²` in its own analysis, so that the bound
/// of `1/|u × ω|` and of the components of `u × ω` (at most `√hi`) hold per
/// piece; else the whole domain (`None`).
pub fn pieces(d: &Domain) -> Vec<Option<Interval>> {
    let Some((_, range)) = &d.separation else {
        return vec![None];
    };
    let mut out = Vec::new();
    let mut lo = range.lo;
    while lo < range.hi {
        let hi = (2.0 * lo).min(range.hi);
        out.push(Some(Interval::new(lo, hi)));
        lo = hi;
    }
    out
}

/// Contracts a box to the domain's constraints (the norm shell, the floor);
/// `None` when it misses them.
pub fn constrain(d: &Domain, b: &mut [Interval]) -> Option<()> {
    if let Some((vars, shell)) = &d.norm {
        contract(b, vars, *shell)?;
    }
    if let Some((vars, lo)) = &d.floor {
        contract(b, vars, Interval::new(*lo, 2.0))?;
    }
    Some(())
}

/// Whether a point satisfies the floor (a box centre: its bound is a target
/// only where the domain holds it).
pub fn above_floor(d: &Domain, x: &[Interval]) -> bool {
    d.floor
        .as_ref()
        .is_none_or(|(vars, lo)| vars.iter().map(|&i| x[i].lo * x[i].lo).sum::<f64>() >= *lo)
}

/// Contracts a box to the norm shell: each constrained side is cut to the `x`
/// with `x² ∈ [lo − Σ_{j≠i} max x_j², hi − Σ_{j≠i} min x_j²]` (one pass).
/// `None` when the box misses the shell.
pub fn contract(b: &mut [Interval], vars: &[usize], shell: Interval) -> Option<()> {
    let sq: Vec<Interval> = vars.iter().map(|&i| b[i].sqr()).collect();
    let total = sq.iter().fold(Interval::point(0.0), |a, &s| a.plus(s));
    total.intersect(shell)?;
    for (k, &i) in vars.iter().enumerate() {
        let others = sq
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != k)
            .fold(Interval::point(0.0), |a, (_, &s)| a.plus(s));
        // x_i² ≤ hi − Σ min, x_i² ≥ lo − Σ max (outward rounded).
        let room = shell.minus(others);
        if room.hi < 0.0 {
            return None;
        }
        let (rmin, rmax) = (sqrt_down(room.lo.max(0.0)), sqrt_up(room.hi));
        let x = b[i];
        // |x| ≤ rmax, and |x| ≥ rmin.
        let cut = x.intersect(Interval::new(-rmax, rmax))?;
        b[i] = if rmin > 0.0 && cut.lo >= 0.0 {
            cut.intersect(Interval::new(rmin, rmax))?
        } else if rmin > 0.0 && cut.hi <= 0.0 {
            cut.intersect(Interval::new(-rmax, -rmin))?
        } else {
            cut
        };
    }
    Some(())
}

/// The boxes of the analysis: the grid of [`Domain::parts`], each box contracted
/// to the norm shell (dropped when it misses it). Their union contains the domain.
pub fn boxes(d: &Domain) -> Vec<Vec<Interval>> {
    let n = d.inputs.len();
    let total: usize = d.parts.iter().product();
    let mut out = Vec::new();
    let mut idx = vec![0usize; n];
    for _ in 0..total {
        let mut b: Vec<Interval> = (0..n)
            .map(|i| {
                let (x, k) = (d.cover[i], d.parts[i]);
                if k == 1 {
                    return x;
                }
                // Ends lo + (hi − lo)·j/k: exact for the dyadic domains here
                // (k a power of two).
                let w = (x.hi - x.lo) / k as f64;
                Interval::new(x.lo + w * idx[i] as f64, x.lo + w * (idx[i] + 1) as f64)
            })
            .collect();
        let keep = constrain(d, &mut b).is_some();
        if keep {
            out.push(b);
        }
        // Next grid index (odometer).
        for (j, parts) in idx.iter_mut().zip(&d.parts) {
            *j += 1;
            if *j < *parts {
                break;
            }
            *j = 0;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contraction_keeps_the_shell_and_drops_what_misses_it() {
        let shell = Interval::new(1.0 - NORM_TOL, 1.0 + NORM_TOL);
        // A box far inside the unit ball misses the shell.
        let mut b = vec![Interval::new(0.0, 0.25); 3];
        assert!(contract(&mut b, &[0, 1, 2], shell).is_none());
        // [0.9, 1] × [0, 0.5]: the second side is cut to |y| ≤ √(1 + tol − 0.81).
        let mut b = vec![Interval::new(0.9, 1.0), Interval::new(0.0, 0.5)];
        contract(&mut b, &[0, 1], shell).unwrap();
        assert!(b[1].hi < 0.44 && b[1].hi >= (1.0 + NORM_TOL - 0.81f64).sqrt());
        // Every unit vector of the grid's boxes is kept: points on the sphere.
        for t in 0..50 {
            let a = t as f64 * 0.1;
            let p = [a.cos() * 0.6, a.sin() * 0.6, 0.8];
            let d = Domain {
                inputs: vec![Interval::new(-1.0, 1.0); 3],
                cover: vec![Interval::new(-1.0, 1.0); 3],
                angles: Vec::new(),
                floor: None,
                separation: None,
                norm: Some((vec![0, 1, 2], shell)),
                parts: vec![8, 8, 8],
                text: String::new(),
            };
            let found = boxes(&d)
                .iter()
                .any(|b| (0..3).all(|i| b[i].lo <= p[i] && p[i] <= b[i].hi));
            assert!(found, "{p:?}");
        }
    }
}
