//! The `s2l2` command line: a reference oracle over the library's kernels.
//!
//! `s2l2 eval KERNEL --form FORM [--precision f64|f32]` reads rows of numbers
//! from stdin and writes one row of kernel values per row to stdout: ₂Y₂ₘ
//! (`sh2`), D² (`wigner_d2`), the S2L2 vector of a Stokes vector and back
//! (`encode`, `decode`, also with `--form direction --field FIELD`), and the
//! frame of a frame field at a direction (`frame --field FIELD`); see
//! `s2l2 eval --help`. `s2l2 validate` reproduces the paper's numerical
//! validation (supplement, Appendix D); see [`validate`]. The command line is
//! defined once, in [`args`] (clap): `s2l2 --help`, `s2l2 --version`,
//! `s2l2 completions SHELL` and `s2l2 manpage` are generated from it.

#![warn(missing_docs)]

pub mod args;
pub mod atomic;
pub mod bench;
pub mod emit;
pub mod envmap;
pub mod eval;
pub mod json;
pub mod kernel;
pub mod precision;
pub mod rng;
pub mod rows;
pub mod shortest;
pub mod stats;
pub mod validate;

use std::ffi::OsString;
use std::io::{self, Read, Write};

use args::Command;

/// Exit status on success.
pub const EXIT_OK: u8 = 0;
/// Exit status on an I/O error.
pub const EXIT_IO: u8 = 1;
/// Exit status on a usage error or bad input.
pub const EXIT_USAGE: u8 = 2;

/// Runs the command line `args` (without the program name) and returns the
/// exit status; messages go to `stderr`.
pub fn run<I, S, R, W, E>(args: I, stdin: R, stdout: W, mut stderr: E) -> u8
where
    I: IntoIterator<Item = S>,
    S: Into<OsString>,
    R: Read,
    W: Write,
    E: Write,
{
    let command = match args::parse(args) {
        Ok(command) => command,
        Err(e) => {
            let _ = writeln!(stderr, "s2l2: {e}");
            return EXIT_USAGE;
        }
    };
    match command {
        Command::Help(text) => write_text(text.as_bytes(), stdout, stderr),
        Command::Completions(shell) => {
            let mut text = Vec::new();
            clap_complete::generate(shell, &mut args::command(), "s2l2", &mut text);
            write_text(&text, stdout, stderr)
        }
        Command::Manpage => {
            let mut text = Vec::new();
            match clap_mangen::Man::new(args::command()).render(&mut text) {
                Ok(()) => write_text(&text, stdout, stderr),
                Err(e) => write_failed(&e, stderr),
            }
        }
        Command::Eval(options) => match eval::run(options, stdin, stdout) {
            Ok(()) => EXIT_OK,
            Err(eval::Error::Write(e)) => write_failed(&e, stderr),
            Err(e @ eval::Error::Read(_)) => {
                let _ = writeln!(stderr, "s2l2: {e}");
                EXIT_IO
            }
            Err(e @ eval::Error::Input { .. }) => {
                let _ = writeln!(stderr, "s2l2: {e}");
                EXIT_USAGE
            }
        },
        Command::Validate(options) => run_validate(&options, stdout, stderr),
        Command::Emit(options) => run_emit(&options, stdout, stderr),
        Command::Bench(options) => run_bench(&options, stdout, stderr),
        Command::Envmap(options) => envmap::run(&options, stdout, stderr),
    }
}

/// `s2l2 emit`: the source text to stdout or, atomically, to `--out`.
fn run_emit<W: Write, E: Write>(options: &emit::Options, mut stdout: W, mut stderr: E) -> u8 {
    let text = match emit::source(options) {
        Ok(t) => t,
        Err(e) => {
            let _ = writeln!(stderr, "s2l2: {e}");
            return EXIT_USAGE;
        }
    };
    match &options.out {
        Some(path) => match atomic::write_atomic(path, text.as_bytes()) {
            Ok(()) => EXIT_OK,
            Err(e) => {
                let _ = writeln!(stderr, "s2l2: {}: {e}", path.display());
                EXIT_IO
            }
        },
        None => match stdout
            .write_all(text.as_bytes())
            .and_then(|()| stdout.flush())
        {
            Ok(()) => EXIT_OK,
            Err(e) => write_failed(&e, stderr),
        },
    }
}

/// `s2l2 validate`: runs the experiments, writes the plots, then the table or
/// the JSON object.
fn run_validate<W: Write, E: Write>(
    options: &validate::Options,
    mut stdout: W,
    mut stderr: E,
) -> u8 {
    if let Some(target) = &options.docs {
        let c = &options.config;
        let generate = || validate::docs::generate(c.threads, c.progress);
        return match validate::docs::write_or_check(target, generate) {
            Ok(message) => write_text(message.as_bytes(), stdout, stderr),
            Err(e) => {
                let _ = writeln!(stderr, "s2l2: {e}");
                EXIT_IO
            }
        };
    }
    let report = validate::run(&options.config);
    let mut status = EXIT_OK;
    let mut written = Vec::new();
    if let Some(dir) = &options.out {
        match validate::plot::write_all(&report, dir) {
            Ok(paths) => written = paths,
            Err(e) => {
                let _ = writeln!(stderr, "s2l2: {e}");
                status = EXIT_IO;
            }
        }
    }
    let mut text = if options.json {
        validate::output::json(&report)
    } else {
        validate::output::table(&report)
    };
    if !options.json && !written.is_empty() {
        let paths: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
        text.push_str(&format!("\nplots: {}\n", paths.join(", ")));
    }
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Ok(()) => status,
        Err(e) => write_failed(&e, stderr),
    }
}

/// `s2l2 bench`: the table or the JSON object.
fn run_bench<W: Write, E: Write>(options: &bench::Options, mut stdout: W, mut stderr: E) -> u8 {
    if options.count {
        return match bench::count(options, &mut stdout) {
            Ok(()) => EXIT_OK,
            Err(e) => {
                let _ = writeln!(stderr, "s2l2: {e}");
                EXIT_IO
            }
        };
    }
    let report = match bench::run(options) {
        Ok(r) => r,
        Err(e) => {
            let _ = writeln!(stderr, "s2l2: {e}");
            return EXIT_IO;
        }
    };
    let text = if options.json {
        bench::json(&report)
    } else {
        bench::table(&report)
    };
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Ok(()) => EXIT_OK,
        Err(e) => write_failed(&e, stderr),
    }
}

/// Writes `text` to stdout.
fn write_text<W: Write, E: Write>(text: &[u8], mut stdout: W, stderr: E) -> u8 {
    match stdout.write_all(text).and_then(|()| stdout.flush()) {
        Ok(()) => EXIT_OK,
        Err(e) => write_failed(&e, stderr),
    }
}

/// A failed write to stdout: quiet on a broken pipe (the reader is gone).
fn write_failed<E: Write>(e: &io::Error, mut stderr: E) -> u8 {
    if e.kind() != io::ErrorKind::BrokenPipe {
        let _ = writeln!(stderr, "s2l2: error writing stdout: {e}");
    }
    EXIT_IO
}
