//! `s2l2 validate`: the qualitative results of Appendix D on reduced data sets,
//! through the library function and through the binary.

mod common;

use std::path::PathBuf;

use s2l2_cli::precision::Precision;
use s2l2_cli::validate::{self, Config, Method, Report};

/// N = 100 directions, 3000 of the 79 800 pairs, K = 4 (3 angles).
fn small(precision: Precision, method: Method) -> Config {
    Config {
        directions: 100,
        pairs: 3000,
        angles: 4,
        seed: 7,
        precision,
        method,
        ..Config::default()
    }
}

const THETA_PHI: usize = 0;
const DUFF: usize = 1;
const S2L2: usize = 2;

fn expected() -> f64 {
    2.0 * validate::PERTURBATION_ANGLE.sin()
}

/// The S2L2 figures hold, and the frame-dependent ones fail, as in the paper.
fn check(report: &Report, spread_bound: f64, invariance_bound: f64, median_tol: f64) {
    let c = report
        .continuity
        .as_ref()
        .expect("continuity ran")
        .summaries();
    assert_eq!(report.continuity.as_ref().unwrap().maxima[S2L2].len(), 400);
    let s = c[S2L2];
    assert!(
        s.max - s.min < spread_bound,
        "S2L2 spread {:e}",
        s.max - s.min
    );
    assert!((s.median - expected()).abs() < median_tol, "{s:?}");
    assert_eq!(s.count_ge_1_9, 0);
    // Rotating a vector about its own direction moves it by exactly 2 sin(0.1),
    // in every representation: no distance has a smaller maximum.
    for d in [THETA_PHI, DUFF] {
        assert!(c[d].min > expected() - 1e-3, "{:?}", c[d]);
        assert!(c[d].median > s.median, "{:?}", c[d]);
    }
    // Duff's field flips vectors at the equator even at N = 100.
    assert!(c[DUFF].count_ge_1_9 > 0, "{:?}", c[DUFF]);
    assert!(c[DUFF].max >= 1.9);

    let inv = report.invariance.as_ref().expect("invariance ran");
    assert_eq!(inv.pairs.len(), 3000);
    assert_eq!(inv.rotations, 300);
    assert!(!inv.exhaustive);
    let i = inv.summaries();
    assert!(
        i[S2L2].max < invariance_bound,
        "S2L2 invariance {:e}",
        i[S2L2].max
    );
    for d in [THETA_PHI, DUFF] {
        assert!(i[d].max > 0.5, "{:?}", i[d]);
        assert!(i[d].median > 0.5, "{:?}", i[d]);
    }
}

#[test]
fn f64_s2l2_is_continuous_and_invariant() {
    let report = validate::run(&small(Precision::F64, Method::Quaternion));
    check(&report, 1e-14, 1e-14, 1e-12);
}

#[test]
fn every_method_agrees() {
    for method in [Method::Matrix, Method::Wigner] {
        let report = validate::run(&small(Precision::F64, method));
        check(&report, 1e-14, 1e-14, 1e-12);
    }
}

#[test]
fn f32_s2l2_is_continuous_and_invariant_to_f32_rounding() {
    let report = validate::run(&small(Precision::F32, Method::Quaternion));
    check(&report, 1e-5, 1e-5, 1e-5);
}

/// At N = 100 the directions nearest to the poles are arccos(0.99) ≈ 0.14 rad
/// away, and a 0.1 rad rotation keeps them 0.04 rad from the θφ field's
/// singularity: no vector flips. At N = 200 (0.100 rad) some pass close enough.
#[test]
fn theta_phi_flips_near_the_poles() {
    let at = |directions| {
        let config = Config {
            directions,
            invariance: false,
            ..Config::default()
        };
        let report = validate::run(&config);
        assert!(report.invariance.is_none());
        report.continuity.unwrap().summaries()[THETA_PHI]
    };
    assert_eq!(at(100).count_ge_1_9, 0);
    let s = at(200);
    assert!(s.count_ge_1_9 > 0, "{s:?}");
    assert!(s.max >= 1.9, "{s:?}");
}

#[test]
fn threads_do_not_change_the_result() {
    let one = validate::run(&Config {
        threads: 1,
        ..small(Precision::F64, Method::Quaternion)
    });
    let three = validate::run(&Config {
        threads: 3,
        ..small(Precision::F64, Method::Quaternion)
    });
    assert_eq!(one.continuity, three.continuity);
    assert_eq!(one.invariance, three.invariance);
}

#[test]
fn every_pair_when_pairs_exceed_them() {
    let report = validate::run(&Config {
        directions: 5,
        pairs: 1000,
        angles: 2,
        continuity: false,
        ..Config::default()
    });
    let inv = report.invariance.unwrap();
    assert!(inv.exhaustive);
    assert_eq!(inv.pairs.len(), 20 * 19 / 2);
    assert_eq!(inv.rotations, 5);
}

// ---- through the binary ----

use common::run as s2l2;

/// A JSON value (enough of JSON for the report: no escapes in strings).
#[derive(Debug, PartialEq)]
enum Json {
    Null,
    Number(f64),
    Str(String),
    Object(Vec<(String, Json)>),
}

impl Json {
    fn get(&self, key: &str) -> &Json {
        match self {
            Json::Object(members) => {
                &members
                    .iter()
                    .find(|(k, _)| k == key)
                    .unwrap_or_else(|| panic!("no key {key:?}"))
                    .1
            }
            other => panic!("{other:?} is not an object"),
        }
    }

    fn keys(&self) -> Vec<&str> {
        match self {
            Json::Object(members) => members.iter().map(|(k, _)| k.as_str()).collect(),
            other => panic!("{other:?} is not an object"),
        }
    }

    fn number(&self) -> f64 {
        match self {
            Json::Number(x) => *x,
            other => panic!("{other:?} is not a number"),
        }
    }
}

/// Parses exactly one JSON value filling `text` (white space around it allowed).
fn parse_json(text: &str) -> Json {
    fn ws(s: &mut &str) {
        *s = s.trim_start();
    }
    fn eat(s: &mut &str, token: &str) {
        ws(s);
        assert!(s.starts_with(token), "expected {token:?} at {s:?}");
        *s = &s[token.len()..];
    }
    fn string(s: &mut &str) -> String {
        eat(s, "\"");
        let end = s.find('"').expect("closing quote");
        let out = s[..end].to_owned();
        assert!(!out.contains('\\'));
        *s = &s[end + 1..];
        out
    }
    fn value(s: &mut &str) -> Json {
        ws(s);
        if s.starts_with('{') {
            eat(s, "{");
            let mut members = Vec::new();
            ws(s);
            if s.starts_with('}') {
                eat(s, "}");
                return Json::Object(members);
            }
            loop {
                let key = string(s);
                eat(s, ":");
                members.push((key, value(s)));
                ws(s);
                if s.starts_with(',') {
                    eat(s, ",");
                } else {
                    eat(s, "}");
                    return Json::Object(members);
                }
            }
        } else if s.starts_with('"') {
            Json::Str(string(s))
        } else if let Some(rest) = s.strip_prefix("null") {
            *s = rest;
            Json::Null
        } else {
            let end = s
                .find(|c: char| !(c.is_ascii_digit() || "+-.eE".contains(c)))
                .unwrap_or(s.len());
            let (number, rest) = s.split_at(end);
            // JSON numbers: no leading '+', no bare '.', no "inf"/"NaN".
            assert!(
                !number.is_empty() && !number.starts_with('+') && !number.starts_with('.'),
                "{number:?}"
            );
            *s = rest;
            Json::Number(number.parse().expect("a number"))
        }
    }
    let mut s = text;
    let v = value(&mut s);
    assert!(s.trim().is_empty(), "trailing text {s:?}");
    v
}

#[test]
fn json_is_one_object_with_the_keys_in_order() {
    let run = s2l2(&[
        "validate",
        "--directions",
        "12",
        "--pairs",
        "50",
        "--angles=3",
        "--json",
        "--no-plots",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    // stderr is not a terminal: no progress bar, nothing else.
    assert_eq!(run.stderr, "");
    assert_eq!(run.stdout.lines().count(), 1);
    let v = parse_json(&run.stdout);
    assert_eq!(
        v.keys(),
        [
            "directions",
            "vectors",
            "perturbation_angle",
            "continuity",
            "rotation_invariance",
            "precision",
            "seconds"
        ]
    );
    assert_eq!(v.get("directions").number(), 12.0);
    assert_eq!(v.get("vectors").number(), 48.0);
    assert_eq!(v.get("perturbation_angle").number(), 0.1);
    assert_eq!(v.get("precision"), &Json::Str("f64".into()));
    assert!(v.get("seconds").number() >= 0.0);
    let c = v.get("continuity");
    assert_eq!(c.keys(), ["theta_phi", "duff", "s2l2"]);
    for d in ["theta_phi", "duff", "s2l2"] {
        assert_eq!(c.get(d).keys(), ["min", "median", "max", "count_ge_1_9"]);
    }
    let s = c.get("s2l2");
    assert!((s.get("median").number() - expected()).abs() < 1e-12);
    let i = v.get("rotation_invariance");
    assert_eq!(
        i.keys(),
        ["pairs", "rotations", "theta_phi", "duff", "s2l2"]
    );
    assert_eq!(i.get("pairs").number(), 50.0);
    assert_eq!(i.get("rotations").number(), 24.0);
    for d in ["theta_phi", "duff", "s2l2"] {
        assert_eq!(i.get(d).keys(), ["max", "median"]);
    }
    assert!(i.get("s2l2").get("max").number() < 1e-14);
}

#[test]
fn json_of_one_experiment_has_null_for_the_other() {
    let run = s2l2(&[
        "validate",
        "--directions=8",
        "--experiments",
        "invariance",
        "--pairs=10",
        "--precision=f32",
        "--json",
        "--no-plots",
        "--quiet",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let v = parse_json(&run.stdout);
    assert_eq!(v.get("continuity"), &Json::Null);
    assert_eq!(v.get("precision"), &Json::Str("f32".into()));
    assert_eq!(v.get("rotation_invariance").get("pairs").number(), 10.0);
}

#[test]
fn plots_are_written_as_png() {
    let dir = std::env::temp_dir().join(format!("s2l2-validate-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.join("nested");
    let run = s2l2(&[
        "validate",
        "--directions=10",
        "--pairs=20",
        "--angles=2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(run.stdout.contains("D.1 continuity"), "{}", run.stdout);
    assert!(run.stdout.contains("D.2 rotation invariance"));
    let mut names: Vec<PathBuf> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [out.join("continuity.png"), out.join("invariance.png")]
    );
    for name in &names {
        let bytes = std::fs::read(name).unwrap();
        assert!(
            bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
            "{}",
            name.display()
        );
        assert!(run.stdout.contains(&name.display().to_string()));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_table_by_default() {
    let run = s2l2(&["validate", "--directions=10", "--pairs=20", "--no-plots"]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    for text in [
        "S2L2 (ours)",
        "θφ frame field",
        "Duff",
        "spread",
        "7.69e-14",
    ] {
        assert!(run.stdout.contains(text), "{text:?} in {}", run.stdout);
    }
    assert!(!run.stdout.contains("plots:"));
}

#[test]
fn help_documents_every_flag() {
    let main = s2l2(&["--help"]);
    assert_eq!(main.status, 0);
    assert!(main.stdout.contains("validate"));
    let help = s2l2(&["validate", "--help"]);
    assert_eq!(help.status, 0);
    for flag in [
        "--directions",
        "--pairs",
        "--angles",
        "--seed",
        "--experiments",
        "--precision",
        "--method",
        "--threads",
        "--json",
        "--out",
        "--no-plots",
        "--quiet",
        "--help",
    ] {
        assert!(help.stdout.contains(flag), "{flag} in validate --help");
    }
}

#[test]
fn usage_errors() {
    for (args, message) in [
        (
            &["validate", "--directions", "0"][..],
            "--directions needs a whole number of at least 1",
        ),
        (
            &["validate", "--angles=1"],
            "--angles needs a whole number of at least 2",
        ),
        (
            &["validate", "--pairs", "-3"],
            "--pairs needs a whole number",
        ),
        (
            &["validate", "--experiments", "speed"],
            "unknown experiment \"speed\"",
        ),
        (
            &["validate", "--precision", "f16"],
            "unknown precision \"f16\"",
        ),
        (
            &["validate", "--method", "euler"],
            "unknown method \"euler\"",
        ),
        (&["validate", "--json=yes"], "--json takes no value"),
        (&["validate", "--seed"], "--seed needs a value"),
        (&["validate", "--seed=1", "--seed=2"], "--seed given twice"),
        (&["validate", "--fast"], "unknown option \"--fast\""),
        (&["validate", "extra"], "unexpected argument \"extra\""),
        (
            &[
                "validate",
                "--docs",
                "docs/validation.md",
                "--directions",
                "5",
            ],
            "--docs runs the configurations of the file: it takes only",
        ),
        (
            &["validate", "--docs", "x.md", "--json"],
            "--docs runs the configurations of the file",
        ),
        (&["validate", "--check"], "--docs"),
        (&["validate", "--docs="], "--docs needs a file"),
    ] {
        let run = s2l2(args);
        assert_eq!(run.status, 2, "{args:?}");
        assert!(run.stderr.contains(message), "{args:?}: {}", run.stderr);
        assert!(run.stderr.contains("s2l2 validate --help"));
        assert_eq!(run.stdout, "");
    }
}

/// `--docs` checks the file's markers before running anything: a missing file or
/// one without the generated blocks is an error at once (exit status 1).
#[test]
fn docs_refuses_a_file_without_its_blocks() {
    let dir = std::env::temp_dir().join(format!("s2l2-validate-docs-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("missing.md");
    let run = s2l2(&["validate", "--docs", missing.to_str().unwrap(), "--check"]);
    assert_eq!(run.status, 1, "{}", run.stderr);
    assert!(run.stderr.contains("missing.md"), "{}", run.stderr);
    let plain = dir.join("plain.md");
    let text = format!("# x\n\n{}\n\nno end\n", validate::docs::begin("results"));
    std::fs::write(&plain, &text).unwrap();
    for check in [true, false] {
        let mut args = vec!["validate", "--docs", plain.to_str().unwrap()];
        if check {
            args.push("--check");
        }
        let run = s2l2(&args);
        assert_eq!(run.status, 1, "{}", run.stderr);
        assert!(
            run.stderr.contains("block results: no end marker"),
            "{}",
            run.stderr
        );
        // Nothing was written.
        assert_eq!(std::fs::read_to_string(&plain).unwrap(), text);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
