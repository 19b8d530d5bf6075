//! The NumPy printer: vectorized functions. Angles are arrays (broadcast
//! together); `q`, `w`, `cols`, `s`, `r` are arrays whose last axis (axes, for
//! `cols[..., c, r] = F_rc`) are the components; the result stacks the outputs
//! along new last axes, e.g. `(..., 5, 2)` for ₂Y₂ₘ. The array-API printer
//! ([`super::array_api`]) is this layout in other names ([`Spelling`]).

use super::{exact_decimal, input_access, ops, output_tail, params, Access, CLike};
use crate::kernels::KernelProgram;
use crate::Precision;
use std::collections::BTreeMap;

fn access(a: &Access) -> String {
    match a {
        Access::Scalar(n) => n.clone(),
        Access::Elem(n, i) => format!("{n}[..., {i}]"),
        Access::Elem2(n, i, j) => format!("{n}[..., {i}, {j}]"),
    }
}

/// How a module of NumPy's layout names things: the array namespace, the dtype,
/// the broadcast of the batch shapes, a constant, and the stacking call.
pub(super) struct Spelling {
    /// `np`, `xp`: the namespace of `asarray`, `sin`, `cos`, `sqrt`.
    pub ns: &'static str,
    /// `_T`, `T`: the dtype.
    pub dtype: &'static str,
    /// The function that broadcasts the batch shapes.
    pub broadcast: &'static str,
    /// A constant (its exact decimal text) as an expression of the dtype.
    pub lit: fn(&str) -> String,
    /// The literals 0.5 and 1.
    pub half: &'static str,
    pub one: &'static str,
    /// The start of the stacking call, before `shape`: `_stack(`, `_stack(xp, `.
    pub stack: &'static str,
}

const NUMPY: Spelling = Spelling {
    ns: "np",
    dtype: "_T",
    broadcast: "np.broadcast_shapes",
    lit: |x| format!("_T({x})"),
    half: "_T(0.5)",
    one: "_T(1.0)",
    stack: "_stack(",
};

/// The parameter names and the statements (the last one `return`) of a kernel in
/// NumPy's layout, spelled `sp`.
pub(super) fn statements(
    kp: &KernelProgram,
    p: Precision,
    sp: &Spelling,
) -> (Vec<String>, Vec<String>) {
    let mut names = Vec::new();
    let mut body = Vec::new();
    let mut shapes = Vec::new();
    for q in params(kp) {
        // The components are the last axes (none for a scalar).
        let (n, axes) = (q.name.to_string(), q.shape.dims().len());
        body.push(format!("{n} = {}.asarray({n}, dtype={})", sp.ns, sp.dtype));
        shapes.push(match axes {
            0 => format!("{n}.shape"),
            k => format!("{n}.shape[:-{k}]"),
        });
        names.push(n);
    }
    body.push(format!("shape = {}({})", sp.broadcast, shapes.join(", ")));
    let acc = input_access(kp);
    let lit = |x: f64| (sp.lit)(&exact_decimal(x));
    let (sin, cos, sqrt) = (
        format!("{}.sin", sp.ns),
        format!("{}.cos", sp.ns),
        format!("{}.sqrt", sp.ns),
    );
    let printer = CLike {
        lit: &lit,
        sin: &sin,
        cos: &cos,
        sqrt: &sqrt,
        half: sp.half,
        one: sp.one,
        access: &access,
    };
    body.extend(
        ops(kp, &acc, p)
            .iter()
            .map(|(i, op)| format!("t{i} = {}", printer.expr(op))),
    );
    let outs: Vec<String> = kp.program.outputs.iter().map(|o| format!("t{o}")).collect();
    body.push(format!(
        "return {}shape, {}, [{}])",
        sp.stack,
        output_tail(kp),
        outs.join(", ")
    ));
    (names, body)
}

/// The template fields of one function: `params`, `body` (statements, the last
/// one `return`).
pub(crate) fn function(kp: &KernelProgram, p: Precision) -> BTreeMap<&'static str, tera::Value> {
    let (names, body) = statements(kp, p, &NUMPY);
    let mut m = BTreeMap::new();
    m.insert("params", names.join(", ").into());
    m.insert("body", tera::to_value(body).expect("body"));
    m
}
