//! Writes (`--write`) or checks (`--check`) the generated documentation:
//! `docs/derivations.md`, `docs/errata.md`, `docs/kernels/`, the operation orders
//! and the table of the generator's bounds (glam's `--check` habit); or emits
//! kernels in another language (`--emit LANG`).

use s2l2_codegen::emit::{self, Lang};
use s2l2_codegen::{Kernel, Precision};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "usage: s2l2-codegen --write | --check
       s2l2-codegen --emit LANG [--kernels LIST] [--precision f32|f64] [--out FILE]
  LANG: rust, c, cuda, glsl, wgsl, numpy, array-api, drjit, gappa (glsl and wgsl: f32 only)
  LIST: comma-separated KERNEL or KERNEL:FORM[+FORM…], as `s2l2 emit --kernels`
     KERNEL: sh2, wigner_d2, encode, decode, frame (default: all, every form)
     FORM: theta_phi, euler, quaternion, matrix, upper, geodesic_lower, duff_lower,
     theta_phi_field, phi_theta_field, perspective (the last three: frame only)
  --precision: default f64, f32 for glsl and wgsl";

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

fn emit_cmd(args: &[String]) -> Result<(), String> {
    let lang = args
        .first()
        .and_then(|s| Lang::parse(s))
        .ok_or_else(|| format!("--emit needs a language\n{USAGE}"))?;
    let (mut kernels, mut precision, mut out) = (None, None, None);
    let mut it = args[1..].iter();
    while let Some(a) = it.next() {
        let mut value = || {
            it.next()
                .ok_or_else(|| format!("{a} needs a value\n{USAGE}"))
        };
        match a.as_str() {
            "--kernels" => kernels = Some(value()?.clone()),
            "--precision" => {
                precision = Some(match value()?.as_str() {
                    "f32" => Precision::F32,
                    "f64" => Precision::F64,
                    p => return Err(format!("unknown precision `{p}` (f32 or f64)")),
                })
            }
            "--out" => out = Some(PathBuf::from(value()?)),
            _ => return Err(format!("unknown option `{a}`\n{USAGE}")),
        }
    }
    let req = match kernels {
        Some(list) => emit::parse_kernels(&list)?,
        None => Kernel::ALL
            .iter()
            .map(|&k| (k, k.forms().to_vec()))
            .collect(),
    };
    // As `s2l2 emit`: f32 by default for the languages without f64.
    let precision = precision.unwrap_or(if lang.has_f64() {
        Precision::F64
    } else {
        Precision::F32
    });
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
    // The kernel files and the bound table first: the pages of `docs` read the
    // committed table's consumers (docs/gappa.md), so a new table is written
    // even when they refuse the old pages (run `--write` again, after the Gappa
    // step where the bounded entries changed).
    let mut files: Vec<(String, String)> = s2l2_codegen::kernel_docs::generated_files(v, &root)?;
    let pages = s2l2_codegen::docs::generated_files(v, &root);
    let pages_err = match pages {
        Ok(p) => {
            files.extend(p.into_iter().map(|(p, t)| (p.to_string(), t)));
            None
        }
        Err(e) if write => Some(e),
        Err(e) => return Err(e),
    };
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
    // So is the bound table, which the emitted documentation reads.
    let table = s2l2_codegen::bound::table::PATH;
    let table_txt = std::fs::read_to_string(root.join(table)).unwrap_or_default();
    if write && table_txt != s2l2_codegen::bound::table::TEXT {
        return Err(format!("{table} changed (the generator's bounds): run `cargo run -p s2l2-codegen -- --write` again so that the documentation shows them"));
    }
    if let Some(e) = pages_err {
        return Err(format!(
            "{e} (the kernel files and the bound table were written)"
        ));
    }
    if stale.is_empty() {
        Ok(())
    } else {
        Err(format!("{} generated file(s) stale", stale.len()))
    }
}
