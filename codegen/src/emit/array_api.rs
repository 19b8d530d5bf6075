//! The array-API printer: functions over the arrays of any library that follows
//! the Python array API standard (NumPy ≥ 2, JAX, CuPy, PyTorch through
//! `array-api-compat`). The layout is the NumPy printer's: angles are arrays
//! broadcast together, `q`, `w`, `cols`, `s`, `r` have their components on the
//! last axes (`cols[..., c, r] = F_rc`), and the result stacks the outputs on
//! new last axes. Only operations of the standard are used (`+ - * /`,
//! `sqrt`, `sin`, `cos`, `asarray`, `broadcast_to`, `stack`, `reshape`), so the
//! functions trace through JAX's transformations (`jit`, `jvp`, `grad`).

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

/// The template fields of one function: `params`, `args` (the array parameters,
/// for the namespace lookup), `body` (statements, the last one `return`).
pub(crate) fn function(kp: &KernelProgram, p: Precision) -> BTreeMap<&'static str, tera::Value> {
    let mut names = Vec::new();
    let mut body = Vec::new();
    let mut shapes = Vec::new();
    let qs = params(kp);
    let args: Vec<String> = qs.iter().map(|q| q.name.to_string()).collect();
    body.push(format!("xp = _namespace(xp, {})", args.join(", ")));
    body.push(format!("T = xp.{}", p.name().replace('f', "float")));
    for q in qs {
        let (n, axes) = (q.name.to_string(), q.shape.dims().len());
        body.push(format!("{n} = xp.asarray({n}, dtype=T)"));
        shapes.push(match axes {
            0 => format!("{n}.shape"),
            k => format!("{n}.shape[:-{k}]"),
        });
        names.push(n);
    }
    body.push(format!("shape = _broadcast_shapes({})", shapes.join(", ")));
    let acc = input_access(kp);
    // A constant is a 0-d array of T: an operation on two constants is then
    // rounded in T, as in the proved program (two Python floats would not be).
    let lit = |x: f64| format!("xp.asarray({}, dtype=T)", exact_decimal(x));
    let printer = CLike {
        lit: &lit,
        sin: "xp.sin",
        cos: "xp.cos",
        sqrt: "xp.sqrt",
        half: "0.5",
        one: "1.0",
        access: &access,
    };
    body.extend(
        ops(kp, &acc, p)
            .iter()
            .map(|(i, op)| format!("t{i} = {}", printer.expr(op))),
    );
    let outs: Vec<String> = kp.program.outputs.iter().map(|o| format!("t{o}")).collect();
    body.push(format!(
        "return _stack(xp, shape, {}, [{}])",
        output_tail(kp),
        outs.join(", ")
    ));
    let mut m = BTreeMap::new();
    m.insert("params", format!("{}, *, xp=None", names.join(", ")).into());
    m.insert("body", tera::to_value(body).expect("body"));
    m
}
