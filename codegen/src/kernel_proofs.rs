//! The kernel proofs: each kernel program of [`crate::kernels`], evaluated
//! symbolically, is exactly the derived form (frames: the field's frame), one
//! [`Proof`] per program (next to the identity proofs of [`crate::proofs`]).

use crate::derive::{self, Form, Forms};
use crate::exact::{Num, Poly, Rational, Var};
use crate::kernels::{frame_input_names, input_names, s2l2_scale, Kernel, KernelProgram};
use crate::proofs::Proof;

/// `a × b` of polynomial vectors.
fn poly_cross(a: &[Poly; 3], b: &[Poly; 3]) -> [Poly; 3] {
    core::array::from_fn(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        &(&a[j] * &b[k]) - &(&a[k] * &b[j])
    })
}

/// `a · b` of 3×3 polynomial matrices (rows).
fn poly_matmul(a: &[[Poly; 3]; 3], b: &[[Poly; 3]; 3]) -> [[Poly; 3]; 3] {
    core::array::from_fn(|r| {
        core::array::from_fn(|c| (0..3).fold(Poly::zero(), |acc, k| acc + &a[r][k] * &b[k][c]))
    })
}

/// Frame kernels take no angle: any sin/cos in one is refused.
fn no_trig(_: usize, _: bool) -> Option<(Poly, Poly)> {
    None
}

/// Proves a square-root frame kernel. θφ, φθ: with ω = (sin θ cos φ, sin θ sin φ,
/// cos θ) in half-angle variables, `√(x² + y²) = sin θ = 2CS` (θ ∈ [0, π]), every
/// output times `sin θ` equals `sin θ` times the entry of `R_z(φ) R_y(θ)` (·`R_z(π/2)`
/// for φθ) — the matrix product, not its columns written out — modulo
/// C² + S² = 1. Perspective: the outputs are exactly `(u × ω)/√|u × ω|²`,
/// `ω × x̂` and ω.
fn prove_sqrt_frame(kp: &KernelProgram) -> Result<usize, String> {
    let names = frame_input_names(kp.form);
    let inputs: Vec<Poly> = names.iter().map(|n| Poly::var(n)).collect();
    let ev = kp.program.eval_symbolic(
        &inputs.iter().cloned().map(Some).collect::<Vec<_>>(),
        &no_trig,
    )?;
    if ev.sqrts.len() != 1 || ev.reciprocals != [Poly::var("sq")] {
        return Err("expected one square root and the reciprocal of it".into());
    }
    let (rho, sq) = (Poly::var("rho"), Poly::var("sq"));
    let w = [inputs[0].clone(), inputs[1].clone(), inputs[2].clone()];
    let mut terms = 0;
    if kp.form == Form::Perspective {
        let u = [inputs[3].clone(), inputs[4].clone(), inputs[5].clone()];
        let c = poly_cross(&u, &w);
        let n2 = c.iter().fold(Poly::zero(), |acc, e| acc + e.pow(2));
        if ev.sqrts[0] != n2 {
            return Err("the square root is not √|u × ω|²".into());
        }
        let xh: [Poly; 3] = core::array::from_fn(|i| &c[i] * &rho);
        let yh = poly_cross(&w, &xh);
        let want: Vec<&Poly> = xh.iter().chain(&yh).chain(&w).collect();
        for (i, (got, _)) in ev.outputs.iter().enumerate() {
            terms += got.n_terms();
            if got != want[i] {
                return Err(format!("output {i} is not Eq. 33's frame"));
            }
        }
        return Ok(terms);
    }
    if ev.sqrts[0] != &w[0].pow(2) + &w[1].pow(2) {
        return Err("the square root is not √(x² + y²)".into());
    }
    // Half-angle substitution: cos θ = C² − S², sin θ = 2CS, e^{iφ} = u.
    let (c, s, u) = (Poly::var("C"), Poly::var("S"), Poly::var("u"));
    let ub = u.conj();
    let half = Rational::new(1, 2);
    let cos_t = &c.pow(2) - &s.pow(2);
    let sin_t = (&c * &s).scale_rat(Rational::int(2));
    let cos_p = (&u + &ub).scale_rat(half);
    let sin_p = (&u - &ub).scale(&Num::i().scale(Rational::new(-1, 2)));
    let zero = Poly::zero;
    let one = || Poly::int(1);
    let rz = [
        [cos_p.clone(), -sin_p.clone(), zero()],
        [sin_p.clone(), cos_p.clone(), zero()],
        [zero(), zero(), one()],
    ];
    let ry = [
        [cos_t.clone(), zero(), sin_t.clone()],
        [zero(), one(), zero()],
        [-sin_t.clone(), zero(), cos_t.clone()],
    ];
    let mut f = poly_matmul(&rz, &ry);
    if kp.form == Form::PhiThetaField {
        let rz90 = [
            [zero(), -one(), zero()],
            [one(), zero(), zero()],
            [zero(), zero(), one()],
        ];
        f = poly_matmul(&f, &rz90);
    }
    let map = [
        (Var::named("x"), &sin_t * &cos_p),
        (Var::named("y"), &sin_t * &sin_p),
        (Var::named("z"), cos_t.clone()),
        (Var::named("sq"), sin_t.clone()),
    ];
    for (i, (got, _)) in ev.outputs.iter().enumerate() {
        let (col, row) = (i / 3, i % 3);
        terms += got.n_terms();
        // got = a + b·rho with rho = 1/sq: compare sq·got = sq·a + b.
        let (mut a, mut b) = (Poly::zero(), Poly::zero());
        for (m, k) in got.terms() {
            let e = m[Var::named("rho").0 as usize];
            let mut t = Poly::constant(k.clone());
            for (v, &ex) in m.iter().enumerate() {
                if ex != 0 && v != Var::named("rho").0 as usize {
                    t = &t * &Poly::var_pow(Var(v as u8), ex);
                }
            }
            match e {
                0 => a = a + t,
                1 => b = b + t,
                _ => return Err(format!("output {i}: rho to a power > 1")),
            }
        }
        let lhs = (&(&a * &sq) + &b).subst(&map);
        let rhs = &f[row][col] * &sin_t;
        if !(&lhs - &rhs).reduce_half_angle().is_zero() {
            return Err(format!("output {i} is not the field's frame"));
        }
    }
    Ok(terms)
}

/// Proves a frame kernel: the program is exactly `R(q)/(q·q)` (columns x̂, ŷ) and ω
/// (column ω̂), and `R(q)·d = (q·q)·(d F_field)` on the unit sphere (`d = 1 ± z`), so
/// the outputs are the field's frame for unit ω.
fn prove_frame(kp: &KernelProgram) -> Result<usize, String> {
    let form = kp.form;
    let inputs: Vec<Poly> = ["x", "y", "z"].iter().map(|n| Poly::var(n)).collect();
    let ev = kp.program.eval_symbolic(
        &inputs.iter().cloned().map(Some).collect::<Vec<_>>(),
        &no_trig,
    )?;
    let q = derive::field_quaternion(form).ok_or("not a direction form")?;
    let qq = q.iter().fold(Poly::zero(), |acc, c| acc + c.pow(2));
    if ev.reciprocals.len() != 1 || ev.reciprocals[0] != qq {
        return Err("the reciprocal is not 1/(q·q)".into());
    }
    let qmap: Vec<(Var, Poly)> = q
        .iter()
        .enumerate()
        .map(|(i, c)| (Var::named(&format!("q{i}")), c.clone()))
        .collect();
    let (d, cols) = derive::field_frame_times_denominator(form).ok_or("no field frame")?;
    let rq = derive::matrix_of_quaternion();
    let rho = Poly::var("rho");
    let mut terms = 0;
    for (i, (got, _)) in ev.outputs.iter().enumerate() {
        let (c, r) = (i / 3, i % 3);
        terms += got.n_terms();
        if c == 2 {
            if *got != inputs[r] {
                return Err(format!("output {i} is not ω"));
            }
            continue;
        }
        let num = rq[3 * r + c].1.subst(&qmap);
        if *got != &num * &rho {
            return Err(format!("output {i} is not R(q)/(q·q)"));
        }
        if !(&(&num * &d) - &(&qq * &cols[c][r]))
            .reduce_sphere()
            .is_zero()
        {
            return Err(format!("output {i} is not the field's frame"));
        }
    }
    Ok(terms)
}

/// Checks that a kernel's program evaluates exactly to the derived form: the
/// number of polynomial terms examined, or why the program is refused (the
/// first output that differs, a wrong reciprocal or square root, an angle
/// input used outside sin/cos, …).
pub fn check(kp: &KernelProgram, f: &Forms) -> Result<usize, String> {
    if kp.kernel == Kernel::Frame && Form::SQRT_FIELDS.contains(&kp.form) {
        prove_sqrt_frame(kp)
    } else if kp.kernel == Kernel::Frame {
        prove_frame(kp)
    } else {
        prove_inner(kp, f)
    }
}

/// Proves that a kernel's program evaluates exactly to the derived form
/// ([`check`] as a [`Proof`]).
pub fn prove(kp: &KernelProgram, f: &Forms) -> Proof {
    let result = check(kp, f);
    Proof {
        id: format!("kernel.{}", kp.fn_name()),
        equation: String::new(),
        statement: format!(
            "the emitted program `{}` ({} nodes) evaluates exactly to the derived {} form{}",
            kp.fn_name(),
            kp.program.nodes.len(),
            kp.form.name(),
            match (kp.kernel, kp.normalizes) {
                (Kernel::Frame, false) => ", the field's frame (Eqs. 1a, 1b, 33)",
                (Kernel::Frame, _) => ", and is the field's frame on the unit sphere",
                (_, true) => ", divided by (q·q)²",
                _ => "",
            }
        ),
        method: if kp.kernel == Kernel::Frame && Form::SQRT_FIELDS.contains(&kp.form) {
            "symbolic evaluation with √ → sq, 1/√ → rho; θφ/φθ: ω in half-angle variables, sq = sin θ = 2CS, sq·output = sin θ · (R_z(φ) R_y(θ) [R_z(π/2)]) modulo C² + S² = 1; perspective: exactly (u × ω)/√|u × ω|², ω × x̂, ω".into()
        } else if kp.kernel == Kernel::Frame {
            "symbolic evaluation to R(q(ω))/(q·q) and ω; R(q)·d = (q·q)·(d F_field) modulo x² + y² + z² = 1".into()
        } else {
            "symbolic evaluation of the straight-line program back to exact polynomials; trig nodes map to C, S, e^{iα}".into()
        },
        holds: result.is_ok(),
        expected: true,
        terms: *result.as_ref().unwrap_or(&0),
    }
}

/// The derived value of each real output, and whether it is divided by `(q·q)²`.
fn targets(kp: &KernelProgram, f: &Forms) -> Vec<(Poly, bool)> {
    let n = kp.normalizes;
    let split = |c: &Poly| [(c.re(), n), (c.im(), n)];
    let sigma = &Poly::var("s1") + &Poly::var("s2").scale(&Num::i());
    let ys: Vec<Poly> = match derive::field_quaternion(kp.form) {
        None => f.sh2(kp.form).to_vec(),
        Some(q) => {
            let map: Vec<(Var, Poly)> = q
                .into_iter()
                .enumerate()
                .map(|(i, c)| (Var::named(&format!("q{i}")), c))
                .collect();
            f.sh2(Form::Quaternion)
                .iter()
                .map(|y| y.subst(&map))
                .collect()
        }
    };
    let ys = &ys;
    match kp.kernel {
        Kernel::Sh2 => ys.iter().flat_map(split).collect(),
        Kernel::WignerD2 => f.wigner(kp.form).iter().flatten().flat_map(split).collect(),
        Kernel::Encode => {
            let mut t = vec![(Poly::var("s0"), false)];
            for y in ys {
                t.extend(split(&(&y.conj() * &sigma).scale(&s2l2_scale())));
            }
            t.push((Poly::var("s3"), false));
            t
        }
        Kernel::Decode => {
            let mut sum = Poly::zero();
            for (i, y) in ys.iter().enumerate() {
                let r = &Poly::var(&format!("r{}", 2 * i + 1))
                    + &Poly::var(&format!("r{}", 2 * i + 2)).scale(&Num::i());
                sum = sum + y * &r;
            }
            let mut t = vec![(Poly::var("r0"), false)];
            t.extend(split(&sum.scale(&s2l2_scale())));
            t.push((Poly::var("r11"), false));
            t
        }
        Kernel::Frame => unreachable!("proved by prove_frame"),
    }
}

fn prove_inner(kp: &KernelProgram, f: &Forms) -> Result<usize, String> {
    let names = input_names(kp.kernel, kp.form);
    let n_frame = frame_input_names(kp.form).len();
    // Angles (None) enter only through sin/cos: eval_symbolic refuses any other use.
    let inputs: Vec<Option<Poly>> = names
        .iter()
        .enumerate()
        .map(|(i, n)| match kp.form {
            _ if i >= n_frame => Some(Poly::var(n)),
            Form::ThetaPhi | Form::Euler => None,
            Form::Quaternion | Form::Upper | Form::GeodesicLower | Form::DuffLower => {
                Some(Poly::var(n))
            }
            Form::Matrix => Some(Poly::var_pow(derive::fvar(i / 3, i % 3), 1)),
            Form::ThetaPhiField | Form::PhiThetaField | Form::Perspective => {
                unreachable!("frame kernels only")
            }
        })
        .collect();
    let half = Rational::new(1, 2);
    let half_i = Num::i().scale(Rational::new(-1, 2));
    let unit = |n: &str| {
        let x = Poly::var(n);
        (
            (&x - &x.conj()).scale(&half_i),
            (&x + &x.conj()).scale_rat(half),
        )
    };
    let form = kp.form;
    let trig = move |input: usize, halved: bool| -> Option<(Poly, Poly)> {
        match (form, input, halved) {
            (Form::ThetaPhi, 0, true) | (Form::Euler, 1, true) => {
                Some((Poly::var("S"), Poly::var("C")))
            }
            (Form::ThetaPhi, 1, false) | (Form::Euler, 0, false) => Some(unit("u")),
            (Form::Euler, 2, false) => Some(unit("v")),
            _ => None,
        }
    };
    let ev = kp.program.eval_symbolic(&inputs, &trig)?;
    let want_pi = (kp.kernel == Kernel::Sh2) as u32;
    let rho = Poly::var("rho");
    if kp.normalizes {
        let n2 = match derive::field_quaternion(kp.form) {
            None => derive::quat_norm2(),
            Some(q) => q.iter().fold(Poly::zero(), |acc, c| acc + c.pow(2)),
        };
        if ev.reciprocals.len() != 1 || ev.reciprocals[0] != n2.pow(2) {
            return Err("the reciprocal is not 1/(q·q)²".into());
        }
    } else if !ev.reciprocals.is_empty() {
        return Err("unexpected reciprocal".into());
    }
    let targets = targets(kp, f);
    if targets.len() != ev.outputs.len() {
        return Err(format!(
            "{} outputs, {} derived values",
            ev.outputs.len(),
            targets.len()
        ));
    }
    let mut terms = 0;
    for (i, ((want, scaled), (got, pw))) in targets.into_iter().zip(&ev.outputs).enumerate() {
        if !want.is_zero() && *pw != want_pi {
            return Err(format!("output {i}: wrong power of 1/√π"));
        }
        let want = if scaled { &want * &rho } else { want };
        let diff = match kp.form {
            Form::ThetaPhi | Form::Euler => (got - &want).reduce_half_angle(),
            _ => got - &want,
        };
        terms += got.n_terms();
        if !diff.is_zero() {
            return Err(format!("output {i} differs from the derivation"));
        }
    }
    Ok(terms)
}
