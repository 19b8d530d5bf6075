//! The NumPy buffers of one call: the precision of the first input, and read-only
//! or writable borrows of 1-D C-contiguous arrays of that precision (viewed in
//! place as slices: no copy).

use numpy::{
    Element, PyArrayDescrMethods, PyReadonlyArray1, PyReadwriteArray1, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// The scalar type of a call.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    F32,
    F64,
}

/// The precision of `a`: a 1-D NumPy array of dtype float32 or float64.
pub fn precision(name: &str, a: &Bound<'_, PyAny>) -> PyResult<Precision> {
    let py = a.py();
    let arr = a
        .cast::<PyUntypedArray>()
        .map_err(|_| PyTypeError::new_err(format!("`{name}` must be a NumPy array")))?;
    let dt = arr.dtype();
    if dt.is_equiv_to(&numpy::dtype::<f64>(py)) {
        Ok(Precision::F64)
    } else if dt.is_equiv_to(&numpy::dtype::<f32>(py)) {
        Ok(Precision::F32)
    } else {
        Err(PyTypeError::new_err(format!(
            "`{name}` has dtype {dt}; expected float32 or float64"
        )))
    }
}

/// A read-only borrow of `a` as a 1-D array of `T` (TypeError naming `name` otherwise).
pub fn input<'py, T: Element>(
    name: &str,
    a: &Bound<'py, PyAny>,
) -> PyResult<PyReadonlyArray1<'py, T>> {
    a.extract::<PyReadonlyArray1<'py, T>>()
        .map_err(|e| same_dtype(name, e))
}

/// A writable borrow of `a` as a 1-D array of `T`.
pub fn output<'py, T: Element>(
    name: &str,
    a: &Bound<'py, PyAny>,
) -> PyResult<PyReadwriteArray1<'py, T>> {
    a.extract::<PyReadwriteArray1<'py, T>>()
        .map_err(|e| same_dtype(name, e))
}

fn same_dtype(name: &str, e: PyErr) -> PyErr {
    PyTypeError::new_err(format!(
        "`{name}` must be a 1-D array of the first input's dtype (outputs writable): {e}"
    ))
}

/// The slice of a read-only borrow; ValueError when it is not contiguous.
pub fn slice<'a, T: Element>(name: &str, a: &'a PyReadonlyArray1<'_, T>) -> PyResult<&'a [T]> {
    a.as_slice()
        .map_err(|e| PyValueError::new_err(format!("`{name}`: {e}")))
}

/// The slice of a writable borrow; ValueError when it is not contiguous.
pub fn slice_mut<'a, T: Element>(
    name: &str,
    a: &'a mut PyReadwriteArray1<'_, T>,
) -> PyResult<&'a mut [T]> {
    a.as_slice_mut()
        .map_err(|e| PyValueError::new_err(format!("`{name}`: {e}")))
}
