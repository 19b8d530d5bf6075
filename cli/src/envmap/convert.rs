//! `s2l2 envmap convert`: resampling to another mapping / frame field
//! (`s2l2::envmap::resample`), with a progress bar.

use std::path::PathBuf;

use s2l2::envmap::resample;
use s2l2::envmap::MapSpec;

use super::{progress_bar, read_map, write_map, Error};

/// Options of `convert`.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Input file.
    pub input: PathBuf,
    /// The input's spec, overriding the file's attribute.
    pub from: Option<MapSpec>,
    /// Target spec.
    pub to: MapSpec,
    /// Target size.
    pub size: (usize, usize),
    /// Resampling options.
    pub resample: resample::Options,
    /// How the output is written (compression, sample type, threads).
    pub write: s2l2::envmap::exr::WriteOptions,
    /// Output file.
    pub out: PathBuf,
}

/// Reads, resamples, writes; returns the line printed on success.
pub fn run(o: &Options) -> Result<String, Error> {
    let src = read_map(&o.input, o.from)?;
    let bar = progress_bar(o.size.1 as u64, "convert");
    let cb = |rows: usize| bar.set_position(rows as u64);
    let out = resample::resample(&src, o.to, o.size.0, o.size.1, o.resample, Some(&cb))
        .map_err(|e| Error::Input(e.to_string()))?;
    bar.finish_and_clear();
    write_map(&o.out, &out, &o.write)?;
    Ok(format!(
        "{}: {}x{} {} from {} ({:?}, {:?})\n",
        o.out.display(),
        o.size.0,
        o.size.1,
        o.to,
        src.spec,
        o.resample.method,
        o.resample.filter
    ))
}
