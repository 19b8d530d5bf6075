//! `s2l2 validate`: the numerical validation of the supplement's Appendix D.
//!
//! - D.1 continuity: `4N` unit spin-2 Stokes vectors on a spherical Fibonacci
//!   set, each rotated by 0.1 rad about each of the `N` directions; for each
//!   vector the largest distance between it and a rotated copy.
//! - D.2 rotation invariance: for pairs `(s, t)` of the same vectors, the largest
//!   change `|d(R s, R t) − d(s, t)|` over rotations about the `N` directions by
//!   `K` evenly spaced angles.
//!
//! Each with three distances: the Stokes-space distance in the θφ frame field
//! and in Duff et al.'s frame field, and the S2L2 distance. See
//! `docs/validation.md` for the definitions, the sampling and the figures.
//!
//! [`run`] is the whole experiment as a library function; [`output`] prints a
//! [`Report`] and [`plot`] draws its histograms.

pub mod docs;
pub mod output;
pub mod plot;
mod scalar;

use std::collections::HashSet;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use s2l2::{representation, stokes, Frame, FrameField, Quaternion, Real};

use crate::precision::Precision;
use scalar::Scalar;

/// The rotation angle of the continuity experiment (rad).
pub const PERTURBATION_ANGLE: f64 = 0.1;

/// The count of the continuity histogram reported: maxima at least this large.
pub const FLIP_THRESHOLD: f64 = 1.9;

/// The three distances, in the order of every `[_; 3]` in this module.
pub const DISTANCES: [&str; 3] = ["theta_phi", "duff", "s2l2"];

/// Their names in the table and the plots.
pub const DISTANCE_TITLES: [&str; 3] = ["θφ frame field", "Duff et al. frame field", "S2L2 (ours)"];

/// What to compute.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Config {
    /// `N`, the number of spherical Fibonacci directions (4N vectors).
    pub directions: usize,
    /// `P`, the number of pairs of the invariance experiment; all
    /// `4N (4N − 1) / 2` pairs when `P` is at least that.
    pub pairs: usize,
    /// `K`: the angles `2πk/K`, `k = 1 … K − 1` (θ = 0 is the identity, skipped).
    pub angles: usize,
    /// The seed of the pair sample.
    pub seed: u64,
    /// Run D.1.
    pub continuity: bool,
    /// Run D.2.
    pub invariance: bool,
    /// The precision of the kernels and frames.
    pub precision: Precision,
    /// How rotated S2L2 vectors are computed.
    pub method: Method,
    /// Worker threads; 0 means `std::thread::available_parallelism`.
    pub threads: usize,
    /// Show progress bars on stderr (only when stderr is a terminal).
    pub progress: bool,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            directions: 1000,
            pairs: 50_000,
            angles: 8,
            seed: 1,
            continuity: true,
            invariance: true,
            precision: Precision::F64,
            method: Method::Quaternion,
            threads: 0,
            progress: false,
        }
    }
}

/// `s2l2 validate`'s command line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Options {
    /// The experiment.
    pub config: Config,
    /// Print one JSON object instead of the table.
    pub json: bool,
    /// Where the histograms go (`None`: `--no-plots`).
    pub out: Option<PathBuf>,
    /// `--docs FILE [--check]`: instead of `config`, the runs of the generated
    /// parts of `docs/validation.md` ([`docs`]).
    pub docs: Option<docs::Target>,
}

/// Minimum, median, maximum and the count at least [`FLIP_THRESHOLD`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// Smallest value.
    pub min: f64,
    /// Median (the mean of the two middle values for an even count).
    pub median: f64,
    /// Largest value.
    pub max: f64,
    /// How many values are `≥ 1.9`.
    pub count_ge_1_9: usize,
}

impl Summary {
    /// The summary of `values` (NaN if empty).
    pub fn of(values: &[f64]) -> Self {
        let mut v = values.to_vec();
        let median = crate::stats::median(&mut v);
        Self {
            min: v.first().copied().unwrap_or(f64::NAN),
            median,
            max: v.last().copied().unwrap_or(f64::NAN),
            count_ge_1_9: v.iter().filter(|&&x| x >= FLIP_THRESHOLD).count(),
        }
    }
}

/// D.1: for each vector and distance, the largest distance to a rotated copy.
#[derive(Clone, Debug, PartialEq)]
pub struct Continuity {
    /// Per distance (θφ, Duff, S2L2), per vector `4i + k`: `max_j d(s, R_j s)`.
    pub maxima: [Vec<f64>; 3],
}

impl Continuity {
    /// The summaries, per distance.
    pub fn summaries(&self) -> [Summary; 3] {
        [0, 1, 2].map(|d| Summary::of(&self.maxima[d]))
    }
}

/// D.2: for each pair and distance, the largest change of the distance.
#[derive(Clone, Debug, PartialEq)]
pub struct Invariance {
    /// The pairs `(s, t)` (vector indices, `s < t`), sorted.
    pub pairs: Vec<(u32, u32)>,
    /// Whether `pairs` is every pair (`P ≥ 4N(4N − 1)/2`) rather than a sample.
    pub exhaustive: bool,
    /// Rotations per pair: `N (K − 1)`.
    pub rotations: usize,
    /// Per distance, per pair: `max_R |d(R s, R t) − d(s, t)|`.
    pub maxima: [Vec<f64>; 3],
}

impl Invariance {
    /// The summaries, per distance.
    pub fn summaries(&self) -> [Summary; 3] {
        [0, 1, 2].map(|d| Summary::of(&self.maxima[d]))
    }
}

/// The results of [`run`].
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The configuration it ran.
    pub config: Config,
    /// The threads it used.
    pub threads: usize,
    /// D.1, if run.
    pub continuity: Option<Continuity>,
    /// D.2, if run.
    pub invariance: Option<Invariance>,
    /// Wall time of [`run`], in seconds.
    pub seconds: f64,
}

impl Report {
    /// `4N`.
    pub fn vectors(&self) -> usize {
        4 * self.config.directions
    }
}

/// Runs the experiments of `config`.
///
/// # Panics
/// If `config.directions` is 0, or `config.angles < 2` or `config.pairs` is 0
/// with the invariance experiment on (the command line rejects these).
pub fn run(config: &Config) -> Report {
    assert!(config.directions > 0, "no directions");
    if config.invariance {
        assert!(config.angles >= 2, "--angles must be at least 2");
        assert!(config.pairs > 0, "no pairs");
    }
    let start = Instant::now();
    let threads = match config.threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    };
    let (continuity, invariance) = match config.precision {
        Precision::F64 => Experiment::<f64>::new(config, threads).run(),
        Precision::F32 => Experiment::<f32>::new(config, threads).run(),
    };
    Report {
        config: config.clone(),
        threads,
        continuity,
        invariance,
        seconds: start.elapsed().as_secs_f64(),
    }
}

/// The spherical Fibonacci set: `z_i = 1 − (2i + 1)/N`, `φ_i = i · 2π (1 − 1/golden)`,
/// `i = 0 … N − 1`, in f64.
pub fn fibonacci(n: usize) -> Vec<[f64; 3]> {
    let golden = 0.5 * (1.0 + 5f64.sqrt());
    let step = 2.0 * std::f64::consts::PI * (1.0 - 1.0 / golden);
    (0..n)
        .map(|i| {
            let z = 1.0 - (2 * i + 1) as f64 / n as f64;
            let rho = (1.0 - z * z).sqrt();
            let (s, c) = (i as f64 * step).sin_cos();
            [rho * c, rho * s, z]
        })
        .collect()
}

/// The four spin-2 Stokes vectors at each direction, in the θφ frame:
/// `(c, d) = (1, 0), (0, 1), (−1, 0), (0, −1)`.
pub const STOKES: [[f64; 4]; 4] = [
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, -1.0, 0.0, 0.0],
    [0.0, 0.0, -1.0, 0.0],
];

/// The Euclidean distance of two arrays, accumulated in f64 in index order
/// (for f64 input, bit for bit `s2l2::representation::distance`).
pub fn distance<T: Real, const K: usize>(a: &[T; K], b: &[T; K]) -> f64 {
    let mut s = 0.0;
    for i in 0..K {
        let d = a[i].to_f64() - b[i].to_f64();
        s += d * d;
    }
    s.sqrt()
}

/// One Stokes vector in the three representations.
#[derive(Clone, Copy, Debug)]
struct Encoded<T> {
    /// `[s]` in the θφ frame at its direction.
    theta_phi: [T; 4],
    /// `[s]` in Duff's frame at its direction.
    duff: [T; 4],
    /// `S2L2(s)`.
    s2l2: [T; 12],
}

impl<T: Real> Encoded<T> {
    fn distances(&self, other: &Self) -> [f64; 3] {
        [
            distance(&self.theta_phi, &other.theta_phi),
            distance(&self.duff, &other.duff),
            distance(&self.s2l2, &other.s2l2),
        ]
    }
}

fn max3(a: &mut [f64; 3], b: [f64; 3]) {
    for (a, b) in a.iter_mut().zip(b) {
        // NaN propagates (a NaN distance would be a bug worth seeing).
        if b > *a || b.is_nan() {
            *a = b;
        }
    }
}

/// How the S2L2 vector of a rotated Stokes vector `R_S s = [s]_{R F}` is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// `encode_quaternion(q_R ⊗ q_F, s)`, `q_F` the θφ frame's quaternion (the default).
    Quaternion,
    /// `encode_frame(R F, s)`, `R F` the matrix product of `R(q_R)` and the θφ frame.
    Matrix,
    /// `R_S2L2(q_R) encode_quaternion(q_F, s)` (`representation::rotate`, Eq. 25/28):
    /// the rotation applied to the S2L2 vector instead of to the frame.
    Wigner,
}

impl Method {
    /// Parses the name given on the command line.
    pub fn parse(name: &str) -> Result<Self, String> {
        match name {
            "quaternion" => Ok(Self::Quaternion),
            "matrix" => Ok(Self::Matrix),
            "wigner" => Ok(Self::Wigner),
            _ => Err(format!(
                "unknown method {name:?} (expected quaternion, matrix or wigner)"
            )),
        }
    }

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Quaternion => "quaternion",
            Self::Matrix => "matrix",
            Self::Wigner => "wigner",
        }
    }
}

/// A rotation as a quaternion and as a matrix.
#[derive(Clone, Copy)]
struct Rotation<T: Scalar> {
    q: T::Quat,
    m: T::Mat,
}

impl<T: Scalar> Rotation<T> {
    fn new(q: T::Quat) -> Self {
        Self {
            q,
            m: T::quat_to_mat(q),
        }
    }
}

/// The data set in precision `T`.
struct Experiment<'a, T: Scalar> {
    config: &'a Config,
    threads: usize,
    /// ω_i.
    dirs: Vec<[T; 3]>,
    /// `F_θφ(ω_i)`.
    frames: Vec<T::Mat>,
    /// `F_θφ(ω_i)` as a quaternion (Shepperd, `s2l2::frame::to_quaternion`).
    quats: Vec<T::Quat>,
    /// The 4N vectors, unrotated.
    base: Vec<Encoded<T>>,
}

impl<'a, T: Scalar> Experiment<'a, T> {
    fn new(config: &'a Config, threads: usize) -> Self {
        let dirs: Vec<[T; 3]> = fibonacci(config.directions)
            .into_iter()
            .map(|w| w.map(T::from_f64))
            .collect();
        let cols: Vec<_> = dirs
            .iter()
            .map(|&w| FrameField::ThetaPhi.columns(w))
            .collect();
        let mut this = Self {
            config,
            threads,
            dirs,
            frames: cols.iter().map(|&c| T::Mat::from_columns(c)).collect(),
            quats: cols
                .iter()
                .map(|&c| T::Quat::from_scalar_first(s2l2::frame::to_quaternion(c)))
                .collect(),
            base: Vec::new(),
        };
        // The identity is exact on every path (products with 1 and 0), so the
        // unrotated vectors are the R = I case of `encode`.
        let identity = Rotation::new(T::quat_identity());
        this.base = (0..this.dirs.len())
            .flat_map(|i| this.encode(i, &identity))
            .collect();
        this
    }

    /// The four vectors at ω_i rotated by `r`: direction `R ω_i`, frame
    /// `R F_θφ(ω_i)`, Stokes numbers unchanged. The frame-field columns use the
    /// matrix product `G = R F_θφ(ω_i)` and `R ω_i` = G's third column; the S2L2
    /// vector uses [`Config::method`].
    #[inline]
    fn encode(&self, i: usize, r: &Rotation<T>) -> [Encoded<T>; 4] {
        let g = T::mat_mul(r.m, self.frames[i]);
        let w = g.columns()[2];
        let theta_phi = T::Mat::from_columns(FrameField::ThetaPhi.columns(w));
        let duff = T::Mat::from_columns(FrameField::Duff.columns(w));
        let q = T::quat_mul(r.q, self.quats[i]);
        STOKES.map(|s| {
            let s = s.map(T::from_f64);
            let s2l2 = match self.config.method {
                Method::Quaternion => representation::encode_quaternion(q, s),
                Method::Matrix => representation::encode_frame(g, s),
                Method::Wigner => {
                    representation::rotate(r.q, representation::encode_quaternion(self.quats[i], s))
                }
            };
            Encoded {
                theta_phi: stokes::rotate(s, g, theta_phi),
                duff: stokes::rotate(s, g, duff),
                s2l2,
            }
        })
    }

    /// `R_{ω_a}(angle)`.
    fn rotation(&self, a: usize, angle: f64) -> Rotation<T> {
        Rotation::new(T::quat_axis_angle(self.dirs[a], T::from_f64(angle)))
    }

    fn run(&self) -> (Option<Continuity>, Option<Invariance>) {
        let continuity = self.config.continuity.then(|| self.continuity());
        let invariance = self.config.invariance.then(|| self.invariance());
        (continuity, invariance)
    }

    fn continuity(&self) -> Continuity {
        let n = self.dirs.len();
        let rotations: Vec<Rotation<T>> = (0..n)
            .map(|j| self.rotation(j, PERTURBATION_ANGLE))
            .collect();
        let bar = progress(self.config, n as u64, "D.1 continuity");
        let mut maxima = vec![[0.0f64; 3]; 4 * n];
        let per_thread = n.div_ceil(self.threads).max(1);
        std::thread::scope(|scope| {
            for (chunk, out) in maxima.chunks_mut(4 * per_thread).enumerate() {
                let (rotations, bar) = (&rotations, &bar);
                scope.spawn(move || {
                    for (di, out) in out.chunks_mut(4).enumerate() {
                        let i = chunk * per_thread + di;
                        let base = &self.base[4 * i..4 * i + 4];
                        for r in rotations {
                            let rotated = self.encode(i, r);
                            for k in 0..4 {
                                max3(&mut out[k], base[k].distances(&rotated[k]));
                            }
                        }
                        bar.inc(1);
                    }
                });
            }
        });
        bar.finish_and_clear();
        Continuity {
            maxima: [0, 1, 2].map(|d| maxima.iter().map(|m| m[d]).collect()),
        }
    }

    fn invariance(&self) -> Invariance {
        let n = self.dirs.len();
        let (pairs, exhaustive) = sample_pairs(4 * n, self.config.pairs, self.config.seed);
        let k = self.config.angles;
        // θ_k = 2πk/K for k = 1 … K − 1, about each ω_a.
        let rotations: Vec<Rotation<T>> = (0..n)
            .flat_map(|a| {
                (1..k).map(move |j| self.rotation(a, std::f64::consts::TAU * j as f64 / k as f64))
            })
            .collect();
        let before: Vec<[f64; 3]> = pairs
            .iter()
            .map(|&(s, t)| self.base[s as usize].distances(&self.base[t as usize]))
            .collect();
        let bar = progress(self.config, rotations.len() as u64, "D.2 invariance");
        let next = AtomicUsize::new(0);
        let merged = Mutex::new(vec![[0.0f64; 3]; pairs.len()]);
        std::thread::scope(|scope| {
            for _ in 0..self.threads {
                scope.spawn(|| {
                    let mut maxima = vec![[0.0f64; 3]; pairs.len()];
                    let mut rotated = self.base.clone();
                    loop {
                        let r = next.fetch_add(1, Ordering::Relaxed);
                        let Some(rotation) = rotations.get(r) else {
                            break;
                        };
                        for i in 0..n {
                            rotated[4 * i..4 * i + 4].copy_from_slice(&self.encode(i, rotation));
                        }
                        for (p, &(s, t)) in pairs.iter().enumerate() {
                            let after = rotated[s as usize].distances(&rotated[t as usize]);
                            let change = [0, 1, 2].map(|d| (after[d] - before[p][d]).abs());
                            max3(&mut maxima[p], change);
                        }
                        bar.inc(1);
                    }
                    let mut merged = merged.lock().unwrap_or_else(|e| e.into_inner());
                    for (m, x) in merged.iter_mut().zip(maxima) {
                        max3(m, x);
                    }
                });
            }
        });
        bar.finish_and_clear();
        let maxima = merged.into_inner().unwrap_or_else(|e| e.into_inner());
        Invariance {
            pairs,
            exhaustive,
            rotations: rotations.len(),
            maxima: [0, 1, 2].map(|d| maxima.iter().map(|m| m[d]).collect()),
        }
    }
}

/// A progress bar on stderr, hidden unless asked for and stderr is a terminal.
fn progress(config: &Config, len: u64, prefix: &'static str) -> ProgressBar {
    if !config.progress || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{prefix:>15} [{bar:40}] {pos}/{len} {elapsed}<{eta}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix(prefix);
    bar
}

pub use crate::rng::SplitMix64;

/// `count` distinct unordered pairs `(s, t)`, `s < t < vectors`, sorted: every
/// pair when `count` reaches their number (then `true`), else a sample without
/// replacement drawn with [`SplitMix64`] from `seed`.
///
/// # Panics
/// If `vectors` exceeds `u32::MAX`.
pub fn sample_pairs(vectors: usize, count: usize, seed: u64) -> (Vec<(u32, u32)>, bool) {
    let v = u32::try_from(vectors).expect("at most u32::MAX vectors");
    let total = u64::from(v) * u64::from(v.saturating_sub(1)) / 2;
    if count as u64 >= total {
        let all = (0..v)
            .flat_map(|s| (s + 1..v).map(move |t| (s, t)))
            .collect();
        return (all, true);
    }
    let mut rng = SplitMix64::new(seed);
    let mut seen = HashSet::with_capacity(count);
    let mut pairs = Vec::with_capacity(count);
    while pairs.len() < count {
        let s = rng.below(u64::from(v)) as u32;
        let t = rng.below(u64::from(v) - 1) as u32;
        // t ≠ s, uniform over the others.
        let t = if t >= s { t + 1 } else { t };
        let pair = (s.min(t), s.max(t));
        if seen.insert(pair) {
            pairs.push(pair);
        }
    }
    pairs.sort_unstable();
    (pairs, false)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fibonacci_is_unit_and_symmetric_in_z() {
        let w = fibonacci(1000);
        assert_eq!(w.len(), 1000);
        for (i, v) in w.iter().enumerate() {
            let n = v.iter().map(|x| x * x).sum::<f64>();
            assert!((n - 1.0).abs() < 1e-15);
            assert!((v[2] + w[999 - i][2]).abs() < 1e-15);
        }
        assert_eq!(w[0][2], 1.0 - 1.0 / 1000.0);
    }

    #[test]
    fn distance_matches_the_library() {
        let a = [
            0.1, -0.3, 0.25, 1.0, 0.0, 0.5, -0.75, 0.125, 0.3, 0.7, -0.2, 0.9,
        ];
        let b = [
            0.4, 0.2, -0.1, 0.5, 0.3, -0.5, 0.25, 0.5, -0.3, 0.1, 0.2, 0.0,
        ];
        assert_eq!(distance(&a, &b), representation::distance(&a, &b));
    }

    #[test]
    fn pairs_sample_and_exhaustive() {
        let (all, exhaustive) = sample_pairs(5, 100, 7);
        assert!(exhaustive);
        assert_eq!(all.len(), 10);
        let (some, exhaustive) = sample_pairs(400, 1000, 7);
        assert!(!exhaustive);
        assert_eq!(some.len(), 1000);
        assert!(some.windows(2).all(|w| w[0] < w[1]));
        assert!(some.iter().all(|&(s, t)| s < t && t < 400));
        assert_eq!(some, sample_pairs(400, 1000, 7).0);
        assert_ne!(some, sample_pairs(400, 1000, 8).0);
    }

    #[test]
    fn summary() {
        let s = Summary::of(&[3.0, 1.0, 2.0, 1.95]);
        assert_eq!(
            (s.min, s.median, s.max, s.count_ge_1_9),
            (1.0, 1.975, 3.0, 3)
        );
        assert_eq!(Summary::of(&[2.0, 0.5, 1.0]).median, 1.0);
    }
}
