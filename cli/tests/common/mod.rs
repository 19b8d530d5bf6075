//! Running the built `s2l2` binary, shared by the CLI's integration tests.

// Each test crate uses its own part of this module.
#![allow(dead_code)]

use std::io::Write;
use std::process::{Command, Stdio};
use std::thread;

/// The outcome of one run.
pub struct Run {
    /// The exit status.
    pub status: i32,
    /// Standard output (UTF-8).
    pub stdout: String,
    /// Standard error (UTF-8).
    pub stderr: String,
}

/// Runs `s2l2 ARGS` with `stdin` as its standard input.
pub fn run_with_input(args: &[&str], stdin: &str) -> Run {
    let mut child = Command::new(env!("CARGO_BIN_EXE_s2l2"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("s2l2 starts");
    let mut input = child.stdin.take().unwrap();
    let stdin = stdin.to_owned();
    // The child may stop reading early (bad input): ignore write errors.
    let writer = thread::spawn(move || {
        let _ = input.write_all(stdin.as_bytes());
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    Run {
        status: out.status.code().expect("exits normally"),
        stdout: String::from_utf8(out.stdout).unwrap(),
        stderr: String::from_utf8(out.stderr).unwrap(),
    }
}

/// Runs `s2l2 ARGS` with an empty standard input.
pub fn run(args: &[&str]) -> Run {
    run_with_input(args, "")
}
