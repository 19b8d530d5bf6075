//! Resampling a polarized environment map from one mapping (and frame field) to another.
//!
//! For each output texel with viewing direction `d` (its pixel centre), the source is read at
//! `src.mapping.pixel(d)` with the [`Filter`]'s taps (texels `k` at their own pixel-centre
//! directions `d_k`, weights `w_k`, renormalized over the taps that exist; see
//! [`Mapping::tap`](super::mapping::Mapping::tap)). Then:
//!
//! - [`Method::S2l2`] (frame-free): each tap is encoded to S2L2 in the source field at its own
//!   direction, `r_k = S2L2(s_k; F_src(−d_k))`, the 12-vectors are interpolated,
//!   `r = Σ w_k r_k`, and `r` is decoded in the target field at `d`, `s = S2L2⁻¹(r; F_dst(−d))`.
//! - [`Method::Naive`]: the Stokes components are interpolated, `s̃ = Σ w_k s_k`, taken as a
//!   Stokes vector in the *source* field at `d`, and rotated to the target field there,
//!   `s = rotate(s̃, F_src(−d), F_dst(−d))` ([`crate::stokes::rotate`]). Where the source
//!   field turns quickly between neighbouring texels (near its singular set) the taps are in
//!   very different frames and the average is wrong.
//!
//! # How the S2L2 method is computed
//!
//! `s0` and `s3` are the S2L2 components `r0` and `r11` unchanged. For `(s1, s2)` the
//! encoding is `z_m = c_m(F) p` with `p = s1 + i s2` and `c_m(F) = √(4π/5) conj(₂Y₂ₘ(F))`
//! (m = −2…2, `Σ|c_m|² = 1`), and decoding is `p = Σ_m conj(c_m(F)) z_m`. So
//! `p = Σ_k w_k g_k p_k` with `g_k = Σ_m conj(c_m(F_dst(−d))) c_m(F_src(−d_k))`: exactly the
//! encode–interpolate–decode above, reassociated so that the 12-vectors of the colour
//! channels are never formed. The coefficients `c_m(F_src(−d_k))` (10 `f32` per source texel: the
//! S2L2 encoding of `s = (0, 1, 0, 0)` in the source's frame there) are
//! tabulated before the output rows are filled — or, for an equirectangular source in the θφ
//! or φθ field, whose coefficients separate into a per-row vector and a per-column phase,
//! rotated from the row's first texel per tap (no table); the target's `c_m` are computed per
//! output texel (separable targets the same way). Memory: the output image, plus 40 bytes
//! per source texel for the table where there is one; no allocation per texel.
//!
//! # Speed
//!
//! Directions, pixel lookups, frames and coefficients are evaluated in `f32` by the
//! generator's emitted kernels and a polynomial `atan2` (the private `texels` module, tested
//! against the f64 definitions of [`Sampler`](super::mapping::Sampler) and
//! [`crate::FrameField`]); output texels are visited in blocks of 32 columns × 8 rows, whose
//! source footprint is compact. With the bilinear filter each block row runs as a
//! struct-of-arrays pipeline of branch-free lane loops (directions and target `c_m`, one
//! array per component; source pixel coordinates; tap indices and weights; the taps'
//! normalized weights and S2L2 gains over the source's `c_m` gathered per tap, a separable
//! source's row vectors once per row and its column phases once per column), then the
//! taps added per texel in registers and stored (with AVX vectors at the AVX levels,
//! `resample/avx.rs`, the same operations in the same order: the output is written, never
//! read, so [`resample_into`] need not zero it first); the rare texels whose taps are not four plain source
//! texels (seams, face edges, folds, disc rims, poles) are done per texel by the same
//! functions, so the same bits. The source's table is filled by the same lane loops as the
//! target's `c_m`. Instructions per output texel are guarded by `bench/icount.py`; the
//! table and the block loop run through
//! the batch kernels' dispatch, at the [`Level`] that [`Level::detect`] picks, in the same
//! `#[target_feature]` clones (same results at every level: Rust does not contract
//! `a * b + c`). Figures: `docs/envmaps.md` (`s2l2 envmap report`).
//!
//! All of this but the taps' sums depends on the two maps' mappings, fields and sizes only: a
//! [`Plan`] computes it once and applies it to any number of maps (the same bits).
//!
//! # Filters
//!
//! - [`Filter::Nearest`]: the texel containing the sample point.
//! - [`Filter::Bilinear`]: the four texels around it (pixel centres at +0.5).
//! - [`Filter::Box`]: an area filter for downsampling: `n × n` stratified sample points
//!   inside the output texel, each read bilinearly, averaged with equal weights (in S2L2 space
//!   for [`Method::S2l2`], decoded at the output texel's centre). `n` is
//!   `⌈√(source texels / output texels)⌉`, between 1 and 8, unless set in [`Options::box_n`].
//!
//! Work is split into tiles of 8 rows over `threads` scoped threads.
//!
//! ```
//! use s2l2::envmap::{resample::*, sky::Field, MapSpec};
//! // A Rayleigh sky in the Duff field, which jumps at the equator, resampled to θφ at another
//! // size, against the field rendered there directly: the largest error in (s1, s2). Measured
//! // by this example: S2L2 0.0042, naive 0.92 (taps across the equator, frames 90° apart).
//! let sky = Field::Rayleigh { sun: [0.3, 0.4, 0.866] };
//! let src = sky.render("equirect:duff".parse().unwrap(), 64, 32, &["Y"]).unwrap();
//! let to: MapSpec = "equirect".parse().unwrap();
//! let truth = sky.render(to, 50, 25, &["Y"]).unwrap();
//! let err = |method| {
//!     let opts = Options { method, threads: 1, ..Default::default() };
//!     let out = resample(&src, to, 50, 25, opts, None).unwrap();
//!     let v = out.image.stokes_vectors().iter().zip(truth.image.stokes_vectors());
//!     // The largest error, NaN-proof (`f32::max` would drop a NaN).
//!     let e = |a: f32, b: f32| s2l2_codegen::accuracy::err(a.into(), b.into(), 1.0);
//!     v.map(|(a, b)| s2l2_codegen::accuracy::worst(e(a[1], b[1]), e(a[2], b[2])))
//!         .fold(0.0, s2l2_codegen::accuracy::worst)
//! };
//! assert!(err(Method::S2l2) < 0.01 && err(Method::Naive) > 0.5);
//! ```

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use super::image::{ImageError, StokesImage};
use super::mapping::{MapSpec, Mapping, MappingError};
use super::EnvMap;
use crate::batch::{dispatch, Job, Level};

#[cfg(target_arch = "x86_64")]
mod avx;
mod plan;
mod texels;
pub use plan::Plan;
use texels::{neg, rotate, Coeffs, Dirs, Pixels, RowStart, Separable, Texels, LANES};

/// How to interpolate (see the module docs).
///
/// ```
/// use s2l2::envmap::{resample::*, sky::Field, MapSpec, Mapping};
/// use s2l2::FrameField;
/// // Same texels, θφ → φθ field (θφ turned by π/2): both methods negate (s1, s2) exactly.
/// let sky = Field::Rayleigh { sun: [0.3, 0.4, 0.866] };
/// let src = sky.render(MapSpec::standard(Mapping::Equirect), 16, 8, &["Y"]).unwrap();
/// let to = MapSpec { mapping: Mapping::Equirect, field: FrameField::PhiTheta };
/// for method in [Method::S2l2, Method::Naive] {
///     let opts = Options { method, filter: Filter::Nearest, threads: 1, box_n: None };
///     let out = resample(&src, to, 16, 8, opts, None).unwrap();
///     for (a, b) in src.image.stokes_vectors().iter().zip(out.image.stokes_vectors()) {
///         assert!((a[1] + b[1]).abs() < 1e-6 && (a[2] + b[2]).abs() < 1e-6 && a[0] == b[0]);
///     }
/// }
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Method {
    /// Frame-free: interpolate in S2L2 space.
    S2l2,
    /// Interpolate Stokes components, then rotate frames.
    Naive,
}

/// Which source texels an output texel reads (see the module docs).
///
/// ```
/// use s2l2::envmap::{resample::*, sky::Field, MapSpec, Mapping};
/// let eq = MapSpec::standard(Mapping::Equirect);
/// let src = Field::Rayleigh { sun: [0.0, 0.6, 0.8] }.render(eq, 32, 16, &["Y"]).unwrap();
/// // Nearest onto the same texels reads each texel itself: the identity (f32 rounding apart).
/// let opts = Options { filter: Filter::Nearest, threads: 1, ..Default::default() };
/// let same = resample(&src, eq, 32, 16, opts, None).unwrap();
/// assert!(same.image.data().iter().zip(src.image.data()).all(|(a, b)| (a - b).abs() < 1e-6));
/// // Box (here n = ⌈√(512 / 16)⌉ = 6 per side) averages a uniform field to itself.
/// let uni = Field::Uniform { s3: 0.5 }.render(eq, 32, 16, &["Y"]).unwrap();
/// let opts = Options { filter: Filter::Box, ..opts };
/// let small = resample(&uni, MapSpec::standard(Mapping::Octahedral), 4, 4, opts, None).unwrap();
/// let ok = |s: &[f32; 4]| (s[0] - 1.0).abs() < 1e-6 && (s[3] - 0.5).abs() < 1e-6;
/// assert!(small.image.stokes_vectors().iter().all(ok));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Filter {
    /// The containing texel.
    Nearest,
    /// Bilinear over the four nearest pixel centres.
    Bilinear,
    /// Area (box) filter of `n × n` bilinear samples per output texel.
    Box,
}

/// Resampling options.
///
/// ```
/// use s2l2::envmap::{resample::*, sky::Field, MapSpec, Mapping};
/// let d = Options::default();
/// assert_eq!((d.method, d.filter, d.box_n), (Method::S2l2, Filter::Bilinear, None));
/// assert!(d.threads >= 1);
/// // The result does not depend on the number of threads, bit for bit.
/// let sky = Field::Rayleigh { sun: [0.0, 0.6, 0.8] };
/// let src = sky.render(MapSpec::standard(Mapping::Equirect), 32, 16, &["Y"]).unwrap();
/// let to = MapSpec::standard(Mapping::Octahedral);
/// let run = |threads| resample(&src, to, 24, 24, Options { threads, ..d }, None).unwrap();
/// assert_eq!(run(1), run(3));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Options {
    /// The interpolation method.
    pub method: Method,
    /// The filter.
    pub filter: Filter,
    /// Worker threads (at least 1).
    pub threads: usize,
    /// Sample points per side for [`Filter::Box`] (`None`: automatic).
    pub box_n: Option<usize>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            method: Method::S2l2,
            filter: Filter::Bilinear,
            threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
            box_n: None,
        }
    }
}

/// Why a map could not be resampled.
///
/// ```
/// use s2l2::envmap::{mapping::MappingError, resample::*, EnvMap, ImageError, MapSpec, Mapping};
/// let img = s2l2::envmap::StokesImage::zeros(8, 4, &["Y"]).unwrap();
/// let src = EnvMap::new(img, MapSpec::standard(Mapping::Equirect)).unwrap();
/// let opts = Options::default();
/// let cube = resample(&src, MapSpec::standard(Mapping::CubeMap), 10, 2, opts, None);
/// assert!(matches!(cube, Err(ResampleError::Mapping(MappingError::Size(_))))); // not 6n × n
/// let huge = resample(&src, src.spec, usize::MAX, 2, opts, None);
/// assert_eq!(huge, Err(ResampleError::Image(ImageError::TooLarge)));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum ResampleError {
    /// The target size does not fit the target mapping.
    Mapping(MappingError),
    /// The output image could not be allocated.
    Image(ImageError),
    /// [`resample_into`]'s target has other channels than the source (names, in order).
    Channels {
        /// The source's channels.
        source: Vec<String>,
        /// The target's channels.
        target: Vec<String>,
    },
    /// [`Plan::new`] with the box filter: a plan holds at most four taps per texel.
    PlanFilter,
    /// [`Plan::apply`] to maps that are not the plan's (spec, size, channels).
    NotPlanned {
        /// What the plan was made for.
        planned: String,
        /// What was given.
        found: String,
    },
}

impl core::fmt::Display for ResampleError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ResampleError::Mapping(e) => e.fmt(f),
            ResampleError::Image(e) => e.fmt(f),
            ResampleError::Channels { source, target } => write!(
                f,
                "the target's channels {target:?} are not the source's {source:?}"
            ),
            ResampleError::PlanFilter => {
                f.write_str("a plan holds at most four taps per texel: bilinear or nearest")
            }
            ResampleError::NotPlanned { planned, found } => {
                write!(f, "the plan is for {planned}, not {found}")
            }
        }
    }
}

impl std::error::Error for ResampleError {}

/// Rows per work tile.
const TILE_ROWS: usize = 8;
/// Columns per block within a tile (one lane array of the pipeline per block row).
const BLOCK: usize = LANES;
/// The largest `n` of the box filter.
const MAX_BOX: usize = 8;
const MAX_TAPS: usize = 4 * MAX_BOX * MAX_BOX;

/// A filter tap: source texel `(i, j)` and its weight.
type Tap = (u32, u32, f32);

/// The `c_m` of the source texels.
enum SourceCoeffs {
    /// Not needed (naive method).
    None,
    /// 10 per texel, row by row.
    Table(Vec<f32>),
    /// Those of each row's first texel, rotated per column (an equirectangular source in the
    /// θφ or φθ field; `texels` module docs).
    Separable { sep: Separable, rows: Vec<Coeffs> },
}

impl SourceCoeffs {
    /// `c_m` of source texel `(i, j)` of a `ws`-wide source.
    #[inline(always)]
    fn at(&self, i: usize, j: usize, ws: usize) -> Coeffs {
        match self {
            SourceCoeffs::Table(t) => {
                let k = (j * ws + i) * 10;
                t[k..k + 10].try_into().expect("10 coefficients")
            }
            SourceCoeffs::Separable { sep, rows } => sep.at(i, &rows[j]),
            SourceCoeffs::None => [0.0; 10],
        }
    }
}

struct Ctx<'a> {
    src: &'a EnvMap,
    opts: Options,
    box_n: usize,
    /// The source's and the target's texels (lookups and fields).
    src_t: Texels,
    to_t: Texels,
    /// Colour channels.
    nc: usize,
    /// The source's `c_m` (S2L2 method only).
    coeffs: SourceCoeffs,
    /// Whether the bilinear filter runs through [`Ctx::block_row`] (else [`Ctx::texel`]
    /// per texel: the tests compare the two).
    pipeline: bool,
    /// Whether the output is known to be all zeros (a fresh one, from [`resample`]).
    zeroed: bool,
}

impl Ctx<'_> {
    /// The four bilinear taps `(i0, j0), (i0 + 1, j0), (i0, j0 + 1), (i0 + 1, j0 + 1)` as
    /// texel indices where all four are plain texels of the source (what
    /// [`Mapping::tap`] returns there), else `None`.
    #[inline(always)]
    fn interior(&self, px: f32, i0: i64, j0: i64) -> Option<[(u32, u32); 4]> {
        let (ws, hs) = (
            self.src.image.width() as i64,
            self.src.image.height() as i64,
        );
        let rect = |i0: i64| [(i0, j0), (i0 + 1, j0), (i0, j0 + 1), (i0 + 1, j0 + 1)];
        let idx = match self.src.spec.mapping {
            Mapping::Equirect if j0 >= 0 && j0 + 1 < hs && (-1..ws).contains(&i0) => {
                let a = if i0 < 0 { i0 + ws } else { i0 };
                let b = if i0 + 1 >= ws { i0 + 1 - ws } else { i0 + 1 };
                [(a, j0), (b, j0), (a, j0 + 1), (b, j0 + 1)]
            }
            Mapping::CubeMap => {
                let n = hs;
                let face = ((px / n as f32) as i64).clamp(0, 5);
                if !(i0 >= face * n && i0 + 1 < (face + 1) * n && j0 >= 0 && j0 + 1 < n) {
                    return None;
                }
                rect(i0)
            }
            Mapping::Octahedral | Mapping::Perspective(_)
                if i0 >= 0 && i0 + 1 < ws && j0 >= 0 && j0 + 1 < hs =>
            {
                rect(i0)
            }
            _ => return None,
        };
        Some(idx.map(|(i, j)| (i as u32, j as u32)))
    }

    /// Bilinear (or nearest) taps of the source at sample point `p`, appended to `taps`
    /// with weights scaled by `scale`.
    #[inline(always)]
    fn push_taps(&self, p: [f32; 2], scale: f32, taps: &mut [Tap; MAX_TAPS], n: &mut usize) {
        let m = &self.src.spec.mapping;
        let (ws, hs) = (self.src.image.width(), self.src.image.height());
        let pf = [f64::from(p[0]), f64::from(p[1])];
        let mut push = |i: i64, j: i64, wt: f32| {
            if wt <= 0.0 {
                return;
            }
            if let Some((a, b)) = m.tap(ws, hs, pf, i, j) {
                taps[*n] = (a as u32, b as u32, wt * scale);
                *n += 1;
            }
        };
        match self.opts.filter {
            Filter::Nearest => {
                let i = floor(p[0]).clamp(0, ws as i64 - 1);
                let j = floor(p[1]).clamp(0, hs as i64 - 1);
                push(i, j, 1.0);
            }
            Filter::Bilinear | Filter::Box => {
                let (fx, fy) = (p[0] - 0.5, p[1] - 0.5);
                let (i0, j0) = (floor(fx), floor(fy));
                let (tx, ty) = (fx - i0 as f32, fy - j0 as f32);
                let w = [
                    (1.0 - tx) * (1.0 - ty),
                    tx * (1.0 - ty),
                    (1.0 - tx) * ty,
                    tx * ty,
                ];
                if let Some(idx) = self.interior(p[0], i0, j0) {
                    for k in 0..4 {
                        taps[*n + k] = (idx[k].0, idx[k].1, w[k] * scale);
                    }
                    *n += 4;
                } else {
                    push(i0, j0, w[0]);
                    push(i0 + 1, j0, w[1]);
                    push(i0, j0 + 1, w[2]);
                    push(i0 + 1, j0 + 1, w[3]);
                }
            }
        }
    }

    /// Fills output texel `(i, j)` at viewing direction `d` (`out`: its `channels · 4`
    /// values, zeroed by the caller); `ct` is the target's `c_m` there (S2L2 method).
    #[inline(always)]
    fn texel(
        &self,
        i: usize,
        j: usize,
        d: [f32; 3],
        ct: &Coeffs,
        out: &mut [f32],
        taps: &mut [Tap; MAX_TAPS],
    ) {
        let Some((n, inv)) = self.collect(i, j, d, taps) else {
            return;
        };
        match self.nc {
            1 => self.accumulate::<1>(d, ct, &taps[..n], inv, out),
            3 => self.accumulate::<3>(d, ct, &taps[..n], inv, out),
            _ => self.accumulate::<0>(d, ct, &taps[..n], inv, out),
        }
    }

    /// Output texel `i` of row `start`: its viewing direction and (S2L2 method, else
    /// zeros) the target's `c_m` there, per texel; `None` where it has no direction.
    #[inline(always)]
    fn target(&self, start: &RowStart, i: usize) -> Option<([f32; 3], Coeffs)> {
        let d = self.to_t.direction(start, i)?;
        let ct = if self.opts.method == Method::S2l2 {
            self.to_t.coeffs(start, i, d)
        } else {
            [0.0; 10]
        };
        Some((d, ct))
    }

    /// The filter's taps of output texel `(i, j)` at viewing direction `d` into `taps`: their
    /// number and the inverse of their total weight, or `None` where the texel is zero (no
    /// tap, or a total that is not positive).
    #[inline(always)]
    fn collect(
        &self,
        i: usize,
        j: usize,
        d: [f32; 3],
        taps: &mut [Tap; MAX_TAPS],
    ) -> Option<(usize, f32)> {
        let mut n = 0;
        if self.opts.filter == Filter::Box {
            let k = self.box_n;
            let scale = 1.0 / (k * k) as f32;
            for b in 0..k {
                for a in 0..k {
                    let x = i as f64 + (a as f64 + 0.5) / k as f64;
                    let y = j as f64 + (b as f64 + 0.5) / k as f64;
                    let Some(ds) = self.to_t.lookup().sampler().direction(x, y) else {
                        continue;
                    };
                    if let Some(p) = self.src_t.lookup().pixel(ds.map(|c| c as f32)) {
                        self.push_taps(p, scale, taps, &mut n);
                    }
                }
            }
        } else if let Some(p) = self.src_t.lookup().pixel(d) {
            self.push_taps(p, 1.0, taps, &mut n);
        }
        let total: f32 = taps[..n].iter().map(|t| t.2).sum();
        if n == 0 || total.is_nan() || total <= 0.0 {
            return None;
        }
        Some((n, 1.0 / total))
    }

    /// Adds the weighted taps into `out` (module docs); `NC` channels, or
    /// `self.nc` where `NC = 0`.
    #[inline(always)]
    fn accumulate<const NC: usize>(
        &self,
        d: [f32; 3],
        ct: &Coeffs,
        taps: &[Tap],
        inv: f32,
        out: &mut [f32],
    ) {
        let len = 4 * if NC > 0 { NC } else { self.nc };
        let out = &mut out[..len];
        let data = self.src.image.data();
        let ws = self.src.image.width();
        let texel = |ti: u32, tj: u32| {
            let idx = tj as usize * ws + ti as usize;
            &data[idx * len..idx * len + len]
        };
        match self.opts.method {
            Method::S2l2 => {
                let ctp = turned(ct);
                for &(ti, tj, wt) in taps {
                    let (w, gr, gi) = self.tap_gain(ct, &ctp, ti, tj, wt * inv);
                    add_s2l2(out, texel(ti, tj), w, gr, gi);
                }
            }
            Method::Naive => {
                for &(ti, tj, wt) in taps {
                    add_plain(out, texel(ti, tj), wt * inv);
                }
                self.naive_turn(d, out);
            }
        }
    }

    /// A tap's multipliers in the S2L2 method, `(w, gr, gi)` with `(gr, gi) = g · w`: `g`
    /// the [`gain`] of the target's `ct` (and [`turned`] `ctp`) over the `c_m` of source
    /// texel `(ti, tj)`, `w` its normalized weight.
    #[inline(always)]
    fn tap_gain(&self, ct: &Coeffs, ctp: &Coeffs, ti: u32, tj: u32, w: f32) -> (f32, f32, f32) {
        let ws = self.src.image.width();
        let ck = self.coeffs.at(ti as usize, tj as usize, ws);
        let (gr, gi) = gain(ct, ctp, &ck);
        (w, gr * w, gi * w)
    }

    /// The naive method's rotation at `d`, `(cos 2ψ, sin 2ψ)` from the source field's frame
    /// to the target's.
    #[inline(always)]
    fn naive_angle(&self, d: [f32; 3]) -> (f32, f32) {
        let w = neg(d);
        let (a, b) = (self.src_t.field().frame(w), self.to_t.field().frame(w));
        crate::stokes::double_angle(a, b)
    }

    /// The naive method's last step: `out`'s Stokes vectors (in the source field at `d`)
    /// rotated to the target field there.
    #[inline(always)]
    fn naive_turn(&self, d: [f32; 3], out: &mut [f32]) {
        turn(out, self.naive_angle(d));
    }
}

/// `out`'s Stokes vectors rotated by the double angle `(cos 2ψ, sin 2ψ)`.
#[inline(always)]
fn turn(out: &mut [f32], (c2, s2): (f32, f32)) {
    for o in out.as_chunks_mut::<4>().0 {
        let (s1, s2v) = (o[1], o[2]);
        o[1] = c2 * s1 + s2 * s2v;
        o[2] = c2 * s2v - s2 * s1;
    }
}

/// `ct′ = (−Im, Re)` per m of `ct`, so that `Σ_m conj(ct_m) ck_m = (ct · ck) + i (ct′ · ck)`.
#[inline(always)]
fn turned(ct: &Coeffs) -> Coeffs {
    let mut ctp = [0.0f32; 10];
    for m in 0..5 {
        ctp[2 * m] = -ct[2 * m + 1];
        ctp[2 * m + 1] = ct[2 * m];
    }
    ctp
}

/// The gain `g = Σ_m conj(ct_m) ck_m` as `(Re, Im)`: two 10-term dot products over the
/// interleaved floats (`ctp`: [`turned`] `ct`).
#[inline(always)]
fn gain(ct: &Coeffs, ctp: &Coeffs, ck: &Coeffs) -> (f32, f32) {
    let (mut pr, mut pi) = ([0.0f32; 10], [0.0f32; 10]);
    for k in 0..10 {
        pr[k] = ct[k] * ck[k];
        pi[k] = ctp[k] * ck[k];
    }
    (sum10(&pr), sum10(&pi))
}

/// Adds one tap (`px`: its channels' Stokes vectors) of weight `wt` and weighted gain
/// `(gr, gi) = g · wt` in the S2L2 method: per channel, lane-wise,
/// `o += a ⊙ s + b ⊙ (s0, s2, s1, s3)` with `a = (wt, gr, gr, wt)`, `b = (0, −gi, gi, 0)`.
#[inline(always)]
fn add_s2l2(out: &mut [f32], px: &[f32], wt: f32, gr: f32, gi: f32) {
    let a = [wt, gr, gr, wt];
    let b = [0.0, -gi, gi, 0.0];
    for (o, s) in out
        .as_chunks_mut::<4>()
        .0
        .iter_mut()
        .zip(px.as_chunks::<4>().0)
    {
        // By value: the channel's four floats loaded before `o` is stored (vectorizes).
        let s = *s;
        let sw = [s[0], s[2], s[1], s[3]];
        for k in 0..4 {
            o[k] += a[k] * s[k] + b[k] * sw[k];
        }
    }
}

/// At the AVX levels, `out[..L]` = the four S2L2 taps `px` with multipliers `(wt, gr, gi)`
/// summed from +0 (`resample/avx.rs`: [`add_s2l2`] into zeros, the same bits), and `true`;
/// at the portable level (and off x86-64) nothing, and `false`. `L` is 4 or 12.
#[inline(always)]
fn avx_sum<const L: usize>(
    level: Level,
    out: &mut [f32],
    px: [&[f32; L]; 4],
    wt: [f32; 4],
    gr: [f32; 4],
    gi: [f32; 4],
) -> bool {
    #[cfg(target_arch = "x86_64")]
    if level != Level::Portable {
        // SAFETY: the AVX levels run only where the CPU has AVX (`dispatch`).
        unsafe { avx::sum_s2l2::<L>(out, px, wt, gr, gi) };
        return true;
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (level, out, px, wt, gr, gi);
    false
}

/// Adds one tap of weight `wt` in the naive method: `out += wt · px`.
#[inline(always)]
fn add_plain(out: &mut [f32], px: &[f32], wt: f32) {
    for (o, p) in out
        .as_chunks_mut::<4>()
        .0
        .iter_mut()
        .zip(px.as_chunks::<4>().0)
    {
        let p = *p;
        for k in 0..4 {
            o[k] += wt * p[k];
        }
    }
}

/// The arrays of [`Ctx::block_row`]'s stages, one entry per lane.
struct Lanes {
    /// Stage 1: the output texels' viewing directions.
    d: Dirs,
    /// Stage 2: the source pixel coordinates.
    p: Pixels,
    /// Stage 3: the four bilinear taps (column, row, weight) where `fast`, else the lane is
    /// left to [`Ctx::texel`].
    ti: [[u32; LANES]; 4],
    tj: [[u32; LANES]; 4],
    wt: [[f32; LANES]; 4],
    fast: [bool; LANES],
    /// Stage 4: per tap, its texel's index in the source, row-major.
    at: [[u32; LANES]; 4],
    /// Stage 4: per tap, its weight over the taps' total, and (S2L2 method) the gain times
    /// that weight, `(gr, gi)`; whether the lane is fast and the total positive (a fast
    /// lane that is not live is zero).
    gw: [[f32; LANES]; 4],
    gr: [[f32; LANES]; 4],
    gi: [[f32; LANES]; 4],
    live: [bool; LANES],
    /// Stage 1: the target's `c_m` there (S2L2 method), one array per component.
    ctt: [[f32; LANES]; 10],
    /// Stage 4 scratch, one array per component: the target's [`turned`] `c_m`,
    /// a tap's `c_m`, and for a separable source its row's `c_m` and its two columns' phases.
    ctp: [[f32; LANES]; 10],
    ck: [[f32; LANES]; 10],
    base: [[f32; LANES]; 10],
    phase: [[[f32; LANES]; 4]; 2],
}

impl Lanes {
    fn new() -> Box<Self> {
        Box::new(Self {
            d: Dirs::default(),
            p: Pixels::default(),
            ti: [[0; LANES]; 4],
            tj: [[0; LANES]; 4],
            wt: [[0.0; LANES]; 4],
            fast: [false; LANES],
            at: [[0; LANES]; 4],
            gw: [[0.0; LANES]; 4],
            gr: [[0.0; LANES]; 4],
            gi: [[0.0; LANES]; 4],
            live: [false; LANES],
            ctt: [[0.0; LANES]; 10],
            ctp: [[0.0; LANES]; 10],
            ck: [[0.0; LANES]; 10],
            base: [[0.0; LANES]; 10],
            phase: [[[0.0; LANES]; 4]; 2],
        })
    }
}

/// `⌊x⌋` as [`floor`] for `|x| < 2³⁰`, in `i32`; any other `x` (NaN included) gives 0.
/// Branch-free without a saturating conversion, so that lane loops of it vectorize.
#[inline(always)]
fn floor32(x: f32) -> i32 {
    let x = if x.abs() < 1073741824.0 { x } else { 0.0 };
    // SAFETY: `x` is finite and |x| < 2³⁰, so its truncation is an `i32`.
    let i = unsafe { x.to_int_unchecked::<i32>() };
    i - i32::from((i as f32) > x)
}

impl Ctx<'_> {
    /// Stage 3 of [`Ctx::block_row`] for lanes `0..n`: the bilinear taps of
    /// [`Ctx::push_taps`] where [`Ctx::interior`] holds, as a lane loop; `inside(px, i0, j0)`
    /// is `interior` for the source mapping, as `(holds, first column, second column)`.
    #[inline(always)]
    fn lane_taps(
        &self,
        s: &mut Lanes,
        n: usize,
        inside: impl Fn(f32, i32, i32) -> (bool, i32, i32),
    ) {
        let n = n.min(LANES);
        for l in 0..n {
            let (px, py) = (s.p.x[l], s.p.y[l]);
            let (fx, fy) = (px - 0.5, py - 0.5);
            // Small enough for `floor32` (false for NaN); others go to the scalar path.
            let small = fx.abs() < 1e9 && fy.abs() < 1e9;
            let (fx, fy) = if small { (fx, fy) } else { (0.0, 0.0) };
            let (i0, j0) = (floor32(fx), floor32(fy));
            let (tx, ty) = (fx - i0 as f32, fy - j0 as f32);
            s.wt[0][l] = (1.0 - tx) * (1.0 - ty);
            s.wt[1][l] = tx * (1.0 - ty);
            s.wt[2][l] = (1.0 - tx) * ty;
            s.wt[3][l] = tx * ty;
            let (ok, a, b) = inside(px, i0, j0);
            let fast = s.p.ok[l] && small && ok;
            s.fast[l] = fast;
            // Texel (0, 0) where not fast, so that stage 4 may read every lane.
            let (a, b, j0) = if fast { (a, b, j0) } else { (0, 0, 0) };
            let (a, b, j0) = (a as u32, b as u32, j0 as u32);
            s.ti[0][l] = a;
            s.ti[1][l] = b;
            s.ti[2][l] = a;
            s.ti[3][l] = b;
            s.tj[0][l] = j0;
            s.tj[1][l] = j0;
            s.tj[2][l] = if fast { j0 + 1 } else { 0 };
            s.tj[3][l] = if fast { j0 + 1 } else { 0 };
        }
    }

    /// Output texels `cols` (at most [`LANES`]) of row `start` (`row`: the row's values) with the
    /// bilinear filter, as a struct-of-arrays pipeline whose stages are lane loops: (1)
    /// directions and target `c_m`, (2) source pixel coordinates, (3) bilinear taps, with
    /// the lanes whose taps are not four plain texels (seams, face edges, disc rims, poles,
    /// unmapped or non-finite points) flagged, (4) gather and accumulate; flagged lanes are
    /// done by [`Ctx::texel`]. The same operations as [`Ctx::texel`], so the same bits. Writes
    /// every texel of `cols` (whatever `row` held) and reads none.
    #[inline(always)]
    fn block_row(
        &self,
        start: &RowStart,
        cols: core::ops::Range<usize>,
        row: &mut [f32],
        s: &mut Lanes,
        taps: &mut [Tap; MAX_TAPS],
        level: Level,
    ) {
        let (i0, n) = (cols.start, cols.len().min(LANES));
        // The block's output lines, asked of the cache: their misses overlap the stages,
        // not the stores at the end (a hint, no effect on results).
        prefetch(&row[i0 * 4 * self.nc..(i0 + n) * 4 * self.nc], 16);
        self.block_lanes(start, i0, n, s, level);
        match self.nc {
            1 => self.write_lanes::<4>(start, i0, n, row, s, taps, level),
            3 => self.write_lanes::<12>(start, i0, n, row, s, taps, level),
            _ => self.write_lanes::<0>(start, i0, n, row, s, taps, level),
        }
    }

    /// Stages 1–4 of [`Ctx::block_row`] for its texels `i0..i0 + n` of row `start`, into `s`.
    #[inline(always)]
    fn block_lanes(&self, start: &RowStart, i0: usize, n: usize, s: &mut Lanes, level: Level) {
        let s2l2 = self.opts.method == Method::S2l2;
        self.to_t.directions(start, i0, n, &mut s.d);
        if s2l2 {
            self.to_t.coeffs_lanes(start, i0, n, &s.d, &mut s.ctt);
        }
        self.src_t.lookup().pixels(&s.d, n, &mut s.p);
        let (ws, hs) = (self.src.image.width(), self.src.image.height());
        let (wi, hi) = (ws as i32, hs as i32);
        // Coordinates small enough for `floor32`, texel indices for `u32` (`Lanes::at`).
        if ws >= 1 << 30 || hs >= 1 << 30 || ws as u64 * hs as u64 > 1 << 32 {
            s.fast = [false; LANES];
        } else {
            match self.src.spec.mapping {
                Mapping::Equirect => self.lane_taps(s, n, |_, i0, j0| {
                    let ok = j0 >= 0 && j0 + 1 < hi && i0 >= -1 && i0 < wi;
                    let a = if i0 < 0 { i0 + wi } else { i0 };
                    let b = if i0 + 1 >= wi { i0 + 1 - wi } else { i0 + 1 };
                    (ok, a, b)
                }),
                Mapping::CubeMap => {
                    let nf = hi as f32;
                    self.lane_taps(s, n, |px, i0, j0| {
                        // `((px / nf) as i32).clamp(0, 5)` (NaN: 0), without the
                        // saturating conversion, so that the lane loop vectorizes.
                        let q = px / nf;
                        let q = if q >= 0.0 { q.min(5.0) } else { 0.0 };
                        // SAFETY: 0 ≤ q ≤ 5.
                        let face = unsafe { q.to_int_unchecked::<i32>() };
                        let ok =
                            i0 >= face * hi && i0 + 1 < (face + 1) * hi && j0 >= 0 && j0 + 1 < hi;
                        (ok, i0, i0 + 1)
                    });
                }
                Mapping::Octahedral | Mapping::Perspective(_) => {
                    self.lane_taps(s, n, |_, i0, j0| {
                        let ok = i0 >= 0 && i0 + 1 < wi && j0 >= 0 && j0 + 1 < hi;
                        (ok, i0, i0 + 1)
                    });
                }
                _ => s.fast = [false; LANES],
            }
        }
        self.lane_gains(s, n, level);
    }

    /// The end of [`Ctx::block_row`]: writes its texels `i0..i0 + n` of `row`, `L = 4 ·
    /// channels` floats each (or `4 · self.nc` where `L = 0`). A live lane's sum is stored by
    /// [`Ctx::set_lane`]; the others are zeroed and, where not fast, given the taps of
    /// [`Ctx::texel`], which adds into zeros.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn write_lanes<const L: usize>(
        &self,
        start: &RowStart,
        i0: usize,
        n: usize,
        row: &mut [f32],
        s: &Lanes,
        taps: &mut [Tap; MAX_TAPS],
        level: Level,
    ) {
        let texel_len = if L > 0 { L } else { 4 * self.nc };
        // The source's texels, whole (none where `L = 0`): `set_lane` reads them unchecked.
        let data: &[[f32; L]] = if L > 0 {
            self.src.image.data().as_chunks::<L>().0
        } else {
            &[]
        };
        assert!(L == 0 || data.len() == self.src.image.width() * self.src.image.height());
        if L > 0 && s.live[..n].iter().all(|&live| live) {
            // Every lane live (most blocks): one tight loop over whole texels.
            let (outs, _) = row[i0 * L..(i0 + n) * L].as_chunks_mut::<L>();
            for (l, out) in outs.iter_mut().enumerate() {
                self.set_lane::<L>(data, s, l, out, level);
            }
            return;
        }
        let outs = row[i0 * texel_len..(i0 + n) * texel_len].chunks_exact_mut(texel_len);
        for (l, out) in outs.enumerate() {
            if s.live[l] {
                if L > 0 {
                    self.set_lane::<L>(data, s, l, out, level);
                } else {
                    out.fill(0.0);
                    self.add_lane_any(s, l, out);
                }
                continue;
            }
            out.fill(0.0);
            if s.d.ok[l] && !s.fast[l] {
                let ct = if self.opts.method == Method::S2l2 {
                    core::array::from_fn(|m| s.ctt[m][l])
                } else {
                    [0.0; 10]
                };
                self.texel(i0 + l, start.j, s.d.get(l), &ct, out, taps);
            }
        }
    }

    /// Stage 4 of [`Ctx::block_row`] for lanes `0..n`, as lane loops: the taps' weights
    /// over their total and, in the S2L2 method, their weighted gains (the source's `c_m`
    /// gathered per tap into one array per component first) — [`Ctx::accumulate`]'s
    /// operations, so its bits. Lanes that are not fast read texel (0, 0) and are not used.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // lane loops over parallel arrays
    fn lane_gains(&self, s: &mut Lanes, n: usize, level: Level) {
        let n = n.min(LANES);
        let (ws, hs) = (self.src.image.width(), self.src.image.height());
        // Each tap's column and row clamped to the source (a no-op for the taps of
        // `lane_taps`), so that they index its columns and rows and `at` its texels: the
        // gathers below and [`Ctx::set_lane`] read them unchecked.
        let last_index = |len: usize| u32::try_from(len - 1).unwrap_or(u32::MAX);
        let (wl, hl) = (last_index(ws), last_index(hs));
        // In `u32`, so that the loop vectorizes: exact where the source has at most 2³²
        // texels (else no lane is fast, `block_row`), and below the texel count always.
        let wu = ws as u32;
        for k in 0..4 {
            for l in 0..n {
                let (i, j) = (s.ti[k][l].min(wl), s.tj[k][l].min(hl));
                s.ti[k][l] = i;
                s.tj[k][l] = j;
                s.at[k][l] = j.wrapping_mul(wu).wrapping_add(i);
            }
        }
        prefetch_taps(self.src.image.data(), 4 * self.nc, s, n);
        if let SourceCoeffs::Table(t) = &self.coeffs {
            prefetch_taps(t, 10, s, n);
        }
        for l in 0..n {
            let w = [s.wt[0][l], s.wt[1][l], s.wt[2][l], s.wt[3][l]];
            let total: f32 = w.iter().sum();
            s.live[l] = s.fast[l] && !(total.is_nan() || total <= 0.0);
            let inv = 1.0 / total;
            for k in 0..4 {
                s.gw[k][l] = w[k] * inv;
            }
        }
        if self.opts.method != Method::S2l2 {
            return;
        }
        for l in 0..n {
            let ctp = turned(&core::array::from_fn(|m| s.ctt[m][l]));
            for m in 0..10 {
                s.ctp[m][l] = ctp[m];
            }
        }
        for k in 0..4 {
            match &self.coeffs {
                SourceCoeffs::Table(t) => {
                    let t = &t.as_chunks::<10>().0[..ws * hs];
                    // SAFETY: `at < ws · hs` (the clamp above).
                    gather(
                        level,
                        n,
                        |l| unsafe { t.get_unchecked(s.at[k][l] as usize) },
                        &mut s.ck,
                    );
                }
                SourceCoeffs::Separable { sep, rows } => {
                    let (rows, phases) = (&rows[..hs], &sep.phases()[..ws]);
                    // Taps 0, 1 share row j0 and taps 2, 3 row j0 + 1; taps 0, 2 share
                    // column a and taps 1, 3 column b (`lane_taps`).
                    if k % 2 == 0 {
                        // SAFETY: `tj < hs` (the clamp above).
                        let row = |l: usize| unsafe { rows.get_unchecked(s.tj[k][l] as usize) };
                        gather(level, n, row, &mut s.base);
                    }
                    if k < 2 {
                        // SAFETY: `ti < ws` (the clamp above).
                        let col = |l: usize| unsafe { phases.get_unchecked(s.ti[k][l] as usize) };
                        gather(level, n, col, &mut s.phase[k]);
                    }
                    // The tap's c_m rotated and its gain in one loop (no round trip
                    // through `ck`).
                    for l in 0..n {
                        let b: Coeffs = core::array::from_fn(|m| s.base[m][l]);
                        let p = core::array::from_fn(|q| s.phase[k % 2][q][l]);
                        set_gain(s, k, l, &rotate(&b, p));
                    }
                    continue;
                }
                SourceCoeffs::None => return,
            }
            for l in 0..n {
                let ck: Coeffs = core::array::from_fn(|m| s.ck[m][l]);
                set_gain(s, k, l, &ck);
            }
        }
    }

    /// Stage 4's last step for fast lane `l` ([`Ctx::lane_gains`] done): writes its four taps
    /// into `out` (`L = 4 · channels` floats, 4 or 12), the sum [`Ctx::accumulate`] adds into
    /// zeros. The taps are summed from +0 in registers and stored, never read: the same
    /// bits, as `+0 + t` is never `−0`, so every partial sum is the one [`Ctx::accumulate`]
    /// stores, and so is `+0` plus the total. `data`: the source's texels (all of them).
    #[inline(always)]
    fn set_lane<const L: usize>(
        &self,
        data: &[[f32; L]],
        s: &Lanes,
        l: usize,
        out: &mut [f32],
        level: Level,
    ) {
        debug_assert!(L == 4 * self.nc);
        // SAFETY: `data` holds the source's texels (checked by the caller, `write_lanes`),
        // each entry of `s.at` at most the last (`lane_gains` clamps its column and row).
        let texel = |k: usize| unsafe { data.get_unchecked(s.at[k][l] as usize) };
        if self.opts.method == Method::S2l2 {
            let lane = |a: &[[f32; LANES]; 4]| core::array::from_fn(|k| a[k][l]);
            let taps = [texel(0), texel(1), texel(2), texel(3)];
            if avx_sum::<L>(level, out, taps, lane(&s.gw), lane(&s.gr), lane(&s.gi)) {
                return;
            }
        }
        let mut acc = [0.0f32; L];
        match self.opts.method {
            Method::S2l2 => {
                for k in 0..4 {
                    add_s2l2(&mut acc, texel(k), s.gw[k][l], s.gr[k][l], s.gi[k][l]);
                }
            }
            Method::Naive => {
                for k in 0..4 {
                    add_plain(&mut acc, texel(k), s.gw[k][l]);
                }
            }
        }
        let out = &mut out[..L];
        out.copy_from_slice(&acc);
        if self.opts.method == Method::Naive {
            self.naive_turn(s.d.get(l), out);
        }
    }

    /// [`Ctx::set_lane`] for any number of channels, adding into `out` (zeroed) tap by tap.
    #[inline(always)]
    fn add_lane_any(&self, s: &Lanes, l: usize, out: &mut [f32]) {
        let len = 4 * self.nc;
        let out = &mut out[..len];
        let data = self.src.image.data();
        let texel = |k: usize| &data[s.at[k][l] as usize * len..][..len];
        match self.opts.method {
            Method::S2l2 => {
                for k in 0..4 {
                    add_s2l2(out, texel(k), s.gw[k][l], s.gr[k][l], s.gi[k][l]);
                }
            }
            Method::Naive => {
                for k in 0..4 {
                    add_plain(out, texel(k), s.gw[k][l]);
                }
                self.naive_turn(s.d.get(l), out);
            }
        }
    }
}

/// Output rows `j0…` of the map (`band`) to fill.
struct Band<'a, 'b> {
    ctx: &'a Ctx<'b>,
    j0: usize,
    w: usize,
    band: &'a mut [f32],
}

impl Job for Band<'_, '_> {
    /// Fills the band in blocks of `BLOCK` columns of its rows, whose source footprint is
    /// compact (inlined into each level's `#[target_feature]` clone of the batch dispatch).
    #[inline(always)]
    fn run(self, level: Level) {
        let Band { ctx, j0, w, band } = self;
        let to = &ctx.to_t;
        let s2l2 = ctx.opts.method == Method::S2l2;
        let texel_len = ctx.nc * 4;
        let mut taps = [(0u32, 0u32, 0.0f32); MAX_TAPS];
        let starts: Vec<_> = (0..band.len() / (w * texel_len))
            .map(|r| to.row(j0 + r, s2l2))
            .collect();
        if ctx.pipeline && ctx.opts.filter == Filter::Bilinear {
            // [`Ctx::block_row`] writes every texel and reads none.
            let mut lanes = Lanes::new();
            for i0 in (0..w).step_by(BLOCK) {
                for (start, row) in starts.iter().zip(band.chunks_exact_mut(w * texel_len)) {
                    let cols = i0..w.min(i0 + BLOCK);
                    ctx.block_row(start, cols, row, &mut lanes, &mut taps, level);
                }
            }
            return;
        }
        // The other filters add into the band, and texels without a direction stay zero: a
        // reused output ([`resample_into`]) is zeroed first. In a fresh one (zeros already)
        // each page's first touch is made a write, of a zero it holds, one float every 4 KiB
        // and the last: a read would map the shared zero page, whose copy on the first write
        // then flushes that page's TLB entry on every thread of the process.
        if ctx.zeroed {
            let last = band.len().saturating_sub(1);
            for i in (0..band.len()).step_by(1024).chain([last]) {
                band[i] = 0.0;
            }
        } else {
            band.fill(0.0);
        }
        for i0 in (0..w).step_by(BLOCK) {
            for (start, row) in starts.iter().zip(band.chunks_exact_mut(w * texel_len)) {
                for i in i0..(i0 + BLOCK).min(w) {
                    let Some((d, ct)) = ctx.target(start, i) else {
                        continue;
                    };
                    let out = &mut row[i * texel_len..(i + 1) * texel_len];
                    ctx.texel(i, start.j, d, &ct, out, &mut taps);
                }
            }
        }
    }
}

/// Rows `j0…` of the source's `c_m` table (`rows`: 10 per texel; texels without a
/// direction stay zero), computed as the pipeline's stage 1 is: directions and
/// coefficients as lane loops ([`Texels::directions`], [`texels::Field::coeffs_lanes`]),
/// so [`texels::Field::coeffs`]' bits.
struct TableRows<'a> {
    texels: &'a Texels,
    /// The source's width.
    w: usize,
    j0: usize,
    rows: &'a mut [f32],
}

impl Job for TableRows<'_> {
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // lane loops over parallel arrays
    fn run(self, level: Level) {
        let TableRows {
            texels,
            w,
            j0,
            rows,
        } = self;
        let (mut d, mut c) = (Dirs::default(), [[0.0f32; LANES]; 10]);
        for (r, row) in rows.chunks_exact_mut(w * 10).enumerate() {
            let start = texels.row(j0 + r, false);
            for i0 in (0..w).step_by(LANES) {
                let n = (w - i0).min(LANES);
                texels.directions(&start, i0, n, &mut d);
                texels.field().coeffs_lanes(&d, n, &mut c);
                // Texels without a direction are zero (none, in most maps).
                if d.ok[..n].contains(&false) {
                    for l in (0..n).filter(|&l| !d.ok[l]) {
                        for cm in c.iter_mut() {
                            cm[l] = 0.0;
                        }
                    }
                }
                scatter(level, n, &c, &mut row[i0 * 10..(i0 + n) * 10]);
            }
        }
    }
}

/// `dst[10 l + m] = src[m][l]` for lanes `0..n` (`dst`: their `10 n` floats, rows of a
/// `c_m` table), with the batch kernels' AVX transposes for a full block at the AVX levels
/// (only bits move: the same table at every level).
#[inline(always)]
fn scatter(level: Level, n: usize, src: &[[f32; LANES]; 10], dst: &mut [f32]) {
    let n = n.min(LANES);
    let dst = &mut dst[..n * 10];
    #[cfg(target_arch = "x86_64")]
    if level != Level::Portable && n == LANES {
        // SAFETY: the AVX levels run only where the CPU has AVX (`dispatch`); `dst` holds
        // the block's `LANES · 10` floats.
        unsafe { crate::batch::scatter_items(src, dst.as_mut_ptr()) };
        return;
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = level;
    for (l, out) in dst.chunks_exact_mut(10).enumerate() {
        for (m, o) in out.iter_mut().enumerate() {
            *o = src[m][l];
        }
    }
}

/// `dst[m][l] = item(l)[m]` for lanes `0..n`: a gather of stage 4 ([`Ctx::lane_gains`]),
/// with the batch kernels' AVX transposes at the AVX levels (only bits move: the same
/// results at every level). Lanes past `n` may be overwritten and are not read.
#[inline(always)]
fn gather<'a, const S: usize>(
    level: Level,
    n: usize,
    item: impl Fn(usize) -> &'a [f32; S],
    dst: &mut [[f32; LANES]; S],
) {
    let n = n.min(LANES);
    #[cfg(target_arch = "x86_64")]
    if level != Level::Portable && n > 0 {
        // SAFETY: the AVX levels run only where the CPU has AVX (`dispatch`); every item
        // holds its `S` floats.
        unsafe {
            if n == LANES {
                crate::batch::gather_items(|l| item(l).as_ptr(), dst);
            } else {
                // Lanes past `n` read lane n − 1's item (their own indices may be stale).
                crate::batch::gather_items(|l| item(l.min(n - 1)).as_ptr(), dst);
            }
        }
        return;
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = level;
    for l in 0..n {
        for (d, v) in dst.iter_mut().zip(item(l)) {
            d[l] = *v;
        }
    }
}

/// Stage 4: tap `k`'s weighted gain in lane `l`, `(gr, gi) = g · w` with `g` the [`gain`]
/// of the target's `c_m` (and [`turned`] `c_m`) there over the tap's `ck`.
#[inline(always)]
fn set_gain(s: &mut Lanes, k: usize, l: usize, ck: &Coeffs) {
    let ct: Coeffs = core::array::from_fn(|m| s.ctt[m][l]);
    let ctp: Coeffs = core::array::from_fn(|m| s.ctp[m][l]);
    let (gr, gi) = gain(&ct, &ctp, ck);
    let wt = s.gw[k][l];
    s.gr[k][l] = gr * wt;
    s.gi[k][l] = gi * wt;
}

/// Asks the cache for the records of `len` floats in `data` that lanes `0..n` of `s` will
/// read (the source texels of stage 4's last step, or a source's `c_m` table entries of
/// the gains), so that their misses overlap the arithmetic before: a hint, no effect on
/// results. Each lane's taps are records `at[0], at[0] + 1` and `at[2], at[2] + 1`, the
/// first and the last float of each pair fetched.
#[inline(always)]
fn prefetch_taps(data: &[f32], len: usize, s: &Lanes, n: usize) {
    for l in 0..n.min(LANES) {
        prefetch_pairs(data, len, [s.at[0][l], s.at[2][l]]);
    }
}

/// Asks the cache for the record pairs `at[q], at[q] + 1` (records of `len` floats in
/// `data`): the first and the last float of each pair (a hint).
#[inline(always)]
fn prefetch_pairs(data: &[f32], len: usize, at: [u32; 2]) {
    for a in at {
        let first = data.as_ptr().wrapping_add(a as usize * len);
        prefetch_at(first);
        prefetch_at(first.wrapping_add(2 * len - 1));
    }
}

/// Asks the cache for every `step`-th float of `data` (a hint).
#[inline(always)]
fn prefetch(data: &[f32], step: usize) {
    for i in (0..data.len()).step_by(step) {
        prefetch_at(data[i..].as_ptr());
    }
}

/// Asks the cache for the line holding `p` (a hint: no effect on results; any address,
/// as a prefetch reads nothing and cannot fault).
#[inline(always)]
fn prefetch_at(p: *const f32) {
    // SAFETY: a prefetch reads nothing and cannot fault, whatever the address.
    #[cfg(target_arch = "x86_64")]
    unsafe {
        core::arch::x86_64::_mm_prefetch::<{ core::arch::x86_64::_MM_HINT_T0 }>(p.cast())
    };
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}

/// The sum of 10 numbers as a fixed tree (which vectorizes).
#[inline(always)]
fn sum10(p: &[f32; 10]) -> f32 {
    let q = [p[0] + p[4], p[1] + p[5], p[2] + p[6], p[3] + p[7]];
    ((q[0] + q[2]) + (q[1] + q[3])) + (p[8] + p[9])
}

/// `⌊x⌋` for finite `x` of moderate size, without a libm call.
#[inline(always)]
fn floor(x: f32) -> i64 {
    let i = x as i64;
    i - i64::from((i as f32) > x)
}

/// Runs `f(first_row, tile)` over tiles of `TILE_ROWS` rows of `data` (rows of `row_len`
/// values) on `threads` threads; `progress(rows_done)` after each tile.
fn for_rows<T: Send, F>(
    data: &mut [T],
    row_len: usize,
    threads: usize,
    progress: Option<&(dyn Fn(usize) + Sync)>,
    f: F,
) where
    F: Fn(usize, &mut [T]) + Sync,
{
    let tiles: Vec<(usize, &mut [T])> = data
        .chunks_mut(row_len * TILE_ROWS)
        .enumerate()
        .map(|(t, c)| (t * TILE_ROWS, c))
        .collect();
    let queue = Mutex::new(tiles.into_iter());
    let done = AtomicUsize::new(0);
    let work = || loop {
        let next = queue.lock().map(|mut q| q.next()).unwrap_or(None);
        let Some((row0, chunk)) = next else { break };
        let rows = chunk.len() / row_len;
        f(row0, chunk);
        let total = done.fetch_add(rows, Ordering::Relaxed) + rows;
        if let Some(p) = progress {
            p(total);
        }
    };
    let threads = threads.max(1);
    if threads == 1 {
        work();
    } else {
        std::thread::scope(|s| {
            for _ in 0..threads {
                s.spawn(work);
            }
        });
    }
}

/// Resamples `src` to a `w × h` map in `to` (see the module docs). `progress`, if given, is
/// called with the number of output rows finished so far.
///
/// ```
/// use std::sync::atomic::{AtomicUsize, Ordering};
/// use s2l2::envmap::{resample::*, sky::Field, MapSpec, Mapping};
/// // Unpolarized plus circular light is the same in every frame: reproduced in every texel,
/// // across the seam, the poles and the cube's edges.
/// let eq = MapSpec::standard(Mapping::Equirect);
/// let src = Field::Uniform { s3: 0.5 }.render(eq, 32, 16, &["R", "G", "B"]).unwrap();
/// let rows = AtomicUsize::new(0);
/// let progress = |n| _ = rows.fetch_max(n, Ordering::Relaxed);
/// let to = MapSpec::standard(Mapping::CubeMap);
/// let cube = resample(&src, to, 48, 8, Options::default(), Some(&progress)).unwrap();
/// let ok = |s: &[f32; 4]| (s[0] - 1.0).abs() < 1e-6 && s[1] == 0.0 && s[2] == 0.0;
/// assert!(cube.image.stokes_vectors().iter().all(|s| ok(s) && (s[3] - 0.5).abs() < 1e-6));
/// assert_eq!(rows.into_inner(), 8); // every row reported
/// ```
pub fn resample(
    src: &EnvMap,
    to: MapSpec,
    w: usize,
    h: usize,
    opts: Options,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<EnvMap, ResampleError> {
    resample_with(src, to, w, h, opts, progress, Build::detected())
}

/// [`resample`] into an existing map, in place of its texels: `dst.spec` is the target, its
/// image's size the output size, and its channels must be `src`'s (names, in order), else
/// [`ResampleError::Channels`]. Every texel of `dst` is written, with [`resample`]'s bits.
/// Nothing is allocated for the output, so a caller that resamples repeatedly (frames of
/// an animation, batches of training data) into one map takes its pages' first-touch
/// faults once, not on every call (`s2l2 bench --resample` times both; `docs/envmaps.md`).
///
/// ```
/// use s2l2::envmap::{resample::*, sky::Field, EnvMap, MapSpec, StokesImage};
/// let sky = |s3| Field::Uniform { s3 }.render("equirect".parse().unwrap(), 32, 16, &["Y"]);
/// let to: MapSpec = "cube".parse().unwrap();
/// let mut dst = EnvMap::new(StokesImage::zeros(48, 8, &["Y"]).unwrap(), to).unwrap();
/// for s3 in [0.25, -0.5] {
///     let src = sky(s3).unwrap();
///     resample_into(&src, &mut dst, Options::default(), None).unwrap();
///     assert_eq!(dst, resample(&src, to, 48, 8, Options::default(), None).unwrap());
/// }
/// let rgb = Field::Uniform { s3: 0.0 }.render("equirect".parse().unwrap(), 32, 16, &["R", "G", "B"]);
/// let err = resample_into(&rgb.unwrap(), &mut dst, Options::default(), None).unwrap_err();
/// assert!(matches!(err, ResampleError::Channels { .. }));
/// ```
pub fn resample_into(
    src: &EnvMap,
    dst: &mut EnvMap,
    opts: Options,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<(), ResampleError> {
    fill(src, dst, false, opts, progress, Build::detected())
}

/// Which build of the block loop [`resample_with`] runs.
#[derive(Clone, Copy, Debug)]
struct Build {
    /// The dispatch level (a supported one: [`dispatch`] runs it unchecked).
    level: Level,
    /// The lane pipeline for the bilinear filter ([`Ctx::block_row`]), else per texel.
    pipeline: bool,
}

impl Build {
    /// The public functions' build: this CPU's level, the pipeline.
    fn detected() -> Self {
        Build {
            level: Level::detect(),
            pipeline: true,
        }
    }
}

/// [`resample`], with the given build of the block loop.
fn resample_with(
    src: &EnvMap,
    to: MapSpec,
    w: usize,
    h: usize,
    opts: Options,
    progress: Option<&(dyn Fn(usize) + Sync)>,
    build: Build,
) -> Result<EnvMap, ResampleError> {
    to.mapping
        .check_size(w, h)
        .map_err(ResampleError::Mapping)?;
    let names: Vec<&str> = src.image.channels().iter().map(String::as_str).collect();
    let image = StokesImage::zeros(w, h, &names).map_err(ResampleError::Image)?;
    let mut out = EnvMap { image, spec: to };
    fill(src, &mut out, true, opts, progress, build)?;
    Ok(out)
}

/// Every texel of `dst` resampled from `src` (its spec, size and channels checked), with
/// the given build of the block loop; `zeroed`: `dst` holds zeros only.
fn fill(
    src: &EnvMap,
    dst: &mut EnvMap,
    zeroed: bool,
    opts: Options,
    progress: Option<&(dyn Fn(usize) + Sync)>,
    build: Build,
) -> Result<(), ResampleError> {
    let (to, w, h) = (dst.spec, dst.image.width(), dst.image.height());
    to.mapping
        .check_size(w, h)
        .map_err(ResampleError::Mapping)?;
    if dst.image.channels() != src.image.channels() {
        return Err(ResampleError::Channels {
            source: src.image.channels().to_vec(),
            target: dst.image.channels().to_vec(),
        });
    }
    let ctx = context(src, to, w, h, opts, build, zeroed);
    let texel_len = ctx.nc * 4;
    for_rows(
        dst.image.data_mut(),
        w * texel_len,
        opts.threads,
        progress,
        |j0, band| {
            let job = Band {
                ctx: &ctx,
                j0,
                w,
                band,
            };
            dispatch(build.level, job);
        },
    );
    Ok(())
}

/// The resampling context of `src` to a `w × h` map in `to` (the target's size checked by
/// the caller): texels, fields and the source's `c_m`, the table filled on `opts.threads`
/// threads at `build.level`.
fn context(
    src: &EnvMap,
    to: MapSpec,
    w: usize,
    h: usize,
    opts: Options,
    build: Build,
    zeroed: bool,
) -> Ctx<'_> {
    let nc = src.image.channels().len();
    let (ws, hs) = (src.image.width(), src.image.height());
    let threads = opts.threads.max(1);
    let src_t = Texels::new(src.spec.mapping, src.spec.field, ws, hs);
    let coeffs = if opts.method == Method::Naive {
        SourceCoeffs::None
    } else if let Some(sep) = src_t.separable() {
        SourceCoeffs::Separable {
            sep: sep.clone(),
            rows: (0..hs).map(|j| src_t.row_base(j)).collect(),
        }
    } else {
        let mut table = vec![0.0f32; ws * hs * 10];
        for_rows(&mut table, ws * 10, threads, None, |j0, rows| {
            let job = TableRows {
                texels: &src_t,
                w: ws,
                j0,
                rows,
            };
            dispatch(build.level, job);
        });
        SourceCoeffs::Table(table)
    };
    let box_n = opts.box_n.unwrap_or_else(|| {
        let ratio = ((ws * hs) as f64 / (w * h) as f64).sqrt().ceil();
        ratio as usize
    });
    Ctx {
        src,
        opts,
        box_n: box_n.clamp(1, MAX_BOX),
        src_t,
        to_t: Texels::new(to.mapping, to.field, w, h),
        nc,
        coeffs,
        pipeline: build.pipeline,
        zeroed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::envmap::sky::Field as Sky;

    /// `sky` rendered, with a circular part `s3` that differs from texel to texel and
    /// channel to channel (the sky has none), so that every component is checked.
    fn render(sky: &Sky, spec: MapSpec, w: usize, h: usize, ch: &[&str]) -> EnvMap {
        let mut m = sky.render(spec, w, h, ch).unwrap();
        for (i, s) in m.image.data_mut().chunks_exact_mut(4).enumerate() {
            s[3] = ((i * 7919) % 1000) as f32 / 2000.0 - 0.25;
        }
        m
    }

    /// The levels this CPU supports besides the portable one.
    fn other_levels() -> impl Iterator<Item = Level> {
        Level::ALL
            .into_iter()
            .filter(|&l| l != Level::Portable && l.is_supported())
    }

    /// Every supported level's build of the block loop (AVX2 + FMA, AVX-512) gives the
    /// portable build's bits.
    #[test]
    fn every_level_gives_the_portable_bits() {
        let sky = Sky::Rayleigh {
            sun: [0.3, -0.5, 0.81],
        };
        let eq = MapSpec::standard(Mapping::Equirect);
        let cube = MapSpec::standard(Mapping::CubeMap);
        let a = render(&sky, eq, 64, 32, &["R", "G", "B"]);
        let b = render(&sky, cube, 96, 16, &["Y"]);
        for (src, to, w, h) in [(&a, cube, 96, 16), (&b, eq, 64, 32)] {
            for method in [Method::S2l2, Method::Naive] {
                for filter in [Filter::Nearest, Filter::Bilinear, Filter::Box] {
                    let opts = Options {
                        method,
                        filter,
                        threads: 1,
                        box_n: None,
                    };
                    let run = |level| {
                        let build = Build {
                            level,
                            pipeline: true,
                        };
                        resample_with(src, to, w, h, opts, None, build).unwrap()
                    };
                    let want = bits(&run(Level::Portable));
                    for level in other_levels() {
                        assert_eq!(
                            bits(&run(level)),
                            want,
                            "{method:?} {filter:?} {to} {}",
                            level.name()
                        );
                    }
                }
            }
        }
    }

    /// A [`Plan`] gives the direct path's bits for every pair of mappings, both methods,
    /// the nearest and bilinear filters, one to three channels, one and three threads; and
    /// refuses the box filter and maps that are not its own.
    #[test]
    fn plans_give_the_direct_bits() {
        let sky = Sky::Rayleigh {
            sun: [0.3, -0.5, 0.81],
        };
        let specs: [(&str, usize, usize); 5] = [
            ("equirect", 70, 35),
            ("equirect:duff", 40, 20),
            ("cube", 96, 16),
            ("octahedral", 33, 33),
            ("hemispheres", 48, 24),
        ];
        for (a, ws, hs) in specs {
            let sa: MapSpec = a.parse().unwrap();
            for ch in [&["Y"][..], &["R", "G", "B"], &["A", "B"]] {
                let src = render(&sky, sa, ws, hs, ch);
                let other = render(&Sky::Uniform { s3: 0.25 }, sa, ws, hs, ch);
                for (b, w, h) in specs {
                    let sb: MapSpec = b.parse().unwrap();
                    for method in [Method::S2l2, Method::Naive] {
                        for filter in [Filter::Nearest, Filter::Bilinear] {
                            for threads in [1, 3] {
                                let opts = Options {
                                    method,
                                    filter,
                                    threads,
                                    box_n: None,
                                };
                                let plan = Plan::new(&src, sb, w, h, opts).unwrap();
                                let mut dst = resample(&other, sb, w, h, opts, None).unwrap();
                                for m in [&src, &other] {
                                    plan.apply(m, &mut dst).unwrap();
                                    let want = resample(m, sb, w, h, opts, None).unwrap();
                                    let what = format!("{a} → {b} {method:?} {filter:?} {ch:?}");
                                    assert_eq!(bits(&dst), bits(&want), "{what}");
                                }
                            }
                        }
                    }
                }
            }
        }
        let eq = MapSpec::standard(Mapping::Equirect);
        let src = render(&sky, eq, 32, 16, &["Y"]);
        let opts = Options {
            threads: 1,
            ..Default::default()
        };
        let boxed = Options {
            filter: Filter::Box,
            ..opts
        };
        assert_eq!(
            Plan::new(&src, eq, 16, 8, boxed),
            Err(ResampleError::PlanFilter)
        );
        let plan = Plan::new(&src, eq, 16, 8, opts).unwrap();
        let mut dst = resample(&src, eq, 16, 8, opts, None).unwrap();
        let wider = render(&sky, eq, 34, 16, &["Y"]);
        let rgb = render(&sky, eq, 32, 16, &["R", "G", "B"]);
        let cube = render(&sky, MapSpec::standard(Mapping::CubeMap), 96, 16, &["Y"]);
        for m in [&wider, &rgb, &cube] {
            let e = plan.apply(m, &mut dst).unwrap_err();
            assert!(matches!(e, ResampleError::NotPlanned { .. }), "{e}");
        }
        let mut small = resample(&src, eq, 8, 4, opts, None).unwrap();
        let e = plan.apply(&src, &mut small).unwrap_err();
        assert!(matches!(e, ResampleError::NotPlanned { .. }), "{e}");
        assert_eq!(plan.bytes(), 16 * 8 * 76);
    }

    fn bits(m: &EnvMap) -> Vec<u32> {
        m.image.data().iter().map(|v| v.to_bits()).collect()
    }

    /// The lane pipeline of the bilinear filter gives the per-texel path's bits, for every
    /// pair of mappings (seams, poles, face edges, folds and disc rims included), both
    /// methods, one to three channels, every supported level.
    #[test]
    fn pipeline_and_per_texel_agree() {
        let sky = Sky::Rayleigh {
            sun: [0.3, -0.5, 0.81],
        };
        let specs = [
            "equirect",
            "equirect:phi_theta",
            "equirect:duff",
            "cube",
            "cube:theta_phi",
            "cross",
            "octahedral",
            "mirrorball",
            "hemispheres",
            "perspective/forward=1,0.2,0.1/up=0,0,1/fov=70",
        ];
        let size = |s: &str| match s.split(':').next() {
            Some("cube") => (96, 16),
            Some("cross") => (48, 36),
            Some("equirect") => (70, 35),
            Some("hemispheres") => (48, 24),
            _ => (33, 33),
        };
        for a in specs {
            let sa: MapSpec = a.parse().unwrap();
            let (ws, hs) = size(a);
            for ch in [&["Y"][..], &["R", "G", "B"], &["A", "B"]] {
                let src = render(&sky, sa, ws, hs, ch);
                for b in specs {
                    let sb: MapSpec = b.parse().unwrap();
                    let (w, h) = size(b);
                    for method in [Method::S2l2, Method::Naive] {
                        let opts = Options {
                            method,
                            filter: Filter::Bilinear,
                            threads: 1,
                            box_n: None,
                        };
                        let run = |level, pipeline| {
                            let build = Build { level, pipeline };
                            bits(&resample_with(&src, sb, w, h, opts, None, build).unwrap())
                        };
                        let want = run(Level::Portable, false);
                        assert_eq!(
                            run(Level::Portable, true),
                            want,
                            "{a} → {b} {method:?} {ch:?}"
                        );
                        for level in other_levels() {
                            let l = level.name();
                            assert_eq!(run(level, true), want, "{a} → {b} {method:?} {ch:?} {l}");
                        }
                    }
                }
            }
        }
    }
}
