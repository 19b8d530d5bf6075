//! The WGSL printer (f32): vector/matrix parameters (`q: vec4<f32>`,
//! `w: vec3<f32>`, `cols: mat3x3<f32>` with `cols[c][r] = F_rc`), results
//! returned by value.

use super::{c_access, entry, exact_decimal, input_access, ops, params, CLike};
use crate::kernels::KernelProgram;
use crate::table::Shape;
use crate::Precision;
use std::collections::BTreeMap;

/// The WGSL type of a layout: `f32`, `vec3<f32>`/`vec4<f32>`, `array<f32, n>`,
/// `mat3x3<f32>`, `array<vec2<f32>, 5>` (₂Y₂ₘ), `array<array<vec2<f32>, 5>, 5>` (D²).
fn wgsl_type(shape: Shape) -> String {
    match shape {
        Shape::Scalar => "f32".into(),
        Shape::Array(n @ 2..=4) => format!("vec{n}<f32>"),
        Shape::Array(n) => format!("array<f32, {n}>"),
        Shape::Columns => "mat3x3<f32>".into(),
        Shape::Complex5 => "array<vec2<f32>, 5>".into(),
        Shape::Complex5x5 => "array<array<vec2<f32>, 5>, 5>".into(),
    }
}

/// The template fields of one function: `params`, `ret` (the result type),
/// `body` (statements, the last one `return`).
pub(crate) fn function(kp: &KernelProgram) -> BTreeMap<&'static str, tera::Value> {
    let ps: Vec<String> = params(kp)
        .into_iter()
        .map(|q| format!("{}: {}", q.name, wgsl_type(q.shape)))
        .collect();
    let ret = wgsl_type(entry(kp).output());
    let access = input_access(kp);
    let lit = |x: f64| format!("{}f", exact_decimal(x));
    let printer = CLike {
        lit: &lit,
        sin: "sin",
        cos: "cos",
        sqrt: "sqrt",
        half: "0.5f",
        one: "1.0f",
        access: &c_access,
    };
    let mut body: Vec<String> = ops(kp, &access, Precision::F32)
        .iter()
        .map(|(i, op)| format!("let t{i} = {};", printer.expr(op)))
        .collect();
    let o = &kp.program.outputs;
    let pair = |k: usize| format!("vec2<f32>(t{}, t{})", o[k], o[k + 1]);
    let value = match entry(kp).output() {
        Shape::Complex5 => format!(
            "array<vec2<f32>, 5>({})",
            (0..5).map(|m| pair(2 * m)).collect::<Vec<_>>().join(", ")
        ),
        Shape::Complex5x5 => {
            let rows: Vec<String> = (0..5)
                .map(|a| {
                    let r: Vec<String> = (0..5).map(|b| pair(2 * (5 * a + b))).collect();
                    format!("array<vec2<f32>, 5>({})", r.join(", "))
                })
                .collect();
            format!("array<array<vec2<f32>, 5>, 5>({})", rows.join(", "))
        }
        Shape::Scalar => format!("t{}", o[0]),
        Shape::Array(n @ 2..=4) => format!(
            "vec{n}<f32>({})",
            o.iter()
                .map(|i| format!("t{i}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Shape::Array(n) => format!(
            "array<f32, {n}>({})",
            o.iter()
                .map(|i| format!("t{i}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Shape::Columns => {
            let col = |c: usize| {
                format!(
                    "vec3<f32>(t{}, t{}, t{})",
                    o[3 * c],
                    o[3 * c + 1],
                    o[3 * c + 2]
                )
            };
            format!("mat3x3<f32>({}, {}, {})", col(0), col(1), col(2))
        }
    };
    body.push(format!("return {value};"));
    let mut m = BTreeMap::new();
    m.insert("params", ps.join(", ").into());
    m.insert("ret", ret.into());
    m.insert("body", tera::to_value(body).expect("body"));
    m
}
