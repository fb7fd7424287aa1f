//! Values across the boundary: library matrices to NumPy arrays (`float64`, C order, the
//! library's shape even when a dimension is 0), serde values to Python objects (through
//! `json.loads`, so a report is the dict its `--json` is), and NumPy or list arguments to
//! checked `f64` data (wrong shapes and non-finite numbers refused with the argument's
//! name).

use crate::errors::{AseroError, error};
use faer::Mat;
use num_complex::Complex64;
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArrayDyn};
use pyo3::prelude::*;

/// A faer matrix as a 2-D array.
pub fn mat<'py>(py: Python<'py>, m: &Mat<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// Row-major rows (`Vec<Vec<f64>>`) as a 2-D array of `cols` columns (given, so that a
/// matrix with no rows keeps its width).
pub fn rows<'py>(py: Python<'py>, r: &[Vec<f64>], cols: usize) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((r.len(), cols), |(i, j)| r[i][j]).into_pyarray(py)
}

/// A vector as a 1-D array.
pub fn vector<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    Array1::from_vec(v.to_vec()).into_pyarray(py)
}

/// Complex numbers as a 1-D `complex128` array.
pub fn complex<'py>(py: Python<'py>, v: &[Complex64]) -> Bound<'py, PyArray1<Complex64>> {
    Array1::from_vec(v.to_vec()).into_pyarray(py)
}

/// A serde value as the Python object of its JSON (dicts, lists, floats; a non-finite
/// float becomes `None`, as in the CLI's JSON).
pub fn json<'py>(py: Python<'py>, value: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|e| error::<AseroError>(py, &e.to_string(), None, None))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// A numeric argument as a C-order `float64` array of the given number of dimensions
/// (`numpy.asarray(x, dtype=float64)`), every entry finite; errors name `what`.
pub fn array(py: Python<'_>, x: &Bound<'_, PyAny>, ndim: usize, what: &str) -> PyResult<(Vec<usize>, Vec<f64>)> {
    array_of(py, x, &[ndim], what)
}

/// [`array`] with any of the dimensions `ndims` (an error names them all).
pub fn array_of(py: Python<'_>, x: &Bound<'_, PyAny>, ndims: &[usize], what: &str) -> PyResult<(Vec<usize>, Vec<f64>)> {
    let np = py.import("numpy")?;
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item("dtype", np.getattr("float64")?)?;
    let arr = np.call_method("ascontiguousarray", (x,), Some(&kwargs)).map_err(|e| {
        error::<AseroError>(py, &format!("{what}: not an array of real numbers ({e})"), None, Some(what.into()))
    })?;
    let arr: PyReadonlyArrayDyn<'_, f64> = arr.extract()?;
    let view = arr.as_array();
    let shape = view.shape().to_vec();
    if !ndims.contains(&shape.len()) {
        let dims: Vec<String> = ndims.iter().map(|d| format!("{d}-D")).collect();
        return Err(error::<AseroError>(
            py,
            &format!("{what}: expected a {} array, got shape {shape:?}", dims.join(" or ")),
            None,
            Some(what.into()),
        ));
    }
    let data: Vec<f64> = view.iter().copied().collect();
    if let Some(i) = data.iter().position(|v| !v.is_finite()) {
        return Err(error::<AseroError>(
            py,
            &format!("{what}: entry {i} (row-major) is {}, not a finite number", data[i]),
            None,
            Some(what.into()),
        ));
    }
    Ok((shape, data))
}

/// A finite float argument (NaN and infinities refused, naming `what`).
pub fn finite(py: Python<'_>, x: f64, what: &str) -> PyResult<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(error::<AseroError>(py, &format!("{what}: {x} is not a finite number"), None, Some(what.into())))
    }
}
