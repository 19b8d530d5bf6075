//! `s2l2 envmap synth`: an analytic field (`s2l2::envmap::sky`) sampled in a mapping.

use std::path::PathBuf;

use s2l2::envmap::sky::Field;
use s2l2::envmap::MapSpec;

use super::{parse_size, parse_spec, split_args, write_map, Error};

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

/// Parses the arguments after `synth`.
pub fn parse(args: &[String]) -> Result<Option<Options>, String> {
    let flags = [
        "field-kind",
        "sun",
        "axis",
        "s3",
        "mapping",
        "size",
        "channels",
    ];
    let Some((pairs, pos)) = split_args(args, &flags)? else {
        return Ok(None);
    };
    let [out] = pos[..] else {
        return Err(format!("expected one output file, got {}", pos.len()));
    };
    let get = |k: &str| pairs.iter().find(|(n, _)| *n == k).map(|(_, v)| *v);
    let spec = parse_spec("--mapping", get("mapping").ok_or("missing --mapping SPEC")?)?;
    let size = parse_size(get("size").ok_or("missing --size WxH")?)?;
    let kind = get("field-kind").unwrap_or("rayleigh");
    let field = match kind {
        "rayleigh" => Field::Rayleigh {
            sun: parse_unit("sun", get("sun").unwrap_or("0.5,0.3,0.6"))?,
        },
        "uniform" => {
            let v = get("s3").unwrap_or("0.5");
            let s3: f64 = v
                .parse()
                .map_err(|_| format!("--s3 {v:?} is not a number"))?;
            if !(-1.0..=1.0).contains(&s3) {
                return Err(format!("--s3 {v} is not in [-1, 1]"));
            }
            Field::Uniform { s3 }
        }
        "axial" => Field::Axial {
            axis: parse_unit("axis", get("axis").unwrap_or("0,0,1"))?,
        },
        other => {
            return Err(format!(
                "unknown --field-kind {other:?} (expected rayleigh, uniform or axial)"
            ))
        }
    };
    let channels = match get("channels").unwrap_or("rgb") {
        "rgb" => vec!["R", "G", "B"],
        "y" => vec!["Y"],
        other => return Err(format!("unknown --channels {other:?} (expected rgb or y)")),
    };
    spec.mapping
        .check_size(size.0, size.1)
        .map_err(|e| format!("--size {}x{}: {e}", size.0, size.1))?;
    Ok(Some(Options {
        field,
        spec,
        size,
        channels,
        out: out.into(),
    }))
}

/// Renders and writes the map; returns the line printed on success.
pub fn run(o: &Options) -> Result<String, Error> {
    let map = o
        .field
        .render(o.spec, o.size.0, o.size.1, &o.channels)
        .map_err(|e| Error::Input(e.to_string()))?;
    write_map(&o.out, &map)?;
    Ok(format!(
        "{}: {}x{} {} ({})\n",
        o.out.display(),
        o.size.0,
        o.size.1,
        o.spec,
        o.channels.join(",")
    ))
}
