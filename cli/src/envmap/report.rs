//! `s2l2 envmap report`: writes `docs/envmaps.md` — the analytic Rayleigh sky resampled
//! between mappings with the S2L2 and the naive method, errors against the analytic truth
//! (overall and near the frame fields' singular sets), Figure-3-like images, and the
//! resampling throughput.
//!
//! Error of a texel: the Euclidean norm of `s − s_true` over `(s0, s1, s2, s3)` in the
//! target frame, which equals the S2L2 distance of the two (the encoding is orthogonal in
//! `(s1, s2)`). "Near a field's singular set": the texel's direction is within 3 texels
//! (of that map, measured at that place as the largest angle to the directions one pixel
//! away) of the set (`s2l2::envmap::singular`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use s2l2::envmap::mapping::{travel, Dir, MapSpec, Mapping};
use s2l2::envmap::resample::{self, Filter, Method};
use s2l2::envmap::sky::Field;
use s2l2::envmap::{singular, EnvMap};

use super::Error;
use crate::stats::median;

/// Options of `report`.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The docs folder (`envmaps.md` and `envmaps/`).
    pub out: PathBuf,
    /// Timed runs per method.
    pub runs: usize,
    /// Output size of the throughput runs.
    pub bench_size: (usize, usize),
}

/// The sun of the report: elevation 35°, azimuth 30°.
fn sun() -> Dir {
    let (e, a) = (35f64.to_radians(), 30f64.to_radians());
    [e.cos() * a.cos(), e.cos() * a.sin(), e.sin()]
}

struct Experiment {
    name: &'static str,
    from: &'static str,
    from_size: (usize, usize),
    to: &'static str,
    to_size: (usize, usize),
    images: bool,
    note: &'static str,
}

const EXPERIMENTS: [Experiment; 8] = [
    Experiment {
        name: "equirect_to_cube",
        from: "equirect",
        from_size: (512, 256),
        to: "cube",
        to_size: (768, 128),
        images: false,
        note: "standard fields; θφ poles on the source's top and bottom rows",
    },
    Experiment {
        name: "cube_to_equirect",
        from: "cube",
        from_size: (768, 128),
        to: "equirect",
        to_size: (512, 256),
        images: true,
        note: "standard fields; the cube-map field is discontinuous across the ±z face edges, which bilinear taps cross",
    },
    Experiment {
        name: "equirect_to_octahedral",
        from: "equirect",
        from_size: (512, 256),
        to: "octahedral",
        to_size: (256, 256),
        images: false,
        note: "standard fields",
    },
    Experiment {
        name: "mirrorball_to_equirect",
        from: "mirrorball",
        from_size: (256, 256),
        to: "equirect",
        to_size: (512, 256),
        images: false,
        note: "geodesic singular point spread over the whole rim",
    },
    Experiment {
        name: "octahedral_to_equirect",
        from: "octahedral",
        from_size: (256, 256),
        to: "equirect",
        to_size: (512, 256),
        images: true,
        note: "geodesic field near the four corners (d = +z) turns within a texel",
    },
    Experiment {
        name: "hemispheres_to_equirect",
        from: "hemispheres",
        from_size: (512, 256),
        to: "equirect",
        to_size: (512, 256),
        images: false,
        note: "Duff's equator on the discs' rims",
    },
    Experiment {
        name: "cube_thetaphi_to_equirect",
        from: "cube:theta_phi",
        from_size: (768, 128),
        to: "equirect",
        to_size: (512, 256),
        images: false,
        note: "non-standard: θφ pole at the centre of the +z and −z faces",
    },
    Experiment {
        name: "equirect_duff_to_cube",
        from: "equirect:duff",
        from_size: (512, 256),
        to: "cube",
        to_size: (768, 128),
        images: true,
        note: "non-standard: Duff's field (Mitsuba's stokes_basis), discontinuous at the equator (mid-image)",
    },
];

/// Error statistics of one region.
#[derive(Clone, Copy, Default)]
struct Stat {
    n: usize,
    max: f64,
    sum: f64,
}

impl Stat {
    fn add(&mut self, e: f64) {
        self.n += 1;
        self.max = self.max.max(e);
        self.sum += e;
    }
    fn mean(&self) -> f64 {
        self.sum / self.n.max(1) as f64
    }
}

/// Local angular texel size of `map`'s mapping at direction `d`.
fn texel_size(spec: &MapSpec, w: usize, h: usize, d: Dir) -> f64 {
    let m = spec.mapping;
    let Some(p) = m.pixel(w, h, d) else {
        return 0.0;
    };
    let ang = |a: Dir, b: Dir| {
        let c = [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ];
        (c[0] * c[0] + c[1] * c[1] + c[2] * c[2])
            .sqrt()
            .atan2(a[0] * b[0] + a[1] * b[1] + a[2] * b[2])
    };
    [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)]
        .iter()
        .filter_map(|&(dx, dy)| m.direction(w, h, p[0] + dx, p[1] + dy))
        .map(|e| ang(d, e))
        .fold(0.0, f64::max)
}

/// Per-texel errors (NaN outside the map) of `out` against `field`.
fn error_image(out: &EnvMap, field: &Field) -> Vec<f64> {
    let (w, h) = (out.image.width(), out.image.height());
    let mut e = vec![f64::NAN; w * h];
    for j in 0..h {
        for i in 0..w {
            if let Some(d) = out.texel_direction(i, j) {
                let t = field.stokes(d, &out.spec, 1.0);
                let s = out.image.get(i, j, 0);
                e[j * w + i] = (0..4)
                    .map(|k| (f64::from(s[k]) - t[k]).powi(2))
                    .sum::<f64>()
                    .sqrt();
            }
        }
    }
    e
}

/// Regions: 0 all, 1 near the source field's singular set, 2 near the target's, 3 neither.
fn regions(src: &EnvMap, to: &MapSpec, w: usize, h: usize) -> Vec<[bool; 4]> {
    let (ws, hs) = (src.image.width(), src.image.height());
    let mut r = Vec::with_capacity(w * h);
    for j in 0..h {
        for i in 0..w {
            let Some(d) = to.mapping.texel_direction(w, h, i, j) else {
                r.push([false; 4]);
                continue;
            };
            let ns = singular::distance(src.spec.field, travel(d))
                < 3.0 * texel_size(&src.spec, ws, hs, d);
            let nt = singular::distance(to.field, travel(d)) < 3.0 * texel_size(to, w, h, d);
            r.push([true, ns, nt, !ns && !nt]);
        }
    }
    r
}

fn png_bytes(w: usize, h: usize, rgb: &[u8]) -> Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, w as u32, h as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut wr = enc.write_header().map_err(|e| e.to_string())?;
        wr.write_image_data(rgb).map_err(|e| e.to_string())?;
    }
    Ok(bytes)
}

/// An error map: log10(error) from 1e-5 (dark) to 1 (yellow), viridis; grey outside.
fn write_error_png(path: &Path, w: usize, h: usize, e: &[f64]) -> Result<(), Error> {
    let mut rgb = Vec::with_capacity(w * h * 3);
    for &v in e {
        if v.is_nan() {
            rgb.extend_from_slice(&[128, 128, 128]);
        } else {
            let t = ((v.max(1e-12).log10() + 5.0) / 5.0).clamp(0.0, 1.0);
            let c = colorous::VIRIDIS.eval_continuous(t);
            rgb.extend_from_slice(&[c.r, c.g, c.b]);
        }
    }
    let bytes = png_bytes(w, h, &rgb).map_err(Error::Io)?;
    crate::atomic::write_atomic(path, &bytes)
        .map_err(|e| Error::Io(format!("{}: {e}", path.display())))
}

fn opts(method: Method, threads: usize) -> resample::Options {
    resample::Options {
        method,
        filter: Filter::Bilinear,
        threads,
        box_n: None,
    }
}

/// CPU time of this process so far (all threads, user + system), in seconds, from
/// `/proc/self/stat` (clock ticks of 10 ms); `None` where that file does not exist.
fn cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    let f: Vec<&str> = s.rsplit(')').next()?.split_whitespace().collect();
    let (u, k): (f64, f64) = (f.get(11)?.parse().ok()?, f.get(12)?.parse().ok()?);
    Some((u + k) / 100.0)
}

fn fmt_e(v: f64) -> String {
    format!("{v:.2e}")
}

/// Runs the report and writes the files; returns the paths written, one per line.
pub fn run(o: &Options) -> Result<String, Error> {
    let t_all = Instant::now();
    let img_dir = o.out.join("envmaps");
    std::fs::create_dir_all(&img_dir)
        .map_err(|e| Error::Io(format!("{}: {e}", img_dir.display())))?;
    let field = Field::Rayleigh { sun: sun() };
    let bar = super::progress_bar(EXPERIMENTS.len() as u64 + 1, "report");
    let mut md = String::new();
    let mut written = Vec::new();
    let _ = writeln!(
        md,
        "{}",
        HEADER.replace(
            "{sun}",
            &format!("({:.4}, {:.4}, {:.4})", sun()[0], sun()[1], sun()[2])
        )
    );
    let _ = writeln!(
        md,
        "| experiment (source → target) | region | texels | S2L2 max | S2L2 mean | naive max | naive mean | naive/S2L2 max |"
    );
    let _ = writeln!(md, "|---|---|---:|---:|---:|---:|---:|---:|");
    let mut figures = String::new();
    for (k, ex) in EXPERIMENTS.iter().enumerate() {
        bar.set_position(k as u64);
        let from = MapSpec::parse(ex.from).map_err(|e| Error::Input(e.to_string()))?;
        let to = MapSpec::parse(ex.to).map_err(|e| Error::Input(e.to_string()))?;
        let src = field
            .render(from, ex.from_size.0, ex.from_size.1, &["Y"])
            .map_err(|e| Error::Input(e.to_string()))?;
        let (w, h) = ex.to_size;
        let run_m = |m| {
            resample::resample(&src, to, w, h, opts(m, 2), None)
                .map_err(|e| Error::Input(e.to_string()))
        };
        let s2 = run_m(Method::S2l2)?;
        let nv = run_m(Method::Naive)?;
        let (es, en) = (error_image(&s2, &field), error_image(&nv, &field));
        let reg = regions(&src, &to, w, h);
        let names = [
            "all".to_string(),
            format!(
                "≤ 3 texels from source field's singular set ({})",
                field_name(&from)
            ),
            format!(
                "≤ 3 texels from target field's singular set ({})",
                field_name(&to)
            ),
            "neither".to_string(),
        ];
        for (r, name) in names.iter().enumerate() {
            let (mut a, mut b) = (Stat::default(), Stat::default());
            for t in 0..w * h {
                if reg[t][r] {
                    a.add(es[t]);
                    b.add(en[t]);
                }
            }
            if a.n == 0 {
                continue;
            }
            let label = if r == 0 {
                format!(
                    "`{}` {}×{} → `{}` {}×{}",
                    from, ex.from_size.0, ex.from_size.1, to, w, h
                )
            } else {
                String::new()
            };
            let _ = writeln!(
                md,
                "| {label} | {name} | {} | {} | {} | {} | {} | {:.1} |",
                a.n,
                fmt_e(a.max),
                fmt_e(a.mean()),
                fmt_e(b.max),
                fmt_e(b.mean()),
                b.max / a.max.max(1e-300)
            );
        }
        if ex.images {
            figure(ex, &field, &img_dir, &mut figures, &mut written)?;
        }
    }
    bar.set_position(EXPERIMENTS.len() as u64);
    let _ = writeln!(md, "{}", FIELDS_NOTE);
    let _ = writeln!(md, "## Images\n\n{IMAGES_NOTE}");
    md.push_str(&figures);

    // Throughput.
    let (bw, bh) = o.bench_size;
    let n = bh / 2;
    let eq = MapSpec::standard(Mapping::Equirect);
    let cube = MapSpec::standard(Mapping::CubeMap);
    let rgb = ["R", "G", "B"];
    let src_eq = field
        .render(eq, bw, bh, &rgb)
        .map_err(|e| Error::Input(e.to_string()))?;
    let src_cube = field
        .render(cube, 6 * n, n, &rgb)
        .map_err(|e| Error::Input(e.to_string()))?;
    let _ = writeln!(
        md,
        "\n## Throughput\n\n{}",
        THROUGHPUT_NOTE.replace("{runs}", &o.runs.to_string())
    );
    let _ = writeln!(
        md,
        "| source → target (RGB, bilinear) | threads | output texels | S2L2 median | naive median | S2L2 M texels/s | naive M texels/s | S2L2 / naive time | stream floor | S2L2 / floor | naive / floor | S2L2 into a reused map | into / floor | S2L2 plan built | S2L2 plan applied | applied / floor | S2L2 M texels/CPU-s | naive M texels/CPU-s |"
    );
    let _ = writeln!(
        md,
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    let mut speedups = Vec::new();
    for (src, to, w, h) in [(&src_eq, cube, 6 * n, n), (&src_cube, eq, bw, bh)] {
        let mut one = 0.0;
        for threads in [1, 2] {
            let (mut ts, mut tn, mut tf) = (Vec::new(), Vec::new(), Vec::new());
            let (mut cs, mut cn, mut ti) = (Vec::new(), Vec::new(), Vec::new());
            let (mut tb, mut ta) = (Vec::new(), Vec::new());
            let texel_len = 4 * src.image.channels().len();
            let mut warm = vec![0.0f32; w * h * texel_len];
            crate::bench::resample::fill(&mut warm, threads, 0.5);
            // The map `resample_into` writes on every run (its pages touched by the first).
            let mut dst = resample::resample(src, to, w, h, opts(Method::S2l2, threads), None)
                .map_err(|e| Error::Input(e.to_string()))?;
            for run in 0..o.runs {
                let t = Instant::now();
                resample::resample_into(src, &mut dst, opts(Method::S2l2, threads), None)
                    .map_err(|e| Error::Input(e.to_string()))?;
                ti.push(t.elapsed().as_secs_f64());
                let t = Instant::now();
                let plan = resample::Plan::new(src, to, w, h, opts(Method::S2l2, threads))
                    .map_err(|e| Error::Input(e.to_string()))?;
                tb.push(t.elapsed().as_secs_f64());
                let t = Instant::now();
                plan.apply(src, &mut dst)
                    .map_err(|e| Error::Input(e.to_string()))?;
                ta.push(t.elapsed().as_secs_f64());
                drop(plan);
                for (m, v, c) in [
                    (Method::S2l2, &mut ts, &mut cs),
                    (Method::Naive, &mut tn, &mut cn),
                ] {
                    let (t, c0) = (Instant::now(), cpu_seconds());
                    let out = resample::resample(src, to, w, h, opts(m, threads), None)
                        .map_err(|e| Error::Input(e.to_string()))?;
                    v.push(t.elapsed().as_secs_f64());
                    if let (Some(a), Some(b)) = (c0, cpu_seconds()) {
                        c.push(b - a);
                    }
                    drop(out);
                    tf.push(crate::bench::resample::stream_once(
                        &mut warm, threads, run as f32,
                    ));
                }
            }
            let (ms, mn, mf) = (median(&mut ts), median(&mut tn), median(&mut tf));
            let mi = median(&mut ti);
            let (mb, ma) = (median(&mut tb), median(&mut ta));
            if threads == 1 {
                one = ms;
            } else {
                speedups.push(format!("`{}` → `{}`: {:.2}×", src.spec, to, one / ms));
            }
            let per_cpu = |c: &mut Vec<f64>| {
                if c.is_empty() {
                    "n/a".to_string()
                } else {
                    format!("{:.2}", (w * h) as f64 / median(c).max(0.01) / 1e6)
                }
            };
            let (pcs, pcn) = (per_cpu(&mut cs), per_cpu(&mut cn));
            let texels = (w * h) as f64;
            let floor_ns = mf * 1e9 / texels;
            let gbs = (texel_len * 4) as f64 / floor_ns;
            let _ = writeln!(
                md,
                "| `{}` {}×{} → `{}` {}×{} | {threads} | {} | {:.1} ms | {:.1} ms | {:.2} | {:.2} | {:.2} | {:.2} ns ({:.1} GB/s) | {:.1}× | {:.1}× | {:.1} ms | {:.1}× | {:.1} ms | {:.1} ms | {:.1}× | {pcs} | {pcn} |",
                src.spec,
                src.image.width(),
                src.image.height(),
                to,
                w,
                h,
                w * h,
                ms * 1e3,
                mn * 1e3,
                texels / ms / 1e6,
                texels / mn / 1e6,
                ms / mn,
                floor_ns,
                gbs,
                ms / mf,
                mn / mf,
                mi * 1e3,
                mi / mf,
                mb * 1e3,
                ma * 1e3,
                ma / mf
            );
        }
    }
    let _ = writeln!(
        md,
        "\nS2L2, one thread / two threads (median times): {}.",
        speedups.join("; ")
    );
    let load = std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "unknown".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let _ = writeln!(
        md,
        "\nMachine at the time of the run: {cores} logical cores, 1-minute load average {load} \
         (other processes share the cores; wall-clock figures shrink with load). Whole report: {:.0} s.",
        t_all.elapsed().as_secs_f64()
    );
    bar.finish_and_clear();
    let md_path = o.out.join("envmaps.md");
    // The "Writing EXR" section is bench/exr_write.sh's (minutes of runs): kept as it was.
    if let Ok(old) = std::fs::read_to_string(&md_path) {
        if let (Some(a), Some(b)) = (old.find(EXR_BEGIN), old.find(EXR_END)) {
            if a < b {
                md.push('\n');
                md.push_str(&old[a..b + EXR_END.len()]);
                md.push('\n');
            }
        }
    }
    crate::atomic::write_atomic(&md_path, md.as_bytes())
        .map_err(|e| Error::Io(format!("{}: {e}", md_path.display())))?;
    let mut text = format!("{}\n", md_path.display());
    for p in written {
        text.push_str(&format!("{}\n", p.display()));
    }
    Ok(text)
}

/// The markers of the section that `bench/exr_write.sh` writes into `envmaps.md`.
const EXR_BEGIN: &str = "<!-- begin bench/exr_write.sh -->";
const EXR_END: &str = "<!-- end bench/exr_write.sh -->";

/// The images of one experiment, at half its width and height (to keep the files small).
fn figure(
    ex: &Experiment,
    field: &Field,
    img_dir: &Path,
    figures: &mut String,
    written: &mut Vec<PathBuf>,
) -> Result<(), Error> {
    let from = MapSpec::parse(ex.from).map_err(|e| Error::Input(e.to_string()))?;
    let to = MapSpec::parse(ex.to).map_err(|e| Error::Input(e.to_string()))?;
    let (fw, fh) = (ex.from_size.0 / 2, ex.from_size.1 / 2);
    let (w, h) = (ex.to_size.0 / 2, ex.to_size.1 / 2);
    let src = field
        .render(from, fw, fh, &["Y"])
        .map_err(|e| Error::Input(e.to_string()))?;
    let truth = field
        .render(to, w, h, &["Y"])
        .map_err(|e| Error::Input(e.to_string()))?;
    let run_m = |m| {
        resample::resample(&src, to, w, h, opts(m, 2), None)
            .map_err(|e| Error::Input(e.to_string()))
    };
    let (s2, nv) = (run_m(Method::S2l2)?, run_m(Method::Naive)?);
    let (es, en) = (error_image(&s2, field), error_image(&nv, field));
    let _ = writeln!(
        figures,
        "\n### `{from}` {fw}×{fh} → `{to}` {w}×{h}\n\n{}.\n",
        ex.note
    );
    let _ = writeln!(figures, "| | s1 | AoLP | error (log₁₀, 1e-5…1) |");
    let _ = writeln!(figures, "|---|---|---|---|");
    for (label, map, err) in [
        ("analytic", &truth, None),
        ("S2L2", &s2, Some(&es)),
        ("naive", &nv, Some(&en)),
    ] {
        let prefix = format!("{}_{}", ex.name, label.to_lowercase());
        let paths = super::show::write_panels(&map.image, img_dir, &prefix).map_err(Error::Io)?;
        // Keep only the panels the page shows.
        let mut cells = Vec::new();
        for p in paths {
            let file = p
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default();
            if file.ends_with("_s1.png") || file.ends_with("_aolp.png") {
                cells.push(format!("![{label} {file}](envmaps/{file})"));
                written.push(p);
            } else {
                let _ = std::fs::remove_file(&p);
            }
        }
        let err_cell = match err {
            Some(e) => {
                let p = img_dir.join(format!("{prefix}_error.png"));
                write_error_png(&p, w, h, e)?;
                written.push(p);
                format!("![{label} error](envmaps/{prefix}_error.png)")
            }
            None => String::new(),
        };
        let _ = writeln!(figures, "| {label} | {} | {err_cell} |", cells.join(" | "));
    }
    Ok(())
}

fn field_name(s: &MapSpec) -> &'static str {
    match s.field {
        s2l2::FrameField::ThetaPhi => "θφ: poles",
        s2l2::FrameField::PhiTheta => "φθ: poles",
        s2l2::FrameField::Geodesic => "geodesic: d = +z",
        s2l2::FrameField::Duff => "Duff: equator",
        s2l2::FrameField::Perspective { .. } => "perspective: ±up",
        s2l2::FrameField::CubeMap => "cube map: ±z face edges",
    }
}

const HEADER: &str = "\
# Polarized environment maps: mappings, frame fields, frame-free resampling

Generated by `cargo run --release -- envmap report` (`cli/src/envmap/report.rs`); do not
edit by hand. The tests in `tests/envmap.rs` and `cli/tests/envmap.rs` check the same
properties at smaller sizes.

## Conventions

- A map's texels are indexed by the **viewing direction** `d` (the texel holds the light
  arriving from `d`). That light travels along `ω = −d`, and the third axis of a Stokes frame
  is the direction of travel (`docs/conventions.md`, as Mitsuba 3). So a texel's Stokes vector
  is written in `field.columns(−d)`; the conversion is made in one place,
  `s2l2::envmap::mapping::travel`. With this rule a perspective map in its standard field
  holds the numbers of Mitsuba 3's polarized film for the same camera (x̂ = normalize(d × up′)).
- Pixel `(i, j)` has its centre at `(i + 0.5, j + 0.5)`; `y` runs down from the top row.
- Mappings and their standard fields (Appendix E; formulas in `s2l2::envmap::mapping`):

| mapping | size | layout | standard field | its singular set in the image |
|---|---|---|---|---|
| `equirect` | any | φ = 2π x/w grows to the right, θ = π y/h, row 0 = +z | θφ (`:phi_theta` for φθ) | top and bottom rows |
| `perspective/forward=…/up=…/fov=…` | any | Mitsuba 3 `perspective` sensor, `look_at`, fov along x, aspect w/h (checked against Mitsuba's `sample_ray`, `tests/data/peer_mitsuba_perspective.csv`) | Mitsuba-perspective, up = the camera's up′ | none (±up′ out of view) |
| `cube` | 6n × n | faces +x, −x, +y, −y, +z, −z (OpenGL's order); each a 90° Mitsuba perspective camera with up +z for the side faces, +y for +z and −y for −z | cube-map field, Eq. 34 | edges of the ±z faces |
| `cross` | 4n × 3n | polarsh's cross: +z above +y, then −x, +y, +x, −y, then −z below +y; the side faces as `cube`'s, the ±z faces turned by 180° (up −y for +z, +y for −z), the other six blocks empty | cube-map field, Eq. 34 (polarsh's frames: the same Stokes vectors, `docs/conventions.md`) | edges of the ±z faces |
| `mirrorball` | square | chrome ball seen by an orthographic camera looking along +z, up +y: centre d = −z, rim d = +z | geodesic | the rim |
| `octahedral` | square | octahedral encoding of (d_x, d_y, −d_z): centre d = −z, corners d = +z | geodesic | the corners |
| `hemispheres` | 2n × n | left disc d_z ≥ 0 seen from +z, right disc d_z < 0 seen from −z | Duff | the rims |

  Why these cube-face cameras: with them each face's Mitsuba-perspective field is exactly
  Eq. 34 evaluated at the travel direction (Eq. 34's top face, ω_z > 0, is the viewing face
  −z), so six Mitsuba renders with these cameras side by side are a cube map in its standard
  field. Why the mirror ball and octahedral orientation: the geodesic field of ω = −d is
  singular at d = +z, which these layouts put on the image boundary, as Appendix E asks.

## Resampling

For every output texel (direction `d`), the source is read at `pixel(d)` bilinearly (taps
with their own pixel-centre directions; equirect columns wrap and rows continue across the
pole, cube taps off a face read the neighbouring face, octahedral taps fold across the
edges, disc taps outside the disc are dropped and the weights renormalized).

- **S2L2**: every tap is encoded to S2L2 in the source field at its own direction, the
  12-vectors are interpolated and decoded in the target field at `d`.
- **naive**: the Stokes components are interpolated, read as a Stokes vector in the source
  field at `d`, and rotated to the target field there.

## Errors against the analytic sky

Single-scattering Rayleigh sky, sun direction {sun} (elevation 35°, azimuth 30°), one
channel: `s0 = 1 + cos²γ`, DoLP = sin²γ/(1 + cos²γ), E ⟂ scattering plane
(`s2l2::envmap::sky`). Texel error = ‖s − s_true‖₂ over (s0, s1, s2, s3) in the target
frame (= the S2L2 distance; the field's `s0` is in [1, 2]). A texel is *near* a field's
singular set when its direction is within 3 texels (of that map, measured where the texel
is) of the set. Bilinear filter, f32.
";

const FIELDS_NOTE: &str = "
Reading the table: where the source field's singular set lies on chart boundaries that the
taps do not cross (the equirectangular θφ source: its poles are the top and bottom rows, and
taps across a pole land half a turn away, where spin-2 values agree), naive is only slightly
worse than S2L2: the frames of neighbouring texels turn by a small, nearly linear angle,
which bilinear weights almost cancel. Where the taps straddle a discontinuity of the source
field, or the field turns quickly inside a chart, the naive average mixes very different
frames and its error is of the order of the signal, while S2L2 stays at the interpolation
error of a smooth field: across the ±z face edges of the standard cube-map field (the
interior singularities of Appendix E.1; taps off a face read the neighbouring face), near the
octahedral corners (geodesic field, folded taps), at the θφ pole in the middle of a cube
face, and across Duff's (Mitsuba's) equator in an equirectangular map. Near the mirror-ball
and hemisphere rims both methods are limited by the mapping itself (the rim is infinitely
compressed and taps outside the disc are dropped), not by frames.
";

const IMAGES_NOTE: &str = "\
Panels of `s2l2 envmap show` (s1: red negative, white 0, blue positive, one symmetric
scale per image; AoLP cyclic), in the target map's standard field, and the per-texel error
(viridis on log₁₀ error from 1e-5 to 1; grey outside the map). These runs are at half the
width and height of the table's (files stay small); the artifacts are the same.
";

const THROUGHPUT_NOTE: &str = "\
Output texels per second of `s2l2::envmap::resample::resample` (bilinear, f32, RGB, on 1
and 2 threads), including everything the call does (the S2L2 method's source
coefficients: a table for the cube-map source, per-row vectors and per-column phases for the
separable equirectangular θφ source; the output allocation and its first-touch page faults).
**S2L2 into a reused map** is `resample_into` (the same bits) into one map written on every
run: no allocation and no page faults, what a caller that resamples repeatedly pays. **S2L2
plan built** is `resample::Plan::new` (the geometry of this resampling: every output
texel's taps and multipliers, 76 B per output texel) and **applied** its `apply` into that
map (the same bits): what a caller pays per map who resamples many maps of one mapping,
field and size (the frames of an animated sky), the geometry computed once. Medians of
{runs} runs each, the five calls alternating, in one process. The **stream floor**
is the output's bytes (48 B per texel) written into a buffer of the same size that was
written before (no page faults), on the same threads, timed after each resampling run: this
run's streaming write bandwidth, the limit the resampler is compared with (issue 18 asks for
S2L2 within 10× of it on one thread). Wall-clock throughput depends on what else runs on the
machine; the CPU-time columns (output texels per second of process CPU time, all threads,
from `/proc/self/stat`, 10 ms resolution) depend on it less (times 2 for two unshared
cores).
";
