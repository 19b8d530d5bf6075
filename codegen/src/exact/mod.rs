//! Exact arithmetic: rationals, the coefficient field `Q(i)(√2, √3, …)`,
//! Laurent polynomials over it, and decimal expansions of constants.
//! No floating point is used anywhere in this module tree.

pub mod decimal;
pub mod field;
pub mod poly;
pub mod rational;

pub use field::Num;
pub use poly::{Poly, Var};
pub use rational::Rational;
