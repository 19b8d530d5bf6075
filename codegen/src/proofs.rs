//! Exact proofs of the identities of Appendix C, of the equality of every form
//! with every other, and checks of the paper's printed formulas.
//!
//! A proof is an exact polynomial identity `lhs − rhs = 0` after substitution and,
//! for trigonometric forms, reduction modulo `C² + S² = 1` (a canonical form,
//! see [`Poly::reduce_half_angle`]). Identities that hold for unit quaternions
//! only are proved in homogenized form (`… = (q·q)^k …`), which is a plain
//! polynomial identity. A *printed-formula check* records whether the formula
//! as printed in the supplement agrees with the derivation; those that disagree
//! are the errata.

use crate::derive::{self, idx, Form, Forms, L};
use crate::exact::{Num, Poly, Rational, Var};

/// One exact check.
#[derive(Clone, Debug)]
pub struct Proof {
    /// Stable identifier.
    pub id: String,
    /// Equation of the supplement it concerns (e.g. "17"), or "" for none.
    pub equation: String,
    /// What is claimed.
    pub statement: String,
    /// How it is checked.
    pub method: String,
    /// Whether the identity holds exactly.
    pub holds: bool,
    /// Whether it is expected to hold (false for printed formulas known to be wrong).
    pub expected: bool,
    /// Number of polynomial terms examined (size of the check).
    pub terms: usize,
}

impl Proof {
    /// Whether the outcome matches the expectation.
    pub fn ok(&self) -> bool {
        self.holds == self.expected
    }
}

struct Ctx {
    proofs: Vec<Proof>,
}

impl Ctx {
    #[allow(clippy::too_many_arguments)]
    fn check_all(
        &mut self,
        id: &str,
        eq: &str,
        statement: &str,
        method: &str,
        pairs: Vec<(Poly, Poly)>,
        expected: bool,
    ) {
        let mut holds = true;
        let mut terms = 0;
        for (l, r) in pairs {
            terms += l.n_terms() + r.n_terms();
            if !(&l - &r).is_zero() {
                holds = false;
            }
        }
        self.proofs.push(Proof {
            id: id.into(),
            equation: eq.into(),
            statement: statement.into(),
            method: method.into(),
            holds,
            expected,
            terms,
        });
    }
}

fn red(p: &Poly) -> Poly {
    p.reduce_half_angle()
}

fn var(n: &str) -> Poly {
    Poly::var(n)
}

fn ms() -> impl Iterator<Item = i32> + Clone {
    -L..=L
}

/// `σ = s1 + i s2`.
fn sigma() -> Poly {
    &var("s1") + &var("s2").scale(&Num::i())
}

/// `√(4π/5) · conj(₂Y₂ₘ) σ` = `√(4/5) · conj(√π ₂Y₂ₘ) σ`: the complex pair (r_{2m+5}, r_{2m+6}) of Eq. (8).
fn encode(y: &Poly) -> Poly {
    (&y.conj() * &sigma()).scale(&Num::sqrt_rat(Rational::new(4, 5)))
}

/// Runs every proof and check.
pub fn prove_all(f: &Forms) -> Vec<Proof> {
    let mut cx = Ctx { proofs: Vec::new() };
    let q2e = derive::quaternion_of_euler();
    let h = derive::full_to_half_angles();
    let rq = derive::matrix_of_quaternion();
    let re = derive::matrix_of_euler();
    let n2 = derive::quat_norm2();
    // D² and ₂Y₂ₘ are homogeneous of degree 4 in q, so products of two of them
    // scale like |q|⁸ = (q·q)⁴.
    let n8 = n2.pow(4);
    let prod = derive::quaternion_product();
    let second = derive::as_second_quaternion();

    // ---- forms of ₂Y₂ₘ -------------------------------------------------------
    let y_tp = f.sh2(Form::ThetaPhi);
    let y_eu = f.sh2(Form::Euler);
    let y_q = f.sh2(Form::Quaternion);
    let y_m = f.sh2(Form::Matrix);
    cx.check_all(
        "sh2.euler_eq_theta_phi",
        "4",
        "₂Y₂ₘ(R_z(φ)R_y(θ)R_z(0)) = ₂Y₂ₘ(θ, φ): the Euler form at ψ = 0 is the θφ form",
        "substitute v = e^{iψ} = 1",
        y_eu.iter()
            .zip(y_tp)
            .map(|(e, t)| (e.subst(&[(Var::named("v"), Poly::int(1))]), t.clone()))
            .collect(),
        true,
    );
    cx.check_all(
        "sh2.quaternion_eq_euler",
        "7",
        "₂Y₂ₘ(q(φ, θ, ψ)) = ₂Y₂ₘ(θ, φ) e^{−2iψ} (quaternion form = Euler form)",
        "substitute q0..q3 of R_z(φ)R_y(θ)R_z(ψ) in C, S, a = e^{iφ/2}, b = e^{iψ/2}; u → a², v → b²; reduce C² + S² = 1",
        y_q.iter().zip(y_eu).map(|(q, e)| (red(&q.subst(&q2e)), red(&e.subst(&h)))).collect(),
        true,
    );
    cx.check_all(
        "sh2.matrix_eq_quaternion",
        "",
        "₂Y₂ₘ(R(q)) via the matrix form = quaternion form (homogeneous degree 4)",
        "substitute the degree-2 homogeneous rotation matrix R(q) into the quadratic form in x̂ + iŷ",
        y_m.iter().zip(y_q).map(|(m, q)| (m.subst(&rq), q.clone())).collect(),
        true,
    );
    cx.check_all(
        "sh2.matrix_eq_euler",
        "",
        "₂Y₂ₘ(R_z(φ)R_y(θ)R_z(ψ)) via the matrix form = Euler form",
        "substitute R_z(φ)R_y(θ)R_z(ψ) in C, S, u, v; reduce C² + S² = 1",
        y_m.iter()
            .zip(y_eu)
            .map(|(m, e)| (red(&m.subst(&re)), red(e)))
            .collect(),
        true,
    );
    cx.check_all(
        "sh2.matrix_eq_theta_phi",
        "",
        "the matrix form on the θφ frame field F_θφ = R_z(φ)R_y(θ) equals the θφ form",
        "substitute R_z(φ)R_y(θ) (v = 1); reduce C² + S² = 1",
        y_m.iter()
            .zip(y_tp)
            .map(|(m, t)| {
                (
                    red(&m.subst(&re).subst(&[(Var::named("v"), Poly::int(1))])),
                    red(t),
                )
            })
            .collect(),
        true,
    );
    // Quaternion ↔ θφ directly (ψ = 0 ⇒ b = 1).
    cx.check_all(
        "sh2.quaternion_eq_theta_phi",
        "",
        "₂Y₂ₘ(q(φ, θ, 0)) = ₂Y₂ₘ(θ, φ)",
        "substitute q of R_z(φ)R_y(θ) (b = 1), u → a²; reduce",
        y_q.iter()
            .zip(y_tp)
            .map(|(q, t)| {
                let b1 = [(Var::named("b"), Poly::int(1))];
                (red(&q.subst(&q2e).subst(&b1)), red(&t.subst(&h)))
            })
            .collect(),
        true,
    );
    // Links ₂Y and D.
    let d_eu = f.wigner(Form::Euler);
    let d_q = f.wigner(Form::Quaternion);
    let d_m = f.wigner(Form::Matrix);
    let k = Num::sqrt_rat(Rational::new(5, 4));
    cx.check_all(
        "sh2.is_conj_d_m_minus2",
        "",
        "₂Y₂ₘ(F) = √(5/(4π)) · conj(D²_{m,−2}(F)) (Goldberg's sum vs Wigner's sum, Euler form)",
        "compare polynomials in C, S, u, v after reduction",
        ms().map(|m| {
            (
                red(&y_eu[idx(m)]),
                red(&d_eu[idx(m)][idx(-2)].conj().scale(&k)),
            )
        })
        .collect(),
        true,
    );
    // Spin law.
    let rz = [
        (Var::named("p0"), var("c")),
        (Var::named("p1"), Poly::zero()),
        (Var::named("p2"), Poly::zero()),
        (Var::named("p3"), var("s")),
    ];
    let qr: Vec<(Var, Poly)> = prod.iter().map(|(v, p)| (*v, p.subst(&rz))).collect();
    let phase = (&var("c") - &var("s").scale(&Num::i())).pow(4); // e^{−2iψ} in half-angle c, s
    cx.check_all(
        "sh2.spin_law",
        "2",
        "₂Y₂ₘ(F R_z(ψ)) = e^{−2iψ} ₂Y₂ₘ(F) (spin weight 2; Eq. 2's rotator)",
        "quaternion form with q ⊗ (cos ψ/2, 0, 0, sin ψ/2); e^{−2iψ} = (cos ψ/2 − i sin ψ/2)^4; both sides homogeneous of degree 4 in (c, s)",
        y_q.iter().map(|y| (y.subst(&qr), y * &phase)).collect(),
        true,
    );

    // Frame independence of S2L2: the same physical Stokes vector written in
    // F R_z(ψ) has s1 + i s2 multiplied by e^{−2iψ} (Eq. 2) and encodes to the
    // same numbers as in F.
    let sigma_rot = &sigma() * &phase;
    let cs2 = (&var("c").pow(2) + &var("s").pow(2)).pow(4);
    cx.check_all(
        "s2l2.frame_independence",
        "8",
        "S2L2([s]_{F R_z(ψ)}; F R_z(ψ)) = S2L2([s]_F; F): the representation does not depend on the frame",
        "quaternion form with q ⊗ (cos ψ/2, 0, 0, sin ψ/2) and s1 + i s2 → e^{−2iψ}(s1 + i s2); homogeneous in (c, s): both sides carry (c² + s²)⁴",
        y_q.iter()
            .map(|y| {
                let lhs = (&y.subst(&qr).conj() * &sigma_rot).scale(&Num::sqrt_rat(Rational::new(4, 5)));
                (lhs, &encode(y) * &cs2)
            })
            .collect(),
        true,
    );

    // ---- forms of D² ---------------------------------------------------------
    cx.check_all(
        "wigner.quaternion_eq_euler",
        "",
        "D²_{m′m}(q(φ, θ, ψ)) = e^{−im′φ} d²_{m′m}(θ) e^{−imψ} (quaternion form = Euler form)",
        "substitute q of R_z(φ)R_y(θ)R_z(ψ); u → a², v → b²; reduce",
        ms().flat_map(|a| ms().map(move |b| (a, b)))
            .map(|(a, b)| {
                (
                    red(&d_q[idx(a)][idx(b)].subst(&q2e)),
                    red(&d_eu[idx(a)][idx(b)].subst(&h)),
                )
            })
            .collect(),
        true,
    );
    cx.check_all(
        "wigner.matrix_eq_quaternion",
        "",
        "D²(R(q)) via the matrix form ⟨T_{m′}, R T_m Rᵀ⟩ = quaternion form",
        "substitute R(q) (homogeneous); compare",
        ms().flat_map(|a| ms().map(move |b| (a, b)))
            .map(|(a, b)| (d_m[idx(a)][idx(b)].subst(&rq), d_q[idx(a)][idx(b)].clone()))
            .collect(),
        true,
    );
    cx.check_all(
        "wigner.matrix_eq_euler",
        "",
        "D²(R_z(φ)R_y(θ)R_z(ψ)) via the matrix form = Euler form",
        "substitute R_z(φ)R_y(θ)R_z(ψ) in C, S, u, v; reduce",
        ms().flat_map(|a| ms().map(move |b| (a, b)))
            .map(|(a, b)| {
                (
                    red(&d_m[idx(a)][idx(b)].subst(&re)),
                    red(&d_eu[idx(a)][idx(b)]),
                )
            })
            .collect(),
        true,
    );
    let dq_p: Vec<Vec<Poly>> = d_q
        .iter()
        .map(|r| r.iter().map(|x| x.subst(&second)).collect())
        .collect();
    let dq_prod: Vec<Vec<Poly>> = d_q
        .iter()
        .map(|r| r.iter().map(|x| x.subst(&prod)).collect())
        .collect();
    cx.check_all(
        "wigner.representation",
        "",
        "D²(q ⊗ p) = D²(q) D²(p) (representation property; D(R₁R₂) = D(R₁)D(R₂))",
        "exact identity of polynomials in q0..q3, p0..p3 (degree 4 + 4)",
        ms().flat_map(|a| ms().map(move |b| (a, b)))
            .map(|(a, b)| {
                let rhs = ms().fold(Poly::zero(), |acc, c| {
                    acc + &d_q[idx(a)][idx(c)] * &dq_p[idx(c)][idx(b)]
                });
                (dq_prod[idx(a)][idx(b)].clone(), rhs)
            })
            .collect(),
        true,
    );
    let neg: Vec<(Var, Poly)> = (0..4)
        .map(|i| (Var::named(&format!("q{i}")), -var(&format!("q{i}"))))
        .collect();
    cx.check_all(
        "wigner.double_cover",
        "",
        "D²(−q) = D²(q) and ₂Y₂ₘ(−q) = ₂Y₂ₘ(q)",
        "substitute q → −q",
        d_q.iter()
            .flatten()
            .chain(y_q.iter())
            .map(|x| (x.subst(&neg), x.clone()))
            .collect(),
        true,
    );
    cx.check_all(
        "wigner.unitarity",
        "32",
        "Σ_m D_{im} conj(D_{jm}) = δ_ij (D D† = I; homogenized: = δ_ij (q·q)^4)",
        "exact identity in q0..q3",
        ms().flat_map(|a| ms().map(move |b| (a, b)))
            .map(|(i, j)| {
                let lhs = ms().fold(Poly::zero(), |acc, m| {
                    acc + &d_q[idx(i)][idx(m)] * &d_q[idx(j)][idx(m)].conj()
                });
                (lhs, if i == j { n8.clone() } else { Poly::zero() })
            })
            .collect(),
        true,
    );
    cx.check_all(
        "wigner.unitarity_columns",
        "",
        "Σ_m conj(D_{mi}) D_{mj} = δ_ij (D† D = I)",
        "exact identity in q0..q3",
        ms().flat_map(|a| ms().map(move |b| (a, b)))
            .map(|(i, j)| {
                let lhs = ms().fold(Poly::zero(), |acc, m| {
                    acc + &d_q[idx(m)][idx(i)].conj() * &d_q[idx(m)][idx(j)]
                });
                (lhs, if i == j { n8.clone() } else { Poly::zero() })
            })
            .collect(),
        true,
    );
    cx.check_all(
        "printed.eq32",
        "32",
        "as printed: Σ_m D_{im} conj(D_{mj}) = δ_ij",
        "exact identity in q0..q3 (fails: the printed index order is that of D·conj(D), not D·D†)",
        ms().flat_map(|a| ms().map(move |b| (a, b)))
            .map(|(i, j)| {
                let lhs = ms().fold(Poly::zero(), |acc, m| {
                    acc + &d_q[idx(i)][idx(m)] * &d_q[idx(m)][idx(j)].conj()
                });
                (lhs, if i == j { n8.clone() } else { Poly::zero() })
            })
            .collect(),
        false,
    );
    cx.check_all(
        "wigner.conjugation_symmetry",
        "",
        "conj(D_{m′m}) = (−1)^{m′+m} D_{−m′,−m}",
        "exact identity in q0..q3",
        ms().flat_map(|a| ms().map(move |b| (a, b)))
            .map(|(a, b)| {
                let s = if (a + b).rem_euclid(2) == 0 { 1 } else { -1 };
                (
                    d_q[idx(a)][idx(b)].conj(),
                    d_q[idx(-a)][idx(-b)].scale_rat(Rational::int(s)),
                )
            })
            .collect(),
        true,
    );

    // ---- Appendix C identities -----------------------------------------------
    let quarter_pi5 = Poly::constant(Num::frac(5, 4)); // 5/(4π) · π
    cx.check_all(
        "sh2.sum_squares_theta_phi",
        "17",
        "Σ_m |₂Y₂ₘ(θ, φ)|² = 5/(4π)",
        "θφ form; reduce C² + S² = 1",
        vec![(
            red(&y_tp.iter().fold(Poly::zero(), |acc, y| acc + y * &y.conj())),
            quarter_pi5.clone(),
        )],
        true,
    );
    cx.check_all(
        "sh2.sum_squares_quaternion",
        "17",
        "Σ_m |₂Y₂ₘ(q)|² = 5/(4π) (homogenized: (5/(4π)) (q·q)^4)",
        "quaternion form; exact identity in q0..q3",
        vec![(
            y_q.iter().fold(Poly::zero(), |acc, y| acc + y * &y.conj()),
            &quarter_pi5 * &n8,
        )],
        true,
    );
    let dec = |ys: &[Poly]| -> Poly {
        ys.iter()
            .fold(Poly::zero(), |acc, y| acc + y * &encode(y))
            .scale(&Num::sqrt_rat(Rational::new(4, 5)))
    };
    cx.check_all(
        "s2l2.left_inverse",
        "18",
        "S2L2Inv(S2L2(s; F); F) = s: √(4π/5) Σ_m ₂Y₂ₘ(F) · √(4π/5) conj(₂Y₂ₘ(F)) (s1 + i s2) = s1 + i s2",
        "quaternion form (homogenized by (q·q)^4) and θφ form (reduced)",
        vec![(dec(y_q), &sigma() * &n8), (red(&dec(y_tp)), sigma())],
        true,
    );
    let norm = |ys: &[Poly]| {
        ys.iter()
            .fold(Poly::zero(), |acc, y| acc + &encode(y) * &encode(y).conj())
    };
    let s12 = &var("s1").pow(2) + &var("s2").pow(2);
    cx.check_all(
        "s2l2.norm_preservation",
        "19",
        "Σ_{i=1}^{10} r_i² = s1² + s2²",
        "quaternion form (homogenized) and θφ form (reduced)",
        vec![(norm(y_q), &s12 * &n8), (red(&norm(y_tp)), s12.clone())],
        true,
    );
    let z = &var("z1") + &var("z2").scale(&Num::i());
    let zmap = [
        (Var::named("s1"), (&z * &sigma()).re()),
        (Var::named("s2"), (&z * &sigma()).im()),
    ];
    cx.check_all(
        "s2l2.complex_linearity",
        "23",
        "r′_{2k−1} + i r′_{2k} = z (r_{2k−1} + i r_{2k}), k = 1…5, where r′ = S2L2(z·s)",
        "substitute s1 + i s2 → z (s1 + i s2) with z = z1 + i z2; exact identity",
        y_q.iter()
            .map(|y| (encode(y).subst(&zmap), &z * &encode(y)))
            .collect(),
        true,
    );
    // Printed (23): z (r_{2k} + r_{2k+1}).
    cx.check_all(
        "printed.eq23",
        "23",
        "as printed: r′_{2k−1} + i r′_{2k} = z (r_{2k} + r_{2k+1})",
        "with r_j the real components; exact identity (fails)",
        {
            let rs: Vec<Poly> = y_q
                .iter()
                .flat_map(|y| [encode(y).re(), encode(y).im()])
                .collect();
            (0..5)
                .map(|k| {
                    let lhs = &encode(&y_q[k]).subst(&zmap);
                    let next = if 2 * k + 2 < rs.len() {
                        rs[2 * k + 2].clone()
                    } else {
                        Poly::zero()
                    };
                    (lhs.clone(), &z * &(&rs[2 * k + 1] + &next))
                })
                .collect()
        },
        false,
    );
    // Rotation property (26) and global conversion (25).
    let yq_p: Vec<Poly> = y_q.iter().map(|y| y.subst(&second)).collect();
    let yq_prod: Vec<Poly> = y_q.iter().map(|y| y.subst(&prod)).collect();
    cx.check_all(
        "sh2.rotation_property",
        "26",
        "₂Y₂ₘ(R F) = Σ_{m′} conj(D_{mm′}(R)) ₂Y₂ₘ′(F)",
        "R = R(q), F = R(p): exact identity in q0..q3, p0..p3",
        ms().map(|m| {
            let rhs = ms().fold(Poly::zero(), |acc, mp| {
                acc + &d_q[idx(m)][idx(mp)].conj() * &yq_p[idx(mp)]
            });
            (yq_prod[idx(m)].clone(), rhs)
        })
        .collect(),
        true,
    );
    cx.check_all(
        "printed.eq26",
        "26",
        "as printed: ₂Y_lm(R F) = Σ_{m′} conj(D_{mm′}(R)) ₂Y_lm(F) (the summand's last index is m, not m′)",
        "exact identity (fails)",
        ms().map(|m| {
            let rhs = ms().fold(Poly::zero(), |acc, mp| acc + &d_q[idx(m)][idx(mp)].conj() * &yq_p[idx(m)]);
            (yq_prod[idx(m)].clone(), rhs)
        })
        .collect(),
        false,
    );
    cx.check_all(
        "s2l2.global_conversion",
        "25",
        "S2L2(R_S s): r′_{2m+5} + i r′_{2m+6} = Σ_{m′} D_{mm′}(R) (r_{2m′+5} + i r_{2m′+6})",
        "R = R(q), F = R(p); exact identity",
        ms().map(|m| {
            let rhs = ms().fold(Poly::zero(), |acc, mp| {
                acc + &d_q[idx(m)][idx(mp)] * &encode(&yq_p[idx(mp)])
            });
            (encode(&yq_prod[idx(m)]), rhs)
        })
        .collect(),
        true,
    );
    cx.check_all(
        "printed.eq27",
        "27",
        "as printed (last line): Σ_{m′} D_{mm′}(R) (r_{2m+5} + i r_{2m+6})",
        "exact identity (fails: the index of r must be m′)",
        ms().map(|m| {
            let rhs = ms().fold(Poly::zero(), |acc, mp| {
                acc + &d_q[idx(m)][idx(mp)] * &encode(&yq_p[idx(m)])
            });
            (encode(&yq_prod[idx(m)]), rhs)
        })
        .collect(),
        false,
    );
    // Orthogonality of R_S2L2 (Eqs. 28–31): blocks R2x2(z) = [[Re z, −Im z], [Im z, Re z]].
    let block = |z: &Poly| [[z.re(), -z.im()], [z.im(), z.re()]];
    let mut rrt = Vec::new();
    let mut rrt_printed = Vec::new();
    for i in ms() {
        for j in ms() {
            for (a, b) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                let mut s = Poly::zero();
                let mut sp = Poly::zero();
                for m in ms() {
                    let bi = block(&d_q[idx(i)][idx(m)]);
                    let bj = block(&d_q[idx(j)][idx(m)]);
                    let bmj = block(&d_q[idx(m)][idx(j)]);
                    for c in 0..2 {
                        s = s + &bi[a][c] * &bj[b][c];
                        sp = sp + &bi[a][c] * &bmj[b][c];
                    }
                }
                let id = if i == j && a == b {
                    n8.clone()
                } else {
                    Poly::zero()
                };
                rrt.push((s, id.clone()));
                rrt_printed.push((sp, id));
            }
        }
    }
    cx.check_all(
        "s2l2.rotation_orthogonal",
        "28-31",
        "R_S2L2(R) R_S2L2(R)ᵀ = I (12×12; the 10×10 block Σ_m R²ˣ²(D_im) R²ˣ²(D_jm)ᵀ = δ_ij I₂), hence d_S2L2 is rotation invariant",
        "exact identity in q0..q3 (homogenized)",
        rrt,
        true,
    );
    cx.check_all(
        "printed.eq31",
        "31",
        "as printed: Σ_m R²ˣ²(D_im) R²ˣ²(D_mj)ᵀ = δ_ij I₂",
        "exact identity (fails: the second factor must be D_jm)",
        rrt_printed,
        false,
    );
    field_checks(&mut cx);
    printed_checks(&mut cx, f);
    cx.proofs
}

/// The supplement's printed closed forms, transcribed literally.
fn printed_checks(cx: &mut Ctx, f: &Forms) {
    let y_tp = f.sh2(Form::ThetaPhi);
    let y_q = f.sh2(Form::Quaternion);
    let ct = &var("C").pow(2) - &var("S").pow(2);
    let st = (&var("C") * &var("S")).scale_rat(Rational::int(2));
    let u = |e: i8| Poly::var_pow(Var::named("u"), e);
    let sq = |p: i128, q: i128| Num::sqrt_rat(Rational::new(p, q));
    let one = Poly::int(1);
    // Eq. (3), times √π.
    let eq3 = [
        (&(&one + &ct.scale_rat(Rational::int(2))) + &ct.pow(2)).scale(&sq(5, 64)) * u(-2),
        (&st * &(-one.clone() - ct.clone())).scale(&sq(5, 16)) * u(-1),
        st.pow(2).scale(&sq(15, 32)),
        (&st * &(&ct - &one)).scale(&sq(5, 16)) * u(1),
        (&(&one - &ct.scale_rat(Rational::int(2))) + &ct.pow(2)).scale(&sq(5, 64)) * u(2),
    ];
    cx.check_all(
        "printed.eq3",
        "3",
        "Eq. (3a–e) as printed = Goldberg's sum for s = 2, ℓ = 2",
        "cos θ = C² − S², sin θ = 2CS; reduce",
        eq3.iter()
            .zip(y_tp)
            .map(|(p, y)| (red(p), red(y)))
            .collect(),
        true,
    );
    // Eq. (7) as printed, times √π.
    let (a, b) = (derive::ra(), derive::rb());
    let eq7 = [
        a.pow(4).scale(&sq(5, 4)),
        (&a.pow(3) * &b).scale(&-sq(5, 1)),
        (&a.pow(2) * &b.pow(2)).scale(&sq(15, 2)),
        (&a * &b.pow(3)).scale(&-sq(5, 1)),
        b.pow(4).scale(&sq(5, 4)),
    ];
    cx.check_all(
        "printed.eq7",
        "7",
        "Eq. (7a–e) as printed (R_a = q0 + i q3, R_b = q2 + i q1) = ₂Y₂ₘ(q) of Eq. (4)",
        "exact identity in q0..q3 (fails)",
        eq7.iter()
            .zip(y_q)
            .map(|(p, y)| (p.clone(), y.clone()))
            .collect(),
        false,
    );
    cx.check_all(
        "printed.eq7_conjugated",
        "7",
        "the complex conjugate of Eq. (7) = ₂Y₂ₘ(q) of Eq. (4), i.e. Eq. (7) holds with R̄_a, R̄_b",
        "exact identity in q0..q3",
        eq7.iter()
            .zip(y_q)
            .map(|(p, y)| (p.conj(), y.clone()))
            .collect(),
        true,
    );
    // Eqs. (13)–(15), times π.
    let abs2 = |m: i32| &y_tp[idx(m)] * &y_tp[idx(m)].conj();
    let c2 = ct.pow(2);
    let s2 = st.pow(2);
    cx.check_all(
        "printed.eq13",
        "13",
        "|₂Y₂,₋₂|² + |₂Y₂₂|² = (5/(32π)) [(1 + cos²θ)² + 4 cos²θ]",
        "reduce",
        vec![(
            red(&(abs2(-2) + abs2(2))),
            red(&(&(&one + &c2).pow(2) + &c2.scale_rat(Rational::int(4)))
                .scale_rat(Rational::new(5, 32))),
        )],
        true,
    );
    cx.check_all(
        "printed.eq14",
        "14",
        "|₂Y₂,₋₁|² + |₂Y₂₁|² = (5/(8π)) sin²θ (1 + cos²θ) (printed without the θ of sin²θ)",
        "reduce",
        vec![(
            red(&(abs2(-1) + abs2(1))),
            red(&(&s2 * &(&one + &c2)).scale_rat(Rational::new(5, 8))),
        )],
        true,
    );
    cx.check_all(
        "printed.eq15",
        "15",
        "|₂Y₂₀|² = (15/(32π)) sin⁴θ",
        "reduce",
        vec![(
            red(&abs2(0)),
            red(&s2.pow(2).scale_rat(Rational::new(15, 32))),
        )],
        true,
    );
    cx.check_all(
        "printed.eq16",
        "16",
        "(1 + cos²θ)² + 4cos²θ + 4 sin²θ (1 + cos²θ) + 3 sin⁴θ = 8",
        "reduce",
        vec![(
            red(&(&(&(&one + &c2).pow(2) + &c2.scale_rat(Rational::int(4)))
                + &(&(&s2 * &(&one + &c2)).scale_rat(Rational::int(4))
                    + &s2.pow(2).scale_rat(Rational::int(3))))),
            Poly::int(8),
        )],
        true,
    );
}

/// The direction-plus-field quaternions are the fields' frames: on the unit sphere,
/// `R(q) · d = (q·q) · (d F_field)` with `d = 1 ± z`, i.e. `R(q/|q|) = F_field`.
fn field_checks(cx: &mut Ctx) {
    let rq = derive::matrix_of_quaternion();
    for form in Form::FIELDS {
        let q = derive::field_quaternion(form).expect("field form");
        let (d, cols) = derive::field_frame_times_denominator(form).expect("field form");
        let qmap: Vec<(Var, Poly)> = q
            .iter()
            .enumerate()
            .map(|(i, c)| (Var::named(&format!("q{i}")), c.clone()))
            .collect();
        let qq = q.iter().fold(Poly::zero(), |acc, c| acc + c.pow(2));
        let mut pairs = Vec::new();
        for (v, entry) in &rq {
            let (r, c) = (
                (v.0 as usize - derive::fvar(0, 0).0 as usize) / 3,
                (v.0 as usize - derive::fvar(0, 0).0 as usize) % 3,
            );
            let lhs = (&entry.subst(&qmap) * &d).reduce_sphere();
            let rhs = (&qq * &cols[c][r]).reduce_sphere();
            pairs.push((lhs, rhs));
        }
        cx.check_all(
            &format!("field.{}_quaternion", form.name()),
            if form == Form::DuffLower { "36" } else { "35" },
            &format!(
                "the quaternion q(ω) of the `{}` direction form is the field's frame: R(q)·d = (q·q)·(d·F_field) on the unit sphere (d = 1 {} z), i.e. R(q/|q|) = F_field",
                form.name(),
                if form == Form::DuffLower { "−" } else { "+" }
            ),
            "substitute q(ω) into the homogeneous rotation matrix; reduce modulo x² + y² + z² = 1",
            pairs,
            true,
        );
    }
}
