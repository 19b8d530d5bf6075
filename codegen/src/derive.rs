//! Derivations from first principles, in exact arithmetic.
//!
//! Sources: Wigner's sum for the small-d matrix, its quaternion form in
//! `R_a = q0 + i q3`, `R_b = q2 + i q1`, and Goldberg's sum for spin-weighted
//! harmonics, all for general ℓ and then specialised to ℓ = 2, s = 2. The
//! rotation-matrix forms are solved for (exact linear algebra) and then proved.
//!
//! Every ₂Y₂ₘ polynomial here is `√π · ₂Y₂ₘ` (the common factor `1/√π` is kept
//! out of the exact field and re-applied when constants are emitted).

use crate::exact::{Num, Poly, Rational, Var};

/// ℓ of the whole crate.
pub const L: i32 = 2;
/// Spin weight of the Stokes harmonics.
pub const SPIN: i32 = 2;

/// The input forms of a kernel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Form {
    /// θ, φ (the θφ frame field; ψ = 0).
    ThetaPhi,
    /// ZYZ Euler angles φ, θ, ψ with F = R_z(φ) R_y(θ) R_z(ψ).
    Euler,
    /// Quaternion q0..q3 (scalar first), F = R(q).
    Quaternion,
    /// The frame matrix F (columns x̂, ŷ, ω̂).
    Matrix,
    /// A unit direction ω = (x, y, z) with z ≥ +0 and the geodesic frame field
    /// (Eq. 1c, 35), which is also Duff's field there (Eq. 36).
    Upper,
    /// A unit direction with z ≤ −0 and the geodesic frame field.
    GeodesicLower,
    /// A unit direction with z ≤ −0 and Duff's frame field (Eq. 36, lower branch).
    DuffLower,
    /// A unit direction and the θφ frame field (Eq. 1a), through `√(x² + y²)`
    /// (frame kernels only).
    ThetaPhiField,
    /// A unit direction and the φθ frame field (Eq. 1b, 37) (frame kernels only).
    PhiThetaField,
    /// A unit direction and an up vector `u`: the Mitsuba-perspective field
    /// (Eq. 33), `x̂ = normalize(u × ω)`, `ŷ = ω × x̂` (frame kernels only).
    Perspective,
}

impl Form {
    /// The frame forms of ₂Y₂ₘ, in documentation order.
    pub const ALL: [Form; 4] = [Form::ThetaPhi, Form::Euler, Form::Quaternion, Form::Matrix];
    /// The direction-plus-field forms (trig-free, sqrt-free).
    pub const FIELDS: [Form; 3] = [Form::Upper, Form::GeodesicLower, Form::DuffLower];
    /// The direction-plus-field forms that need a square root (frame kernels only).
    pub const SQRT_FIELDS: [Form; 3] =
        [Form::ThetaPhiField, Form::PhiThetaField, Form::Perspective];

    /// The option/CLI name (`theta_phi`, `euler`, `quaternion`, `matrix`).
    pub fn name(self) -> &'static str {
        match self {
            Form::ThetaPhi => "theta_phi",
            Form::Euler => "euler",
            Form::Quaternion => "quaternion",
            Form::Matrix => "matrix",
            Form::Upper => "upper",
            Form::GeodesicLower => "geodesic_lower",
            Form::DuffLower => "duff_lower",
            Form::ThetaPhiField => "theta_phi_field",
            Form::PhiThetaField => "phi_theta_field",
            Form::Perspective => "perspective",
        }
    }

    /// Parses a name as written by [`Form::name`].
    pub fn parse(s: &str) -> Option<Form> {
        Form::ALL
            .into_iter()
            .chain(Form::FIELDS)
            .chain(Form::SQRT_FIELDS)
            .find(|f| f.name() == s)
    }
}

fn fact(n: i32) -> i128 {
    assert!(n >= 0, "s2l2-codegen: factorial of a negative number");
    (1..=n as i128).product()
}

fn binom(n: i32, k: i32) -> i128 {
    if k < 0 || n < 0 || k > n {
        0
    } else {
        fact(n) / (fact(k) * fact(n - k))
    }
}

fn sign(e: i32) -> i128 {
    if e.rem_euclid(2) == 0 {
        1
    } else {
        -1
    }
}

fn var(name: &str) -> Poly {
    Poly::var(name)
}

fn upow(name: &str, e: i32) -> Poly {
    Poly::var_pow(Var::named(name), e as i8)
}

fn cs(c_pow: i32, s_pow: i32) -> Poly {
    assert!(
        c_pow >= 0 && s_pow >= 0,
        "s2l2-codegen: negative half-angle power"
    );
    &var("C").pow(c_pow as u32) * &var("S").pow(s_pow as u32)
}

/// Index of m = −ℓ…ℓ in arrays.
pub fn idx(m: i32) -> usize {
    (m + L) as usize
}

/// Wigner's sum (Wikipedia/Sakurai convention), general ℓ, as a polynomial in
/// `C = cos(β/2)`, `S = sin(β/2)`:
/// `d^ℓ_{m'm}(β) = Σ_k (−1)^{k−m+m'} √((ℓ+m')!(ℓ−m')!(ℓ+m)!(ℓ−m)!) /
/// ((ℓ+m−k)! k! (ℓ−k−m')! (k−m+m')!) · C^{2ℓ+m−m'−2k} S^{2k−m+m'}`.
pub fn wigner_small_d(l: i32, mp: i32, m: i32) -> Poly {
    let root = Num::sqrt_rat(Rational::int(
        fact(l + mp) * fact(l - mp) * fact(l + m) * fact(l - m),
    ));
    let mut out = Poly::zero();
    for k in 0..=(2 * l) {
        let dens = [l + m - k, k, l - k - mp, k - m + mp];
        if dens.iter().any(|&d| d < 0) {
            continue;
        }
        let den: i128 = dens.iter().map(|&d| fact(d)).product();
        let c = Rational::new(sign(k - m + mp), den);
        out = out + cs(2 * l + m - mp - 2 * k, 2 * k - m + mp).scale_rat(c);
    }
    out.scale(&root)
}

/// `D^ℓ_{m'm}(φ, θ, ψ) = e^{−im'φ} d^ℓ_{m'm}(θ) e^{−imψ}` with `u = e^{iφ}`, `v = e^{iψ}`.
pub fn wigner_d_euler(l: i32, mp: i32, m: i32) -> Poly {
    &(&upow("u", -mp) * &wigner_small_d(l, mp, m)) * &upow("v", -m)
}

/// `R_a = q0 + i q3`.
pub fn ra() -> Poly {
    &var("q0") + &var("q3").scale(&Num::i())
}

/// `R_b = q2 + i q1`.
pub fn rb() -> Poly {
    &var("q2") + &var("q1").scale(&Num::i())
}

/// The terms of the quaternion form of Wigner's sum: with
/// `R_a = cos(θ/2) e^{i(φ+ψ)/2}` and `R_b = sin(θ/2) e^{i(ψ−φ)/2}`, matching the
/// phases `e^{−im'φ − imψ}` term by term gives
/// `D^ℓ_{m'm} = √N Σ_k c_k R_a^{ℓ−m'−k} R̄_a^{ℓ+m−k} R_b^{k−m+m'} R̄_b^k`
/// with the coefficients `c_k` of [`wigner_small_d`]. Returns `√N` and the
/// `(c_k, [exponents of R_a, R̄_a, R_b, R̄_b])`.
pub fn wigner_quaternion_terms(l: i32, mp: i32, m: i32) -> (Num, Vec<(Rational, [u32; 4])>) {
    let root = Num::sqrt_rat(Rational::int(
        fact(l + mp) * fact(l - mp) * fact(l + m) * fact(l - m),
    ));
    let mut terms = Vec::new();
    for k in 0..=(2 * l) {
        let dens = [l + m - k, k, l - k - mp, k - m + mp];
        if dens.iter().any(|&d| d < 0) {
            continue;
        }
        let den: i128 = dens.iter().map(|&d| fact(d)).product();
        let e = [
            (l - mp - k) as u32,
            (l + m - k) as u32,
            (k - m + mp) as u32,
            k as u32,
        ];
        terms.push((Rational::new(sign(k - m + mp), den), e));
    }
    (root, terms)
}

/// The quaternion form of D² as a polynomial in q0..q3 (homogeneous of degree
/// 2ℓ), from [`wigner_quaternion_terms`].
pub fn wigner_d_quaternion(l: i32, mp: i32, m: i32) -> Poly {
    let (a, b) = (ra(), rb());
    let base = [a.clone(), a.conj(), b.clone(), b.conj()];
    let (root, terms) = wigner_quaternion_terms(l, mp, m);
    let mut out = Poly::zero();
    for (c, e) in terms {
        let t = (0..4).fold(Poly::int(1), |acc, i| &acc * &base[i].pow(e[i]));
        out = out + t.scale_rat(c);
    }
    out.scale(&root)
}

/// Goldberg's spin-weighted harmonic (general s, ℓ, m), times `√π`, as a
/// polynomial in `C`, `S`, `u = e^{iφ}`:
/// `ₛY_ℓm = (−1)^m √((2ℓ+1)/(4π) · (ℓ+m)!(ℓ−m)!/((ℓ+s)!(ℓ−s)!)) sin^{2ℓ}(θ/2)
/// Σ_r C(ℓ−s, r) C(ℓ+s, r+s−m) (−1)^{ℓ−r−s} e^{imφ} cot^{2r+s−m}(θ/2)`,
/// with `sin^{2ℓ}(θ/2) cot^k(θ/2) = C^k S^{2ℓ−k}`.
pub fn goldberg(s: i32, l: i32, m: i32) -> Poly {
    let norm = Num::sqrt_rat(Rational::new(
        (2 * l as i128 + 1) * fact(l + m) * fact(l - m),
        4 * fact(l + s) * fact(l - s),
    ));
    let mut sum = Poly::zero();
    for r in 0..=(l - s) {
        let c = binom(l - s, r) * binom(l + s, r + s - m) * sign(l - r - s);
        if c == 0 {
            continue;
        }
        let k = 2 * r + s - m;
        sum = sum + cs(k, 2 * l - k).scale_rat(Rational::int(c));
    }
    (&sum * &upow("u", m)).scale(&norm.scale(Rational::int(sign(m))))
}

/// Quaternion components of `R_z(φ) R_y(θ) R_z(ψ)` in `C, S, a = e^{iφ/2}, b = e^{iψ/2}`.
pub fn quaternion_of_euler() -> [(Var, Poly); 4] {
    let ab = &var("a") * &var("b");
    let ab_inv = ab.conj();
    let b_a = &var("b") * &var("a").conj();
    let a_b = b_a.conj();
    let half = Rational::new(1, 2);
    let half_i = Num::i().scale(Rational::new(-1, 2)); // 1/(2i)
    [
        (
            Var::named("q0"),
            (&var("C") * &(&ab + &ab_inv)).scale_rat(half),
        ),
        (
            Var::named("q1"),
            (&var("S") * &(&b_a - &a_b)).scale(&half_i),
        ),
        (
            Var::named("q2"),
            (&var("S") * &(&b_a + &a_b)).scale_rat(half),
        ),
        (
            Var::named("q3"),
            (&var("C") * &(&ab - &ab_inv)).scale(&half_i),
        ),
    ]
}

/// `u → a²`, `v → b²`: Euler-form exponentials in half-angle variables.
pub fn full_to_half_angles() -> [(Var, Poly); 2] {
    [
        (Var::named("u"), var("a").pow(2)),
        (Var::named("v"), var("b").pow(2)),
    ]
}

/// A quaternion (scalar first, not normalized) of a direction-plus-field form,
/// as polynomials in ω = (x, y, z), chosen to be well conditioned on its
/// hemisphere: the geodesic rotation from ẑ to ω is `(1 + z, −y, x, 0)` (axis
/// ẑ × ω) on the upper hemisphere, and the same times `1 − z`,
/// `(x² + y², −y(1 − z), x(1 − z), 0)`, on the lower one (`(1 + z)(1 − z) = x² + y²`
/// avoids the cancellation in `1 + z`); Duff's lower branch
/// `R_x(π) F_geo(R_x(π) ω)` is `(0, 1, 0, 0) ⊗ (1 − z, y, x, 0) = (−y, 1 − z, 0, x)`.
/// Proved to be the field's frame in the `field.*` proofs.
pub fn field_quaternion(form: Form) -> Option<[Poly; 4]> {
    let (x, y, z) = (var("x"), var("y"), var("z"));
    let one = Poly::int(1);
    match form {
        Form::Upper => Some([&one + &z, -y, x, Poly::zero()]),
        Form::GeodesicLower => {
            let t = &one - &z;
            Some([&x.pow(2) + &y.pow(2), -(&y * &t), &x * &t, Poly::zero()])
        }
        Form::DuffLower => Some([-y, &one - &z, Poly::zero(), x]),
        _ => None,
    }
}

/// `d · F_field(ω)` (columns), with `d = 1 + z` (geodesic, Duff upper) or `1 − z`
/// (Duff lower): the frame fields' formulas (Eqs. 1c, 36; Mitsuba's
/// `coordinate_system`) cleared of their denominator.
pub fn field_frame_times_denominator(form: Form) -> Option<(Poly, [[Poly; 3]; 3])> {
    let (x, y, z) = (var("x"), var("y"), var("z"));
    let one = Poly::int(1);
    let w = |d: &Poly| [&x * d, &y * d, &z * d];
    match form {
        Form::Upper | Form::GeodesicLower => {
            let d = &one + &z;
            let xy = -(&x * &y);
            let cols = [
                [&d - &x.pow(2), xy.clone(), -(&x * &d)],
                [xy, &d - &y.pow(2), -(&y * &d)],
                w(&d),
            ];
            Some((d, cols))
        }
        Form::DuffLower => {
            // sign = −1: a = 1/(1 − z), s = (1 − x² a, −x y a, x), t = (x y a, y² a − 1, −y).
            let d = &one - &z;
            let cols = [
                [&d - &x.pow(2), -(&x * &y), &x * &d],
                [&x * &y, &y.pow(2) - &d, -(&y * &d)],
                w(&d),
            ];
            Some((d, cols))
        }
        _ => None,
    }
}

/// Frame-matrix variable `F{row}{col}`.
pub fn fvar(row: usize, col: usize) -> Var {
    Var::named(&format!("F{row}{col}"))
}

/// The rotation matrix of a quaternion, homogeneous of degree 2 (equal to
/// `|q|² R(q/|q|)`).
pub fn matrix_of_quaternion() -> Vec<(Var, Poly)> {
    let q: Vec<Poly> = (0..4).map(|i| var(&format!("q{i}"))).collect();
    let p = |i: usize, j: usize| &q[i] * &q[j];
    let two = |x: Poly| x.scale_rat(Rational::int(2));
    let e = [
        [
            &(&p(0, 0) + &p(1, 1)) - &(&p(2, 2) + &p(3, 3)),
            two(&p(1, 2) - &p(0, 3)),
            two(&p(1, 3) + &p(0, 2)),
        ],
        [
            two(&p(1, 2) + &p(0, 3)),
            &(&p(0, 0) + &p(2, 2)) - &(&p(1, 1) + &p(3, 3)),
            two(&p(2, 3) - &p(0, 1)),
        ],
        [
            two(&p(1, 3) - &p(0, 2)),
            two(&p(2, 3) + &p(0, 1)),
            &(&p(0, 0) + &p(3, 3)) - &(&p(1, 1) + &p(2, 2)),
        ],
    ];
    let mut out = Vec::new();
    for (r, row) in e.into_iter().enumerate() {
        for (c, x) in row.into_iter().enumerate() {
            out.push((fvar(r, c), x));
        }
    }
    out
}

/// `R_z(φ) R_y(θ) R_z(ψ)` in `C, S, u, v` (cos θ = C² − S², sin θ = 2CS).
pub fn matrix_of_euler() -> Vec<(Var, Poly)> {
    let half = Rational::new(1, 2);
    let half_i = Num::i().scale(Rational::new(-1, 2));
    let cosv = |n: &str| (&var(n) + &var(n).conj()).scale_rat(half);
    let sinv = |n: &str| (&var(n) - &var(n).conj()).scale(&half_i);
    let ct = &var("C").pow(2) - &var("S").pow(2);
    let st = (&var("C") * &var("S")).scale_rat(Rational::int(2));
    let z = Poly::zero;
    let one = || Poly::int(1);
    let rz = |n: &str| {
        [
            [cosv(n), -sinv(n), z()],
            [sinv(n), cosv(n), z()],
            [z(), z(), one()],
        ]
    };
    let ry = [
        [ct.clone(), z(), st.clone()],
        [z(), one(), z()],
        [-st.clone(), z(), ct.clone()],
    ];
    let mul = |x: &[[Poly; 3]; 3], y: &[[Poly; 3]; 3]| -> [[Poly; 3]; 3] {
        std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..3).fold(Poly::zero(), |acc, k| acc + &x[i][k] * &y[k][j]))
        })
    };
    let m = mul(&mul(&rz("u"), &ry), &rz("v"));
    let mut out = Vec::new();
    for (r, row) in m.iter().enumerate() {
        for (c, x) in row.iter().enumerate() {
            out.push((fvar(r, c), x.clone()));
        }
    }
    out
}

/// Components of the Hamilton product `q ⊗ p` (variables q0..q3, p0..p3).
pub fn quaternion_product() -> [(Var, Poly); 4] {
    let q: Vec<Poly> = (0..4).map(|i| var(&format!("q{i}"))).collect();
    let p: Vec<Poly> = (0..4).map(|i| var(&format!("p{i}"))).collect();
    let t = |i: usize, j: usize| &q[i] * &p[j];
    [
        (
            Var::named("q0"),
            &(&t(0, 0) - &t(1, 1)) - &(&t(2, 2) + &t(3, 3)),
        ),
        (
            Var::named("q1"),
            &(&t(0, 1) + &t(1, 0)) + &(&t(2, 3) - &t(3, 2)),
        ),
        (
            Var::named("q2"),
            &(&t(0, 2) - &t(1, 3)) + &(&t(2, 0) + &t(3, 1)),
        ),
        (
            Var::named("q3"),
            &(&t(0, 3) + &t(1, 2)) - &(&t(2, 1) - &t(3, 0)),
        ),
    ]
}

/// Renames q0..q3 → p0..p3.
pub fn as_second_quaternion() -> [(Var, Poly); 4] {
    std::array::from_fn(|i| (Var::named(&format!("q{i}")), var(&format!("p{i}"))))
}

/// `q · q`.
pub fn quat_norm2() -> Poly {
    (0..4).fold(Poly::zero(), |acc, i| acc + var(&format!("q{i}")).pow(2))
}

/// `w_j = F_j0 + i F_j1`: the complex vector x̂ + iŷ of a frame.
pub fn frame_w(j: usize) -> Poly {
    &Poly::var_pow(fvar(j, 0), 1) + &Poly::var_pow(fvar(j, 1), 1).scale(&Num::i())
}

/// Solves `Σ_{j≤k} c_jk w_j w_k = target(q)` (with `F = R(q)`) for the unique
/// traceless symmetric matrix `A` (`A_jj = c_jj`, `A_jk = c_jk / 2`).
/// `target` must have a single radicand, which is factored out so that the
/// elimination runs over the Gaussian rationals. Returns `None` when the system
/// is inconsistent (no such quadratic form exists).
pub fn solve_traceless_quadratic(target: &Poly) -> Option<[[Num; 3]; 3]> {
    let pairs: Vec<(usize, usize)> = (0..3).flat_map(|j| (j..3).map(move |k| (j, k))).collect();
    let rq = matrix_of_quaternion();
    let basis: Vec<Poly> = pairs
        .iter()
        .map(|&(j, k)| (&frame_w(j) * &frame_w(k)).subst(&rq))
        .collect();
    // Factor the radicand out of the target.
    let radicand = target
        .terms()
        .next()
        .map(|(_, c)| radical_of(c))
        .unwrap_or(Num::int(1));
    let rinv = radicand.inv()?;
    let t = target.scale(&rinv);
    // Rows: one per monomial of basis ∪ target, plus the trace row.
    let mut monos: Vec<_> = basis
        .iter()
        .flat_map(|b| b.terms().map(|(m, _)| *m))
        .collect();
    monos.extend(t.terms().map(|(m, _)| *m));
    monos.sort();
    monos.dedup();
    let n = pairs.len();
    let mut rows: Vec<Vec<Num>> = Vec::new();
    for m in &monos {
        let mut row: Vec<Num> = basis.iter().map(|b| coeff_of(b, m)).collect();
        row.push(coeff_of(&t, m));
        rows.push(row);
    }
    let mut trace = vec![Num::zero(); n + 1];
    for (i, &(j, k)) in pairs.iter().enumerate() {
        if j == k {
            trace[i] = Num::int(1);
        }
    }
    rows.push(trace);
    let x = gauss_solve(rows, n)?;
    let mut a: [[Num; 3]; 3] = Default::default();
    for (i, &(j, k)) in pairs.iter().enumerate() {
        let v = &x[i] * &radicand;
        if j == k {
            a[j][j] = v;
        } else {
            a[j][k] = v.scale(Rational::new(1, 2));
            a[k][j] = a[j][k].clone();
        }
    }
    Some(a)
}

fn coeff_of(p: &Poly, m: &crate::exact::poly::Mono) -> Num {
    p.terms()
        .find(|(k, _)| *k == m)
        .map(|(_, c)| c.clone())
        .unwrap_or_default()
}

/// `√b` of an element's (single) radicand.
fn radical_of(c: &Num) -> Num {
    let b = c
        .re()
        .as_single_real()
        .or_else(|| c.im().as_single_real())
        .map(|(_, b)| b)
        .unwrap_or(1);
    Num::sqrt_rat(Rational::int(b as i128))
}

/// Gaussian elimination over `Q(i)` for an augmented system with `n` unknowns;
/// `None` if inconsistent or under-determined.
fn gauss_solve(mut rows: Vec<Vec<Num>>, n: usize) -> Option<Vec<Num>> {
    let mut pivot_row = 0;
    let mut pivots = Vec::new();
    for col in 0..n {
        let r = (pivot_row..rows.len()).find(|&r| !rows[r][col].is_zero())?;
        rows.swap(pivot_row, r);
        let inv = rows[pivot_row][col].inv()?;
        let prow: Vec<Num> = rows[pivot_row].iter().map(|x| x * &inv).collect();
        for (r, row) in rows.iter_mut().enumerate() {
            if r != pivot_row && !row[col].is_zero() {
                let f = row[col].clone();
                for (x, p) in row.iter_mut().zip(&prow) {
                    *x = std::mem::take(x) - &f * p;
                }
            }
        }
        rows[pivot_row] = prow;
        pivots.push(col);
        pivot_row += 1;
    }
    // Remaining rows must be 0 = 0.
    if rows[pivot_row..].iter().any(|r| !r[n].is_zero()) {
        return None;
    }
    Some((0..n).map(|i| rows[i][n].clone()).collect())
}

/// All derived forms of ₂Y₂ₘ (times √π) and of D², indexed by m (and m′).
pub struct Forms {
    /// ₂Y₂ₘ · √π per form, m = −2…2.
    pub sh2: Vec<(Form, Vec<Poly>)>,
    /// D²_{m′m} per form, rows m′, columns m.
    pub wigner: Vec<(Form, Vec<Vec<Poly>>)>,
    /// Traceless symmetric `A⁽ᵐ⁾` with `√π ₂Y₂ₘ(F) = Σ A⁽ᵐ⁾_jk w_j w_k`, `w = x̂ + iŷ`.
    pub sh2_tensors: Vec<[[Num; 3]; 3]>,
}

impl Forms {
    /// ₂Y₂ₘ · √π in a form.
    pub fn sh2(&self, f: Form) -> &[Poly] {
        &self
            .sh2
            .iter()
            .find(|(g, _)| *g == f)
            .expect("form derived")
            .1
    }

    /// D² in a form.
    pub fn wigner(&self, f: Form) -> &[Vec<Poly>] {
        &self
            .wigner
            .iter()
            .find(|(g, _)| *g == f)
            .expect("form derived")
            .1
    }
}

/// Derives every form.
#[allow(clippy::needless_range_loop)] // tensor index notation reads best as indices Fails only if the matrix-form linear systems have no
/// solution (which would mean the quaternion form is not an ℓ = 2 object).
pub fn derive() -> Result<Forms, String> {
    let ms: Vec<i32> = (-L..=L).collect();
    let y_tp: Vec<Poly> = ms.iter().map(|&m| goldberg(SPIN, L, m)).collect();
    let y_euler: Vec<Poly> = y_tp.iter().map(|y| y * &upow("v", -SPIN)).collect();
    let d_euler: Vec<Vec<Poly>> = ms
        .iter()
        .map(|&mp| ms.iter().map(|&m| wigner_d_euler(L, mp, m)).collect())
        .collect();
    let d_quat: Vec<Vec<Poly>> = ms
        .iter()
        .map(|&mp| ms.iter().map(|&m| wigner_d_quaternion(L, mp, m)).collect())
        .collect();
    // ₂Y₂ₘ(q) = √(5/(4π)) · conj(D²_{m,−2}(q))  (Y(F) ∝ conj D_{m,−s}(F)).
    let k = Num::sqrt_rat(Rational::new(5, 4));
    let y_quat: Vec<Poly> = ms
        .iter()
        .map(|&m| d_quat[idx(m)][idx(-SPIN)].conj().scale(&k))
        .collect();
    // Matrix form of ₂Y₂ₘ: a traceless quadratic form in w = x̂ + iŷ.
    let mut tensors = Vec::new();
    let mut y_mat = Vec::new();
    for (i, y) in y_quat.iter().enumerate() {
        let a = solve_traceless_quadratic(y).ok_or_else(|| {
            format!(
                "no quadratic form in x̂ + iŷ reproduces the quaternion form of ₂Y₂,{}",
                ms[i]
            )
        })?;
        let mut p = Poly::zero();
        for (j, row) in a.iter().enumerate() {
            for (kk, c) in row.iter().enumerate() {
                p = p + (&frame_w(j) * &frame_w(kk)).scale(c);
            }
        }
        y_mat.push(p);
        tensors.push(a);
    }
    // Matrix form of D²: with spherical tensors T_m = (4/√5) A⁽ᵐ⁾,
    // D_{m′m}(F) = Σ conj(T_{m′})_ij (T_m)_ab F_ia F_jb = ⟨T_{m′}, F T_m Fᵀ⟩.
    let t_scale = Num::sqrt_rat(Rational::new(16, 5));
    let t: Vec<[[Num; 3]; 3]> = tensors
        .iter()
        .map(|a| std::array::from_fn(|i| std::array::from_fn(|j| &a[i][j] * &t_scale)))
        .collect();
    let mut d_mat = Vec::new();
    for tp in &t {
        let mut row = Vec::new();
        for tm in &t {
            let mut p = Poly::zero();
            for i in 0..3 {
                for j in 0..3 {
                    let cij = tp[i][j].conj();
                    if cij.is_zero() {
                        continue;
                    }
                    for a in 0..3 {
                        for b in 0..3 {
                            let c = &cij * &tm[a][b];
                            if c.is_zero() {
                                continue;
                            }
                            let f = &Poly::var_pow(fvar(i, a), 1) * &Poly::var_pow(fvar(j, b), 1);
                            p = p + f.scale(&c);
                        }
                    }
                }
            }
            row.push(p);
        }
        d_mat.push(row);
    }
    Ok(Forms {
        sh2: vec![
            (Form::ThetaPhi, y_tp),
            (Form::Euler, y_euler),
            (Form::Quaternion, y_quat),
            (Form::Matrix, y_mat),
        ],
        wigner: vec![
            (Form::Euler, d_euler),
            (Form::Quaternion, d_quat),
            (Form::Matrix, d_mat),
        ],
        sh2_tensors: tensors,
    })
}
