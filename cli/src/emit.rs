//! `s2l2 emit`: the proved kernels as source code for other languages, from
//! `s2l2_codegen::emit::emit` (the same library call a build script can make).

use s2l2_codegen::emit::Lang;
use s2l2_codegen::{Form, Kernel, Precision};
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

fn norm(s: &str) -> String {
    s.replace('-', "_")
}

/// Parses `--kernels K1,K2,…` where each item is `KERNEL` (every form) or
/// `KERNEL:FORM[+FORM…]`; kernel and form names accept `-` or `_`.
pub fn parse_kernels(spec: &str) -> Result<Vec<(Kernel, Vec<Form>)>, String> {
    let mut out: Vec<(Kernel, Vec<Form>)> = Vec::new();
    for item in spec.split(',') {
        let item = item.trim();
        if item.is_empty() {
            return Err(format!("empty item in --kernels {spec:?}"));
        }
        let (k, forms) = match item.split_once(':') {
            Some((k, f)) => (k, Some(f)),
            None => (item, None),
        };
        let kernel = Kernel::parse(&norm(k)).ok_or_else(|| {
            let all: Vec<&str> = Kernel::ALL.iter().map(|k| k.name()).collect();
            format!("unknown kernel {k:?} (expected one of {})", all.join(", "))
        })?;
        let forms = match forms {
            None => kernel.forms().to_vec(),
            Some(f) => f
                .split('+')
                .map(|f| {
                    Form::parse(&norm(f))
                        .filter(|x| kernel.forms().contains(x))
                        .ok_or_else(|| {
                            let all: Vec<&str> = kernel.forms().iter().map(|f| f.name()).collect();
                            format!(
                                "kernel {} has no form {f:?} (available: {})",
                                kernel.name(),
                                all.join(", ")
                            )
                        })
                })
                .collect::<Result<Vec<_>, _>>()?,
        };
        match out.iter_mut().find(|(k, _)| *k == kernel) {
            Some((_, fs)) => {
                for f in forms {
                    if !fs.contains(&f) {
                        fs.push(f);
                    }
                }
            }
            None => out.push((kernel, forms)),
        }
    }
    Ok(out)
}

/// The source text.
pub fn source(options: &Options) -> Result<String, String> {
    s2l2_codegen::emit::emit(options.lang, &options.kernels, options.precision)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernel_specs() {
        let k = parse_kernels("sh2:quaternion+matrix,wigner-d2,encode:duff-lower").unwrap();
        assert_eq!(k[0], (Kernel::Sh2, vec![Form::Quaternion, Form::Matrix]));
        assert_eq!(k[1], (Kernel::WignerD2, Kernel::WignerD2.forms().to_vec()));
        assert_eq!(k[2], (Kernel::Encode, vec![Form::DuffLower]));
        assert!(parse_kernels("sh3").unwrap_err().contains("unknown kernel"));
        assert!(parse_kernels("wigner-d2:theta-phi")
            .unwrap_err()
            .contains("has no form"));
        assert!(parse_kernels("sh2,,encode")
            .unwrap_err()
            .contains("empty item"));
    }
}
