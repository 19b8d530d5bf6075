//! Measured ≤ proved: on every oracle row of every bounded kernel × form
//! (`accuracy::oracle_cases`, the kernel's own 50-digit oracle file, with its
//! hard classes: poles, signed zeros, subnormals, Boyle's unit grid, off-unit
//! directions, f32-exact inputs; and the shared ₂Y₂ₘ rows of `accuracy::cases`),
//! on 1000 pseudo-random points of the domain and 200 at the edge of a floor or
//! a separation, and on proptest's cases (any entry, any domain point, off-unit
//! within the tolerance, near the singular set), the error of the f64 and of the
//! f32 evaluation of the program (`interp`, no FMA) against the exact program at
//! the same input (double-double, `dd`) is at most the generator's bound
//! (`s2l2_codegen::bound`), per kernel × form × precision × output. Rows outside
//! the bound's domain (unnormalized quaternions) are skipped and counted.
//!
//! Also: the committed table `codegen/bounds/generator.txt`, which every doc
//! comment, header and Gappa claim reads, is what the generator computes now; the
//! double-double reference agrees with the oracle within its f64
//! rounding where the oracle is the exact program's value (the quaternion forms,
//! which normalize exactly), and the check refuses a tenth of the bound.

mod dd;

use proptest::prelude::*;
use s2l2_codegen::bound::{self, Domain};
use s2l2_codegen::kernels::KernelProgram;
use s2l2_codegen::{accuracy, interp, Form, Kernel, Precision};
use std::path::PathBuf;

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/data")
}

/// Whether an input lies in the domain (with a margin of 1e-12 on the norm and
/// the floor).
fn inside(d: &Domain, x: &[f64]) -> bool {
    let boxed = d.inputs.iter().zip(x).all(|(i, &v)| i.lo <= v && v <= i.hi);
    boxed
        && d.norm.as_ref().is_none_or(|(vars, shell)| {
            let n: f64 = vars.iter().map(|&i| x[i] * x[i]).sum();
            shell.lo + 1e-12 <= n && n <= shell.hi - 1e-12
        })
        && d.floor.as_ref().is_none_or(|(vars, lo)| {
            let n: f64 = vars.iter().map(|&i| x[i] * x[i]).sum();
            n >= lo * (1.0 + 1e-12)
        })
        && d.separation.as_ref().is_none_or(|(_, range)| {
            let n = separation(x);
            range.lo * (1.0 + 1e-9) <= n && n <= range.hi
        })
}

/// `|u × ω|²` of a perspective input `(x, y, z, ux, uy, uz)`.
fn separation(x: &[f64]) -> f64 {
    let (w, u) = (&x[..3], &x[3..6]);
    let c = [
        u[1] * w[2] - u[2] * w[1],
        u[2] * w[0] - u[0] * w[2],
        u[0] * w[1] - u[1] * w[0],
    ];
    c.iter().map(|v| v * v).sum()
}

/// A deterministic pseudo-random number in [−1, 1) (xorshift64*).
fn next(state: &mut u64) -> f64 {
    *state ^= *state >> 12;
    *state ^= *state << 25;
    *state ^= *state >> 27;
    let r = state.wrapping_mul(0x2545_f491_4f6c_dd1d);
    (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// `n` points of the domain: the box's inputs uniform (the angles over the
/// period the analysis covers), the norm's inputs scaled onto the unit sphere
/// (then rounded to f64).
fn random_points(d: &Domain, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut s = seed | 1;
    let mut out = Vec::new();
    while out.len() < n {
        // Over the analysis's cover (the angles: one period; else the domain).
        let mut x: Vec<f64> = d
            .cover
            .iter()
            .map(|i| i.lo + (next(&mut s) + 1.0) / 2.0 * (i.hi - i.lo))
            .collect();
        if let Some((vars, _)) = &d.norm {
            let r: f64 = vars.iter().map(|&i| x[i] * x[i]).sum::<f64>().sqrt();
            if r < 0.1 {
                continue;
            }
            for &i in vars {
                x[i] /= r;
            }
        }
        if inside(d, &x) {
            out.push(x);
        }
    }
    out
}

/// The bounded entries, in table order, each in f64 then f32.
fn entries() -> Vec<(&'static KernelProgram, Precision)> {
    s2l2_codegen::bound::entries().unwrap()
}

/// One entry's measurement: per output the largest error (absolute) against
/// the exact program, and the inputs measured and skipped.
struct Measured {
    err: Vec<f64>,
    /// Per output the largest `error · |u × ω|` (domains with a separation).
    scaled: Vec<f64>,
    rows: usize,
    skipped: usize,
}

fn measure(kp: &KernelProgram, p: Precision) -> Measured {
    let v = s2l2_codegen::verified().unwrap();
    let d = bound::domain::of(kp).unwrap();
    let mut inputs: Vec<Vec<f64>> = accuracy::oracle_cases(&data(), kp.kernel, kp.form)
        .unwrap()
        .into_iter()
        .chain(accuracy::cases(v, &data(), kp.kernel, kp.form).unwrap())
        .map(|c| c.input)
        .collect();
    inputs.extend(random_points(
        &d,
        1000,
        0x5eed ^ kp.program.nodes.len() as u64,
    ));
    // 200 points at the edge of a floor or a separation ([`domain_point`] with
    // its edge switch on): distances 2^(−15·τ) of the floor's scale, τ uniform.
    if d.floor.is_some() || d.separation.is_some() {
        let (mut st, n) = (0x9e37_79b9_7f4a_7c15u64, d.inputs.len());
        let mut added = 0;
        while added < 200 {
            let mut t: Vec<f64> = (0..n + POINT_PARAMS).map(|_| next(&mut st)).collect();
            t[n] = 1.0;
            if let Some(x) = domain_point(&d, &t) {
                inputs.push(x);
                added += 1;
            }
        }
    }
    let exact = dd::Exact::new(&kp.program);
    let mut err = vec![0.0f64; kp.program.outputs.len()];
    let mut scaled = vec![0.0f64; kp.program.outputs.len()];
    let (mut rows, mut skipped) = (0, 0);
    for x in inputs {
        let x = match p {
            Precision::F64 => x,
            Precision::F32 => x.iter().map(|&v| v as f32 as f64).collect(),
        };
        if !inside(&d, &x) {
            skipped += 1;
            continue;
        }
        rows += 1;
        let sigma = d.separation.as_ref().map(|_| separation(&x).sqrt());
        for (j, (e, ej)) in err.iter_mut().zip(errors(kp, p, &exact, &x)).enumerate() {
            *e = accuracy::worst(*e, ej);
            if let Some(sigma) = sigma {
                scaled[j] = accuracy::worst(scaled[j], ej * sigma);
            }
        }
    }
    Measured {
        err,
        scaled,
        rows,
        skipped,
    }
}

/// Per output the error of the program evaluated in the precision (`interp`, no
/// FMA) at `x` against the exact program there (double-double).
fn errors(kp: &KernelProgram, p: Precision, exact: &dd::Exact, x: &[f64]) -> Vec<f64> {
    let got = match p {
        Precision::F64 => interp::eval_f64(&kp.program, x),
        Precision::F32 => interp::eval_f32(&kp.program, x),
    };
    let want = exact.eval(x);
    got.iter()
        .zip(&want)
        .map(|(&g, &w)| dd::error(g, w, 1.0))
        .collect()
}

/// A point of the domain from numbers `t` in [−1, 1) (at least
/// [`POINT_PARAMS`] more than the inputs): the inputs over the analysis's cover,
/// the norm's inputs scaled to a length² anywhere in the shell, and, where
/// `t[n] > 0`, moved next to the singular set at a distance `2^(−15·τ)` of the
/// floor's scale (`x² + y²`, or `|u × ω|` through `u = (ω + d·p)/2`); `None`
/// outside the domain.
fn domain_point(d: &Domain, t: &[f64]) -> Option<Vec<f64>> {
    let n = d.inputs.len();
    let mut x: Vec<f64> = (0..n)
        .map(|i| d.cover[i].lo + (t[i] + 1.0) / 2.0 * (d.cover[i].hi - d.cover[i].lo))
        .collect();
    let tau = (t[n + 1] + 1.0) / 2.0;
    if let Some((vars, shell)) = &d.norm {
        let r: f64 = vars.iter().map(|&i| x[i] * x[i]).sum::<f64>().sqrt();
        if r < 0.1 {
            return None;
        }
        let len2 = shell.lo + (t[n + 2] + 1.0) / 2.0 * (shell.hi - shell.lo);
        for &i in vars {
            x[i] *= len2.sqrt() / r;
        }
        if t[n] > 0.0 {
            if let Some((fv, lo)) = &d.floor {
                // x² + y² = ρ², ρ from 2⁻¹⁵ up; z keeps its sign.
                let (a, b) = (fv[0], fv[1]);
                let rho = lo.sqrt() * 2f64.powf(15.0 * tau) * (1.0 + 1e-9);
                let s: f64 = (x[a] * x[a] + x[b] * x[b]).sqrt();
                if s == 0.0 || rho * rho >= len2 {
                    return None;
                }
                let z = vars.iter().copied().find(|i| !fv.contains(i))?;
                x[a] *= rho / s;
                x[b] *= rho / s;
                x[z] = x[z].signum() * (len2 - rho * rho).sqrt();
            }
            if let Some((_, range)) = &d.separation {
                // u = (ω + d·p)/2, p ⊥ ω a unit vector: |u × ω| = d|ω|/2.
                let w = [x[0], x[1], x[2]];
                let a = [x[3], x[4], x[5]];
                let ww: f64 = w.iter().map(|v| v * v).sum();
                let aw: f64 = a.iter().zip(&w).map(|(a, w)| a * w).sum::<f64>() / ww;
                let p: Vec<f64> = a.iter().zip(&w).map(|(a, w)| a - aw * w).collect();
                let np = p.iter().map(|v| v * v).sum::<f64>().sqrt();
                if np < 0.1 {
                    return None;
                }
                let dist = 2.0 * range.lo.sqrt() * 2f64.powf(15.0 * tau) * (1.0 + 1e-6) / ww;
                for k in 0..3 {
                    x[3 + k] = (w[k] + dist * p[k] / np) / 2.0;
                }
            }
        }
    }
    inside(d, &x).then_some(x)
}

/// How many numbers [`domain_point`] takes beyond the inputs.
const POINT_PARAMS: usize = 3;

/// The most inputs of a bounded program (decode: a frame of up to 9 and 12 S2L2
/// components).
const MOST_INPUTS: usize = 21;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Any entry, any point of its domain (off-unit within the tolerance, near
    /// the singular set half the time), in f64 and f32: the error against the
    /// exact program is within the committed bound, per output.
    #[test]
    fn proptest_points_are_within_the_committed_bounds(
        which in 0usize..1 << 16,
        t in prop::collection::vec(-1.0f64..1.0, MOST_INPUTS + POINT_PARAMS),
    ) {
        let all = entries();
        let (kp, p) = all[which % all.len()];
        prop_assert!(kp.program.inputs.len() <= MOST_INPUTS);
        let d = bound::domain::of(kp).unwrap();
        let x = domain_point(&d, &t);
        prop_assume!(x.is_some());
        let x = match p {
            Precision::F64 => x.unwrap(),
            Precision::F32 => x.unwrap().iter().map(|&v| v as f32 as f64).collect(),
        };
        prop_assume!(inside(&d, &x));
        let b = bound::table::committed(kp.kernel, kp.form, p).unwrap().unwrap();
        let errs = errors(kp, p, &dd::Exact::new(&kp.program), &x);
        for (j, (&bj, &e)) in b.abs.iter().zip(&errs).enumerate() {
            prop_assert!(
                e <= bj,
                "{} {} output {j} at {x:?}: error {e:e} > bound {bj:e}",
                kp.fn_name(),
                p.name()
            );
            // The perspective frame: |error| ≤ K / |u × ω| (margin as above).
            if let Some(&k) = b.scaled.get(j) {
                let es = e * separation(&x).sqrt();
                prop_assert!(
                    es <= k * (1.0 + 1e-6),
                    "{} {} output {j} at {x:?}: error · |u × w| {es:e} > {k:e}",
                    kp.fn_name(),
                    p.name()
                );
            }
        }
    }
}

/// Every entry's bound and measurement.
fn measured_all() -> Vec<(&'static KernelProgram, Precision, bound::Bound, Measured)> {
    entries()
        .into_iter()
        .map(|(kp, p)| (kp, p, bound::cached(kp, p).unwrap(), measure(kp, p)))
        .collect()
}

/// The violations of `measured ≤ bound · factor`, as messages.
fn violations(
    all: &[(&KernelProgram, Precision, bound::Bound, Measured)],
    factor: f64,
) -> Vec<String> {
    let mut bad = Vec::new();
    for (kp, p, b, m) in all {
        // |error| · |u × ω| ≤ K (|u × ω| computed in f64: a relative margin of 1e-6).
        for (j, (&e, &k)) in m.scaled.iter().zip(&b.scaled).enumerate() {
            if e.is_nan() || e > k * factor * (1.0 + 1e-6) {
                bad.push(format!(
                    "{} {} output {j}: measured error · |u × w| {e:e} > scaled bound {:e}",
                    kp.fn_name(),
                    p.name(),
                    k * factor
                ));
            }
        }
        for (j, (&e, &bj)) in m.err.iter().zip(&b.abs).enumerate() {
            if e.is_nan() || e > bj * factor {
                bad.push(format!(
                    "{} {} output {j}: measured {e:e} > bound {:e}",
                    kp.fn_name(),
                    p.name(),
                    bj * factor
                ));
            }
        }
    }
    bad
}

#[test]
fn measured_errors_are_within_the_generator_bounds() {
    let t = std::time::Instant::now();
    let all = measured_all();
    for (kp, p, b, m) in &all {
        let unit = match p {
            Precision::F64 => f64::EPSILON,
            Precision::F32 => f32::EPSILON as f64,
        } * accuracy::scale(kp.kernel);
        let me = m.err.iter().copied().fold(0.0, accuracy::worst) / unit;
        let bu = b.max_ulps(kp, *p);
        println!(
            "{:>22} {}: bound {bu:6.2} ulps, measured {me:4.2} ulps (vs the exact program), \
             ratio {:5.1}; {} rows, {} outside the domain; {} boxes",
            kp.fn_name(),
            p.name(),
            bu / me,
            m.rows,
            m.skipped,
            b.boxes
        );
        if !b.scaled.is_empty() {
            let k = b.scaled.iter().copied().fold(0.0, accuracy::worst) / unit;
            let ms = m.scaled.iter().copied().fold(0.0, accuracy::worst) / unit;
            println!(
                "{:>22} {}: |error| <= K / |u x w| with K {k:.2} ulps, measured max of \
                 |error| * |u x w| {ms:.2} ulps, ratio {:.1}",
                kp.fn_name(),
                p.name(),
                k / ms
            );
        }
    }
    println!(
        "bounds and measurements in {:.1} s",
        t.elapsed().as_secs_f64()
    );
    let bad = violations(&all, 1.0);
    assert!(
        bad.is_empty(),
        "measured above the bound:\n{}",
        bad.join("\n")
    );
    // The check is not vacuous: a tenth of the bounds is exceeded.
    let bad = violations(&all, 0.1);
    println!("with a tenth of the bounds: {} outputs over", bad.len());
    assert!(
        !bad.is_empty(),
        "no output measured above a tenth of its bound"
    );
}

/// The committed table (`codegen/bounds/generator.txt`), which the emitted headers,
/// the macros' doc comments, the Gappa scripts and the docs read, is what the
/// generator computes now (as `s2l2-codegen --check` also checks).
#[test]
fn the_committed_bound_table_is_the_computed_one() {
    let computed = bound::table::computed().unwrap();
    let committed = bound::table::TEXT;
    let diff: Vec<String> = computed
        .lines()
        .zip(committed.lines())
        .filter(|(a, b)| a != b)
        .map(|(a, b)| format!("computed {a:?}, committed {b:?}"))
        .take(5)
        .collect();
    assert!(
        computed == committed,
        "{} is stale (run `cargo run --release -p s2l2-codegen -- --write`):\n{}",
        bound::table::PATH,
        diff.join("\n")
    );
}

#[test]
fn the_reference_agrees_with_the_oracle_where_both_are_the_exact_program() {
    let v = s2l2_codegen::verified().unwrap();
    for k in Kernel::ALL {
        let Some(kp) = v.kernel(k, Form::Quaternion) else {
            continue;
        };
        let d = bound::domain::of(kp).unwrap();
        let exact = dd::Exact::new(&kp.program);
        let mut n = 0;
        for c in accuracy::oracle_cases(&data(), k, Form::Quaternion).unwrap() {
            if !inside(&d, &c.input) {
                continue;
            }
            let want = exact.eval(&c.input);
            let oracle = c.oracle.unwrap();
            for (j, (&o, &r)) in oracle.iter().zip(&want).enumerate() {
                // The oracle is the exact value rounded to f64: within half an ulp.
                let e = dd::error(o, r, 1.0);
                assert!(
                    e <= o.abs() * 2f64.powi(-53) * (1.0 + 1e-9) + 1e-300,
                    "{} row {:?} output {j}: oracle {o:e} vs reference, {e:e} apart",
                    kp.fn_name(),
                    c.input
                );
            }
            n += 1;
        }
        assert!(n > 100, "{}: {n} rows", kp.fn_name());
    }
}

/// The reference's sine and cosine against 40-digit values (Python `decimal`,
/// Taylor series after reduction by a 120-digit π), to 1e-30: among them the
/// largest angle of the domain, 2²⁰.
#[test]
fn the_reference_sin_cos_is_exact_to_1e_30() {
    #[allow(clippy::type_complexity)]
    let known: [(f64, [(f64, f64); 2]); 4] = [
        (
            1.0,
            [
                (0.8414709848078965, 1.776845092935536e-18),
                (0.5403023058681398, -4.760954612604417e-17),
            ],
        ),
        (
            1048576.0,
            [
                (0.3304931400217347, -1.6543399442668335e-17),
                (0.943808393901312, -8.729095955788883e-18),
            ],
        ),
        (
            100000.3,
            [
                (-0.26117918120114625, -7.17088801031557e-18),
                (-0.9652903373115773, -4.811220599508075e-17),
            ],
        ),
        (
            -7.5,
            [
                (-0.9379999767747389, 3.928541021503273e-17),
                (0.3466353178350258, -1.3646025848672254e-17),
            ],
        ),
    ];
    for (x, want) in known {
        let (s, c) = dd::sin_cos(x);
        for (got, (hi, lo)) in [s, c].into_iter().zip(want) {
            let d = dd::distance(hi, lo, got);
            assert!(d <= 1e-30, "{x}: {got:?} vs {hi:e} + {lo:e}: {d:e} apart");
        }
    }
}
