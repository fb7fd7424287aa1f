//! `asero.Model`: a validated model (read from a file, a dict, a sample, an OUTPUT4 import
//! or a planform) and its summary (`check`).

use crate::convert;
use crate::errors::{FileError, ImportOp4Error, ModelError, error, from};
use asero_model::{Format, Model};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};

/// The largest input file read, in bytes: the CLI's limit (`MAX_INPUT_BYTES`, 256 MiB).
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

const HA145B: &str = include_str!("../../../fixtures/ha145b.ron");

/// A sample's constructor.
type MakeSample = fn() -> Result<Model, String>;

/// The built-in samples by the names of `asero sample` (its `--list`), with their constructors.
const SAMPLES: [(&str, MakeSample); 6] = [
    ("typical-section-2dof", || Ok(asero_aero::Samples::typical_section_2dof())),
    ("typical-section-3dof", || Ok(asero_aero::Samples::typical_section_3dof())),
    ("typical-section-ase", || Ok(asero_aero::Samples::typical_section_ase())),
    ("goland", || Ok(asero_aero::Samples::goland_wing())),
    ("fighter-wing", || Ok(asero_wing::Samples::fighter_wing())),
    ("ha145b", || Model::from_str_as(HA145B, Format::Ron).map_err(|e| e.to_string())),
];

/// Reads a text input file through `asero_io::input` (regular files, bounded, UTF-8).
pub fn read_text(py: Python<'_>, path: &Path) -> PyResult<String> {
    asero_io::input::read_text(path, MAX_INPUT_BYTES).map_err(|e| from::<FileError>(py, &e, None))
}

/// The format of a path by its extension, or a `ModelError` naming it.
pub fn format_of(py: Python<'_>, path: &Path) -> PyResult<Format> {
    Format::from_path(path).map_err(|e| from::<ModelError>(py, &e, Some(path)))
}

/// An aeroservoelastic model: structure, controls, gusts, sensors and tabulated `Q(ik)`,
/// validated as `asero check` validates it.
#[pyclass(name = "Model", module = "asero", frozen)]
#[derive(Clone)]
pub struct PyModel {
    /// The model.
    pub model: Model,
    /// The file it was read from, for error messages.
    pub file: Option<PathBuf>,
}

impl PyModel {
    fn of(model: Model) -> PyModel {
        PyModel { model, file: None }
    }
}

#[pymethods]
impl PyModel {
    /// Reads and validates a model file (`.ron` or `.json`, by extension).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<PyModel> {
        let format = format_of(py, &path)?;
        let text = read_text(py, &path)?;
        let model =
            py.detach(|| Model::from_str_as(&text, format)).map_err(|e| from::<ModelError>(py, &e, Some(&path)))?;
        Ok(PyModel { model, file: Some(path) })
    }

    /// A model from a dict in the model-file schema (docs/model-format.md); NumPy arrays
    /// and scalars in it are taken as lists and numbers.
    #[staticmethod]
    fn from_dict(py: Python<'_>, data: &Bound<'_, PyAny>) -> PyResult<PyModel> {
        if !data.is_instance_of::<PyDict>() {
            return Err(error::<ModelError>(py, "from_dict: expected a dict", None, None));
        }
        let kwargs = PyDict::new(py);
        kwargs.set_item("allow_nan", false)?;
        kwargs.set_item("default", py.import("operator")?.call_method1("methodcaller", ("tolist",))?)?;
        let text: String =
            py.import("json")?.call_method("dumps", (data,), Some(&kwargs)).and_then(|t| t.extract()).map_err(|e| {
                error::<ModelError>(
                    py,
                    &format!("from_dict: not model data (numbers, strings, lists and dicts, every number finite): {e}"),
                    None,
                    None,
                )
            })?;
        PyModel::from_json(py, &text)
    }

    /// A model from the text of a JSON model file.
    #[staticmethod]
    fn from_json(py: Python<'_>, text: &str) -> PyResult<PyModel> {
        let model = Model::from_str_as(text, Format::Json).map_err(|e| from::<ModelError>(py, &e, None))?;
        Ok(PyModel::of(model))
    }

    /// The model as a dict in the model-file schema (what `from_dict` reads back).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?.call_method1("loads", (self.model.to_string_as(Format::Json),))
    }

    /// The summary of `asero check --json` as a dict: sizes, names, Mach sets and their
    /// `k`, natural frequencies of `(K - w^2 M) x = 0` in rad/s (`None` where `w^2 <= 0`).
    fn check<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = &self.model;
        let d = PyDict::new(py);
        d.set_item("model", &m.name)?;
        d.set_item("units", m.units.map(|u| u.name()))?;
        d.set_item("semichord", m.semichord)?;
        d.set_item("modes", &m.modes)?;
        d.set_item("controls", m.controls.iter().map(|c| c.name.clone()).collect::<Vec<_>>())?;
        d.set_item("gusts", m.gusts.iter().map(|g| g.name.clone()).collect::<Vec<_>>())?;
        d.set_item("sensors", m.sensors.iter().map(|s| s.name.clone()).collect::<Vec<_>>())?;
        d.set_item("q_columns", m.n_columns())?;
        let sets = pyo3::types::PyList::empty(py);
        for mach in m.mach_numbers() {
            let set = m.at_mach(mach).map_err(|e| from::<ModelError>(py, &e, self.file.as_deref()))?;
            let s = PyDict::new(py);
            s.set_item("mach", mach)?;
            s.set_item("k", convert::vector(py, &set.k_values()))?;
            sets.append(s)?;
        }
        d.set_item("mach_sets", sets)?;
        d.set_item("natural_frequencies", asero_model::natural_frequencies(m))?;
        Ok(d)
    }

    /// A rational approximation of the model's `Q(ik)` (`asero fit`): `lags` (default
    /// automatic: min(6, n_k - 1)), `method` `"ms"` (minimum state) or `"roger"`,
    /// `constraints` `"regular"`, `"special:<modes>"` or a list of modes to eliminate,
    /// `optimize_roots` `True` (gradient search), `"nelder-mead"` or `False` (fixed roots).
    #[pyo3(signature = (*, lags = None, method = "ms", constraints = None, optimize_roots = None))]
    fn fit(
        &self,
        py: Python<'_>,
        lags: Option<&Bound<'_, PyAny>>,
        method: &str,
        constraints: Option<&Bound<'_, PyAny>>,
        optimize_roots: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<crate::fit::PyFit> {
        let lags = match lags {
            None => None,
            Some(l) if l.is_instance_of::<pyo3::types::PyBool>() => {
                return Err(crate::errors::error::<crate::errors::FitError>(
                    py,
                    &format!("lags: {l} is not a number of lags"),
                    None,
                    Some("lags".into()),
                ));
            }
            // An int too large for i64 is as out of range as one above MAX_LAGS.
            Some(l) => Some(l.extract::<i64>().or_else(|_| {
                if l.is_instance_of::<pyo3::types::PyInt>() {
                    Ok(i64::MAX)
                } else {
                    Err(crate::errors::error::<crate::errors::FitError>(
                        py,
                        &format!("lags: {l} is not an int"),
                        None,
                        Some("lags".into()),
                    ))
                }
            })?),
        };
        let none = py.None().into_bound(py);
        let on = pyo3::types::PyBool::new(py, true).to_owned().into_any();
        let settings = crate::fit::settings(
            py,
            &self.model,
            lags,
            method,
            constraints.unwrap_or(&none),
            optimize_roots.unwrap_or(&on),
        )?;
        crate::fit::run(py, &self.model, &settings)
    }

    /// The model's Mach set at `mach` (a model of one Mach set).
    fn at_mach(&self, py: Python<'_>, mach: f64) -> PyResult<PyModel> {
        let model = self.model.at_mach(mach).map_err(|e| from::<ModelError>(py, &e, self.file.as_deref()))?;
        Ok(PyModel { model, file: self.file.clone() })
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> &str {
        &self.model.name
    }

    /// The structural modes' names.
    #[getter]
    fn modes(&self) -> Vec<String> {
        self.model.modes.clone()
    }

    /// The generalized mass matrix `M` (n_modes x n_modes).
    #[getter]
    #[allow(non_snake_case)]
    fn M<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::rows(py, &self.model.mass, self.model.n_modes())
    }

    /// The generalized stiffness matrix `K` (n_modes x n_modes).
    #[getter]
    #[allow(non_snake_case)]
    fn K<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::rows(py, &self.model.stiffness, self.model.n_modes())
    }

    /// The tabulated reduced frequencies of the (first) Mach set.
    #[getter]
    fn k<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        convert::vector(py, &self.model.k_values())
    }

    /// The Mach numbers of the model's sets.
    #[getter]
    fn mach_numbers(&self) -> Vec<f64> {
        self.model.mach_numbers()
    }

    fn __repr__(&self) -> String {
        let m = &self.model;
        format!(
            "Model('{}': {} modes, {} controls, {} gusts, {} sensors, {} tables)",
            m.name,
            m.n_modes(),
            m.n_controls(),
            m.n_gusts(),
            m.n_sensors(),
            m.aero.tables.len()
        )
    }
}

/// The names of the built-in samples (those of `asero sample --list`).
#[pyfunction]
pub fn sample_names() -> Vec<&'static str> {
    SAMPLES.iter().map(|(n, _)| *n).collect()
}

/// A built-in sample model by name (`asero sample NAME`); `sample_names()` lists them.
#[pyfunction]
pub fn samples(py: Python<'_>, name: &str) -> PyResult<PyModel> {
    let Some((_, make)) = SAMPLES.iter().find(|(n, _)| *n == name) else {
        return Err(error::<ModelError>(
            py,
            &format!("unknown sample '{name}'; the samples are: {}", sample_names().join(", ")),
            None,
            None,
        ));
    };
    let model = py.detach(make).map_err(|e| error::<ModelError>(py, &e, None, None))?;
    Ok(PyModel::of(model))
}

/// A model from a Nastran OUTPUT4 file (`asero import-op4` without controls and gusts):
/// `MHH`, `KHH`, optional `BHH`, and `QHHL` at the reduced frequencies `k` (the file
/// does not hold them) with the reference `semichord`, at Mach `mach`.
#[pyfunction]
#[pyo3(signature = (path, k, semichord, mach = 0.0, name = None))]
pub fn import_op4(
    py: Python<'_>,
    path: PathBuf,
    k: &Bound<'_, PyAny>,
    semichord: f64,
    mach: f64,
    name: Option<String>,
) -> PyResult<PyModel> {
    let (_, k) = convert::array(py, k, 1, "k")?;
    let semichord = convert::finite(py, semichord, "semichord")?;
    let mach = convert::finite(py, mach, "mach")?;
    let (bytes, _) =
        asero_io::input::read_bytes(&path, MAX_INPUT_BYTES).map_err(|e| from::<FileError>(py, &e, None))?;
    let result = py.detach(|| {
        let matrices = asero_io::op4::read(&bytes).map_err(|e| e.to_string())?;
        asero_io::import_op4(&matrices, &asero_io::ImportNames::nastran(), &k, semichord, mach)
            .map_err(|e| e.to_string())
    });
    let mut model = result.map_err(|e| error::<ImportOp4Error>(py, &e, Some(&path), None))?;
    if let Some(n) = name {
        model.name = n;
    }
    Ok(PyModel { model, file: Some(path) })
}

/// A model from a planform file (`asero build`, docs/planform-format.md): beam modes on
/// doublet-lattice boxes, control surfaces, gust, sensors.
#[pyfunction]
pub fn build(py: Python<'_>, planform_path: PathBuf) -> PyResult<PyModel> {
    let format = format_of(py, &planform_path)?;
    let text = read_text(py, &planform_path)?;
    let result = py.detach(|| {
        let planform = asero_wing::Planform::parse(&text, format)?;
        asero_wing::Wing::new(&planform)?.model()
    });
    let model = result.map_err(|e| from::<ModelError>(py, &e, Some(&planform_path)))?;
    Ok(PyModel { model, file: Some(planform_path) })
}
