//! A language-neutral straight-line program over real scalars: the form in which
//! every kernel is built, proved (by symbolic evaluation back to an exact
//! polynomial) and then printed by one printer per target language.

use crate::exact::{Num, Poly, Rational, Var};
use std::collections::{BTreeMap, HashMap};

/// Index of a node.
pub type Id = usize;

/// A real constant `c · √b / √π^k` (`k ∈ {0, 1}`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Const {
    /// Rational factor.
    pub c: Rational,
    /// Square-free radicand.
    pub b: u64,
    /// Whether the constant carries a factor `1/√π`.
    pub inv_sqrt_pi: bool,
}

/// A node of the program.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// The i-th scalar input.
    Input(usize),
    /// A constant.
    Const(Const),
    /// `a + b`.
    Add(Id, Id),
    /// `a − b`.
    Sub(Id, Id),
    /// `a · b`.
    Mul(Id, Id),
    /// `−a`.
    Neg(Id),
    /// `1 / a`.
    Recip(Id),
    /// `√a`.
    Sqrt(Id),
    /// `(sin x, cos x)` of the i-th input `x` (or of `x / 2` when `half`).
    SinCos {
        /// Input index.
        input: usize,
        /// Whether the argument is halved.
        half: bool,
    },
    /// The sine of a [`Node::SinCos`].
    Sin(Id),
    /// The cosine of a [`Node::SinCos`].
    Cos(Id),
}

/// A monomial as sorted `(variable slot, exponent)` pairs.
type SparseMono = Vec<(usize, i8)>;

/// The result of [`Program::eval_symbolic`].
pub struct Evaluated {
    /// Each output's polynomial and its power of `1/√π`.
    pub outputs: Vec<(Poly, u32)>,
    /// The arguments of the `Recip` nodes (each `Recip` evaluates to `rho`).
    pub reciprocals: Vec<Poly>,
    /// The arguments of the `Sqrt` nodes (each `Sqrt` evaluates to `sq`).
    pub sqrts: Vec<Poly>,
}

/// A complex value as two optional real nodes (`None` is an exact zero).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Cx {
    /// Real part.
    pub re: Option<Id>,
    /// Imaginary part.
    pub im: Option<Id>,
}

impl Cx {
    /// A real value.
    pub fn real(id: Id) -> Cx {
        Cx {
            re: Some(id),
            im: None,
        }
    }
}

/// How [`Program::eval_poly`] orders the operations of a real polynomial.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Order {
    /// A sum of monomials, each a product of powers (shared between terms).
    #[default]
    Expanded,
    /// Multivariate Horner: the variable that occurs in most terms is factored
    /// out, recursively (`p = x·p₁ + p₀`).
    Horner,
}

impl Order {
    /// Every order.
    pub const ALL: [Order; 2] = [Order::Expanded, Order::Horner];

    /// Name in tables and generated code.
    pub fn name(self) -> &'static str {
        match self {
            Order::Expanded => "expanded",
            Order::Horner => "horner",
        }
    }
}

/// One step of [`Program::schedule`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    /// Compute a node.
    Node(Id),
    /// Output `k` (`outputs[k]`) is computed.
    Output(usize),
}

/// A straight-line program with named inputs and real outputs.
#[derive(Clone, Debug, Default)]
pub struct Program {
    /// Input names, in order.
    pub inputs: Vec<String>,
    /// Nodes in topological order.
    pub nodes: Vec<Node>,
    /// Output nodes.
    pub outputs: Vec<Id>,
    /// The operation order of [`Program::eval_poly`].
    pub order: Order,
    index: HashMap<Node, Id>,
}

impl Program {
    /// A program with the given inputs.
    pub fn new(inputs: &[&str]) -> Program {
        Program {
            inputs: inputs.iter().map(|s| s.to_string()).collect(),
            ..Default::default()
        }
    }

    /// Adds (or finds) a node.
    pub fn node(&mut self, n: Node) -> Id {
        // Commutative operations are stored with sorted operands so that
        // `a·b` and `b·a` share one node.
        let n = match n {
            Node::Add(a, b) if a > b => Node::Add(b, a),
            Node::Mul(a, b) if a > b => Node::Mul(b, a),
            n => n,
        };
        if let Some(&id) = self.index.get(&n) {
            return id;
        }
        let id = self.nodes.len();
        self.nodes.push(n.clone());
        self.index.insert(n, id);
        id
    }

    /// The i-th input.
    pub fn input(&mut self, i: usize) -> Id {
        self.node(Node::Input(i))
    }

    fn as_const(&self, id: Id) -> Option<Const> {
        match self.nodes[id] {
            Node::Const(c) => Some(c),
            _ => None,
        }
    }

    fn is_rational(&self, id: Id, r: Rational) -> bool {
        matches!(self.as_const(id), Some(c) if c.b == 1 && !c.inv_sqrt_pi && c.c == r)
    }

    /// A constant node.
    pub fn constant(&mut self, c: Const) -> Id {
        self.node(Node::Const(c))
    }

    /// `a + b`.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        if let Node::Neg(x) = self.nodes[b] {
            return self.sub(a, x);
        }
        if let Node::Neg(x) = self.nodes[a] {
            return self.sub(b, x);
        }
        self.node(Node::Add(a, b))
    }

    /// `a − b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        if let Node::Neg(x) = self.nodes[b] {
            return self.add(a, x);
        }
        self.node(Node::Sub(a, b))
    }

    /// `a · b`.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        if self.is_rational(a, Rational::ONE) {
            return b;
        }
        if self.is_rational(b, Rational::ONE) {
            return a;
        }
        if self.is_rational(a, -Rational::ONE) {
            return self.neg(b);
        }
        if self.is_rational(b, -Rational::ONE) {
            return self.neg(a);
        }
        // Move negations out of products, where sums absorb them.
        match (self.nodes[a].clone(), self.nodes[b].clone()) {
            (Node::Neg(x), Node::Neg(y)) => self.mul(x, y),
            (Node::Neg(x), _) => {
                let m = self.mul(x, b);
                self.neg(m)
            }
            (_, Node::Neg(y)) => {
                let m = self.mul(a, y);
                self.neg(m)
            }
            _ => self.node(Node::Mul(a, b)),
        }
    }

    /// `−a`.
    pub fn neg(&mut self, a: Id) -> Id {
        if let Node::Neg(x) = self.nodes[a] {
            return x;
        }
        self.node(Node::Neg(a))
    }

    /// Optional-aware sum.
    pub fn add_opt(&mut self, a: Option<Id>, b: Option<Id>) -> Option<Id> {
        match (a, b) {
            (None, x) | (x, None) => x,
            (Some(x), Some(y)) => Some(self.add(x, y)),
        }
    }

    /// Optional-aware difference.
    pub fn sub_opt(&mut self, a: Option<Id>, b: Option<Id>) -> Option<Id> {
        match (a, b) {
            (x, None) => x,
            (None, Some(y)) => Some(self.neg(y)),
            (Some(x), Some(y)) => Some(self.sub(x, y)),
        }
    }

    /// Optional-aware product.
    pub fn mul_opt(&mut self, a: Option<Id>, b: Option<Id>) -> Option<Id> {
        match (a, b) {
            (Some(x), Some(y)) => Some(self.mul(x, y)),
            _ => None,
        }
    }

    /// Complex product.
    pub fn cmul(&mut self, a: Cx, b: Cx) -> Cx {
        let rr = self.mul_opt(a.re, b.re);
        let ii = self.mul_opt(a.im, b.im);
        let ri = self.mul_opt(a.re, b.im);
        let ir = self.mul_opt(a.im, b.re);
        Cx {
            re: self.sub_opt(rr, ii),
            im: self.add_opt(ri, ir),
        }
    }

    /// Complex conjugate.
    pub fn cconj(&mut self, a: Cx) -> Cx {
        Cx {
            re: a.re,
            im: a.im.map(|x| self.neg(x)),
        }
    }

    /// Multiplies a real node by an exact real constant; `None` if the constant is 0.
    pub fn scale(&mut self, x: Id, k: &Num, inv_sqrt_pi: bool) -> Option<Id> {
        let (c, b) = k
            .as_single_real()
            .expect("s2l2-codegen: constant with several radicands");
        if c.is_zero() {
            return None;
        }
        let cn = self.constant(Const { c, b, inv_sqrt_pi });
        Some(self.mul(cn, x))
    }

    /// Builds the program that evaluates a polynomial `p` (times `1/√π` when
    /// `inv_sqrt_pi`) in the formal variables bound by `atoms`: real atoms (`im`
    /// is `None`) or complex atoms (unit atoms may carry negative exponents,
    /// meaning conjugate powers). Terms are grouped by their complex-atom part,
    /// so that each group is a real polynomial times one complex product.
    pub fn eval_poly(&mut self, p: &Poly, atoms: &[(Var, Cx)], inv_sqrt_pi: bool) -> Cx {
        let is_complex = |v: usize| {
            atoms
                .iter()
                .any(|(a, c)| a.0 as usize == v && c.im.is_some())
        };
        let mut groups: BTreeMap<SparseMono, Vec<(SparseMono, Num)>> = BTreeMap::new();
        for (m, k) in p.terms() {
            let (mut cpart, mut rpart) = (Vec::new(), Vec::new());
            for (v, &e) in m.iter().enumerate() {
                if e != 0 {
                    assert!(
                        atoms.iter().any(|(a, _)| a.0 as usize == v),
                        "s2l2-codegen: variable {} has no atom",
                        crate::exact::poly::VARS[v].0
                    );
                    if is_complex(v) {
                        cpart.push((v, e));
                    } else {
                        rpart.push((v, e));
                    }
                }
            }
            groups.entry(cpart).or_default().push((rpart, k.clone()));
        }
        let atom = |v: usize| {
            atoms
                .iter()
                .find(|(a, _)| a.0 as usize == v)
                .expect("atom")
                .1
        };
        let mut rmemo: HashMap<SparseMono, Id> = HashMap::new();
        let mut cmemo: HashMap<SparseMono, Cx> = HashMap::new();
        let mut total = Cx { re: None, im: None };
        for (cpart, terms) in groups {
            let sum = match self.order {
                Order::Expanded => self.term_sum(terms, &atom, inv_sqrt_pi, &mut rmemo),
                Order::Horner => self.horner(terms, &atom, inv_sqrt_pi, &mut rmemo),
            };
            let prod = if cpart.is_empty() {
                sum
            } else {
                let c = self.complex_monomial(&cpart, &atom, &mut cmemo);
                self.cmul(sum, c)
            };
            total = Cx {
                re: self.add_opt(total.re, prod.re),
                im: self.add_opt(total.im, prod.im),
            };
        }
        total
    }

    /// `Σ k · monomial` over the terms, in order (real and imaginary parts of `k`).
    fn term_sum(
        &mut self,
        terms: Vec<(SparseMono, Num)>,
        atom: &dyn Fn(usize) -> Cx,
        inv_sqrt_pi: bool,
        rmemo: &mut HashMap<SparseMono, Id>,
    ) -> Cx {
        let (mut re, mut im) = (None, None);
        for (rpart, k) in terms {
            let mono = self.real_monomial(&rpart, atom, rmemo);
            for (part, acc) in [(k.re(), &mut re), (k.im(), &mut im)] {
                if part.is_zero() {
                    continue;
                }
                let t = match mono {
                    Some(x) => self.scale(x, &part, inv_sqrt_pi),
                    None => {
                        let (c, b) = part.as_single_real().expect("single radicand");
                        Some(self.constant(Const { c, b, inv_sqrt_pi }))
                    }
                };
                *acc = self.add_opt(*acc, t);
            }
        }
        Cx { re, im }
    }

    /// [`Order::Horner`]: factor out the real variable that occurs in most terms
    /// (ties: the lowest slot), `p = x·p₁ + p₀`, until no variable is shared.
    fn horner(
        &mut self,
        terms: Vec<(SparseMono, Num)>,
        atom: &dyn Fn(usize) -> Cx,
        inv_sqrt_pi: bool,
        rmemo: &mut HashMap<SparseMono, Id>,
    ) -> Cx {
        let mut count: BTreeMap<usize, usize> = BTreeMap::new();
        for (m, _) in &terms {
            for &(v, _) in m {
                *count.entry(v).or_default() += 1;
            }
        }
        let best = count
            .iter()
            .filter(|(_, &c)| c >= 2)
            .max_by_key(|(&v, &c)| (c, core::cmp::Reverse(v)))
            .map(|(&v, _)| v);
        let Some(v) = best else {
            return self.term_sum(terms, atom, inv_sqrt_pi, rmemo);
        };
        let (mut with, mut without) = (Vec::new(), Vec::new());
        for (mut m, k) in terms {
            match m.iter().position(|&(u, _)| u == v) {
                Some(i) => {
                    m[i].1 -= 1;
                    if m[i].1 == 0 {
                        m.remove(i);
                    }
                    with.push((m, k));
                }
                None => without.push((m, k)),
            }
        }
        let x = atom(v).re.expect("real atom");
        let w = self.horner(with, atom, inv_sqrt_pi, rmemo);
        let (wr, wi) = (self.mul_opt(w.re, Some(x)), self.mul_opt(w.im, Some(x)));
        let o = self.horner(without, atom, inv_sqrt_pi, rmemo);
        Cx {
            re: self.add_opt(wr, o.re),
            im: self.add_opt(wi, o.im),
        }
    }

    fn real_monomial(
        &mut self,
        m: &[(usize, i8)],
        atom: &dyn Fn(usize) -> Cx,
        memo: &mut HashMap<SparseMono, Id>,
    ) -> Option<Id> {
        if m.is_empty() {
            return None;
        }
        if let Some(&id) = memo.get(m) {
            return Some(id);
        }
        // Split off one factor: x^e = x^(e−1) · x, or x^e·rest = rest · x^e.
        let mut rest = m.to_vec();
        let last = rest.len() - 1;
        let (v, e) = rest[last];
        assert!(e > 0, "s2l2-codegen: negative power of a real atom");
        let x = atom(v).re.expect("real atom");
        let id = if e == 1 {
            rest.pop();
            match self.real_monomial(&rest, atom, memo) {
                Some(r) => self.mul(r, x),
                None => x,
            }
        } else if rest.len() == 1 && e % 2 == 0 {
            rest[last].1 = e / 2;
            let h = self.real_monomial(&rest, atom, memo).expect("non-empty");
            self.mul(h, h)
        } else {
            rest[last].1 = e - 1;
            let r = self.real_monomial(&rest, atom, memo).expect("non-empty");
            self.mul(r, x)
        };
        memo.insert(m.to_vec(), id);
        Some(id)
    }

    fn complex_monomial(
        &mut self,
        m: &[(usize, i8)],
        atom: &dyn Fn(usize) -> Cx,
        memo: &mut HashMap<SparseMono, Cx>,
    ) -> Cx {
        if let Some(&c) = memo.get(m) {
            return c;
        }
        let mut rest = m.to_vec();
        let last = rest.len() - 1;
        let (v, e) = rest[last];
        let base = if e > 0 { atom(v) } else { self.cconj(atom(v)) };
        let c = if e.abs() == 1 {
            rest.pop();
            if rest.is_empty() {
                base
            } else {
                let r = self.complex_monomial(&rest, atom, memo);
                self.cmul(r, base)
            }
        } else if rest.len() == 1 && e % 2 == 0 {
            rest[last].1 = e / 2;
            let h = self.complex_monomial(&rest, atom, memo);
            self.cmul(h, h)
        } else {
            rest[last].1 = e - e.signum();
            let r = self.complex_monomial(&rest, atom, memo);
            self.cmul(r, base)
        };
        memo.insert(m.to_vec(), c);
        c
    }

    /// Output node of an optional value (exact zero becomes the constant 0).
    pub fn output(&mut self, x: Option<Id>) {
        let id = x.unwrap_or_else(|| {
            self.constant(Const {
                c: Rational::ZERO,
                b: 1,
                inv_sqrt_pi: false,
            })
        });
        self.outputs.push(id);
    }

    /// Nodes reachable from the outputs, in order.
    pub fn live(&self) -> Vec<bool> {
        let mut live = vec![false; self.nodes.len()];
        let mut stack: Vec<Id> = self.outputs.clone();
        while let Some(id) = stack.pop() {
            if live[id] {
                continue;
            }
            live[id] = true;
            stack.extend(self.operands(id));
        }
        live
    }

    /// The operands of node `id`.
    fn operands(&self, id: Id) -> impl Iterator<Item = Id> {
        let (a, b) = match self.nodes[id] {
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) => (Some(a), Some(b)),
            Node::Neg(a) | Node::Recip(a) | Node::Sqrt(a) | Node::Sin(a) | Node::Cos(a) => {
                (Some(a), None)
            }
            _ => (None, None),
        };
        a.into_iter().chain(b)
    }

    /// The live nodes in an order for printers that hand each output over as soon
    /// as it is computed ([`Step::Output`]): of node order (each output right after
    /// its node) and output order (output by output, each output's operands not
    /// yet computed first, depth first), the one with fewer values live at once
    /// ([`Program::pressure`]). An output's value is then live only until its step,
    /// not to the end of the program.
    pub fn schedule(&self) -> Vec<Step> {
        let (in_order, by_output) = (self.in_order(), self.by_output());
        if self.pressure(&by_output) < self.pressure(&in_order) {
            by_output
        } else {
            in_order
        }
    }

    /// The live nodes in node order, each output's step right after its node.
    fn in_order(&self) -> Vec<Step> {
        let live = self.live();
        let mut steps = Vec::new();
        for i in (0..self.nodes.len()).filter(|&i| live[i]) {
            steps.push(Step::Node(i));
            for (k, _) in self.outputs.iter().enumerate().filter(|(_, &o)| o == i) {
                steps.push(Step::Output(k));
            }
        }
        steps
    }

    /// Output by output: each output's operands not yet computed first (depth first,
    /// left operand first), then its node and its step.
    fn by_output(&self) -> Vec<Step> {
        let mut done = vec![false; self.nodes.len()];
        let mut steps = Vec::new();
        for (k, &o) in self.outputs.iter().enumerate() {
            let mut stack = vec![(o, false)];
            while let Some((id, operands_done)) = stack.pop() {
                if done[id] {
                    continue;
                }
                if operands_done {
                    done[id] = true;
                    steps.push(Step::Node(id));
                    continue;
                }
                stack.push((id, true));
                let ops: Vec<Id> = self.operands(id).collect();
                stack.extend(ops.into_iter().rev().map(|x| (x, false)));
            }
            steps.push(Step::Output(k));
        }
        steps
    }

    /// The most values (nodes other than constants) live at once in `steps`: from
    /// its node's step to its last use as an operand or an output.
    pub fn pressure(&self, steps: &[Step]) -> usize {
        let mut last = vec![0; self.nodes.len()];
        for (t, step) in steps.iter().enumerate() {
            match *step {
                Step::Node(id) => self.operands(id).for_each(|x| last[x] = t),
                Step::Output(k) => last[self.outputs[k]] = t,
            }
        }
        let (mut now, mut most) = (0usize, 0);
        let mut dies = vec![0usize; steps.len() + 1];
        for (t, step) in steps.iter().enumerate() {
            if let Step::Node(id) = *step {
                if !matches!(self.nodes[id], Node::Const(_)) {
                    now += 1;
                    dies[last[id].max(t)] += 1;
                }
            }
            most = most.max(now);
            now -= dies[t];
        }
        most
    }

    /// Counts of live operations: (adds/subs, muls, negs, divisions, sincos calls).
    pub fn op_counts(&self) -> OpCounts {
        let live = self.live();
        let mut c = OpCounts::default();
        for (n, _) in self.nodes.iter().zip(&live).filter(|(_, l)| **l) {
            match n {
                Node::Add(..) | Node::Sub(..) => c.add += 1,
                Node::Mul(..) => c.mul += 1,
                Node::Neg(_) => c.neg += 1,
                Node::Recip(_) => c.div += 1,
                Node::Sqrt(_) => c.sqrt += 1,
                Node::SinCos { .. } => c.sincos += 1,
                _ => {}
            }
        }
        c
    }

    /// The nodes whose squares node `id` sums (`c·c`, `a + b`, in order), if it
    /// is a sum of squares.
    pub fn squared_terms(&self, id: Id) -> Option<Vec<Id>> {
        match self.nodes[id] {
            Node::Add(a, b) => {
                let mut t = self.squared_terms(a)?;
                t.extend(self.squared_terms(b)?);
                Some(t)
            }
            Node::Mul(a, b) if a == b => Some(vec![a]),
            _ => None,
        }
    }

    /// Node `id` as a polynomial in the inputs (input `k` is the variable named
    /// `inputs[k]`), where everything it depends on is an input, a rational
    /// constant, `+`, `−`, `×` or a negation; `None` otherwise (a reciprocal, a
    /// square root, `sin`/`cos`, an irrational constant, an input that is not a
    /// variable of [`crate::exact::poly::VARS`]).
    pub fn polynomial(&self, id: Id) -> Option<Poly> {
        fn go(p: &Program, id: Id, memo: &mut HashMap<Id, Option<Poly>>) -> Option<Poly> {
            if let Some(v) = memo.get(&id) {
                return v.clone();
            }
            let v = match p.nodes[id] {
                Node::Input(k) => {
                    let name = p.inputs.get(k)?;
                    crate::exact::poly::VARS
                        .iter()
                        .any(|v| v.0 == name.as_str())
                        .then(|| Poly::var(name))
                }
                Node::Const(c) if c.b == 1 && !c.inv_sqrt_pi => Some(Poly::constant(Num::rat(c.c))),
                Node::Add(a, b) => Some(&go(p, a, memo)? + &go(p, b, memo)?),
                Node::Sub(a, b) => Some(&go(p, a, memo)? - &go(p, b, memo)?),
                Node::Mul(a, b) => Some(&go(p, a, memo)? * &go(p, b, memo)?),
                Node::Neg(a) => Some(-go(p, a, memo)?),
                _ => None,
            };
            memo.insert(id, v.clone());
            v
        }
        go(self, id, &mut HashMap::new())
    }

    /// Symbolic evaluation back to exact polynomials: input `k` maps to
    /// `inputs[k]`, or, where that is `None` (an angle), may enter only through
    /// `SinCos`; `Sin`/`Cos` of a `SinCos` node map to the polynomials returned
    /// by `trig(input, half)` as `(sin, cos)`; `Recip(x)` to the variable `rho`
    /// and `Sqrt(x)` to `sq` (their arguments are returned so that callers can
    /// prove what `rho` and `sq` are). Each value carries its power of `1/√π`.
    /// Refused: adding values with different powers, a live `Input` node of an
    /// angle, a `SinCos` that `trig` does not know (`None`), a `SinCos` node used
    /// other than by `Sin`/`Cos`.
    pub fn eval_symbolic(
        &self,
        inputs: &[Option<Poly>],
        trig: &dyn Fn(usize, bool) -> Option<(Poly, Poly)>,
    ) -> Result<Evaluated, String> {
        let mut vals: Vec<(Poly, Option<u32>)> = Vec::with_capacity(self.nodes.len());
        let mut recips = Vec::new();
        let mut sqrts = Vec::new();
        let live = self.live();
        for (i, n) in self.nodes.iter().enumerate() {
            if !live[i] {
                vals.push((Poly::zero(), None));
                continue;
            }
            let operands = match *n {
                Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) => vec![a, b],
                Node::Neg(a) | Node::Recip(a) | Node::Sqrt(a) | Node::Sin(a) | Node::Cos(a) => {
                    vec![a]
                }
                _ => vec![],
            };
            for a in operands {
                if a >= i {
                    return Err(format!("node {i}: operand {a} is not computed before it"));
                }
                let trig_use = matches!(n, Node::Sin(_) | Node::Cos(_));
                if !trig_use && matches!(self.nodes[a], Node::SinCos { .. }) {
                    return Err(format!("node {i}: the sin/cos pair {a} used as a value"));
                }
            }
            let v = match n {
                Node::Input(k) => match inputs.get(*k) {
                    Some(Some(p)) => (p.clone(), Some(0)),
                    Some(None) => {
                        return Err(format!(
                            "node {i}: the angle input `{}` is used outside sin/cos",
                            self.inputs[*k]
                        ))
                    }
                    None => return Err(format!("node {i}: input {k} does not exist")),
                },
                Node::Const(c) => {
                    let p = Poly::constant(Num::sqrt_rat(Rational::int(c.b as i128)).scale(c.c));
                    let pw = if c.c.is_zero() {
                        None
                    } else {
                        Some(c.inv_sqrt_pi as u32)
                    };
                    (p, pw)
                }
                Node::Add(a, b) | Node::Sub(a, b) => {
                    let (pa, wa) = &vals[*a];
                    let (pb, wb) = &vals[*b];
                    let w = match (wa, wb) {
                        (Some(x), Some(y)) if x != y => {
                            return Err(format!(
                                "node {i}: sum of terms with different powers of 1/√π"
                            ))
                        }
                        (Some(x), _) | (None, Some(x)) => Some(*x),
                        (None, None) => None,
                    };
                    let p = if matches!(n, Node::Add(..)) {
                        pa + pb
                    } else {
                        pa - pb
                    };
                    (p, w)
                }
                Node::Mul(a, b) => {
                    let (pa, wa) = &vals[*a];
                    let (pb, wb) = &vals[*b];
                    let w = match (wa, wb) {
                        (Some(x), Some(y)) => Some(x + y),
                        _ => None,
                    };
                    (pa * pb, w)
                }
                Node::Neg(a) => (-vals[*a].0.clone(), vals[*a].1),
                Node::Recip(a) => {
                    if vals[*a].1.unwrap_or(0) != 0 {
                        return Err("reciprocal of a π-scaled value".into());
                    }
                    recips.push(vals[*a].0.clone());
                    (Poly::var("rho"), Some(0))
                }
                Node::Sqrt(a) => {
                    if vals[*a].1.unwrap_or(0) != 0 {
                        return Err("square root of a π-scaled value".into());
                    }
                    sqrts.push(vals[*a].0.clone());
                    (Poly::var("sq"), Some(0))
                }
                // Its value is never read: `Sin`/`Cos` ask `trig`.
                Node::SinCos { .. } => (Poly::zero(), Some(0)),
                Node::Sin(a) | Node::Cos(a) => {
                    let Node::SinCos { input, half } = self.nodes[*a] else {
                        return Err(format!("node {i}: sin/cos of a non-SinCos node"));
                    };
                    let name = self.inputs.get(input).map_or("?", String::as_str);
                    let (s, c) = trig(input, half).ok_or_else(|| {
                        format!(
                            "node {i}: sin/cos of `{name}`{} is not an angle of the form",
                            if half { "/2" } else { "" }
                        )
                    })?;
                    (if matches!(n, Node::Sin(_)) { s } else { c }, Some(0))
                }
            };
            vals.push(v);
        }
        if let Some(o) = self
            .outputs
            .iter()
            .find(|&&o| matches!(self.nodes[o], Node::SinCos { .. }))
        {
            return Err(format!("output node {o}: a sin/cos pair used as a value"));
        }
        let outputs = self
            .outputs
            .iter()
            .map(|&o| (vals[o].0.clone(), vals[o].1.unwrap_or(0)))
            .collect();
        Ok(Evaluated {
            outputs,
            reciprocals: recips,
            sqrts,
        })
    }
}

/// Operation counts of a program.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Negations.
    pub neg: usize,
    /// Divisions (reciprocals).
    pub div: usize,
    /// Square roots.
    pub sqrt: usize,
    /// `sin_cos` calls.
    pub sincos: usize,
}

#[cfg(test)]
mod tests {
    use super::{Node, Step};

    /// Every kernel's schedule computes each live node once, after its operands,
    /// hands each output over once, after its node, and is no worse than node
    /// order by [`super::Program::pressure`].
    #[test]
    fn schedules_are_complete_ordered_and_no_worse_than_node_order() {
        let v = crate::verified().expect("verified kernels");
        let mut reordered = 0;
        for kp in &v.kernels {
            let p = &kp.program;
            let live = p.live();
            let steps = p.schedule();
            let mut at = vec![None; p.nodes.len()];
            let mut handed = vec![0; p.outputs.len()];
            for (t, step) in steps.iter().enumerate() {
                match *step {
                    Step::Node(id) => {
                        assert!(live[id] && at[id].is_none(), "{}: node {id}", kp.fn_name());
                        for x in p.operands(id) {
                            assert!(at[x].is_some(), "{}: {x} before {id}", kp.fn_name());
                        }
                        at[id] = Some(t);
                    }
                    Step::Output(k) => {
                        assert!(at[p.outputs[k]].is_some(), "{}: output {k}", kp.fn_name());
                        handed[k] += 1;
                    }
                }
            }
            assert!(handed.iter().all(|&n| n == 1), "{}", kp.fn_name());
            assert_eq!(
                at.iter().filter(|t| t.is_some()).count(),
                live.iter().filter(|&&l| l).count(),
                "{}",
                kp.fn_name()
            );
            let in_order = p.in_order();
            assert!(
                p.pressure(&steps) <= p.pressure(&in_order),
                "{}",
                kp.fn_name()
            );
            reordered += usize::from(steps != in_order);
        }
        // Some kernels are reordered (D² from quaternions among them).
        assert!(reordered > 0);
    }

    /// Pressure counts values live at once, an output until its step.
    #[test]
    fn pressure_counts_overlapping_live_ranges() {
        let mut p = super::Program::new(&["x", "y"]);
        let (x, y) = (p.input(0), p.input(1));
        let a = p.node(Node::Mul(x, y));
        let b = p.node(Node::Add(x, y));
        p.outputs = vec![a, b];
        let (n, o) = (Step::Node, Step::Output);
        // x, y, a and b are live together when a is handed over last.
        assert_eq!(p.pressure(&[n(x), n(y), n(a), n(b), o(0), o(1)]), 4);
        // Handing a over first frees it before b.
        assert_eq!(p.pressure(&[n(x), n(y), n(a), o(0), n(b), o(1)]), 3);
    }
}
