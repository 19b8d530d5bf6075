//! `docs/kernels/`: a generated sample of every language (all kernels and
//! forms) and its `README.md` (usage, operation counts, the measured errors and
//! the proved bounds of every kernel), and the committed table of the generator's
//! bounds ([`crate::bound::table`]), written by `cargo run -p s2l2-codegen --
//! --write` and checked by `--check`.

use crate::accuracy::{self, Measured, BUDGET_F32, BUDGET_F64};
use crate::bound::table::{up_fixed, up_sci, Shown};
use crate::derive::Form;
use crate::emit::{self, Lang};
use crate::ir::Order;
use crate::kernels::{Kernel, KernelProgram};
use crate::order_policy::{choose_orders, orders_rs, Candidate};
use crate::Precision;
use crate::Verified;
use std::collections::BTreeMap;
use std::path::Path;

/// Every kernel in every form.
pub fn all_kernels() -> Vec<(Kernel, Vec<Form>)> {
    Kernel::ALL
        .iter()
        .map(|&k| (k, k.forms().to_vec()))
        .collect()
}

/// The sample files: (path relative to the workspace root, language, precision).
pub const SAMPLES: [(&str, Lang, Precision); 14] = [
    (
        "docs/kernels/s2l2_kernels_f64.rs",
        Lang::Rust,
        Precision::F64,
    ),
    (
        "docs/kernels/s2l2_kernels_f32.rs",
        Lang::Rust,
        Precision::F32,
    ),
    ("docs/kernels/s2l2_kernels_f64.h", Lang::C, Precision::F64),
    ("docs/kernels/s2l2_kernels_f32.h", Lang::C, Precision::F32),
    (
        "docs/kernels/s2l2_kernels_f64.cuh",
        Lang::Cuda,
        Precision::F64,
    ),
    (
        "docs/kernels/s2l2_kernels_f32.cuh",
        Lang::Cuda,
        Precision::F32,
    ),
    ("docs/kernels/s2l2_kernels.glsl", Lang::Glsl, Precision::F32),
    ("docs/kernels/s2l2_kernels.wgsl", Lang::Wgsl, Precision::F32),
    (
        "docs/kernels/s2l2_kernels_f64.py",
        Lang::Numpy,
        Precision::F64,
    ),
    (
        "docs/kernels/s2l2_kernels_f32.py",
        Lang::Numpy,
        Precision::F32,
    ),
    (
        "docs/kernels/s2l2_kernels_array_api_f64.py",
        Lang::ArrayApi,
        Precision::F64,
    ),
    (
        "docs/kernels/s2l2_kernels_array_api_f32.py",
        Lang::ArrayApi,
        Precision::F32,
    ),
    (
        "docs/kernels/s2l2_kernels_drjit_f64.py",
        Lang::Drjit,
        Precision::F64,
    ),
    (
        "docs/kernels/s2l2_kernels_drjit_f32.py",
        Lang::Drjit,
        Precision::F32,
    ),
];

fn s(x: impl ToString) -> tera::Value {
    tera::Value::String(x.to_string())
}

/// `docs/kernels/README.md` from the measurements.
pub fn readme(
    v: &Verified,
    measured: &[Measured],
    orders: &[(KernelProgram, Vec<Candidate>, Order)],
) -> Result<String, String> {
    let all = all_kernels();
    let mut ctx = tera::Context::new();
    ctx.insert("version", env!("CARGO_PKG_VERSION"));
    ctx.insert("budget_f32", &BUDGET_F32);
    ctx.insert("budget_f64", &BUDGET_F64);
    let files: Vec<BTreeMap<&str, tera::Value>> = SAMPLES
        .iter()
        .map(|(path, lang, p)| {
            let mut m = BTreeMap::new();
            m.insert("file", s(path.trim_start_matches("docs/kernels/")));
            m.insert("lang", s(lang.name()));
            m.insert("precision", s(p.name()));
            m
        })
        .collect();
    ctx.insert("files", &files);
    let mut sigs = Vec::new();
    for (lang, p) in [
        (Lang::Rust, Precision::F32),
        (Lang::C, Precision::F32),
        (Lang::Cuda, Precision::F32),
        (Lang::Glsl, Precision::F32),
        (Lang::Wgsl, Precision::F32),
        (Lang::Numpy, Precision::F32),
        (Lang::ArrayApi, Precision::F32),
        (Lang::Drjit, Precision::F32),
    ] {
        let mut m = BTreeMap::new();
        m.insert("lang", s(lang.name()));
        m.insert(
            "fence",
            s(match lang {
                Lang::Rust => "rust",
                Lang::C => "c",
                Lang::Cuda => "cuda",
                Lang::Glsl => "glsl",
                Lang::Wgsl => "wgsl",
                Lang::Numpy | Lang::ArrayApi | Lang::Drjit => "python",
                Lang::Gappa => "gappa",
            }),
        );
        m.insert(
            "lines",
            tera::to_value(emit::signatures(lang, &all, p)?).map_err(|e| e.to_string())?,
        );
        sigs.push(m);
    }
    ctx.insert("signatures", &sigs);
    let mut rows = Vec::new();
    let mut bound_rows = Vec::new();
    for m in measured {
        let kp = v
            .kernel(m.kernel, m.form)
            .ok_or_else(|| format!("no kernel {}", m.name))?;
        let c = kp.program.op_counts();
        let mut r = BTreeMap::new();
        r.insert("name", s(&m.name));
        r.insert("add", s(c.add));
        r.insert("mul", s(c.mul));
        r.insert("neg", s(c.neg));
        r.insert("div", s(c.div));
        r.insert("sqrt", s(c.sqrt));
        r.insert("sincos", s(c.sincos));
        let mut notes = Vec::new();
        if m.f32_skipped > 0 {
            notes.push(format!("{} skipped", m.f32_skipped));
        }
        if m.f32_nonfinite > 0 {
            notes.push(format!("{} f32 underflow", m.f32_nonfinite));
        }
        r.insert(
            "cases",
            s(if notes.is_empty() {
                m.rows.to_string()
            } else {
                format!("{} ({})", m.rows, notes.join(", "))
            }),
        );
        r.insert("f32", s(format!("{:.2}", m.f32_ulps)));
        if let Some((_, cands, chosen)) = orders.iter().find(|(k, _, _)| k.fn_name() == m.name) {
            r.insert("order", s(chosen.name()));
            let alt: Vec<String> = cands
                .iter()
                .filter(|c| c.order != *chosen)
                .map(|c| {
                    format!(
                        "{}: {} ops, {:.2}{}{}",
                        c.order.name(),
                        c.ops,
                        c.measured.f32_ulps,
                        c.bound
                            .map_or(String::new(), |b| format!(", bound {}", up_fixed(b))),
                        if accuracy::within_budget(&c.measured) {
                            ""
                        } else {
                            " (over budget)"
                        }
                    )
                })
                .collect();
            r.insert("alt", s(alt.join("; ")));
        }
        r.insert(
            "f64",
            s(m.f64_ulps.map_or("–".to_string(), |e| format!("{e:.2}"))),
        );
        if let Some(c) = orders
            .iter()
            .find(|(k, _, _)| k.fn_name() == m.name)
            .and_then(|(_, cands, chosen)| cands.iter().find(|c| c.order == *chosen))
        {
            r.insert("bound", s(c.bound.map_or("–".to_string(), up_fixed)));
        }
        rows.push(r);
        for p in [Precision::F64, Precision::F32] {
            let mut b = BTreeMap::new();
            b.insert("name", s(&m.name));
            b.insert("precision", s(p.name()));
            b.insert("ops", s(c.add + c.mul + c.neg + c.div + c.sqrt + c.sincos));
            let measured = match p {
                Precision::F64 => m.f64_ulps.map_or("–".to_string(), |e| format!("{e:.2}")),
                Precision::F32 => format!("{:.2}", m.f32_ulps),
            };
            b.insert("measured", s(measured));
            // A stale table (a new program, before `--write` reran) shows as such;
            // `--check` fails on it.
            match Shown::of(kp.kernel, kp.form, p).unwrap_or_else(|e| {
                b.insert("proved", s(format!("stale table: {e}")));
                None
            }) {
                Some(x) => {
                    b.insert("proved", s(up_fixed(x.generator_ulps())));
                    b.insert("proved_abs", s(up_sci(x.generator)));
                    b.insert("certified", s(up_fixed(x.certified_ulps())));
                    b.insert("certified_abs", s(up_sci(x.certified)));
                }
                None => {
                    if let Some(why) = crate::bound::unbounded_reason(kp.kernel, kp.form) {
                        b.insert("proved", s(format!("not bounded ({why})")));
                    }
                    for k in ["proved_abs", "certified", "certified_abs"] {
                        b.insert(k, s("–"));
                    }
                }
            }
            bound_rows.push(b);
        }
    }
    ctx.insert("kernels", &rows);
    ctx.insert("bounds", &bound_rows);
    // NaN-proof: a NaN measurement shows as NaN, not as the others' maximum.
    let worst = measured
        .iter()
        .map(|m| m.f32_ulps)
        .fold(0.0, crate::accuracy::worst);
    ctx.insert("worst_f32", &format!("{worst:.2}"));
    ctx.insert(
        "n_proved",
        &v.proofs.iter().filter(|p| p.holds && p.expected).count(),
    );
    emit::render(include_str!("../templates/kernels/README.md.tera"), &ctx)
}

/// The files of `docs/kernels/` and the bound table (relative to the workspace
/// root), measuring the kernels on the oracle vectors of `root/tests/data` and
/// computing their bounds (on two more threads, beside the measurements). Fails
/// when a kernel is over its error budget.
pub fn generated_files(v: &Verified, root: &Path) -> Result<Vec<(String, String)>, String> {
    std::thread::scope(|scope| {
        let table = scope.spawn(crate::bound::table::computed);
        let measured = accuracy::measure(v, &root.join("tests/data"))?;
        let over = accuracy::over_budget(&measured);
        if !over.is_empty() {
            return Err(format!(
                "s2l2-codegen: kernels over their error budget:\n  {}",
                over.join("\n  ")
            ));
        }
        let all = all_kernels();
        let mut out = Vec::new();
        for (path, lang, p) in SAMPLES {
            out.push((path.to_string(), emit::emit(lang, &all, p)?));
        }
        let orders = choose_orders(v, root)?;
        out.push((
            "docs/kernels/README.md".to_string(),
            readme(v, &measured, &orders)?,
        ));
        out.push(("codegen/src/orders.rs".to_string(), orders_rs(&orders)));
        let table = table
            .join()
            .map_err(|_| "the bound computation panicked".to_string())??;
        out.push((crate::bound::table::PATH.to_string(), table));
        Ok(out)
    })
}
