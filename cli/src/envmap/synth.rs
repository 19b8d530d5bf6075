//! `s2l2 envmap synth`: an analytic field (`s2l2::envmap::sky`) sampled in a mapping.

use std::path::PathBuf;

use s2l2::envmap::sky::Field;
use s2l2::envmap::MapSpec;

use super::{write_map, Error};

/// Options of `synth`.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The field.
    pub field: Field,
    /// Mapping and frame field.
    pub spec: MapSpec,
    /// Width and height.
    pub size: (usize, usize),
    /// Channel names.
    pub channels: Vec<&'static str>,
    /// How the output is written (compression, sample type, threads).
    pub write: s2l2::envmap::exr::WriteOptions,
    /// Output file.
    pub out: PathBuf,
}

/// A unit vector from `X,Y,Z` (normalized; zero or non-finite rejected).
pub(crate) fn parse_unit(flag: &str, v: &str) -> Result<[f64; 3], String> {
    let bad = || format!("--{flag} {v:?} is not a non-zero vector X,Y,Z");
    let p: Vec<f64> = v
        .split(',')
        .map(|c| c.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    let [x, y, z] = p[..] else { return Err(bad()) };
    let n = (x * x + y * y + z * z).sqrt();
    if !(n > 0.0 && n.is_finite()) {
        return Err(bad());
    }
    Ok([x / n, y / n, z / n])
}

/// Renders and writes the map; returns the line printed on success.
pub fn run(o: &Options) -> Result<String, Error> {
    let map = o
        .field
        .render(o.spec, o.size.0, o.size.1, &o.channels)
        .map_err(|e| Error::Input(e.to_string()))?;
    write_map(&o.out, &map, &o.write)?;
    Ok(format!(
        "{}: {}x{} {} ({})\n",
        o.out.display(),
        o.size.0,
        o.size.1,
        o.spec,
        o.channels.join(",")
    ))
}
