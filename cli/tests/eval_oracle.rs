//! `s2l2 eval`, the README's reference oracle, run as a binary against the 50-digit
//! vectors of `tests/data` (`tests/reference/oracle.py`): every
//! `tests/data/<kernel>_<form>.csv`, in f64 and in f32, with the NaN-proof metric
//! and the budgets of `tests/oracle.rs` (`s2l2_codegen::accuracy`).
//!
//! - f64: `eval --precision f64` against the oracle, in ulps of the output scale
//!   (√(5/(4π)) for ₂Y₂ₘ, 1 otherwise) ≤ `BUDGET_F64`.
//! - f32: `eval --precision f32` at the f32-rounded inputs against `eval
//!   --precision f64` at the same rounded inputs, in f32 ulps of the scale ≤
//!   `BUDGET_F32` (as `tests/oracle.rs`: input rounding, ~10⁸ rad for a 1e15 rad
//!   angle, is not kernel error; a non-finite f64 value must be matched).
//! - Direction forms follow `tests/oracle.rs`'s rules, shared in
//!   `s2l2_codegen::accuracy`: f64 errors count beyond `off_unit_allowance` (the
//!   oracle is the field at ω/|ω|, eval takes ω as given), and the kernels' listed
//!   limits (`exemption`, `f32_underflow_allowed`) are not measured.
//! - Each ₂Y₂ₘ file also gives encode and decode in its form, as in
//!   `tests/oracle.rs`: encode of `STOKES` against Eq. 8 of the oracle's ₂Y₂ₘ,
//!   decode of that S2L2 vector against `STOKES`.
//!
//! The directory is walked: a `.csv` file that is neither an entry of the kernel
//! table (`s2l2::table::Entry`, run as `eval KERNEL --form FORM`) nor a peer file
//! fails the test, so that a new data file is run or flagged; every entry must
//! have its file.

mod common;

use std::path::{Path, PathBuf};

use s2l2::table::Entry;
use s2l2_codegen::accuracy::{
    self, encode_from_oracle, err, load, max_err, off_unit_allowance, worst, BUDGET_F32,
    BUDGET_F64, STOKES,
};
use s2l2_codegen::derive::Form;
use s2l2_codegen::kernels::Kernel as CodegenKernel;

/// Files of `tests/data` that are not oracles of one kernel: the peer comparisons
/// (Mitsuba 3, `spherical`) of `tests/conventions.rs`, `tests/mueller.rs`,
/// `tests/frame_fields.rs` and `tests/envmap.rs`.
const NOT_KERNEL_ORACLES: &str = "peer_";

/// The spelling of a table name (`wigner_d2`, `theta_phi`) on `s2l2 eval`'s
/// command line: the same (snake_case; kebab-case is an alias).
fn cli_name(table_name: &str) -> String {
    table_name.to_string()
}

/// A kernel as `s2l2 eval` names it, with its output length and scale.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kernel {
    Sh2,
    WignerD2,
    Frame,
    Encode,
    Decode,
}

impl Kernel {
    const ALL: [Kernel; 5] = [
        Kernel::Sh2,
        Kernel::WignerD2,
        Kernel::Frame,
        Kernel::Encode,
        Kernel::Decode,
    ];

    fn name(self) -> &'static str {
        match self {
            Kernel::Sh2 => "sh2",
            Kernel::WignerD2 => "wigner_d2",
            Kernel::Frame => "frame",
            Kernel::Encode => "encode",
            Kernel::Decode => "decode",
        }
    }

    /// Numbers per output row.
    fn outputs(self) -> usize {
        match self {
            Kernel::Sh2 => 10,
            Kernel::WignerD2 => 50,
            Kernel::Frame => 9,
            Kernel::Encode => 12,
            Kernel::Decode => 4,
        }
    }

    /// Numbers per input row after the frame columns (the Stokes or S2L2 vector).
    fn extra_inputs(self) -> usize {
        match self {
            Kernel::Encode => 4,
            Kernel::Decode => 12,
            _ => 0,
        }
    }

    /// Max |output| of the kernel, the unit of the error (as `tests/oracle.rs`).
    fn scale(self) -> f64 {
        match self {
            Kernel::Sh2 => (5.0 / (4.0 * std::f64::consts::PI)).sqrt(),
            _ => 1.0,
        }
    }
}

/// One way to run a data file's rows through `s2l2 eval`.
#[derive(Clone, Debug, PartialEq)]
struct Invocation {
    kernel: Kernel,
    /// The table's entry (`s2l2::table::Entry`) that eval evaluates.
    entry: Entry,
    /// The arguments after `eval` and before `--precision`.
    args: Vec<String>,
    /// Input columns of a row (frame columns, then the second input).
    inputs: usize,
}

/// How to run `tests/data/<stem>.csv`: the table's entry of that name, as
/// `eval KERNEL --form FORM`; an error for any other name.
fn invocations(stem: &str) -> Result<Vec<Invocation>, String> {
    let entry = *Entry::ALL
        .iter()
        .find(|e| e.name() == stem)
        .ok_or_else(|| format!("{stem}: not an entry of the kernel table (s2l2::table::Entry)"))?;
    let kernel = Kernel::ALL
        .into_iter()
        .find(|k| k.name() == entry.kernel())
        .ok_or_else(|| format!("{stem}: unknown kernel {}", entry.kernel()))?;
    Ok(vec![Invocation {
        kernel,
        entry,
        args: [entry.kernel(), "--form", entry.form()]
            .map(cli_name)
            .to_vec(),
        inputs: entry.frame_len() + entry.second_len(),
    }])
}

/// The generator's kernel and form of an entry (for the shared exemptions and the
/// off-unit allowance of `s2l2_codegen::accuracy`).
fn codegen_of(e: Entry) -> (CodegenKernel, Form) {
    (
        CodegenKernel::parse(e.kernel()).expect("a table kernel"),
        Form::parse(e.form()).expect("a table form"),
    )
}

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data")
}

/// The column names that the `columns:` part of a file's header gives, if it
/// has one.
fn header_names(path: &Path) -> Option<Vec<String>> {
    let text = std::fs::read_to_string(path).ok()?;
    let header = text.lines().next()?;
    let (_, columns) = header.split_once("columns:")?;
    Some(
        columns
            .trim()
            .split(',')
            .map(|c| c.trim().to_string())
            .collect(),
    )
}

/// For each number of eval's output row, its index among a file's output columns
/// `names`: the identity, except for `frame`, which eval prints row by row
/// (F00 F01 F02 F10 …) and a file may store in another order of the same names.
fn output_order(kernel: Kernel, names: Option<&[String]>, stem: &str) -> Vec<usize> {
    let n = kernel.outputs();
    match (kernel, names) {
        (Kernel::Frame, Some(names)) => (0..n)
            .map(|i| {
                let want = format!("F{}{}", i / 3, i % 3);
                names
                    .iter()
                    .position(|c| *c == want)
                    .unwrap_or_else(|| panic!("{stem}: no output column {want} in {names:?}"))
            })
            .collect(),
        _ => (0..n).collect(),
    }
}

/// One kernel case: inputs (as in the file, up vector included) and the oracle.
struct Case {
    /// The row's case class (`random`, `pole`, …).
    class: String,
    input: Vec<f64>,
    oracle: Vec<f64>,
}

/// A number in shortest round-trip form (`{:?}`), as `s2l2 eval` reads it back exactly.
fn rows_text<T: std::fmt::Debug>(rows: &[Vec<T>]) -> String {
    let mut text = String::new();
    for row in rows {
        let fields: Vec<String> = row.iter().map(|x| format!("{x:?}")).collect();
        text.push_str(&fields.join(","));
        text.push('\n');
    }
    text
}

/// The standard output of `s2l2 eval ARGS --precision P` on `rows`, which must
/// succeed with nothing on standard error.
fn eval<T: std::fmt::Debug>(args: &[String], rows: &[Vec<T>], f32: bool) -> String {
    let mut a: Vec<&str> = vec!["eval"];
    a.extend(args.iter().map(String::as_str));
    a.extend(["--precision", if f32 { "f32" } else { "f64" }]);
    let r = common::run_with_input(&a, &rows_text(rows));
    assert_eq!(
        (r.status, r.stderr.as_str()),
        (0, ""),
        "s2l2 {}: exit status {} on {} rows",
        a.join(" "),
        r.status,
        rows.len()
    );
    r.stdout
}

/// The numbers of eval's output, `n` per row (`f32`: parsed as f32, then widened,
/// since a shortest f32 string read as f64 is not the f32 value).
fn parse_output(stdout: &str, rows: usize, n: usize, f32: bool) -> Result<Vec<Vec<f64>>, String> {
    let lines: Vec<&str> = stdout.lines().collect();
    if lines.len() != rows {
        return Err(format!("{} output rows for {rows} inputs", lines.len()));
    }
    lines
        .iter()
        .enumerate()
        .map(|(i, line)| {
            let v = line
                .split(',')
                .map(|x| {
                    if f32 {
                        x.parse::<f32>().map(f64::from)
                    } else {
                        x.parse::<f64>()
                    }
                    .map_err(|e| format!("output row {}: {x:?}: {e}", i + 1))
                })
                .collect::<Result<Vec<f64>, String>>()?;
            if v.len() == n {
                Ok(v)
            } else {
                Err(format!(
                    "output row {}: {} numbers, not {n}",
                    i + 1,
                    v.len()
                ))
            }
        })
        .collect()
}

/// Eval's standard output on one group of rows, in the three runs.
#[derive(Clone)]
struct Outputs {
    f64: String,
    f32: String,
    f64_at_f32: String,
}

/// Runs the cases through eval in f64, in f32 at the f32-rounded inputs, and in
/// f64 at those rounded inputs.
fn run(args: &[String], cases: &[&Case]) -> Outputs {
    let x64: Vec<Vec<f64>> = cases.iter().map(|c| c.input.clone()).collect();
    let x32: Vec<Vec<f32>> = x64
        .iter()
        .map(|r| r.iter().map(|&x| x as f32).collect())
        .collect();
    let x32_in_f64: Vec<Vec<f64>> = x32
        .iter()
        .map(|r| r.iter().map(|&x| f64::from(x)).collect())
        .collect();
    Outputs {
        f64: eval(args, &x64, false),
        f32: eval(args, &x32, true),
        f64_at_f32: eval(args, &x32_in_f64, false),
    }
}

/// The `(f64, f32)` errors of eval's output rows (ulps of the output scale, see
/// the module docs), with `tests/oracle.rs`'s rules from `s2l2_codegen::accuracy`:
/// for a direction form, f64 errors beyond `off_unit_allowance(|ω|² − 1)` (the
/// oracle is the field at ω/|ω|, eval takes ω as given); rows of the kernels'
/// listed limits (`exemption`, and f32 underflow where `f32_underflow_allowed`)
/// score 0 in that precision. `Err` when an output is not a row of the entry.
fn errors(inv: &Invocation, cases: &[&Case], o: &Outputs) -> Result<Vec<(f64, f64)>, String> {
    let kernel = inv.kernel;
    let (k, f) = codegen_of(inv.entry);
    let (rows, n) = (cases.len(), kernel.outputs());
    let f64 = parse_output(&o.f64, rows, n, false)?;
    let f32 = parse_output(&o.f32, rows, n, true)?;
    let f64_at_f32 = parse_output(&o.f64_at_f32, rows, n, false)?;
    let (u64, u32) = (
        f64::EPSILON * kernel.scale(),
        f64::from(f32::EPSILON) * kernel.scale(),
    );
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    Ok(cases
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let (x, oracle) = (&c.input, &c.oracle);
            let eta = if accuracy::is_direction(f) {
                accuracy::unit_defect(x)
            } else {
                0.0
            };
            let allow = off_unit_allowance(eta);
            let e64 = if accuracy::exemption(k, f, x, f64::MIN_POSITIVE, oracle).is_some() {
                0.0
            } else {
                f64[i]
                    .iter()
                    .zip(oracle)
                    .map(|(&g, &r)| (err(g, r, 1.0) - allow).max(0.0) / u64)
                    .fold(0.0, worst)
            };
            let x32: Vec<f64> = x.iter().map(|&v| f64::from(v as f32)).collect();
            let min32 = f64::from(f32::MIN_POSITIVE);
            let e32 = if accuracy::exemption(k, f, &x32, min32, oracle).is_some()
                || (!finite(&f32[i])
                    && finite(&f64_at_f32[i])
                    && accuracy::f32_underflow_allowed(f))
            {
                0.0
            } else {
                max_err(&f32[i], &f64_at_f32[i], u32)
            };
            (e64, e32)
        })
        .collect())
}

/// The worst of `(f64, f32)` errors (NaN-propagating).
fn worst_of(rows: impl IntoIterator<Item = (f64, f64)>) -> (f64, f64) {
    rows.into_iter()
        .fold((0.0, 0.0), |a, b| (worst(a.0, b.0), worst(a.1, b.1)))
}

/// Whether `(f64, f32)` errors are within the budgets (written so that NaN is not).
fn within_budget(e: (f64, f64)) -> bool {
    e.0 <= BUDGET_F64 && e.1 <= BUDGET_F32
}

/// The kernel cases of a file for one invocation: the rows, or for a ₂Y₂ₘ file
/// and encode or decode the rows turned into encode and decode cases (module docs).
fn cases_of(stem: &str, inv: &Invocation, file_kernel: Kernel) -> Vec<Case> {
    let derived = file_kernel != inv.kernel;
    assert!(!derived || file_kernel == Kernel::Sh2, "{stem}: {inv:?}");
    let file_inputs = inv.inputs
        - if derived {
            inv.kernel.extra_inputs()
        } else {
            0
        };
    let rows = load(&data_dir(), stem, file_inputs).unwrap_or_else(|e| panic!("{e}"));
    let names = header_names(&data_dir().join(format!("{stem}.csv")));
    let order = output_order(
        file_kernel,
        names.as_ref().map(|n| &n[1 + file_inputs..]),
        stem,
    );
    rows.into_iter()
        .map(|(class, input, oracle)| {
            let oracle = if oracle.len() == order.len() {
                order.iter().map(|&j| oracle[j]).collect()
            } else {
                oracle // the length is checked by the caller
            };
            (class, input, oracle)
        })
        .map(|(class, input, oracle)| match inv.kernel {
            Kernel::Encode if derived => Case {
                class,
                input: [input, STOKES.to_vec()].concat(),
                oracle: encode_from_oracle(&oracle),
            },
            Kernel::Decode if derived => Case {
                class,
                input: [input, encode_from_oracle(&oracle)].concat(),
                oracle: STOKES.to_vec(),
            },
            _ => Case {
                class,
                input,
                oracle,
            },
        })
        .collect()
}

/// One measured (file, kernel, arguments): rows and `(f64, f32)` max errors.
struct Measured {
    what: String,
    rows: usize,
    /// Per case class, `(f64, f32)` max errors.
    classes: std::collections::BTreeMap<String, (f64, f64)>,
}

impl Measured {
    fn errors(&self) -> (f64, f64) {
        worst_of(self.classes.values().copied())
    }
}

/// Runs one file through every invocation (and, for ₂Y₂ₘ, encode and decode).
fn measure_file(path: &Path) -> Vec<Measured> {
    let stem = path.file_stem().unwrap().to_str().unwrap();
    let invs = invocations(stem).unwrap_or_else(|e| panic!("tests/data/{stem}.csv: {e}"));
    let file_kernel = invs[0].kernel;
    let mut all = invs.clone();
    if file_kernel == Kernel::Sh2 {
        for k in [Kernel::Encode, Kernel::Decode] {
            let form = stem.strip_prefix("sh2_").unwrap();
            all.extend(invocations(&format!("{}_{form}", k.name())).unwrap());
        }
    }
    if let Some(n) = header_names(path).map(|n| n.len()) {
        let want = 1 + invs[0].inputs + file_kernel.outputs();
        assert_eq!(
            n,
            want,
            "tests/data/{stem}.csv: the header names {n} columns, s2l2 eval {} needs class + {} \
             inputs + {} outputs",
            invs[0].args.join(" "),
            invs[0].inputs,
            file_kernel.outputs()
        );
    }
    let mut out = Vec::new();
    for inv in &all {
        let cases = cases_of(stem, inv, file_kernel);
        assert!(!cases.is_empty(), "{stem}: no rows");
        for c in &cases {
            assert_eq!(
                c.oracle.len(),
                inv.kernel.outputs(),
                "{stem}: outputs per row"
            );
        }
        let group: Vec<&Case> = cases.iter().collect();
        let mut classes = std::collections::BTreeMap::<String, (f64, f64)>::new();
        let g = errors(inv, &group, &run(&inv.args, &group))
            .unwrap_or_else(|m| panic!("s2l2 eval {}: {m}", inv.args.join(" ")));
        for (c, e) in group.iter().zip(g) {
            let w = classes.entry(c.class.clone()).or_insert((0.0, 0.0));
            *w = worst_of([*w, e]);
        }
        out.push(Measured {
            what: format!("{stem}.csv: eval {}", inv.args.join(" ")),
            rows: cases.len(),
            classes,
        });
    }
    out
}

/// The `.csv` files of `tests/data` that are kernel oracles.
fn oracle_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(data_dir())
        .expect("tests/data")
        .map(|e| e.expect("tests/data entry").path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "csv"))
        .filter(|p| {
            let name = p.file_name().unwrap().to_str().unwrap();
            !name.starts_with(NOT_KERNEL_ORACLES)
        })
        .collect();
    files.sort();
    files
}

#[test]
fn eval_matches_the_oracle_files_in_f64_and_f32() {
    let files = oracle_files();
    // The seven ₂Y₂ₘ and D² files at least (every form of both).
    let stems: Vec<&str> = files
        .iter()
        .map(|p| p.file_stem().unwrap().to_str().unwrap())
        .collect();
    for stem in [
        "sh2_theta_phi",
        "sh2_euler",
        "sh2_quaternion",
        "sh2_matrix",
        "wigner_d2_euler",
        "wigner_d2_quaternion",
        "wigner_d2_matrix",
    ] {
        assert!(stems.contains(&stem), "tests/data/{stem}.csv is missing");
    }
    // Every entry of the kernel table has its oracle file.
    for e in Entry::ALL {
        assert!(
            stems.contains(&e.name()),
            "tests/data/{}.csv is missing",
            e.name()
        );
    }
    // Unknown files fail here, before any is run.
    for stem in &stems {
        invocations(stem).unwrap_or_else(|e| panic!("tests/data/{stem}.csv: {e}"));
    }
    let mut failures = Vec::new();
    for path in &files {
        for m in measure_file(path) {
            let e = m.errors();
            println!(
                "{}: {} rows, f64 {:.3} ulps, f32 {:.3} ulps",
                m.what, m.rows, e.0, e.1
            );
            for (class, e) in &m.classes {
                if !within_budget(*e) {
                    failures.push(format!(
                        "{} ({class}): f64 {} ulps, f32 {} ulps",
                        m.what, e.0, e.1
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "over budget:\n{}", failures.join("\n"));
}

/// The comparison fails when one number of eval's output is corrupted: its first
/// significant digit, 10 ulps (of the output scale, in the run's precision), NaN,
/// an empty field, a missing number; or when a row is missing; in each of the
/// three runs.
#[test]
fn the_check_fails_on_one_corrupted_output() {
    let stem = "wigner_d2_quaternion";
    let inv = &invocations(stem).unwrap()[0];
    let cases = cases_of(stem, inv, Kernel::WignerD2);
    let cases: Vec<&Case> = cases.iter().collect();
    let clean = run(&inv.args, &cases);
    let within = |o: &Outputs| errors(inv, &cases, o).is_ok_and(|e| within_budget(worst_of(e)));
    assert!(within(&clean));
    // The 8th number of row 4 becomes `f(number)` (`None`: removed).
    let corrupt = |text: &str, f: &dyn Fn(&str) -> Option<String>| {
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        let mut nums: Vec<String> = lines[3].split(',').map(String::from).collect();
        match f(&nums[7]) {
            Some(x) => nums[7] = x,
            None => drop(nums.remove(7)),
        }
        lines[3] = nums.join(",");
        lines.join("\n") + "\n"
    };
    let digit = |x: &str| {
        let i = x.find(|c: char| c.is_ascii_digit() && c != '0').unwrap();
        let new = if &x[i..=i] == "9" { "8" } else { "9" };
        Some(format!("{}{new}{}", &x[..i], &x[i + 1..]))
    };
    let off64 = |x: &str| {
        Some(format!(
            "{:?}",
            x.parse::<f64>().unwrap() + 10.0 * f64::EPSILON
        ))
    };
    let off32 = |x: &str| {
        Some(format!(
            "{:?}",
            x.parse::<f32>().unwrap() + 10.0 * f32::EPSILON
        ))
    };
    let off32_in_f64 = |x: &str| {
        let y = x.parse::<f64>().unwrap() + 10.0 * f64::from(f32::EPSILON);
        Some(format!("{y:?}"))
    };
    type Field = fn(&mut Outputs) -> &mut String;
    type Corrupt<'a> = &'a dyn Fn(&str) -> Option<String>;
    let runs: [(&str, Field, Corrupt); 3] = [
        ("f64", |o| &mut o.f64, &off64),
        ("f32", |o| &mut o.f32, &off32),
        (
            "f64 at the f32 inputs",
            |o| &mut o.f64_at_f32,
            &off32_in_f64,
        ),
    ];
    for (name, field, ulps) in runs {
        let corruptions: [(&str, Corrupt); 5] = [
            ("one digit", &digit),
            ("10 ulps", ulps),
            ("NaN", &|_| Some("NaN".into())),
            ("an empty field", &|_| Some(String::new())),
            ("a missing number", &|_| None),
        ];
        for (what, f) in corruptions {
            let mut o = clean.clone();
            let t = field(&mut o);
            *t = corrupt(t, f);
            assert!(!within(&o), "{name}: {what} passes");
        }
        let mut o = clean.clone();
        let t = field(&mut o);
        *t = t.lines().skip(1).map(|l| format!("{l}\n")).collect();
        assert!(!within(&o), "{name}: a missing row passes");
    }
}

/// Every kernel and form of `s2l2 eval` that a data file can name, and names it
/// cannot.
#[test]
fn file_names_map_to_eval_arguments() {
    let args = |stem: &str| -> Vec<String> {
        invocations(stem)
            .unwrap()
            .into_iter()
            .map(|i| format!("{} ({} inputs)", i.args.join(" "), i.inputs))
            .collect()
    };
    assert_eq!(args("sh2_theta_phi"), ["sh2 --form theta_phi (2 inputs)"]);
    assert_eq!(
        args("wigner_d2_matrix"),
        ["wigner_d2 --form matrix (9 inputs)"]
    );
    assert_eq!(
        args("encode_quaternion"),
        ["encode --form quaternion (8 inputs)"]
    );
    assert_eq!(args("decode_euler"), ["decode --form euler (15 inputs)"]);
    assert_eq!(args("encode_upper"), ["encode --form upper (7 inputs)"]);
    assert_eq!(
        args("frame_perspective"),
        ["frame --form perspective (6 inputs)"]
    );
    for e in Entry::ALL {
        let inv = &invocations(e.name()).unwrap()[0];
        assert_eq!(inv.entry, *e);
        assert_eq!(inv.kernel.outputs(), e.output_len(), "{e:?}");
    }
    for bad in [
        "sh2_direction",
        "wigner_d2_theta_phi",
        "frame_euler",
        "foo_euler",
        "sincos",
    ] {
        assert!(invocations(bad).is_err(), "{bad}");
    }
}
