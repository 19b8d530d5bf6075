//! `s2l2 eval` end to end on arbitrary input bytes, for every kernel and form:
//! never panics; either every row is evaluated or the run stops with an input
//! error naming a line, after writing the rows before it.
#![no_main]

use libfuzzer_sys::fuzz_target;
use s2l2_cli::args::{self, Command};

const COMMANDS: &[&[&str]] = &[
    &["eval", "sh2", "--form", "quaternion"],
    &["eval", "sh2", "--form", "theta_phi", "--precision", "f32"],
    &["eval", "sh2", "--form", "euler"],
    &["eval", "sh2", "--form", "matrix"],
    &[
        "eval",
        "wigner_d2",
        "--form",
        "quaternion",
        "--precision",
        "f32",
    ],
    &["eval", "wigner_d2", "--form", "matrix"],
    &[
        "eval",
        "encode",
        "--form",
        "direction",
        "--field",
        "geodesic",
    ],
    &[
        "eval",
        "decode",
        "--form",
        "direction",
        "--field",
        "duff",
        "--precision",
        "f32",
    ],
    &["eval", "encode", "--form", "matrix"],
    &["eval", "decode", "--form", "euler"],
    &["eval", "frame", "--field", "cubemap"],
    &[
        "eval",
        "frame",
        "--field",
        "perspective",
        "--up",
        "1e-300,0,1",
        "--precision",
        "f32",
    ],
];

fuzz_target!(|data: &[u8]| {
    let Some((&pick, input)) = data.split_first() else {
        return;
    };
    let argv = COMMANDS[pick as usize % COMMANDS.len()];
    let Ok(Command::Eval(options)) = args::parse(argv.iter().copied()) else {
        panic!("fuzz command {argv:?} does not parse");
    };
    let mut out = Vec::new();
    let result = s2l2_cli::eval::run(options, input, &mut out);
    let text = String::from_utf8(out).expect("the output is UTF-8");
    let rows = text.lines().count();
    if let Err(e) = result {
        let msg = e.to_string();
        assert!(msg.starts_with("line "), "{msg}");
        // The rows before the bad line were written.
        let bad: usize = msg[5..].split([',', ':']).next().unwrap().parse().unwrap();
        assert!(rows < bad, "{rows} rows written before bad line {bad}");
    }
});
