//! The arguments of `s2l2 bench`.

use clap::Args;
use s2l2::batch::Level;

use crate::bench::{cases, Options};

/// Time the batch kernels against the memory and compute floors, with their errors against the oracle
///
/// Times every batch kernel (s2l2::batch) in every form, precision (f32, f64)
/// and layout (soa: one slice per component; aos: one slice of arrays) at
/// N = 4096 and N = 1000000 items, single thread, against two floors timed
/// alternately with the kernel in the same run. The memory floor ("floor") is
/// the faster of two plain streaming passes that read and write the same bytes
/// (the kernel's loop with copies instead of the kernel, and memcpy per slice);
/// "ratio" is kernel / floor. The compute floor ("compute") runs the kernel's
/// live operations (the generator's counts: adds, muls, divisions, square roots,
/// sin_cos; negations are free) as independent chains with no memory traffic, at
/// the same dispatch level ("—" for the hand-written frame fields); "limit" is
/// kernel / the larger floor. The last lines give each operation's peak rate
/// alone (operations per ns). Figures are medians of ns per item. The error is
/// the max abs error against the oracle vectors (tests/data; f32 against the
/// f64 kernel at the same f32 inputs).
#[derive(Args, Clone, Debug, Default, PartialEq, Eq)]
#[command(verbatim_doc_comment, after_long_help = AFTER)]
pub struct BenchArgs {
    /// Print one JSON object {"cpu", "threads", "results": [...], "peaks": [...]}
    #[arg(long)]
    pub json: bool,
    /// Fewer samples (3 instead of 11)
    #[arg(long)]
    pub quick: bool,
    /// Item counts instead of 4096,1000000
    #[arg(long, value_name = "N,N,...", allow_hyphen_values = true)]
    pub sizes: Option<String>,
    /// Only kernel K (sh2, wigner_d2, encode, decode, frame, frame_field, frame_field_x), or only its form F
    #[arg(long, value_name = "K[:F]")]
    pub only: Option<String>,
    /// Split each call over T threads (rayon; default 1)
    ///
    /// Split each call over T threads (rayon; default 1); the floor's first
    /// pass runs the same way.
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub threads: Option<String>,
    /// Dispatch level: portable, avx2+fma or avx512 (default: the fastest this CPU has)
    ///
    /// Dispatch level: portable, avx2+fma or avx512 (default: the fastest this
    /// CPU has; a level it lacks is an error).
    #[arg(long, value_name = "LEVEL")]
    pub level: Option<String>,
    /// Instead of the kernels, time environment-map resampling
    ///
    /// Instead of the kernels, time environment-map resampling
    /// (s2l2::envmap::resample::resample, S2L2 and naive, bilinear, a 1024x512
    /// RGB equirect sky to a 6n x n cube map with 6n^2 close to each of --sizes
    /// output texels, on T threads); JSON: "results" is empty and "scaling"
    /// holds {"op", "method", "filter", "from", "to", "texels", "threads",
    /// "samples", "ns_per_texel", "floor_ns_per_texel", "floor_gb_per_s",
    /// "ratio_to_floor", "stream_ns_per_texel", "stream_gb_per_s",
    /// "ratio_to_stream", "into_ns_per_texel", "into_ratio_to_stream"}: "into"
    /// is resample_into a map reused across the samples; the floor is a fresh
    /// output of the same size (48 B per texel) written once on the same
    /// threads, the stream floor the same writes into a buffer written before
    /// (no page faults), both timed alternately.
    #[arg(long, verbatim_doc_comment)]
    pub resample: bool,
    /// Instead of the kernels, time `s2l2 eval` on generated rows (rows/s)
    ///
    /// Instead of the kernels, time `s2l2 eval` (parsing, the kernel and
    /// shortest round-trip printing, one thread) on --sizes rows generated in
    /// memory (default 1000000 rows) for a few kernels and forms; JSON:
    /// "results" is empty and "eval" holds {"kernel", "form", "precision",
    /// "rows", "samples", "rows_per_second", "bytes_in", "bytes_out"}.
    #[arg(long, verbatim_doc_comment, conflicts_with = "resample")]
    pub eval: bool,
    /// Instead of timing, run each case once per size (for bench/icount.py)
    ///
    /// Instead of timing, run each batch case (both precisions and layouts, at
    /// --level), the resampler (S2L2 and naive, bilinear, 128x64 equirect to a
    /// cube strip and back; a cube strip's c_m table) and `s2l2 eval` (encode
    /// --form quaternion, f64) once at each of --sizes items (default
    /// 1024,3072), each run announced by a line (its label, a tab, N): for
    /// counting instructions under callgrind with a dump before and after each
    /// run (bench/icount.py, the regression guard of .ci/run). Deterministic
    /// inputs (the timed bench's seeds).
    #[arg(long, verbatim_doc_comment, conflicts_with_all = ["resample", "eval", "json", "quick", "threads"])]
    pub count: bool,
}

const AFTER: &str = "Exit status: 0 on success; 2 on a usage error; 1 on an I/O error.";

impl BenchArgs {
    /// The options these arguments name.
    pub fn options(&self) -> Result<Options, String> {
        let mut o = Options {
            json: self.json,
            quick: self.quick,
            resample: self.resample,
            eval: self.eval,
            count: self.count,
            ..Options::default()
        };
        if self.eval {
            o.sizes = vec![1_000_000];
        }
        if self.count {
            o.sizes = vec![1024, 3072];
        }
        if let Some(v) = &self.sizes {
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
        if let Some(v) = &self.only {
            let (k, f) = match v.split_once(':') {
                Some((k, f)) => (k.to_string(), Some(f.to_string())),
                None => (v.clone(), None),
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
        if let Some(v) = &self.threads {
            o.threads = v
                .parse()
                .ok()
                .filter(|&t: &usize| (1..=256).contains(&t))
                .ok_or_else(|| format!("--threads: {v:?} is not a count in 1..256"))?;
        }
        if let Some(v) = &self.level {
            o.level = Some(
                Level::ALL
                    .into_iter()
                    .find(|l| l.name() == v)
                    .ok_or_else(|| {
                        format!("--level: {v:?} is not one of portable, avx2+fma, avx512")
                    })?,
            );
        }
        if (o.resample || o.eval) && o.level.is_some() {
            return Err(format!(
                "--level times the batch kernels; --{} does not use them",
                if o.resample { "resample" } else { "eval" }
            ));
        }
        Ok(o)
    }
}
