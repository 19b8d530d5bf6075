//! The GLSL 4.50 printer (f32): vector/matrix parameters (`vec4 q`, `vec3 w`,
//! `mat3 cols`, whose column-major indexing `cols[c][r]` is `F_rc`), outputs
//! through `out` parameters.

use super::{c_access, exact_decimal, input_access, ops, output_name, params, CLike, Param};
use crate::kernels::{Kernel, KernelProgram};
use crate::Precision;
use std::collections::BTreeMap;

/// The template fields of one function: `params`, `body` (statements).
pub(crate) fn function(kp: &KernelProgram) -> BTreeMap<&'static str, tera::Value> {
    let mut ps: Vec<String> = params(kp)
        .into_iter()
        .map(|q| match q {
            Param::Angle(i) => format!("float {}", kp.program.inputs[i]),
            Param::Quaternion => "vec4 q".into(),
            Param::Direction => "vec3 w".into(),
            Param::Up => "vec3 u".into(),
            Param::Columns => "mat3 cols".into(),
            Param::Stokes => "vec4 s".into(),
            Param::S2l2 => "float r[12]".into(),
        })
        .collect();
    let out = output_name(kp.kernel);
    ps.push(match kp.kernel {
        Kernel::Sh2 => format!("out vec2 {out}[5]"),
        Kernel::WignerD2 => format!("out vec2 {out}[5][5]"),
        Kernel::Encode => format!("out float {out}[12]"),
        Kernel::Decode => format!("out vec4 {out}"),
        Kernel::Frame => format!("out mat3 {out}"),
    });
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
    match kp.kernel {
        Kernel::Sh2 => {
            for m in 0..5 {
                body.push(format!(
                    "{out}[{m}] = vec2(t{}, t{});",
                    o[2 * m],
                    o[2 * m + 1]
                ));
            }
        }
        Kernel::WignerD2 => {
            for a in 0..5 {
                for b in 0..5 {
                    let k = 2 * (5 * a + b);
                    body.push(format!("{out}[{a}][{b}] = vec2(t{}, t{});", o[k], o[k + 1]));
                }
            }
        }
        Kernel::Encode => {
            for (k, id) in o.iter().enumerate() {
                body.push(format!("{out}[{k}] = t{id};"));
            }
        }
        Kernel::Decode => {
            body.push(format!(
                "{out} = vec4(t{}, t{}, t{}, t{});",
                o[0], o[1], o[2], o[3]
            ));
        }
        Kernel::Frame => {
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
