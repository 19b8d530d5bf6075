//! `s2l2 bench --count`: each case run exactly once per size, each run inside
//! [`measured`], for counting instructions under callgrind (`bench/icount.py`, the
//! regression guard of `.ci/run`), not for timing.
//!
//! The runs: every batch case of [`cases::all`] (both precisions, both layouts) at the
//! dispatch level chosen, the environment-map resampler (S2L2 and naive, bilinear, an
//! equirect sky into a cube strip and a cube strip into an equirect map, about N texels;
//! and the `c_m` table of a cube strip of about N texels) and `s2l2 eval` (N rows of `encode --form quaternion`, f64). Each run is announced by
//! one line on stdout, `LABEL<TAB>N`, in the order of the runs; `bench/icount.py` runs
//! callgrind with a dump after [`icount_start`] and after [`icount_run`] (see
//! [`measured`]), so that the (2k)-th dump holds the k-th line's run alone. Inputs are
//! those of the timed bench (same seeds), so the counts are deterministic for a given
//! binary and level.

use std::io::Write;

use s2l2::batch::{Batch, Level};
use s2l2::envmap::mapping::{MapSpec, Mapping};
use s2l2::envmap::resample::{self, Filter, Method};
use s2l2::envmap::sky::Field;
use s2l2::envmap::EnvMap;

use super::cases::{self, Case};
use super::measure::{inputs, Prec};
use super::{eval, Options};

/// Runs `work` once, between two functions that callgrind dumps its counters after
/// (`--dump-after`): [`icount_start`], whose dump takes everything before the run, and
/// [`icount_run`], whose dump then holds the run alone.
fn measured(work: &mut dyn FnMut()) {
    icount_start();
    icount_run(work);
}

/// The start of a counted run (an empty function, never inlined).
#[inline(never)]
pub fn icount_start() {
    std::hint::black_box(());
}

/// Runs `work`; never inlined, and never a tail call (the `black_box` after it), so that
/// callgrind sees it return.
#[inline(never)]
pub fn icount_run(work: &mut dyn FnMut()) {
    work();
    std::hint::black_box(&work);
}

/// Announces a run: `label<TAB>n`, flushed before the run starts.
fn announce(out: &mut dyn Write, label: &str, n: usize) -> Result<(), String> {
    writeln!(out, "{label}\t{n}")
        .and_then(|()| out.flush())
        .map_err(|e| e.to_string())
}

/// One batch case in precision `T`, both layouts, at `n` items.
fn kernel<T: Prec>(out: &mut dyn Write, case: &Case, n: usize, level: Level) -> Result<(), String> {
    let d = inputs::<T>(case, n);
    let bt = Batch::<T>::with_level(level).map_err(|e| e.to_string())?;
    let zero = T::from_f64(0.0);
    let a: Vec<&[T]> = d.a_soa.iter().map(Vec::as_slice).collect();
    let b: Vec<&[T]> = d.b_soa.iter().map(Vec::as_slice).collect();
    let mut o: Vec<Vec<T>> = (0..case.no).map(|_| vec![zero; n]).collect();
    let mut om: Vec<&mut [T]> = o.iter_mut().map(Vec::as_mut_slice).collect();
    let name = format!("{}:{} {} {}", case.kernel, case.form, T::NAME, level.name());
    announce(out, &format!("{name} soa"), n)?;
    measured(&mut || T::soa(case, &bt, &a, &b, &mut om));
    let mut flat = vec![zero; n * case.no];
    announce(out, &format!("{name} aos"), n)?;
    measured(&mut || T::aos(case, &bt, &d.a_aos, &d.b_aos, &mut flat));
    std::hint::black_box((&o, &flat));
    Ok(())
}

/// The resampler, both methods, both directions, one thread: a 128 × 64 equirect sky into
/// a cube strip of about `n` texels (a separable source), and a 192 × 32 cube strip of
/// the sky into an equirect map of about `n` texels (a source with a `c_m` table); then
/// the table itself, per source texel: a cube strip of about `n` texels into a 16 × 8
/// equirect map (S2L2); and a [`resample::Plan`]'s sums of the first case (S2L2, the plan
/// built outside the count).
fn resampler(out: &mut dyn Write, n: usize) -> Result<(), String> {
    let sun = [0.6, 0.35, 0.72];
    let render = |mapping, w, h| {
        Field::Rayleigh { sun }
            .render(MapSpec::standard(mapping), w, h, &["R", "G", "B"])
            .map_err(|e| e.to_string())
    };
    let face = super::resample::face_for(n);
    let rows = ((n as f64 / 2.0).sqrt().round() as usize).max(1);
    let cases = [
        (
            "",
            render(Mapping::Equirect, 128, 64)?,
            Mapping::CubeMap,
            6 * face,
            face,
        ),
        (
            " cube-to-equirect",
            render(Mapping::CubeMap, 192, 32)?,
            Mapping::Equirect,
            2 * rows,
            rows,
        ),
    ];
    for (dir, src, to, w, h) in &cases {
        for (method, name) in [(Method::S2l2, "s2l2"), (Method::Naive, "naive")] {
            let label = format!("resample {name} bilinear{dir}");
            resample_run(out, &label, w * h, src, *to, (*w, *h), method)?;
        }
    }
    let (_, src, to, w, h) = &cases[0];
    let (to, opts) = (MapSpec::standard(*to), options(Method::S2l2));
    let plan = resample::Plan::new(src, to, *w, *h, opts).map_err(|e| e.to_string())?;
    let mut dst = resample::resample(src, to, *w, *h, opts, None).map_err(|e| e.to_string())?;
    let mut result = Ok(());
    announce(out, "resample s2l2 plan apply", w * h)?;
    measured(&mut || result = plan.apply(src, &mut dst).map_err(|e| e.to_string()));
    result?;
    let src = render(Mapping::CubeMap, 6 * face, face)?;
    let label = "resample s2l2 source table";
    resample_run(
        out,
        label,
        6 * face * face,
        &src,
        Mapping::Equirect,
        (16, 8),
        Method::S2l2,
    )
}

/// One counted run of the resampler (bilinear, one thread): `src` into a `w × h` map in
/// `to`, announced as `label` with `n` items.
fn resample_run(
    out: &mut dyn Write,
    label: &str,
    n: usize,
    src: &EnvMap,
    to: Mapping,
    (w, h): (usize, usize),
    method: Method,
) -> Result<(), String> {
    let opts = options(method);
    let to = MapSpec::standard(to);
    let mut result = Ok(());
    announce(out, label, n)?;
    measured(&mut || {
        result = resample::resample(src, to, w, h, opts, None)
            .map(|m| drop(std::hint::black_box(m)))
            .map_err(|e| e.to_string());
    });
    result
}

/// The counted runs' options: bilinear, one thread.
fn options(method: Method) -> resample::Options {
    resample::Options {
        method,
        filter: Filter::Bilinear,
        threads: 1,
        box_n: None,
    }
}

/// Runs every case once at each size, announcing each run on `out`.
pub fn run(opts: &Options, level: Level, out: &mut dyn Write) -> Result<(), String> {
    for &n in &opts.sizes {
        for case in cases::all() {
            if let Some((k, f)) = &opts.only {
                if case.kernel != k || f.as_deref().is_some_and(|f| f != case.form) {
                    continue;
                }
            }
            kernel::<f32>(out, &case, n, level)?;
            kernel::<f64>(out, &case, n, level)?;
        }
        if opts.only.is_none() {
            resampler(out, n)?;
            let text = eval::input("quaternion", 4, n, 0xE7A1 ^ n as u64);
            announce(out, "eval encode:quaternion f64", n)?;
            let mut result = Ok(());
            measured(&mut || result = eval::encode_rows(&text));
            result?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At the portable level, one line per case, precision and layout, then the resampler's
    /// four (two methods, two directions), its source table and a plan's sums, and eval's
    /// one, for each size, in order; every label once per size.
    #[test]
    fn every_run_is_announced_once_per_size() {
        let o = super::super::tests::opts(&["--count", "--sizes", "3,5", "--level", "portable"])
            .unwrap()
            .unwrap();
        assert!(o.count && o.sizes == vec![3, 5]);
        let mut out = Vec::new();
        super::super::count(&o, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<(&str, &str)> = text
            .lines()
            .map(|l| l.split_once('\t').expect("LABEL<TAB>N"))
            .collect();
        let per_size = 4 * cases::all().len() + 7;
        assert_eq!(lines.len(), 2 * per_size, "{text}");
        let (first, second) = lines.split_at(per_size);
        // N items, rows or, for the resampler, the 6n² texels of the face n nearest N
        // texels (n = 1 for N = 3 and 5: output, or the source of the table), or the
        // 2h × h of the equirect map nearest N (h = 1 for N = 3, 2 for N = 5).
        for (half, n, equirect) in [(first, "3", "2"), (second, "5", "8")] {
            for (label, got) in half {
                let want = if label.ends_with("cube-to-equirect") {
                    equirect
                } else if label.starts_with("resample") {
                    "6"
                } else {
                    n
                };
                assert_eq!(*got, want, "{label}");
            }
        }
        let labels: std::collections::BTreeSet<&str> = first.iter().map(|(l, _)| *l).collect();
        assert_eq!(labels.len(), per_size);
        assert!(labels.contains("encode:quaternion f64 portable soa"));
        assert!(
            labels.contains("resample s2l2 bilinear")
                && labels.contains("resample naive bilinear cube-to-equirect")
                && labels.contains("resample s2l2 source table")
                && labels.contains("resample s2l2 plan apply")
                && labels.contains("eval encode:quaternion f64")
        );
        assert!(super::super::tests::opts(&["--count", "--json"]).is_err());
    }
}
