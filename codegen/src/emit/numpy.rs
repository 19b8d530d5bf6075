//! The NumPy printer: vectorized functions. Angles are arrays (broadcast
//! together); `q`, `w`, `cols`, `s`, `r` are arrays whose last axis (axes, for
//! `cols[..., c, r] = F_rc`) are the components; the result stacks the outputs
//! along new last axes, e.g. `(..., 5, 2)` for ₂Y₂ₘ.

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

/// The template fields of one function: `params`, `body` (statements, the last
/// one `return`).
pub(crate) fn function(kp: &KernelProgram, p: Precision) -> BTreeMap<&'static str, tera::Value> {
    let mut names = Vec::new();
    let mut body = Vec::new();
    let mut shapes = Vec::new();
    for q in params(kp) {
        // The components are the last axes (none for a scalar).
        let (n, axes) = (q.name.to_string(), q.shape.dims().len());
        body.push(format!("{n} = np.asarray({n}, dtype=_T)"));
        shapes.push(match axes {
            0 => format!("{n}.shape"),
            k => format!("{n}.shape[:-{k}]"),
        });
        names.push(n);
    }
    body.push(format!(
        "shape = np.broadcast_shapes({})",
        shapes.join(", ")
    ));
    let acc = input_access(kp);
    let lit = |x: f64| format!("_T({})", exact_decimal(x));
    let printer = CLike {
        lit: &lit,
        sin: "np.sin",
        cos: "np.cos",
        sqrt: "np.sqrt",
        half: "_T(0.5)",
        one: "_T(1.0)",
        access: &access,
    };
    body.extend(
        ops(kp, &acc, p)
            .iter()
            .map(|(i, op)| format!("t{i} = {}", printer.expr(op))),
    );
    let outs: Vec<String> = kp.program.outputs.iter().map(|o| format!("t{o}")).collect();
    body.push(format!(
        "return _stack(shape, {}, [{}])",
        output_tail(kp),
        outs.join(", ")
    ));
    let mut m = BTreeMap::new();
    m.insert("params", names.join(", ").into());
    m.insert("body", tera::to_value(body).expect("body"));
    m
}
