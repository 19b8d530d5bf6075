//! The command line, defined once with clap's derive: the grammar (`--flag value` and
//! `--flag=value`, each flag at most once), the help texts, `--version`, the shell
//! completions and the man page all come from these definitions. Values are checked after
//! clap has parsed them, by the `options` method of each command's arguments, so that a
//! bad value is named as before; every usage error has the style of [`UsageError`].
// The doc comments below are clap's help texts, whose usage syntax has brackets
// (`[:FIELD]`, `[s]_F`); rustdoc must not read them as links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod bench;
pub mod emit;
pub mod envmap;
mod error;
pub mod eval;
#[cfg(test)]
mod tests;
pub mod validate;

use std::ffi::OsString;

use clap::error::ErrorKind;
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

pub use error::{one_of, UsageError};

/// What to do.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Print this text (a help text or the version) to stdout.
    Help(String),
    /// `s2l2 eval`.
    Eval(crate::eval::Options),
    /// `s2l2 validate`.
    Validate(crate::validate::Options),
    /// `s2l2 emit`.
    Emit(crate::emit::Options),
    /// `s2l2 bench`.
    Bench(crate::bench::Options),
    /// `s2l2 envmap`.
    Envmap(crate::envmap::Options),
    /// `s2l2 completions SHELL`: the completion script.
    Completions(clap_complete::Shell),
    /// `s2l2 manpage`: the man page (roff).
    Manpage,
}

/// Help texts start with the usage line, then the description and the options.
const HELP_TEMPLATE: &str =
    "{usage-heading} {usage}\n\n{about-with-newline}\n{all-args}{after-help}";

/// Reference oracle for the spin-2 harmonics 2Y2m and the Wigner matrix D2, and the tools around it
#[derive(Parser, Clone, Debug, PartialEq, Eq)]
#[command(
    name = "s2l2",
    version,
    subcommand_required = true,
    disable_help_subcommand = true,
    after_help = "Run 's2l2 COMMAND --help' for the options of a command."
)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Sub,
}

/// The commands.
#[derive(Subcommand, Clone, Debug, PartialEq, Eq)]
pub enum Sub {
    /// Evaluate a kernel on rows of numbers read from stdin
    Eval(eval::EvalArgs),
    /// Reproduce the paper's numerical validation (supplement, Appendix D)
    Validate(validate::ValidateArgs),
    /// Write the proved kernels as C, CUDA, GLSL, WGSL, NumPy or Rust source
    Emit(emit::EmitArgs),
    /// Time the batch kernels against the memory and compute floors, with their errors against the oracle
    Bench(bench::BenchArgs),
    /// Polarized environment maps: synth, convert, show, report
    #[command(subcommand, subcommand_value_name = "SUBCOMMAND")]
    Envmap(envmap::EnvmapCommand),
    /// Write a shell completion script to stdout
    ///
    /// Write the completion script of SHELL to stdout, e.g.
    /// `s2l2 completions bash > ~/.local/share/bash-completion/completions/s2l2`.
    Completions {
        /// The shell
        #[arg(value_enum, value_name = "SHELL")]
        shell: clap_complete::Shell,
    },
    /// Write the man page (roff) to stdout
    ///
    /// Write the man page of s2l2 (roff) to stdout, e.g. `s2l2 manpage | man -l -`.
    #[command(visible_alias = "man")]
    Manpage,
}

/// `cmd` and its subcommands with [`HELP_TEMPLATE`], and a missing subcommand a usage
/// error (the derive would print the help instead).
fn with_template(cmd: clap::Command) -> clap::Command {
    cmd.help_template(HELP_TEMPLATE)
        .arg_required_else_help(false)
        .mut_subcommands(with_template)
}

/// The command definition, built (bin names, versions and templates set on every
/// subcommand): what `--help`, the completions and the man page are generated from.
pub fn command() -> clap::Command {
    let mut cmd = with_template(Cli::command());
    cmd.build();
    cmd
}

/// The subcommand the arguments name (`s2l2 envmap convert …` gives `envmap convert`):
/// the one a usage error is reported for.
fn subcommand<'a>(mut cmd: &'a mut clap::Command, args: &[OsString]) -> &'a mut clap::Command {
    for arg in args {
        let Some(name) = arg.to_str() else { break };
        if name.starts_with('-') {
            continue;
        }
        // Look first, then borrow: the borrow checker does not allow the `if let` form.
        if cmd.find_subcommand(name).is_none() {
            break;
        }
        cmd = cmd.find_subcommand_mut(name).expect("found above");
    }
    cmd
}

/// Parses the arguments after the program name.
pub fn parse<I: IntoIterator<Item = S>, S: Into<OsString>>(args: I) -> Result<Command, UsageError> {
    let args: Vec<OsString> = args.into_iter().map(Into::into).collect();
    let mut cmd = command();
    let argv = std::iter::once(OsString::from("s2l2")).chain(args.iter().cloned());
    let cli = match cmd
        .try_get_matches_from_mut(argv)
        .and_then(|m| Cli::from_arg_matches(&m))
    {
        Ok(cli) => cli,
        Err(e) if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) => {
            return Ok(Command::Help(e.render().to_string()));
        }
        Err(e) => return Err(UsageError::from_clap(subcommand(&mut cmd, &args), &e)),
    };
    let error = |cmd: &mut clap::Command, path: &[&str], message: String| {
        let mut sub = cmd;
        for name in path {
            sub = sub.find_subcommand_mut(name).expect("a defined subcommand");
        }
        UsageError::new(sub, message)
    };
    match cli.command {
        Sub::Eval(a) => a
            .options()
            .map(Command::Eval)
            .map_err(|m| error(&mut cmd, &["eval"], m)),
        Sub::Validate(a) => a
            .options()
            .map(Command::Validate)
            .map_err(|m| error(&mut cmd, &["validate"], m)),
        Sub::Emit(a) => a
            .options()
            .map(Command::Emit)
            .map_err(|m| error(&mut cmd, &["emit"], m)),
        Sub::Bench(a) => a
            .options()
            .map(Command::Bench)
            .map_err(|m| error(&mut cmd, &["bench"], m)),
        Sub::Envmap(sub) => sub.options().map(Command::Envmap).map_err(|m| {
            let name = sub.name();
            error(&mut cmd, &["envmap", name], format!("envmap {name}: {m}"))
        }),
        Sub::Completions { shell } => Ok(Command::Completions(shell)),
        Sub::Manpage => Ok(Command::Manpage),
    }
}
