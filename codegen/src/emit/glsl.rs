//! The GLSL 4.50 printer (f32): vector/matrix parameters (`vec4 q`, `vec3 w`,
//! `mat3 cols`, whose column-major indexing `cols[c][r]` is `F_rc`), outputs
//! through `out` parameters.

use super::{c_access, entry, exact_decimal, input_access, ops, params, CLike};
use crate::kernels::KernelProgram;
use crate::table::Shape;
use crate::Precision;
use std::collections::BTreeMap;

/// A GLSL declaration of `name` with the layout `shape`: `float`, `vec3`/`vec4`,
/// `float name[n]`, `mat3`, `vec2 name[5]` (₂Y₂ₘ), `vec2 name[5][5]` (D²).
fn declare(shape: Shape, name: &str) -> String {
    match shape {
        Shape::Scalar => format!("float {name}"),
        Shape::Array(n @ 2..=4) => format!("vec{n} {name}"),
        Shape::Array(n) => format!("float {name}[{n}]"),
        Shape::Columns => format!("mat3 {name}"),
        Shape::Complex5 => format!("vec2 {name}[5]"),
        Shape::Complex5x5 => format!("vec2 {name}[5][5]"),
    }
}

/// The template fields of one function: `params`, `body` (statements).
pub(crate) fn function(kp: &KernelProgram) -> BTreeMap<&'static str, tera::Value> {
    let mut ps: Vec<String> = params(kp)
        .into_iter()
        .map(|q| declare(q.shape, q.name))
        .collect();
    let e = entry(kp);
    let (out, shape) = (e.output_name(), e.output());
    ps.push(format!("out {}", declare(shape, out)));
    let access = input_access(kp);
    let lit = |x: f64| exact_decimal(x);
    let printer = CLike {
        lit: &lit,
        sin: "sin",
        cos: "cos",
        sqrt: "sqrt",
        half: "0.5",
        one: "1.0",
        access: &c_access,
    };
    let mut body: Vec<String> = ops(kp, &access, Precision::F32)
        .iter()
        .map(|(i, op)| format!("float t{i} = {};", printer.expr(op)))
        .collect();
    let o = &kp.program.outputs;
    let t = |k: usize| format!("t{}", o[k]);
    match shape {
        Shape::Complex5 => {
            for m in 0..5 {
                body.push(format!(
                    "{out}[{m}] = vec2(t{}, t{});",
                    o[2 * m],
                    o[2 * m + 1]
                ));
            }
        }
        Shape::Complex5x5 => {
            for a in 0..5 {
                for b in 0..5 {
                    let k = 2 * (5 * a + b);
                    body.push(format!("{out}[{a}][{b}] = vec2(t{}, t{});", o[k], o[k + 1]));
                }
            }
        }
        Shape::Array(n @ 2..=4) => {
            let parts: Vec<String> = (0..n).map(t).collect();
            body.push(format!("{out} = vec{n}({});", parts.join(", ")));
        }
        Shape::Array(_) => {
            for (k, id) in o.iter().enumerate() {
                body.push(format!("{out}[{k}] = t{id};"));
            }
        }
        Shape::Scalar => body.push(format!("{out} = {};", t(0))),
        Shape::Columns => {
            let col =
                |c: usize| format!("vec3(t{}, t{}, t{})", o[3 * c], o[3 * c + 1], o[3 * c + 2]);
            body.push(format!("{out} = mat3({}, {}, {});", col(0), col(1), col(2)));
        }
    }
    let mut m = BTreeMap::new();
    m.insert("params", ps.join(", ").into());
    m.insert("body", tera::to_value(body).expect("body"));
    m
}
