//! The Dr.Jit printer: functions over Dr.Jit's JIT arrays (the LLVM and CUDA
//! backends, with or without automatic differentiation), as Mitsuba 3 uses
//! them. Each input scalar is one Dr.Jit array (one lane per item): angles are
//! arrays, `q`, `w`, `s`, `r` are sequences of arrays indexed `q[i]` (a Dr.Jit
//! `Array4f`, a tuple, a list), `cols` is indexed `cols[c][r] = F_rc` (a Mitsuba
//! `Matrix3f` `M` is indexed `M[r][c]`: pass `M.T`). The result is
//! nested tuples of arrays, outermost axis first (`y[m + 2][0..2]` for ₂Y₂ₘ),
//! a pytree that `dr.eval`, `dr.forward_to` and `dr.backward` accept.

use super::{c_access, exact_decimal, input_access, ops, output_tail, params, CLike};
use crate::kernels::KernelProgram;
use crate::Precision;
use std::collections::BTreeMap;

/// The template fields of one function: `params`, `body` (statements, the last
/// one `return`).
pub(crate) fn function(kp: &KernelProgram, p: Precision) -> BTreeMap<&'static str, tera::Value> {
    let names: Vec<String> = params(kp).iter().map(|q| q.name.to_string()).collect();
    let mut body = vec![format!("T = _float_type(T, {})", names.join(", "))];
    let acc = input_access(kp);
    let access = |a: &super::Access| format!("T({})", c_access(a));
    let lit = |x: f64| format!("T({})", exact_decimal(x));
    let printer = CLike {
        lit: &lit,
        sin: "dr.sin",
        cos: "dr.cos",
        sqrt: "dr.sqrt",
        half: "0.5",
        one: "1.0",
        access: &access,
    };
    let mut inputs = Vec::new();
    for (i, op) in ops(kp, &acc, p) {
        if matches!(op, super::Op::Input(_) | super::Op::Arg(..)) {
            inputs.push(format!("t{i}"));
        }
        body.push(format!("t{i} = {}", printer.expr(&op)));
    }
    let outs: Vec<String> = kp.program.outputs.iter().map(|o| format!("t{o}")).collect();
    body.push(format!(
        "return _nest(T, _width({}), {}, [{}])",
        inputs.join(", "),
        output_tail(kp),
        outs.join(", ")
    ));
    let mut m = BTreeMap::new();
    m.insert("params", format!("{}, *, T=None", names.join(", ")).into());
    m.insert("body", tera::to_value(body).expect("body"));
    m
}
