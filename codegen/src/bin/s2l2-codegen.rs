//! Writes (`--write`) or checks (`--check`) the generated documentation:
//! `docs/derivations.md`, `docs/errata.md` and `docs/kernels/` (glam's
//! `--check` habit); or emits kernels in another language (`--emit LANG`).

use s2l2_codegen::emit::{self, Lang};
use s2l2_codegen::{Form, Kernel, Precision};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "usage: s2l2-codegen --write | --check
       s2l2-codegen --emit LANG [--kernels K1,K2,…] [--forms F1,F2,…] [--precision f32|f64] [--out FILE]
  LANG: rust, c, cuda, glsl, wgsl, numpy (glsl and wgsl: f32 only)
  K: sh2, wigner_d2, encode, decode, frame (default: all)
  F: theta_phi, euler, quaternion, matrix, upper, geodesic_lower, duff_lower,
     theta_phi_field, phi_theta_field, perspective (the last three: frame only)
     (default: every form of each kernel; otherwise the listed forms each kernel has)
  --precision: default f64";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("--write") | Some("--check") if args.len() == 1 => docs(args[0] == "--write"),
        Some("--emit") => emit_cmd(&args[1..]),
        Some("--help") | Some("-h") => {
            println!("{USAGE}");
            Ok(())
        }
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}

fn list<T>(s: &str, what: &str, parse: impl Fn(&str) -> Option<T>) -> Result<Vec<T>, String> {
    s.split(',')
        .filter(|x| !x.is_empty())
        .map(|x| parse(x.trim()).ok_or_else(|| format!("unknown {what} `{x}`\n{USAGE}")))
        .collect()
}

/// The kernels and forms of `--kernels` / `--forms`.
fn request(kernels: Option<&str>, forms: Option<&str>) -> Result<Vec<(Kernel, Vec<Form>)>, String> {
    let ks = match kernels {
        Some(s) => list(s, "kernel", Kernel::parse)?,
        None => Kernel::ALL.to_vec(),
    };
    let fs = forms.map(|s| list(s, "form", Form::parse)).transpose()?;
    let mut out = Vec::new();
    for k in ks {
        let forms: Vec<Form> = match &fs {
            None => k.forms().to_vec(),
            Some(fs) => k
                .forms()
                .iter()
                .copied()
                .filter(|f| fs.contains(f))
                .collect(),
        };
        if forms.is_empty() {
            return Err(format!(
                "kernel `{}` has none of the forms {}; it has {}",
                k.name(),
                forms_of(fs.as_deref().unwrap_or(&[])),
                forms_of(k.forms())
            ));
        }
        out.push((k, forms));
    }
    Ok(out)
}

fn forms_of(fs: &[Form]) -> String {
    fs.iter().map(|f| f.name()).collect::<Vec<_>>().join(", ")
}

fn emit_cmd(args: &[String]) -> Result<(), String> {
    let lang = args
        .first()
        .and_then(|s| Lang::parse(s))
        .ok_or_else(|| format!("--emit needs a language\n{USAGE}"))?;
    let (mut kernels, mut forms, mut precision, mut out) = (None, None, Precision::F64, None);
    let mut it = args[1..].iter();
    while let Some(a) = it.next() {
        let mut value = || {
            it.next()
                .ok_or_else(|| format!("{a} needs a value\n{USAGE}"))
        };
        match a.as_str() {
            "--kernels" => kernels = Some(value()?.clone()),
            "--forms" => forms = Some(value()?.clone()),
            "--precision" => {
                precision = match value()?.as_str() {
                    "f32" => Precision::F32,
                    "f64" => Precision::F64,
                    p => return Err(format!("unknown precision `{p}` (f32 or f64)")),
                }
            }
            "--out" => out = Some(PathBuf::from(value()?)),
            _ => return Err(format!("unknown option `{a}`\n{USAGE}")),
        }
    }
    let req = request(kernels.as_deref(), forms.as_deref())?;
    let text = emit::emit(lang, &req, precision)?;
    match out {
        Some(p) => std::fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display())),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

fn docs(write: bool) -> Result<(), String> {
    let v = s2l2_codegen::verified()?;
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut files: Vec<(String, String)> = s2l2_codegen::docs::generated_files(v)?
        .into_iter()
        .map(|(p, t)| (p.to_string(), t))
        .collect();
    files.extend(s2l2_codegen::kernel_docs::generated_files(v, &root)?);
    let mut stale = Vec::new();
    for (rel, text) in files {
        let path = root.join(&rel);
        if write {
            if let Some(dir) = path.parent() {
                std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            }
            std::fs::write(&path, &text).map_err(|e| format!("{}: {e}", path.display()))?;
            println!("wrote {rel}");
        } else if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
            eprintln!("{rel} is stale: run `cargo run -p s2l2-codegen -- --write`");
            stale.push(rel);
        }
    }
    // The orders are compiled in: a rewritten orders.rs takes effect on the next build.
    let orders_rs = std::fs::read_to_string(root.join("codegen/src/orders.rs")).unwrap_or_default();
    if write && orders_rs != s2l2_codegen::kernels::ORDERS_RS {
        return Err("codegen/src/orders.rs changed (another operation order was chosen): run `cargo run -p s2l2-codegen -- --write` again so that the samples are built with it".into());
    }
    if stale.is_empty() {
        Ok(())
    } else {
        Err(format!("{} generated file(s) stale", stale.len()))
    }
}
