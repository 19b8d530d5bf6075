//! The command line.

use std::ffi::OsString;
use std::fmt;
use std::path::PathBuf;

use crate::emit;
use crate::eval;
use crate::kernel::Kernel;
use crate::real::Precision;
use crate::usage;
use crate::validate;

/// What to do.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Print this help text to stdout.
    Help(&'static str),
    /// `s2l2 eval`.
    Eval(eval::Options),
    /// `s2l2 validate`.
    Validate(validate::Options),
    /// `s2l2 emit`.
    Emit(emit::Options),
    /// `s2l2 bench`.
    Bench(crate::bench::Options),
    /// `s2l2 envmap`.
    Envmap(crate::envmap::Options),
}

/// A bad command line: the problem and the synopsis of the command.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UsageError {
    /// The problem.
    pub message: String,
    /// The command's one-line synopsis.
    pub synopsis: &'static str,
    /// How to get the full help.
    pub help: &'static str,
}

impl fmt::Display for UsageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}\n{}\nRun '{}' for details.",
            self.message, self.synopsis, self.help
        )
    }
}

/// Parses the arguments after the program name.
pub fn parse<I: IntoIterator<Item = S>, S: Into<OsString>>(args: I) -> Result<Command, UsageError> {
    let main = |message: String| UsageError {
        message,
        synopsis: usage::MAIN_SYNOPSIS,
        help: "s2l2 --help",
    };
    let args = args
        .into_iter()
        .map(|a| {
            a.into()
                .into_string()
                .map_err(|a| main(format!("argument {a:?} is not valid UTF-8")))
        })
        .collect::<Result<Vec<String>, _>>()?;
    let Some((command, rest)) = args.split_first() else {
        return Err(main("missing COMMAND".into()));
    };
    match command.as_str() {
        "-h" | "--help" => Ok(Command::Help(usage::MAIN)),
        "eval" => parse_eval(rest),
        "validate" => parse_validate(rest),
        "emit" => parse_emit(rest),
        "envmap" => crate::envmap::parse(rest),
        "bench" => match crate::bench::parse(rest) {
            Ok(Some(o)) => Ok(Command::Bench(o)),
            Ok(None) => Ok(Command::Help(crate::bench::USAGE)),
            Err(message) => Err(UsageError {
                message,
                synopsis: crate::bench::SYNOPSIS,
                help: "s2l2 bench --help",
            }),
        },
        flag if flag.starts_with('-') => Err(main(format!("unknown option {flag:?}"))),
        other => Err(main(format!(
            "unknown command {other:?} (expected eval, validate or emit)"
        ))),
    }
}

/// Parses the arguments of `s2l2 emit`.
fn parse_emit(args: &[String]) -> Result<Command, UsageError> {
    use s2l2_codegen::emit::Lang;
    use s2l2_codegen::Precision as P;
    let error = |message: String| UsageError {
        message,
        synopsis: usage::EMIT_SYNOPSIS,
        help: "s2l2 emit --help",
    };
    if args.iter().any(|a| a == "-h" || a == "--help") {
        return Ok(Command::Help(usage::EMIT));
    }
    let (mut lang, mut kernels, mut precision, mut out) = (None, None, None, None);
    let mut seen: Vec<&str> = Vec::new();
    let mut args = args.iter();
    while let Some(arg) = args.next() {
        let (flag, inline) = match arg.split_once('=') {
            Some((flag, value)) if flag.starts_with("--") => (flag, Some(value.to_string())),
            _ => (arg.as_str(), None),
        };
        if !matches!(flag, "--lang" | "--kernels" | "--precision" | "--out") {
            return Err(error(if flag.starts_with('-') {
                format!("unknown option {flag:?}")
            } else {
                format!("unexpected argument {flag:?}")
            }));
        }
        let value = match inline.or_else(|| args.next().cloned()) {
            Some(v) => v,
            None => return Err(error(format!("{flag} needs a value"))),
        };
        if seen.contains(&flag) {
            return Err(error(format!("{flag} given twice")));
        }
        seen.push(flag);
        match flag {
            "--lang" => {
                lang = Some(Lang::parse(&value).ok_or_else(|| {
                    error(format!(
                        "unknown language {value:?} (expected rust, c, cuda, glsl, wgsl or numpy)"
                    ))
                })?)
            }
            "--kernels" => kernels = Some(emit::parse_kernels(&value).map_err(error)?),
            "--precision" => {
                precision = Some(match value.as_str() {
                    "f32" => P::F32,
                    "f64" => P::F64,
                    _ => {
                        return Err(error(format!(
                            "unknown precision {value:?} (expected f32 or f64)"
                        )))
                    }
                })
            }
            _ => out = Some(PathBuf::from(value)),
        }
    }
    let lang = lang.ok_or_else(|| error("missing --lang".into()))?;
    let kernels = kernels.ok_or_else(|| error("missing --kernels".into()))?;
    let precision = precision.unwrap_or(if lang.has_f64() { P::F64 } else { P::F32 });
    if precision == P::F64 && !lang.has_f64() {
        return Err(error(format!(
            "{} kernels are f32 only: use --precision f32",
            lang.name()
        )));
    }
    Ok(Command::Emit(emit::Options {
        lang,
        kernels,
        precision,
        out,
    }))
}

/// Parses the arguments of `s2l2 eval`.
fn parse_eval(args: &[String]) -> Result<Command, UsageError> {
    let error = |message: String| UsageError {
        message,
        synopsis: usage::EVAL_SYNOPSIS,
        help: "s2l2 eval --help",
    };
    if args.iter().any(|a| a == "-h" || a == "--help") {
        return Ok(Command::Help(usage::EVAL));
    }
    let (mut kernel, mut form, mut precision) = (None, None, None);
    let (mut field, mut up) = (None, None);
    let mut args = args.iter();
    while let Some(arg) = args.next() {
        let (flag, inline) = match arg.split_once('=') {
            Some((flag, value)) if flag.starts_with("--") => (flag, Some(value)),
            _ => (arg.as_str(), None),
        };
        let slot = match flag {
            "--form" => &mut form,
            "--precision" => &mut precision,
            "--field" => &mut field,
            "--up" => &mut up,
            _ if flag.starts_with('-') => return Err(error(format!("unknown option {arg:?}"))),
            _ if kernel.is_some() => return Err(error(format!("unexpected argument {arg:?}"))),
            _ => {
                kernel = Some(arg.as_str());
                continue;
            }
        };
        if slot.is_some() {
            return Err(error(format!("{flag} given twice")));
        }
        let value = inline.or_else(|| args.next().map(String::as_str));
        *slot = Some(value.ok_or_else(|| error(format!("{flag} needs a value")))?);
    }
    let kernel = kernel
        .ok_or_else(|| error("missing KERNEL (sh2, wigner-d2, frame, encode or decode)".into()))?;
    let kernel = Kernel::parse(kernel, form, field, up).map_err(error)?;
    let precision = precision
        .map_or(Ok(Precision::F64), Precision::parse)
        .map_err(error)?;
    Ok(Command::Eval(eval::Options { kernel, precision }))
}

/// Parses the arguments of `s2l2 validate`.
fn parse_validate(args: &[String]) -> Result<Command, UsageError> {
    let error = |message: String| UsageError {
        message,
        synopsis: usage::VALIDATE_SYNOPSIS,
        help: "s2l2 validate --help",
    };
    if args.iter().any(|a| a == "-h" || a == "--help") {
        return Ok(Command::Help(usage::VALIDATE));
    }
    let mut config = validate::Config {
        progress: true,
        ..validate::Config::default()
    };
    let (mut json, mut plots, mut quiet) = (false, true, false);
    let mut out = PathBuf::from("validation");
    let mut seen: Vec<&str> = Vec::new();
    let mut args = args.iter();
    while let Some(arg) = args.next() {
        let (flag, inline) = match arg.split_once('=') {
            Some((flag, value)) if flag.starts_with("--") => (flag, Some(value)),
            _ => (arg.as_str(), None),
        };
        if matches!(flag, "--json" | "--quiet" | "-q" | "--no-plots") {
            if inline.is_some() {
                return Err(error(format!("{flag} takes no value")));
            }
            match flag {
                "--json" => json = true,
                "--no-plots" => plots = false,
                _ => quiet = true,
            }
            continue;
        }
        let takes_value = [
            "--directions",
            "--pairs",
            "--angles",
            "--seed",
            "--experiments",
            "--precision",
            "--method",
            "--out",
            "--threads",
        ];
        let Some(&flag) = takes_value.iter().find(|&&f| f == flag) else {
            return Err(error(if flag.starts_with('-') {
                format!("unknown option {arg:?}")
            } else {
                format!("unexpected argument {arg:?}")
            }));
        };
        if seen.contains(&flag) {
            return Err(error(format!("{flag} given twice")));
        }
        seen.push(flag);
        let value = inline
            .or_else(|| args.next().map(String::as_str))
            .ok_or_else(|| error(format!("{flag} needs a value")))?;
        let count = |min: u64| -> Result<u64, UsageError> {
            match value.parse::<u64>() {
                Ok(n) if n >= min => Ok(n),
                _ => Err(error(format!(
                    "{flag} needs a whole number of at least {min}, not {value:?}"
                ))),
            }
        };
        let size = |min: u64, max: u64| -> Result<usize, UsageError> {
            let n = count(min)?;
            if n > max {
                return Err(error(format!("{flag} is at most {max}, not {value:?}")));
            }
            usize::try_from(n).map_err(|_| error(format!("{flag} {value:?} is too large")))
        };
        match flag {
            "--directions" => config.directions = size(1, 100_000_000)?,
            "--pairs" => config.pairs = size(1, 1_000_000_000)?,
            "--angles" => config.angles = size(2, 1_000_000)?,
            "--threads" => config.threads = size(1, 4096)?,
            "--seed" => config.seed = count(0)?,
            "--precision" => config.precision = Precision::parse(value).map_err(error)?,
            "--method" => config.method = validate::Method::parse(value).map_err(error)?,
            "--out" => {
                if value.is_empty() {
                    return Err(error("--out needs a folder".into()));
                }
                out = PathBuf::from(value);
            }
            _ => {
                let (mut continuity, mut invariance) = (false, false);
                for name in value.split(',') {
                    match name.trim() {
                        "continuity" => continuity = true,
                        "invariance" => invariance = true,
                        "all" => (continuity, invariance) = (true, true),
                        other => {
                            return Err(error(format!(
                            "unknown experiment {other:?} (expected continuity, invariance or all)"
                        )))
                        }
                    }
                }
                (config.continuity, config.invariance) = (continuity, invariance);
            }
        }
    }
    config.progress = !quiet;
    Ok(Command::Validate(validate::Options {
        config,
        json,
        out: plots.then_some(out),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::{Form, Rotation};

    fn eval(kernel: Kernel, precision: Precision) -> Result<Command, UsageError> {
        Ok(Command::Eval(eval::Options { kernel, precision }))
    }

    fn message(args: &[&str]) -> String {
        parse(args).unwrap_err().message
    }

    #[test]
    fn eval_options() {
        let q = Kernel::Sh2(Form::Rotation(Rotation::Quaternion));
        assert_eq!(
            parse(["eval", "sh2", "--form", "quaternion"]),
            eval(q, Precision::F64)
        );
        assert_eq!(
            parse(["eval", "--form=quaternion", "sh2"]),
            eval(q, Precision::F64)
        );
        assert_eq!(
            parse(["eval", "sh2", "--precision", "f32", "--form", "quaternion"]),
            eval(q, Precision::F32)
        );
        let d = Kernel::WignerD2(Rotation::Matrix);
        assert_eq!(
            parse(["eval", "wigner-d2", "--form", "matrix", "--precision=f64"]),
            eval(d, Precision::F64)
        );
    }

    #[test]
    fn frame_encode_decode_options() {
        use s2l2::FrameField;
        assert_eq!(
            parse(["eval", "frame", "--field", "cubemap"]),
            eval(Kernel::Frame(FrameField::CubeMap), Precision::F64)
        );
        assert_eq!(
            parse([
                "eval",
                "frame",
                "--field=perspective",
                "--up",
                "-1,0,0",
                "--precision",
                "f32"
            ]),
            eval(
                Kernel::Frame(FrameField::Perspective {
                    up: [-1.0, 0.0, 0.0]
                }),
                Precision::F32
            )
        );
        assert_eq!(
            parse([
                "eval",
                "decode",
                "--up=0,1,0",
                "--form",
                "direction",
                "--field",
                "perspective"
            ]),
            eval(
                Kernel::Decode(Form::Direction(FrameField::Perspective {
                    up: [0.0, 1.0, 0.0]
                })),
                Precision::F64
            )
        );
        assert_eq!(
            parse(["eval", "encode", "--form", "matrix"]),
            eval(
                Kernel::Encode(Form::Rotation(Rotation::Matrix)),
                Precision::F64
            )
        );
        assert_eq!(
            message(&["eval", "frame", "--field", "duff", "--field", "duff"]),
            "--field given twice"
        );
        assert_eq!(
            message(&["eval", "frame", "--field", "perspective", "--up"]),
            "--up needs a value"
        );
        assert_eq!(
            message(&["eval", "frame", "--field", "duff", "--up", "0,0,1"]),
            "--up is only valid with --field perspective, not with --field duff"
        );
        assert!(message(&["eval", "encode", "--form", "direction"])
            .starts_with("--form direction needs --field"));
        assert!(message(&["eval", "wigner-d2", "--form", "direction"])
            .starts_with("form direction is not valid for wigner-d2"));
        assert!(
            message(&["eval", "sh2", "--form", "quaternion", "--field", "duff"]).starts_with(
                "--field is only valid with the frame kernel or with --form direction"
            )
        );
        assert_eq!(
            message(&["eval", "frame", "--field", "perspective", "--up", "0,0,0"]),
            "--up must not be the zero vector"
        );
    }

    #[test]
    fn validate_options() {
        let default = validate::Options {
            config: validate::Config {
                progress: true,
                ..validate::Config::default()
            },
            json: false,
            out: Some(PathBuf::from("validation")),
        };
        assert_eq!(parse(["validate"]), Ok(Command::Validate(default.clone())));
        let mut custom = default;
        custom.config = validate::Config {
            directions: 100,
            pairs: 7,
            angles: 3,
            seed: 9,
            continuity: false,
            invariance: true,
            precision: Precision::F32,
            method: validate::Method::Wigner,
            threads: 2,
            progress: false,
        };
        custom.json = true;
        custom.out = None;
        assert_eq!(
            parse([
                "validate",
                "--directions=100",
                "--pairs",
                "7",
                "--angles",
                "3",
                "--seed=9",
                "--experiments",
                "invariance",
                "--precision",
                "f32",
                "--method=wigner",
                "--threads",
                "2",
                "--json",
                "--no-plots",
                "-q",
            ]),
            Ok(Command::Validate(custom))
        );
        let Ok(Command::Validate(o)) = parse(["validate", "--out", "x/y", "--experiments=all"])
        else {
            panic!()
        };
        assert_eq!(o.out, Some(PathBuf::from("x/y")));
        assert!(o.config.continuity && o.config.invariance);
        assert_eq!(
            parse(["validate", "--bogus", "--help"]),
            Ok(Command::Help(usage::VALIDATE))
        );
    }

    #[test]
    fn help() {
        assert_eq!(parse(["--help"]), Ok(Command::Help(usage::MAIN)));
        assert_eq!(parse(["-h"]), Ok(Command::Help(usage::MAIN)));
        assert_eq!(parse(["eval", "--help"]), Ok(Command::Help(usage::EVAL)));
        assert_eq!(
            parse(["eval", "bogus", "--bogus", "-h"]),
            Ok(Command::Help(usage::EVAL))
        );
    }

    #[test]
    fn usage_errors() {
        assert_eq!(message(&[]), "missing COMMAND");
        assert_eq!(
            message(&["check"]),
            "unknown command \"check\" (expected eval, validate or emit)"
        );
        assert_eq!(message(&["--form"]), "unknown option \"--form\"");
        assert_eq!(
            message(&["eval"]),
            "missing KERNEL (sh2, wigner-d2, frame, encode or decode)"
        );
        assert_eq!(
            message(&["eval", "--form", "euler"]),
            "missing KERNEL (sh2, wigner-d2, frame, encode or decode)"
        );
        assert_eq!(message(&["eval", "sh2"]), "missing --form FORM");
        assert_eq!(message(&["eval", "sh2", "--form"]), "--form needs a value");
        assert_eq!(
            message(&["eval", "sh2", "--form", "euler", "--form", "euler"]),
            "--form given twice"
        );
        assert_eq!(
            message(&["eval", "sh2", "--form", "euler", "--fast"]),
            "unknown option \"--fast\""
        );
        assert_eq!(
            message(&["eval", "sh2", "--form", "euler", "-x"]),
            "unknown option \"-x\""
        );
        assert_eq!(
            message(&["eval", "sh2", "wigner-d2", "--form", "euler"]),
            "unexpected argument \"wigner-d2\""
        );
        assert!(message(&["eval", "sh3", "--form", "euler"]).starts_with("unknown kernel \"sh3\""));
        assert!(message(&["eval", "sh2", "--form", "polar"]).starts_with("unknown form \"polar\""));
        assert!(message(&["eval", "wigner-d2", "--form", "theta-phi"])
            .contains("theta-phi is not valid for wigner-d2"));
        assert!(
            message(&["eval", "sh2", "--form", "euler", "--precision", "f16"])
                .starts_with("unknown precision \"f16\"")
        );
    }

    #[test]
    fn error_text_names_the_problem_and_the_synopsis() {
        let e = parse(["eval", "sh2"]).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "missing --form FORM\n{}\nRun 's2l2 eval --help' for details.",
                usage::EVAL_SYNOPSIS
            )
        );
    }

    #[cfg(unix)]
    #[test]
    fn non_utf8_argument() {
        use std::os::unix::ffi::OsStringExt;
        let e = parse([OsString::from("eval"), OsString::from_vec(vec![0xff])]).unwrap_err();
        assert!(e.message.contains("not valid UTF-8"));
    }
}
