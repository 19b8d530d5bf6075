//! `s2l2 emit`: the proved kernels as source code for other languages, from
//! `s2l2_codegen::emit::emit` (the same library call a build script can make).

use s2l2_codegen::emit::Lang;
use s2l2_codegen::{Form, Kernel, Precision};

/// The kernel list grammar, shared with `s2l2-codegen --emit`.
pub use s2l2_codegen::emit::parse_kernels;
use std::path::PathBuf;

/// What `s2l2 emit` was asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Target language.
    pub lang: Lang,
    /// Kernels and forms, in the order given.
    pub kernels: Vec<(Kernel, Vec<Form>)>,
    /// Precision (`f32` default for GLSL and WGSL, `f64` otherwise).
    pub precision: Precision,
    /// Output file (written atomically), or stdout.
    pub out: Option<PathBuf>,
}

/// The source text.
pub fn source(options: &Options) -> Result<String, String> {
    s2l2_codegen::emit::emit(options.lang, &options.kernels, options.precision)
}
