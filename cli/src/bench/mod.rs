//! `s2l2 bench`: every batch kernel × form × precision × layout against the
//! memory floor and the compute floor, with its error against the oracle.
//!
//! For each case and size N the batch call and the floor are timed alternately,
//! sample by sample, in the same run; the figures are medians of the per-sample
//! ns/item. The floor is a plain streaming pass that reads the same input bytes
//! and writes the same output bytes, in the struct-of-arrays shape for both
//! layouts: per sample the faster of two such passes,
//! [`s2l2::batch::Batch::stream_floor`] (the kernels' own loop at the same
//! dispatch level, with copies instead of the kernel) and `copy_floor` (libc's
//! memcpy per slice). The compute floor is
//! [`s2l2::batch::Batch::compute_floor`] of the case's live operation counts
//! (`Case::mix`: the generator's programs), timed in the same alternation; the
//! limit of a line is the larger floor, and [`Peak`] lines give each operation
//! class's rate alone.
//! The error column is described in [`oracle`]. `measure` times, [`output`] prints;
//! `--resample` and `--eval` time [`resample`] and [`eval`] instead; `--count` runs
//! every case once for instruction counting ([`count()`]).

pub mod cases;
mod count;
pub mod eval;
mod measure;
pub mod oracle;
pub mod output;
pub mod resample;

use s2l2::batch::Level;

pub use measure::Peak;
pub use output::{json, table};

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
    /// Time `s2l2 eval` on generated rows instead of the kernels.
    pub eval: bool,
    /// Run each case once per size for instruction counting instead of timing.
    pub count: bool,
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
            eval: false,
            count: false,
        }
    }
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
    /// Median ns per item of the compute floor (the generator's operation counts
    /// run by [`s2l2::batch::Batch::compute_floor`]); `None` for the hand-written
    /// frame fields.
    pub compute_ns_per_item: Option<f64>,
    /// Max abs error against the reference (see [`oracle`]).
    /// (`None` where the case has no reference yet.)
    pub max_abs_error: Option<f64>,
}

impl Result_ {
    /// The honest limit: the larger of the memory floor and the compute floor.
    pub fn limit(&self) -> f64 {
        self.compute_ns_per_item
            .map_or(self.floor_ns_per_item, |c| c.max(self.floor_ns_per_item))
    }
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
    /// `s2l2 eval` lines (`--eval`).
    pub eval: Vec<eval::Line>,
    /// The compute floor's throughput per operation class (kernel runs only).
    pub peaks: Vec<Peak>,
}

/// `--count`: every case once at each size, each run announced on `out` as
/// `LABEL<TAB>N` and run inside `count::measured` (see `bench/icount.py`).
pub fn count(opts: &Options, out: &mut dyn std::io::Write) -> Result<(), String> {
    count::run(opts, measure::level(opts)?, out)
}

/// Runs the benchmark.
pub fn run(opts: &Options) -> Result<Report, String> {
    measure::level(opts)?; // --level checked against this CPU
    if opts.resample {
        return Ok(Report {
            cpu: measure::cpu_name(opts),
            threads: opts.threads,
            results: Vec::new(),
            scaling: resample::run(&opts.sizes, opts.threads, opts.quick)?,
            eval: Vec::new(),
            peaks: Vec::new(),
        });
    }
    if opts.eval {
        return Ok(Report {
            cpu: measure::cpu_name(opts),
            threads: 1,
            results: Vec::new(),
            scaling: Vec::new(),
            eval: eval::run(&opts.sizes, opts.quick)?,
            peaks: Vec::new(),
        });
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .build()
        .map_err(|e| e.to_string())?;
    let mut results = Vec::new();
    let mut peaks = Vec::new();
    pool.install(|| -> Result<(), String> {
        peaks.extend(measure::peaks::<f32>(opts));
        peaks.extend(measure::peaks::<f64>(opts));
        for case in cases::all() {
            if let Some((k, f)) = &opts.only {
                if case.kernel != k || f.as_deref().is_some_and(|f| f != case.form) {
                    continue;
                }
            }
            for &n in &opts.sizes {
                measure::measure::<f32>(&case, n, opts, &mut results)?;
                measure::measure::<f64>(&case, n, opts, &mut results)?;
            }
        }
        Ok(())
    })?;
    Ok(Report {
        cpu: measure::cpu_name(opts),
        threads: opts.threads,
        results,
        scaling: Vec::new(),
        eval: Vec::new(),
        peaks,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The options of `s2l2 bench ARGS`; `Ok(None)` for a help text.
    pub(super) fn opts(args: &[&str]) -> Result<Option<Options>, String> {
        let argv = std::iter::once("bench").chain(args.iter().copied());
        match crate::args::parse(argv) {
            Ok(crate::args::Command::Bench(o)) => Ok(Some(o)),
            Ok(crate::args::Command::Help(_)) => Ok(None),
            Ok(other) => panic!("not bench: {other:?}"),
            Err(e) => Err(e.message),
        }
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
            &["--eval", "--resample"],
            &["--eval", "--level", "portable"],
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
            assert!(x.compute_ns_per_item.is_some_and(|c| c > 0.0), "{x:?}");
            assert!(x.limit() >= x.floor_ns_per_item, "{x:?}");
            let budget = if x.precision == "f32" { 1e-6 } else { 1e-14 };
            assert!(x.max_abs_error.is_some_and(|e| e < budget), "{x:?}");
        }
        let text = json(&r);
        let x = &r.results[0];
        let ratio = format!(
            "\"ratio_to_floor\": {}",
            crate::json::number(x.ns_per_item / x.floor_ns_per_item)
        );
        assert!(
            text.starts_with("{\"cpu\": \"") && text.contains(&ratio),
            "{text}"
        );
        assert_eq!(text.matches("\"kernel\": \"encode\"").count(), 4);
        let limit = format!(
            "\"ratio_to_limit\": {}",
            crate::json::number(x.ns_per_item / x.limit())
        );
        assert!(text.contains(&limit), "{text}");
        // Every class's peak, in both precisions, at the one level of the run.
        assert_eq!(r.peaks.len(), 10, "{:?}", r.peaks);
        assert!(r
            .peaks
            .iter()
            .all(|p| p.level == "portable" && p.per_ns > 0.0));
        assert_eq!(text.matches("\"op\": \"sin_cos\"").count(), 2);
        assert_eq!(table(&r).matches("compute peak, ").count(), 2);
    }
}
