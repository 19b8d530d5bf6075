//! # s2l2-codegen
//!
//! Exact symbolic derivations of the degree-2 spin-2 spherical harmonics ₂Y₂ₘ and
//! of the Wigner matrix D² in every form (θφ, Euler angles, quaternion, rotation
//! matrix), exact proofs of the identities of Appendix C of the S2L2 supplement,
//! checks of its printed formulas, and emitters: Rust tokens for the
//! `s2l2-macros` proc-macro and tera-rendered documentation.
//!
//! No floating-point arithmetic is used in any derivation or proof; see
//! [`exact`]. [`verified`] runs everything once per process. The rounding-error
//! bounds of the emitted programs ([`bound`]) are computed in outward-rounded
//! `f64`.

pub mod accuracy;
pub mod bound;
pub mod derive;
pub mod docs;
pub mod emit;
pub mod exact;
pub mod examples;
pub mod interp;
pub mod ir;
pub mod kernel_docs;
pub mod kernel_proofs;
pub mod kernels;
pub mod latex;
pub mod order_policy;
mod orders;
pub mod proofs;
pub mod table;

pub use derive::Form;
pub use kernels::Kernel;

use proc_macro2::TokenStream;
use std::sync::OnceLock;

/// Floating-point precision of emitted code.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Precision {
    /// `f32`.
    F32,
    /// `f64`.
    F64,
}

impl Precision {
    /// `f32` or `f64`.
    pub fn name(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::F64 => "f64",
        }
    }
}

/// Everything derived, built and proved.
pub struct Verified {
    /// The derived forms.
    pub forms: derive::Forms,
    /// Every proof and printed-formula check, including one per kernel program.
    pub proofs: Vec<proofs::Proof>,
    /// Every kernel program.
    pub kernels: Vec<kernels::KernelProgram>,
}

impl Verified {
    /// The program of a kernel in a form.
    pub fn kernel(&self, k: Kernel, f: Form) -> Option<&kernels::KernelProgram> {
        self.kernels
            .iter()
            .find(|kp| kp.kernel == k && kp.form == f)
    }
}

fn run() -> Result<Verified, String> {
    let forms = derive::derive()?;
    let mut proofs = proofs::prove_all(&forms);
    let mut programs = Vec::new();
    for k in Kernel::ALL {
        for &f in k.forms() {
            let kp = kernels::build(k, f, &forms);
            proofs.push(kernel_proofs::prove(&kp, &forms));
            programs.push(kp);
        }
    }
    let failed: Vec<String> = proofs
        .iter()
        .filter(|p| !p.ok())
        .map(|p| {
            format!(
                "{} (Eq. {}): {} — expected to {}, but it {}",
                p.id,
                if p.equation.is_empty() {
                    "-"
                } else {
                    &p.equation
                },
                p.statement,
                if p.expected { "hold" } else { "fail" },
                if p.holds { "holds" } else { "fails" }
            )
        })
        .collect();
    if !failed.is_empty() {
        return Err(format!(
            "s2l2-codegen: exact proof failed:\n  {}",
            failed.join("\n  ")
        ));
    }
    Ok(Verified {
        forms,
        proofs,
        kernels: programs,
    })
}

/// Derives, builds and proves everything, once per process.
pub fn verified() -> Result<&'static Verified, String> {
    static CELL: OnceLock<Result<Verified, String>> = OnceLock::new();
    CELL.get_or_init(run).as_ref().map_err(Clone::clone)
}

/// What a front end asks for.
#[derive(Clone, Debug)]
pub struct Request {
    /// Precision of the emitted functions.
    pub precision: Precision,
    /// Kernels and the forms wanted for each.
    pub kernels: Vec<(Kernel, Vec<Form>)>,
    /// Path of a module with `sin_cos(x) -> (sin, cos)` and `sqrt(x)`; `None` uses
    /// the inherent `f32`/`f64` methods (std).
    pub math: Option<TokenStream>,
}

/// Emits exactly the requested kernels as Rust items.
pub fn emit_rust(req: &Request) -> Result<TokenStream, String> {
    let v = verified()?;
    let mut out = TokenStream::new();
    for (k, forms) in &req.kernels {
        for &f in forms {
            let kp = v
                .kernel(*k, f)
                .ok_or_else(|| format!("kernel `{}` has no form `{}`", k.name(), f.name()))?;
            out.extend(emit::rust_tokens::function(
                kp,
                req.precision,
                req.math.as_ref(),
            ));
        }
    }
    Ok(out)
}
