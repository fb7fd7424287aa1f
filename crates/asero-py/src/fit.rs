//! `asero.Fit`: a rational approximation of a model's `Q(ik)` (`asero fit`), its
//! coefficients as arrays and its report; `Fit.state_space` assembles the system.

use crate::convert;
use crate::errors::{FitError, StateSpaceError, error, from};
use crate::system::PyStateSpace;
use asero_model::Model;
use asero_rfa::{
    AeroData, ConstraintSet, FitReport, FitSettings, Method, NelderMead, RationalApproximation, RootOptimization, Roots,
};
use asero_statespace::{Assembler, FlightCondition, GustInput};
use pyo3::prelude::*;

/// The most lags: the CLI's `MAX_LAGS` (crates/asero-cli/src/args.rs; lags need
/// `2 (n_k - 1)` equations per term, and real tabulations have 6-30 `k`).
pub const MAX_LAGS: usize = 100;
/// The most aerodynamic states: the CLI's `MAX_AERO_STATES` (the state matrices are dense).
pub const MAX_AERO_STATES: usize = 4000;

/// A rational approximation of the model's tabulated `Q(ik)`, Eq. (2):
/// `Q(p) = A0 + A1 p + A2 p^2 + D (p I - R)^-1 E p` (minimum state; Roger's method in the
/// same form), with the model it was made for.
#[pyclass(name = "Fit", module = "asero", frozen)]
pub struct PyFit {
    /// The model the fit is of.
    pub model: Model,
    /// The coefficients.
    pub approximation: RationalApproximation,
    /// The fit's report.
    pub report: FitReport,
}

/// The settings of the keyword arguments (those of `asero fit`).
pub fn settings(
    py: Python<'_>,
    model: &Model,
    lags: Option<i64>,
    method: &str,
    constraints: &Bound<'_, PyAny>,
    optimize_roots: &Bound<'_, PyAny>,
) -> PyResult<FitSettings> {
    let bad = |msg: String, field: &str| error::<FitError>(py, &msg, None, Some(field.into()));
    let method = match method {
        "ms" => Method::MinimumState,
        "roger" => Method::Roger,
        other => return Err(bad(format!("method: '{other}' is neither 'ms' nor 'roger'"), "method")),
    };
    let roots = match lags {
        None => Roots::Automatic,
        Some(n) if n < 1 || n > MAX_LAGS as i64 => {
            return Err(bad(format!("lags: {n} is not in 1..={MAX_LAGS} (the CLI's MAX_LAGS)"), "lags"));
        }
        Some(n) => Roots::Default { lags: n as usize },
    };
    let n_lags = lags.map_or_else(|| asero_rfa::automatic_lags(model.aero.tables.len()), |n| n as usize);
    let states = match method {
        Method::MinimumState => n_lags,
        Method::Roger => n_lags.saturating_mul(model.n_columns()),
    };
    if states > MAX_AERO_STATES {
        return Err(bad(
            format!(
                "lags: {n_lags} lags for {} columns of Q make {states} aerodynamic states, more than the limit of \
                 {MAX_AERO_STATES}",
                model.n_columns()
            ),
            "lags",
        ));
    }
    let root_optimization = if let Ok(on) = optimize_roots.extract::<bool>() {
        if on { RootOptimization::default() } else { RootOptimization::Off }
    } else {
        match optimize_roots.extract::<String>().as_deref() {
            Ok("gradient") => RootOptimization::default(),
            Ok("nelder-mead") => RootOptimization::NelderMead(NelderMead::default()),
            _ => {
                return Err(bad(
                    format!("optimize_roots: {optimize_roots} is not True, False, 'gradient' or 'nelder-mead'"),
                    "optimize_roots",
                ));
            }
        }
    };
    let constraints = constraint_set(py, model, constraints)?;
    Ok(FitSettings { method, roots, constraints, root_optimization, ..FitSettings::default() })
}

/// `constraints`: `None` or `"regular"`, `"special:<modes>"` (the CLI's form), or a list of
/// the modes to be eliminated (names or 0-based indices) for the special set.
fn constraint_set(py: Python<'_>, model: &Model, c: &Bound<'_, PyAny>) -> PyResult<ConstraintSet> {
    let bad = |msg: String| error::<FitError>(py, &msg, None, Some("constraints".into()));
    if c.is_none() {
        // The CLI's default: regular, rigid-body columns' damping at the lowest k.
        return Ok(ConstraintSet::for_model(model));
    }
    let tokens: Vec<String> = if let Ok(text) = c.extract::<String>() {
        match text.trim() {
            "regular" => return Ok(ConstraintSet::Regular),
            t => match t.strip_prefix("special:") {
                Some(list) => list.split(',').map(|s| s.trim().to_string()).collect(),
                None => return Err(bad(format!("constraints: '{t}' is neither 'regular' nor 'special:<modes>'"))),
            },
        }
    } else if let Ok(list) = c.extract::<Vec<Bound<'_, PyAny>>>() {
        list.iter().map(|x| x.str().map(|s| s.to_string())).collect::<PyResult<_>>()?
    } else {
        return Err(bad(format!("constraints: {c} is not 'regular', 'special:<modes>' or a list of modes")));
    };
    let mut eliminated = Vec::new();
    for t in &tokens {
        let index = match model.mode_index(t) {
            Some(i) => i,
            None => match t.parse::<usize>() {
                Ok(i) if i < model.n_modes() => i,
                _ => {
                    return Err(bad(format!(
                        "constraints: '{t}' is neither a mode name nor a 0-based mode index (modes: {})",
                        model.modes.join(", ")
                    )));
                }
            },
        };
        eliminated.push(index);
    }
    Ok(ConstraintSet::Special { eliminated })
}

/// Fits the model with the settings (the GIL released meanwhile).
pub fn run(py: Python<'_>, model: &Model, settings: &FitSettings) -> PyResult<PyFit> {
    let fit = py.detach(|| {
        let data = AeroData::from_model(model)?;
        asero_rfa::fit(&data, settings)
    });
    let fit = fit.map_err(|e| from::<FitError>(py, &e, None))?;
    Ok(PyFit { model: model.clone(), approximation: fit.approximation, report: fit.report })
}

/// The flight condition of `q`/`density` and `velocity`.
pub fn flight(py: Python<'_>, q: Option<f64>, density: Option<f64>, velocity: f64) -> PyResult<FlightCondition> {
    let f = match (q, density) {
        (Some(q), None) => FlightCondition::new(q, velocity),
        (None, Some(rho)) => FlightCondition::from_density(rho, velocity),
        _ => return Err(error::<StateSpaceError>(py, "give q=Q or density=RHO with velocity=V", None, None)),
    };
    f.map_err(|e| from::<StateSpaceError>(py, &e, None))
}

#[pymethods]
impl PyFit {
    /// The state-space system at one flight condition (`asero ss`): `q` (or `density`) and
    /// `velocity`; `gains` (n_u x n_y) closes the loop; `gust_input` is `"noise"` (white
    /// noise through the gust filters) or `"velocity"` (the gust velocity and its rate).
    #[pyo3(signature = (*, velocity, q = None, density = None, gains = None, gust_input = "noise"))]
    fn state_space(
        &self,
        py: Python<'_>,
        velocity: f64,
        q: Option<f64>,
        density: Option<f64>,
        gains: Option<&Bound<'_, PyAny>>,
        gust_input: &str,
    ) -> PyResult<PyStateSpace> {
        let flight = flight(py, q, density, velocity)?;
        let input = match gust_input {
            "noise" => GustInput::Filters,
            "velocity" => GustInput::Velocity,
            other => {
                return Err(error::<StateSpaceError>(
                    py,
                    &format!("gust_input: '{other}' is neither 'noise' nor 'velocity'"),
                    None,
                    Some("gust_input".into()),
                ));
            }
        };
        let asm =
            Assembler::new(&self.model, &self.approximation).map_err(|e| from::<StateSpaceError>(py, &e, None))?;
        PyStateSpace::assemble(py, &self.model.name, asm, flight, input, gains)
    }

    /// `A0` (n_modes x n_columns).
    #[getter]
    #[allow(non_snake_case)]
    fn A0<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::rows(py, &self.approximation.A0, self.approximation.n_columns())
    }
    /// `A1` (n_modes x n_columns).
    #[getter]
    #[allow(non_snake_case)]
    fn A1<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::rows(py, &self.approximation.A1, self.approximation.n_columns())
    }
    /// `A2` (n_modes x n_columns).
    #[getter]
    #[allow(non_snake_case)]
    fn A2<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::rows(py, &self.approximation.A2, self.approximation.n_columns())
    }
    /// `D` (n_modes x n_lag_states).
    #[getter]
    #[allow(non_snake_case)]
    fn D<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::rows(py, &self.approximation.D, self.approximation.aero_states())
    }
    /// `E` (n_lag_states x n_columns).
    #[getter]
    #[allow(non_snake_case)]
    fn E<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::rows(py, &self.approximation.E, self.approximation.n_columns())
    }
    /// The lag roots `R` (the diagonal of `R`, negative: `-gamma`).
    #[getter]
    #[allow(non_snake_case)]
    fn R<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        convert::vector(py, &self.approximation.R)
    }
    /// The tabulated `k` the fit was made on.
    #[getter]
    fn k<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        convert::vector(py, &self.approximation.k)
    }
    /// The fit's report (status, roots, work counters, errors) as a dict.
    #[getter]
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::json(py, &self.report)
    }
    /// How the fit ended: `converged`, `at_bound`, `flagged` or `not_converged`.
    #[getter]
    fn status(&self) -> String {
        self.report.status.to_string()
    }
    /// The fit as a dict in the schema of a fit file (docs/fit-format.md).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::json(py, &self.approximation)
    }
    fn __repr__(&self) -> String {
        format!(
            "Fit('{}': {} lag states, status {}, normalized error {:.4e})",
            self.model.name,
            self.approximation.aero_states(),
            self.report.status,
            self.report.errors.normalized_error
        )
    }
}
