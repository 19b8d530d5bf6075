//! The calls: a kernel-table entry on array-of-structs buffers (`Batch::aos`), the
//! frame-field and direction-plus-field kernels (`Batch::frame_field`,
//! `encode_direction`, `decode_direction`), and the S2L2 distance. Each reads its
//! buffers in place, releases the GIL for the work and reports every Rust error as
//! a `ValueError` with the error's message.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use s2l2::batch::Batch;
use s2l2::frame::FrameError;
use s2l2::table::Entry;
use s2l2::{FrameField, Real};

use crate::buffers::{input, output, precision, slice, slice_mut, Precision};
use crate::threads::with_threads;

/// Runs `$body` with the type `$t` = f32 or f64 by the precision `$p`.
macro_rules! by_precision {
    ($p:expr, |$t:ident| $body:block) => {
        match $p {
            Precision::F32 => {
                type $t = f32;
                $body
            }
            Precision::F64 => {
                type $t = f64;
                $body
            }
        }
    };
}

/// A handle at this CPU's level, parallel or not.
fn batch<T>(parallel: bool) -> Batch<T> {
    Batch::new().parallel(parallel)
}

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The frame field of a name (`s2l2::FrameField`'s `FromStr`; its message otherwise).
pub fn field(text: &str) -> PyResult<FrameField> {
    text.parse::<FrameField>().map_err(value_error)
}

/// `s` as items of `N` scalars; ValueError when its length is not a multiple of `N`.
fn items<'a, T, const N: usize>(name: &str, s: &'a [T]) -> PyResult<&'a [[T; N]]> {
    match s.as_chunks::<N>() {
        (items, []) => Ok(items),
        _ => Err(PyValueError::new_err(format!(
            "`{name}` has {} scalars, not a multiple of the item size {N}",
            s.len()
        ))),
    }
}

fn items_mut<'a, T, const N: usize>(name: &str, s: &'a mut [T]) -> PyResult<&'a mut [[T; N]]> {
    let len = s.len();
    match s.as_chunks_mut::<N>() {
        (items, []) => Ok(items),
        _ => Err(PyValueError::new_err(format!(
            "`{name}` has {len} scalars, not a multiple of the item size {N}"
        ))),
    }
}

/// The batch kernel of the table entry `entry` on `n` items: `a` holds `n` frames
/// (`Entry::frame_len` scalars each), `b` `n` second inputs (or is `None` for a
/// kernel without one), `out` `n` outputs (`Entry::output_len`), each item in the
/// raw kernel's array order; all of the dtype of `a`.
#[pyfunction]
#[pyo3(signature = (entry, a, b, out, threads = 1))]
pub fn run_entry(
    py: Python<'_>,
    entry: &str,
    a: &Bound<'_, PyAny>,
    b: Option<&Bound<'_, PyAny>>,
    out: &Bound<'_, PyAny>,
    threads: usize,
) -> PyResult<()> {
    let e: Entry = entry.parse().map_err(value_error)?;
    by_precision!(precision("a", a)?, |T| {
        let ra = input::<T>("a", a)?;
        let rb = b.map(|b| input::<T>("b", b)).transpose()?;
        let mut ro = output::<T>("out", out)?;
        let sa = slice("a", &ra)?;
        let sb: &[T] = match &rb {
            Some(r) => slice("b", r)?,
            None => &[],
        };
        let so = slice_mut("out", &mut ro)?;
        py.detach(|| with_threads(threads, |par| batch::<T>(par).aos(e, sa, sb, so)))?
            .map_err(value_error)
    })
}

/// Without the GIL: checks the directions `w` (where `check`, [`check_units`]), then
/// runs `work` on `threads` threads ([`with_threads`]); errors as their messages.
fn on_directions<T: Real + Sync, E: std::fmt::Display + Send>(
    py: Python<'_>,
    w: &[[T; 3]],
    check: bool,
    threads: usize,
    work: impl FnOnce(bool) -> Result<(), E> + Send,
) -> Result<(), String> {
    py.detach(|| {
        if check {
            check_units(w)?;
        }
        with_threads(threads, work)
            .map_err(|e| e.to_string())?
            .map_err(|e| e.to_string())
    })
}

/// The first direction that is not finite or not unit (`|w|² − 1` beyond
/// `s2l2::frame::tolerance`, the rule of `s2l2::frame::check_frame_at`), as a message
/// that starts with the `FrameError`'s.
fn check_units<T: Real>(w: &[[T; 3]]) -> Result<(), String> {
    let tol = s2l2::frame::tolerance::<T>();
    for (i, v) in w.iter().enumerate() {
        let c = v.map(|x| x.to_f64());
        let e = if c.iter().any(|x| !x.is_finite()) {
            FrameError::NotFinite
        } else if ((c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) - 1.0).abs() > tol {
            FrameError::NotUnit
        } else {
            continue;
        };
        return Err(format!(
            "{e}: item {i} (flat index) is [{}, {}, {}]; |w|² − 1 must be within {tol:e} \
             (check=False takes w as given)",
            c[0], c[1], c[2]
        ));
    }
    Ok(())
}

/// A frame-field kernel (`kernel` = `frame`, `frame_x`, `encode` or `decode`) at the
/// unit directions `w` (3 scalars per item) of `field`: the frames (9 scalars, column by
/// column), their first column x̂ alone (3), the S2L2 encode of the Stokes vectors `b` (4) or the decode of the S2L2
/// vectors `b` (12). With `check`, every direction is checked first (nothing is
/// written when one fails).
#[pyfunction]
#[pyo3(signature = (kernel, field, w, b, out, check = true, threads = 1))]
#[allow(clippy::too_many_arguments)]
pub fn run_field(
    py: Python<'_>,
    kernel: &str,
    field: &str,
    w: &Bound<'_, PyAny>,
    b: Option<&Bound<'_, PyAny>>,
    out: &Bound<'_, PyAny>,
    check: bool,
    threads: usize,
) -> PyResult<()> {
    let f = self::field(field)?;
    if !matches!(kernel, "frame" | "frame_x" | "encode" | "decode") {
        return Err(PyValueError::new_err(format!(
            "no frame-field kernel `{kernel}` (frame, frame_x, encode, decode)"
        )));
    }
    let second = !matches!(kernel, "frame" | "frame_x");
    if second != b.is_some() {
        return Err(PyValueError::new_err(format!(
            "`{kernel}` with a field takes {} second input",
            if second { "a" } else { "no" }
        )));
    }
    by_precision!(precision("w", w)?, |T| {
        let rw = input::<T>("w", w)?;
        let rb = b.map(|b| input::<T>("b", b)).transpose()?;
        let mut ro = output::<T>("out", out)?;
        let w3 = items::<T, 3>("w", slice("w", &rw)?)?;
        let sb: &[T] = match &rb {
            Some(r) => slice("b", r)?,
            None => &[],
        };
        let so = slice_mut("out", &mut ro)?;
        let result = match kernel {
            "frame" => {
                let o = items_mut::<T, 9>("out", so)?;
                // [T; 9] items as [[T; 3]; 3] (column by column), as the kernel writes them.
                let o = o
                    .as_flattened_mut()
                    .as_chunks_mut::<3>()
                    .0
                    .as_chunks_mut::<3>()
                    .0;
                on_directions(py, w3, check, threads, |par| {
                    batch::<T>(par).frame_field(f, w3, o)
                })
            }
            "frame_x" => {
                let o = items_mut::<T, 3>("out", so)?;
                on_directions(py, w3, check, threads, |par| {
                    batch::<T>(par).frame_field_x(f, w3, o)
                })
            }
            "encode" => {
                let s = items::<T, 4>("s", sb)?;
                let r = items_mut::<T, 12>("out", so)?;
                on_directions(py, w3, check, threads, |par| {
                    batch::<T>(par).encode_direction(f, w3, s, r)
                })
            }
            _ => {
                let r = items::<T, 12>("r", sb)?;
                let s = items_mut::<T, 4>("out", so)?;
                on_directions(py, w3, check, threads, |par| {
                    batch::<T>(par).decode_direction(f, w3, r, s)
                })
            }
        };
        result.map_err(PyValueError::new_err)
    })
}

/// `s2l2::representation::distance` of the S2L2 vectors `a` and `b` (12 scalars per
/// item) into `out` (one scalar per item).
#[pyfunction]
pub fn run_distance(
    py: Python<'_>,
    a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
) -> PyResult<()> {
    by_precision!(precision("a", a)?, |T| {
        let (ra, rb) = (input::<T>("a", a)?, input::<T>("b", b)?);
        let mut ro = output::<T>("out", out)?;
        let a12 = items::<T, 12>("a", slice("a", &ra)?)?;
        let b12 = items::<T, 12>("b", slice("b", &rb)?)?;
        let o = slice_mut("out", &mut ro)?;
        if a12.len() != b12.len() || a12.len() != o.len() {
            return Err(PyValueError::new_err(format!(
                "item counts differ: a {}, b {}, out {}",
                a12.len(),
                b12.len(),
                o.len()
            )));
        }
        py.detach(|| {
            for ((x, y), d) in a12.iter().zip(b12).zip(o.iter_mut()) {
                *d = s2l2::representation::distance(x, y);
            }
        });
        Ok(())
    })
}
