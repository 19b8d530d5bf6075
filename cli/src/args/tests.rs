//! The command line's unit tests: what each command line parses to, and its errors.

use std::ffi::OsString;
use std::path::PathBuf;

use super::*;
use crate::eval;
use crate::kernel::Kernel;
use crate::precision::Precision;
use crate::validate;
use s2l2::table::Entry;

fn eval(kernel: Kernel, precision: Precision) -> Result<Command, UsageError> {
    Ok(Command::Eval(eval::Options { kernel, precision }))
}

fn message(args: &[&str]) -> String {
    parse(args).unwrap_err().message
}

#[test]
fn eval_options() {
    let q = Kernel::Table(Entry::Sh2Quaternion);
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
    let d = Kernel::Table(Entry::WignerD2Matrix);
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
            Kernel::DecodeDirection(FrameField::Perspective {
                up: [0.0, 1.0, 0.0]
            }),
            Precision::F64
        )
    );
    assert_eq!(
        parse(["eval", "encode", "--form", "matrix"]),
        eval(Kernel::Table(Entry::EncodeMatrix), Precision::F64)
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
        .starts_with("form direction is not valid for wigner_d2"));
    assert!(
        message(&["eval", "sh2", "--form", "quaternion", "--field", "duff"])
            .starts_with("--field is only valid with the frame kernel (without --form) or with")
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
        docs: None,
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
    let Ok(Command::Validate(o)) = parse(["validate", "--out", "x/y", "--experiments=all"]) else {
        panic!()
    };
    assert_eq!(o.out, Some(PathBuf::from("x/y")));
    assert!(o.config.continuity && o.config.invariance);
    // Help as soon as clap reads it, before a later bad option.
    let Ok(Command::Help(text)) = parse(["validate", "--help", "--bogus"]) else {
        panic!("validate --help is help")
    };
    assert!(text.starts_with("Usage: s2l2 validate [OPTIONS]"), "{text}");
}

#[test]
fn help() {
    let help = |args: &[&str]| match parse(args) {
        Ok(Command::Help(text)) => text,
        other => panic!("{args:?}: {other:?}"),
    };
    for args in [&["--help"][..], &["-h"]] {
        let text = help(args);
        assert!(text.starts_with("Usage: s2l2 <COMMAND>"), "{text}");
        for command in [
            "eval",
            "validate",
            "emit",
            "bench",
            "envmap",
            "completions",
            "manpage",
        ] {
            assert!(text.contains(command), "{command}: {text}");
        }
    }
    let eval = help(&["eval", "--help"]);
    assert!(
        eval.starts_with("Usage: s2l2 eval [OPTIONS] [KERNEL]"),
        "{eval}"
    );
    assert_eq!(help(&["eval", "bogus", "-h"]), help(&["eval", "-h"]));
    assert_eq!(
        help(&["--version"]),
        format!("s2l2 {}\n", env!("CARGO_PKG_VERSION"))
    );
    assert_eq!(help(&["-V"]), help(&["--version"]));
}

#[test]
fn usage_errors() {
    assert!(message(&[]).starts_with("missing COMMAND (eval, validate"));
    assert_eq!(
        message(&["check"]),
        "unknown command \"check\" (expected eval, validate, emit, bench, envmap, \
         completions or manpage)"
    );
    assert_eq!(message(&["--form"]), "unknown option \"--form\"");
    assert_eq!(
        message(&["eval"]),
        "missing KERNEL (sh2, wigner_d2, encode, decode or frame)"
    );
    assert_eq!(
        message(&["eval", "--form", "euler"]),
        "missing KERNEL (sh2, wigner_d2, encode, decode or frame)"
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
        .contains("theta_phi is not valid for wigner_d2"));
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
        "missing --form FORM\nUsage: s2l2 eval [OPTIONS] [KERNEL]\nRun 's2l2 eval --help' for details."
    );
    // A clap error of a nested command names that command.
    let e = parse(["envmap", "convert", "--bogus"]).unwrap_err();
    assert_eq!(e.message, "unknown option \"--bogus\"");
    assert!(
        e.usage.starts_with("Usage: s2l2 envmap convert [OPTIONS]"),
        "{}",
        e.usage
    );
    assert_eq!(e.help, "s2l2 envmap convert --help");
    // The check after clap names the command too.
    let e = parse(["envmap", "report", "--runs", "0"]).unwrap_err();
    assert!(
        e.message.starts_with("envmap report: --runs \"0\""),
        "{}",
        e.message
    );
    assert_eq!(e.help, "s2l2 envmap report --help");
}

#[cfg(unix)]
#[test]
fn non_utf8_argument() {
    use std::os::unix::ffi::OsStringExt;
    let e = parse([OsString::from("eval"), OsString::from_vec(vec![0xff])]).unwrap_err();
    assert!(e.message.contains("not valid UTF-8"));
}

#[test]
fn flag_equals_value_everywhere() {
    let Ok(Command::Envmap(crate::envmap::Options::Convert(c))) = parse([
        "envmap",
        "convert",
        "in.exr",
        "--to=cube",
        "--size=24x4",
        "out.exr",
    ]) else {
        panic!("convert parses")
    };
    assert_eq!(c.to.to_string(), "cube:cubemap");
    assert_eq!(
        (c.input, c.out),
        (PathBuf::from("in.exr"), PathBuf::from("out.exr"))
    );
    let Ok(Command::Bench(b)) = parse(["bench", "--sizes=64,128", "--threads", "2"]) else {
        panic!("bench parses")
    };
    assert_eq!((b.sizes, b.threads), (vec![64, 128], 2));
    let Ok(Command::Emit(e)) = parse(["emit", "--lang=c", "--kernels=sh2:matrix"]) else {
        panic!("emit parses")
    };
    assert_eq!(e.kernels.len(), 1);
}

#[test]
fn completions_and_manpage() {
    assert_eq!(
        parse(["completions", "zsh"]),
        Ok(Command::Completions(clap_complete::Shell::Zsh))
    );
    assert_eq!(parse(["manpage"]), Ok(Command::Manpage));
    assert_eq!(parse(["man"]), Ok(Command::Manpage));
    assert!(message(&["completions", "tcsh"]).starts_with("unknown SHELL \"tcsh\""));
}

#[test]
fn field_spelling_of_the_library() {
    assert_eq!(
        parse(["eval", "frame", "--field=perspective=0,1,0"]),
        eval(
            Kernel::Frame(s2l2::FrameField::Perspective {
                up: [0.0, 1.0, 0.0]
            }),
            Precision::F64
        )
    );
}

#[test]
fn eval_help_names_every_kernel_and_form_of_the_table() {
    let mut cli = command();
    let help = cli
        .find_subcommand_mut("eval")
        .expect("eval")
        .render_long_help()
        .to_string();
    let word = |w: &str| {
        help.split(|c: char| !(c.is_alphanumeric() || c == '_'))
            .any(|x| x == w)
    };
    for e in Entry::ALL {
        assert!(
            word(e.kernel()),
            "eval --help lacks the kernel {}",
            e.kernel()
        );
        assert!(word(e.form()), "eval --help lacks the form {}", e.form());
    }
    for field in s2l2::FrameField::NAMES {
        assert!(word(field), "eval --help lacks the field {field}");
    }
}
