//! `asero.StateSpace`: the system `Z x' = A x + B u + Bw w`, `y = C x + D u + Dw w` at one
//! flight condition (`asero ss`), its reduction (`asero reduce`), its roots and its export
//! to python-control.

use crate::convert;
use crate::errors::{AseroError, ReduceError, StateSpaceError, error, from};
use asero_flutter::eigen::{Vectors, system_roots};
use asero_reduce::{Method, ReducedFamily, ReductionSpec, Selection};
use asero_statespace::{Assembler, FlightCondition, GustInput, StateSpace, SystemFile};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A state-space aeroservoelastic system at one flight condition, with the assembler it
/// came from (for `reduce`).
#[pyclass(name = "StateSpace", module = "asero", frozen)]
pub struct PyStateSpace {
    name: String,
    sys: StateSpace,
    asm: Assembler,
    input: GustInput,
    gains: Option<faer::Mat<f64>>,
}

impl PyStateSpace {
    /// The system of `asm` at `flight`, closed by `gains` (n_u x n_y) when given.
    pub fn assemble(
        py: Python<'_>,
        name: &str,
        asm: Assembler,
        flight: FlightCondition,
        input: GustInput,
        gains: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyStateSpace> {
        let open =
            py.detach(|| asm.assemble_with(flight, &input)).map_err(|e| from::<StateSpaceError>(py, &e, None))?;
        let gains = match gains {
            Some(g) => Some(gain_matrix::<StateSpaceError>(py, &open, g)?),
            None => None,
        };
        let sys = close(py, open, gains.as_ref())?;
        Ok(PyStateSpace { name: name.to_string(), sys, asm, input, gains })
    }
}

/// The gain matrix of `sys` from an `(n_u, n_y)` array, or a flat list of its `n_u n_y`
/// entries row by row (as `asero ss --gains` and `asero.study` take it), each in the CLI's
/// range (`asero_cli::check_range`, ±1e6); an error of type `E` names `gains`.
pub(crate) fn gain_matrix<E: pyo3::PyTypeInfo>(
    py: Python<'_>,
    sys: &StateSpace,
    g: &Bound<'_, PyAny>,
) -> PyResult<faer::Mat<f64>> {
    let (shape, data) = convert::array_of(py, g, &[1, 2], "gains")?;
    let want = [sys.inputs.len(), sys.outputs.len()];
    if shape != want && shape != [want[0] * want[1]] {
        return Err(error::<E>(
            py,
            &format!(
                "gains: shape {shape:?}, but the system has {} control inputs and {} sensors: expected {want:?} \
                 (or a flat list of {} entries, row by row)",
                want[0],
                want[1],
                want[0] * want[1]
            ),
            None,
            Some("gains".into()),
        ));
    }
    for (i, &x) in data.iter().enumerate() {
        asero_cli::check_range("gains", x)
            .map_err(|e| error::<E>(py, &format!("gains: entry {i} (row-major): {e}"), None, Some("gains".into())))?;
    }
    sys.gains_from_list(&data).map_err(|e| from::<E>(py, &e, None))
}

fn close(py: Python<'_>, sys: StateSpace, gains: Option<&faer::Mat<f64>>) -> PyResult<StateSpace> {
    match gains {
        Some(g) => sys.closed_loop(g).map_err(|e| from::<StateSpaceError>(py, &e, None)),
        None => Ok(sys),
    }
}

/// The names of the states: each block's name and a 1-based index.
fn state_names(sys: &StateSpace) -> Vec<String> {
    let mut names = Vec::new();
    for b in &sys.partition.blocks {
        for i in 0..b.len {
            names.push(format!("{} {}", b.kind.name(), i + 1));
        }
    }
    names
}

#[pymethods]
impl PyStateSpace {
    /// `Z` (n x n).
    #[getter]
    #[allow(non_snake_case)]
    fn Z<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::mat(py, &self.sys.Z)
    }
    /// `A` (n x n).
    #[getter]
    #[allow(non_snake_case)]
    fn A<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::mat(py, &self.sys.A)
    }
    /// `B` (n x n_u): the control inputs.
    #[getter]
    #[allow(non_snake_case)]
    fn B<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::mat(py, &self.sys.B)
    }
    /// `Bw` (n x n_w): the gust inputs.
    #[getter]
    #[allow(non_snake_case)]
    fn Bw<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::mat(py, &self.sys.Bw)
    }
    /// `C` (n_y x n): the sensors.
    #[getter]
    #[allow(non_snake_case)]
    fn C<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::mat(py, &self.sys.C)
    }
    /// `D` (n_y x n_u).
    #[getter]
    #[allow(non_snake_case)]
    fn D<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::mat(py, &self.sys.D)
    }
    /// `Dw` (n_y x n_w).
    #[getter]
    #[allow(non_snake_case)]
    fn Dw<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::mat(py, &self.sys.Dw)
    }
    /// The control inputs' names.
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.sys.inputs.clone()
    }
    /// The gust inputs' names.
    #[getter]
    fn gust_inputs(&self) -> Vec<String> {
        self.sys.gust_inputs.clone()
    }
    /// The sensors' names.
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.sys.outputs.clone()
    }
    /// The states' names (each block's name and a 1-based index).
    #[getter]
    fn states(&self) -> Vec<String> {
        state_names(&self.sys)
    }
    /// The partition of the state vector: a list of `{"name", "start", "len"}`.
    #[getter]
    fn partition<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::json(py, &SystemFile::from_system(&self.name, &self.sys).partition)
    }
    /// The modes eliminated by a reduction (empty for the full system).
    #[getter]
    fn eliminated(&self) -> Vec<String> {
        self.sys.partition.eliminated.clone()
    }
    /// The flight condition: `{"q", "velocity", "density"}`.
    #[getter]
    fn flight<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::json(py, &self.sys.flight)
    }
    /// The system as the dict of `asero ss`'s JSON (docs/statespace-format.md).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::json(py, &SystemFile::from_system(&self.name, &self.sys))
    }

    /// The roots of `Z x' = A x` (complex128, the eigensolver's order).
    fn roots<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray1<num_complex::Complex64>>> {
        let roots = py
            .detach(|| system_roots(&self.sys.Z, &self.sys.A, Vectors::None))
            .map_err(|e| from::<StateSpaceError>(py, &e, None))?;
        Ok(convert::complex(py, &roots.values))
    }

    /// The reduced system at the same flight condition (`asero reduce`): `method` is
    /// `"truncation"`, `"static"` or `"dynamic"` (Eqs. 19-24); `eliminate` a list of mode
    /// names or 0-based indices, or an int `n`: the `n` modes of highest frequency.
    fn reduce(&self, py: Python<'_>, method: &str, eliminate: &Bound<'_, PyAny>) -> PyResult<PyStateSpace> {
        let bad = |msg: String, field: &str| error::<ReduceError>(py, &msg, None, Some(field.into()));
        let method = match method {
            "truncation" => Method::Truncation,
            "static" => Method::StaticResidualization,
            "dynamic" => Method::DynamicResidualization,
            other => {
                return Err(bad(format!("method: '{other}' is not 'truncation', 'static' or 'dynamic'"), "method"));
            }
        };
        let eliminate = if let Ok(n) = eliminate.extract::<i64>() {
            if n < 1 {
                return Err(bad(format!("eliminate: {n}: nothing to eliminate"), "eliminate"));
            }
            Selection::Highest(n as usize)
        } else if let Ok(names) = eliminate.extract::<Vec<String>>() {
            Selection::Names(names)
        } else if let Ok(ix) = eliminate.extract::<Vec<usize>>() {
            Selection::Indices(ix)
        } else {
            return Err(bad(
                format!("eliminate: {eliminate} is not a number of modes or a list of mode names or indices"),
                "eliminate",
            ));
        };
        if matches!(&eliminate, Selection::Names(v) if v.is_empty())
            || matches!(&eliminate, Selection::Indices(v) if v.is_empty())
        {
            return Err(bad("eliminate: an empty list: nothing to eliminate".into(), "eliminate"));
        }
        let spec = ReductionSpec { method, eliminate };
        let flight = self.sys.flight;
        let asm = self.asm.clone();
        let reduced = py
            .detach(|| ReducedFamily::new(asm.clone(), spec).and_then(|f| f.system(flight)))
            .map_err(|e| from::<ReduceError>(py, &e, None))?;
        let sys = close(py, reduced, self.gains.as_ref())?;
        Ok(PyStateSpace { name: self.name.clone(), sys, asm, input: self.input.clone(), gains: self.gains.clone() })
    }

    /// The system as a `control.StateSpace` (python-control, which must be installed):
    /// `x' = Z^-1 A x + Z^-1 [B Bw] [u; w]`, `y = C x + [D Dw] [u; w]`, with the names of
    /// the inputs (controls, then gusts), outputs and states.
    fn to_control<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let control = py.import("control").map_err(|e| {
            error::<AseroError>(py, &format!("to_control needs python-control (pip install control): {e}"), None, None)
        })?;
        let np = py.import("numpy")?;
        let z = convert::mat(py, &self.sys.Z);
        let a = np.getattr("linalg")?.call_method1("solve", (&z, convert::mat(py, &self.sys.A)))?;
        let bu = np.call_method1("hstack", ((convert::mat(py, &self.sys.B), convert::mat(py, &self.sys.Bw)),))?;
        let b = np.getattr("linalg")?.call_method1("solve", (&z, bu))?;
        let d = np.call_method1("hstack", ((convert::mat(py, &self.sys.D), convert::mat(py, &self.sys.Dw)),))?;
        let kwargs = PyDict::new(py);
        let mut inputs = self.sys.inputs.clone();
        inputs.extend(self.sys.gust_inputs.iter().cloned());
        kwargs.set_item("inputs", inputs)?;
        kwargs.set_item("outputs", self.sys.outputs.clone())?;
        kwargs.set_item("states", state_names(&self.sys))?;
        kwargs.set_item("name", &self.name)?;
        control.call_method("ss", (a, b, convert::mat(py, &self.sys.C), d), Some(&kwargs))
    }

    /// `(n_states, n_inputs, n_gust_inputs, n_outputs)`.
    #[getter]
    fn shape(&self) -> (usize, usize, usize, usize) {
        (self.sys.n_states(), self.sys.inputs.len(), self.sys.gust_inputs.len(), self.sys.outputs.len())
    }

    fn __repr__(&self) -> String {
        let (n, u, w, y) = self.shape();
        format!("StateSpace('{}': {n} states, {u} inputs, {w} gust inputs, {y} outputs)", self.name)
    }
}
