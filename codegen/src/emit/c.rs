//! The C99 and CUDA printer: one `const` local per node, outputs written through
//! array parameters.

use super::{c_access, entry, exact_decimal, input_access, ops, output_index, params, CLike, Lang};
use crate::kernels::KernelProgram;
use crate::table::{Param, Shape};
use crate::Precision;
use std::collections::BTreeMap;

/// The template fields of one function: `params`, `body` (statements).
pub(crate) fn function(
    kp: &KernelProgram,
    p: Precision,
    _lang: Lang,
) -> BTreeMap<&'static str, tera::Value> {
    let t = match p {
        Precision::F64 => "double",
        Precision::F32 => "float",
    };
    let suffix = match p {
        Precision::F64 => "",
        Precision::F32 => "f",
    };
    // `T name[d0][d1]…`: scalars by value, arrays as `const` inputs, the output written.
    let declare = |q: Param| {
        let dims: String = q.shape.dims().iter().map(|d| format!("[{d}]")).collect();
        format!("{t} {}{dims}", q.name)
    };
    let mut ps: Vec<String> = params(kp)
        .into_iter()
        .map(|q| match q.shape {
            Shape::Scalar => declare(q),
            _ => format!("const {}", declare(q)),
        })
        .collect();
    let (out, shape) = (entry(kp).output_name(), entry(kp).output());
    ps.push(declare(Param { name: out, shape }));
    let access = input_access(kp);
    let lit = |x: f64| format!("{}{suffix}", exact_decimal(x));
    let half = format!("0.5{suffix}");
    let one = format!("1.0{suffix}");
    let (sin, cos, sqrt) = match p {
        Precision::F64 => ("sin", "cos", "sqrt"),
        Precision::F32 => ("sinf", "cosf", "sqrtf"),
    };
    let printer = CLike {
        lit: &lit,
        sin,
        cos,
        sqrt,
        half: &half,
        one: &one,
        access: &c_access,
    };
    let mut body: Vec<String> = ops(kp, &access, p)
        .iter()
        .map(|(i, op)| format!("const {t} t{i} = {};", printer.expr(op)))
        .collect();
    for (i, &o) in kp.program.outputs.iter().enumerate() {
        let idx: String = output_index(shape, i)
            .iter()
            .map(|j| format!("[{j}]"))
            .collect();
        body.push(format!("{out}{idx} = t{o};"));
    }
    let mut m = BTreeMap::new();
    m.insert("params", ps.join(", ").into());
    m.insert("body", tera::to_value(body).expect("body"));
    m
}
