//! `asero-py`: the Python module `asero` (PyO3, NumPy arrays through rust-numpy), a thin
//! layer over the library crates that returns their results as NumPy arrays and dicts.
//!
//! It sits at the top of the layers, beside `asero-cli`: it may call every library crate,
//! none calls it, and it has no numerics of its own (python-control's explicit form in
//! [`system`]'s `to_control` is NumPy's `solve`). Files are read through `asero_io::input`.
//! Its Python types are `asero.Model` ([`model`]), `asero.Fit` ([`fit`]) and
//! `asero.StateSpace` ([`system`]); `asero.flutter` is in [`flutter`], `asero.study` in
//! [`study`] (the CLI crate's study, called as a library). Every error is a
//! `ValueError` subclass carrying `file` and `field` ([`errors`]); long calls release the
//! GIL. The module is built by maturin (`pip install ./crates/asero-py`), and its tests
//! are pytest's (`crates/asero-py/tests`, docs/python.md):
//!
//! ```python
//! import asero
//! fit = asero.samples("typical-section-ase").fit(lags=4)
//! ss = fit.state_space(q=1000.0, velocity=50.0)
//! print(ss.A.shape, ss.roots()[:2])
//! ```
#![allow(non_snake_case)]

mod convert;
mod errors;
mod fit;
mod flutter;
mod model;
mod study;
mod system;

use pyo3::prelude::*;

/// The extension module `asero._asero` (the package `asero` re-exports it).
#[pymodule]
fn _asero(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<fit::PyFit>()?;
    m.add_class::<system::PyStateSpace>()?;
    m.add_function(wrap_pyfunction!(model::samples, m)?)?;
    m.add_function(wrap_pyfunction!(model::sample_names, m)?)?;
    m.add_function(wrap_pyfunction!(model::import_op4, m)?)?;
    m.add_function(wrap_pyfunction!(model::build, m)?)?;
    m.add_function(wrap_pyfunction!(flutter::flutter, m)?)?;
    m.add_function(wrap_pyfunction!(study::study, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
