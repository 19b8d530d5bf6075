//! Timing one batch case against the floor, and its error against the oracle.

use std::time::Instant;

use s2l2::batch::{Batch, Level, OpMix};

use super::cases::{Case, Input, Second};
use super::{oracle, Options, Result_};
use crate::rng::SplitMix64;
use crate::stats::median;

/// A number in `[-1, 1)`.
fn sym(rng: &mut SplitMix64) -> f64 {
    2.0 * rng.unit_interval() - 1.0
}

/// A unit vector, uniform on the sphere (rejection from the cube).
fn unit(rng: &mut SplitMix64) -> [f64; 3] {
    loop {
        let v = [sym(rng), sym(rng), sym(rng)];
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if n > 0.1 && n <= 1.0 {
            return v.map(|c| c / n);
        }
    }
}

/// One item of a frame input.
fn draw_a(input: Input, rng: &mut SplitMix64) -> Vec<f64> {
    use std::f64::consts::PI;
    match input {
        Input::ThetaPhi => vec![PI * rng.unit_interval(), PI * sym(rng)],
        Input::Euler => vec![PI * sym(rng), PI * rng.unit_interval(), PI * sym(rng)],
        Input::Quaternion | Input::Matrix => {
            let q = loop {
                let q = [sym(rng), sym(rng), sym(rng), sym(rng)];
                let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
                if n > 0.1 && n <= 1.0 {
                    break q.map(|c| c / n);
                }
            };
            if input == Input::Quaternion {
                q.to_vec()
            } else {
                // The frame's columns, one after another.
                oracle::quat_columns(q).concat()
            }
        }
        Input::Upper | Input::Lower | Input::Direction => {
            let mut w = unit(rng);
            match input {
                Input::Upper => w[2] = w[2].abs(),
                Input::Lower => w[2] = -w[2].abs(),
                _ => {}
            }
            w.to_vec()
        }
    }
}

fn draw_b(second: Second, rng: &mut SplitMix64) -> Vec<f64> {
    match second {
        Second::None => vec![],
        Second::Stokes => {
            let p = unit(rng);
            let d = rng.unit_interval();
            vec![1.0, d * p[0], d * p[1], d * p[2]]
        }
        Second::S2l2 => (0..12).map(|_| sym(rng)).collect(),
        Second::Up => unit(rng).to_vec(),
    }
}

/// The numbers of one precision as the bench needs them.
pub(super) trait Prec: s2l2::Real + Send + Sync + 'static {
    const NAME: &'static str;
    /// [`Case::soa32`] or [`Case::soa64`].
    fn soa(c: &Case, bt: &Batch<Self>, a: &[&[Self]], b: &[&[Self]], o: &mut [&mut [Self]]);
    /// [`Case::aos32`] or [`Case::aos64`].
    fn aos(c: &Case, bt: &Batch<Self>, a: &[Self], b: &[Self], o: &mut [Self]);
    /// [`Batch::compute_floor`].
    fn compute_floor(bt: &Batch<Self>, mix: OpMix, n: usize) -> usize;
}

impl Prec for f32 {
    const NAME: &'static str = "f32";
    fn soa(c: &Case, bt: &Batch<f32>, a: &[&[f32]], b: &[&[f32]], o: &mut [&mut [f32]]) {
        c.soa32(bt, a, b, o);
    }
    fn aos(c: &Case, bt: &Batch<f32>, a: &[f32], b: &[f32], o: &mut [f32]) {
        c.aos32(bt, a, b, o);
    }
    fn compute_floor(bt: &Batch<f32>, mix: OpMix, n: usize) -> usize {
        bt.compute_floor(mix, n)
    }
}

impl Prec for f64 {
    const NAME: &'static str = "f64";
    fn soa(c: &Case, bt: &Batch<f64>, a: &[&[f64]], b: &[&[f64]], o: &mut [&mut [f64]]) {
        c.soa64(bt, a, b, o);
    }
    fn aos(c: &Case, bt: &Batch<f64>, a: &[f64], b: &[f64], o: &mut [f64]) {
        c.aos64(bt, a, b, o);
    }
    fn compute_floor(bt: &Batch<f64>, mix: OpMix, n: usize) -> usize {
        bt.compute_floor(mix, n)
    }
}

/// Per-item inputs in SoA (component vectors) and AoS (flat) form.
pub(super) struct Data<T> {
    pub(super) a_soa: Vec<Vec<T>>,
    pub(super) b_soa: Vec<Vec<T>>,
    pub(super) a_aos: Vec<T>,
    pub(super) b_aos: Vec<T>,
}

fn data<T: Prec>(case: &Case, items: &[(Vec<f64>, Vec<f64>)]) -> Data<T> {
    let col = |k: usize, second: bool| -> Vec<T> {
        items
            .iter()
            .map(|it| T::from_f64(if second { it.1[k] } else { it.0[k] }))
            .collect()
    };
    let flat = |second: bool| -> Vec<T> {
        items
            .iter()
            .flat_map(|it| if second { &it.1 } else { &it.0 })
            .map(|&x| T::from_f64(x))
            .collect()
    };
    Data {
        a_soa: (0..case.na).map(|k| col(k, false)).collect(),
        b_soa: (0..case.nb).map(|k| col(k, true)).collect(),
        a_aos: flat(false),
        b_aos: flat(true),
    }
}

/// The bench's `n` inputs of `case` (a seed of `n` and the case's shape), in both layouts.
pub(super) fn inputs<T: Prec>(case: &Case, n: usize) -> Data<T> {
    let mut rng = SplitMix64::new(0x5EED ^ (n as u64) ^ ((case.na * 131 + case.no) as u64));
    let items: Vec<(Vec<f64>, Vec<f64>)> = (0..n)
        .map(|_| (draw_a(case.input, &mut rng), draw_b(case.second, &mut rng)))
        .collect();
    data::<T>(case, &items)
}

/// Runs one layout's call on `d`, returning the outputs flat, item by item.
fn call<T: Prec>(case: &Case, bt: &Batch<T>, layout: &str, d: &Data<T>) -> Vec<T> {
    let n = if case.na > 0 { d.a_soa[0].len() } else { 0 };
    let zero = T::from_f64(0.0);
    if layout == "soa" {
        let mut o: Vec<Vec<T>> = (0..case.no).map(|_| vec![zero; n]).collect();
        let a: Vec<&[T]> = d.a_soa.iter().map(Vec::as_slice).collect();
        let b: Vec<&[T]> = d.b_soa.iter().map(Vec::as_slice).collect();
        let mut om: Vec<&mut [T]> = o.iter_mut().map(Vec::as_mut_slice).collect();
        T::soa(case, bt, &a, &b, &mut om);
        (0..n * case.no)
            .map(|i| o[i % case.no][i / case.no])
            .collect()
    } else {
        let mut o = vec![zero; n * case.no];
        T::aos(case, bt, &d.a_aos, &d.b_aos, &mut o);
        o
    }
}

/// Max abs error of one case, precision and layout (see [`oracle`]).
fn max_error<T: Prec>(
    case: &Case,
    layout: &str,
    rows: &[oracle::Row],
    level: Option<Level>,
) -> f64 {
    let items: Vec<(Vec<f64>, Vec<f64>)> =
        rows.iter().map(|r| (r.a.clone(), r.b.clone())).collect();
    let bt = batch::<T>(level);
    let got: Vec<f64> = call(case, &bt, layout, &data::<T>(case, &items))
        .into_iter()
        .map(|x| x.to_f64())
        .collect();
    let want: Vec<f64> = if T::NAME == "f64" {
        rows.iter().flat_map(|r| r.out.iter().copied()).collect()
    } else {
        // The f64 kernel at the f32-rounded inputs.
        let rounded: Vec<(Vec<f64>, Vec<f64>)> = items
            .iter()
            .map(|(a, b)| {
                let r = |v: &Vec<f64>| v.iter().map(|&x| x as f32 as f64).collect();
                (r(a), r(b))
            })
            .collect();
        call(
            case,
            &batch::<f64>(level),
            layout,
            &data::<f64>(case, &rounded),
        )
    };
    // NaN-proof: a NaN or ±∞ against a finite reference is an infinite error.
    s2l2_codegen::accuracy::max_err(&got, &want, 1.0)
}

/// Median ns/item of `run(0)` (the kernel), of the memory floor and, with
/// `compute`, of the compute floor, timed alternately sample by sample. A memory
/// floor sample is the faster of `run(1)` and `run(2)`; a compute floor sample is
/// `run(3)`, whose time covers `compute` items (a whole number of its blocks).
fn time_all(
    n: usize,
    samples: usize,
    compute: Option<usize>,
    mut run: impl FnMut(u8),
) -> (f64, f64, Option<f64>) {
    // Repeat short calls so that one sample lasts ≳ 0.3 ms.
    let reps = (300_000 / n.max(1)).clamp(1, 10_000);
    let mut once = |which: u8, items: usize| {
        let t = Instant::now();
        for _ in 0..reps {
            run(which);
        }
        t.elapsed().as_nanos() as f64 / (reps * items) as f64
    };
    let kinds = if compute.is_some() { 4 } else { 3 };
    for w in 0..kinds {
        once(w, n);
    }
    let mut tk = Vec::with_capacity(samples);
    let mut tf = Vec::with_capacity(samples);
    let mut tc = Vec::with_capacity(samples);
    for _ in 0..samples {
        tk.push(once(0, n));
        let a = once(1, n);
        tf.push(a.min(once(2, n)));
        if let Some(items) = compute {
            tc.push(once(3, items.max(1)));
        }
    }
    let c = compute.map(|_| median(&mut tc));
    (median(&mut tk), median(&mut tf), c)
}

/// The second floor pass: each output slice a copy (`copy_from_slice`, libc's
/// memcpy) of input `k mod inputs`, then the inputs not read yet added into output
/// `j mod outputs`.
fn copy_floor<T: Prec>(a: &[&[T]], o: &mut [&mut [T]]) {
    let (na, no) = (a.len(), o.len());
    for (k, d) in o.iter_mut().enumerate() {
        d.copy_from_slice(a[k % na]);
    }
    for (j, x) in a.iter().enumerate().skip(no) {
        for (d, y) in o[j % no].iter_mut().zip(x.iter()) {
            *d = *d + *y;
        }
    }
}

/// Times one case at `n` items in precision `T`, both layouts, and appends the lines
/// (at `--level`, else at [`Batch::new`]'s level).
pub(super) fn measure<T: Prec>(
    case: &Case,
    n: usize,
    opts: &Options,
    out: &mut Vec<Result_>,
) -> Result<(), String> {
    let rows = oracle::rows(case)?;
    let d = inputs::<T>(case, n);
    let bt = batch::<T>(opts.level).parallel(opts.threads > 1);
    let samples = if opts.quick { 3 } else { 11 };
    let zero = T::from_f64(0.0);
    // Floor inputs: the frame and second inputs as SoA slices; outputs: NO slices.
    let mut fo: Vec<Vec<T>> = (0..case.no).map(|_| vec![zero; n]).collect();
    let mix = case.mix()?;
    for layout in ["soa", "aos"] {
        let aos = layout == "aos";
        // The compute floor's item count (n rounded up to its blocks), from a first call.
        let compute = mix.map(|m| T::compute_floor(&bt, m, n));
        let ka: Vec<&[T]> = d.a_soa.iter().map(Vec::as_slice).collect();
        let kb: Vec<&[T]> = d.b_soa.iter().map(Vec::as_slice).collect();
        let kab: Vec<&[T]> = ka.iter().chain(&kb).copied().collect();
        let floor = |fom: &mut Vec<&mut [T]>, which: u8| {
            if which == 3 {
                T::compute_floor(&bt, mix.expect("timed with a mix"), n);
            } else if which == 1 {
                bt.stream_floor(&ka, &kb, fom).expect("lengths");
            } else {
                copy_floor(&kab, fom);
            }
        };
        let (ns, floor, compute) = if !aos {
            let mut o: Vec<Vec<T>> = (0..case.no).map(|_| vec![zero; n]).collect();
            let mut om: Vec<&mut [T]> = o.iter_mut().map(Vec::as_mut_slice).collect();
            let mut fom: Vec<&mut [T]> = fo.iter_mut().map(Vec::as_mut_slice).collect();
            time_all(n, samples, compute, |which| {
                if which == 0 {
                    T::soa(case, &bt, &ka, &kb, &mut om);
                } else {
                    floor(&mut fom, which);
                }
            })
        } else {
            let mut o = vec![zero; n * case.no];
            let mut fom: Vec<&mut [T]> = fo.iter_mut().map(Vec::as_mut_slice).collect();
            time_all(n, samples, compute, |which| {
                if which == 0 {
                    T::aos(case, &bt, &d.a_aos, &d.b_aos, &mut o);
                } else {
                    floor(&mut fom, which);
                }
            })
        };
        out.push(Result_ {
            kernel: case.kernel,
            form: case.form,
            precision: T::NAME,
            layout,
            n,
            ns_per_item: ns,
            floor_ns_per_item: floor,
            compute_ns_per_item: compute,
            max_abs_error: (!rows.is_empty())
                .then(|| max_error::<T>(case, layout, &rows, opts.level)),
        });
    }
    Ok(())
}

/// The compute floor's throughput for one operation class alone, at one precision,
/// layout level and thread count: what its loop sustains on this CPU in this run.
#[derive(Clone, Debug, PartialEq)]
pub struct Peak {
    /// `f32` or `f64`.
    pub precision: &'static str,
    /// The dispatch level.
    pub level: &'static str,
    /// `add`, `mul`, `div`, `sqrt` or `sin_cos`.
    pub op: &'static str,
    /// Median operations per nanosecond (10⁹ per second) over the samples.
    pub per_ns: f64,
}

/// The peak of each class of [`OpMix`] (negations are free) at the level of the run's
/// handle: the compute floor of 60 operations of the class per item (6 for `sin_cos`)
/// over 65536 items, median of the samples.
pub(super) fn peaks<T: Prec>(opts: &Options) -> Vec<Peak> {
    let bt = batch::<T>(opts.level).parallel(opts.threads > 1);
    let samples = if opts.quick { 3 } else { 11 };
    let z = OpMix::default();
    let classes = [
        ("add", OpMix { add: 60, ..z }, 60),
        ("mul", OpMix { mul: 60, ..z }, 60),
        ("div", OpMix { div: 60, ..z }, 60),
        ("sqrt", OpMix { sqrt: 60, ..z }, 60),
        ("sin_cos", OpMix { sincos: 6, ..z }, 6),
    ];
    let level = bt.level();
    let mut out = Vec::new();
    for (op, mix, ops) in classes {
        let mut t: Vec<f64> = (0..samples + 1)
            .map(|_| {
                let start = Instant::now();
                let items = T::compute_floor(&bt, mix, 65536);
                (items * ops) as f64 / start.elapsed().as_nanos().max(1) as f64
            })
            .skip(1)
            .collect();
        out.push(Peak {
            precision: T::NAME,
            level: level.name(),
            op,
            per_ns: median(&mut t),
        });
    }
    out
}

/// The level `--level` names (checked against this CPU), or the fastest it has.
pub(super) fn level(opts: &Options) -> Result<Level, String> {
    match opts.level {
        None => Ok(Level::detect()),
        Some(l) if l.is_supported() => Ok(l),
        Some(l) => Err(format!("--level {}: this CPU or build lacks it", l.name())),
    }
}

/// The handle of a run: `--level`'s (every method at that supported level), else
/// [`Batch::new`]'s (the fastest level, as a user's default handle).
fn batch<T: Prec>(level: Option<Level>) -> Batch<T> {
    match level {
        Some(l) => Batch::<T>::with_level(l).expect("a supported level"),
        None => Batch::<T>::new(),
    }
}

/// The CPU model and the dispatch level of a run (`--level`'s, else [`Batch::new`]'s).
pub(super) fn cpu_name(opts: &Options) -> String {
    let level = opts.level.unwrap_or_else(Level::detect).name();
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    format!("{model} (dispatch: {level})")
}
