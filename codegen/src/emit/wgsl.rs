//! The WGSL printer (f32): vector/matrix parameters (`q: vec4<f32>`,
//! `w: vec3<f32>`, `cols: mat3x3<f32>` with `cols[c][r] = F_rc`), results
//! returned by value.

use super::{c_access, exact_decimal, input_access, ops, params, CLike, Param};
use crate::kernels::{Kernel, KernelProgram};
use crate::Precision;
use std::collections::BTreeMap;

/// The template fields of one function: `params`, `ret` (the result type),
/// `body` (statements, the last one `return`).
pub(crate) fn function(kp: &KernelProgram) -> BTreeMap<&'static str, tera::Value> {
    let ps: Vec<String> = params(kp)
        .into_iter()
        .map(|q| match q {
            Param::Angle(i) => format!("{}: f32", kp.program.inputs[i]),
            Param::Quaternion => "q: vec4<f32>".into(),
            Param::Direction => "w: vec3<f32>".into(),
            Param::Up => "u: vec3<f32>".into(),
            Param::Columns => "cols: mat3x3<f32>".into(),
            Param::Stokes => "s: vec4<f32>".into(),
            Param::S2l2 => "r: array<f32, 12>".into(),
        })
        .collect();
    let ret = match kp.kernel {
        Kernel::Sh2 => "array<vec2<f32>, 5>",
        Kernel::WignerD2 => "array<array<vec2<f32>, 5>, 5>",
        Kernel::Encode => "array<f32, 12>",
        Kernel::Decode => "vec4<f32>",
        Kernel::Frame => "mat3x3<f32>",
    };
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
    let value = match kp.kernel {
        Kernel::Sh2 => format!(
            "array<vec2<f32>, 5>({})",
            (0..5).map(|m| pair(2 * m)).collect::<Vec<_>>().join(", ")
        ),
        Kernel::WignerD2 => {
            let rows: Vec<String> = (0..5)
                .map(|a| {
                    let r: Vec<String> = (0..5).map(|b| pair(2 * (5 * a + b))).collect();
                    format!("array<vec2<f32>, 5>({})", r.join(", "))
                })
                .collect();
            format!("array<array<vec2<f32>, 5>, 5>({})", rows.join(", "))
        }
        Kernel::Encode => format!(
            "array<f32, 12>({})",
            o.iter()
                .map(|i| format!("t{i}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Kernel::Decode => format!("vec4<f32>(t{}, t{}, t{}, t{})", o[0], o[1], o[2], o[3]),
        Kernel::Frame => {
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
