//! The arguments of `s2l2 envmap` and its subcommands.

use std::path::PathBuf;

use clap::{Args, Subcommand};
use s2l2::envmap::exr::{Compression, Sample, WriteOptions};
use s2l2::envmap::resample::{self, Filter, Method};
use s2l2::envmap::sky::Field;

use crate::envmap::synth::parse_unit;
use crate::envmap::{convert, parse_size, parse_spec, report, synth, Options};

/// Polarized environment maps: synth, convert (frame-free S2L2 resampling between mappings), show (PNG panels), report
///
/// Polarized environment maps (OpenEXR, Mitsuba 3's polarized channel layout
/// S0.R ... S3.B; the mapping spec is stored in the attribute s2l2:mapping).
/// A path whose file name contains %d is a Stokes set, polarsh's layout: four
/// files (%d = 0..3), file k holding s_k in plain channels (R, G, B).
///
/// Mapping specs: MAPPING[/KEY=VALUE...][:FIELD]
///   MAPPING   equirect (any size, usually 2:1), cube (6n x n strip, faces
///             +x -x +y -y +z -z), cross (polarsh's 4n x 3n cross: +z above
///             +y, then -x +y +x -y, then -z), mirrorball, octahedral,
///             hemispheres (2n x n),
///             perspective (keys forward=X,Y,Z up=X,Y,Z fov=DEGREES; defaults
///             1,0,0  0,0,1  90; Mitsuba's perspective sensor, fov along x)
///   FIELD     theta_phi, phi_theta, geodesic, duff, cubemap, perspective,
///             perspective=X,Y,Z; default: the mapping's standard field
///             (equirect theta_phi, cube and cross cubemap, mirrorball and octahedral
///             geodesic, hemispheres duff, perspective the camera's up)
/// Texels are indexed by viewing direction d; their Stokes frames are those of
/// the field at the direction of travel -d (as Mitsuba's film). See
/// docs/envmaps.md.
#[derive(Subcommand, Clone, Debug, PartialEq, Eq)]
#[command(verbatim_doc_comment)]
pub enum EnvmapCommand {
    /// Make an analytic test field (Rayleigh sky, ...) in a mapping
    Synth(SynthArgs),
    /// Resample a map to another mapping / frame field
    Convert(ConvertArgs),
    /// Write PNG panels s0, s1, s2, s3, DoLP, AoLP
    Show(ShowArgs),
    /// Write docs/envmaps.md: S2L2 vs naive resampling errors and speed
    Report(ReportArgs),
}

/// Make an analytic test field (Rayleigh sky, ...) in a mapping
///
/// Samples an analytic, frame-free Stokes field at the pixel centres of a map.
#[derive(Args, Clone, Debug, Default, PartialEq, Eq)]
pub struct SynthArgs {
    /// The mapping and frame field of the map (see s2l2 envmap --help)
    #[arg(long, value_name = "SPEC")]
    pub mapping: Option<String>,
    /// Width and height
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// rayleigh (default), uniform or axial
    ///
    /// rayleigh (default): single-scattering Rayleigh sky,
    /// DoLP sin^2(g)/(1+cos^2(g)), E-field perpendicular to the
    /// scattering plane, s0 ~ (550nm/lambda)^4 (1+cos^2 g) for
    /// R, G, B = 680, 550, 440 nm;
    /// uniform: unpolarized s0 = 1 with circular s3 (--s3);
    /// axial: linear polarization along the projection of --axis
    #[arg(long, value_name = "KIND", verbatim_doc_comment)]
    pub field_kind: Option<String>,
    /// Direction towards the sun (normalized; default 0.5,0.3,0.6)
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub sun: Option<String>,
    /// Axis of the axial field (normalized; default 0,0,1)
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub axis: Option<String>,
    /// Circular component of the uniform field, in [-1, 1] (default 0.5)
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub s3: Option<String>,
    /// rgb (default) or y (one channel)
    #[arg(long, value_name = "C")]
    pub channels: Option<String>,
    /// Threads that compress the output (default: all cores)
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub threads: Option<String>,
    /// Compression and sample type of the output.
    #[command(flatten)]
    pub write: WriteArgs,
    /// The output file
    #[arg(value_name = "OUT.exr")]
    pub out: Option<PathBuf>,
}

/// Resample a map to another mapping / frame field
///
/// Resamples IN to the mapping and frame field SPEC.
#[derive(Args, Clone, Debug, Default, PartialEq, Eq)]
pub struct ConvertArgs {
    /// The target's mapping and frame field
    #[arg(long, value_name = "SPEC")]
    pub to: Option<String>,
    /// The target's width and height
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// The input's mapping and field (default: the file's s2l2:mapping attribute)
    ///
    /// The input's mapping and field (default: the file's s2l2:mapping
    /// attribute; needed for files without it, e.g. Mitsuba renders:
    /// perspective/forward=../up=../fov=..)
    #[arg(long, value_name = "SPEC", verbatim_doc_comment)]
    pub from: Option<String>,
    /// s2l2 (default) or naive
    ///
    /// s2l2 (default): encode each source texel to S2L2 in its own frame,
    /// interpolate, decode in the target frame; naive: interpolate Stokes
    /// components, then rotate frames
    #[arg(long, value_name = "M", verbatim_doc_comment)]
    pub method: Option<String>,
    /// bilinear (default), nearest, or box
    ///
    /// bilinear (default), nearest, or box (area filter for downsampling:
    /// n x n bilinear samples per output texel, n = ceil(sqrt(source texels /
    /// output texels)), at most 8)
    #[arg(long, value_name = "F", verbatim_doc_comment)]
    pub filter: Option<String>,
    /// Worker threads of the resampling and of the output's compression (default: all cores)
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub threads: Option<String>,
    /// Compression and sample type of the output.
    #[command(flatten)]
    pub write: WriteArgs,
    /// The input file
    #[arg(value_name = "IN.exr")]
    pub input: Option<PathBuf>,
    /// The output file
    #[arg(value_name = "OUT.exr")]
    pub out: Option<PathBuf>,
}

/// How an EXR output is written (`synth`, `convert`).
#[derive(Args, Clone, Debug, Default, PartialEq, Eq)]
pub struct WriteArgs {
    /// zip (default), zips, piz, rle, none; lossy: pxr24, b44, b44a
    ///
    /// The output's compression: lossless zip (default; zlib, 16 rows per
    /// block), zips (zlib, 1 row), piz (wavelet, 32 rows), rle, none; lossy:
    /// pxr24 (f32 rounded to 24 bits; lossless with --half), b44 and b44a
    /// (lossy for --half, f32 stored uncompressed). Size/time trade-off:
    /// docs/envmaps.md
    #[arg(long, value_name = "C", verbatim_doc_comment)]
    pub compression: Option<String>,
    /// Write half floats (Mitsuba's default film format) instead of f32
    ///
    /// Write half floats (Mitsuba's default film format) instead of f32:
    /// each value rounded to nearest, relative error <= 2^-11 in the normal
    /// range; a finite value of magnitude >= 65520 (which would become inf)
    /// is an error
    #[arg(long, verbatim_doc_comment)]
    pub half: bool,
}

impl WriteArgs {
    /// The write options, with `threads` compression threads.
    fn options(&self, threads: usize) -> Result<WriteOptions, String> {
        let compression = match &self.compression {
            None => Compression::default(),
            Some(c) => c.parse().map_err(|e| format!("--compression: {e}"))?,
        };
        Ok(WriteOptions {
            compression,
            sample: if self.half { Sample::F16 } else { Sample::F32 },
            threads,
        })
    }
}

/// `--threads N` (1..=1024), default all cores.
fn parse_threads(t: Option<&str>) -> Result<usize, String> {
    match t {
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
        Some(t) => t
            .parse()
            .ok()
            .filter(|&n: &usize| (1..=1024).contains(&n))
            .ok_or_else(|| format!("--threads {t:?} is not an integer in 1..=1024")),
    }
}

/// Write PNG panels s0, s1, s2, s3, DoLP, AoLP
///
/// Writes DIR/P_s0.png, P_s1.png, P_s2.png, P_s3.png, P_dolp.png, P_aolp.png
/// (without P_ when no prefix is given): s0 tone-mapped, s1-s3 signed (red
/// negative, blue positive), DoLP (viridis), AoLP (cyclic), in the map's own
/// frame field.
#[derive(Args, Clone, Debug, Default, PartialEq, Eq)]
#[command(verbatim_doc_comment)]
pub struct ShowArgs {
    /// The output folder
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// The file name prefix
    #[arg(long, value_name = "P")]
    pub prefix: Option<String>,
    /// The input file
    #[arg(value_name = "IN.exr")]
    pub input: Option<PathBuf>,
}

/// Write docs/envmaps.md: S2L2 vs naive resampling errors and speed
///
/// Resamples an analytic Rayleigh sky between mappings with the S2L2 and the
/// naive method, compares both with the analytic truth, times them, and writes
/// DIR/envmaps.md with the images in DIR/envmaps/ (default DIR: docs).
#[derive(Args, Clone, Debug, Default, PartialEq, Eq)]
#[command(verbatim_doc_comment)]
pub struct ReportArgs {
    /// The docs folder (default docs)
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Timed runs per method (median reported; default 11)
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub runs: Option<String>,
    /// Output size of the throughput runs (default 1024x512)
    #[arg(long, value_name = "WxH")]
    pub bench_size: Option<String>,
}

impl EnvmapCommand {
    /// The subcommand's name.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Synth(_) => "synth",
            Self::Convert(_) => "convert",
            Self::Show(_) => "show",
            Self::Report(_) => "report",
        }
    }

    /// The options these arguments name.
    pub fn options(&self) -> Result<Options, String> {
        match self {
            Self::Synth(a) => a.options().map(Options::Synth),
            Self::Convert(a) => a.options().map(Options::Convert),
            Self::Show(a) => Ok(Options::Show {
                input: a.input.clone().ok_or("expected one input file, got 0")?,
                out: a.out.clone().ok_or("missing --out DIR")?,
                prefix: a.prefix.clone().unwrap_or_default(),
            }),
            Self::Report(a) => a.options().map(Options::Report),
        }
    }
}

impl SynthArgs {
    fn options(&self) -> Result<synth::Options, String> {
        let out = self.out.clone().ok_or("expected one output file, got 0")?;
        let spec = parse_spec(
            "--mapping",
            self.mapping.as_deref().ok_or("missing --mapping SPEC")?,
        )?;
        let size = parse_size(self.size.as_deref().ok_or("missing --size WxH")?)?;
        let field = match self.field_kind.as_deref().unwrap_or("rayleigh") {
            "rayleigh" => Field::Rayleigh {
                sun: parse_unit("sun", self.sun.as_deref().unwrap_or("0.5,0.3,0.6"))?,
            },
            "uniform" => {
                let v = self.s3.as_deref().unwrap_or("0.5");
                let s3: f64 = v
                    .parse()
                    .map_err(|_| format!("--s3 {v:?} is not a number"))?;
                if !(-1.0..=1.0).contains(&s3) {
                    return Err(format!("--s3 {v} is not in [-1, 1]"));
                }
                Field::Uniform { s3 }
            }
            "axial" => Field::Axial {
                axis: parse_unit("axis", self.axis.as_deref().unwrap_or("0,0,1"))?,
            },
            other => {
                return Err(format!(
                    "unknown --field-kind {other:?} (expected rayleigh, uniform or axial)"
                ))
            }
        };
        let channels = match self.channels.as_deref().unwrap_or("rgb") {
            "rgb" => vec!["R", "G", "B"],
            "y" => vec!["Y"],
            other => return Err(format!("unknown --channels {other:?} (expected rgb or y)")),
        };
        spec.mapping
            .check_size(size.0, size.1)
            .map_err(|e| format!("--size {}x{}: {e}", size.0, size.1))?;
        let write = self
            .write
            .options(parse_threads(self.threads.as_deref())?)?;
        Ok(synth::Options {
            field,
            spec,
            size,
            channels,
            write,
            out,
        })
    }
}

impl ConvertArgs {
    fn options(&self) -> Result<convert::Options, String> {
        let (Some(input), Some(out)) = (&self.input, &self.out) else {
            let n = usize::from(self.input.is_some()) + usize::from(self.out.is_some());
            return Err(format!(
                "expected an input and an output file, got {n} file argument(s)"
            ));
        };
        let to = parse_spec("--to", self.to.as_deref().ok_or("missing --to SPEC")?)?;
        let from = self
            .from
            .as_deref()
            .map(|s| parse_spec("--from", s))
            .transpose()?;
        let size = parse_size(self.size.as_deref().ok_or("missing --size WxH")?)?;
        to.mapping
            .check_size(size.0, size.1)
            .map_err(|e| format!("--size {}x{}: {e}", size.0, size.1))?;
        let method = match self.method.as_deref().unwrap_or("s2l2") {
            "s2l2" => Method::S2l2,
            "naive" => Method::Naive,
            other => {
                return Err(format!(
                    "unknown --method {other:?} (expected s2l2 or naive)"
                ))
            }
        };
        let filter = match self.filter.as_deref().unwrap_or("bilinear") {
            "nearest" => Filter::Nearest,
            "bilinear" => Filter::Bilinear,
            "box" => Filter::Box,
            other => {
                return Err(format!(
                    "unknown --filter {other:?} (expected nearest, bilinear or box)"
                ))
            }
        };
        let threads = parse_threads(self.threads.as_deref())?;
        let opts = resample::Options {
            method,
            filter,
            threads,
            ..Default::default()
        };
        Ok(convert::Options {
            input: input.clone(),
            from,
            to,
            size,
            resample: opts,
            write: self.write.options(threads)?,
            out: out.clone(),
        })
    }
}

impl ReportArgs {
    fn options(&self) -> Result<report::Options, String> {
        let mut o = report::Options {
            out: self.out.clone().unwrap_or_else(|| PathBuf::from("docs")),
            runs: 11,
            bench_size: (1024, 512),
        };
        if let Some(v) = &self.runs {
            o.runs = v
                .parse()
                .ok()
                .filter(|n| (1..=100).contains(n))
                .ok_or_else(|| format!("--runs {v:?} is not an integer in 1..=100"))?;
        }
        if let Some(v) = &self.bench_size {
            o.bench_size = parse_size(v)?;
            if o.bench_size.0 != 2 * o.bench_size.1 {
                return Err(format!(
                    "--bench-size {v}: must be 2n x n (equirectangular)"
                ));
            }
        }
        Ok(o)
    }
}
