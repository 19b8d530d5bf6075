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
//! channels are never formed. The coefficients `c_m(F_src(−d_k))` (10 `f32` per source texel,
//! computed once with [`crate::representation::encode_direction`] of `s = (0, 1, 0, 0)`) are
//! tabulated before the output rows are filled; the target's `c_m` are computed per output
//! texel. Memory: the output image, plus 40 bytes per source texel for the table (less than
//! the 48 bytes per texel of the RGB source itself); no allocation per texel.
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
//! Work is split into tiles of rows over `threads` scoped threads.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use glam::Vec3;

use super::image::{ImageError, StokesImage};
use super::mapping::{Dir, MapSpec, Mapping, MappingError, Sampler};
use super::EnvMap;
use crate::frame_field::FrameField;
use crate::representation;

/// How to interpolate (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Frame-free: interpolate in S2L2 space.
    S2l2,
    /// Interpolate Stokes components, then rotate frames.
    Naive,
}

/// Which source texels an output texel reads (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Filter {
    /// The containing texel.
    Nearest,
    /// Bilinear over the four nearest pixel centres.
    Bilinear,
    /// Area (box) filter of `n × n` bilinear samples per output texel.
    Box,
}

/// Resampling options.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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
#[derive(Clone, Debug, PartialEq)]
pub enum ResampleError {
    /// The target size does not fit the target mapping.
    Mapping(MappingError),
    /// The output image could not be allocated.
    Image(ImageError),
}

impl core::fmt::Display for ResampleError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ResampleError::Mapping(e) => e.fmt(f),
            ResampleError::Image(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ResampleError {}

/// Rows per work tile.
const TILE_ROWS: usize = 8;
/// The largest `n` of the box filter.
const MAX_BOX: usize = 8;
const MAX_TAPS: usize = 4 * MAX_BOX * MAX_BOX;

/// The frame columns of `field` at the unit travel direction `w` (f32). For the
/// Mitsuba-perspective and cube-map fields, away from their singular set
/// (`|u × ω| > 10⁻³`), `x̂ = normalize(u × ω)`, `ŷ = ω × x̂` is computed here directly
/// (the formula of [`FrameField::columns`], without its power-of-two rescaling, which only
/// matters for extreme up vectors: `up` here is unit); the cube-map up vector is chosen by
/// the same face rule. Everywhere else [`FrameField::columns`]. `tests/envmap.rs` checks
/// the two agree.
#[inline]
pub fn frame_columns(field: FrameField, w: [f32; 3]) -> [[f32; 3]; 3] {
    let u: [f32; 3] = match field {
        FrameField::Perspective { up } => {
            let n = (up[0] * up[0] + up[1] * up[1] + up[2] * up[2]).sqrt();
            if !(n.is_finite() && n > 0.0) {
                return field.columns(w);
            }
            [(up[0] / n) as f32, (up[1] / n) as f32, (up[2] / n) as f32]
        }
        FrameField::CubeMap => {
            let [x, y, z] = w;
            let (ax, ay) = (x.abs(), y.abs());
            if z > 0.0 && z >= ax && z >= ay {
                [0.0, -1.0, 0.0]
            } else if z < 0.0 && -z >= ax && -z >= ay {
                [0.0, 1.0, 0.0]
            } else {
                [0.0, 0.0, 1.0]
            }
        }
        _ => return field.columns(w),
    };
    let c = [
        u[1] * w[2] - u[2] * w[1],
        u[2] * w[0] - u[0] * w[2],
        u[0] * w[1] - u[1] * w[0],
    ];
    let n2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    if n2.is_nan() || n2 <= 1e-6 {
        return field.columns(w);
    }
    let inv = 1.0 / n2.sqrt();
    let x = [c[0] * inv, c[1] * inv, c[2] * inv];
    let y = [
        w[1] * x[2] - w[2] * x[1],
        w[2] * x[0] - w[0] * x[2],
        w[0] * x[1] - w[1] * x[0],
    ];
    [x, y, w]
}

/// `c_m(F)` for the frame of `field` at the travel direction `w` (10 numbers: Re, Im for
/// m = −2…2), from the library's encoder.
#[inline]
fn coeffs(field: FrameField, w: Dir) -> [f32; 10] {
    let v = [w[0] as f32, w[1] as f32, w[2] as f32];
    let r = match field {
        FrameField::Perspective { .. } | FrameField::CubeMap => {
            let [a, b, c] = frame_columns(field, v);
            let m = glam::Mat3::from_cols(Vec3::from(a), Vec3::from(b), Vec3::from(c));
            representation::encode_frame(m, [0.0, 1.0, 0.0, 0.0])
        }
        _ => representation::encode_direction(Vec3::from(v), field, [0.0, 1.0, 0.0, 0.0]),
    };
    let mut c = [0.0; 10];
    c.copy_from_slice(&r[1..11]);
    c
}

struct Ctx<'a> {
    src: &'a EnvMap,
    to: MapSpec,
    opts: Options,
    box_n: usize,
    src_s: Sampler,
    to_s: Sampler,
    /// `(sin φ, cos φ)` of the output columns' centres for an equirectangular output.
    cols: Vec<(f64, f64)>,
    /// Source `c_m` per texel (S2L2 method only).
    table: Vec<f32>,
}

impl Ctx<'_> {
    /// Bilinear (or nearest) taps of the source at sample point `p`, appended to `taps`
    /// with weights scaled by `scale`.
    fn push_taps(
        &self,
        p: [f64; 2],
        scale: f32,
        taps: &mut [(usize, f32); MAX_TAPS],
        n: &mut usize,
    ) {
        let m = &self.src.spec.mapping;
        let (ws, hs) = (self.src.image.width(), self.src.image.height());
        let mut push = |i: i64, j: i64, wt: f32| {
            if wt <= 0.0 {
                return;
            }
            if let Some((a, b)) = m.tap(ws, hs, p, i, j) {
                taps[*n] = (b * ws + a, wt * scale);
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
                let (tx, ty) = ((fx - i0 as f64) as f32, (fy - j0 as f64) as f32);
                push(i0, j0, (1.0 - tx) * (1.0 - ty));
                push(i0 + 1, j0, tx * (1.0 - ty));
                push(i0, j0 + 1, (1.0 - tx) * ty);
                push(i0 + 1, j0 + 1, tx * ty);
            }
        }
    }

    /// Fills output texel `(i, j)` (`out`: its `channels · 4` values, zeroed by the caller).
    fn texel(
        &self,
        i: usize,
        j: usize,
        d: Dir,
        out: &mut [f32],
        taps: &mut [(usize, f32); MAX_TAPS],
    ) {
        let mut n = 0;
        if self.opts.filter == Filter::Box {
            let k = self.box_n;
            let scale = 1.0 / (k * k) as f32;
            for b in 0..k {
                for a in 0..k {
                    let x = i as f64 + (a as f64 + 0.5) / k as f64;
                    let y = j as f64 + (b as f64 + 0.5) / k as f64;
                    let Some(ds) = self.to_s.direction(x, y) else {
                        continue;
                    };
                    if let Some(p) = self.src_s.pixel(ds) {
                        self.push_taps(p, scale, taps, &mut n);
                    }
                }
            }
        } else if let Some(p) = self.src_s.pixel(d) {
            self.push_taps(p, 1.0, taps, &mut n);
        }
        let total: f32 = taps[..n].iter().map(|t| t.1).sum();
        if n == 0 || total.is_nan() || total <= 0.0 {
            return;
        }
        let inv = 1.0 / total;
        let nc = self.src.image.channels().len();
        let data = self.src.image.data();
        let w_t = super::mapping::travel(d);
        match self.opts.method {
            Method::S2l2 => {
                let ct = coeffs(self.to.field, w_t);
                for &(idx, wt) in &taps[..n] {
                    let ck = &self.table[idx * 10..idx * 10 + 10];
                    // g = Σ conj(ct) ck
                    let (mut gr, mut gi) = (0.0f32, 0.0f32);
                    for m in 0..5 {
                        let (ar, ai) = (ct[2 * m], ct[2 * m + 1]);
                        let (br, bi) = (ck[2 * m], ck[2 * m + 1]);
                        gr += ar * br + ai * bi;
                        gi += ar * bi - ai * br;
                    }
                    let wt = wt * inv;
                    let (gr, gi) = (gr * wt, gi * wt);
                    let px = &data[idx * nc * 4..(idx + 1) * nc * 4];
                    for (o, s) in out.chunks_exact_mut(4).zip(px.chunks_exact(4)) {
                        o[0] += wt * s[0];
                        o[1] += gr * s[1] - gi * s[2];
                        o[2] += gr * s[2] + gi * s[1];
                        o[3] += wt * s[3];
                    }
                }
            }
            Method::Naive => {
                for &(idx, wt) in &taps[..n] {
                    let wt = wt * inv;
                    let px = &data[idx * nc * 4..(idx + 1) * nc * 4];
                    for (o, s) in out.iter_mut().zip(px) {
                        *o += wt * s;
                    }
                }
                let wf = w_t.map(|c| c as f32);
                let a = frame_columns(self.src.spec.field, wf);
                let b = frame_columns(self.to.field, wf);
                let (c2, s2) = crate::stokes::double_angle(a, b);
                for o in out.chunks_exact_mut(4) {
                    let (s1, s2v) = (o[1], o[2]);
                    o[1] = c2 * s1 + s2 * s2v;
                    o[2] = c2 * s2v - s2 * s1;
                }
            }
        }
    }
}

/// `(sin φ, cos φ)` of the pixel-centre columns of a `w`-wide equirectangular map (the
/// terms of `Sampler::direction`, tabulated), or nothing when `!equirect`.
fn equirect_columns(equirect: bool, w: usize) -> Vec<(f64, f64)> {
    if !equirect {
        return Vec::new();
    }
    (0..w)
        .map(|i| (core::f64::consts::TAU * (i as f64 + 0.5) / w as f64).sin_cos())
        .collect()
}

/// `⌊x⌋` for finite `x` of moderate size, without a libm call.
#[inline]
fn floor(x: f64) -> i64 {
    let i = x as i64;
    i - i64::from((i as f64) > x)
}

/// Runs `f(row_index, row)` over the rows of `data` (rows of `row_len` values) in tiles on
/// `threads` threads; `progress(rows_done)` after each tile.
fn for_rows<F>(
    data: &mut [f32],
    row_len: usize,
    threads: usize,
    progress: Option<&(dyn Fn(usize) + Sync)>,
    f: F,
) where
    F: Fn(usize, &mut [f32]) + Sync,
{
    let tiles: Vec<(usize, &mut [f32])> = data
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
        for (r, row) in chunk.chunks_exact_mut(row_len).enumerate() {
            f(row0 + r, row);
        }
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
pub fn resample(
    src: &EnvMap,
    to: MapSpec,
    w: usize,
    h: usize,
    opts: Options,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<EnvMap, ResampleError> {
    to.mapping
        .check_size(w, h)
        .map_err(ResampleError::Mapping)?;
    let names: Vec<&str> = src.image.channels().iter().map(String::as_str).collect();
    let mut out = StokesImage::zeros(w, h, &names).map_err(ResampleError::Image)?;
    let (ws, hs) = (src.image.width(), src.image.height());
    let threads = opts.threads.max(1);
    let mut table = Vec::new();
    if opts.method == Method::S2l2 {
        table = vec![0.0f32; ws * hs * 10];
        let spec = src.spec;
        let ss = Sampler::new(spec.mapping, ws, hs);
        let src_eq = spec.mapping == Mapping::Equirect;
        let src_cols = equirect_columns(src_eq, ws);
        for_rows(&mut table, ws * 10, threads, None, |j, row| {
            let (st, ct) = (core::f64::consts::PI * (j as f64 + 0.5) / hs as f64).sin_cos();
            for i in 0..ws {
                let d = if src_eq {
                    let (sp, cp) = src_cols[i];
                    Some([st * cp, st * sp, ct])
                } else {
                    ss.direction(i as f64 + 0.5, j as f64 + 0.5)
                };
                if let Some(d) = d {
                    row[i * 10..i * 10 + 10]
                        .copy_from_slice(&coeffs(spec.field, super::mapping::travel(d)));
                }
            }
        });
    }
    let box_n = opts.box_n.unwrap_or_else(|| {
        let ratio = ((ws * hs) as f64 / (w * h) as f64).sqrt().ceil();
        ratio as usize
    });
    let equirect = to.mapping == Mapping::Equirect;
    let cols = equirect_columns(equirect, w);
    let ctx = Ctx {
        src,
        to,
        opts,
        box_n: box_n.clamp(1, MAX_BOX),
        src_s: Sampler::new(src.spec.mapping, ws, hs),
        to_s: Sampler::new(to.mapping, w, h),
        cols,
        table,
    };
    let nc = names.len();
    for_rows(out.data_mut(), w * nc * 4, threads, progress, |j, row| {
        let mut taps = [(0usize, 0.0f32); MAX_TAPS];
        // The same formula as Sampler::direction, with the column terms tabulated.
        let (st, ct) = (core::f64::consts::PI * (j as f64 + 0.5) / h as f64).sin_cos();
        for i in 0..w {
            let d = if equirect {
                let (sp, cp) = ctx.cols[i];
                Some([st * cp, st * sp, ct])
            } else {
                ctx.to_s.direction(i as f64 + 0.5, j as f64 + 0.5)
            };
            if let Some(d) = d {
                ctx.texel(i, j, d, &mut row[i * nc * 4..(i + 1) * nc * 4], &mut taps);
            }
        }
    });
    Ok(EnvMap {
        image: out,
        spec: to,
    })
}
