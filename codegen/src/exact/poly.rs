//! Sparse multivariate Laurent polynomials over the exact field [`Num`].
//!
//! Variables are either *real* (their conjugate is themselves) or *unit*
//! complex numbers `e^{iα}` (their conjugate is their inverse, so they may carry
//! negative exponents). A polynomial is a canonical map from monomials to
//! non-zero coefficients, so equality of two polynomials is exact equality of
//! the functions they denote on the variables' domain — up to the relations
//! that the callers reduce explicitly (`C² + S² = 1` via [`Poly::reduce_half_angle`]).

use super::field::Num;
use super::rational::Rational;
use std::collections::BTreeMap;
use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

/// How a variable behaves under complex conjugation.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Kind {
    /// A real number.
    Real,
    /// A unit complex number `e^{iα}`: `conj(x) = 1/x`.
    Unit,
}

/// Number of variable slots in a monomial.
pub const NV: usize = 64;

/// A variable of the derivations.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub struct Var(pub u8);

/// The variables, by slot: (name, kind, meaning).
pub const VARS: [(&str, Kind, &str); NV] = [
    ("q0", Kind::Real, "quaternion scalar part"),
    ("q1", Kind::Real, "quaternion i part"),
    ("q2", Kind::Real, "quaternion j part"),
    ("q3", Kind::Real, "quaternion k part"),
    ("p0", Kind::Real, "second quaternion, scalar part"),
    ("p1", Kind::Real, "second quaternion, i part"),
    ("p2", Kind::Real, "second quaternion, j part"),
    ("p3", Kind::Real, "second quaternion, k part"),
    ("C", Kind::Real, "cos(θ/2)"),
    ("S", Kind::Real, "sin(θ/2)"),
    ("a", Kind::Unit, "e^{iφ/2}"),
    ("b", Kind::Unit, "e^{iψ/2}"),
    ("u", Kind::Unit, "e^{iφ}"),
    ("v", Kind::Unit, "e^{iψ}"),
    ("F00", Kind::Real, "frame entry row 0, column 0"),
    ("F01", Kind::Real, "frame entry row 0, column 1"),
    ("F02", Kind::Real, "frame entry row 0, column 2"),
    ("F10", Kind::Real, "frame entry row 1, column 0"),
    ("F11", Kind::Real, "frame entry row 1, column 1"),
    ("F12", Kind::Real, "frame entry row 1, column 2"),
    ("F20", Kind::Real, "frame entry row 2, column 0"),
    ("F21", Kind::Real, "frame entry row 2, column 1"),
    ("F22", Kind::Real, "frame entry row 2, column 2"),
    ("s1", Kind::Real, "Stokes s1"),
    ("s2", Kind::Real, "Stokes s2"),
    ("z1", Kind::Real, "real part of a complex scalar"),
    ("z2", Kind::Real, "imaginary part of a complex scalar"),
    ("c", Kind::Real, "cos(ψ/2)"),
    ("s", Kind::Real, "sin(ψ/2)"),
    ("t0", Kind::Real, "auxiliary"),
    ("t1", Kind::Real, "auxiliary"),
    ("t2", Kind::Real, "auxiliary"),
    ("t3", Kind::Real, "auxiliary"),
    ("t4", Kind::Real, "auxiliary"),
    ("t5", Kind::Real, "auxiliary"),
    ("t6", Kind::Real, "auxiliary"),
    ("t7", Kind::Real, "auxiliary"),
    ("t8", Kind::Real, "auxiliary"),
    ("t9", Kind::Real, "auxiliary"),
    ("rho", Kind::Real, "1/(q·q)² in normalizing kernels"),
    ("s0", Kind::Real, "Stokes s0"),
    ("s3", Kind::Real, "Stokes s3"),
    ("r0", Kind::Real, "S2L2 component r0"),
    ("r1", Kind::Real, "S2L2 component r1"),
    ("r2", Kind::Real, "S2L2 component r2"),
    ("r3", Kind::Real, "S2L2 component r3"),
    ("r4", Kind::Real, "S2L2 component r4"),
    ("r5", Kind::Real, "S2L2 component r5"),
    ("r6", Kind::Real, "S2L2 component r6"),
    ("r7", Kind::Real, "S2L2 component r7"),
    ("r8", Kind::Real, "S2L2 component r8"),
    ("r9", Kind::Real, "S2L2 component r9"),
    ("r10", Kind::Real, "S2L2 component r10"),
    ("r11", Kind::Real, "S2L2 component r11"),
    ("t10", Kind::Real, "auxiliary"),
    ("t11", Kind::Real, "auxiliary"),
    ("x", Kind::Real, "direction ω, x component"),
    ("y", Kind::Real, "direction ω, y component"),
    ("z", Kind::Real, "direction ω, z component"),
    ("t12", Kind::Real, "auxiliary"),
    ("ux", Kind::Real, "up vector, x component"),
    ("uy", Kind::Real, "up vector, y component"),
    ("uz", Kind::Real, "up vector, z component"),
    ("sq", Kind::Real, "a square root in frame kernels"),
];

impl Var {
    /// Looks a variable up by name. Panics on an unknown name (a generator bug).
    pub fn named(name: &str) -> Var {
        let i = VARS
            .iter()
            .position(|v| v.0 == name)
            .unwrap_or_else(|| panic!("s2l2-codegen: unknown variable {name}"));
        Var(i as u8)
    }

    /// The variable's name.
    pub fn name(self) -> &'static str {
        VARS[self.0 as usize].0
    }

    /// The variable's kind.
    pub fn kind(self) -> Kind {
        VARS[self.0 as usize].1
    }
}

/// Exponents of all variables.
pub type Mono = [i8; NV];

/// A polynomial: monomial → non-zero coefficient.
#[derive(Clone, PartialEq, Eq, Default)]
pub struct Poly {
    terms: BTreeMap<Mono, Num>,
}

impl Poly {
    /// Zero.
    pub fn zero() -> Poly {
        Poly::default()
    }

    /// A constant.
    pub fn constant(c: Num) -> Poly {
        let mut p = Poly::zero();
        p.add_term([0; NV], c);
        p
    }

    /// The integer constant `n`.
    pub fn int(n: i128) -> Poly {
        Poly::constant(Num::int(n))
    }

    /// The variable `name`.
    pub fn var(name: &str) -> Poly {
        Poly::var_pow(Var::named(name), 1)
    }

    /// `x^e` (negative `e` only for unit variables).
    pub fn var_pow(x: Var, e: i8) -> Poly {
        assert!(
            e >= 0 || x.kind() == Kind::Unit,
            "s2l2-codegen: negative power of a real variable"
        );
        let mut m = [0; NV];
        m[x.0 as usize] = e;
        let mut p = Poly::zero();
        p.add_term(m, Num::int(1));
        p
    }

    fn add_term(&mut self, m: Mono, c: Num) {
        if c.is_zero() {
            return;
        }
        match self.terms.get_mut(&m) {
            Some(e) => {
                let s = std::mem::take(e) + c;
                if s.is_zero() {
                    self.terms.remove(&m);
                } else {
                    *e = s;
                }
            }
            None => {
                self.terms.insert(m, c);
            }
        }
    }

    /// Iterates over `(monomial, coefficient)`.
    pub fn terms(&self) -> impl Iterator<Item = (&Mono, &Num)> {
        self.terms.iter()
    }

    /// Number of terms.
    pub fn n_terms(&self) -> usize {
        self.terms.len()
    }

    /// Whether this is the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// Multiplies by a constant.
    pub fn scale(&self, c: &Num) -> Poly {
        let mut out = Poly::zero();
        for (m, k) in &self.terms {
            out.add_term(*m, k * c);
        }
        out
    }

    /// Multiplies by a rational.
    pub fn scale_rat(&self, r: Rational) -> Poly {
        self.scale(&Num::rat(r))
    }

    /// `self^e`.
    pub fn pow(&self, e: u32) -> Poly {
        (0..e).fold(Poly::int(1), |acc, _| &acc * self)
    }

    /// Complex conjugate: conjugates coefficients and inverts unit variables.
    pub fn conj(&self) -> Poly {
        let mut out = Poly::zero();
        for (m, k) in &self.terms {
            let mut mc = *m;
            for (i, e) in mc.iter_mut().enumerate() {
                if VARS[i].1 == Kind::Unit {
                    *e = -*e;
                }
            }
            out.add_term(mc, k.conj());
        }
        out
    }

    /// Real part `(p + conj p) / 2`.
    pub fn re(&self) -> Poly {
        (self + &self.conj()).scale_rat(Rational::new(1, 2))
    }

    /// Imaginary part `(p − conj p) / (2i)`.
    pub fn im(&self) -> Poly {
        (self - &self.conj()).scale(&(Num::i() * Num::frac(-1, 2)))
    }

    /// Substitutes polynomials for variables. A variable with a negative exponent
    /// may only be replaced by a single monomial of unit variables (invertible).
    pub fn subst(&self, map: &[(Var, Poly)]) -> Poly {
        let mut out = Poly::zero();
        // Cache powers per variable.
        let mut cache: BTreeMap<(u8, i8), Poly> = BTreeMap::new();
        for (m, k) in &self.terms {
            let mut term = Poly::constant(k.clone());
            let mut rest = *m;
            for (x, p) in map {
                let e = m[x.0 as usize];
                if e == 0 {
                    continue;
                }
                rest[x.0 as usize] = 0;
                let pw = cache
                    .entry((x.0, e))
                    .or_insert_with(|| {
                        if e > 0 {
                            p.pow(e as u32)
                        } else {
                            p.invert_monomial().pow((-e) as u32)
                        }
                    })
                    .clone();
                term = &term * &pw;
            }
            let mut r = Poly::zero();
            r.add_term(rest, Num::int(1));
            out = out + &term * &r;
        }
        out
    }

    fn invert_monomial(&self) -> Poly {
        assert!(
            self.terms.len() == 1,
            "s2l2-codegen: inverting a non-monomial"
        );
        let (m, k) = self.terms.iter().next().expect("one term");
        let mut mi = *m;
        for (i, e) in mi.iter_mut().enumerate() {
            assert!(
                *e == 0 || VARS[i].1 == Kind::Unit,
                "s2l2-codegen: inverting a real variable"
            );
            *e = -*e;
        }
        let kr = k
            .as_rational()
            .expect("s2l2-codegen: inverting a non-rational coefficient");
        let mut p = Poly::zero();
        p.add_term(mi, Num::rat(kr.recip()));
        p
    }

    /// Reduces modulo `C² + S² = 1` (half-angle cosine and sine of θ): every
    /// `S²` becomes `1 − C²`. The result has `S`-degree ≤ 1 in every term, which
    /// is a canonical form of the quotient ring.
    pub fn reduce_half_angle(&self) -> Poly {
        self.reduce_circle(Var::named("C"), Var::named("S"))
    }

    /// Reduces modulo `x² + y² = 1`, replacing `y²` by `1 − x²`.
    pub fn reduce_circle(&self, x: Var, y: Var) -> Poly {
        let one_minus = Poly::int(1) - Poly::var_pow(x, 2);
        let mut out = Poly::zero();
        for (m, k) in &self.terms {
            let e = m[y.0 as usize];
            if e < 2 {
                out.add_term(*m, k.clone());
                continue;
            }
            let mut base = *m;
            base[y.0 as usize] = e % 2;
            let mut t = Poly::zero();
            t.add_term(base, k.clone());
            out = out + &t * &one_minus.pow((e / 2) as u32);
        }
        out
    }

    /// Reduces modulo `x² + y² + z² = 1` (the unit sphere), replacing every `x²`
    /// by `1 − y² − z²`; the result has `x`-degree ≤ 1, a canonical form of the
    /// quotient ring.
    pub fn reduce_sphere(&self) -> Poly {
        let (x, y, z) = (Var::named("x"), Var::named("y"), Var::named("z"));
        let rest = &(Poly::int(1) - Poly::var_pow(y, 2)) - &Poly::var_pow(z, 2);
        let mut out = Poly::zero();
        for (m, k) in &self.terms {
            let e = m[x.0 as usize];
            if e < 2 {
                out.add_term(*m, k.clone());
                continue;
            }
            let mut base = *m;
            base[x.0 as usize] = e % 2;
            let mut t = Poly::zero();
            t.add_term(base, k.clone());
            out = out + &t * &rest.pow((e / 2) as u32);
        }
        out
    }

    /// `P = (x² + y²)·Q + R` with `R` of `y`-degree ≤ 1, as `(Q, R)`: long
    /// division in `y` (each term `c·m·y^e`, `e ≥ 2`, moves `c·m·y^(e−2)` into
    /// the quotient). `R` is zero exactly when `x² + y²` divides `P`.
    pub fn div_rem_sum_of_squares(&self, x: Var, y: Var) -> (Poly, Poly) {
        let s = &Poly::var_pow(x, 2) + &Poly::var_pow(y, 2);
        let (mut rem, mut q) = (self.clone(), Poly::zero());
        while let Some((m, c)) = rem
            .terms
            .iter()
            .find(|(m, _)| m[y.0 as usize] >= 2)
            .map(|(m, c)| (*m, c.clone()))
        {
            let mut t = Poly::zero();
            let mut m = m;
            m[y.0 as usize] -= 2;
            t.add_term(m, c);
            rem = &rem - &(&t * &s);
            q = q + t;
        }
        (q, rem)
    }

    /// The quotient `P / (x² + y²)` where `x² + y²` divides `P` exactly, else
    /// `None` ([`Poly::div_rem_sum_of_squares`]).
    pub fn div_sum_of_squares(&self, x: Var, y: Var) -> Option<Poly> {
        let (q, r) = self.div_rem_sum_of_squares(x, y);
        r.is_zero().then_some(q)
    }

    /// Total degree in the given variables if every term has the same degree.
    pub fn homogeneous_degree(&self, vars: &[Var]) -> Option<i32> {
        let mut deg = None;
        for m in self.terms.keys() {
            let d: i32 = vars.iter().map(|v| m[v.0 as usize] as i32).sum();
            match deg {
                None => deg = Some(d),
                Some(d0) if d0 != d => return None,
                _ => {}
            }
        }
        Some(deg.unwrap_or(0))
    }

    /// The variables that occur.
    pub fn vars(&self) -> Vec<Var> {
        (0..NV)
            .filter(|&i| self.terms.keys().any(|m| m[i] != 0))
            .map(|i| Var(i as u8))
            .collect()
    }

    /// Coefficient of a monomial given as `(var, exponent)` pairs.
    pub fn coeff(&self, mono: &[(Var, i8)]) -> Num {
        let mut m = [0; NV];
        for (x, e) in mono {
            m[x.0 as usize] = *e;
        }
        self.terms.get(&m).cloned().unwrap_or_default()
    }
}

/// Formats a monomial like `q0²·q3`.
pub fn format_mono(m: &Mono) -> String {
    let mut parts = Vec::new();
    for (i, &e) in m.iter().enumerate() {
        if e == 0 {
            continue;
        }
        let name = VARS[i].0;
        parts.push(if e == 1 {
            name.to_string()
        } else {
            format!("{name}^{e}")
        });
    }
    if parts.is_empty() {
        "1".to_string()
    } else {
        parts.join("·")
    }
}

impl fmt::Display for Poly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.terms.is_empty() {
            return write!(f, "0");
        }
        let mut first = true;
        for (m, k) in self.terms.iter().rev() {
            if !first {
                write!(f, " + ")?;
            }
            first = false;
            let mono = format_mono(m);
            if mono == "1" {
                write!(f, "{k}")?;
            } else if k.as_rational() == Some(Rational::ONE) {
                write!(f, "{mono}")?;
            } else {
                write!(f, "[{k}]·{mono}")?;
            }
        }
        Ok(())
    }
}

impl fmt::Debug for Poly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl Add<&Poly> for &Poly {
    type Output = Poly;
    fn add(self, o: &Poly) -> Poly {
        let mut out = self.clone();
        for (m, k) in &o.terms {
            out.add_term(*m, k.clone());
        }
        out
    }
}

impl Add for Poly {
    type Output = Poly;
    fn add(mut self, o: Poly) -> Poly {
        for (m, k) in o.terms {
            self.add_term(m, k);
        }
        self
    }
}

impl Sub<&Poly> for &Poly {
    type Output = Poly;
    fn sub(self, o: &Poly) -> Poly {
        self + &(-o.clone())
    }
}

impl Sub for Poly {
    type Output = Poly;
    fn sub(self, o: Poly) -> Poly {
        self + (-o)
    }
}

impl Neg for Poly {
    type Output = Poly;
    fn neg(mut self) -> Poly {
        for v in self.terms.values_mut() {
            *v = -std::mem::take(v);
        }
        self
    }
}

impl Mul<&Poly> for &Poly {
    type Output = Poly;
    fn mul(self, o: &Poly) -> Poly {
        let mut out = Poly::zero();
        for (m1, k1) in &self.terms {
            for (m2, k2) in &o.terms {
                let mut m = *m1;
                for i in 0..NV {
                    m[i] += m2[i];
                }
                out.add_term(m, k1 * k2);
            }
        }
        out
    }
}

impl Mul for Poly {
    type Output = Poly;
    fn mul(self, o: Poly) -> Poly {
        &self * &o
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn division_by_a_sum_of_squares() {
        let (x, y, z) = (Poly::var("x"), Poly::var("y"), Poly::var("z"));
        let (vx, vy) = (Var::named("x"), Var::named("y"));
        let s = &x.pow(2) + &y.pow(2);
        // The geodesic lower branch's q·q = s² + s(1 − z)² = s·(s + (1 − z)²).
        let t = &Poly::int(1) - &z;
        let q = &s + &t.pow(2);
        let qq = &s.pow(2) + &(&(&y * &t).pow(2) + &(&x * &t).pow(2));
        assert_eq!(qq.div_sum_of_squares(vx, vy), Some(q.clone()));
        assert_eq!(
            (&s.pow(3) * &q).div_sum_of_squares(vx, vy),
            Some(&s.pow(2) * &q)
        );
        // Not divisible: x², x² − y², s + 1, y·s + x.
        for p in [
            x.pow(2),
            &x.pow(2) - &y.pow(2),
            &s + &Poly::int(1),
            &(&y * &s) + &x,
        ] {
            assert_eq!(p.div_sum_of_squares(vx, vy), None, "{p}");
            // P = s·Q + R with R of y-degree ≤ 1.
            let (q, r) = p.div_rem_sum_of_squares(vx, vy);
            assert_eq!(&(&s * &q) + &r, p);
            assert!(r.terms().all(|(m, _)| m[vy.0 as usize] <= 1), "{r}");
        }
    }

    #[test]
    fn algebra_and_reduction() {
        let c = Poly::var("C");
        let s = Poly::var("S");
        let one = (&c * &c + &s * &s).reduce_half_angle();
        assert_eq!(one, Poly::int(1));
        let u = Poly::var("u");
        assert_eq!(&u * &u.conj(), Poly::int(1));
        let z = &u + &Poly::constant(Num::i());
        assert_eq!(z.re(), (&u + &u.conj()).scale_rat(Rational::new(1, 2)));
        // (a²)^-1 substitution of u → a².
        let inv = Poly::var_pow(Var::named("u"), -1);
        let a2 = Poly::var("a").pow(2);
        assert_eq!(
            inv.subst(&[(Var::named("u"), a2)]),
            Poly::var_pow(Var::named("a"), -2)
        );
        assert_eq!(
            (&c + &s)
                .pow(2)
                .homogeneous_degree(&[Var::named("C"), Var::named("S")]),
            Some(2)
        );
    }
}
