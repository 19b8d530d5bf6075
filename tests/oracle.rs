//! Every entry of the kernel table (`s2l2::table::Entry::ALL`), raw and batch, in
//! f64 and f32, against the independent 50-digit oracle: `tests/data/ENTRY.csv`,
//! written by `tests/reference/oracle.py` (₂Y₂ₘ, D²: Goldberg's and Wigner's
//! general sums) and `tests/reference/oracle_kernels.py` (encode and decode by
//! Eqs. 8/9, the frame kernels from the field definitions, Eqs. 1a–d, 33–37), both
//! with mpmath. A missing file for an entry fails the test.
//!
//! Error unit: ulps of the output scale (max |₂Y₂ₘ| = √(5/(4π)), 1 otherwise),
//! `max |kernel − oracle| / (ε · scale)` with ε = 2⁻⁵² (f64) or 2⁻²³ (f32), with the
//! NaN-proof metric (`common::err`: NaN or ±∞ against a finite reference, or a finite
//! value against NaN, is an infinite error). f32 is measured twice: against the f64
//! kernel at the same f32-rounded input (every row; input rounding — ~10⁸ rad for a
//! 1e15 rad angle — is not kernel error), and directly against the oracle on the
//! rows whose inputs are exactly f32 values (`f32_exact` rows and any other).
//!
//! `S2L2_WRITE_ACCURACY=1 cargo test --release --test oracle` rewrites
//! `docs/accuracy.md` from these measurements; without it the test fails when the
//! committed file differs from what it would write (default features only: the
//! `libm` build's f32 `sin`/`cos` are another library's).

mod common;
use common::*;
use s2l2::batch::{Batch, Level};
use s2l2::table::Entry;
use std::collections::BTreeMap;

// The budgets are the generator's (`s2l2_codegen::accuracy`), so that docs/kernels,
// the emitted-kernel test and this test agree.
use s2l2_codegen::accuracy::{
    self, f32_underflow_allowed, off_unit_allowance, BUDGET_F32, BUDGET_F64, OFF_UNIT_PER_ETA,
};

/// The generator's form and kernel of an entry.
fn codegen_of(e: Entry) -> (s2l2_codegen::Kernel, s2l2_codegen::Form) {
    let k = s2l2_codegen::Kernel::ALL
        .into_iter()
        .find(|k| k.name() == e.kernel())
        .expect("a generator kernel");
    (
        k,
        s2l2_codegen::Form::parse(e.form()).expect("a generator form"),
    )
}

fn exemption(e: Entry, x: &[f64], min: f64, oracle: &[f64]) -> Option<&'static str> {
    let (k, f) = codegen_of(e);
    accuracy::exemption(k, f, x, min, oracle)
}

/// An implementation of the entries: the raw kernels (`Entry::eval`) or the batch
/// kernels (`Batch::aos`) at one dispatch level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Impl {
    Raw,
    /// An index into `Level::ALL`.
    Batch(usize),
}

impl Impl {
    fn name(self) -> String {
        match self {
            Impl::Raw => "raw".into(),
            Impl::Batch(l) => format!("batch {}", Level::ALL[l].name()),
        }
    }

    /// Every implementation this CPU runs.
    fn all() -> Vec<Impl> {
        let mut v = vec![Impl::Raw];
        v.extend(
            (0..Level::ALL.len())
                .filter(|&l| Batch::<f64>::with_level(Level::ALL[l]).is_ok())
                .map(Impl::Batch),
        );
        v
    }
}

/// A row's frame input in the kernel's order: the data files hold matrices row by
/// row (as the oracle), `Entry::eval` and the batch kernels take columns.
fn kernel_order(e: Entry, x: &[f64]) -> Vec<f64> {
    let (frame, second) = x.split_at(e.frame_len());
    let mut v = if e.form() == "matrix" {
        let c = cols(frame);
        c.as_flattened().to_vec()
    } else {
        frame.to_vec()
    };
    v.extend(second);
    v
}

/// One implementation's outputs on every row, in f64 from inputs in f64 (`Real =
/// f64`) or in f32 (inputs rounded to f32).
fn eval_rows(e: Entry, imp: Impl, inputs: &[Vec<f64>], f32_: bool) -> Vec<Vec<f64>> {
    let (na, nb, no) = (e.frame_len(), e.second_len(), e.output_len());
    let x: Vec<Vec<f64>> = inputs.iter().map(|x| kernel_order(e, x)).collect();
    macro_rules! go {
        ($t:ty) => {{
            let x: Vec<Vec<$t>> = x
                .iter()
                .map(|r| r.iter().map(|&v| v as $t).collect())
                .collect();
            let out: Vec<Vec<$t>> = match imp {
                Impl::Raw => x
                    .iter()
                    .map(|r| {
                        let mut o = vec![0.0 as $t; no];
                        e.eval(&r[..na], &r[na..], &mut o).unwrap();
                        o
                    })
                    .collect(),
                Impl::Batch(level) => {
                    let a: Vec<$t> = x.iter().flat_map(|r| r[..na].to_vec()).collect();
                    let b: Vec<$t> = x.iter().flat_map(|r| r[na..na + nb].to_vec()).collect();
                    let mut o = vec![0.0 as $t; no * x.len()];
                    Batch::<$t>::with_level(Level::ALL[level])
                        .unwrap()
                        .aos(e, &a, &b, &mut o)
                        .unwrap();
                    o.chunks(no).map(|c| c.to_vec()).collect()
                }
            };
            out.into_iter()
                .map(|o| o.into_iter().map(|v| v as f64).collect())
                .collect()
        }};
    }
    if f32_ {
        go!(f32)
    } else {
        go!(f64)
    }
}

/// The measurements of one (entry, implementation, class).
#[derive(Clone, Copy, Debug, Default)]
struct Measured {
    rows: usize,
    /// f64 vs the oracle, ulps (NaN-propagating max), beyond the off-unit allowance.
    f64_ulps: f64,
    /// f32 vs f64 at the f32-rounded input.
    f32_ulps: f64,
    /// f32 vs the oracle, on the rows with exactly-f32 inputs (beyond the allowance).
    f32_oracle_ulps: f64,
    f32_oracle_rows: usize,
    /// Rows where f32 left the f32 range inside the domain (only allowed where
    /// `f32_underflow_allowed`, the geodesic field's lower branch; not in f32_ulps).
    f32_nonfinite: usize,
    /// Max of (|kernel − oracle| in f64) / |η| over the off-unit rows (0 for none).
    off_unit_per_eta: f64,
    /// (row, precision) pairs not measured: [`exemption`].
    exempt: usize,
}

impl Measured {
    fn merge(&mut self, o: &Measured) {
        self.rows += o.rows;
        self.f64_ulps = worst(self.f64_ulps, o.f64_ulps);
        self.f32_ulps = worst(self.f32_ulps, o.f32_ulps);
        self.f32_oracle_ulps = worst(self.f32_oracle_ulps, o.f32_oracle_ulps);
        self.f32_oracle_rows += o.f32_oracle_rows;
        self.f32_nonfinite += o.f32_nonfinite;
        self.off_unit_per_eta = worst(self.off_unit_per_eta, o.off_unit_per_eta);
        self.exempt += o.exempt;
    }

    /// f32: the worse of the two f32 measurements.
    fn f32_worst(&self) -> f64 {
        worst(self.f32_ulps, self.f32_oracle_ulps)
    }

    fn within_budget(&self, e: Entry) -> bool {
        // Written so that a NaN error is over budget.
        let ok = self.f64_ulps <= BUDGET_F64 && self.f32_worst() <= BUDGET_F32;
        ok && (self.f32_nonfinite == 0 || underflow_allowed(e))
    }
}

fn underflow_allowed(e: Entry) -> bool {
    f32_underflow_allowed(codegen_of(e).1)
}

/// `|ω|² − 1` of a direction form's row (0 for the other forms).
fn unit_defect(e: Entry, x: &[f64]) -> f64 {
    if accuracy::is_direction(codegen_of(e).1) {
        accuracy::unit_defect(x)
    } else {
        0.0
    }
}

/// The outputs of one (implementation, row): f64, f32, f64 at the f32-rounded input.
struct Outputs {
    f64: Vec<f64>,
    f32: Vec<f64>,
    f64_at_f32: Vec<f64>,
}

/// One row's measurement (`rows` = 1) from its outputs, the oracle and `eta`.
fn measure_row(e: Entry, oracle: &[f64], input: &[f64], eta: f64, o: &Outputs) -> Measured {
    let s = scale(e.kernel());
    let allow = off_unit_allowance(eta);
    let (u64_, u32_) = (f64::EPSILON * s, f32::EPSILON as f64 * s);
    // Beyond the allowance, in ulps (NaN-proof: err is never NaN).
    let beyond = |got: &[f64], unit: f64| -> f64 {
        got.iter()
            .zip(oracle)
            .map(|(&g, &r)| {
                let d = err(g, r, 1.0);
                ((d - allow).max(0.0)) / unit
            })
            .fold(0.0, worst)
    };
    let mut m = Measured {
        rows: 1,
        ..Measured::default()
    };
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if exemption(e, input, f64::MIN_POSITIVE, oracle).is_some() {
        m.exempt += 1;
    } else {
        m.f64_ulps = beyond(&o.f64, u64_);
        if allow > 0.0 {
            m.off_unit_per_eta = max_err(&o.f64, oracle, eta.abs());
        }
    }
    let x32: Vec<f64> = input.iter().map(|&v| v as f32 as f64).collect();
    if exemption(e, &x32, f32::MIN_POSITIVE as f64, oracle).is_some() {
        m.exempt += 1;
        return m;
    }
    if !finite(&o.f32) && finite(&o.f64_at_f32) && underflow_allowed(e) {
        m.f32_nonfinite = 1;
        return m;
    }
    m.f32_ulps = max_err(&o.f32, &o.f64_at_f32, u32_);
    if input.iter().all(|&x| (x as f32) as f64 == x || x.is_nan()) {
        m.f32_oracle_rows = 1;
        m.f32_oracle_ulps = beyond(&o.f32, u32_);
    }
    m
}

/// (entry, implementation, class) → measurements.
type Measurements = BTreeMap<(Entry, Impl, String), Measured>;

/// An entry's oracle rows; fails when the file is missing or malformed.
fn rows_of(e: Entry) -> Vec<Row> {
    let rows = load_entry(e);
    assert!(!rows.is_empty(), "{e}: no oracle rows");
    for r in &rows {
        assert_eq!(r.output.len(), e.output_len(), "{e}: output columns");
    }
    rows
}

fn outputs(e: Entry, imp: Impl, inputs: &[Vec<f64>]) -> Vec<Outputs> {
    let rounded: Vec<Vec<f64>> = inputs
        .iter()
        .map(|x| x.iter().map(|&v| v as f32 as f64).collect())
        .collect();
    let a = eval_rows(e, imp, inputs, false);
    let b = eval_rows(e, imp, &rounded, true);
    let c = eval_rows(e, imp, &rounded, false);
    a.into_iter()
        .zip(b)
        .zip(c)
        .map(|((f64, f32), f64_at_f32)| Outputs {
            f64,
            f32,
            f64_at_f32,
        })
        .collect()
}

fn measure_entry(e: Entry, imp: Impl, out: &mut Measurements) {
    let rows = rows_of(e);
    let inputs: Vec<Vec<f64>> = rows.iter().map(|r| r.input.clone()).collect();
    for (r, o) in rows.iter().zip(outputs(e, imp, &inputs)) {
        let m = measure_row(e, &r.output, &r.input, unit_defect(e, &r.input), &o);
        out.entry((e, imp, r.class.clone())).or_default().merge(&m);
    }
}

fn measure() -> Measurements {
    let mut out = Measurements::new();
    for &e in Entry::ALL {
        for imp in Impl::all() {
            measure_entry(e, imp, &mut out);
        }
    }
    out
}

/// The classes over budget, as messages.
fn over_budget(m: &Measurements) -> Vec<String> {
    m.iter()
        .filter(|((e, _, _), v)| !v.within_budget(*e))
        .map(|((e, imp, c), v)| {
            format!(
                "{e} ({}) {c}: f64 {:.2} ulps, f32 {:.2} (vs f64) / {:.2} (vs oracle, {} rows) ulps, {} f32 non-finite",
                imp.name(),
                v.f64_ulps,
                v.f32_ulps,
                v.f32_oracle_ulps,
                v.f32_oracle_rows,
                v.f32_nonfinite
            )
        })
        .collect()
}

#[test]
fn every_entry_has_an_oracle_file_and_matches_it_within_budget() {
    let m = measure();
    // Every entry was measured by every implementation.
    for &e in Entry::ALL {
        for imp in Impl::all() {
            assert!(
                m.keys().any(|(k, i, _)| *k == e && *i == imp),
                "{e} ({}) not measured",
                imp.name()
            );
        }
    }
    let failures = over_budget(&m);
    let props = s2l2_properties();
    for (name, e64, e32) in &props {
        assert!(
            *e64 < 4e-15 && *e32 < 4e-6,
            "{name}: f64 {e64:e}, f32 {e32:e}"
        );
    }
    assert!(failures.is_empty(), "over budget:\n{}", failures.join("\n"));
    let doc = accuracy_md(&m, &props);
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = root.join("docs/accuracy.md");
    let readme_path = root.join("README.md");
    let readme = std::fs::read_to_string(&readme_path).unwrap();
    let claimed = with_headline(&readme, &headline(&m));
    if std::env::var_os("S2L2_WRITE_ACCURACY").is_some() {
        std::fs::write(&path, &doc).unwrap();
        std::fs::write(&readme_path, &claimed).unwrap();
    } else if cfg!(all(feature = "std", not(feature = "libm"))) {
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        let stale = "run `S2L2_WRITE_ACCURACY=1 cargo test --release --test oracle`";
        assert!(committed == doc, "docs/accuracy.md is stale: {stale}");
        assert!(
            readme == claimed,
            "the README's accuracy claim is stale: {stale}"
        );
    }
}

/// The README's claim: the enforced budgets beside the measured maxima over every
/// entry, implementation and row class.
fn headline(m: &Measurements) -> String {
    let (f64_max, f32_max) = m.values().fold((0.0, 0.0), |(a, b), v| {
        (worst(a, v.f64_ulps), worst(b, v.f32_worst()))
    });
    format!(
        "Enforced budget: {BUDGET_F64} ulps of the output scale in f64 and {BUDGET_F32} in f32; \
         measured maximum over every kernel, form and implementation: {f64_max:.2} ulps (f64) and \
         {f32_max:.2} ulps (f32)"
    )
}

/// `readme` with the text between `<!-- accuracy -->` and `<!-- /accuracy -->` replaced by
/// `claim`; fails when the markers are missing.
fn with_headline(readme: &str, claim: &str) -> String {
    let (open, close) = ("<!-- accuracy -->", "<!-- /accuracy -->");
    let start = readme.find(open).expect("README.md has <!-- accuracy -->") + open.len();
    let end = start
        + readme[start..]
            .find(close)
            .expect("README.md has <!-- /accuracy -->");
    format!("{}{claim}{}", &readme[..start], &readme[end..])
}

/// Every entry's oracle file holds the hard cases of its form: the frame forms'
/// poles, signed zeros and subnormals (and gimbal lock, R_a = 0, R_b = 0, huge
/// angles where they apply), the direction forms' poles, Duff's equator, the
/// neighbourhood of the poles (the geodesic singular point on the lower
/// hemisphere), off-unit and f32 directions, and the perspective field's u ∥ ω and
/// cube-face edges.
#[test]
fn every_oracle_file_has_the_hard_cases_of_its_form() {
    for &e in Entry::ALL {
        let classes: std::collections::BTreeSet<String> =
            rows_of(e).into_iter().map(|r| r.class).collect();
        let mut want = vec!["random", "signed_zero", "subnormal"];
        match e.form() {
            "theta_phi" => want.extend(["pole", "huge_angle"]),
            "euler" => want.extend(["pole", "gimbal", "huge_angle"]),
            "quaternion" | "matrix" => want.extend(["pole", "ra_zero", "rb_zero", "unit_grid"]),
            "perspective" => {
                want.extend(["pole", "up_parallel", "cube_edge", "off_unit", "f32_exact"])
            }
            "upper" => want.extend(["pole", "near_pole", "equator", "off_unit", "f32_exact"]),
            "theta_phi_field" | "phi_theta_field" => want.extend([
                "pole",
                "near_pole",
                "near_south_pole",
                "equator",
                "off_unit",
                "f32_exact",
            ]),
            _ => want.extend([
                "pole",
                "near_south_pole",
                "equator",
                "off_unit",
                "f32_exact",
            ]),
        }
        for c in want {
            assert!(classes.contains(c), "{e}: no `{c}` rows");
        }
    }
}

/// The off-unit allowance is not slack: the measured sensitivity to |ω|² − 1 stays
/// below the constant it is given.
#[test]
fn offunit_sensitivity_is_bounded() {
    let mut worst_ratio: f64 = 0.0;
    let mut n = 0;
    for &e in Entry::ALL {
        let mut m = Measurements::new();
        measure_entry(e, Impl::Raw, &mut m);
        for v in m.values() {
            worst_ratio = worst(worst_ratio, v.off_unit_per_eta);
            n += (v.off_unit_per_eta > 0.0) as usize;
        }
    }
    assert!(n > 0, "no off-unit rows");
    assert!(
        worst_ratio <= OFF_UNIT_PER_ETA,
        "sensitivity {worst_ratio} > {OFF_UNIT_PER_ETA}"
    );
}

/// A named change of one row's outputs.
type Mutation = (&'static str, fn(&mut Outputs));

/// The budget check fails when one row of one entry has a NaN or ±∞ output, or one
/// output 10 ulps (of the output scale) off, in f64 or in f32; when the f32 kernel is
/// finite where its f64 reference is not; and when a NaN row of the oracle (a
/// singular set) gets a finite value.
#[test]
fn the_budget_check_fails_on_one_nan_or_one_row_10_ulps_off() {
    let mutations: [Mutation; 7] = [
        ("none", |_| {}),
        ("f64 NaN", |o| o.f64[7] = f64::NAN),
        ("f64 +inf", |o| o.f64[7] = f64::INFINITY),
        ("f64 10 ulps", |o| o.f64[7] += 10.0 * f64::EPSILON),
        ("f32 NaN", |o| o.f32[7] = f64::NAN),
        ("f32 10 ulps", |o| o.f32[7] += 10.0 * f32::EPSILON as f64),
        ("f32 finite, f64 NaN", |o| o.f64_at_f32[7] = f64::NAN),
    ];
    for (entry, row) in [(Entry::WignerD2Quaternion, 3), (Entry::FramePerspective, 5)] {
        let rows = rows_of(entry);
        let inputs: Vec<Vec<f64>> = rows.iter().map(|r| r.input.clone()).collect();
        for (name, mutate) in mutations {
            let mut m = Measurements::new();
            for (i, (r, mut o)) in rows
                .iter()
                .zip(outputs(entry, Impl::Raw, &inputs))
                .enumerate()
            {
                if i == row {
                    mutate(&mut o);
                }
                let v = measure_row(entry, &r.output, &r.input, unit_defect(entry, &r.input), &o);
                m.entry((entry, Impl::Raw, r.class.clone()))
                    .or_default()
                    .merge(&v);
            }
            assert_eq!(over_budget(&m).is_empty(), name == "none", "{entry} {name}");
        }
    }
    // A finite value on a documented NaN row (u ∥ ω) is an infinite error.
    let rows = rows_of(Entry::FramePerspective);
    let r = rows
        .iter()
        .find(|r| r.class == "up_parallel")
        .expect("an up_parallel row");
    assert!(r.output[..6].iter().all(|x| x.is_nan()));
    let o = Outputs {
        f64: vec![0.0; 9],
        f32: vec![f64::NAN; 9],
        f64_at_f32: vec![f64::NAN; 9],
    };
    let v = measure_row(Entry::FramePerspective, &r.output, &r.input, 0.0, &o);
    assert!(!v.within_budget(Entry::FramePerspective));
}

/// Max absolute errors (f64, f32) of the S2L2 properties on 20 000 random cases:
/// decode ∘ encode = id, frame independence (the same light in frames F and
/// F R_z(ψ)), and rotation invariance of d_S2L2.
fn s2l2_properties() -> Vec<(&'static str, f64, f64)> {
    use glam::DQuat;
    use s2l2::representation::{decode_quaternion, distance, encode_quaternion};
    let mut rng = common::Rng(20261213);
    let (mut inv, mut fi, mut ri) = ([0.0_f64; 2], [0.0_f64; 2], [0.0_f64; 2]);
    for _ in 0..20_000 {
        let (q, p, r) = (rng.quat(), rng.quat(), rng.quat());
        let s = [rng.next(), rng.next(), rng.next(), rng.next()];
        let t = [rng.next(), rng.next(), rng.next(), rng.next()];
        let psi = 4.0 * rng.next();
        let (c, sn) = ((2.0 * psi).cos(), (2.0 * psi).sin());
        let s_rot = [s[0], c * s[1] + sn * s[2], c * s[2] - sn * s[1], s[3]];
        let q_rot = q * DQuat::from_rotation_z(psi);
        // f64
        let d = |a: &[f64], b: &[f64]| max_err(a, b, 1.0);
        inv[0] = worst(
            inv[0],
            d(&decode_quaternion(q, encode_quaternion(q, s)), &s),
        );
        fi[0] = worst(
            fi[0],
            d(&encode_quaternion(q_rot, s_rot), &encode_quaternion(q, s)),
        );
        let d0 = distance(&encode_quaternion(q, s), &encode_quaternion(p, t));
        let d1 = distance(&encode_quaternion(r * q, s), &encode_quaternion(r * p, t));
        ri[0] = worst(ri[0], err(d0, d1, 1.0));
        // f32 (inputs rounded to f32 first; errors measured in f64)
        let (q32, p32, r32, qr32) = (q.as_quat(), p.as_quat(), r.as_quat(), q_rot.as_quat());
        let f = |a: [f64; 4]| a.map(|x| x as f32);
        let (s32, t32, sr32) = (f(s), f(t), f(s_rot));
        let up = |a: &[f32]| a.iter().map(|&x| x as f64).collect::<Vec<_>>();
        let s32d = up(&s32);
        inv[1] = worst(
            inv[1],
            d(
                &up(&decode_quaternion(q32, encode_quaternion(q32, s32))),
                &s32d,
            ),
        );
        fi[1] = worst(
            fi[1],
            d(
                &up(&encode_quaternion(qr32, sr32)),
                &up(&encode_quaternion(q32, s32)),
            ),
        );
        let e0 = distance(&encode_quaternion(q32, s32), &encode_quaternion(p32, t32)) as f64;
        let e1 = distance(
            &encode_quaternion(r32 * q32, s32),
            &encode_quaternion(r32 * p32, t32),
        ) as f64;
        ri[1] = worst(ri[1], err(e0, e1, 1.0));
    }
    vec![
        ("decode ∘ encode = id (Eq. 18)", inv[0], inv[1]),
        (
            "frame independence: S2L2 in F and in F R_z(ψ)",
            fi[0],
            fi[1],
        ),
        (
            "rotation invariance: abs(d_S2L2(Rs, Rt) − d_S2L2(s, t))",
            ri[0],
            ri[1],
        ),
    ]
}

/// `docs/accuracy.md` from the measurements.
fn accuracy_md(m: &Measurements, props: &[(&str, f64, f64)]) -> String {
    let mut s = format!(
        "# Accuracy\n\n\
         Generated by `S2L2_WRITE_ACCURACY=1 cargo test --release --test oracle` (do not edit by hand; \
         the same test fails when this file is stale).\n\n\
         Every entry of the kernel table against the independent 50-digit oracle of `tests/data/ENTRY.csv`: \
         `tests/reference/oracle.py` (₂Y₂ₘ and D² from Goldberg's and Wigner's general sums) and \
         `tests/reference/oracle_kernels.py` (encode and decode by Eqs. 8/9, frames from the field \
         definitions, Eqs. 1a–d, 33–37), both with mpmath; see `tests/reference/README.md` for the \
         formulas, the row classes and the self-checks. Errors are the maximum absolute error, in ulps of the \
         output scale: `max |error| / (ε · scale)` with scale = √(5/(4π)) for ₂Y₂ₘ and 1 otherwise, \
         ε = 2⁻⁵² (f64) or 2⁻²³ (f32); a NaN or ±∞ where the oracle is finite (or a finite value where it is \
         NaN, on a field's singular set) is an infinite error.\n\n\
         * **f64**: the f64 kernel against the oracle.\n\
         * **f32**: the worse of the f32 kernel against the f64 kernel at the same f32-rounded input (all rows) \
         and the f32 kernel against the oracle (the rows whose inputs are exactly f32 values: the `f32_exact` \
         rows and others; their count is the `f32 rows` column).\n\
         * Direction inputs more than {} off unit length (`off_unit` rows, f32 directions) are measured beyond an \
         allowance of {} · (abs(|ω|² − 1) − 4ε) (absolute): the kernels do not normalize ω, the oracle is the field at ω/|ω|.\n\
         * The batch kernels (`Batch::aos`, every dispatch level this CPU runs) are measured the same way; \
         the batch columns are the worst over the levels.\n\n\
         Enforced budgets (`s2l2_codegen::accuracy`): f64 ≤ {BUDGET_F64} ulps, f32 ≤ {BUDGET_F32} ulps, for every \
         entry, implementation and row class.\n\n",
        "4 ulps (4ε)", OFF_UNIT_PER_ETA
    );
    // Worst per entry over classes, raw and batch.
    let mut per: BTreeMap<Entry, (Measured, Measured)> = BTreeMap::new();
    for ((e, imp, _), v) in m {
        let w = per.entry(*e).or_default();
        if *imp == Impl::Raw {
            w.0.merge(v);
        } else {
            w.1.merge(v);
        }
    }
    s.push_str(
        "## Budget and measured maximum per kernel, form and precision\n\n\
         | kernel | form | rows | f64 budget | f64 raw | f64 batch | f32 budget | f32 raw | f32 batch | f32 rows | exempt |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for (e, (r, b)) in &per {
        s.push_str(&format!(
            "| {} | {} | {} | {BUDGET_F64} | {:.2} | {:.2} | {BUDGET_F32} | {:.2} | {:.2} | {} | {} |\n",
            e.kernel(),
            e.form(),
            r.rows,
            r.f64_ulps,
            b.f64_ulps,
            r.f32_worst(),
            b.f32_worst(),
            r.f32_oracle_rows,
            r.exempt
        ));
    }
    let nonfinite: usize = per.values().map(|(r, _)| r.f32_nonfinite).sum();
    let sens = per
        .values()
        .map(|(r, _)| r.off_unit_per_eta)
        .fold(0.0, worst);
    s.push_str(&format!(
        "\n`exempt`: (row, precision) pairs not measured because an intermediate square leaves the \
         precision's normal range where the field is defined (the kernels' known limits, `s2l2_codegen::accuracy::exemption`, \
         also applied to the emitted kernels): the geodesic lower branch within ρ ≲ 1e-77 (f64 encode/decode), 1e-154 (f64 \
         frame), 1e-10 / 1e-19 (f32) of the south pole; the θφ and φθ fields where x² + y² is subnormal; the \
         perspective field where |u × ω|² is. f32 rows out of the f32 range (allowed only for the geodesic \
         field's lower branch; not counted above): {nonfinite}. Measured sensitivity to abs(|ω|² − 1) on the \
         off-unit rows: {sens:.2} (allowance {OFF_UNIT_PER_ETA}).\n"
    ));
    s.push_str(
        "\n## Proved bounds beside the measured maxima\n\n\
         The proved rounding-error bound of each kernel's emitted program over its domain, the largest over \
         the outputs, in the same ulps, rounded up: the generator's (`s2l2_codegen::bound`, committed in \
         `codegen/bounds/generator.txt` by `cargo run --release -p s2l2-codegen -- --write`, checked by `--check`) and \
         the one Gappa certifies independently ([`docs/gappa.md`](gappa.md)); beside them the raw measured maximum of \
         the table above (its rows include inputs outside the bound's domain, e.g. unnormalized quaternions, where the \
         bound does not apply) and the live operations of the program. Model, domains, assumptions and limits: \
         [`docs/bounds.md`](bounds.md).\n\n\
         | kernel | form | precision | ops | proved (ulps) | Gappa-certified (ulps) | measured raw (ulps) |\n\
         |---|---|---|---:|---:|---:|---:|\n",
    );
    let v = s2l2_codegen::verified().expect("the generator's proofs");
    let up = s2l2_codegen::bound::table::up_fixed;
    for (e, (r, _)) in &per {
        let (k, f) = codegen_of(*e);
        let c = v
            .kernel(k, f)
            .expect("a kernel program")
            .program
            .op_counts();
        let ops = c.add + c.mul + c.neg + c.div + c.sqrt + c.sincos;
        for (p, measured) in [
            (s2l2_codegen::Precision::F64, r.f64_ulps),
            (s2l2_codegen::Precision::F32, r.f32_worst()),
        ] {
            let (proved, certified) = match s2l2_codegen::bound::table::Shown::of(k, f, p)
                .expect("the committed bound tables")
            {
                Some(b) => (up(b.generator_ulps()), up(b.certified_ulps())),
                None => (
                    format!(
                        "not bounded ({})",
                        s2l2_codegen::bound::unbounded_reason(k, f).unwrap_or_default()
                    ),
                    "–".to_string(),
                ),
            };
            s.push_str(&format!(
                "| {} | {} | {} | {ops} | {proved} | {certified} | {measured:.2} |\n",
                e.kernel(),
                e.form(),
                p.name()
            ));
        }
    }
    s.push_str(
        "\n## Raw kernels per row class\n\n\
         | kernel | form | class | rows | f64 (ulps) | f32 (ulps) |\n|---|---|---|---:|---:|---:|\n",
    );
    for ((e, imp, c), v) in m {
        if *imp == Impl::Raw {
            s.push_str(&format!(
                "| {} | {} | {c} | {} | {:.2} | {:.2} |\n",
                e.kernel(),
                e.form(),
                v.rows,
                v.f64_ulps,
                v.f32_worst()
            ));
        }
    }
    s.push_str(
        "\n## S2L2 properties\n\nMaximum absolute error over 20 000 random cases (unit quaternions, Stokes components \
         in [−1, 1), ψ in [−4, 4); f32 cases use the same inputs rounded to f32, errors measured in f64). \
         The frame-independence case writes the same light in F and in F R_z(ψ) (the Stokes numbers rotated \
         by Eq. 2 in f64 before rounding), so its f32 error includes that input rounding.\n\n\
         | property | f64 | f32 |\n|---|---:|---:|\n",
    );
    for (name, a, b) in props {
        s.push_str(&format!("| {name} | {a:.2e} | {b:.2e} |\n"));
    }
    s
}
