//! s2l2-codegen: exact derivations, proofs and emitters.
pub mod exact;
pub mod derive;
pub mod proofs;
