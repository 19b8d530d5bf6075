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

/// A failure of a subcommand: bad input (exit status 2) or I/O (1).
#[derive(Debug)]
pub enum Error {
    /// Bad input: a malformed file, a size that does not fit, a missing mapping.
    Input(String),
    /// Reading or writing failed.
    Io(String),
}

/// Reads an EXR map (or a Stokes set, for a path with `%d`); its mapping from `from` or the
/// file's attribute.
pub(crate) fn read_map(path: &Path, from: Option<MapSpec>) -> Result<EnvMap, Error> {
    let (image, attr) = exr::read_any(path).map_err(|e| match e {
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

/// Writes a map (or a Stokes set, for a path with `%d`) with its spec attribute
/// (atomically, file by file). A value beyond the half-float range
/// is bad input (exit status 2), any other failure I/O (1).
pub(crate) fn write_map(
    path: &Path,
    map: &EnvMap,
    options: &exr::WriteOptions,
) -> Result<(), Error> {
    exr::write_any(path, &map.image, Some(&map.spec.to_string()), options).map_err(|e| match e {
        exr::ExrError::HalfOverflow { .. } => Error::Input(format!("{}: {e}", path.display())),
        _ => Error::Io(e.to_string()),
    })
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
    exr::read_any(path)
        .map(|(img, _)| img)
        .map_err(|e| match e {
            exr::ExrError::Io { .. } => Error::Io(e.to_string()),
            _ => Error::Input(e.to_string()),
        })
}
