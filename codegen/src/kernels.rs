//! The kernels: one straight-line [`Program`] per (kernel, form), built from the
//! derived polynomials in a structured way (complex products of `R_a`, `R_b`,
//! `x̂ + iŷ`, `e^{iφ}`…); [`crate::kernel_proofs`] proves each equal to the
//! derivation by symbolic evaluation.

use crate::derive::{self, idx, Form, Forms, L};
use crate::exact::{Num, Poly, Rational, Var};
use crate::ir::{Cx, Id, Node, Order, Program};

/// A kernel family.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Kernel {
    /// ₂Y₂ₘ, m = −2…2: 5 complex outputs.
    Sh2,
    /// D²_{m′m}: 5×5 complex outputs.
    WignerD2,
    /// S2L2 encode (Eq. 8): frame and Stokes `s0…s3` → `r0…r11`.
    Encode,
    /// S2L2 decode (Eq. 9): frame and `r0…r11` → Stokes `s0…s3`.
    Decode,
    /// A frame field's frame at a unit direction ω: the columns `(x̂, ŷ, ω̂)`.
    Frame,
}

impl Kernel {
    /// Every kernel.
    pub const ALL: [Kernel; 5] = [
        Kernel::Sh2,
        Kernel::WignerD2,
        Kernel::Encode,
        Kernel::Decode,
        Kernel::Frame,
    ];

    /// Option/CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Sh2 => "sh2",
            Kernel::WignerD2 => "wigner_d2",
            Kernel::Encode => "encode",
            Kernel::Decode => "decode",
            Kernel::Frame => "frame",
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
            Kernel::Encode | Kernel::Decode => &S2L2_FORMS,
            Kernel::WignerD2 => &[Form::Euler, Form::Quaternion, Form::Matrix],
            Kernel::Frame => &FRAME_FORMS,
        }
    }
}

/// Forms of encode and decode: the frame forms and the direction-plus-field forms.
const S2L2_FORMS: [Form; 7] = [
    Form::ThetaPhi,
    Form::Euler,
    Form::Quaternion,
    Form::Matrix,
    Form::Upper,
    Form::GeodesicLower,
    Form::DuffLower,
];

/// Forms of the frame kernels: the trig- and sqrt-free fields, then those
/// through one square root.
const FRAME_FORMS: [Form; 6] = [
    Form::Upper,
    Form::GeodesicLower,
    Form::DuffLower,
    Form::ThetaPhiField,
    Form::PhiThetaField,
    Form::Perspective,
];

/// A built kernel.
#[derive(Clone, Debug)]
pub struct KernelProgram {
    /// Which kernel.
    pub kernel: Kernel,
    /// Which input form.
    pub form: Form,
    /// The program; outputs are `Re, Im` pairs in row-major order.
    pub program: Program,
    /// Whether the outputs are divided by `(q·q)²` (quaternion forms; `q·q` for
    /// [`Kernel::Frame`]).
    pub normalizes: bool,
    /// The operation order its polynomials were built in.
    pub order: Order,
}

impl KernelProgram {
    /// `sh2_quaternion`, `wigner_d2_euler`, …
    pub fn fn_name(&self) -> String {
        format!("{}_{}", self.kernel.name(), self.form.name())
    }
}

/// Input names of a kernel in a form: the frame's, then the Stokes vector
/// (`s0…s3`, encode) or the S2L2 vector (`r0…r11`, decode).
pub fn input_names(kernel: Kernel, form: Form) -> Vec<String> {
    let mut names = frame_input_names(form);
    match kernel {
        Kernel::Encode => names.extend((0..4).map(|i| format!("s{i}"))),
        Kernel::Decode => names.extend((0..12).map(|i| format!("r{i}"))),
        _ => {}
    }
    names
}

/// Input names of a frame form.
pub fn frame_input_names(form: Form) -> Vec<String> {
    match form {
        Form::ThetaPhi => vec!["theta".into(), "phi".into()],
        Form::Euler => vec!["phi".into(), "theta".into(), "psi".into()],
        Form::Quaternion => (0..4).map(|i| format!("q{i}")).collect(),
        Form::Matrix => (0..3)
            .flat_map(|r| (0..3).map(move |c| format!("f{r}{c}")))
            .collect(),
        Form::Upper
        | Form::GeodesicLower
        | Form::DuffLower
        | Form::ThetaPhiField
        | Form::PhiThetaField => vec!["x".into(), "y".into(), "z".into()],
        Form::Perspective => ["x", "y", "z", "ux", "uy", "uz"].map(String::from).to_vec(),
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
fn quaternion_atoms(p: &mut Program, q: [Option<Id>; 4]) -> Vec<(Var, Cx)> {
    let ra = Cx { re: q[0], im: q[3] };
    let rb = Cx { re: q[2], im: q[1] };
    let (ra_c, rb_c) = (p.cconj(ra), p.cconj(rb));
    let sq = |p: &mut Program, x: Option<Id>| p.mul_opt(x, x);
    let (a0, a3) = (sq(p, q[0]), sq(p, q[3]));
    let (b2, b1) = (sq(p, q[2]), sq(p, q[1]));
    let ma = p.add_opt(a0, a3);
    let mb = p.add_opt(b2, b1);
    let real = |x: Option<Id>| Cx { re: x, im: None };
    vec![
        atom("t0", ra),
        atom("t1", ra_c),
        atom("t2", rb),
        atom("t3", rb_c),
        atom("t4", real(ma)),
        atom("t5", real(mb)),
    ]
}

/// The quaternion nodes of a quaternion or direction-plus-field form.
fn quaternion_nodes(p: &mut Program, form: Form) -> [Option<Id>; 4] {
    match derive::field_quaternion(form) {
        None => core::array::from_fn(|i| Some(p.input(i))),
        Some(q) => {
            let atoms: Vec<(Var, Cx)> = ["x", "y", "z"]
                .iter()
                .enumerate()
                .map(|(i, n)| {
                    let id = p.input(i);
                    atom(n, Cx::real(id))
                })
                .collect();
            q.map(|c| p.eval_poly(&c, &atoms, false).re)
        }
    }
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

fn normalize(p: &mut Program, q: [Option<Id>; 4], vals: &mut [Cx]) {
    let sq: Vec<_> = q.iter().map(|&x| p.mul_opt(x, x)).collect();
    let s01 = p.add_opt(sq[0], sq[1]);
    let s23 = p.add_opt(sq[2], sq[3]);
    let n = p.add_opt(s01, s23).expect("a non-zero quaternion");
    let n2 = p.mul(n, n);
    let rho = p.node(Node::Recip(n2));
    for v in vals.iter_mut() {
        v.re = v.re.map(|x| p.mul(x, rho));
        v.im = v.im.map(|x| p.mul(x, rho));
    }
}

/// The frame atoms of a form: half-angle and unit exponentials for the angle
/// forms, `R_a, R̄_a, R_b, R̄_b, |R_a|², |R_b|²` for quaternions, and for
/// matrices `w_j = (x̂ + iŷ)_j` (or its conjugate, `conj_w`) as t0…t2, or the
/// nine real entries as `F_rc` (`real_entries`).
fn frame_atoms(p: &mut Program, form: Form, conj_w: bool, real_entries: bool) -> Vec<(Var, Cx)> {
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
        Form::Quaternion | Form::Upper | Form::GeodesicLower | Form::DuffLower => {
            let q = quaternion_nodes(p, form);
            quaternion_atoms(p, q)
        }
        Form::Matrix if real_entries => (0..9)
            .map(|i| {
                let id = p.input(i);
                (derive::fvar(i / 3, i % 3), Cx::real(id))
            })
            .collect(),
        Form::ThetaPhiField | Form::PhiThetaField | Form::Perspective => {
            unreachable!("frame kernels only")
        }
        Form::Matrix => (0..3)
            .map(|j| {
                let (x, y) = (p.input(3 * j), p.input(3 * j + 1));
                let w = Cx {
                    re: Some(x),
                    im: Some(y),
                };
                atom(&format!("t{j}"), if conj_w { p.cconj(w) } else { w })
            })
            .collect(),
    }
}

/// `√π ₂Y₂ₘ` (or its conjugate) in the formal atoms of [`frame_atoms`].
fn sh2_formal(f: &Forms, form: Form, m: i32, conj: bool) -> Poly {
    match form {
        Form::ThetaPhi | Form::Euler => {
            let y = &f.sh2(form)[idx(m)];
            if conj {
                y.conj()
            } else {
                y.clone()
            }
        }
        // √π ₂Y₂ₘ = √(5/4) conj(D_{m,−2}).
        Form::Quaternion | Form::Upper | Form::GeodesicLower | Form::DuffLower => {
            wigner_formal(m, -2, !conj).scale(&Num::sqrt_rat(Rational::new(5, 4)))
        }
        Form::Matrix => {
            let a = &f.sh2_tensors[idx(m)];
            let mut y = Poly::zero();
            for (j, row) in a.iter().enumerate() {
                for (k, c) in row.iter().enumerate() {
                    let c = if conj { c.conj() } else { c.clone() };
                    y = y + (&Poly::var(&format!("t{j}")) * &Poly::var(&format!("t{k}"))).scale(&c);
                }
            }
            y
        }
        Form::ThetaPhiField | Form::PhiThetaField | Form::Perspective => {
            unreachable!("frame kernels only")
        }
    }
}

/// `√(4/5)`: `√(4π/5) · ₂Y₂ₘ = √(4/5) · √π ₂Y₂ₘ`.
pub(crate) fn s2l2_scale() -> Num {
    Num::sqrt_rat(Rational::new(4, 5))
}

/// The operation order chosen for a kernel in a form (`codegen/src/orders.rs`,
/// generated from measured f32 errors by `s2l2-codegen --write`); expanded when
/// the table has no entry.
pub fn chosen_order(kernel: Kernel, form: Form) -> Order {
    let name = format!("{}_{}", kernel.name(), form.name());
    crate::orders::CHOSEN
        .iter()
        .find(|(n, _)| *n == name)
        .map_or(Order::Expanded, |&(_, o)| o)
}

/// The source of the compiled-in order table (to detect that `--write` changed it).
pub const ORDERS_RS: &str = include_str!("orders.rs");

/// Builds the program of a kernel in a form, in its [`chosen_order`].
pub fn build(kernel: Kernel, form: Form, f: &Forms) -> KernelProgram {
    build_with(kernel, form, f, chosen_order(kernel, form))
}

/// Builds the program of a kernel in a form with the given operation order.
pub fn build_with(kernel: Kernel, form: Form, f: &Forms, order: Order) -> KernelProgram {
    if kernel == Kernel::Frame {
        if Form::SQRT_FIELDS.contains(&form) {
            return build_sqrt_frame(form, order);
        }
        return build_frame(form, order);
    }
    let names = input_names(kernel, form);
    let refs: Vec<&str> = names.iter().map(|s| s.as_str()).collect();
    let mut p = Program::new(&refs);
    p.order = order;
    let n_frame = frame_input_names(form).len();
    let ms: Vec<i32> = (-L..=L).collect();
    let quat = form == Form::Quaternion || derive::field_quaternion(form).is_some();
    let mut vals: Vec<Cx> = Vec::new();
    // Real pass-through outputs (r0, r11 or s0, s3) are added around `vals`.
    let mut passthrough: Option<(usize, usize)> = None;
    match kernel {
        Kernel::Sh2 => {
            let atoms = frame_atoms(&mut p, form, false, false);
            for &m in &ms {
                let y = sh2_formal(f, form, m, false);
                vals.push(p.eval_poly(&y, &atoms, true));
            }
        }
        Kernel::WignerD2 => {
            let atoms = frame_atoms(&mut p, form, false, true);
            for &a in &ms {
                for &b in &ms {
                    let d = match form {
                        Form::Quaternion => wigner_formal(a, b, false),
                        _ => f.wigner(form)[idx(a)][idx(b)].clone(),
                    };
                    vals.push(p.eval_poly(&d, &atoms, false));
                }
            }
        }
        Kernel::Encode => {
            // r_{2m+5} + i r_{2m+6} = √(4π/5) conj(₂Y₂ₘ(F)) (s1 + i s2).
            let mut atoms = frame_atoms(&mut p, form, true, false);
            let (s1, s2) = (p.input(n_frame + 1), p.input(n_frame + 2));
            atoms.push(atom(
                "t6",
                Cx {
                    re: Some(s1),
                    im: Some(s2),
                },
            ));
            for &m in &ms {
                let e = (&sh2_formal(f, form, m, true) * &Poly::var("t6")).scale(&s2l2_scale());
                vals.push(p.eval_poly(&e, &atoms, false));
            }
            passthrough = Some((n_frame, n_frame + 3));
        }
        Kernel::Decode => {
            // s1 + i s2 = √(4π/5) Σ_m ₂Y₂ₘ(F) (r_{2m+5} + i r_{2m+6}).
            let mut atoms = frame_atoms(&mut p, form, false, false);
            let mut sum = Poly::zero();
            for &m in &ms {
                let k = 2 * m + 5;
                let (re, im) = (
                    p.input(n_frame + k as usize),
                    p.input(n_frame + k as usize + 1),
                );
                let t = format!("t{}", 6 + idx(m));
                atoms.push(atom(
                    &t,
                    Cx {
                        re: Some(re),
                        im: Some(im),
                    },
                ));
                sum = sum + &sh2_formal(f, form, m, false) * &Poly::var(&t);
            }
            vals.push(p.eval_poly(&sum.scale(&s2l2_scale()), &atoms, false));
            passthrough = Some((n_frame, n_frame + 11));
        }
        Kernel::Frame => unreachable!("built by build_frame"),
    }
    if quat {
        let q = quaternion_nodes(&mut p, form);
        normalize(&mut p, q, &mut vals);
    }
    if let Some((first, _)) = passthrough {
        let x = p.input(first);
        p.output(Some(x));
    }
    emit_outputs(&mut p, &vals);
    if let Some((_, last)) = passthrough {
        let x = p.input(last);
        p.output(Some(x));
    }
    KernelProgram {
        kernel,
        form,
        program: p,
        normalizes: quat,
        order,
    }
}

/// The frame kernel of a direction form: `x̂, ŷ = R(q)ẑ-free columns / (q·q)` with the
/// field's quaternion `q(ω)`, and `ω̂ = ω` (the input, exact). Outputs column by column,
/// `cols[c][r] = F_rc`.
fn build_frame(form: Form, order: Order) -> KernelProgram {
    let mut p = Program::new(&["x", "y", "z"]);
    p.order = order;
    let q = quaternion_nodes(&mut p, form);
    let zero: Vec<(Var, Poly)> = (0..4)
        .filter(|&i| q[i].is_none())
        .map(|i| (Var::named(&format!("q{i}")), Poly::zero()))
        .collect();
    let atoms: Vec<(Var, Cx)> = (0..4)
        .filter_map(|i| q[i].map(|id| atom(&format!("q{i}"), Cx::real(id))))
        .collect();
    let rq = derive::matrix_of_quaternion();
    let rho = {
        let sq: Vec<_> = q.iter().map(|&x| p.mul_opt(x, x)).collect();
        let s01 = p.add_opt(sq[0], sq[1]);
        let s23 = p.add_opt(sq[2], sq[3]);
        let n = p.add_opt(s01, s23).expect("a non-zero quaternion");
        p.node(Node::Recip(n))
    };
    let mut outs = Vec::new();
    for c in 0..2 {
        for r in 0..3 {
            let entry = &rq[3 * r + c].1;
            let v = p.eval_poly(&entry.subst(&zero), &atoms, false).re;
            outs.push(v.map(|x| p.mul(x, rho)));
        }
    }
    for r in 0..3 {
        outs.push(Some(p.input(r)));
    }
    for o in outs {
        p.output(o);
    }
    KernelProgram {
        kernel: Kernel::Frame,
        form,
        program: p,
        normalizes: true,
        order,
    }
}

/// The frame kernels through one square root, outputs column by column:
/// θφ: `ρ = √(x² + y²)`, `x̂ = (z x/ρ, z y/ρ, −ρ)`, `ŷ = (−y/ρ, x/ρ, 0)` (Eq. 1a);
/// φθ: `(ŷ, −x̂)` of θφ (Eq. 1b); perspective: `c = u × ω`, `x̂ = c/|c|`,
/// `ŷ = ω × x̂` (Eq. 33). `ω̂ = ω` (the input) in each.
fn build_sqrt_frame(form: Form, order: Order) -> KernelProgram {
    let names = frame_input_names(form);
    let refs: Vec<&str> = names.iter().map(|s| s.as_str()).collect();
    let mut p = Program::new(&refs);
    p.order = order;
    let w: [Id; 3] = core::array::from_fn(|i| p.input(i));
    let cross = |p: &mut Program, a: [Id; 3], b: [Id; 3]| -> [Id; 3] {
        core::array::from_fn(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let l = p.mul(a[j], b[k]);
            let r = p.mul(a[k], b[j]);
            p.sub(l, r)
        })
    };
    let cols: [[Option<Id>; 3]; 3] = match form {
        Form::ThetaPhiField | Form::PhiThetaField => {
            let [x, y, z] = w;
            let (xx, yy) = (p.mul(x, x), p.mul(y, y));
            let r2 = p.add(xx, yy);
            let rho = p.node(Node::Sqrt(r2));
            let inv = p.node(Node::Recip(rho));
            let (zx, zy) = (p.mul(z, x), p.mul(z, y));
            let xh = [Some(p.mul(zx, inv)), Some(p.mul(zy, inv)), Some(p.neg(rho))];
            let yi = p.mul(y, inv);
            let yh = [Some(p.neg(yi)), Some(p.mul(x, inv)), None];
            let wc = w.map(Some);
            if form == Form::ThetaPhiField {
                [xh, yh, wc]
            } else {
                let nx = xh.map(|e| e.map(|e| p.neg(e)));
                [yh, nx, wc]
            }
        }
        Form::Perspective => {
            let u: [Id; 3] = core::array::from_fn(|i| p.input(3 + i));
            let c = cross(&mut p, u, w);
            let sq: Vec<Id> = c.iter().map(|&e| p.mul(e, e)).collect();
            let s01 = p.add(sq[0], sq[1]);
            let n2 = p.add(s01, sq[2]);
            let n = p.node(Node::Sqrt(n2));
            let inv = p.node(Node::Recip(n));
            let xh = c.map(|e| p.mul(e, inv));
            let yh = cross(&mut p, w, xh);
            [xh.map(Some), yh.map(Some), w.map(Some)]
        }
        _ => unreachable!("not a square-root field"),
    };
    for col in cols {
        for e in col {
            p.output(e);
        }
    }
    KernelProgram {
        kernel: Kernel::Frame,
        form,
        program: p,
        normalizes: false,
        order,
    }
}
