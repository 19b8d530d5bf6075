//! `s2l2 validate --docs FILE [--check]`: the generated parts of
//! `docs/validation.md`.
//!
//! The prose of the file is written by hand; every figure in it comes from the
//! blocks between `<!-- s2l2 validate --docs: begin NAME -->` and
//! `<!-- s2l2 validate --docs: end NAME -->`, filled from the runs of
//! [`generate`]: the default configuration in f64 and f32 with each [`Method`],
//! and D.1 alone at N = 100 and 200. The histograms of the default f64 run go to
//! the folder named like the file without `.md` (`docs/validation/`).
//!
//! `--check` compares the file's blocks and histograms with a fresh run and fails
//! on any difference, except in the blocks of [`UNCHECKED`]: wall times, which vary
//! from run to run. Every other figure is deterministic (it depends neither on the
//! machine's load nor on the number of threads).

use std::fmt::Write as _;
use std::path::PathBuf;

use super::output::{expected_s2l2, s2l2_spread};
use super::{plot, run, Config, Method, Report, FLIP_THRESHOLD};
use crate::precision::Precision;

/// The blocks that [`generate`] writes.
pub const BLOCKS: [&str; 4] = ["results", "poles", "methods", "timings"];

/// The blocks that `--check` does not compare: wall times.
pub const UNCHECKED: [&str; 1] = ["timings"];

/// Where `--docs` writes, and whether it only checks.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Target {
    /// The Markdown file (`docs/validation.md`).
    pub path: PathBuf,
    /// Compare instead of writing.
    pub check: bool,
}

impl Target {
    /// The folder of the histograms: the file's path without its extension.
    pub fn plots(&self) -> PathBuf {
        self.path.with_extension("")
    }
}

/// The begin marker of block `name`.
pub fn begin(name: &str) -> String {
    format!("<!-- s2l2 validate --docs: begin {name} -->")
}

/// The end marker of block `name`.
pub fn end(name: &str) -> String {
    format!("<!-- s2l2 validate --docs: end {name} -->")
}

/// The generated text: `(block name, Markdown)` for each of [`BLOCKS`], and the report of
/// the default f64 run (its histograms are the figures).
pub struct Generated {
    /// The blocks.
    pub blocks: Vec<(&'static str, String)>,
    /// The default f64 run.
    pub figures: Report,
}

/// The methods in table order, with how each computes S2L2(R s).
const METHODS: [(Method, &str); 3] = [
    (Method::Quaternion, "`encode_quaternion(q_R ⊗ q_F, s)`"),
    (
        Method::Matrix,
        "`encode_frame(R · F_θφ, s)` (product matrix)",
    ),
    (
        Method::Wigner,
        "`rotate(q_R, encode_quaternion(q_F, s))` = R_S2L2(R) S2L2(s) (Eq. 28)",
    ),
];

/// The small N of the θφ pole discussion.
const POLE_N: [usize; 2] = [100, 200];

/// Runs every configuration of the file (`threads`: 0 for all cores) and writes
/// its blocks.
pub fn generate(threads: usize, progress: bool) -> Generated {
    let base = Config {
        threads,
        progress,
        ..Config::default()
    };
    // (method, f64 report, f32 report)
    let runs: Vec<(Method, Report, Report)> = METHODS
        .iter()
        .map(|&(method, _)| {
            let at = |precision| {
                run(&Config {
                    method,
                    precision,
                    ..base.clone()
                })
            };
            (method, at(Precision::F64), at(Precision::F32))
        })
        .collect();
    let poles: Vec<Report> = POLE_N
        .iter()
        .map(|&directions| {
            run(&Config {
                directions,
                invariance: false,
                ..base.clone()
            })
        })
        .collect();
    let (_, r64, r32) = &runs[0];
    Generated {
        blocks: vec![
            ("results", results(r64, r32)),
            ("poles", pole_table(&poles)),
            ("methods", method_table(&runs)),
            ("timings", timings(&runs, &poles)),
        ],
        figures: r64.clone(),
    }
}

/// `x` in units of the precision's ε (2⁻⁵² or 2⁻²³).
fn eps(x: f64, p: Precision) -> String {
    let (e, name) = match p {
        Precision::F64 => (f64::EPSILON, "ε₆₄"),
        Precision::F32 => (f64::from(f32::EPSILON), "ε₃₂"),
    };
    format!("{:.1} {name}", x / e)
}

/// The table of the default runs, beside the paper's figures, and the summary.
fn results(r64: &Report, r32: &Report) -> String {
    let c64 = r64.continuity.as_ref().expect("D.1").summaries();
    let c32 = r32.continuity.as_ref().expect("D.1").summaries();
    let inv64 = r64.invariance.as_ref().expect("D.2");
    let i64 = inv64.summaries();
    let i32 = r32.invariance.as_ref().expect("D.2").summaries();
    let vectors = r64.vectors();
    let mut o = String::new();
    o.push_str("| figure | paper | ours, f64 | ours, f32 |\n|---|---|---|---|\n");
    let short = ["θφ", "Duff", "S2L2"];
    let paper = ["reaches 2", "reaches 2", "\"uniform … around 0.2\""];
    for d in 0..3 {
        let _ = writeln!(
            o,
            "| D.1 {}: min / median / max | {} | {:?} / {:?} / {:?} | {:?} / {:?} / {:?} |",
            short[d],
            paper[d],
            c64[d].min,
            c64[d].median,
            c64[d].max,
            c32[d].min,
            c32[d].median,
            c32[d].max
        );
        if d < 2 {
            let _ = writeln!(
                o,
                "| D.1 {}: vectors with max ≥ {FLIP_THRESHOLD} | \"several vectors at 2\" | {} of {vectors} | {} |",
                short[d], c64[d].count_ge_1_9, c32[d].count_ge_1_9
            );
        }
    }
    let (spread64, off64) = s2l2_spread(&c64[2]);
    let (spread32, off32) = s2l2_spread(&c32[2]);
    let _ = writeln!(
        o,
        "| D.1 S2L2: spread (max − min) | \"±10⁻¹⁴\" | **{spread64:.2e}** ({}) | {spread32:.2e} ({}) |",
        eps(spread64, Precision::F64),
        eps(spread32, Precision::F32)
    );
    let _ = writeln!(
        o,
        "| D.1 S2L2: max \\|value − 2 sin 0.1\\| | | {off64:.2e} | {off32:.2e} |"
    );
    let _ = writeln!(
        o,
        "| D.2 θφ: max / median of the per-pair max | \"significant variability\" | {:?} / {:?} | {:?} / {:?} |",
        i64[0].max, i64[0].median, i32[0].max, i32[0].median
    );
    let _ = writeln!(
        o,
        "| D.2 Duff: max / median | \"significant variability\" | {:?} / {:?} | {:?} / {:?} |",
        i64[1].max, i64[1].median, i32[1].max, i32[1].median
    );
    let _ = writeln!(
        o,
        "| D.2 S2L2: max / median | \"on the order of 7.69 × 10⁻¹⁴\" | **{:.2e}** ({}) / {:.2e} ({}) | {:.2e} ({}) / {:.2e} |",
        i64[2].max,
        eps(i64[2].max, Precision::F64),
        i64[2].median,
        eps(i64[2].median, Precision::F64),
        i32[2].max,
        eps(i32[2].max, Precision::F32),
        i32[2].median
    );
    let c = &r64.config;
    let total = vectors as u64 * (vectors as u64 - 1) / 2;
    let _ = write!(
        o,
        "\nε₆₄ = 2⁻⁵² ≈ {:.2e}, ε₃₂ = 2⁻²³ ≈ {:.2e}; 2 sin(0.1) = {:?}.\n\
         \nConfiguration (the defaults): N = {} directions ({vectors} vectors); D.2 with \
         {} of the {total} pairs (seed {}) and K = {}, {} rotations; method `{}`.\n\n",
        f64::EPSILON,
        f32::EPSILON,
        expected_s2l2(),
        c.directions,
        inv64.pairs.len(),
        c.seed,
        c.angles,
        inv64.rotations,
        c.method.name()
    );
    let frame_max32 = c32[0].max.max(c32[1].max);
    let _ = writeln!(
        o,
        "- S2L2: the perturbation distances are 2 sin(0.1) to {spread64:.1e} (the paper: \
         ±1e-14); the invariance error is at most {:.1e} (the paper: 7.69e-14).\n\
         - Frame fields: the largest perturbation distances are 2 to {:.0e} (θφ) and {:.0e} \
         (Duff); the median invariance errors are {:.3} (θφ) and {:.3} (Duff).\n\
         - f32: the largest frame-field perturbation distance is {frame_max32:?}.",
        i64[2].max,
        2.0 - c64[0].max,
        2.0 - c64[1].max,
        i64[0].median,
        i64[1].median
    );
    o
}

/// D.1's θφ maximum at the small N: where the directions nearest the poles are.
fn pole_table(reports: &[Report]) -> String {
    let mut o = String::from(
        "| N | θ of the directions nearest the poles, arccos(1 − 1/N) | θ − 0.1 | θφ: largest maximum | θφ: vectors with max ≥ 1.9 |\n|---|---|---|---|---|\n",
    );
    for r in reports {
        let n = r.config.directions;
        let theta = (1.0 - 1.0 / n as f64).acos();
        let s = r.continuity.as_ref().expect("D.1").summaries()[0];
        let _ = writeln!(
            o,
            "| {n} | {theta:.5} | {:.5} | {:.4} | {} of {} |",
            theta - 0.1,
            s.max,
            s.count_ge_1_9,
            r.vectors()
        );
    }
    o
}

/// The S2L2 figures of each method (the frame-field figures do not depend on it).
fn method_table(runs: &[(Method, Report, Report)]) -> String {
    let mut o = String::from(
        "| method | S2L2(R s) | f64 D.1 spread | f64 D.2 max / median | f32 D.1 spread | f32 D.2 max |\n|---|---|---|---|---|---|\n",
    );
    for ((method, r64, r32), (_, how)) in runs.iter().zip(METHODS) {
        let spread =
            |r: &Report| s2l2_spread(&r.continuity.as_ref().expect("D.1").summaries()[2]).0;
        let inv = |r: &Report| r.invariance.as_ref().expect("D.2").summaries()[2];
        let default = if *method == Method::Quaternion {
            " (default)"
        } else {
            ""
        };
        let _ = writeln!(
            o,
            "| `{}`{default} | {how} | {:.2e} | {:.2e} / {:.2e} | {:.2e} | {:.2e} |",
            method.name(),
            spread(r64),
            inv(r64).max,
            inv(r64).median,
            spread(r32),
            inv(r32).max
        );
    }
    o
}

/// The wall time of every run (not checked).
fn timings(runs: &[(Method, Report, Report)], poles: &[Report]) -> String {
    let threads = runs[0].1.threads;
    let mut o = format!(
        "Wall time of each run (`seconds`), {threads} threads, from the last \
         `s2l2 validate --docs` on its machine (not compared by `--check`):\n\n\
         | method | f64 seconds | f32 seconds |\n|---|---|---|\n"
    );
    for (method, r64, r32) in runs {
        let _ = writeln!(
            o,
            "| `{}` | {:.1} | {:.1} |",
            method.name(),
            r64.seconds,
            r32.seconds
        );
    }
    let total: f64 = runs
        .iter()
        .map(|(_, a, b)| a.seconds + b.seconds)
        .sum::<f64>()
        + poles.iter().map(|r| r.seconds).sum::<f64>();
    let _ = writeln!(o, "\nAll runs of `--docs`: {total:.1} s.");
    o
}

/// The blocks of `doc`: `(name, text between the markers)`, in file order.
pub fn blocks(doc: &str) -> Result<Vec<(String, String)>, String> {
    let prefix = "<!-- s2l2 validate --docs: begin ";
    let mut out = Vec::new();
    let mut rest = doc;
    while let Some(i) = rest.find(prefix) {
        let after = &rest[i + prefix.len()..];
        let name = after
            .split_once(" -->")
            .map(|(n, _)| n)
            .filter(|n| !n.is_empty() && !n.contains('\n'))
            .ok_or("a begin marker without its name")?;
        let body_start = i + begin(name).len();
        let end_marker = end(name);
        let len = rest[body_start..]
            .find(&end_marker)
            .ok_or_else(|| format!("block {name}: no end marker"))?;
        let body = &rest[body_start..body_start + len];
        if body.contains(prefix) {
            return Err(format!("block {name}: a begin marker inside it"));
        }
        if out.iter().any(|(n, _)| n == name) {
            return Err(format!("block {name} appears twice"));
        }
        out.push((name.to_string(), body.to_string()));
        rest = &rest[body_start + len + end_marker.len()..];
    }
    Ok(out)
}

/// The body of a block as written: a blank line, the text, a blank line.
fn body(text: &str) -> String {
    format!("\n\n{}\n\n", text.trim_end())
}

/// `doc` with the body of each of its blocks replaced by `generated`'s; the file
/// must have every generated block (in any order) and no other.
pub fn splice(doc: &str, generated: &[(&str, String)]) -> Result<String, String> {
    check_names(doc, generated.iter().map(|(n, _)| *n))?;
    let mut out = doc.to_string();
    for (name, text) in generated {
        let (b, e) = (begin(name), end(name));
        let start = out.find(&b).expect("checked") + b.len();
        let stop = start + out[start..].find(&e).expect("checked");
        out.replace_range(start..stop, &body(text));
    }
    Ok(out)
}

/// Whether `doc`'s blocks are exactly `names` (in any order).
fn check_names<'a>(doc: &str, names: impl Iterator<Item = &'a str>) -> Result<(), String> {
    let mut found: Vec<String> = blocks(doc)?.into_iter().map(|(n, _)| n).collect();
    let mut want: Vec<String> = names.map(String::from).collect();
    found.sort();
    want.sort();
    if found == want {
        Ok(())
    } else {
        Err(format!(
            "the file has the blocks {found:?}, the generator writes {want:?}"
        ))
    }
}

/// The checked blocks of `doc` that differ from `generated` (after splicing
/// `generated` in, so that a missing or extra block is an error).
pub fn stale(doc: &str, generated: &[(&str, String)]) -> Result<Vec<String>, String> {
    let fresh = blocks(&splice(doc, generated)?)?;
    Ok(blocks(doc)?
        .into_iter()
        .zip(fresh)
        .filter(|((name, old), (_, new))| !UNCHECKED.contains(&name.as_str()) && old != new)
        .map(|((name, _), _)| name)
        .collect())
}

/// Writes the blocks into the file and the histograms into [`Target::plots`]
/// (atomically), or with `check` compares them; returns a message for stdout, or
/// why the file is stale or could not be read or written.
pub fn write_or_check(
    target: &Target,
    generate: impl FnOnce() -> Generated,
) -> Result<String, String> {
    let path = &target.path;
    let doc = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    // The markers are checked before the runs (a minute or two).
    check_names(&doc, BLOCKS.into_iter()).map_err(|e| format!("{}: {e}", path.display()))?;
    let generated = generate();
    let titled: Vec<(&str, String)> = generated.blocks.clone();
    if target.check {
        let mut stale = stale(&doc, &titled).map_err(|e| format!("{}: {e}", path.display()))?;
        let tmp = std::env::temp_dir().join(format!("s2l2-validate-docs-{}", std::process::id()));
        let written = plot::write_all(&generated.figures, &tmp).map_err(|e| e.to_string());
        let figures = written.and_then(|paths| {
            let mut differ = Vec::new();
            for p in &paths {
                let name = p.file_name().expect("a file");
                let committed = target.plots().join(name);
                let same = std::fs::read(p).map_err(|e| format!("{}: {e}", p.display()))?
                    == std::fs::read(&committed).unwrap_or_default();
                if !same {
                    differ.push(committed.display().to_string());
                }
            }
            Ok(differ)
        });
        let _ = std::fs::remove_dir_all(&tmp);
        stale.extend(figures?);
        if stale.is_empty() {
            Ok(format!(
                "{}: up to date (blocks {:?}; {} not compared)\n",
                path.display(),
                titled.iter().map(|(n, _)| *n).collect::<Vec<_>>(),
                UNCHECKED.join(", ")
            ))
        } else {
            Err(format!(
                "{} is stale ({}); regenerate it with `cargo run --release -p s2l2-cli -- \
                 validate --docs {}`",
                path.display(),
                stale.join(", "),
                path.display()
            ))
        }
    } else {
        let new = splice(&doc, &titled).map_err(|e| format!("{}: {e}", path.display()))?;
        crate::atomic::write_atomic(path, new.as_bytes())
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let plots =
            plot::write_all(&generated.figures, &target.plots()).map_err(|e| e.to_string())?;
        let plots: Vec<String> = plots.iter().map(|p| p.display().to_string()).collect();
        Ok(format!(
            "wrote {} and {}\n",
            path.display(),
            plots.join(", ")
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(a: &str, t: &str) -> String {
        format!(
            "# title\n\nprose 1\n\n{}\n\n{a}\n\n{}\n\nprose 2\n{}\n\n{t}\n\n{}\n",
            begin("results"),
            end("results"),
            begin("timings"),
            end("timings")
        )
    }

    fn generated(a: &str, t: &str) -> Vec<(&'static str, String)> {
        // In the other order than the file's: the order does not matter.
        vec![("timings", t.to_string()), ("results", a.to_string())]
    }

    #[test]
    fn splice_replaces_only_the_blocks() {
        let old = doc("| 1 |", "3.0 s");
        let new = splice(&old, &generated("| 2 |", "4.5 s")).unwrap();
        assert_eq!(new, doc("| 2 |", "4.5 s"));
        // Idempotent, and the prose is kept byte for byte.
        assert_eq!(splice(&new, &generated("| 2 |", "4.5 s")).unwrap(), new);
    }

    #[test]
    fn stale_names_the_changed_checked_blocks_only() {
        let d = doc("| 0.19966683329365625 |", "5.8 s");
        assert!(stale(&d, &generated("| 0.19966683329365625 |", "5.8 s"))
            .unwrap()
            .is_empty());
        // Timings are not compared.
        assert!(stale(&d, &generated("| 0.19966683329365625 |", "9.1 s"))
            .unwrap()
            .is_empty());
        // One digit of one figure.
        assert_eq!(
            stale(&d, &generated("| 0.19966683329365626 |", "5.8 s")).unwrap(),
            ["results"]
        );
    }

    #[test]
    fn missing_extra_and_broken_blocks_are_errors() {
        let d = doc("a", "b");
        assert!(splice(&d, &[("results", "a".into())]).is_err());
        let extra = [generated("a", "b"), vec![("poles", "c".into())]].concat();
        assert!(splice(&d, &extra).is_err());
        let unclosed = format!("{}\n\nx\n", begin("results"));
        assert!(blocks(&unclosed).unwrap_err().contains("no end marker"));
        let twice = format!("{0}{1}\n{0}{1}\n", begin("a"), end("a"));
        assert!(blocks(&twice).unwrap_err().contains("twice"));
        let nested = format!("{}{}{}", begin("a"), begin("b"), end("a"));
        assert!(blocks(&nested).is_err());
    }
}
