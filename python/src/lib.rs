//! `s2l2._s2l2`, the extension module under the Python package `s2l2`: the batch
//! kernels of the s2l2 crate ([`s2l2::batch::Batch`]) on flat, C-contiguous NumPy
//! buffers, with the GIL released during the work.
//!
//! The Stokes and Mueller calculus (`calculus`) runs the library's per-item functions
//! over the items the same way; polarized environment maps (`envmap`) read, write,
//! resample and synthesize `s2l2::envmap` images as `(height, width, channels, 4)` arrays.
//!
//! The Python package (`python/s2l2/__init__.py`) checks dtypes and shapes, broadcasts
//! and allocates the outputs; this module reads the buffers in place (no copy), runs
//! the kernel and turns every Rust error into a Python exception carrying the error's
//! message (never a panic across the FFI boundary). Kernel and form names come from
//! the kernel table ([`s2l2::table::Entry::ALL`]), field names from
//! [`s2l2::FrameField::NAMES`].

mod buffers;
mod calculus;
mod envmap;
mod run;
mod threads;

use pyo3::prelude::*;
use s2l2::table::Entry;

/// One row of the kernel table: `(name, kernel, form, frame_len, second_len,
/// output_len, has_angles, summary)`.
type EntryRow = (
    &'static str,
    &'static str,
    &'static str,
    usize,
    usize,
    usize,
    bool,
    &'static str,
);

/// Every entry of the kernel table (`s2l2::table::Entry::ALL`), in the generator's order.
#[pyfunction]
fn entries() -> Vec<EntryRow> {
    Entry::ALL
        .iter()
        .map(|e| {
            (
                e.name(),
                e.kernel(),
                e.form(),
                e.frame_len(),
                e.second_len(),
                e.output_len(),
                e.has_angles(),
                e.summary(),
            )
        })
        .collect()
}

/// The frame-field names (`s2l2::FrameField::NAMES`).
#[pyfunction]
fn field_names() -> Vec<&'static str> {
    s2l2::FrameField::NAMES.to_vec()
}

/// A frame field parsed as `s2l2::FrameField`'s `FromStr` (a name, its kebab-case
/// alias or `perspective=X,Y,Z`), written back in its canonical form.
#[pyfunction]
fn parse_field(text: &str) -> PyResult<String> {
    Ok(run::field(text)?.to_string())
}

/// The dispatch level the kernels run at (`s2l2::batch::Level::detect`).
#[pyfunction]
fn level() -> &'static str {
    s2l2::batch::Level::detect().name()
}

#[pymodule]
fn _s2l2(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(entries, m)?)?;
    m.add_function(wrap_pyfunction!(field_names, m)?)?;
    m.add_function(wrap_pyfunction!(parse_field, m)?)?;
    m.add_function(wrap_pyfunction!(level, m)?)?;
    m.add_function(wrap_pyfunction!(run::run_entry, m)?)?;
    m.add_function(wrap_pyfunction!(run::run_field, m)?)?;
    m.add_function(wrap_pyfunction!(run::run_distance, m)?)?;
    m.add_function(wrap_pyfunction!(calculus::run_calculus, m)?)?;
    m.add_function(wrap_pyfunction!(envmap::envmap_parse, m)?)?;
    m.add_function(wrap_pyfunction!(envmap::envmap_read_exr, m)?)?;
    m.add_function(wrap_pyfunction!(envmap::envmap_write_exr, m)?)?;
    m.add_function(wrap_pyfunction!(envmap::envmap_resample, m)?)?;
    m.add_class::<envmap::EnvmapPlan>()?;
    m.add_function(wrap_pyfunction!(envmap::envmap_synth, m)?)?;
    m.add_function(wrap_pyfunction!(envmap::envmap_directions, m)?)?;
    m.add_function(wrap_pyfunction!(envmap::envmap_frames, m)?)?;
    m.add_function(wrap_pyfunction!(envmap::envmap_max_pixels, m)?)?;
    Ok(())
}
