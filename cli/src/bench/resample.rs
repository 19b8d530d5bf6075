//! `s2l2 bench --resample`: how environment-map resampling time grows with the
//! output size and the thread count.
//!
//! Each line times [`s2l2::envmap::resample::resample`] (the public API, so a
//! faster resampler is picked up when rerun): a 1024 × 512 equirect map of the
//! analytic Rayleigh sky (channels R, G, B, in its standard θφ field) resampled
//! bilinearly into a `6n × n` cube-map strip (its cube-map field) with
//! `6n² ≈ N` output texels, by the S2L2 and the naive method, with the
//! `--threads` given. The figure is the median over samples of the wall time per
//! output texel, allocation of the output included (it is part of the call). Beside it,
//! the same resampling by [`s2l2::envmap::resample::resample_into`] into one map kept
//! across the samples (a caller that reuses its output: no allocation, no page faults).
//!
//! Beside it, the **output floor**: a fresh output of the same size (12 `f32`, 48 B per
//! texel, allocated as the resampler allocates it) written once, in row bands on the same
//! threads, timed alternately with the resampler (one floor sample after each of its
//! samples): the memory work any resampler of this output does, first-touch page
//! faults included, at this machine's speed in this run. And the **stream floor**: the
//! same writes into a buffer already written once (no page faults), i.e. the output's
//! bytes at this run's streaming write bandwidth, the limit issue 18 sets its 10× in.

use std::time::Instant;

use s2l2::envmap::mapping::{MapSpec, Mapping};
use s2l2::envmap::resample::{self, Filter, Method};
use s2l2::envmap::sky::Field;
use s2l2::envmap::EnvMap;

/// The source map's size.
pub const SOURCE: (usize, usize) = (1024, 512);

/// One measured resampling line.
#[derive(Clone, Debug)]
pub struct Line {
    /// `s2l2` or `naive`.
    pub method: &'static str,
    /// The cube face size n.
    pub face: usize,
    /// Output texels, `6n²`.
    pub texels: usize,
    /// Worker threads.
    pub threads: usize,
    /// Samples taken.
    pub samples: usize,
    /// Median ns per output texel.
    pub ns_per_texel: f64,
    /// Median ns per output texel of `resample_into` a reused map.
    pub into_ns_per_texel: f64,
    /// Median ns per output texel of the output floor (module docs), over the samples of
    /// both methods at this size.
    pub floor_ns_per_texel: f64,
    /// Median ns per output texel of the stream floor (module docs), likewise.
    pub stream_ns_per_texel: f64,
}

/// Bytes of output per texel (RGB, 4 Stokes components, `f32`).
pub const TEXEL_BYTES: usize = 3 * 4 * 4;

/// One sample of the output floor: a zeroed output of `texels` texels (as
/// [`s2l2::envmap::StokesImage::zeros`] allocates it) written once on `threads` threads;
/// the seconds it took.
fn floor_once(texels: usize, threads: usize) -> f64 {
    let t = Instant::now();
    let mut data = vec![0.0f32; texels * TEXEL_BYTES / 4];
    fill(&mut data, threads, 1.0);
    let dt = t.elapsed().as_secs_f64();
    std::hint::black_box(&data);
    dt
}

/// One sample of the stream floor: `data` (already written) written again; the seconds.
pub fn stream_once(data: &mut [f32], threads: usize, v: f32) -> f64 {
    let t = Instant::now();
    fill(data, threads, v);
    let dt = t.elapsed().as_secs_f64();
    std::hint::black_box(&data);
    dt
}

/// `data` filled with `v` in one band per thread (on this thread where `threads` ≤ 1, as
/// the resampler runs one thread).
pub fn fill(data: &mut [f32], threads: usize, v: f32) {
    if threads <= 1 {
        data.fill(v);
        return;
    }
    let band = data.len().div_ceil(threads).max(1);
    std::thread::scope(|s| {
        for chunk in data.chunks_mut(band) {
            s.spawn(move || chunk.fill(v));
        }
    });
}

/// The source map: the Rayleigh sky, sun at elevation 35°, azimuth 30°.
fn source() -> Result<EnvMap, String> {
    let (e, a) = (35f64.to_radians(), 30f64.to_radians());
    let sun = [e.cos() * a.cos(), e.cos() * a.sin(), e.sin()];
    Field::Rayleigh { sun }
        .render(
            MapSpec::standard(Mapping::Equirect),
            SOURCE.0,
            SOURCE.1,
            &["R", "G", "B"],
        )
        .map_err(|e| e.to_string())
}

/// The cube face size whose strip has the texel count nearest `n` (at least 1).
#[must_use]
pub fn face_for(n: usize) -> usize {
    ((n as f64 / 6.0).sqrt().round() as usize).max(1)
}

/// Times both methods at every size (`sizes` are target texel counts).
pub fn run(sizes: &[usize], threads: usize, quick: bool) -> Result<Vec<Line>, String> {
    let src = source()?;
    let to = MapSpec::standard(Mapping::CubeMap);
    let mut out = Vec::new();
    for &n in sizes {
        let face = face_for(n);
        let texels = 6 * face * face;
        // About 2e7 texels of work per line at most, at least one sample.
        let base = if quick { 3 } else { 7 };
        let samples = (2e7 / texels as f64).ceil().clamp(1.0, base as f64) as usize;
        let (mut floor, mut stream) = (Vec::new(), Vec::new());
        let mut warm = vec![0.0f32; texels * TEXEL_BYTES / 4];
        fill(&mut warm, threads, 0.5);
        let first = out.len();
        for (method, name) in [(Method::S2l2, "s2l2"), (Method::Naive, "naive")] {
            let opts = resample::Options {
                method,
                filter: Filter::Bilinear,
                threads,
                box_n: None,
            };
            let once = || -> Result<f64, String> {
                let t = Instant::now();
                let m = resample::resample(&src, to, 6 * face, face, opts, None)
                    .map_err(|e| e.to_string())?;
                let dt = t.elapsed().as_secs_f64();
                std::hint::black_box(&m);
                Ok(dt)
            };
            // The warm-up call, whose output is the map `resample_into` writes on every sample.
            let mut dst = resample::resample(&src, to, 6 * face, face, opts, None)
                .map_err(|e| e.to_string())?;
            let mut into = || -> Result<f64, String> {
                let t = Instant::now();
                resample::resample_into(&src, &mut dst, opts, None).map_err(|e| e.to_string())?;
                let dt = t.elapsed().as_secs_f64();
                std::hint::black_box(&dst);
                Ok(dt)
            };
            into()?; // warm-up
            floor_once(texels, threads);
            let (mut ts, mut ti) = (Vec::with_capacity(samples), Vec::with_capacity(samples));
            for _ in 0..samples {
                ts.push(once()?);
                ti.push(into()?);
                floor.push(floor_once(texels, threads));
                stream.push(stream_once(&mut warm, threads, ts.len() as f32));
            }
            let ns = |t: &mut Vec<f64>| crate::stats::median(t) * 1e9 / texels as f64;
            out.push(Line {
                method: name,
                face,
                texels,
                threads,
                samples,
                ns_per_texel: ns(&mut ts),
                into_ns_per_texel: ns(&mut ti),
                floor_ns_per_texel: 0.0,
                stream_ns_per_texel: 0.0,
            });
        }
        let floor = crate::stats::median(&mut floor) * 1e9 / texels as f64;
        let stream = crate::stats::median(&mut stream) * 1e9 / texels as f64;
        for line in &mut out[first..] {
            line.floor_ns_per_texel = floor;
            line.stream_ns_per_texel = stream;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faces_hit_the_texel_counts() {
        assert_eq!(face_for(1), 1);
        assert_eq!(face_for(1000), 13);
        assert_eq!(6 * face_for(10_000_000).pow(2), 6 * 1291 * 1291);
    }

    #[test]
    fn a_small_run_times_both_methods() {
        let lines = run(&[600], 1, true).unwrap();
        assert_eq!(lines.len(), 2);
        assert_eq!((lines[0].method, lines[1].method), ("s2l2", "naive"));
        assert!(lines
            .iter()
            .all(|l| l.texels == 600 && l.ns_per_texel > 0.0 && l.samples == 3));
        assert!(lines.iter().all(|l| l.into_ns_per_texel > 0.0));
        // One floor per size, shared by both methods, and positive.
        assert!(lines[0].floor_ns_per_texel > 0.0 && lines[0].stream_ns_per_texel > 0.0);
        assert_eq!(
            lines[0].floor_ns_per_texel.to_bits(),
            lines[1].floor_ns_per_texel.to_bits()
        );
    }

    #[test]
    fn the_json_keeps_results_and_adds_scaling() {
        let o = super::super::tests::opts(&["--resample", "--sizes", "600", "--quick", "--json"])
            .unwrap()
            .unwrap();
        assert!(o.resample && o.quick && o.sizes == vec![600]);
        let text = super::super::json(&super::super::run(&o).unwrap());
        assert!(text.contains("\"results\": [\n]"), "{text}");
        let at = text.find("\"scaling\": [").expect("a scaling array");
        assert_eq!(text[at..].matches("\"op\": \"resample\"").count(), 2);
        assert!(text.contains("\"to\": \"cubemap 60x10\", \"texels\": 600"));
    }
}
