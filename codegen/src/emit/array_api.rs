//! The array-API printer: functions over the arrays of any library that follows
//! the Python array API standard (NumPy ≥ 2, JAX, CuPy, PyTorch through
//! `array-api-compat`). The layout and statements are the NumPy printer's
//! ([`super::numpy::statements`]): angles are arrays broadcast together, `q`,
//! `w`, `cols`, `s`, `r` have their components on the last axes
//! (`cols[..., c, r] = F_rc`), and the result stacks the outputs on new last
//! axes. Only operations of the standard are used (`+ - * /`, `sqrt`, `sin`,
//! `cos`, `asarray`, `broadcast_to`, `stack`, `reshape`), so the functions trace
//! through JAX's transformations (`jit`, `jvp`, `grad`).

use super::numpy::{statements, Spelling};
use crate::kernels::KernelProgram;
use crate::Precision;
use std::collections::BTreeMap;

/// A constant is a 0-d array of T: an operation on two constants is then
/// rounded in T, as in the proved program (two Python floats would not be).
const ARRAY_API: Spelling = Spelling {
    ns: "xp",
    dtype: "T",
    broadcast: "_broadcast_shapes",
    lit: |x| format!("xp.asarray({x}, dtype=T)"),
    half: "0.5",
    one: "1.0",
    stack: "_stack(xp, ",
};

/// The template fields of one function: `params`, `body` (statements, the last
/// one `return`): the namespace of the arguments and the dtype first.
pub(crate) fn function(kp: &KernelProgram, p: Precision) -> BTreeMap<&'static str, tera::Value> {
    let (names, rest) = statements(kp, p, &ARRAY_API);
    let mut body = vec![
        format!("xp = _namespace(xp, {})", names.join(", ")),
        format!("T = xp.{}", p.name().replace('f', "float")),
    ];
    body.extend(rest);
    let mut m = BTreeMap::new();
    m.insert("params", format!("{}, *, xp=None", names.join(", ")).into());
    m.insert("body", tera::to_value(body).expect("body"));
    m
}
