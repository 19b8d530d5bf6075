//! `s2l2 bench`: every batch kernel × form × precision × layout against the
//! memory floor, with its error against the oracle.
//!
//! For each case and size N the batch call and the floor are timed alternately,
//! sample by sample, in the same run; the figures are medians of the per-sample
//! ns/item. The floor is a plain streaming pass that reads the same input bytes
//! and writes the same output bytes, in the struct-of-arrays shape for both
//! layouts: per sample the faster of two such passes,
//! [`s2l2::batch::Batch::stream_floor`] (the kernels' own loop at the same
//! dispatch level, with copies instead of the kernel) and `copy_floor` (libc's
//! memcpy per slice).
//! The error column is described in [`oracle`].

pub mod cases;
pub mod oracle;
pub mod resample;

use std::time::Instant;

use cases::{Case, Input, Second};
use s2l2::batch::{Batch, Level};

/// `s2l2 bench --help`.
pub const USAGE: &str = "\
Usage: s2l2 bench [--json] [--quick] [--sizes N,N,...] [--only KERNEL[:FORM]]
                  [--threads T] [--level LEVEL] [--resample]

Times every batch kernel (s2l2::batch) in every form, precision (f32, f64)
and layout (soa: one slice per component; aos: one slice of arrays) at
N = 4096 and N = 1000000 items, single thread, against the floor: the faster
of two plain streaming passes that read and write the same bytes (the kernel's
loop with copies instead of the kernel, and memcpy per slice), timed
alternately with the kernel in the same run. Figures are medians of ns per item; the ratio is
kernel / floor. The error is the max abs error against the oracle vectors
(tests/data; f32 against the f64 kernel at the same f32 inputs).

  --json          print one JSON object {\"cpu\", \"threads\", \"results\": [...]}
  --quick         fewer samples (3 instead of 11)
  --sizes LIST    item counts instead of 4096,1000000
  --only K[:F]    only kernel K (sh2, wigner_d2, encode, decode, frame,
                  frame_field), or only its form F (names as printed)
  --threads T     split each call over T threads (rayon; default 1); the
                  floor's first pass runs the same way
  --level LEVEL   dispatch level: portable, avx2+fma or avx512 (default:
                  the fastest this CPU has; a level it lacks is an error)
  --resample      instead of the kernels, time environment-map resampling
                  (s2l2::envmap::resample::resample, S2L2 and naive,
                  bilinear, a 1024x512 RGB equirect sky to a 6n x n cube
                  map with 6n^2 close to each of --sizes output texels, on
                  T threads); JSON: \"results\" is empty and \"scaling\"
                  holds {\"op\", \"method\", \"filter\", \"from\", \"to\",
                  \"texels\", \"threads\", \"samples\", \"ns_per_texel\"}
  -h, --help      print this help

Exit status: 0 on success; 2 on a usage error; 1 on an I/O error.
";

/// The one-line synopsis.
pub const SYNOPSIS: &str =
    "Usage: s2l2 bench [--json] [--quick] [--sizes N,N,...] [--only KERNEL[:FORM]] [--threads T] [--level LEVEL] [--resample]";

/// Options of `s2l2 bench`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Options {
    /// Print JSON.
    pub json: bool,
    /// Fewer samples.
    pub quick: bool,
    /// Item counts.
    pub sizes: Vec<usize>,
    /// Kernel (and form) filter.
    pub only: Option<(String, Option<String>)>,
    /// Threads.
    pub threads: usize,
    /// Dispatch level (`None`: [`Level::detect`]).
    pub level: Option<Level>,
    /// Time environment-map resampling instead of the kernels.
    pub resample: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            json: false,
            quick: false,
            sizes: vec![4096, 1_000_000],
            only: None,
            threads: 1,
            level: None,
            resample: false,
        }
    }
}

/// Parses the arguments after `bench`; `Ok(None)` asks for the help text.
pub fn parse(args: &[String]) -> Result<Option<Options>, String> {
    let mut o = Options::default();
    let mut args = args.iter();
    while let Some(arg) = args.next() {
        let (flag, inline) = match arg.split_once('=') {
            Some((f, v)) if f.starts_with("--") => (f, Some(v.to_string())),
            _ => (arg.as_str(), None),
        };
        let mut value = |name: &str| {
            inline
                .clone()
                .or_else(|| args.next().cloned())
                .ok_or_else(|| format!("{name} needs a value"))
        };
        match flag {
            "-h" | "--help" => return Ok(None),
            "--json" => o.json = true,
            "--quick" => o.quick = true,
            "--resample" => o.resample = true,
            "--sizes" => {
                let v = value(flag)?;
                o.sizes = v
                    .split(',')
                    .map(|s| {
                        let s = s.trim().replace('_', "");
                        let n = s
                            .parse::<f64>()
                            .ok()
                            .filter(|n| n.fract() == 0.0 && *n >= 1.0 && *n <= 1e9);
                        n.map(|n| n as usize)
                            .ok_or_else(|| format!("--sizes: {s:?} is not a count in 1..1e9"))
                    })
                    .collect::<Result<_, _>>()?;
            }
            "--only" => {
                let v = value(flag)?;
                let (k, f) = match v.split_once(':') {
                    Some((k, f)) => (k.to_string(), Some(f.to_string())),
                    None => (v, None),
                };
                if !cases::all()
                    .iter()
                    .any(|c| c.kernel == k && f.as_deref().is_none_or(|f| f == c.form))
                {
                    return Err(format!(
                        "--only: no kernel/form {k}{}",
                        f.map(|f| format!(":{f}")).unwrap_or_default()
                    ));
                }
                o.only = Some((k, f));
            }
            "--threads" => {
                let v = value(flag)?;
                o.threads = v
                    .parse()
                    .ok()
                    .filter(|&t: &usize| (1..=256).contains(&t))
                    .ok_or_else(|| format!("--threads: {v:?} is not a count in 1..256"))?;
            }
            "--level" => {
                let v = value(flag)?;
                o.level = Some(Level::ALL.into_iter().find(|l| l.name() == v).ok_or_else(
                    || format!("--level: {v:?} is not one of portable, avx2+fma, avx512"),
                )?);
            }
            _ => return Err(format!("unknown option {arg:?}")),
        }
    }
    if o.resample && o.level.is_some() {
        return Err("--level times the batch kernels; --resample does not use them".into());
    }
    Ok(Some(o))
}

/// One measured line.
#[derive(Clone, Debug)]
pub struct Result_ {
    /// Kernel.
    pub kernel: &'static str,
    /// Form.
    pub form: &'static str,
    /// `f32` or `f64`.
    pub precision: &'static str,
    /// `soa` or `aos`.
    pub layout: &'static str,
    /// Items.
    pub n: usize,
    /// Median ns per item of the kernel.
    pub ns_per_item: f64,
    /// Median ns per item of the floor.
    pub floor_ns_per_item: f64,
    /// Max abs error against the reference (see [`oracle`]); `None` where the case
    /// has no reference yet.
    pub max_abs_error: Option<f64>,
}

/// The whole run.
#[derive(Clone, Debug)]
pub struct Report {
    /// CPU model and the dispatch level used.
    pub cpu: String,
    /// Threads.
    pub threads: usize,
    /// Lines.
    pub results: Vec<Result_>,
    /// Resampling lines (`--resample`).
    pub scaling: Vec<resample::Line>,
}

/// A small deterministic generator (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    fn sym(&mut self) -> f64 {
        2.0 * self.next() - 1.0
    }
    fn unit(&mut self) -> [f64; 3] {
        loop {
            let v = [self.sym(), self.sym(), self.sym()];
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if n > 0.1 && n <= 1.0 {
                return v.map(|c| c / n);
            }
        }
    }
}

/// One item of a frame input.
fn draw_a(input: Input, rng: &mut Rng) -> Vec<f64> {
    use std::f64::consts::PI;
    match input {
        Input::ThetaPhi => vec![PI * rng.next(), PI * rng.sym()],
        Input::Euler => vec![PI * rng.sym(), PI * rng.next(), PI * rng.sym()],
        Input::Quaternion | Input::Matrix => {
            let q = loop {
                let q = [rng.sym(), rng.sym(), rng.sym(), rng.sym()];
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
            let mut w = rng.unit();
            match input {
                Input::Upper => w[2] = w[2].abs(),
                Input::Lower => w[2] = -w[2].abs(),
                _ => {}
            }
            w.to_vec()
        }
    }
}

fn draw_b(second: Second, rng: &mut Rng) -> Vec<f64> {
    match second {
        Second::None => vec![],
        Second::Stokes => {
            let p = rng.unit();
            let d = rng.next();
            vec![1.0, d * p[0], d * p[1], d * p[2]]
        }
        Second::S2l2 => (0..12).map(|_| rng.sym()).collect(),
        Second::Up => rng.unit().to_vec(),
    }
}

/// The numbers of one precision as the bench needs them.
trait Prec: s2l2::Real + Send + Sync + 'static {
    const NAME: &'static str;
    /// [`Case::soa32`] or [`Case::soa64`].
    fn soa(c: &Case, bt: &Batch<Self>, a: &[&[Self]], b: &[&[Self]], o: &mut [&mut [Self]]);
    /// [`Case::aos32`] or [`Case::aos64`].
    fn aos(c: &Case, bt: &Batch<Self>, a: &[Self], b: &[Self], o: &mut [Self]);
}

impl Prec for f32 {
    const NAME: &'static str = "f32";
    fn soa(c: &Case, bt: &Batch<f32>, a: &[&[f32]], b: &[&[f32]], o: &mut [&mut [f32]]) {
        c.soa32(bt, a, b, o);
    }
    fn aos(c: &Case, bt: &Batch<f32>, a: &[f32], b: &[f32], o: &mut [f32]) {
        c.aos32(bt, a, b, o);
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
}

/// Per-item inputs in SoA (component vectors) and AoS (flat) form.
struct Data<T> {
    a_soa: Vec<Vec<T>>,
    b_soa: Vec<Vec<T>>,
    a_aos: Vec<T>,
    b_aos: Vec<T>,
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
fn max_error<T: Prec>(case: &Case, layout: &str, rows: &[oracle::Row], level: Level) -> f64 {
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

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Median ns/item of `run(0)` (the kernel) and of the floor, timed alternately
/// sample by sample; a floor sample is the faster of `run(1)` and `run(2)`.
fn time_three(n: usize, samples: usize, mut run: impl FnMut(u8)) -> (f64, f64) {
    // Repeat short calls so that one sample lasts ≳ 0.3 ms.
    let reps = (300_000 / n.max(1)).clamp(1, 10_000);
    let mut once = |which: u8| {
        let t = Instant::now();
        for _ in 0..reps {
            run(which);
        }
        t.elapsed().as_nanos() as f64 / (reps * n) as f64
    };
    for w in 0..3 {
        once(w);
    }
    let mut tk = Vec::with_capacity(samples);
    let mut tf = Vec::with_capacity(samples);
    for _ in 0..samples {
        tk.push(once(0));
        let a = once(1);
        tf.push(a.min(once(2)));
    }
    (median(&mut tk), median(&mut tf))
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

fn measure<T: Prec>(
    case: &Case,
    n: usize,
    opts: &Options,
    level: Level,
    out: &mut Vec<Result_>,
) -> Result<(), String> {
    let rows = oracle::rows(case)?;
    let mut rng = Rng(0x5EED ^ (n as u64) ^ ((case.na * 131 + case.no) as u64));
    let items: Vec<(Vec<f64>, Vec<f64>)> = (0..n)
        .map(|_| (draw_a(case.input, &mut rng), draw_b(case.second, &mut rng)))
        .collect();
    let d = data::<T>(case, &items);
    drop(items);
    let bt = batch::<T>(level).parallel(opts.threads > 1);
    let samples = if opts.quick { 3 } else { 11 };
    let zero = T::from_f64(0.0);
    // Floor inputs: the frame and second inputs as SoA slices; outputs: NO slices.
    let mut fo: Vec<Vec<T>> = (0..case.no).map(|_| vec![zero; n]).collect();
    for layout in ["soa", "aos"] {
        let ka: Vec<&[T]> = d.a_soa.iter().map(Vec::as_slice).collect();
        let kb: Vec<&[T]> = d.b_soa.iter().map(Vec::as_slice).collect();
        let kab: Vec<&[T]> = ka.iter().chain(&kb).copied().collect();
        let floor = |fom: &mut Vec<&mut [T]>, which: u8| {
            if which == 1 {
                bt.stream_floor(&ka, &kb, fom).expect("lengths");
            } else {
                copy_floor(&kab, fom);
            }
        };
        let (ns, floor) = if layout == "soa" {
            let mut o: Vec<Vec<T>> = (0..case.no).map(|_| vec![zero; n]).collect();
            let mut om: Vec<&mut [T]> = o.iter_mut().map(Vec::as_mut_slice).collect();
            let mut fom: Vec<&mut [T]> = fo.iter_mut().map(Vec::as_mut_slice).collect();
            time_three(n, samples, |which| {
                if which == 0 {
                    T::soa(case, &bt, &ka, &kb, &mut om);
                } else {
                    floor(&mut fom, which);
                }
            })
        } else {
            let mut o = vec![zero; n * case.no];
            let mut fom: Vec<&mut [T]> = fo.iter_mut().map(Vec::as_mut_slice).collect();
            time_three(n, samples, |which| {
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
            max_abs_error: (!rows.is_empty()).then(|| max_error::<T>(case, layout, &rows, level)),
        });
    }
    Ok(())
}

/// The level `--level` names (checked against this CPU), or the fastest it has.
fn level(opts: &Options) -> Result<Level, String> {
    match opts.level {
        None => Ok(Level::detect()),
        Some(l) if l.is_supported() => Ok(l),
        Some(l) => Err(format!("--level {}: this CPU or build lacks it", l.name())),
    }
}

/// A handle at a supported level.
fn batch<T: Prec>(level: Level) -> Batch<T> {
    Batch::<T>::with_level(level).expect("a supported level")
}

fn cpu_name(level: Level) -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    format!("{model} (dispatch: {})", level.name())
}

/// Runs the benchmark.
pub fn run(opts: &Options) -> Result<Report, String> {
    let level = level(opts)?;
    if opts.resample {
        return Ok(Report {
            cpu: cpu_name(level),
            threads: opts.threads,
            results: Vec::new(),
            scaling: resample::run(&opts.sizes, opts.threads, opts.quick)?,
        });
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .build()
        .map_err(|e| e.to_string())?;
    let mut results = Vec::new();
    pool.install(|| -> Result<(), String> {
        for case in cases::all() {
            if let Some((k, f)) = &opts.only {
                if case.kernel != k || f.as_deref().is_some_and(|f| f != case.form) {
                    continue;
                }
            }
            for &n in &opts.sizes {
                measure::<f32>(&case, n, opts, level, &mut results)?;
                measure::<f64>(&case, n, opts, level, &mut results)?;
            }
        }
        Ok(())
    })?;
    Ok(Report {
        cpu: cpu_name(level),
        threads: opts.threads,
        results,
        scaling: Vec::new(),
    })
}

fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        "null".into()
    }
}

fn esc(s: &str) -> String {
    s.chars()
        .flat_map(|c| match c {
            '"' => vec!['\\', '"'],
            '\\' => vec!['\\', '\\'],
            c if (c as u32) < 0x20 => format!("\\u{:04x}", c as u32).chars().collect(),
            c => vec![c],
        })
        .collect()
}

/// The JSON object.
pub fn json(r: &Report) -> String {
    let mut s = format!(
        "{{\"cpu\": \"{}\", \"threads\": {}, \"results\": [",
        esc(&r.cpu),
        r.threads
    );
    for (i, x) in r.results.iter().enumerate() {
        if i > 0 {
            s.push_str(",\n  ");
        } else {
            s.push_str("\n  ");
        }
        s.push_str(&format!(
            "{{\"kernel\": \"{}\", \"form\": \"{}\", \"precision\": \"{}\", \"layout\": \"{}\", \"n\": {}, \
             \"ns_per_item\": {}, \"floor_ns_per_item\": {}, \"ratio_to_floor\": {}, \"max_abs_error\": {}}}",
            x.kernel,
            x.form,
            x.precision,
            x.layout,
            x.n,
            num(x.ns_per_item),
            num(x.floor_ns_per_item),
            num(x.ns_per_item / x.floor_ns_per_item),
            x.max_abs_error.map_or("null".into(), num)
        ));
    }
    s.push_str("\n]");
    if !r.scaling.is_empty() {
        s.push_str(", \"scaling\": [");
        for (i, x) in r.scaling.iter().enumerate() {
            s.push_str(if i > 0 { ",\n  " } else { "\n  " });
            s.push_str(&format!(
                "{{\"op\": \"resample\", \"method\": \"{}\", \"filter\": \"bilinear\", \
                 \"from\": \"equirect {}x{} RGB\", \"to\": \"cubemap {}x{}\", \"texels\": {}, \
                 \"threads\": {}, \"samples\": {}, \"ns_per_texel\": {}}}",
                x.method,
                resample::SOURCE.0,
                resample::SOURCE.1,
                6 * x.face,
                x.face,
                x.texels,
                x.threads,
                x.samples,
                num(x.ns_per_texel)
            ));
        }
        s.push_str("\n]");
    }
    s.push_str("}\n");
    s
}

/// The table.
pub fn table(r: &Report) -> String {
    let mut s = format!("cpu: {}, threads: {}\n", r.cpu, r.threads);
    if !r.results.is_empty() {
        s.push_str(&format!(
            "{:<11} {:<19} {:<4} {:<4} {:>8} {:>10} {:>10} {:>6} {:>10}\n",
            "kernel", "form", "prec", "lay", "n", "ns/item", "floor", "ratio", "max err"
        ));
    }
    for x in &r.results {
        s.push_str(&format!(
            "{:<11} {:<19} {:<4} {:<4} {:>8} {:>10.3} {:>10.3} {:>6.2} {:>10}\n",
            x.kernel,
            x.form,
            x.precision,
            x.layout,
            x.n,
            x.ns_per_item,
            x.floor_ns_per_item,
            x.ns_per_item / x.floor_ns_per_item,
            x.max_abs_error.map_or("—".into(), |e| format!("{e:.2e}"))
        ));
    }
    for x in &r.scaling {
        s.push_str(&format!(
            "resample {:<6} bilinear, equirect {}x{} RGB -> cubemap {}x{} ({} texels), {} thread(s): {:.2} ns/texel\n",
            x.method,
            resample::SOURCE.0,
            resample::SOURCE.1,
            6 * x.face,
            x.face,
            x.texels,
            x.threads,
            x.ns_per_texel
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts(args: &[&str]) -> Result<Option<Options>, String> {
        parse(&args.iter().map(|s| s.to_string()).collect::<Vec<_>>())
    }

    #[test]
    fn options_and_their_errors() {
        let o = opts(&["--json", "--only", "encode:quaternion", "--level=portable"]).unwrap();
        let o = o.unwrap();
        assert!(o.json && o.level == Some(Level::Portable));
        assert_eq!(o.only, Some(("encode".into(), Some("quaternion".into()))));
        assert_eq!(
            opts(&["--level", "avx2+fma"]).unwrap().unwrap().level,
            Some(Level::Avx2Fma)
        );
        assert_eq!(opts(&["--help"]).unwrap(), None);
        for bad in [
            &["--level", "sse2"][..],
            &["--level"],
            &["--level", "avx512", "--resample"],
            &["--only", "encode:spline"],
            &["--sizes", "0"],
            &["--threads", "0"],
            &["--fast"],
        ] {
            assert!(opts(bad).is_err(), "{bad:?}");
        }
    }

    /// A small run at the portable level: one line per precision and layout, each with
    /// positive times, the ratio the JSON prints, and the oracle error of that precision.
    #[test]
    fn a_small_run_of_one_kernel() {
        let o = opts(&[
            "--only",
            "encode:quaternion",
            "--sizes",
            "64",
            "--quick",
            "--level",
            "portable",
        ])
        .unwrap()
        .unwrap();
        let r = run(&o).unwrap();
        assert!(r.cpu.ends_with("(dispatch: portable)"), "{}", r.cpu);
        let keys: Vec<_> = r.results.iter().map(|x| (x.precision, x.layout)).collect();
        assert_eq!(
            keys,
            [
                ("f32", "soa"),
                ("f32", "aos"),
                ("f64", "soa"),
                ("f64", "aos")
            ]
        );
        for x in &r.results {
            assert!((x.kernel, x.form, x.n) == ("encode", "quaternion", 64));
            assert!(x.ns_per_item > 0.0 && x.floor_ns_per_item > 0.0);
            let budget = if x.precision == "f32" { 1e-6 } else { 1e-14 };
            assert!(x.max_abs_error.is_some_and(|e| e < budget), "{x:?}");
        }
        let text = json(&r);
        let x = &r.results[0];
        let ratio = format!(
            "\"ratio_to_floor\": {}",
            x.ns_per_item / x.floor_ns_per_item
        );
        assert!(
            text.starts_with("{\"cpu\": \"") && text.contains(&ratio),
            "{text}"
        );
        assert_eq!(text.matches("\"kernel\": \"encode\"").count(), 4);
    }
}
