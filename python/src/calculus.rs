//! Stokes and Mueller calculus on batches of items: Stokes vectors re-expressed in
//! another frame (`s2l2::stokes`), Mueller matrices re-expressed for new frames, their
//! 12×12 S2L2 operators and Mitsuba's reference-vector rotators (`s2l2::mueller`).
//!
//! Layouts (C order, as the Python package's arrays): a frame is 9 scalars, its columns
//! x̂, ŷ, ω̂ one after the other; a Mueller matrix is 16, row by row (`m[i][j]` acts on
//! `s[j]`); a 12×12 operator is 144, row by row; Stokes vectors 4, directions 3.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use s2l2::frame::FrameError;
use s2l2::{mueller, stokes, Frame, Real};

use crate::buffers::{input, output, precision, slice, slice_mut, Precision};

/// A precision with its glam frame type (`Mat3`, `DMat3`).
trait Scalar: Real + numpy::Element {
    type Mat: Frame<Real = Self>;
}

impl Scalar for f32 {
    type Mat = glam::Mat3;
}

impl Scalar for f64 {
    type Mat = glam::DMat3;
}

/// The calls, each with the scalars per item of its inputs and output.
#[derive(Clone, Copy)]
enum Call {
    /// `s` (4), `from`, `to` (9 each) → `stokes::rotate` (4).
    RotateStokes,
    /// `m` (16), `in_old`, `in_new`, `out_old`, `out_new` (9 each) →
    /// `mueller::rotate_mueller_basis` (16).
    RotateMueller,
    /// `m` (16), `f_in`, `f_out` (9 each) → `mueller::lift` (144).
    Lift,
    /// `forward`, `current`, `target` (3 each) → `mueller::rotate_stokes_basis` (16).
    RotateStokesBasis,
}

impl Call {
    fn parse(name: &str) -> PyResult<Self> {
        Ok(match name {
            "rotate_stokes" => Call::RotateStokes,
            "rotate_mueller" => Call::RotateMueller,
            "lift" => Call::Lift,
            "rotate_stokes_basis" => Call::RotateStokesBasis,
            _ => {
                return Err(PyValueError::new_err(format!(
                    "no calculus call `{name}` (rotate_stokes, rotate_mueller, lift, \
                     rotate_stokes_basis)"
                )));
            }
        })
    }

    /// Scalars per item of each input.
    fn inputs(self) -> &'static [usize] {
        match self {
            Call::RotateStokes => &[4, 9, 9],
            Call::RotateMueller => &[16, 9, 9, 9, 9],
            Call::Lift => &[16, 9, 9],
            Call::RotateStokesBasis => &[3, 3, 3],
        }
    }

    /// Scalars per item of the output.
    fn output(self) -> usize {
        match self {
            Call::RotateStokes => 4,
            Call::RotateMueller | Call::RotateStokesBasis => 16,
            Call::Lift => 144,
        }
    }

    /// One item: `x[k]` holds input k's scalars; with `check`, the checked function.
    fn item<T: Scalar>(self, x: &[&[T]], out: &mut [T], check: bool) -> Result<(), FrameError> {
        match self {
            Call::RotateStokes => {
                let (s, a, b) = (array(x[0]), frame::<T>(x[1]), frame::<T>(x[2]));
                let r = if check {
                    stokes::try_rotate(s, a, b)?
                } else {
                    stokes::rotate(s, a, b)
                };
                out.copy_from_slice(&r);
            }
            Call::RotateMueller => {
                let m = matrix::<T, 4>(x[0]);
                let f = [1, 2, 3, 4].map(|k| frame::<T>(x[k]));
                let r = if check {
                    mueller::try_rotate_mueller_basis(&m, f[0], f[1], f[2], f[3])?
                } else {
                    mueller::rotate_mueller_basis(&m, f[0], f[1], f[2], f[3])
                };
                out.copy_from_slice(r.as_flattened());
            }
            Call::Lift => {
                let m = matrix::<T, 4>(x[0]);
                let (a, b) = (frame::<T>(x[1]), frame::<T>(x[2]));
                let r = if check {
                    mueller::try_lift(&m, a, b)?
                } else {
                    mueller::lift(&m, a, b)
                };
                out.copy_from_slice(r.as_flattened());
            }
            Call::RotateStokesBasis => {
                let (w, c, t) = (array(x[0]), array(x[1]), array(x[2]));
                let r = if check {
                    mueller::try_rotate_stokes_basis(w, c, t)?
                } else {
                    mueller::rotate_stokes_basis(w, c, t)
                };
                out.copy_from_slice(r.as_flattened());
            }
        }
        Ok(())
    }
}

fn array<T: Copy, const N: usize>(s: &[T]) -> [T; N] {
    std::array::from_fn(|i| s[i])
}

/// `N × N` scalars, row by row.
fn matrix<T: Copy, const N: usize>(s: &[T]) -> [[T; N]; N] {
    std::array::from_fn(|i| array(&s[i * N..]))
}

/// 9 scalars, column by column.
fn frame<T: Scalar>(s: &[T]) -> T::Mat {
    T::Mat::from_columns(matrix::<T, 3>(s))
}

/// Runs `call` over every item (without the GIL); the first failing item's error, with
/// its flat index, stops it.
fn run<T: Scalar>(call: Call, x: &[&[T]], out: &mut [T], check: bool) -> Result<(), String> {
    let n_out = call.output();
    let n = out.len() / n_out;
    for (k, (&len, s)) in call.inputs().iter().zip(x).enumerate() {
        if s.len() != n * len || out.len() != n * n_out {
            return Err(format!(
                "input {k} has {} scalars and out {}: not {n} items of {len} and {n_out}",
                s.len(),
                out.len()
            ));
        }
    }
    let mut item = vec![&[][..]; x.len()];
    for (i, o) in out.chunks_exact_mut(n_out).enumerate() {
        for ((slot, s), &len) in item.iter_mut().zip(x).zip(call.inputs()) {
            *slot = &s[i * len..(i + 1) * len];
        }
        call.item(&item, o, check).map_err(|e| {
            format!("{e}: item {i} (flat index) (check=False takes the frames as given)")
        })?;
    }
    Ok(())
}

/// The calculus call `call` on flat C-contiguous buffers of one dtype: `inputs` in the
/// call's order, `out` written; with `check`, every frame is checked first as the
/// library's `try_` functions do (a ValueError names the first failing item).
#[pyfunction]
#[pyo3(signature = (call, inputs, out, check = true))]
pub fn run_calculus(
    py: Python<'_>,
    call: &str,
    inputs: Vec<Bound<'_, PyAny>>,
    out: &Bound<'_, PyAny>,
    check: bool,
) -> PyResult<()> {
    let c = Call::parse(call)?;
    if inputs.len() != c.inputs().len() {
        return Err(PyValueError::new_err(format!(
            "`{call}` takes {} inputs, got {}",
            c.inputs().len(),
            inputs.len()
        )));
    }
    macro_rules! on {
        ($t:ty) => {{
            let borrows = inputs
                .iter()
                .enumerate()
                .map(|(k, a)| input::<$t>(&format!("input {k}"), a))
                .collect::<PyResult<Vec<_>>>()?;
            let x = borrows
                .iter()
                .enumerate()
                .map(|(k, r)| slice(&format!("input {k}"), r))
                .collect::<PyResult<Vec<_>>>()?;
            let mut ro = output::<$t>("out", out)?;
            let o = slice_mut("out", &mut ro)?;
            py.detach(|| run::<$t>(c, &x, o, check))
                .map_err(PyValueError::new_err)
        }};
    }
    match precision("input 0", &inputs[0])? {
        Precision::F32 => on!(f32),
        Precision::F64 => on!(f64),
    }
}
