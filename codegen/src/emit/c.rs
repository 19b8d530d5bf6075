//! The C99 and CUDA printer: one `const` local per node, outputs written through
//! array parameters.

use super::{
    c_access, exact_decimal, input_access, ops, output_index, output_name, params, CLike, Lang,
    Param,
};
use crate::kernels::{Kernel, KernelProgram};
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
    let mut ps: Vec<String> = params(kp)
        .into_iter()
        .map(|q| match q {
            Param::Angle(i) => format!("{t} {}", kp.program.inputs[i]),
            Param::Quaternion => format!("const {t} q[4]"),
            Param::Direction => format!("const {t} w[3]"),
            Param::Up => format!("const {t} u[3]"),
            Param::Columns => format!("const {t} cols[3][3]"),
            Param::Stokes => format!("const {t} s[4]"),
            Param::S2l2 => format!("const {t} r[12]"),
        })
        .collect();
    let out = output_name(kp.kernel);
    ps.push(match kp.kernel {
        Kernel::Sh2 => format!("{t} {out}[5][2]"),
        Kernel::WignerD2 => format!("{t} {out}[5][5][2]"),
        Kernel::Encode => format!("{t} {out}[12]"),
        Kernel::Decode => format!("{t} {out}[4]"),
        Kernel::Frame => format!("{t} {out}[3][3]"),
    });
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
        let idx: String = output_index(kp.kernel, i)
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
