//! `s2l2 envmap`: polarized environment maps — make test fields (`synth`), resample between
//! mappings (`convert`), draw PNG panels (`show`) and write the resampling report
//! (`report`, `docs/envmaps.md`). Maps are OpenEXR files in Mitsuba 3's polarized channel
//! layout (`s2l2::envmap::exr`); the mapping spec `MAPPING[/KEY=VALUE…][:FIELD]` is stored in
//! the file's `s2l2:mapping` attribute.

pub mod convert;
pub mod report;
pub mod show;
pub mod synth;

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use s2l2::envmap::{exr, EnvMap, MapSpec};

use crate::args::{Command, UsageError};

/// `s2l2 envmap --help`.
pub const USAGE: &str = "\
Usage: s2l2 envmap SUBCOMMAND [ARGS]

Polarized environment maps (OpenEXR, Mitsuba 3's polarized channel layout
S0.R ... S3.B; the mapping spec is stored in the attribute s2l2:mapping).

Subcommands:
  synth     make an analytic test field (Rayleigh sky, ...) in a mapping
  convert   resample a map to another mapping / frame field
  show      write PNG panels s0, s1, s2, s3, DoLP, AoLP
  report    write docs/envmaps.md: S2L2 vs naive resampling errors and speed

Mapping specs: MAPPING[/KEY=VALUE...][:FIELD]
  MAPPING   equirect (any size, usually 2:1), cube (6n x n strip, faces
            +x -x +y -y +z -z), mirrorball, octahedral, hemispheres (2n x n),
            perspective (keys forward=X,Y,Z up=X,Y,Z fov=DEGREES; defaults
            1,0,0  0,0,1  90; Mitsuba's perspective sensor, fov along x)
  FIELD     theta-phi, phi-theta, geodesic, duff, cubemap, perspective,
            perspective=X,Y,Z; default: the mapping's standard field
            (equirect theta-phi, cube cubemap, mirrorball and octahedral
            geodesic, hemispheres duff, perspective the camera's up)
Texels are indexed by viewing direction d; their Stokes frames are those of
the field at the direction of travel -d (as Mitsuba's film). See
docs/envmaps.md.

Run 's2l2 envmap SUBCOMMAND --help' for the options.
";

/// `s2l2 envmap synth --help`.
pub const SYNTH: &str = "\
Usage: s2l2 envmap synth --mapping SPEC --size WxH [--field-kind KIND]
                         [--sun X,Y,Z] [--axis X,Y,Z] [--s3 V]
                         [--channels rgb|y] OUT.exr

Samples an analytic, frame-free Stokes field at the pixel centres of a map.

  --field-kind KIND  rayleigh (default): single-scattering Rayleigh sky,
                     DoLP sin^2(g)/(1+cos^2(g)), E-field perpendicular to the
                     scattering plane, s0 ~ (550nm/lambda)^4 (1+cos^2 g) for
                     R, G, B = 680, 550, 440 nm;
                     uniform: unpolarized s0 = 1 with circular s3 (--s3);
                     axial: linear polarization along the projection of --axis
  --sun X,Y,Z        direction towards the sun (normalized; default 0.5,0.3,0.6)
  --axis X,Y,Z       axis of the axial field (normalized; default 0,0,1)
  --s3 V             circular component of the uniform field, in [-1, 1]
                     (default 0.5)
  --channels C       rgb (default) or y (one channel)
";

/// `s2l2 envmap convert --help`.
pub const CONVERT: &str = "\
Usage: s2l2 envmap convert IN.exr --to SPEC --size WxH [--from SPEC]
                           [--method s2l2|naive] [--filter nearest|bilinear|box]
                           [--threads N] OUT.exr

Resamples IN to the mapping and frame field SPEC.

  --from SPEC     the input's mapping and field (default: the file's
                  s2l2:mapping attribute; needed for files without it, e.g.
                  Mitsuba renders: perspective/forward=../up=../fov=..)
  --method M      s2l2 (default): encode each source texel to S2L2 in its own
                  frame, interpolate, decode in the target frame; naive:
                  interpolate Stokes components, then rotate frames
  --filter F      bilinear (default), nearest, or box (area filter for
                  downsampling: n x n bilinear samples per output texel,
                  n = ceil(sqrt(source texels / output texels)), at most 8)
  --threads N     worker threads (default: all cores)
";

/// `s2l2 envmap show --help`.
pub const SHOW: &str = "\
Usage: s2l2 envmap show IN.exr --out DIR [--prefix P]

Writes DIR/P_s0.png, P_s1.png, P_s2.png, P_s3.png, P_dolp.png, P_aolp.png
(without P_ when no prefix is given): s0 tone-mapped, s1-s3 signed (red
negative, blue positive), DoLP (viridis), AoLP (cyclic), in the map's own
frame field.
";

/// `s2l2 envmap report --help`.
pub const REPORT: &str = "\
Usage: s2l2 envmap report [--out DIR] [--runs N] [--bench-size WxH]

Resamples an analytic Rayleigh sky between mappings with the S2L2 and the
naive method, compares both with the analytic truth, times them, and writes
DIR/envmaps.md with the images in DIR/envmaps/ (default DIR: docs).

  --runs N           timed runs per method (median reported; default 5)
  --bench-size WxH   output size of the throughput runs (default 1024x512)
";

/// The synopsis shown with a usage error.
pub const SYNOPSIS: &str =
    "Usage: s2l2 envmap synth|convert|show|report [ARGS] (see s2l2 envmap --help)";

/// What `s2l2 envmap` does.
#[derive(Clone, Debug, PartialEq)]
pub enum Options {
    /// `synth`.
    Synth(synth::Options),
    /// `convert`.
    Convert(convert::Options),
    /// `show`.
    Show {
        /// Input file.
        input: PathBuf,
        /// Output folder.
        out: PathBuf,
        /// File name prefix.
        prefix: String,
    },
    /// `report`.
    Report(report::Options),
}

fn usage(message: String, synopsis: &'static str, help: &'static str) -> UsageError {
    UsageError {
        message,
        synopsis,
        help,
    }
}

/// `--flag value` pairs (flag without the dashes) and positional arguments.
pub(crate) type Split<'a> = (Vec<(&'a str, &'a str)>, Vec<&'a str>);

/// Splits `args` into `--flag value` pairs and positional arguments; `--help` returns
/// `Ok(None)`.
pub(crate) fn split_args<'a>(
    args: &'a [String],
    flags: &[&str],
) -> Result<Option<Split<'a>>, String> {
    let mut pairs = Vec::new();
    let mut pos = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "-h" || a == "--help" {
            return Ok(None);
        }
        if let Some(name) = a.strip_prefix("--") {
            if !flags.contains(&name) {
                return Err(format!("unknown option {a:?}"));
            }
            let Some(v) = it.next() else {
                return Err(format!("option {a} needs a value"));
            };
            if pairs.iter().any(|(n, _)| *n == name) {
                return Err(format!("option {a} given twice"));
            }
            pairs.push((name, v.as_str()));
        } else if a.starts_with('-') && a.len() > 1 {
            return Err(format!("unknown option {a:?}"));
        } else {
            pos.push(a.as_str());
        }
    }
    Ok(Some((pairs, pos)))
}

/// `WxH` with both positive.
pub(crate) fn parse_size(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("size {s:?} is not WxH with positive integers");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (usize, usize) = (w.parse().map_err(|_| bad())?, h.parse().map_err(|_| bad())?);
    if w == 0 || h == 0 || w.checked_mul(h).is_none_or(|n| n > exr::MAX_PIXELS) {
        return Err(bad());
    }
    Ok((w, h))
}

/// A mapping spec, with the option name in the message.
pub(crate) fn parse_spec(flag: &str, s: &str) -> Result<MapSpec, String> {
    MapSpec::parse(s).map_err(|e| format!("{flag} {s:?}: {e}"))
}

/// Parses the arguments after `s2l2 envmap`.
pub fn parse(args: &[String]) -> Result<Command, UsageError> {
    let Some((sub, rest)) = args.split_first() else {
        return Err(usage(
            "missing SUBCOMMAND".into(),
            SYNOPSIS,
            "s2l2 envmap --help",
        ));
    };
    let (help, text) = match sub.as_str() {
        "-h" | "--help" => return Ok(Command::Help(USAGE)),
        "synth" => ("s2l2 envmap synth --help", SYNTH),
        "convert" => ("s2l2 envmap convert --help", CONVERT),
        "show" => ("s2l2 envmap show --help", SHOW),
        "report" => ("s2l2 envmap report --help", REPORT),
        other => {
            return Err(usage(
                format!(
                    "unknown envmap subcommand {other:?} (expected synth, convert, show or report)"
                ),
                SYNOPSIS,
                "s2l2 envmap --help",
            ))
        }
    };
    let synopsis = text.lines().next().unwrap_or(SYNOPSIS);
    let synopsis: &'static str = synopsis;
    let err = |m: String| usage(format!("envmap {sub}: {m}"), synopsis, help);
    let parsed = match sub.as_str() {
        "synth" => synth::parse(rest).map(|o| o.map(Options::Synth)),
        "convert" => convert::parse(rest).map(|o| o.map(Options::Convert)),
        "show" => parse_show(rest),
        _ => report::parse(rest).map(|o| o.map(Options::Report)),
    };
    match parsed {
        Ok(Some(o)) => Ok(Command::Envmap(o)),
        Ok(None) => Ok(Command::Help(text)),
        Err(m) => Err(err(m)),
    }
}

fn parse_show(args: &[String]) -> Result<Option<Options>, String> {
    let Some((pairs, pos)) = split_args(args, &["out", "prefix"])? else {
        return Ok(None);
    };
    let [input] = pos[..] else {
        return Err(format!("expected one input file, got {}", pos.len()));
    };
    let mut out = None;
    let mut prefix = String::new();
    for (k, v) in pairs {
        match k {
            "out" => out = Some(PathBuf::from(v)),
            _ => prefix = v.to_string(),
        }
    }
    Ok(Some(Options::Show {
        input: input.into(),
        out: out.ok_or("missing --out DIR")?,
        prefix,
    }))
}

/// A failure of a subcommand: bad input (exit status 2) or I/O (1).
#[derive(Debug)]
pub enum Error {
    /// Bad input: a malformed file, a size that does not fit, a missing mapping.
    Input(String),
    /// Reading or writing failed.
    Io(String),
}

/// Reads an EXR map; its mapping from `from` or the file's attribute.
pub(crate) fn read_map(path: &Path, from: Option<MapSpec>) -> Result<EnvMap, Error> {
    let (image, attr) = exr::read(path).map_err(|e| match e {
        exr::ExrError::Io { .. } => Error::Io(e.to_string()),
        _ => Error::Input(e.to_string()),
    })?;
    let spec = match (from, attr) {
        (Some(s), _) => s,
        (None, Some(a)) => MapSpec::parse(&a).map_err(|e| {
            Error::Input(format!("{}: mapping attribute {a:?}: {e}", path.display()))
        })?,
        (None, None) => {
            return Err(Error::Input(format!(
                "{}: no s2l2:mapping attribute; give the mapping with --from SPEC",
                path.display()
            )))
        }
    };
    EnvMap::new(image, spec).map_err(|e| Error::Input(format!("{}: {e}", path.display())))
}

/// Writes a map with its spec attribute (atomically).
pub(crate) fn write_map(path: &Path, map: &EnvMap) -> Result<(), Error> {
    exr::write(path, &map.image, Some(&map.spec.to_string())).map_err(|e| Error::Io(e.to_string()))
}

/// A progress bar on stderr over `len` rows (hidden unless stderr is a terminal).
pub(crate) fn progress_bar(len: u64, prefix: &'static str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{prefix:>10} [{bar:40}] {pos}/{len} rows {elapsed}<{eta}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix(prefix);
    bar
}

/// Runs `s2l2 envmap`; messages to `stdout` / `stderr`; returns the exit status.
pub fn run<W: Write, E: Write>(options: &Options, mut stdout: W, mut stderr: E) -> u8 {
    let result = match options {
        Options::Synth(o) => synth::run(o),
        Options::Convert(o) => convert::run(o),
        Options::Show { input, out, prefix } => read_map_any(input).and_then(|img| {
            show::write_panels(&img, out, prefix)
                .map(|paths| {
                    paths
                        .iter()
                        .map(|p| p.display().to_string())
                        .collect::<Vec<_>>()
                        .join("\n")
                        + "\n"
                })
                .map_err(Error::Io)
        }),
        Options::Report(o) => report::run(o),
    };
    match result {
        Ok(text) => match stdout
            .write_all(text.as_bytes())
            .and_then(|()| stdout.flush())
        {
            Ok(()) => crate::EXIT_OK,
            Err(_) => crate::EXIT_IO,
        },
        Err(Error::Input(m)) => {
            let _ = writeln!(stderr, "s2l2: {m}");
            crate::EXIT_USAGE
        }
        Err(Error::Io(m)) => {
            let _ = writeln!(stderr, "s2l2: {m}");
            crate::EXIT_IO
        }
    }
}

/// The image of an EXR file (no mapping needed).
fn read_map_any(path: &Path) -> Result<s2l2::envmap::StokesImage, Error> {
    exr::read(path).map(|(img, _)| img).map_err(|e| match e {
        exr::ExrError::Io { .. } => Error::Io(e.to_string()),
        _ => Error::Input(e.to_string()),
    })
}
