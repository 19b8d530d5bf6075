//! The kernels: one straight-line [`Program`] per (kernel, form), built from the
//! derived polynomials in a structured way (complex products of `R_a`, `R_b`,
//! `x̂ + iŷ`, `e^{iφ}`…), and proved equal to the derivation by symbolic
//! evaluation.

use crate::derive::{self, idx, Form, Forms, L};
use crate::exact::{Num, Poly, Rational, Var};
use crate::ir::{Cx, Node, Program};
use crate::proofs::Proof;

/// A kernel family.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Kernel {
    /// ₂Y₂ₘ, m = −2…2: 5 complex outputs.
    Sh2,
    /// D²_{m′m}: 5×5 complex outputs.
    WignerD2,
}

impl Kernel {
    /// Every kernel.
    pub const ALL: [Kernel; 2] = [Kernel::Sh2, Kernel::WignerD2];

    /// Option/CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Sh2 => "sh2",
            Kernel::WignerD2 => "wigner_d2",
        }
    }

    /// Parses [`Kernel::name`].
    pub fn parse(s: &str) -> Option<Kernel> {
        Kernel::ALL.into_iter().find(|k| k.name() == s)
    }

    /// The forms this kernel is available in.
    pub fn forms(self) -> &'static [Form] {
        match self {
            Kernel::Sh2 => &Form::ALL,
            Kernel::WignerD2 => &[Form::Euler, Form::Quaternion, Form::Matrix],
        }
    }
}

/// A built kernel.
#[derive(Clone, Debug)]
pub struct KernelProgram {
    /// Which kernel.
    pub kernel: Kernel,
    /// Which input form.
    pub form: Form,
    /// The program; outputs are `Re, Im` pairs in row-major order.
    pub program: Program,
    /// Whether the outputs are divided by `(q·q)²` (quaternion forms).
    pub normalizes: bool,
}

impl KernelProgram {
    /// `sh2_quaternion`, `wigner_d2_euler`, …
    pub fn fn_name(&self) -> String {
        format!("{}_{}", self.kernel.name(), self.form.name())
    }
}

/// Input names of a form.
pub fn input_names(form: Form) -> Vec<String> {
    match form {
        Form::ThetaPhi => vec!["theta".into(), "phi".into()],
        Form::Euler => vec!["phi".into(), "theta".into(), "psi".into()],
        Form::Quaternion => (0..4).map(|i| format!("q{i}")).collect(),
        Form::Matrix => (0..3)
            .flat_map(|r| (0..3).map(move |c| format!("f{r}{c}")))
            .collect(),
    }
}

fn atom(name: &str, c: Cx) -> (Var, Cx) {
    (Var::named(name), c)
}

/// `e^{iα}` of input `i` as a complex node pair.
fn unit(p: &mut Program, input: usize) -> Cx {
    let sc = p.node(Node::SinCos { input, half: false });
    let (s, c) = (p.node(Node::Sin(sc)), p.node(Node::Cos(sc)));
    Cx {
        re: Some(c),
        im: Some(s),
    }
}

fn half_angle(p: &mut Program, input: usize) -> (Cx, Cx) {
    let sc = p.node(Node::SinCos { input, half: true });
    let (s, c) = (p.node(Node::Sin(sc)), p.node(Node::Cos(sc)));
    (Cx::real(c), Cx::real(s))
}

/// Formal variables of the quaternion kernels: t0 = R_a, t1 = R̄_a, t2 = R_b,
/// t3 = R̄_b (complex), t4 = |R_a|², t5 = |R_b|² (real).
fn quaternion_atoms(p: &mut Program) -> Vec<(Var, Cx)> {
    let q: Vec<_> = (0..4).map(|i| p.input(i)).collect();
    let ra = Cx {
        re: Some(q[0]),
        im: Some(q[3]),
    };
    let rb = Cx {
        re: Some(q[2]),
        im: Some(q[1]),
    };
    let (ra_c, rb_c) = (p.cconj(ra), p.cconj(rb));
    let (a0, a3) = (p.mul(q[0], q[0]), p.mul(q[3], q[3]));
    let (b2, b1) = (p.mul(q[2], q[2]), p.mul(q[1], q[1]));
    let ma = p.add(a0, a3);
    let mb = p.add(b2, b1);
    vec![
        atom("t0", ra),
        atom("t1", ra_c),
        atom("t2", rb),
        atom("t3", rb_c),
        atom("t4", Cx::real(ma)),
        atom("t5", Cx::real(mb)),
    ]
}

/// D²_{m′m} (conjugated when `conj`) as a polynomial in the formal atoms of
/// [`quaternion_atoms`], with `R_a^p R̄_a^q = |R_a|^{2 min(p,q)} (R_a or R̄_a)^{|p−q|}`.
fn wigner_formal(mp: i32, m: i32, conj: bool) -> Poly {
    let (root, terms) = derive::wigner_quaternion_terms(L, mp, m);
    let mut out = Poly::zero();
    for (c, e) in terms {
        // Conjugation swaps R_a ↔ R̄_a and R_b ↔ R̄_b.
        let e = if conj { [e[1], e[0], e[3], e[2]] } else { e };
        let mut t = Poly::int(1);
        for (pair, (x, xc, modulus)) in [(0usize, ("t0", "t1", "t4")), (2, ("t2", "t3", "t5"))] {
            let (pe, qe) = (e[pair], e[pair + 1]);
            let j = pe.min(qe);
            t = &t * &Poly::var(modulus).pow(j);
            t = &t * &Poly::var(x).pow(pe - j);
            t = &t * &Poly::var(xc).pow(qe - j);
        }
        out = out + t.scale_rat(c);
    }
    let root = if conj { root.conj() } else { root };
    out.scale(&root)
}

fn emit_outputs(p: &mut Program, vals: &[Cx]) {
    for v in vals {
        p.output(v.re);
        p.output(v.im);
    }
}

fn normalize(p: &mut Program, vals: &mut [Cx]) {
    let q: Vec<_> = (0..4).map(|i| p.input(i)).collect();
    let sq: Vec<_> = q.iter().map(|&x| p.mul(x, x)).collect();
    let s01 = p.add(sq[0], sq[1]);
    let s23 = p.add(sq[2], sq[3]);
    let n = p.add(s01, s23);
    let n2 = p.mul(n, n);
    let rho = p.node(Node::Recip(n2));
    for v in vals.iter_mut() {
        v.re = v.re.map(|x| p.mul(x, rho));
        v.im = v.im.map(|x| p.mul(x, rho));
    }
}

/// Builds the program of a kernel in a form.
pub fn build(kernel: Kernel, form: Form, f: &Forms) -> KernelProgram {
    let names = input_names(form);
    let refs: Vec<&str> = names.iter().map(|s| s.as_str()).collect();
    let mut p = Program::new(&refs);
    let pi = kernel == Kernel::Sh2;
    let ms: Vec<i32> = (-L..=L).collect();
    // Trig atoms.
    let trig_atoms = |p: &mut Program, form: Form| -> Vec<(Var, Cx)> {
        match form {
            Form::ThetaPhi => {
                let (c, s) = half_angle(p, 0);
                let u = unit(p, 1);
                vec![atom("C", c), atom("S", s), atom("u", u)]
            }
            Form::Euler => {
                let (c, s) = half_angle(p, 1);
                let u = unit(p, 0);
                let v = unit(p, 2);
                vec![atom("C", c), atom("S", s), atom("u", u), atom("v", v)]
            }
            _ => unreachable!(),
        }
    };
    let mut vals: Vec<Cx> = Vec::new();
    let mut normalizes = false;
    match (kernel, form) {
        (_, Form::ThetaPhi | Form::Euler) => {
            let atoms = trig_atoms(&mut p, form);
            let polys: Vec<Poly> = match kernel {
                Kernel::Sh2 => f.sh2(form).to_vec(),
                Kernel::WignerD2 => f.wigner(form).iter().flatten().cloned().collect(),
            };
            for y in &polys {
                vals.push(p.eval_poly(y, &atoms, pi));
            }
        }
        (Kernel::Sh2, Form::Quaternion) => {
            let atoms = quaternion_atoms(&mut p);
            let k = Num::sqrt_rat(Rational::new(5, 4));
            for &m in &ms {
                let y = wigner_formal(m, -2, true).scale(&k);
                vals.push(p.eval_poly(&y, &atoms, true));
            }
            normalizes = true;
        }
        (Kernel::WignerD2, Form::Quaternion) => {
            let atoms = quaternion_atoms(&mut p);
            for &a in &ms {
                for &b in &ms {
                    vals.push(p.eval_poly(&wigner_formal(a, b, false), &atoms, false));
                }
            }
            normalizes = true;
        }
        (Kernel::Sh2, Form::Matrix) => {
            // w_j = F_j0 + i F_j1 = (x̂ + iŷ)_j.
            let mut atoms = Vec::new();
            for j in 0..3 {
                let (x, y) = (p.input(3 * j), p.input(3 * j + 1));
                atoms.push(atom(
                    &format!("t{j}"),
                    Cx {
                        re: Some(x),
                        im: Some(y),
                    },
                ));
            }
            for a in &f.sh2_tensors {
                let mut y = Poly::zero();
                for (j, row) in a.iter().enumerate() {
                    for (k, c) in row.iter().enumerate() {
                        y = y
                            + (&Poly::var(&format!("t{j}")) * &Poly::var(&format!("t{k}")))
                                .scale(c);
                    }
                }
                vals.push(p.eval_poly(&y, &atoms, true));
            }
        }
        (Kernel::WignerD2, Form::Matrix) => {
            let atoms: Vec<(Var, Cx)> = (0..9)
                .map(|i| {
                    let id = p.input(i);
                    (derive::fvar(i / 3, i % 3), Cx::real(id))
                })
                .collect();
            for row in f.wigner(Form::Matrix) {
                for d in row {
                    vals.push(p.eval_poly(d, &atoms, false));
                }
            }
        }
    }
    if normalizes {
        normalize(&mut p, &mut vals);
    }
    emit_outputs(&mut p, &vals);
    KernelProgram {
        kernel,
        form,
        program: p,
        normalizes,
    }
}

/// Proves that a kernel's program evaluates exactly to the derived form.
pub fn prove(kp: &KernelProgram, f: &Forms) -> Proof {
    let result = prove_inner(kp, f);
    Proof {
        id: format!("kernel.{}", kp.fn_name()),
        equation: String::new(),
        statement: format!(
            "the emitted program `{}` ({} operations) evaluates exactly to the derived {} form{}",
            kp.fn_name(),
            kp.program.nodes.len(),
            kp.form.name(),
            if kp.normalizes { ", divided by (q·q)²" } else { "" }
        ),
        method: "symbolic evaluation of the straight-line program back to exact polynomials; trig nodes map to C, S, e^{iα}".into(),
        holds: result.is_ok(),
        expected: true,
        terms: *result.as_ref().unwrap_or(&0),
    }
}

fn prove_inner(kp: &KernelProgram, f: &Forms) -> Result<usize, String> {
    let (inputs, target): (Vec<Poly>, Vec<Poly>) = {
        let names = input_names(kp.form);
        let inputs = match kp.form {
            Form::ThetaPhi | Form::Euler => names.iter().map(|_| Poly::zero()).collect(),
            Form::Quaternion => names.iter().map(|n| Poly::var(n)).collect(),
            Form::Matrix => (0..9)
                .map(|i| Poly::var_pow(derive::fvar(i / 3, i % 3), 1))
                .collect(),
        };
        let target = match kp.kernel {
            Kernel::Sh2 => f.sh2(kp.form).to_vec(),
            Kernel::WignerD2 => f.wigner(kp.form).iter().flatten().cloned().collect(),
        };
        (inputs, target)
    };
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
    let trig = move |input: usize, halved: bool| -> (Poly, Poly) {
        match (form, input, halved) {
            (Form::ThetaPhi, 0, true) | (Form::Euler, 1, true) => (Poly::var("S"), Poly::var("C")),
            (Form::ThetaPhi, 1, false) | (Form::Euler, 0, false) => unit("u"),
            (Form::Euler, 2, false) => unit("v"),
            _ => panic!("s2l2-codegen: unexpected trig node"),
        }
    };
    let ev = kp.program.eval_symbolic(&inputs, &trig)?;
    let (outs, recips) = (ev.outputs, ev.reciprocals);
    let want_pi = (kp.kernel == Kernel::Sh2) as u32;
    let rho = Poly::var("rho");
    if kp.normalizes {
        let n2 = derive::quat_norm2();
        if recips.len() != 1 || recips[0] != n2.pow(2) {
            return Err("the reciprocal is not 1/(q·q)²".into());
        }
    } else if !recips.is_empty() {
        return Err("unexpected reciprocal".into());
    }
    let mut terms = 0;
    for (i, t) in target.iter().enumerate() {
        for (part, (got, pw)) in [t.re(), t.im()]
            .into_iter()
            .zip([&outs[2 * i], &outs[2 * i + 1]])
        {
            if !part.is_zero() && *pw != want_pi {
                return Err(format!("output {i}: wrong power of 1/√π"));
            }
            let want = if kp.normalizes { &part * &rho } else { part };
            let diff = match kp.form {
                Form::ThetaPhi | Form::Euler => (got - &want).reduce_half_angle(),
                _ => got - &want,
            };
            terms += got.n_terms();
            if !diff.is_zero() {
                return Err(format!("output {} differs from the derivation", 2 * i));
            }
        }
    }
    let _ = idx;
    Ok(terms)
}
