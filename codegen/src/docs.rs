//! Rendering of `docs/derivations.md`, `docs/errata.md` and `docs/bounds.md` with tera.

use crate::derive::{self, Form, L};
use crate::kernels::Kernel;
use crate::Verified;
use std::collections::BTreeMap;

type Row = BTreeMap<&'static str, String>;

fn row(pairs: &[(&'static str, String)]) -> Row {
    pairs.iter().cloned().collect()
}

fn ms() -> impl Iterator<Item = i32> {
    -L..=L
}

fn render(template: &str, ctx: &tera::Context) -> Result<String, String> {
    tera::Tera::one_off(template, ctx, false).map_err(|e| format!("tera: {e:?}"))
}

/// `docs/derivations.md`.
pub fn derivations(v: &Verified) -> Result<String, String> {
    let mut ctx = tera::Context::new();
    let sh2: Vec<BTreeMap<&str, tera::Value>> = Form::ALL
        .iter()
        .map(|&f| {
            let rows: Vec<Row> = ms()
                .zip(v.forms.sh2(f))
                .map(|(m, p)| row(&[("m", m.to_string()), ("poly", p.to_string())]))
                .collect();
            let mut o = BTreeMap::new();
            o.insert("form", tera::Value::String(f.name().to_string()));
            o.insert("rows", tera::to_value(rows).expect("rows"));
            o
        })
        .collect();
    ctx.insert("sh2", &sh2);
    let tensors: Vec<Row> = ms()
        .zip(&v.forms.sh2_tensors)
        .map(|(m, a)| {
            let rows: Vec<String> = a
                .iter()
                .map(|r| {
                    format!(
                        "[{}]",
                        r.iter()
                            .map(|x| x.to_string())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                })
                .collect();
            row(&[("m", m.to_string()), ("a", rows.join("; "))])
        })
        .collect();
    ctx.insert("tensors", &tensors);
    let mut we = Vec::new();
    let mut wq = Vec::new();
    for mp in ms() {
        for m in ms() {
            let e = &v.forms.wigner(Form::Euler)[derive::idx(mp)][derive::idx(m)];
            we.push(row(&[
                ("mp", mp.to_string()),
                ("m", m.to_string()),
                ("poly", e.to_string()),
            ]));
            let (root, terms) = derive::wigner_quaternion_terms(L, mp, m);
            let t: Vec<String> = terms.iter().map(|(c, e)| format!("`{c} {e:?}`")).collect();
            wq.push(row(&[
                ("mp", mp.to_string()),
                ("m", m.to_string()),
                ("root", root.to_string()),
                ("terms", t.join(", ")),
            ]));
        }
    }
    ctx.insert("wigner_euler", &we);
    ctx.insert("wigner_quat", &wq);
    let mt: usize = v
        .forms
        .wigner(Form::Matrix)
        .iter()
        .flatten()
        .map(|p| p.n_terms())
        .sum();
    ctx.insert("wigner_matrix_terms", &mt);
    let proofs: Vec<Row> = v
        .proofs
        .iter()
        .map(|p| {
            let result = match (p.holds, p.expected) {
                (true, true) => "proved",
                (false, false) => "printed formula does not hold (erratum)",
                (true, false) => "UNEXPECTEDLY HOLDS",
                (false, true) => "FAILED",
            };
            row(&[
                ("id", p.id.clone()),
                ("equation", p.equation.clone()),
                ("statement", p.statement.replace('|', "\\|")),
                ("method", p.method.replace('|', "\\|")),
                ("terms", p.terms.to_string()),
                ("result", result.to_string()),
            ])
        })
        .collect();
    ctx.insert("proofs", &proofs);
    ctx.insert(
        "n_proved",
        &v.proofs.iter().filter(|p| p.holds && p.expected).count(),
    );
    ctx.insert(
        "n_printed_wrong",
        &v.proofs.iter().filter(|p| !p.expected && !p.holds).count(),
    );
    let kernels: Vec<Row> = Kernel::ALL
        .iter()
        .flat_map(|&k| k.forms().iter().map(move |&f| (k, f)))
        .filter_map(|(k, f)| v.kernel(k, f))
        .map(|kp| {
            let c = kp.program.op_counts();
            row(&[
                ("name", kp.fn_name()),
                ("add", c.add.to_string()),
                ("mul", c.mul.to_string()),
                ("neg", c.neg.to_string()),
                ("div", c.div.to_string()),
                ("sincos", c.sincos.to_string()),
            ])
        })
        .collect();
    ctx.insert("kernels", &kernels);
    render(include_str!("../templates/derivations.md.tera"), &ctx)
}

/// `docs/errata.md`.
pub fn errata(v: &Verified) -> Result<String, String> {
    let mut ctx = tera::Context::new();
    for (key, id) in [
        ("eq7", "printed.eq7"),
        ("eq23", "printed.eq23"),
        ("eq26", "printed.eq26"),
        ("eq27", "printed.eq27"),
        ("eq31", "printed.eq31"),
        ("eq32", "printed.eq32"),
    ] {
        let p = v
            .proofs
            .iter()
            .find(|p| p.id == id)
            .ok_or_else(|| format!("no check {id}"))?;
        ctx.insert(
            key,
            if p.holds {
                "printed form holds (not an erratum)"
            } else {
                "printed form disproved"
            },
        );
    }
    render(include_str!("../templates/errata.md.tera"), &ctx)
}

/// `docs/bounds.md`: the bounds' model, domains, assumptions and limits, with the
/// model's constants, the analysis's limits, the domains and the counts read from
/// the code and the committed tables (nothing is computed).
pub fn bounds(v: &Verified) -> Result<String, String> {
    use crate::bound::{self, model::Model};
    use crate::Precision;
    let mut ctx = tera::Context::new();
    let pow2 = |x: f64| format!("2^{}", x.log2().round() as i32);
    ctx.insert("u64", &pow2(Model::of(Precision::F64).u));
    ctx.insert("u32", &pow2(Model::of(Precision::F32).u));
    ctx.insert("eta64", &pow2(Model::of(Precision::F64).eta));
    ctx.insert("eta32", &pow2(Model::of(Precision::F32).eta));
    ctx.insert("norm_tol", &pow2(bound::domain::NORM_TOL));
    ctx.insert("tie", &format!("{}", 1.0 + bound::LIMITS.tol));
    ctx.insert("depth", &bound::LIMITS.depth);
    ctx.insert("evals", &bound::LIMITS.evals);
    let entries = bound::entries()?;
    ctx.insert("n_entries", &entries.len());
    let (mut bounded, mut domains, mut unbounded): (Vec<&str>, Vec<Row>, Vec<(String, &str)>) =
        Default::default();
    for f in Form::ALL
        .into_iter()
        .chain(Form::FIELDS)
        .chain(Form::SQRT_FIELDS)
    {
        let kp = Kernel::ALL
            .iter()
            .find_map(|&k| v.kernel(k, f))
            .ok_or_else(|| format!("no kernel in the form {}", f.name()))?;
        match bound::domain::of(kp) {
            Some(d) => {
                bounded.push(f.name());
                // The frame part of the text: the kernel inputs' part is said once.
                let text = d.text.split(';').next().unwrap_or_default().to_string();
                domains.push(row(&[("form", f.name().to_string()), ("text", text)]));
            }
            None => {
                let why = bound::unbounded_reason(kp.kernel, f).unwrap_or_default();
                match unbounded.iter_mut().find(|(_, w)| *w == why) {
                    Some((forms, _)) => forms.push_str(&format!(", `{}`", f.name())),
                    None => unbounded.push((format!("`{}`", f.name()), why)),
                }
            }
        }
    }
    ctx.insert(
        "bounded_forms",
        &bounded
            .iter()
            .map(|f| format!("`{f}`"))
            .collect::<Vec<_>>()
            .join(", "),
    );
    ctx.insert("domains", &domains);
    for (key, k) in [
        ("encode_extra", Kernel::Encode),
        ("decode_extra", Kernel::Decode),
    ] {
        let d = v
            .kernel(k, Form::Matrix)
            .and_then(bound::domain::of)
            .ok_or("no encode/decode matrix domain")?;
        let extra = d.text.split_once("; ").map(|(_, e)| e.to_string());
        ctx.insert(
            key,
            &extra.ok_or("an encode/decode domain without its vector")?,
        );
    }
    let unbounded: Vec<Row> = unbounded
        .into_iter()
        .map(|(forms, why)| row(&[("forms", forms), ("why", why.to_string())]))
        .collect();
    ctx.insert("unbounded", &unbounded);
    let (mut ours, mut all) = (0, 0);
    for (kp, p) in &entries {
        let c = crate::emit::gappa::claimed(kp, *p)?;
        ours += c.iter().filter(|x| x.claims_generator()).count();
        all += c.len();
    }
    ctx.insert("n_generator_claims", &ours);
    ctx.insert("n_outputs", &all);
    render(include_str!("../templates/bounds.md.tera"), &ctx)
}

/// The generated documentation files, relative to the workspace root.
pub fn generated_files(v: &Verified) -> Result<Vec<(&'static str, String)>, String> {
    Ok(vec![
        ("docs/derivations.md", derivations(v)?),
        ("docs/errata.md", errata(v)?),
        ("docs/bounds.md", bounds(v)?),
    ])
}
