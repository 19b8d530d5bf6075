//! The arguments of `s2l2 emit`.

use std::path::PathBuf;

use clap::Args;
use s2l2_codegen::emit::Lang;
use s2l2_codegen::Precision;

use crate::emit::{parse_kernels, Options};

/// Write the proved kernels as C, CUDA, GLSL, WGSL, NumPy, array-API, Dr.Jit or Rust source
///
/// Writes the kernels, emitted from the same proved expression trees as the Rust
/// kernels, as one source file (stdout, or FILE written atomically).
#[derive(Args, Clone, Debug, Default, PartialEq, Eq)]
#[command(after_long_help = AFTER)]
pub struct EmitArgs {
    /// rust, c, cuda, glsl, wgsl, numpy, array-api, drjit or gappa
    ///
    /// rust, c (C99 header, static inline), cuda (__host__ __device__), glsl
    /// (450, f32 only), wgsl (f32 only), numpy (vectorized functions on arrays),
    /// array-api (Python array API standard: NumPy >= 2, JAX, CuPy, PyTorch),
    /// drjit (Dr.Jit JIT arrays, Mitsuba 3's LLVM/CUDA backends, differentiable),
    /// gappa (a Gappa script certifying each kernel's rounding-error bound;
    /// every form; see docs/gappa.md)
    #[arg(long, value_name = "LANG", verbatim_doc_comment)]
    pub lang: Option<String>,
    /// Comma-separated items KERNEL or KERNEL:FORM[+FORM...]
    ///
    /// Comma-separated items KERNEL or KERNEL:FORM[+FORM...]: sh2 (theta_phi,
    /// euler, quaternion, matrix), wigner_d2 (euler, quaternion, matrix),
    /// encode and decode (those four and upper, geodesic_lower, duff_lower: a
    /// unit direction with the geodesic/Duff frame field), frame (upper,
    /// geodesic_lower, duff_lower: that field's frame itself; theta_phi_field,
    /// phi_theta_field, perspective: through one square root; perspective
    /// takes an up vector); a bare KERNEL means all its forms. Names take `-`
    /// or `_`.
    #[arg(long, value_name = "LIST", verbatim_doc_comment)]
    pub kernels: Option<String>,
    /// f32 or f64 (default: f32 for glsl and wgsl, else f64)
    #[arg(long, value_name = "P")]
    pub precision: Option<String>,
    /// Write FILE (atomically) instead of stdout
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

const AFTER: &str = "\
The file's header states the generator version, the conventions and the
identities proved; see docs/kernels/README.md and docs/derivations.md.
Exit status: 0 on success, 2 on a usage error, 1 on an I/O error.";

impl EmitArgs {
    /// The language, kernels, precision and output these arguments name.
    pub fn options(&self) -> Result<Options, String> {
        let lang = self.lang.as_deref().ok_or("missing --lang")?;
        let lang = Lang::parse(lang)
            .ok_or_else(|| format!("unknown language {lang:?} (expected {})", Lang::names()))?;
        let kernels = parse_kernels(self.kernels.as_deref().ok_or("missing --kernels")?)?;
        let precision = match self.precision.as_deref() {
            None if lang.has_f64() => Precision::F64,
            None => Precision::F32,
            Some("f32") => Precision::F32,
            Some("f64") => Precision::F64,
            Some(p) => return Err(format!("unknown precision {p:?} (expected f32 or f64)")),
        };
        if precision == Precision::F64 && !lang.has_f64() {
            return Err(format!(
                "{} kernels are f32 only: use --precision f32",
                lang.name()
            ));
        }
        Ok(Options {
            lang,
            kernels,
            precision,
            out: self.out.clone(),
        })
    }
}
