//! `s2l2`: see [`s2l2_cli`].

use std::io;
use std::process::ExitCode;

fn main() -> ExitCode {
    let status = s2l2_cli::run(
        std::env::args_os().skip(1),
        io::stdin().lock(),
        io::stdout().lock(),
        // Not locked: `validate`'s progress bar writes to stderr from worker threads.
        io::stderr(),
    );
    ExitCode::from(status)
}
