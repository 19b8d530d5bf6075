//! Rendering of `docs/derivations.md`, `docs/errata.md` and `docs/bounds.md` with tera.

use crate::derive::{self, Form, L};
use crate::exact::Rational;
use crate::kernels::{self, Kernel, KernelProgram};
use crate::{bound, latex, Precision, Verified};
use std::collections::BTreeMap;
use std::path::Path;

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

/// A generated Markdown table of `md` as rows of `header → cell`: the first table
/// whose header has every column of `need`. Cells are trimmed.
fn table(md: &str, need: &[&str]) -> Option<Vec<BTreeMap<String, String>>> {
    let cells = |l: &str| -> Vec<String> {
        let t = l.trim().trim_start_matches('|').trim_end_matches('|');
        t.split('|').map(|c| c.trim().to_string()).collect()
    };
    let mut lines = md.lines().skip_while(|l| {
        !(l.trim_start().starts_with('|') && need.iter().all(|n| cells(l).iter().any(|c| c == n)))
    });
    let header = cells(lines.next()?);
    lines.next()?; // |---|
    Some(
        lines
            .take_while(|l| l.trim_start().starts_with('|'))
            .map(|l| header.iter().cloned().zip(cells(l)).collect())
            .collect(),
    )
}

/// The cell `col` of the row of `rows` whose `keys` columns have these values.
fn cell<'a>(
    rows: &'a [BTreeMap<String, String>],
    keys: &[(&str, &str)],
    col: &str,
) -> Option<&'a str> {
    rows.iter()
        .find(|r| {
            keys.iter()
                .all(|(k, v)| r.get(*k).map(String::as_str) == Some(*v))
        })
        .and_then(|r| r.get(col))
        .map(String::as_str)
}

fn sh2_lhs(m: i32) -> String {
    format!("\\sqrt{{\\pi}}{{}}_ 2Y_{{2,{m}}}")
}

/// The ₂Y₂ₘ polynomials of a frame form, times √π.
fn sh2_block(v: &Verified, f: Form) -> String {
    let rows: Vec<(String, Vec<latex::Term>)> = ms()
        .zip(v.forms.sh2(f))
        .map(|(m, p)| (sh2_lhs(m), latex::poly_terms(p)))
        .collect();
    latex::display(&latex::aligned(&rows, 4))
}

/// The traceless symmetric tensors `A⁽ᵐ⁾` of the matrix form.
fn tensor_block(v: &Verified) -> String {
    let rows: Vec<(String, Vec<latex::Term>)> = ms()
        .zip(&v.forms.sh2_tensors)
        .map(|(m, a)| (format!("A^{{({m})}}"), vec![(false, latex::matrix(a))]))
        .collect();
    latex::display(&latex::aligned(&rows, 1))
}

/// The Euler form of D², one block per m′.
fn wigner_euler_blocks(v: &Verified) -> String {
    let d = v.forms.wigner(Form::Euler);
    ms().map(|mp| {
        let rows: Vec<(String, Vec<latex::Term>)> = ms()
            .map(|m| {
                let p = &d[derive::idx(mp)][derive::idx(m)];
                (format!("D^2_{{{mp},{m}}}"), latex::poly_terms(p))
            })
            .collect();
        latex::display(&latex::aligned(&rows, 4))
    })
    .collect::<Vec<_>>()
    .join("\n\n")
}

/// The quaternion form of D² (Wigner's sum in `R_a`, `R_b`), one block per m′.
fn wigner_quaternion_blocks() -> String {
    ms().map(|mp| {
        let rows: Vec<(String, Vec<latex::Term>)> = ms()
            .map(|m| {
                let (root, terms) = derive::wigner_quaternion_terms(L, mp, m);
                let t: Vec<latex::Term> = terms
                    .iter()
                    .map(|(c, [p, q, r, t])| {
                        let k = latex::rational(Rational::new(c.num().abs(), c.den()));
                        let k = if k == "1" { String::new() } else { k };
                        let f = [
                            k,
                            latex::power("R_a", *p as i64),
                            latex::power("\\bar R_a", *q as i64),
                            latex::power("R_b", *r as i64),
                            latex::power("\\bar R_b", *t as i64),
                        ];
                        (c.num() < 0, latex::product(&f))
                    })
                    .collect();
                let body = format!("{} \\left({}\\right)", latex::num(&root), latex::join(&t));
                (format!("D^2_{{{mp},{m}}}"), vec![(false, body)])
            })
            .collect();
        latex::display(&latex::aligned(&rows, 1))
    })
    .collect::<Vec<_>>()
    .join("\n\n")
}

/// `q(ω)` of a direction form.
fn field_quaternion_block(f: Form) -> Option<String> {
    let q = derive::field_quaternion(f)?;
    let c: Vec<String> = q.iter().map(latex::poly).collect();
    Some(latex::display(&format!(
        "q(\\omega) = \\left({}\\right), \\qquad \\omega = (x, y, z)",
        c.join(", \\quad ")
    )))
}

/// The input domain of a bounded form, from `bound::domain`: runs of inputs with
/// the same interval, then the norm constraint.
fn domain_math(kp: &KernelProgram) -> Option<String> {
    let d = bound::domain::of(kp)?;
    let raw = kernels::input_names(kp.kernel, kp.form);
    // The matrix inputs `f00…f22` are the frame entries F_rc.
    let names: Vec<String> = raw
        .iter()
        .map(|n| match n.strip_prefix('f') {
            Some(rc) if rc.len() == 2 => latex::var_name(&format!("F{rc}")),
            _ => latex::var_name(n),
        })
        .collect();
    // Runs group indexed names of one letter (q0…q3, s0…s3), and plain names (x, y, z).
    let letters = |n: &str| {
        let l = n.trim_end_matches(|c: char| c.is_ascii_digit());
        if l.len() == n.len() {
            String::new()
        } else {
            l.to_string()
        }
    };
    let mut parts = Vec::new();
    let mut i = 0;
    while i < names.len() {
        let j = (i..names.len())
            .take_while(|&j| d.inputs[j] == d.inputs[i] && letters(&raw[j]) == letters(&raw[i]))
            .last()
            .expect("i itself");
        let run = if j - i >= 3 {
            format!("{}, \\dots, {}", names[i], names[j])
        } else {
            names[i..=j].join(", ")
        };
        // The angles' ±2²⁰ as powers of two.
        let end = |x: f64| {
            if x.abs() == bound::domain::ANGLE_LIMIT {
                format!("{}2^{{20}}", if x < 0.0 { "-" } else { "" })
            } else {
                format!("{x}")
            }
        };
        parts.push(format!(
            "{run} \\in [{}, {}]",
            end(d.inputs[i].lo),
            end(d.inputs[i].hi)
        ));
        i = j + 1;
    }
    if let Some((vars, shell)) = &d.norm {
        let sum: Vec<String> = vars.iter().map(|&k| latex::power(&names[k], 2)).collect();
        let tol = |x: f64| format!("2^{{{}}}", (x - 1.0).abs().log2());
        parts.push(format!(
            "{} \\in [1 - {}, 1 + {}]",
            sum.join(" + "),
            tol(shell.lo),
            tol(shell.hi)
        ));
    }
    if let Some((vars, lo)) = &d.floor {
        let sum: Vec<String> = vars.iter().map(|&k| latex::power(&names[k], 2)).collect();
        parts.push(format!("{} \\geq 2^{{{}}}", sum.join(" + "), lo.log2()));
    }
    if let Some((_, range)) = &d.separation {
        parts.push(format!(
            "|u \\times \\omega|^2 \\geq 2^{{{}}}",
            range.lo.log2()
        ));
    }
    Some(format!("${}$", parts.join(", \\quad ")))
}

/// The perspective frame's bound at every point, `K / |u × ω|` (the table's
/// scaled lines; empty for the other forms).
fn scaled_note(k: Kernel, f: Form) -> Result<String, String> {
    let k_of = |p: Precision| -> Result<Option<(String, String)>, String> {
        let up = bound::table::up_fixed;
        Ok(bound::table::Shown::of(k, f, p)?
            .and_then(|s| s.scaled_ulps().zip(s.scaled_certified_ulps()))
            .map(|(g, c)| (up(g), up(c))))
    };
    Ok(match (k_of(Precision::F64)?, k_of(Precision::F32)?) {
        (Some((a, ac)), Some((b, bc))) => format!(
            " At every point of the domain the error is also at most $K / |u \\times \\omega|$ \
             with $K$ = {a} ulps (f64), {b} ulps (f32) (the generator's, per power of two of \
             $|u \\times \\omega|^2$), {ac} and {bc} ulps certified by Gappa \
             ([`docs/bounds.md`](bounds.md))."
        ),
        _ => String::new(),
    })
}

/// What the angle forms' bounds take of `sin_cos` (`bound::model`).
fn sin_cos_note() -> String {
    format!(
        " Each `sin_cos` result is taken within {} ulp (f32: proved by the exhaustive test) or {} \
         ulp (f64: assumed; `tests/sincos.rs` measures it) of its exact value ([`docs/bounds.md`](bounds.md)).",
        bound::model::sin_cos_ulps(Precision::F32),
        bound::model::sin_cos_ulps(Precision::F64)
    )
}

/// Why a form has no proved bound (the forms outside `bound::supported`).
fn not_bounded(k: Kernel, f: Form) -> String {
    format!(
        "Not bounded: {}.",
        bound::unbounded_reason(k, f).unwrap_or("no domain")
    )
}

/// The derivation of one kernel program, as Markdown with display math.
fn derivation(v: &Verified, kp: &KernelProgram) -> String {
    let f = kp.form;
    let sh2_of = |f: Form| {
        if Form::ALL.contains(&f) {
            format!(
                "${{}}_ 2Y_{{2m}}(F)$ is the {} form of [`sh2_{}`](#sh2_{})",
                f.name(),
                f.name(),
                f.name()
            )
        } else {
            "${}_ 2Y_{2m}$ is the quaternion form of [`sh2_quaternion`](#sh2_quaternion) at \
             $q(\\omega)$ below, divided by $(q \\cdot q)^2$ (any non-zero $q$ means the rotation \
             $q/\\lvert q\\rvert$)"
                .to_string()
        }
    };
    let field = field_quaternion_block(f)
        .map(|b| {
            format!(
                "\n\nThe field's quaternion (`derive::field_quaternion`; the `field.*` proofs \
                 show $R(q/\\lvert q\\rvert)$ is the field's frame):\n\n{b}"
            )
        })
        .unwrap_or_default();
    match kp.kernel {
        Kernel::Sh2 => {
            let mut s = format!("Times $\\sqrt{{\\pi}}$:\n\n{}", sh2_block(v, f));
            if f == Form::Matrix {
                s.push_str("\n\nwith $w_j = F_{j0} + i F_{j1}$ and ");
                s.push_str(
                    "$\\sqrt{\\pi}{}_ 2Y_{2m} = \\sum_{jk} A_{jk}^{(m)} w_j w_k$, the tensors \
                     (rows $j$, columns $k$):\n\n",
                );
                s.push_str(&tensor_block(v));
            }
            s
        }
        Kernel::WignerD2 => match f {
            Form::Euler => format!(
                "In $C, S, u, v$ ($D = u^{{-m'}} d^2_{{m'm}}(\\theta) v^{{-m}}$), one block \
                 per $m'$:\n\n{}",
                wigner_euler_blocks(v)
            ),
            Form::Quaternion => format!(
                "Wigner's sum in $R_a = q_0 + i q_3$, $R_b = q_2 + i q_1$: \
                 $D^2_{{m'm}} = \\sqrt{{N}} \\sum_k c_k R_a^{{p}} \\bar R_a^{{q}} R_b^{{r}} \
                 \\bar R_b^{{t}}$, one block per $m'$ (the emitted program divides by \
                 $(q \\cdot q)^2$):\n\n{}",
                wigner_quaternion_blocks()
            ),
            _ => {
                let mt: usize = v
                    .forms
                    .wigner(Form::Matrix)
                    .iter()
                    .flatten()
                    .map(|p| p.n_terms())
                    .sum();
                format!(
                    "From the tensors $A^{{(m)}}$ of [`sh2_matrix`](#sh2_matrix):\n\n{}\n\n\
                     which expands to {mt} terms over the 25 entries, quadratic in the $F_{{rc}}$.",
                    latex::display(
                        "D^2_{m'm}(R) = \\langle T_{m'}, R T_m R^{\\top} \\rangle = \
                         \\sum_{ijab} \\overline{(T_{m'})_ {ij}} (T_m)_ {ab} R_{ia} R_{jb}, \
                         \\qquad T_m = \\frac{4}{\\sqrt{5}} A^{(m)}"
                    )
                )
            }
        },
        Kernel::Encode => format!(
            "Eq. (8), $m = -2, \\dots, 2$:\n\n{}\n\nwhere {}.{field}",
            latex::display(
                "r_0 = s_0, \\qquad r_{2m+5} + i r_{2m+6} = \\sqrt{\\frac{4\\pi}{5}} \
                 \\overline{{}_ 2Y_{2m}(F)} (s_1 + i s_2), \\qquad r_{11} = s_3"
            ),
            sh2_of(f)
        ),
        Kernel::Decode => format!(
            "Eq. (9):\n\n{}\n\nwhere {}.{field}",
            latex::display(
                "s_0 = r_0, \\qquad s_1 + i s_2 = \\sqrt{\\frac{4\\pi}{5}} \\sum_{m=-2}^{2} \
                 {}_ 2Y_{2m}(F) (r_{2m+5} + i r_{2m+6}), \\qquad s_3 = r_{11}"
            ),
            sh2_of(f)
        ),
        Kernel::Frame => match derive::field_frame_times_denominator(f) {
            Some((d, cols)) => {
                let rows: Vec<String> = (0..3)
                    .map(|r| {
                        (0..3)
                            .map(|c| latex::poly(&cols[c][r]))
                            .collect::<Vec<_>>()
                            .join(" & ")
                    })
                    .collect();
                format!(
                    "The frame $F = (\\hat{{x}}, \\hat{{y}}, \\hat{{\\omega}})$ is \
                     $R(q(\\omega))/(q \\cdot q)$ with $\\hat{{\\omega}} = \\omega$ (the input); \
                     the field's definition (Eqs. 1c, 36), cleared of its denominator $d = {}$:\n\n{}{field}",
                    latex::poly(&d),
                    latex::display(&format!(
                        "d F(\\omega) = \\begin{{pmatrix}} {} \\end{{pmatrix}}",
                        rows.join(" \\\\ ")
                    ))
                )
            }
            None => {
                let m = match f {
                    Form::ThetaPhiField => {
                        "\\rho = \\sqrt{x^{2} + y^{2}}, \\qquad \\hat{x} = \\left(\\frac{z x}{\\rho}, \
                         \\frac{z y}{\\rho}, -\\rho\\right), \\qquad \\hat{y} = \
                         \\left(-\\frac{y}{\\rho}, \\frac{x}{\\rho}, 0\\right)"
                    }
                    Form::PhiThetaField => {
                        "(\\hat{x}, \\hat{y})_ {\\varphi\\theta} = (\\hat{y}, -\\hat{x})_ {\\theta\\varphi}"
                    }
                    _ => {
                        "c = u \\times \\omega, \\qquad \\hat{x} = \\frac{c}{\\sqrt{c \\cdot c}}, \
                         \\qquad \\hat{y} = \\omega \\times \\hat{x}"
                    }
                };
                let eq = match f {
                    Form::ThetaPhiField => "Eq. 1a",
                    Form::PhiThetaField => "Eq. 1b, from the θφ frame",
                    _ => "Eq. 33, $u$ the up vector",
                };
                format!(
                    "The frame through one square root ({eq}), with $\\hat{{\\omega}} = \\omega$ \
                     (the input):\n\n{}",
                    latex::display(m)
                )
            }
        },
    }
}

/// `docs/derivations.md`; the proved bounds and measured errors are read from
/// `root/docs/gappa.md` and `root/docs/accuracy.md` (generated and stale-checked
/// by the Gappa and oracle tests), so that `--check` does not recompute them.
pub fn derivations(v: &Verified, root: &Path) -> Result<String, String> {
    let read =
        |rel: &str| std::fs::read_to_string(root.join(rel)).map_err(|e| format!("{rel}: {e}"));
    let (gappa, accuracy) = (read("docs/gappa.md")?, read("docs/accuracy.md")?);
    let gen_col = "generator (ulps)";
    let cert_col = "certified (ulps)";
    let bounds = table(&gappa, &["kernel", "form", "precision", gen_col, cert_col])
        .ok_or("docs/gappa.md: no table of generator and certified bounds")?;
    let measured = table(&accuracy, &["kernel", "form", "f64 raw", "f32 raw"])
        .ok_or("docs/accuracy.md: no table of raw f64 and f32 maxima")?;
    let mut ctx = tera::Context::new();
    let proofs: Vec<Row> = v
        .proofs
        .iter()
        .map(|p| {
            row(&[
                ("id", p.id.clone()),
                ("equation", p.equation.clone()),
                ("statement", p.statement.replace('|', "\\|")),
                ("method", p.method.replace('|', "\\|")),
                ("terms", p.terms.to_string()),
                ("result", result(p).to_string()),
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
    let mut families: Vec<BTreeMap<&str, tera::Value>> = Vec::new();
    for k in Kernel::ALL {
        let mut sections = Vec::new();
        for &f in k.forms() {
            let kp = v
                .kernel(k, f)
                .ok_or_else(|| format!("no kernel program {k:?} {f:?}"))?;
            let name = kp.fn_name();
            let proof = v
                .proofs
                .iter()
                .find(|p| p.id == format!("kernel.{name}"))
                .ok_or_else(|| format!("no proof kernel.{name}"))?;
            let prefix = match k {
                Kernel::Sh2 => Some("sh2."),
                Kernel::WignerD2 => Some("wigner."),
                _ => None,
            };
            let related: Vec<String> = v
                .proofs
                .iter()
                .filter(|p| {
                    let of_form = p.id.contains(f.name());
                    (of_form && prefix.is_some_and(|x| p.id.starts_with(x)))
                        || (of_form && p.id.starts_with("field.") && Form::FIELDS.contains(&f))
                })
                .map(|p| format!("`{}` ({} terms, {})", p.id, p.terms, result(p)))
                .collect();
            let keys = [("kernel", k.name()), ("form", f.name())];
            let meas = |col: &str| {
                cell(&measured, &keys, col)
                    .map(str::to_string)
                    .ok_or_else(|| format!("docs/accuracy.md: no {col} of {name}"))
            };
            // (generator, certified) of a precision, from docs/gappa.md.
            let lookup = |p: Precision| {
                let keys = [keys[0], keys[1], ("precision", p.name())];
                Some((
                    cell(&bounds, &keys, gen_col)?,
                    cell(&bounds, &keys, cert_col)?,
                ))
            };
            let bound_of = |p: Precision| match (bound::supported(k, f), lookup(p)) {
                (true, Some((g, c))) => Ok(format!(
                    "{} {g} ulps (generator), {c} ulps certified by Gappa",
                    p.name()
                )),
                (false, None) => Ok(String::new()),
                _ => Err(format!(
                    "docs/gappa.md and bound::supported disagree on {name} {}",
                    p.name()
                )),
            };
            let short = |p: Precision| {
                lookup(p).map_or("not bounded".to_string(), |(g, c)| format!("{g} ({c})"))
            };
            let c = kp.program.op_counts();
            sections.push(row(&[
                ("name", name.clone()),
                ("form", f.name().to_string()),
                ("derivation", derivation(v, kp)),
                ("statement", proof.statement.clone()),
                ("proof_terms", proof.terms.to_string()),
                ("proof_result", result(proof).to_string()),
                ("related", related.join("; ")),
                ("add", c.add.to_string()),
                ("mul", c.mul.to_string()),
                ("neg", c.neg.to_string()),
                ("div", c.div.to_string()),
                ("sqrt", c.sqrt.to_string()),
                ("sincos", c.sincos.to_string()),
                (
                    "bound",
                    match [bound_of(Precision::F64)?, bound_of(Precision::F32)?] {
                        [a, b] if a.is_empty() && b.is_empty() => not_bounded(k, f),
                        [a, b] => format!(
                            "Over the domain {}: {a}; {b}.{}{}",
                            domain_math(kp).unwrap_or_default(),
                            if bound::domain::uses_sin_cos(f) {
                                sin_cos_note()
                            } else {
                                String::new()
                            },
                            scaled_note(k, f)?
                        ),
                    },
                ),
                ("short_f64", short(Precision::F64)),
                ("short_f32", short(Precision::F32)),
                ("measured_f64", meas("f64 raw")?),
                ("measured_f32", meas("f32 raw")?),
            ]));
        }
        let mut o = BTreeMap::new();
        o.insert("kernel", tera::Value::String(k.name().to_string()));
        o.insert(
            "title",
            tera::Value::String(
                match k {
                    Kernel::Sh2 => "₂Y₂ₘ",
                    Kernel::WignerD2 => "D²",
                    Kernel::Encode => "S2L2 encode",
                    Kernel::Decode => "S2L2 decode",
                    Kernel::Frame => "Frame fields",
                }
                .to_string(),
            ),
        );
        o.insert("sections", tera::to_value(sections).expect("sections"));
        families.push(o);
    }
    ctx.insert("families", &families);
    render(include_str!("../templates/derivations.md.tera"), &ctx)
}

fn result(p: &crate::proofs::Proof) -> &'static str {
    match (p.holds, p.expected) {
        (true, true) => "proved",
        (false, false) => "printed formula does not hold (erratum)",
        (true, false) => "UNEXPECTEDLY HOLDS",
        (false, true) => "FAILED",
    }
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
    use crate::bound::model::Model;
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
    ctx.insert("angle_evals", &bound::ANGLE_LIMITS.evals);
    ctx.insert("axis_evals", &bound::AXIS_LIMITS.evals);
    ctx.insert("axis_depth", &bound::AXIS_LIMITS.depth);
    ctx.insert("floor", &format!("2^{}", bound::domain::AXIS_FLOOR.log2()));
    ctx.insert("trig32", &bound::model::sin_cos_ulps(Precision::F32));
    ctx.insert("trig64", &bound::model::sin_cos_ulps(Precision::F64));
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
                // The frame part of the text: the Stokes/S2L2 inputs' part is said once.
                let text = d.text.split("; s in ").next().unwrap_or_default();
                let text = text.split("; r in ").next().unwrap_or_default().to_string();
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
    // The perspective frame's K of |error| ≤ K / |u × ω| (ulps), per precision:
    // the generator's and the Gappa-certified one.
    for (key, p) in [("scaled64", Precision::F64), ("scaled32", Precision::F32)] {
        let s = bound::table::Shown::of(Kernel::Frame, Form::Perspective, p)?
            .ok_or("the perspective frame has no bound")?;
        let (k, c) = s
            .scaled_ulps()
            .zip(s.scaled_certified_ulps())
            .ok_or("the perspective frame has no scaled bound")?;
        ctx.insert(key, &bound::table::up_fixed(k));
        ctx.insert(format!("{key}_certified"), &bound::table::up_fixed(c));
    }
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

/// The generated documentation files, relative to the workspace root `root`.
pub fn generated_files(v: &Verified, root: &Path) -> Result<Vec<(&'static str, String)>, String> {
    Ok(vec![
        ("docs/derivations.md", derivations(v, root)?),
        ("docs/errata.md", errata(v)?),
        ("docs/bounds.md", bounds(v)?),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The page's math is well formed (`latex::check_markdown`), and every kernel
    /// has its section with the four parts of its chain.
    #[test]
    fn derivations_math_is_well_formed_and_every_chain_is_there() {
        let v = crate::verified().unwrap();
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let md = derivations(v, &root).unwrap();
        latex::check_markdown(&md).unwrap();
        let sections: Vec<&str> = md.split("\n### `").skip(1).collect();
        assert_eq!(sections.len(), v.kernels.len());
        for s in sections {
            for part in [
                "**Derivation.** ",
                "**Exact proof.** `kernel.",
                "**Proved rounding bound.** ",
                "**Measured error.** f64 ",
            ] {
                assert!(s.contains(part), "{part} missing in {}", &s[..40]);
            }
        }
    }
}
