//! Polarized environment maps (`s2l2::envmap`) on NumPy arrays: OpenEXR files in
//! Mitsuba 3's polarized channel layout (`exr::read`, `exr::write_with`), resampling
//! between mappings (`resample::resample`), the analytic test fields of
//! `s2l2 envmap synth` (`sky::Field::render`), and each mapping's texel directions and
//! Stokes frames.
//!
//! Images cross the boundary as `StokesImage`'s interleaved `f32` data,
//! `data[((y · width + x) · channels + c) · 4 + k]`, which is C order of a NumPy array of
//! shape `(height, width, channels, 4)`. Mapping specs `MAPPING[/KEY=VALUE…][:FIELD]`
//! are parsed by `MapSpec::parse` only (no second parser in Python). Texels are indexed by
//! the viewing direction `d`; their Stokes frames are the field's at the travel direction
//! `−d` (`MapSpec::frame`). Sizes are limited to `exr::MAX_PIXELS` pixels, as the CLI's
//! `--size`. The work runs with the GIL released; I/O errors are `OSError`s (the
//! subclass of the operating system's error kind), every other error a `ValueError`,
//! each with the Rust error's message.

use std::path::PathBuf;

use numpy::ndarray::{Array3, Array4};
use numpy::{IntoPyArray, PyArray3, PyArray4};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyPermissionError, PyValueError};
use pyo3::prelude::*;
use s2l2::envmap::exr::{self, Compression, ExrError, Sample, WriteOptions};
use s2l2::envmap::resample::{self, Filter, Method};
use s2l2::envmap::sky::Field;
use s2l2::envmap::{EnvMap, MapSpec, StokesImage};

use crate::buffers::{input, output, slice, slice_mut};
use crate::threads::with_threads;

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// An `ExrError` as a Python exception: `OSError` (by the error's kind) for I/O, else
/// `ValueError`; the message is the error's.
fn exr_error(e: ExrError) -> PyErr {
    let message = e.to_string();
    match &e {
        ExrError::Io { source, .. } => match source.kind() {
            std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(message),
            std::io::ErrorKind::PermissionDenied => PyPermissionError::new_err(message),
            _ => PyOSError::new_err(message),
        },
        _ => PyValueError::new_err(message),
    }
}

/// The spec `text` (argument `name`), parsed by `MapSpec::parse`.
fn spec(name: &str, text: &str) -> PyResult<MapSpec> {
    MapSpec::parse(text).map_err(|e| PyValueError::new_err(format!("{name} {text:?}: {e}")))
}

/// `spec` with a `w × h` image: `Mapping::check_size` and the pixel limit.
fn sized(name: &str, text: &str, w: usize, h: usize) -> PyResult<MapSpec> {
    let s = spec(name, text)?;
    if w.checked_mul(h).is_none_or(|n| n > exr::MAX_PIXELS) {
        return Err(PyValueError::new_err(format!(
            "size {w}x{h} exceeds the limit of {} pixels",
            exr::MAX_PIXELS
        )));
    }
    s.mapping
        .check_size(w, h)
        .map_err(|e| PyValueError::new_err(format!("{name} {text:?}, size {w}x{h}: {e}")))?;
    Ok(s)
}

/// `threads`, with 0 meaning one per core.
fn thread_count(threads: usize) -> usize {
    if threads == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        threads
    }
}

/// An image's data as a NumPy array of shape `(height, width, channels, 4)`, without a copy.
fn image_array(py: Python<'_>, img: StokesImage) -> PyResult<Bound<'_, PyArray4<f32>>> {
    let shape = (img.height(), img.width(), img.channels().len(), 4);
    let a = Array4::from_shape_vec(shape, img.into_data()).map_err(value_error)?;
    Ok(a.into_pyarray(py))
}

/// The image of the flat `f32` buffer `data` (`height · width · channels · 4` values),
/// copied into a `StokesImage` (without the GIL).
fn image_of(
    py: Python<'_>,
    data: &Bound<'_, PyAny>,
    w: usize,
    h: usize,
    channels: Vec<String>,
) -> PyResult<StokesImage> {
    let r = input::<f32>("data", data)?;
    let s = slice("data", &r)?;
    py.detach(|| StokesImage::from_data(w, h, channels, s.to_vec()))
        .map_err(value_error)
}

/// The canonical form of a mapping spec (`MapSpec`'s `Display`: every perspective option
/// and the field written out).
#[pyfunction]
pub fn envmap_parse(text: &str) -> PyResult<String> {
    Ok(spec("mapping", text)?.to_string())
}

/// What `envmap_read_exr` returns: the image, the mapping attribute, the channel names.
type ReadResult<'py> = (Bound<'py, PyArray4<f32>>, Option<String>, Vec<String>);

/// `exr::read_any` (one file, or a Stokes set for a path with `%d`): the image as
/// `(height, width, channels, 4)` float32, the file's `s2l2:mapping` attribute as stored
/// (or `None`), and the channel names.
#[pyfunction]
pub fn envmap_read_exr(py: Python<'_>, path: PathBuf) -> PyResult<ReadResult<'_>> {
    let (img, mapping) = py.detach(|| exr::read_any(&path)).map_err(exr_error)?;
    let channels = img.channels().to_vec();
    Ok((image_array(py, img)?, mapping, channels))
}

/// `exr::write_any` (one file, or a Stokes set for a path with `%d`) of the flat float32
/// `data` (a `width × height` image with the
/// channels `channels`). `mapping`, if given, is parsed, checked against the size and
/// stored in its canonical form (as `s2l2 envmap` stores it). `compression` by
/// `exr::Compression`'s names; `half` writes f16 samples.
#[pyfunction]
#[pyo3(signature = (path, data, width, height, channels, mapping = None, compression = "zip", half = false, threads = 1))]
#[allow(clippy::too_many_arguments)]
pub fn envmap_write_exr(
    py: Python<'_>,
    path: PathBuf,
    data: &Bound<'_, PyAny>,
    width: usize,
    height: usize,
    channels: Vec<String>,
    mapping: Option<&str>,
    compression: &str,
    half: bool,
    threads: usize,
) -> PyResult<()> {
    let canonical = match mapping {
        Some(m) => Some(sized("mapping", m, width, height)?.to_string()),
        None => None,
    };
    let compression: Compression = compression.parse().map_err(value_error)?;
    let options = WriteOptions {
        compression,
        sample: if half { Sample::F16 } else { Sample::F32 },
        threads: thread_count(threads),
    };
    let img = image_of(py, data, width, height, channels)?;
    py.detach(|| exr::write_any(&path, &img, canonical.as_deref(), &options))
        .map_err(exr_error)
}

/// `resample::resample` of the flat float32 `data` (a `width × height` map in the spec
/// `from_mapping`) to a `to_width × to_height` map in `to_mapping`:
/// `(to_height, to_width, channels, 4)` float32.
#[pyfunction]
#[pyo3(signature = (data, width, height, channels, from_mapping, to_mapping, to_width, to_height, method = "s2l2", filter = "bilinear", threads = 1))]
#[allow(clippy::too_many_arguments)]
pub fn envmap_resample<'py>(
    py: Python<'py>,
    data: &Bound<'py, PyAny>,
    width: usize,
    height: usize,
    channels: Vec<String>,
    from_mapping: &str,
    to_mapping: &str,
    to_width: usize,
    to_height: usize,
    method: &str,
    filter: &str,
    threads: usize,
) -> PyResult<Bound<'py, PyArray4<f32>>> {
    let from = sized("from_mapping", from_mapping, width, height)?;
    let to = sized("to_mapping", to_mapping, to_width, to_height)?;
    let opts = options(method, filter, threads)?;
    let src =
        EnvMap::new(image_of(py, data, width, height, channels)?, from).map_err(value_error)?;
    let out = py
        .detach(|| resample::resample(&src, to, to_width, to_height, opts, None))
        .map_err(value_error)?;
    image_array(py, out.image)
}

/// The options of `method`, `filter` and `threads` (the names and messages of
/// `s2l2 envmap convert --method` and `--filter`).
fn options(method: &str, filter: &str, threads: usize) -> PyResult<resample::Options> {
    let method = match method {
        "s2l2" => Method::S2l2,
        "naive" => Method::Naive,
        other => {
            return Err(PyValueError::new_err(format!(
                "unknown method {other:?} (expected s2l2 or naive)"
            )));
        }
    };
    let filter = match filter {
        "nearest" => Filter::Nearest,
        "bilinear" => Filter::Bilinear,
        "box" => Filter::Box,
        other => {
            return Err(PyValueError::new_err(format!(
                "unknown filter {other:?} (expected nearest, bilinear or box)"
            )));
        }
    };
    Ok(resample::Options {
        method,
        filter,
        threads: thread_count(threads),
        // As `s2l2 envmap convert`: the box filter's automatic n.
        box_n: None,
    })
}

/// `resample::Plan` of `width × height` maps in `from_mapping` with `channels` to
/// `to_width × to_height` in `to_mapping` (built on a zero map of that shape: a plan reads
/// no values); `apply` resamples one map's flat float32 `data` into a flat float32 `out`
/// by it, both in place (`Plan::apply_data`).
#[pyclass(module = "s2l2._s2l2", frozen)]
pub struct EnvmapPlan {
    plan: resample::Plan,
}

#[pymethods]
impl EnvmapPlan {
    #[new]
    #[pyo3(signature = (width, height, channels, from_mapping, to_mapping, to_width, to_height, method = "s2l2", filter = "bilinear", threads = 1))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        width: usize,
        height: usize,
        channels: Vec<String>,
        from_mapping: &str,
        to_mapping: &str,
        to_width: usize,
        to_height: usize,
        method: &str,
        filter: &str,
        threads: usize,
    ) -> PyResult<Self> {
        let from = sized("from_mapping", from_mapping, width, height)?;
        let to = sized("to_mapping", to_mapping, to_width, to_height)?;
        let opts = options(method, filter, threads)?;
        let names: Vec<&str> = channels.iter().map(String::as_str).collect();
        let image = StokesImage::zeros(width, height, &names).map_err(value_error)?;
        let src = EnvMap::new(image, from).map_err(value_error)?;
        let plan = py
            .detach(|| resample::Plan::new(&src, to, to_width, to_height, opts))
            .map_err(value_error)?;
        Ok(Self { plan })
    }

    /// The flat float32 `data` of a map of the plan's source shape, resampled into the
    /// flat float32 `out` of its target shape (without the GIL, neither copied).
    fn apply(
        &self,
        py: Python<'_>,
        data: &Bound<'_, PyAny>,
        out: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        let src = input::<f32>("data", data)?;
        let mut dst = output::<f32>("out", out)?;
        let (src, dst) = (slice("data", &src)?, slice_mut("out", &mut dst)?);
        py.detach(|| self.plan.apply_data(src, dst))
            .map_err(value_error)
    }

    /// The bytes the plan holds.
    #[getter]
    fn nbytes(&self) -> usize {
        self.plan.bytes()
    }
}

/// A vector made unit as `s2l2 envmap synth --sun/--axis` does (divided by its length;
/// zero or non-finite refused).
fn unit(name: &str, v: [f64; 3]) -> PyResult<[f64; 3]> {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if !(n > 0.0 && n.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name} {v:?} is not a non-zero finite vector"
        )));
    }
    Ok(v.map(|c| c / n))
}

/// `sky::Field::render` of the field `kind` (`rayleigh` with `sun`, `uniform` with `s3`,
/// `axial` with `axis`; the vectors normalized) at the texel centres of a `width × height`
/// map in `mapping`, one channel per name: `(height, width, channels, 4)` float32.
#[pyfunction]
#[pyo3(signature = (mapping, width, height, kind, sun, axis, s3, channels))]
#[allow(clippy::too_many_arguments)]
pub fn envmap_synth<'py>(
    py: Python<'py>,
    mapping: &str,
    width: usize,
    height: usize,
    kind: &str,
    sun: [f64; 3],
    axis: [f64; 3],
    s3: f64,
    channels: Vec<String>,
) -> PyResult<Bound<'py, PyArray4<f32>>> {
    let spec = sized("mapping", mapping, width, height)?;
    let field = match kind {
        "rayleigh" => Field::Rayleigh {
            sun: unit("sun", sun)?,
        },
        "uniform" => {
            if !(-1.0..=1.0).contains(&s3) {
                return Err(PyValueError::new_err(format!("s3 {s3} is not in [-1, 1]")));
            }
            Field::Uniform { s3 }
        }
        "axial" => Field::Axial {
            axis: unit("axis", axis)?,
        },
        other => {
            return Err(PyValueError::new_err(format!(
                "unknown kind {other:?} (expected rayleigh, uniform or axial)"
            )));
        }
    };
    let names: Vec<&str> = channels.iter().map(String::as_str).collect();
    let map = py
        .detach(|| field.render(spec, width, height, &names))
        .map_err(value_error)?;
    image_array(py, map.image)
}

/// The viewing direction of every texel centre of a `width × height` map in `mapping`:
/// `(height, width, 3)` float64, NaN outside the mapped region; rows split over `threads`
/// (the values do not depend on it).
#[pyfunction]
#[pyo3(signature = (mapping, width, height, threads = 1))]
pub fn envmap_directions<'py>(
    py: Python<'py>,
    mapping: &str,
    width: usize,
    height: usize,
    threads: usize,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let spec = sized("mapping", mapping, width, height)?;
    let data = py.detach(|| {
        by_rows(height, 3 * width, threads, |j, row| {
            for (i, px) in row.chunks_exact_mut(3).enumerate() {
                if let Some(d) = spec.mapping.texel_direction(width, height, i, j) {
                    px.copy_from_slice(&d);
                }
            }
        })
    })?;
    let out = Array3::from_shape_vec((height, width, 3), data).map_err(value_error)?;
    Ok(out.into_pyarray(py))
}

/// The Stokes frame of every texel of a `width × height` map in `mapping`
/// (`MapSpec::frame`: the field's columns at the travel direction `−d`):
/// `(height, width, 3, 3)` float64 with `[j, i, c, :]` column `c` (x̂, ŷ, ω̂ = −d), NaN
/// outside the mapped region; rows split over `threads`.
#[pyfunction]
#[pyo3(signature = (mapping, width, height, threads = 1))]
pub fn envmap_frames<'py>(
    py: Python<'py>,
    mapping: &str,
    width: usize,
    height: usize,
    threads: usize,
) -> PyResult<Bound<'py, PyArray4<f64>>> {
    let spec = sized("mapping", mapping, width, height)?;
    let data = py.detach(|| {
        by_rows(height, 9 * width, threads, |j, row| {
            for (i, px) in row.chunks_exact_mut(9).enumerate() {
                if let Some(d) = spec.mapping.texel_direction(width, height, i, j) {
                    for (c, col) in spec.frame(d).iter().enumerate() {
                        px[3 * c..3 * c + 3].copy_from_slice(col);
                    }
                }
            }
        })
    })?;
    let out = Array4::from_shape_vec((height, width, 3, 3), data).map_err(value_error)?;
    Ok(out.into_pyarray(py))
}

/// `rows` rows of `row_len` values, NaN until `fill(j, row)` writes row `j`, on `threads`
/// (`threads::with_threads`: 1 this thread, 0 one per core). Called without the GIL: the
/// NaN fill of a fresh buffer (its page faults) is most of a large call's time.
fn by_rows(
    rows: usize,
    row_len: usize,
    threads: usize,
    fill: impl Fn(usize, &mut [f64]) + Sync,
) -> PyResult<Vec<f64>> {
    let mut data = vec![f64::NAN; rows * row_len];
    if row_len == 0 {
        return Ok(data);
    }
    with_threads(thread_count(threads), |parallel| {
        if parallel {
            use rayon::prelude::*;
            data.par_chunks_mut(row_len)
                .enumerate()
                .for_each(|(j, row)| fill(j, row));
        } else {
            data.chunks_mut(row_len)
                .enumerate()
                .for_each(|(j, row)| fill(j, row));
        }
    })?;
    Ok(data)
}

/// The largest map size in pixels (`exr::MAX_PIXELS`, also the CLI's `--size` limit).
#[pyfunction]
pub fn envmap_max_pixels() -> usize {
    exr::MAX_PIXELS
}
