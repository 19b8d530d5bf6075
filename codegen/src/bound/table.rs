//! The generator's bounds as a checked-in table, `codegen/bounds/generator.txt`:
//! what the emitted headers, the `s2l2-macros` doc comments, the Gappa scripts'
//! claims and the generated docs show, read without computing anything (the
//! subdivision takes seconds; a macro expansion must not). `cargo run -p
//! s2l2-codegen -- --write` writes it from [`super::compute`] and `--check` fails
//! when it differs from what [`super::compute`] gives now; `codegen/tests/bounds.rs`
//! checks the same.
//!
//! Format, one line each: `KERNEL FORM PRECISION boxes N` (boxes evaluated), then
//! `KERNEL FORM PRECISION OUTPUT BOUND` per output in order, the bound the exact
//! `f64` of [`super::Bound::abs`] in Rust's shortest round-trip decimal, then for
//! the perspective frame `KERNEL FORM PRECISION scaled OUTPUT K` per output
//! ([`super::Bound::scaled`]); `#` comments.

use super::{entries, supported, Bound};
use crate::derive::Form;
use crate::kernels::{Kernel, KernelProgram};
use crate::Precision;
use std::collections::BTreeMap;
use std::sync::OnceLock;

/// The committed table, compiled in.
pub const TEXT: &str = include_str!("../../bounds/generator.txt");

/// The path of the table, relative to the workspace root.
pub const PATH: &str = "codegen/bounds/generator.txt";

/// One entry of the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Committed {
    /// Per output, absolute ([`Bound::abs`]).
    pub abs: Vec<f64>,
    /// Boxes evaluated ([`Bound::boxes`]).
    pub boxes: usize,
    /// Per output `K` of `|error| ≤ K / |u × ω|` ([`Bound::scaled`]; empty
    /// unless the domain has a separation).
    pub scaled: Vec<f64>,
}

type Key = (String, String, String);

/// Parses a table text.
pub fn parse(text: &str) -> Result<BTreeMap<Key, Committed>, String> {
    let mut out: BTreeMap<Key, Committed> = BTreeMap::new();
    for line in text.lines() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let f: Vec<&str> = line.split_whitespace().collect();
        let bad = || format!("{PATH}: bad line {line:?}");
        if f.len() == 6 && f[3] == "scaled" {
            let key = (f[0].to_string(), f[1].to_string(), f[2].to_string());
            let e = out
                .get_mut(&key)
                .ok_or_else(|| format!("{PATH}: scaled before its `boxes` line at {line:?}"))?;
            let i: usize = f[4].parse().map_err(|_| bad())?;
            let k: f64 = f[5].parse().map_err(|_| bad())?;
            if i != e.scaled.len() || !(k >= 0.0 && k.is_finite()) {
                return Err(bad());
            }
            e.scaled.push(k);
            continue;
        }
        if f.len() != 5 {
            return Err(bad());
        }
        let key = (f[0].to_string(), f[1].to_string(), f[2].to_string());
        if f[3] == "boxes" {
            if out.contains_key(&key) {
                return Err(format!("{PATH}: entry given twice at {line:?}"));
            }
            let boxes = f[4].parse().map_err(|_| bad())?;
            out.insert(
                key,
                Committed {
                    abs: Vec::new(),
                    boxes,
                    scaled: Vec::new(),
                },
            );
            continue;
        }
        let e = out
            .get_mut(&key)
            .ok_or_else(|| format!("{PATH}: output before its `boxes` line at {line:?}"))?;
        let i: usize = f[3].parse().map_err(|_| bad())?;
        let b: f64 = f[4].parse().map_err(|_| bad())?;
        if i != e.abs.len() || !e.scaled.is_empty() || !(b >= 0.0 && b.is_finite()) {
            return Err(bad());
        }
        e.abs.push(b);
    }
    Ok(out)
}

/// The committed bounds of a kernel form in a precision: `None` for a form
/// without a domain ([`supported`]); an error when the table lacks a supported
/// entry or cannot be read (stale: rerun `--write`).
pub fn committed(kernel: Kernel, form: Form, p: Precision) -> Result<Option<Committed>, String> {
    if !supported(kernel, form) {
        return Ok(None);
    }
    static PARSED: OnceLock<Result<BTreeMap<Key, Committed>, String>> = OnceLock::new();
    let map = PARSED.get_or_init(|| parse(TEXT)).as_ref()?;
    let key = (
        kernel.name().to_string(),
        form.name().to_string(),
        p.name().to_string(),
    );
    map.get(&key).cloned().map(Some).ok_or_else(|| {
        format!(
            "{PATH} has no entry for {} {} {}: run `cargo run --release -p s2l2-codegen -- --write`",
            kernel.name(),
            form.name(),
            p.name()
        )
    })
}

/// The table text of computed bounds, with its header.
pub fn render(rows: &[(&KernelProgram, Precision, Bound)]) -> String {
    let mut t = String::from(
        "# The generator's rounding-error bounds (s2l2_codegen::bound::compute) of the emitted kernels:\n\
         # KERNEL FORM PRECISION boxes N (boxes evaluated), then KERNEL FORM PRECISION OUTPUT BOUND per output\n\
         # (absolute; the f64 bound exactly, as its shortest round-trip decimal), then for the perspective\n\
         # frame KERNEL FORM PRECISION scaled OUTPUT K (error <= K / |u x w| on the whole domain). Generated by\n\
         # `cargo run --release -p s2l2-codegen -- --write`, checked by `--check`; read by the emitters, the\n\
         # s2l2-macros doc comments and the Gappa scripts (no bound is computed when they run). Do not edit.\n",
    );
    for (kp, p, b) in rows {
        let head = format!("{} {} {}", kp.kernel.name(), kp.form.name(), p.name());
        t.push_str(&format!("{head} boxes {}\n", b.boxes));
        for (j, x) in b.abs.iter().enumerate() {
            t.push_str(&format!("{head} {j} {x:e}\n"));
        }
        for (j, k) in b.scaled.iter().enumerate() {
            t.push_str(&format!("{head} scaled {j} {k:e}\n"));
        }
    }
    t
}

/// Computes every entry's bound ([`entries`], [`super::cached`]) on two threads
/// and renders the table.
pub fn computed() -> Result<String, String> {
    let items = entries()?;
    let next = std::sync::atomic::AtomicUsize::new(0);
    let done = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                let Some(&(kp, p)) = items.get(i) else { break };
                let b = super::cached(kp, p);
                done.lock().unwrap_or_else(|e| e.into_inner()).push((i, b));
            });
        }
    });
    let mut done = done.into_inner().unwrap_or_else(|e| e.into_inner());
    done.sort_by_key(|(i, _)| *i);
    let mut rows = Vec::new();
    for ((kp, p), (_, b)) in items.iter().zip(done) {
        rows.push((*kp, *p, b?));
    }
    Ok(render(&rows))
}

/// What the documentation shows of an entry's bounds: the largest over the
/// outputs of the generator's bound and of the Gappa-certified one (per output the
/// claim of its Gappa script, `emit::gappa::Claimed::claim`), absolute, and the
/// ulp unit of `docs/accuracy.md`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shown {
    /// The generator's bound, largest over the outputs.
    pub generator: f64,
    /// The Gappa-certified bound, largest over the outputs.
    pub certified: f64,
    /// `ε · scale` (ε = 2⁻⁵² or 2⁻²³; scale √(5/(4π)) for ₂Y₂ₘ, else 1).
    pub unit: f64,
    /// Boxes the generator evaluated.
    pub boxes: usize,
    /// The generator's `K` of `|error| ≤ K / |u × ω|`, largest over the outputs
    /// (the perspective frame; `None` elsewhere).
    pub scaled: Option<f64>,
    /// The Gappa-certified `K` (per output the claim of its piece scripts,
    /// `emit::gappa::scaled_claimed`), largest over the outputs.
    pub scaled_certified: Option<f64>,
}

impl Shown {
    /// The entry's [`Shown`] from the committed tables (this one and Gappa's
    /// `codegen/gappa/bounds.txt`); `None` for a form without a domain.
    pub fn of(kernel: Kernel, form: Form, p: Precision) -> Result<Option<Shown>, String> {
        let Some(c) = committed(kernel, form, p)? else {
            return Ok(None);
        };
        let gappa = crate::emit::gappa::committed_entry(kernel, form, p);
        if gappa.len() != c.abs.len() {
            return Err(format!(
                "{} {} {}: {} generator bounds, {} Gappa bounds (stale tables: rerun \
                 `cargo run --release -p s2l2-codegen -- --write` and \
                 `S2L2_WRITE_GAPPA=1 cargo test --release -p s2l2-codegen --test gappa -- --include-ignored`)",
                kernel.name(),
                form.name(),
                p.name(),
                c.abs.len(),
                gappa.len()
            ));
        }
        let mut certified = 0.0;
        for (&g, own) in c.abs.iter().zip(&gappa) {
            let claim = crate::emit::gappa::Claimed::new(g, own)?;
            certified = crate::accuracy::worst(certified, claim.claim().1);
        }
        let generator = c.abs.iter().copied().fold(0.0, crate::accuracy::worst);
        Ok(Some(Shown {
            generator,
            certified,
            unit: super::model::Model::of(p).eps * crate::accuracy::scale(kernel),
            boxes: c.boxes,
            scaled: (!c.scaled.is_empty())
                .then(|| c.scaled.iter().copied().fold(0.0, crate::accuracy::worst)),
            scaled_certified: scaled_certified(kernel, form, p)?,
        }))
    }

    /// The generator's bound in ulps of the output scale.
    pub fn generator_ulps(&self) -> f64 {
        self.generator / self.unit
    }

    /// The certified bound in ulps of the output scale.
    pub fn certified_ulps(&self) -> f64 {
        self.certified / self.unit
    }

    /// The scaled bound's `K` in ulps of the output scale.
    pub fn scaled_ulps(&self) -> Option<f64> {
        self.scaled.map(|k| k / self.unit)
    }

    /// The certified `K` in ulps of the output scale.
    pub fn scaled_certified_ulps(&self) -> Option<f64> {
        self.scaled_certified.map(|k| k / self.unit)
    }
}

/// The largest claimed scaled bound of an entry (`None` without one).
fn scaled_certified(kernel: Kernel, form: Form, p: Precision) -> Result<Option<f64>, String> {
    let v = crate::verified()?;
    let kp = v
        .kernel(kernel, form)
        .ok_or_else(|| format!("no kernel program {kernel:?} {form:?}"))?;
    let c = crate::emit::gappa::scaled_claimed(kp, p)?;
    Ok((!c.is_empty()).then(|| {
        c.iter()
            .map(|x| x.claim().1)
            .fold(0.0, crate::accuracy::worst)
    }))
}

/// A bound as text with three significant digits, rounded up (`1.45e-15`).
pub fn up_sci(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let mut e = x.log10().floor() as i32;
    let mut m = (x / 10f64.powi(e - 2)).ceil() as i64;
    // Correct the float estimate: the printed value must be ≥ x.
    loop {
        if m >= 1000 {
            m = (m + 9) / 10;
            e += 1;
        }
        let text = format!("{}.{:02}e{e}", m / 100, m % 100);
        if text.parse::<f64>().is_ok_and(|v| v >= x) {
            return text;
        }
        m += 1;
    }
}

/// A bound as text with two decimals, rounded up (`10.75` for 10.741).
pub fn up_fixed(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let mut c = (x * 100.0).ceil() as i64;
    loop {
        let text = format!("{}.{:02}", c / 100, c % 100);
        if text.parse::<f64>().is_ok_and(|v| v >= x) {
            return text;
        }
        c += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounded_up_text() {
        assert_eq!(up_sci(1.4456107536668512e-15), "1.45e-15");
        assert_eq!(up_sci(1.0e-15), "1.00e-15");
        assert_eq!(up_sci(9.999e-7), "1.00e-6");
        assert_eq!(up_fixed(10.741), "10.75");
        assert_eq!(up_fixed(3.0), "3.00");
        assert_eq!(up_fixed(0.0), "0.00");
    }

    #[test]
    fn a_table_round_trips_and_bad_lines_are_refused() {
        let t = "# c\nsh2 matrix f64 boxes 1\nsh2 matrix f64 0 3.6569124259214793e-16\nsh2 matrix f64 1 0e0\n";
        let m = parse(t).unwrap();
        let e = &m[&("sh2".into(), "matrix".into(), "f64".into())];
        assert_eq!(e.boxes, 1);
        assert_eq!(e.abs, vec![3.6569124259214793e-16, 0.0]);
        assert!(parse("sh2 matrix f64 0 1e-16\n").is_err());
        assert!(parse("sh2 matrix f64 boxes 1\nsh2 matrix f64 1 1e-16\n").is_err());
        assert!(parse("sh2 matrix f64 boxes 1\nsh2 matrix f64 0 -1e-16\n").is_err());
        // The scaled lines follow the outputs, in order.
        let t = "frame perspective f64 boxes 2\nframe perspective f64 0 1e-11\n\
                 frame perspective f64 scaled 0 4e-16\n";
        let m = parse(t).unwrap();
        assert_eq!(
            m[&("frame".into(), "perspective".into(), "f64".into())].scaled,
            vec![4e-16]
        );
        assert!(
            parse("frame perspective f64 boxes 2\nframe perspective f64 scaled 1 4e-16\n").is_err()
        );
        assert!(parse(
            "frame perspective f64 boxes 2\nframe perspective f64 scaled 0 4e-16\n\
             frame perspective f64 0 1e-11\n"
        )
        .is_err());
    }

    /// The committed table parses and has every supported entry (its values are
    /// checked against the computation by `--check` and `tests/bounds.rs`).
    #[test]
    fn the_committed_table_has_every_entry() {
        let v = crate::verified().unwrap();
        for (kp, p) in entries().unwrap() {
            let c = committed(kp.kernel, kp.form, p).unwrap().unwrap();
            assert_eq!(c.abs.len(), kp.program.outputs.len(), "{}", kp.fn_name());
            // A scaled bound exactly where the domain has a separation.
            let sep = super::super::domain::of(kp).unwrap().separation.is_some();
            let want = if sep { c.abs.len() } else { 0 };
            assert_eq!(c.scaled.len(), want, "{}", kp.fn_name());
        }
        // Every kernel form is bounded (all of them are in `entries`).
        for k in Kernel::ALL {
            for &f in k.forms() {
                let kp = v.kernel(k, f).unwrap();
                assert!(matches!(
                    committed(kp.kernel, kp.form, Precision::F64),
                    Ok(Some(_))
                ));
            }
        }
    }
}
