//! The arguments of `s2l2 validate`.

use std::path::PathBuf;

use clap::Args;

use crate::precision::Precision;
use crate::validate::{Config, Method, Options};

/// Reproduce the paper's numerical validation (supplement, Appendix D)
///
/// Reproduces Appendix D of the paper's supplement (see docs/validation.md):
/// continuity and rotation invariance of the S2L2 distance against two frame
/// fields.
/// Data set: N spherical Fibonacci directions w_i (z_i = 1 - (2i+1)/N,
/// phi_i = i * golden angle) and at each the four unit spin-2 Stokes vectors
/// (0, c, d, 0), (c, d) = (1,0), (0,1), (-1,0), (0,-1), in the theta-phi frame:
/// 4N vectors. Three distances: |[s]_F - [t]_F| (4 Stokes numbers) in the
/// theta-phi and in Duff et al.'s frame field, and |S2L2(s) - S2L2(t)|.
///
/// D.1 continuity: for each vector s, max over the N rotations by 0.1 rad about
///     w_1..w_N of d(s, R s); min, median, max and count >= 1.9 over the 4N.
/// D.2 rotation invariance: for each of P pairs (s, t), max over the N (K-1)
///     rotations by 2 pi k/K (k = 1..K-1) about w_1..w_N of
///     |d(R s, R t) - d(s, t)|; max and median over the pairs.
#[derive(Args, Clone, Debug, Default, PartialEq, Eq)]
#[command(verbatim_doc_comment, after_long_help = AFTER)]
pub struct ValidateArgs {
    /// Directions (default 1000)
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub directions: Option<String>,
    /// Pairs of D.2 (default 50000)
    ///
    /// Pairs of D.2 (default 50000), sampled without replacement from all
    /// 4N(4N-1)/2; all of them when P is at least that.
    #[arg(long, value_name = "P", allow_hyphen_values = true)]
    pub pairs: Option<String>,
    /// Angles 2 pi k/K of D.2, k = 1..K-1 (default 8, at least 2)
    ///
    /// Angles 2 pi k/K of D.2, k = 1..K-1 (default 8, at least 2; k = 0 is
    /// the identity and is skipped).
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    pub angles: Option<String>,
    /// Seed of the pair sample (default 1)
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub seed: Option<String>,
    /// Comma-separated: continuity, invariance, all (default all)
    #[arg(long, value_name = "LIST")]
    pub experiments: Option<String>,
    /// f64 (default) or f32: kernels, frames and rotations in P
    ///
    /// f64 (default) or f32: kernels, frames and rotations in P (distances
    /// are accumulated in f64).
    #[arg(long, value_name = "P")]
    pub precision: Option<String>,
    /// How [s]_{R F} is encoded: quaternion (default), matrix or wigner
    ///
    /// How the S2L2 vector of a rotated vector [s]_{R F} is computed:
    /// quaternion (default: encode the composed quaternion q_R q_F), matrix
    /// (encode the product matrix R F) or wigner (R_S2L2(R) applied to
    /// S2L2(s), Eq. 28).
    #[arg(long, value_name = "M")]
    pub method: Option<String>,
    /// Worker threads (default: all cores)
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub threads: Option<String>,
    /// Print one JSON object instead of the table
    #[arg(long)]
    pub json: bool,
    /// Folder of the histograms continuity.png and invariance.png (default validation)
    #[arg(long, value_name = "DIR")]
    pub out: Option<String>,
    /// Do not draw the histograms
    #[arg(long)]
    pub no_plots: bool,
    /// No progress bar (it is shown only when stderr is a terminal)
    #[arg(short, long)]
    pub quiet: bool,
    /// Rewrite the generated blocks of FILE (docs/validation.md) and its figures
    ///
    /// Rewrite the generated blocks of FILE (docs/validation.md: every figure
    /// in it) from the runs they document: the defaults in f64 and f32 with
    /// each --method, and D.1 at N = 100 and 200; and the histograms of the
    /// default f64 run in FILE without its extension (docs/validation/).
    /// Takes only --threads, --quiet and --check.
    #[arg(long, value_name = "FILE")]
    pub docs: Option<String>,
    /// With --docs: compare instead of writing; exit 1 if FILE is stale
    ///
    /// With --docs: compare FILE's generated blocks (all but the wall times)
    /// and its figures with a fresh run instead of writing them; exit status 1
    /// if they differ.
    #[arg(long, requires = "docs")]
    pub check: bool,
}

const AFTER: &str = "\
Output: a table of our figures beside the paper's on stdout, or with --json
one object: directions, vectors, perturbation_angle, continuity (per
distance theta_phi, duff, s2l2: min, median, max, count_ge_1_9),
rotation_invariance (pairs, rotations, and per distance max, median),
precision, seconds. An experiment not run is null.

Exit status: 0 on success; 2 on a usage error; 1 on an I/O error or, with
--docs --check, a stale file.";

/// `value` as a whole number of at least `min` (`flag` names it in the message).
fn count(flag: &str, value: &str, min: u64) -> Result<u64, String> {
    match value.parse::<u64>() {
        Ok(n) if n >= min => Ok(n),
        _ => Err(format!(
            "{flag} needs a whole number of at least {min}, not {value:?}"
        )),
    }
}

/// `value` as a size in `min..=max`.
fn size(flag: &str, value: &str, min: u64, max: u64) -> Result<usize, String> {
    let n = count(flag, value, min)?;
    if n > max {
        return Err(format!("{flag} is at most {max}, not {value:?}"));
    }
    usize::try_from(n).map_err(|_| format!("{flag} {value:?} is too large"))
}

/// `--experiments LIST`: whether to run continuity and invariance.
fn experiments(list: &str) -> Result<(bool, bool), String> {
    let (mut continuity, mut invariance) = (false, false);
    for name in list.split(',') {
        match name.trim() {
            "continuity" => continuity = true,
            "invariance" => invariance = true,
            "all" => (continuity, invariance) = (true, true),
            other => {
                return Err(format!(
                    "unknown experiment {other:?} (expected continuity, invariance or all)"
                ))
            }
        }
    }
    Ok((continuity, invariance))
}

impl ValidateArgs {
    /// The configuration these arguments name.
    pub fn options(&self) -> Result<Options, String> {
        let mut config = Config::default();
        let sized = |flag, value: &Option<String>, min, max, default| {
            value
                .as_deref()
                .map_or(Ok(default), |v| size(flag, v, min, max))
        };
        config.directions = sized(
            "--directions",
            &self.directions,
            1,
            100_000_000,
            config.directions,
        )?;
        config.pairs = sized("--pairs", &self.pairs, 1, 1_000_000_000, config.pairs)?;
        config.angles = sized("--angles", &self.angles, 2, 1_000_000, config.angles)?;
        config.threads = sized("--threads", &self.threads, 1, 4096, config.threads)?;
        if let Some(seed) = &self.seed {
            config.seed = count("--seed", seed, 0)?;
        }
        if let Some(p) = &self.precision {
            config.precision = Precision::parse(p)?;
        }
        if let Some(m) = &self.method {
            config.method = Method::parse(m)?;
        }
        if let Some(list) = &self.experiments {
            (config.continuity, config.invariance) = experiments(list)?;
        }
        config.progress = !self.quiet;
        let docs = match self.docs.as_deref() {
            None => None,
            Some("") => return Err("--docs needs a file".into()),
            Some(path) => {
                let other = ValidateArgs {
                    threads: None,
                    quiet: false,
                    docs: None,
                    check: false,
                    ..self.clone()
                };
                if other != ValidateArgs::default() {
                    return Err("--docs runs the configurations of the file: it takes only \
                                --threads, --quiet and --check"
                        .into());
                }
                Some(crate::validate::docs::Target {
                    path: PathBuf::from(path),
                    check: self.check,
                })
            }
        };
        let out = match self.out.as_deref() {
            Some("") => return Err("--out needs a folder".into()),
            Some(dir) => PathBuf::from(dir),
            None => PathBuf::from("validation"),
        };
        Ok(Options {
            config,
            json: self.json,
            out: (!self.no_plots).then_some(out),
            docs,
        })
    }
}
