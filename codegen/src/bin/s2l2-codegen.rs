//! Writes (`--write`) or checks (`--check`) the generated documentation:
//! `docs/derivations.md` and `docs/errata.md` (glam's `--check` habit).

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mode = std::env::args().nth(1).unwrap_or_default();
    if mode != "--write" && mode != "--check" {
        eprintln!("usage: s2l2-codegen --write | --check");
        return ExitCode::from(2);
    }
    let v = match s2l2_codegen::verified() {
        Ok(v) => v,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    let files = match s2l2_codegen::docs::generated_files(v) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut stale = false;
    for (rel, text) in files {
        let path = root.join(rel);
        if mode == "--write" {
            if let Err(e) = std::fs::write(&path, &text) {
                eprintln!("{}: {e}", path.display());
                return ExitCode::FAILURE;
            }
            println!("wrote {rel}");
        } else if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
            eprintln!("{rel} is stale: run `cargo run -p s2l2-codegen -- --write`");
            stale = true;
        }
    }
    if stale {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
