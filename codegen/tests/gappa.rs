//! Gappa certificates of the emitted kernels' rounding error (`s2l2 emit --lang
//! gappa`): every supported kernel × form × precision is emitted with its claimed
//! bounds (the generator's, `s2l2_codegen::bound`, as committed in
//! `codegen/bounds/generator.txt`, where Gappa's own committed best
//! bound in `codegen/gappa/bounds.txt` is not larger, else Gappa's) and Gappa must
//! prove every claim (exit 0); a claim below the measured error (half of
//! `docs/accuracy.md`'s measured maximum, for every output) must be refused;
//! `docs/gappa.md` is regenerated from the bounds and `docs/accuracy.md` and must
//! match the committed file.
//!
//! `S2L2_WRITE_GAPPA=1 cargo test --release -p s2l2-codegen --test gappa -- --include-ignored` reruns
//! Gappa with `in ?` (its own best bound), rewrites the bounds and the page.
//! A missing `gappa` fails under CI and skips elsewhere (`ci::require`).

mod ci;

use s2l2_codegen::bound::model::sin_cos_ulps;
use s2l2_codegen::emit::gappa::{self, Claim};
use s2l2_codegen::emit::{self, Lang};
use s2l2_codegen::kernels::KernelProgram;
use s2l2_codegen::{accuracy, Kernel, Precision};
use std::io::Write as _;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Instant;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn have_gappa() -> bool {
    ci::require(
        Command::new("gappa").arg("--version").output().is_ok(),
        "gappa",
        "the Gappa certificates are not checked",
    )
}

/// The supported entries, in table order, each in f64 then f32.
fn entries() -> Vec<(&'static KernelProgram, Precision)> {
    s2l2_codegen::bound::entries().unwrap()
}

/// Gappa's warning for a rewriting hint (`a -> b`) whose sides it cannot show
/// equal as polynomials: it still uses the hint, so the proof would rest on an
/// unchecked claim.
const UNCHECKED_HINT: &str = "are not trivially equal";

/// Runs Gappa on a script: (success, stdout + stderr, seconds). Success is exit 0
/// with every rewriting hint checked by Gappa ([`UNCHECKED_HINT`]).
fn run_gappa(script: &str) -> (bool, String, f64) {
    let t = Instant::now();
    let mut child = Command::new("gappa")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("gappa");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(script.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let ok = out.status.success() && !text.contains(UNCHECKED_HINT);
    (ok, text, t.elapsed().as_secs_f64())
}

/// Runs `f` on every item with two worker threads, results in item order.
fn parallel<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                if i >= items.len() {
                    break;
                }
                let r = f(&items[i]);
                results.lock().unwrap().push((i, r));
            });
        }
    });
    let mut r = results.into_inner().unwrap();
    r.sort_by_key(|(i, _)| *i);
    r.into_iter().map(|(_, r)| r).collect()
}

fn emitted(kp: &KernelProgram, p: Precision) -> String {
    emit::emit(Lang::Gappa, &[(kp.kernel, vec![kp.form])], p).unwrap()
}

/// ε = 2⁻⁵² / 2⁻²³ times the output scale (√(5/(4π)) for ₂Y₂ₘ, else 1): the ulp
/// unit of `docs/accuracy.md`.
fn ulp(kp: &KernelProgram, p: Precision) -> f64 {
    let eps = match p {
        Precision::F64 => f64::EPSILON,
        Precision::F32 => f32::EPSILON as f64,
    };
    let scale = match kp.kernel {
        Kernel::Sh2 => (5.0 / (4.0 * std::f64::consts::PI)).sqrt(),
        _ => 1.0,
    };
    eps * scale
}

/// The measured maximum (ulps, raw kernel) of an entry in `docs/accuracy.md`.
fn measured(accuracy: &str, kp: &KernelProgram, p: Precision) -> f64 {
    for line in accuracy.lines() {
        let c: Vec<&str> = line.split('|').map(|s| s.trim()).collect();
        // | kernel | form | rows | f64 budget | f64 raw | f64 batch | f32 budget | f32 raw | …
        if c.len() > 9 && c[1] == kp.kernel.name() && c[2] == kp.form.name() {
            let col = match p {
                Precision::F64 => c[5],
                Precision::F32 => c[8],
            };
            return col.parse().unwrap();
        }
    }
    panic!("docs/accuracy.md has no row for {}", kp.fn_name());
}

/// `docs/gappa.md` from the generator's bounds, the committed Gappa bounds and
/// the measured maxima.
fn page() -> Result<String, String> {
    let accuracy = std::fs::read_to_string(root().join("docs/accuracy.md")).unwrap();
    let mut s = String::from(
        "# Proved rounding-error bounds, certified by Gappa\n\n\
         Generated by `S2L2_WRITE_GAPPA=1 cargo test --release -p s2l2-codegen --test gappa -- --include-ignored` \
         (do not edit by hand; the same test without the variable fails when this page is stale, \
         and proves every claimed bound with Gappa).\n\n\
         **What is bounded.** For each emitted kernel, per output `j`, `|y_j − Y_j|` over the \
         domain below, where `y` is the emitted straight-line program with every + − × ÷ √ \
         rounded to nearest-even in the precision (no FMA contraction; negation exact; constants \
         as their emitted rounded values) and `Y` is the same program in real arithmetic on the \
         exact constants, which the kernel proofs show equal to the exact kernel. The inputs \
         are taken as given (numbers of the precision): the error of rounding a real input is \
         not included.\n\n\
         **Model.** Round to nearest: `|RN(x) − x| ≤ u·2^⌊log₂ m⌋` for `|x| ≤ m` (`u·m/2` when \
         `m` is a power of two), `u = 2⁻⁵³` (f64) or `2⁻²⁴` (f32); a product or quotient below \
         the normal range has absolute error ≤ η (2⁻¹⁰⁷⁴ taken for f64, 2⁻¹⁵⁰ for f32); sums \
         below it are exact; no overflow (refused where it could happen). Constants' own \
         rounding `|c − k|` is computed from exact decimals.\n\n\
         **Generator bound** (`s2l2_codegen::bound`): a forward error analysis of exactly the \
         emitted operation order — an interval enclosure of every exact and rounded intermediate \
         value and a bound of their distance, propagated operation by operation (products by \
         exact powers of two, doublings and Sterbenz differences have no rounding error) — on a \
         grid of boxes covering the domain (q in 8⁴ parts, ω in 16 × 16 × 8; \
         `bound::domain`), each contracted to the norm constraint and bisected adaptively \
         (`bound::refine`) while an output's bound exceeds LIMIT_TOL times the largest bound \
         at a single point, up to LIMIT_DEPTH bisections of a grid box and LIMIT_EVALS boxes \
         (ANGLE_EVALS for the angle forms; `boxes`: evaluated); the bound is the largest over the final boxes, which cover the \
         domain. The bounds are committed in `codegen/bounds/generator.txt` (written by \
         `cargo run --release -p s2l2-codegen -- --write`, checked by `--check`), which this page, \
         the scripts' claims and every doc comment read. Bound arithmetic: outward-rounded f64 (every end and bound moved outward \
         where rounding went inward), not exact rationals (`i128` rationals overflow within a \
         few products of 53-bit numbers).\n\n\
         **Gappa certificate.** `s2l2 emit --lang gappa` writes each kernel as a Gappa script \
         (the rounded program, the exact program on 36-digit enclosures of the constants, the \
         domain, the claimed bounds); CI runs Gappa on every script \
         (`cargo test --release -p s2l2-codegen --test gappa -- --include-ignored`) and fails unless every claim is \
         proved; a claim of half the measured maximum is refused. Each output claims the \
         generator's bound where Gappa's own best bound (`in ?`, committed in \
         `codegen/gappa/bounds.txt`, rewritten by the command above) plus a margin of 2⁻⁵ \
         (Gappa is not deterministic where it stops at its iteration limit: 0.9% apart between \
         runs, measured once) is not larger; where Gappa's analysis (one box, no subdivision, \
         no use of the norm constraint beyond q·q itself) is looser, the claim is Gappa's own \
         bound plus the margin, and the generator's is not certified by Gappa.\n\n\
         **Domains** (`s2l2_codegen::bound::domain`): quaternion q ∈ [−1, 1]⁴ with \
         q·q ∈ [1 − 2⁻¹⁰, 1 + 2⁻¹⁰]; frame-matrix entries in [−1, 1] (orthonormality not \
         assumed); directions ω ∈ [−1, 1]² × [0, 1] (upper) or × [−1, 0] (Duff's lower branch) \
         with ω·ω ∈ [1 − 2⁻¹⁰, 1 + 2⁻¹⁰] (the runtime accepts 1e-12 in f64, 1e-6 in f32); \
         angles (theta_phi, euler) in [−2²⁰, 2²⁰], with `sin_cos` within SINCOS32 ulp (f32, \
         proved by the exhaustive test) or SINCOS64 ulp (f64, assumed) of the exact values: in \
         the scripts each `sin`/`cos` result is a free variable within that error of an exact \
         value in [−1, 1] (Gappa has no `sin`; the generator's boxes cover a period of each \
         angle instead); Stokes s ∈ [−1, 1]⁴, S2L2 r ∈ [−1, 1]¹². Outside the domain the \
         totality policy of the kernels holds, unbounded here. The frame fields through \
         √(x² + y²) (theta_phi_field, phi_theta_field) on the unit sphere within the tolerance \
         and x² + y² ≥ 2⁻³⁰ (2⁻¹⁵ from the poles; their scripts split x² + y² at every power of \
         two, AXIS_EVALS evaluations and AXIS_DEPTH bisections for the generator); the geodesic \
         lower branch likewise (ω in the lower half-sphere box, x² + y² ≥ 2⁻³⁰: 2⁻¹⁵ from the \
         south pole, where its quaternion vanishes), its scripts splitting x² + y² at every \
         power of two nested with z in 8 parts, and stating its divisor \
         q·q = s² + s(1 − z)² = s·(s + (1 − z)²), s = x² + y², as a rewriting hint that the \
         generator finds by exact polynomial division and Gappa checks as an identity (the \
         certification fails on a hint Gappa cannot check). The perspective frame: ω on the unit \
         sphere within the tolerance, u ∈ [−1, 1]³ with |u × ω|² ≥ 2⁻³⁰ (singular where u ∥ ω), \
         its scripts splitting |u × ω|² at every power of two, and the generator analyzing each \
         such piece on its own; its bound is attained at the floor and falls as 1/|u × ω| \
         ([`docs/bounds.md`](bounds.md)).\n\n\
         **Units**: ulps of the output scale as in `docs/accuracy.md` (ε = 2⁻⁵² or 2⁻²³ times \
         √(5/(4π)) for ₂Y₂ₘ, 1 otherwise), the largest over the outputs, bounds rounded up. \
         `generator`: the \
         generator's bound; `Gappa`: Gappa's own best bound; `certified`: what Gappa proves \
         (per output the claimed bound); `claims`: outputs whose claim is the generator's \
         bound; `measured`: docs/accuracy.md's raw maximum against the 50-digit oracle (its \
         rows, not the whole domain). `codegen/tests/bounds.rs` checks measured ≤ generator \
         bound on every oracle row.\n\n\
         | kernel | form | precision | boxes | generator (ulps) | Gappa (ulps) | certified (ulps) | claims | measured (ulps) | generator / measured | Gappa / measured |\n\
         |---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let l = s2l2_codegen::bound::LIMITS;
    s = s
        .replace("LIMIT_TOL", &format!("{}", 1.0 + l.tol))
        .replace("LIMIT_DEPTH", &l.depth.to_string())
        .replace("LIMIT_EVALS", &l.evals.to_string())
        .replace(
            "ANGLE_EVALS",
            &s2l2_codegen::bound::ANGLE_LIMITS.evals.to_string(),
        )
        .replace(
            "AXIS_EVALS",
            &s2l2_codegen::bound::AXIS_LIMITS.evals.to_string(),
        )
        .replace(
            "AXIS_DEPTH",
            &s2l2_codegen::bound::AXIS_LIMITS.depth.to_string(),
        )
        .replace("SINCOS32", &sin_cos_ulps(Precision::F32).to_string())
        .replace("SINCOS64", &sin_cos_ulps(Precision::F64).to_string());
    for (kp, p) in entries() {
        let c = gappa::claimed(kp, p)?;
        let u = ulp(kp, p);
        let top =
            |f: &dyn Fn(&gappa::Claimed) -> f64| c.iter().map(f).fold(0.0, accuracy::worst) / u;
        let ours = top(&|x| x.generator.1);
        let own = top(&|x| x.gappa.1);
        let cert = top(&|x| x.claim().1);
        let n_gen = c.iter().filter(|x| x.claims_generator()).count();
        let m = measured(&accuracy, kp, p);
        let ratio = |b: f64| {
            if m > 0.0 {
                format!("{:.1}", b / m)
            } else {
                "–".into()
            }
        };
        let boxes =
            s2l2_codegen::bound::table::committed(kp.kernel, kp.form, p)?.map_or(0, |c| c.boxes);
        let up = s2l2_codegen::bound::table::up_fixed;
        s.push_str(&format!(
            "| {} | {} | {} | {boxes} | {} | {} | {} | {n_gen}/{} | {m:.2} | {} | {} |\n",
            kp.kernel.name(),
            kp.form.name(),
            p.name(),
            up(ours),
            up(own),
            up(cert),
            c.len(),
            ratio(ours),
            ratio(own),
        ));
    }
    // The scaled bounds (`|error| ≤ K / |u × ω|` on the whole domain).
    let mut scaled = String::new();
    for (kp, p) in entries() {
        let c = gappa::scaled_claimed(kp, p)?;
        if c.is_empty() {
            continue;
        }
        let u = ulp(kp, p);
        let top =
            |f: &dyn Fn(&gappa::Claimed) -> f64| c.iter().map(f).fold(0.0, accuracy::worst) / u;
        let up = s2l2_codegen::bound::table::up_fixed;
        scaled.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {}/{} |\n",
            kp.kernel.name(),
            kp.form.name(),
            p.name(),
            up(top(&|x| x.generator.1)),
            up(top(&|x| x.gappa.1)),
            up(top(&|x| x.claim().1)),
            c.iter().filter(|x| x.claims_generator()).count(),
            c.len()
        ));
    }
    if !scaled.is_empty() {
        s.push_str(
            "\n**At every point** (the perspective frame): `|error| ≤ K / |u × ω|` on the whole \
             domain, `K` in ulps: the generator's (the largest over the pieces of |u × ω|² of the \
             piece's bound times √hi), Gappa's own (the same from its bounds on the pieces) and the \
             certified one (one script per piece claims `K / √hi`, rounded down).\n\n\
             | kernel | form | precision | generator K (ulps) | Gappa K (ulps) | certified K (ulps) | claims |\n\
             |---|---|---|---:|---:|---:|---:|\n",
        );
        s.push_str(&scaled);
    }
    Ok(s)
}

/// Gappa's own best bound of every output of a script (`in ?`), split into one
/// script per goal, in output order; with the seconds Gappa took.
fn find_bounds(kp: &KernelProgram, p: Precision, script: &str) -> (Vec<(String, f64)>, f64) {
    let (mut found, mut secs) = (std::collections::BTreeMap::new(), 0.0);
    let mut out = String::new();
    for part in gappa::split(script) {
        let (ok, o, t) = run_gappa(&part);
        assert!(ok, "{} {}: gappa failed:\n{o}", kp.fn_name(), p.name());
        found.extend(gappa::parse_found(&o).unwrap());
        secs += t;
        out.push_str(&o);
    }
    let b = gappa::goal_lhs(kp)
        .iter()
        .map(|g| {
            found
                .get(g)
                .cloned()
                .unwrap_or_else(|| panic!("{}: no result for {g}:\n{out}", kp.fn_name()))
        })
        .collect();
    (b, secs)
}

/// Reruns Gappa with `in ?` and rewrites `codegen/gappa/bounds.txt` (then the
/// page): per output its bound, and for a domain with a separation its scaled
/// bound from the pieces (`gappa::scaled_from_pieces`).
fn write_bounds() {
    let header: String = gappa::BOUNDS
        .lines()
        .take_while(|l| l.starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect();
    let items = entries();
    let found = parallel(&items, |(kp, p)| {
        let script = gappa::script(&[], &[kp], *p, &[Claim::Find]).unwrap();
        let (b, mut secs) = find_bounds(kp, *p, &script);
        let mut pieces: Vec<Vec<(s2l2_codegen::bound::interval::Interval, f64)>> =
            vec![Vec::new(); b.len()];
        for (piece, claim) in gappa::piece_claims(kp, *p, true).unwrap() {
            let script = gappa::piece_script(kp, *p, &claim, piece).unwrap();
            let (bp, t) = find_bounds(kp, *p, &script);
            secs += t;
            for (acc, (_, v)) in pieces.iter_mut().zip(bp) {
                acc.push((piece, v));
            }
        }
        let scaled: Vec<String> = if pieces.iter().all(Vec::is_empty) {
            Vec::new()
        } else {
            pieces
                .iter()
                .map(|f| gappa::scaled_from_pieces(f).unwrap().0)
                .collect()
        };
        println!("{} {}: found in {secs:.1} s", kp.fn_name(), p.name());
        (b, scaled)
    });
    let mut text = header;
    for ((kp, p), (b, scaled)) in items.iter().zip(found) {
        let head = format!("{} {} {}", kp.kernel.name(), kp.form.name(), p.name());
        for (i, (t, _)) in b.iter().enumerate() {
            text.push_str(&format!("{head} {i} {t}\n"));
        }
        for (i, t) in scaled.iter().enumerate() {
            text.push_str(&format!("{head} scaled {i} {t}\n"));
        }
    }
    std::fs::write(root().join("codegen/gappa/bounds.txt"), text).unwrap();
}

#[test]
#[ignore = "runs Gappa on every kernel (~2 min on 2 cores): .ci/run runs it with --ignored"]
fn gappa_proves_every_committed_bound() {
    if std::env::var_os("S2L2_WRITE_GAPPA").is_some() {
        assert!(have_gappa(), "S2L2_WRITE_GAPPA needs gappa");
        write_bounds();
        println!(
            "rewrote codegen/gappa/bounds.txt: rerun without S2L2_WRITE_GAPPA to write the page"
        );
        return;
    }
    if !have_gappa() {
        return;
    }
    let t = Instant::now();
    // Every emitted script, split into one script per goal (gappa::split).
    let mut parts = Vec::new();
    for (kp, p) in entries() {
        let script = emitted(kp, p);
        for part in gappa::split(&script) {
            parts.push((kp, p, part));
        }
        // The scaled bound (the perspective frame): its claim on every piece.
        for (piece, claim) in gappa::piece_claims(kp, p, false).unwrap() {
            let script = gappa::piece_script(kp, p, &claim, piece).unwrap();
            for part in gappa::split(&script) {
                parts.push((kp, p, part));
            }
        }
    }
    let results = parallel(&parts, |(_, _, part)| run_gappa(part));
    let mut failed = Vec::new();
    let mut secs = std::collections::BTreeMap::new();
    for ((kp, p, _), (ok, out, s)) in parts.iter().zip(&results) {
        *secs.entry((kp.fn_name(), p.name())).or_insert(0.0) += s;
        if !ok {
            failed.push(format!("{} {}:\n{out}", kp.fn_name(), p.name()));
        }
    }
    for ((name, p), s) in &secs {
        println!("{name} {p}: {s:.1} s");
    }
    let (mut ours, mut all) = (0, 0);
    for (kp, p) in entries() {
        let c = gappa::claimed(kp, p).unwrap();
        ours += c.iter().filter(|x| x.claims_generator()).count();
        all += c.len();
    }
    println!(
        "{} goals of {} scripts proved in {:.1} s (2 threads); {ours} of {all} outputs claim the \
         generator's bound",
        parts.len(),
        secs.len(),
        t.elapsed().as_secs_f64()
    );
    assert!(failed.is_empty(), "Gappa refused:\n{}", failed.join("\n"));
}

#[test]
#[ignore = "runs Gappa: .ci/run runs it with --ignored"]
fn gappa_refuses_a_bound_below_the_measured_error() {
    if !have_gappa() {
        return;
    }
    let accuracy = std::fs::read_to_string(root().join("docs/accuracy.md")).unwrap();
    let v = s2l2_codegen::verified().unwrap();
    for (k, f, p) in [
        (Kernel::Sh2, s2l2_codegen::Form::Quaternion, Precision::F64),
        (Kernel::Encode, s2l2_codegen::Form::Matrix, Precision::F32),
        (Kernel::Sh2, s2l2_codegen::Form::ThetaPhi, Precision::F64),
        (
            Kernel::Frame,
            s2l2_codegen::Form::GeodesicLower,
            Precision::F32,
        ),
    ] {
        let kp = v.kernel(k, f).unwrap();
        let half = measured(&accuracy, kp, p) * ulp(kp, p) / 2.0;
        assert!(half > 0.0);
        let b = vec![gappa::dyadic(half); kp.program.outputs.len()];
        let script = gappa::script(&[], &[kp], p, &[Claim::Bounds(b)]).unwrap();
        // The claim is false for the output that attains the measured maximum: some
        // part must be refused (the first refusal ends the search).
        let refused = gappa::split(&script)
            .iter()
            .map(|part| run_gappa(part))
            .find(|(ok, _, _)| !ok)
            .map(|(_, out, _)| out);
        let out = refused.unwrap_or_else(|| {
            panic!(
                "{} {}: Gappa proved a bound of half the measured error for every output",
                kp.fn_name(),
                p.name()
            )
        });
        assert!(out.contains("not satisfied"), "{out}");
    }
}

#[test]
#[ignore = "runs Gappa: .ci/run runs it with --ignored"]
fn gappa_refuses_a_false_factorization_hint() {
    if !have_gappa() {
        return;
    }
    let v = s2l2_codegen::verified().unwrap();
    let kp = v
        .kernel(Kernel::Frame, s2l2_codegen::Form::GeodesicLower)
        .unwrap();
    // The emitted script's first part with a rewriting hint (q·q = s·(s + (1 − z)²)),
    // proved as emitted; then with the hint's right side doubled, which is no
    // identity: Gappa warns and the certification refuses it.
    let part = gappa::split(&emitted(kp, Precision::F32))
        .into_iter()
        .find(|p| p.contains(" -> "))
        .expect("a part with a rewriting hint");
    let (ok, out, _) = run_gappa(&part);
    assert!(ok, "the emitted hint is refused:\n{out}");
    let broken = part.replacen(" -> ", " -> 2 * ", 1);
    let (ok, out, _) = run_gappa(&broken);
    assert!(!ok && out.contains(UNCHECKED_HINT), "{out}");
}

#[test]
fn gappa_page_is_up_to_date() {
    let path = root().join("docs/gappa.md");
    if std::env::var_os("S2L2_WRITE_GAPPA").is_some() {
        // The bounds compiled into this binary: complete ones give the page; after a
        // rewrite of bounds.txt the next run (recompiled) writes it.
        match page() {
            Ok(text) => std::fs::write(&path, text).unwrap(),
            Err(e) => println!("docs/gappa.md not written ({e}): run again"),
        }
        return;
    }
    let text = page().unwrap();
    let old = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        old == text,
        "docs/gappa.md is stale: run S2L2_WRITE_GAPPA=1 cargo test --release -p s2l2-codegen --test gappa -- --include-ignored (twice: bounds, then the page)"
    );
}
