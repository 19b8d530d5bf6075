//! `s2l2 envmap convert`: resampling to another mapping / frame field
//! (`s2l2::envmap::resample`), with a progress bar.

use std::path::PathBuf;

use s2l2::envmap::resample::{self, Filter, Method};
use s2l2::envmap::MapSpec;

use super::{parse_size, parse_spec, progress_bar, read_map, split_args, write_map, Error};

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
    /// Output file.
    pub out: PathBuf,
}

/// Parses the arguments after `convert`.
pub fn parse(args: &[String]) -> Result<Option<Options>, String> {
    let flags = ["to", "from", "size", "method", "filter", "threads"];
    let Some((pairs, pos)) = split_args(args, &flags)? else {
        return Ok(None);
    };
    let [input, out] = pos[..] else {
        return Err(format!(
            "expected an input and an output file, got {} file argument(s)",
            pos.len()
        ));
    };
    let get = |k: &str| pairs.iter().find(|(n, _)| *n == k).map(|(_, v)| *v);
    let to = parse_spec("--to", get("to").ok_or("missing --to SPEC")?)?;
    let from = get("from").map(|s| parse_spec("--from", s)).transpose()?;
    let size = parse_size(get("size").ok_or("missing --size WxH")?)?;
    to.mapping
        .check_size(size.0, size.1)
        .map_err(|e| format!("--size {}x{}: {e}", size.0, size.1))?;
    let method = match get("method").unwrap_or("s2l2") {
        "s2l2" => Method::S2l2,
        "naive" => Method::Naive,
        other => {
            return Err(format!(
                "unknown --method {other:?} (expected s2l2 or naive)"
            ))
        }
    };
    let filter = match get("filter").unwrap_or("bilinear") {
        "nearest" => Filter::Nearest,
        "bilinear" => Filter::Bilinear,
        "box" => Filter::Box,
        other => {
            return Err(format!(
                "unknown --filter {other:?} (expected nearest, bilinear or box)"
            ))
        }
    };
    let mut opts = resample::Options {
        method,
        filter,
        ..Default::default()
    };
    if let Some(t) = get("threads") {
        opts.threads = t
            .parse()
            .ok()
            .filter(|&n: &usize| (1..=1024).contains(&n))
            .ok_or_else(|| format!("--threads {t:?} is not an integer in 1..=1024"))?;
    }
    Ok(Some(Options {
        input: input.into(),
        from,
        to,
        size,
        resample: opts,
        out: out.into(),
    }))
}

/// Reads, resamples, writes; returns the line printed on success.
pub fn run(o: &Options) -> Result<String, Error> {
    let src = read_map(&o.input, o.from)?;
    let bar = progress_bar(o.size.1 as u64, "convert");
    let cb = |rows: usize| bar.set_position(rows as u64);
    let out = resample::resample(&src, o.to, o.size.0, o.size.1, o.resample, Some(&cb))
        .map_err(|e| Error::Input(e.to_string()))?;
    bar.finish_and_clear();
    write_map(&o.out, &out)?;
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
