//! The end-to-end cost of `s2l2 envmap convert` split into resampling and EXR writing, per
//! compression, sample type and thread count (`docs/envmaps.md`, "Writing EXR"):
//! `cargo run --release --features exr,rayon --example exr_write -- [SRC_WxH] [DST_WxH] [RUNS]`
//! (default 256x128 6144x1024 1; run by `bench/exr_write.sh`, which adds the wall time of the
//! CLI and OpenEXR's own write of the same file).
//!
//! The source is the Rayleigh sky of `s2l2 envmap synth` (sun 0.5,0.3,0.6, RGB), resampled to
//! a cube strip with `--filter nearest` as the CLI does; the target rendered directly (what
//! `envmap synth` computes before writing, on one thread) is timed too. Each write goes through
//! `exr::write_with` to a file in the system's temporary folder (synced, as the CLI's);
//! its best-of-RUNS time and the file size are printed as a Markdown table. Lossless writes
//! are read back once and compared bit for bit (f32) or with the f16 rounding of each value.

use std::path::PathBuf;
use std::time::Instant;

use s2l2::envmap::exr::{self, Compression, Sample, WriteOptions};
use s2l2::envmap::resample::{self, Filter};
use s2l2::envmap::sky::Field;
use s2l2::envmap::{MapSpec, Mapping};

fn size(s: &str) -> (usize, usize) {
    let (w, h) = s.split_once('x').expect("WxH");
    (w.parse().expect("W"), h.parse().expect("H"))
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let src = size(args.first().map_or("256x128", String::as_str));
    let dst = size(args.get(1).map_or("6144x1024", String::as_str));
    let runs: usize = args.get(2).map_or(1, |r| r.parse().expect("RUNS"));
    let best = |f: &mut dyn FnMut()| {
        (0..runs.max(1))
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };

    // The CLI's default sun, normalized as `--sun` is.
    let n = (0.5f64 * 0.5 + 0.3 * 0.3 + 0.6 * 0.6).sqrt();
    let sky = Field::Rayleigh {
        sun: [0.5 / n, 0.3 / n, 0.6 / n],
    }
    .render(
        MapSpec::standard(Mapping::Equirect),
        src.0,
        src.1,
        &["R", "G", "B"],
    )
    .expect("sky");
    let to = MapSpec::standard(Mapping::CubeMap);
    println!(
        "source {}x{} equirect RGB, target {}x{} cube strip, nearest, best of {runs}\n",
        src.0, src.1, dst.0, dst.1
    );
    let mut cube = None;
    println!("| step | threads | time (s) |\n|---|---|---|");
    for threads in [1, 2] {
        let opts = resample::Options {
            filter: Filter::Nearest,
            threads,
            ..Default::default()
        };
        let t = best(&mut || {
            cube = Some(resample::resample(&sky, to, dst.0, dst.1, opts, None).expect("resample"));
        });
        println!("| resample | {threads} | {t:.2} |");
    }
    // `envmap synth` renders on one thread (its --threads is the write's).
    let t = best(&mut || {
        let map = Field::Rayleigh {
            sun: [0.5 / n, 0.3 / n, 0.6 / n],
        }
        .render(to, dst.0, dst.1, &["R", "G", "B"])
        .expect("synthesize");
        drop(std::hint::black_box(map));
    });
    println!("| synthesize | 1 | {t:.2} |");
    let cube = cube.expect("resampled");
    let spec = cube.spec.to_string();

    let path: PathBuf =
        std::env::temp_dir().join(format!("s2l2-exr-write-{}.exr", std::process::id()));
    println!("\n| compression | sample | size (MB) | write, 1 thread (s) | write, 2 threads (s) | lossless |");
    println!("|---|---|---|---|---|---|");
    for sample in [Sample::F32, Sample::F16] {
        for compression in Compression::ALL {
            let mut times = [0.0; 2];
            for (i, threads) in [1, 2].into_iter().enumerate() {
                let o = WriteOptions {
                    compression,
                    sample,
                    threads,
                };
                times[i] = best(&mut || {
                    exr::write_with(&path, &cube.image, Some(&spec), &o).expect("write")
                });
            }
            let bytes = std::fs::metadata(&path).expect("size").len();
            let lossless = compression.is_lossless_for(sample);
            if lossless {
                let (back, _) = exr::read(&path).expect("read back");
                let ok = back
                    .data()
                    .iter()
                    .zip(cube.image.data())
                    .all(|(b, a)| match sample {
                        Sample::F32 => b.to_bits() == a.to_bits(),
                        Sample::F16 => {
                            b.to_bits() == ::exr::prelude::f16::from_f32(*a).to_f32().to_bits()
                        }
                    });
                assert!(ok, "{compression} {sample:?} did not read back");
            }
            let s = match sample {
                Sample::F32 => "f32",
                Sample::F16 => "f16",
            };
            println!(
                "| {compression} | {s} | {:.1} | {:.2} | {:.2} | {} |",
                bytes as f64 / 1e6,
                times[0],
                times[1],
                if lossless { "yes (read back)" } else { "no" }
            );
        }
    }
    let _ = std::fs::remove_file(&path);
}
