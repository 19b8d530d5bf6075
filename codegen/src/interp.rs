//! A floating-point interpreter of [`Program`]s, in `f32` or `f64`.
//!
//! It performs exactly the operations that every printer emits, node by node and
//! in the same order, without fusing (no FMA): `a + b`, `a − b`, `a · b`, `−a`,
//! `1 / a`, and `sin`, `cos` of `x` or of `x · 0.5`; constants are the correctly
//! rounded values of their exact decimal expansions. It is therefore an
//! independent check of the printers (which must agree with it up to the
//! platform's `sin`/`cos`), and the instrument with which the f32 error of each
//! kernel is measured (`docs/kernels/README.md`).

use crate::emit::rust_tokens::const_text;
use crate::ir::{Const, Node, Program};
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

/// A floating-point type the interpreter evaluates in.
pub trait Real: Copy + std::fmt::Debug {
    /// The correctly rounded value of a constant.
    fn constant(c: &Const) -> Self;
    /// `a + b`.
    fn add(self, o: Self) -> Self;
    /// `a − b`.
    fn sub(self, o: Self) -> Self;
    /// `a · b`.
    fn mul(self, o: Self) -> Self;
    /// `−a`.
    fn neg(self) -> Self;
    /// `1 / a`.
    fn recip(self) -> Self;
    /// `√a` (correctly rounded).
    fn sqrt(self) -> Self;
    /// `a · 0.5` (exact).
    fn half(self) -> Self;
    /// `(sin a, cos a)`.
    fn sin_cos(self) -> (Self, Self);
    /// Widening to `f64` (exact).
    fn to_f64(self) -> f64;
    /// Rounding from `f64`.
    fn from_f64(x: f64) -> Self;
}

/// A constant's correctly rounded values.
#[derive(Clone, Copy)]
#[allow(non_camel_case_types)]
struct Values {
    f32: f32,
    f64: f64,
}

/// The values of a constant, computed once (its decimal expansion is exact
/// integer arithmetic, too slow to repeat at every evaluation).
fn cached(c: &Const) -> Values {
    static CACHE: OnceLock<Mutex<HashMap<Const, Values>>> = OnceLock::new();
    let mut m = CACHE
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    *m.entry(*c).or_insert_with(|| {
        // Rust parses decimal literals with correct rounding.
        let t = const_text(c);
        Values {
            f32: t.parse().expect("a decimal literal"),
            f64: t.parse().expect("a decimal literal"),
        }
    })
}

macro_rules! real {
    ($t:ident) => {
        impl Real for $t {
            fn constant(c: &Const) -> $t {
                cached(c).$t
            }
            fn add(self, o: $t) -> $t {
                self + o
            }
            fn sub(self, o: $t) -> $t {
                self - o
            }
            fn mul(self, o: $t) -> $t {
                self * o
            }
            fn neg(self) -> $t {
                -self
            }
            fn recip(self) -> $t {
                1.0 / self
            }
            fn sqrt(self) -> $t {
                $t::sqrt(self)
            }
            fn half(self) -> $t {
                self * 0.5
            }
            fn sin_cos(self) -> ($t, $t) {
                $t::sin_cos(self)
            }
            fn to_f64(self) -> f64 {
                self as f64
            }
            fn from_f64(x: f64) -> $t {
                x as $t
            }
        }
    };
}
real!(f32);
real!(f64);

/// Evaluates a program on its flat inputs (the order of `program.inputs`),
/// returning its flat outputs.
pub fn eval<T: Real>(program: &Program, inputs: &[T]) -> Vec<T> {
    assert_eq!(
        inputs.len(),
        program.inputs.len(),
        "s2l2-codegen: wrong number of inputs"
    );
    let live = program.live();
    let zero = T::from_f64(0.0);
    let mut v: Vec<(T, T)> = Vec::with_capacity(program.nodes.len());
    for (n, l) in program.nodes.iter().zip(&live) {
        if !*l {
            v.push((zero, zero));
            continue;
        }
        let x = match *n {
            Node::Input(i) => inputs[i],
            Node::Const(ref c) => T::constant(c),
            Node::Add(a, b) => v[a].0.add(v[b].0),
            Node::Sub(a, b) => v[a].0.sub(v[b].0),
            Node::Mul(a, b) => v[a].0.mul(v[b].0),
            Node::Neg(a) => v[a].0.neg(),
            Node::Recip(a) => v[a].0.recip(),
            Node::Sqrt(a) => v[a].0.sqrt(),
            Node::SinCos { input, half } => {
                let x = if half {
                    inputs[input].half()
                } else {
                    inputs[input]
                };
                v.push(x.sin_cos());
                continue;
            }
            Node::Sin(a) => v[a].0,
            Node::Cos(a) => v[a].1,
        };
        v.push((x, zero));
    }
    program.outputs.iter().map(|&o| v[o].0).collect()
}

/// [`eval`] in `f64` on `f64` inputs.
pub fn eval_f64(program: &Program, inputs: &[f64]) -> Vec<f64> {
    eval::<f64>(program, inputs)
}

/// [`eval`] in `f32` on the `f32`-rounded inputs, widened back to `f64`.
pub fn eval_f32(program: &Program, inputs: &[f64]) -> Vec<f64> {
    let x: Vec<f32> = inputs.iter().map(|&x| x as f32).collect();
    eval::<f32>(program, &x)
        .into_iter()
        .map(f64::from)
        .collect()
}
