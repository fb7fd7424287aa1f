//! `asero.flutter`: flutter and divergence over a speed or dynamic-pressure sweep by the
//! state-space method (with a given or a fresh fit), the p-k or the k method
//! (`asero flutter --json`), the points and the loci as arrays.

use crate::convert;
use crate::errors::{FlutterError, error, from};
use crate::fit::PyFit;
use crate::model::PyModel;
use asero_flutter::{ClosedLoop, LocusSettings, Sweep, flutter_search};
use asero_model::Model;
use asero_rfa::{ConstraintSet, FitSettings, RationalApproximation};
use asero_statespace::Assembler;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The sweep of the keyword arguments (as `asero flutter`'s flags).
fn sweep(
    py: Python<'_>,
    velocity: Option<f64>,
    q_max: Option<f64>,
    q_min: Option<f64>,
    density: Option<f64>,
    v_max: Option<f64>,
    v_min: Option<f64>,
) -> PyResult<Sweep> {
    if q_min.is_some() && velocity.is_none() {
        // The CLI refuses `--q-min` beside a speed sweep too (it was silently ignored).
        return Err(error::<FlutterError>(
            py,
            "q_min belongs to a q sweep (velocity=V, q_max=Q); a speed sweep's q follows from its density and speeds",
            None,
            Some("q_min".into()),
        ));
    }
    // The CLI's ranges of these flags (limits.rs), each error naming its keyword.
    let given = [
        ("velocity", velocity),
        ("q_max", q_max),
        ("q_min", q_min),
        ("density", density),
        ("v_max", v_max),
        ("v_min", v_min),
    ];
    for (keyword, value) in given {
        if let Some(v) = value {
            asero_cli::check_range(keyword, v)
                .map_err(|e| error::<FlutterError>(py, &format!("{keyword}: {e}"), None, Some(keyword.into())))?;
        }
    }
    // A reversed range, named by the keywords that set its ends (as the CLI names its flags).
    let reversed = |lo: &str, lo_v: f64, given: bool, hi: &str, hi_v: f64| {
        let lo_text = if given { format!("{lo}={lo_v}") } else { format!("{lo} (default {lo_v})") };
        let field = if given { lo } else { hi };
        error::<FlutterError>(
            py,
            &format!("sweep range: empty or reversed: {lo_text} is not below {hi}={hi_v}"),
            None,
            Some(field.into()),
        )
    };
    if let (Some(_), Some(q_max)) = (velocity, q_max) {
        let q_lo = q_min.unwrap_or(0.0);
        if q_lo.partial_cmp(&q_max) != Some(std::cmp::Ordering::Less) {
            return Err(reversed("q_min", q_lo, q_min.is_some(), "q_max", q_max));
        }
    }
    if let (Some(v_lo), Some(v_max)) = (v_min, v_max) {
        if v_lo.partial_cmp(&v_max) != Some(std::cmp::Ordering::Less) {
            return Err(reversed("v_min", v_lo, true, "v_max", v_max));
        }
    }
    let s = match (velocity, q_max, density, v_max) {
        (Some(velocity), Some(q_max), None, None) => {
            Sweep::DynamicPressure { velocity, q_min: q_min.unwrap_or(0.0), q_max }
        }
        (None, None, Some(density), Some(v_max)) => {
            Sweep::Velocity { density, v_min: v_min.unwrap_or(v_max / 20.0), v_max }
        }
        _ => {
            return Err(error::<FlutterError>(
                py,
                "give either velocity=V, q_max=Q (a q sweep at fixed speed) or density=RHO, v_max=V (a speed sweep \
                 at fixed density)",
                None,
                None,
            ));
        }
    };
    s.validate().map_err(|e| from::<FlutterError>(py, &e, None))?;
    Ok(s)
}

/// The divergence points as `asero flutter --json` has them: each named by the structural
/// mode of its static deformation (`asero_flutter::divergence_mode`, so that every method
/// names it the same) with that mode's `deformation_share`, the tracked branch's name kept
/// as `tracked_branch` where it differs.
fn divergence<'py>(
    py: Python<'py>,
    model: &Model,
    points: &[asero_flutter::DivergencePoint],
) -> PyResult<Bound<'py, PyAny>> {
    let list = pyo3::types::PyList::empty(py);
    for d in points {
        let entry = convert::json(py, d)?;
        if let Some(m) = asero_flutter::divergence_mode(model, d.q, d.velocity) {
            entry.set_item("deformation_share", m.share)?;
            if m.name != d.branch {
                entry.set_item("branch", m.name)?;
                entry.set_item("tracked_branch", &d.branch)?;
            }
        }
        list.append(entry)?;
    }
    Ok(list.into_any())
}

/// `out["warnings"]`: the lines the CLI writes to stderr for this result, in its order;
/// those that start `warning: ` are also issued as `asero.AseroWarning`s.
fn set_warnings(py: Python<'_>, out: &Bound<'_, PyDict>, lines: &[String]) -> PyResult<()> {
    out.set_item("warnings", lines.to_vec())?;
    crate::errors::warn_all(py, lines)
}

/// The locus as arrays: `q`, `velocity`, `density` per accepted point and each branch's
/// roots (complex128) by label.
fn locus<'py>(py: Python<'py>, l: &asero_flutter::Locus) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("q", convert::vector(py, &l.points.iter().map(|p| p.q).collect::<Vec<_>>()))?;
    d.set_item("velocity", convert::vector(py, &l.points.iter().map(|p| p.velocity).collect::<Vec<_>>()))?;
    d.set_item("density", convert::vector(py, &l.points.iter().map(|p| p.density).collect::<Vec<_>>()))?;
    let branches = PyDict::new(py);
    for b in &l.branches {
        branches.set_item(&b.label, convert::complex(py, &b.roots))?;
    }
    d.set_item("branches", branches)?;
    Ok(d)
}

/// Flutter and divergence of a model or a fit over a sweep: `velocity`, `q_max` (and
/// `q_min`) for a `q` sweep at fixed speed, or `density`, `v_max` (and `v_min`, default
/// `v_max / 20`) for a speed sweep. `method` is `"statespace"` (the fit given, or the
/// default fit of `asero flutter` made now from a model), `"pk"` or `"k"` (tabulated `Q(ik)`,
/// open loop). Returns a dict: `method`, `status`, `flutter`, `divergence`,
/// `unstable_at_start`, `diagnostics`, state space `beyond_range`, `through_infinity` and
/// `forced`, p-k and k `excluded` and `ambiguous`, p-k `beyond_table` and `untracked` (the
/// CLI's JSON entries), `warnings` (the lines the CLI writes to stderr; those that start
/// `warning: ` are also issued as `asero.AseroWarning`) and `loci` (state space: `q`,
/// `velocity`, `density` arrays and `branches`, label to complex roots; p-k and k: the
/// branches' points). State space with `pk_check` (the default, as the CLI without
/// `--no-pk-check`): each flutter and divergence point has its `pk_check` (the p-k method
/// on the tabulated `Q(ik)` near it; `None` for a closed loop) and an open loop has
/// `pk_sweep_check` (the p-k method over the whole sweep: its crossings the state space
/// does not have). p-k has the CLI's budget of eigen-solves (`not_converged` where spent).
#[pyfunction]
#[pyo3(signature = (model_or_fit, *, density = None, v_max = None, v_min = None, velocity = None, q_max = None,
    q_min = None, method = "statespace", gains = None, omega_max = None, pk_check = true))]
#[allow(clippy::too_many_arguments)]
pub fn flutter<'py>(
    py: Python<'py>,
    model_or_fit: &Bound<'py, PyAny>,
    density: Option<f64>,
    v_max: Option<f64>,
    v_min: Option<f64>,
    velocity: Option<f64>,
    q_max: Option<f64>,
    q_min: Option<f64>,
    method: &str,
    gains: Option<&Bound<'py, PyAny>>,
    omega_max: Option<f64>,
    pk_check: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let s = sweep(py, velocity, q_max, q_min, density, v_max, v_min)?;
    let (model, fit): (Model, Option<RationalApproximation>) = if let Ok(f) = model_or_fit.cast::<PyFit>() {
        let f = f.get();
        (f.model.clone(), Some(f.approximation.clone()))
    } else if let Ok(m) = model_or_fit.cast::<PyModel>() {
        (m.get().model.clone(), None)
    } else {
        return Err(error::<FlutterError>(
            py,
            &format!("model_or_fit: expected an asero.Model or an asero.Fit, got {}", model_or_fit.get_type()),
            None,
            Some("model_or_fit".into()),
        ));
    };
    let out = PyDict::new(py);
    out.set_item("method", method)?;
    out.set_item("sweep", convert::json(py, &s)?)?;
    match method {
        "statespace" => {
            let omega_max = match omega_max {
                // The CLI's range of --omega-max (crates/asero-cli/src/limits.rs).
                Some(w) if !(w > 0.0 && w <= 1e8) => {
                    return Err(error::<FlutterError>(
                        py,
                        &format!("omega_max: {w} is not in (0, 1e8] rad/s"),
                        None,
                        Some("omega_max".into()),
                    ));
                }
                w => w,
            };
            let (approximation, fit_report) = match fit {
                Some(a) => (a, None),
                // The CLI's default fit (its constraints: ConstraintSet::for_model).
                None => {
                    let settings =
                        FitSettings { constraints: ConstraintSet::for_model(&model), ..FitSettings::default() };
                    let fit = crate::fit::run(py, &model, &settings)?;
                    (fit.approximation, Some(fit.report))
                }
            };
            // The CLI's lines before its search: the fit's status, what the model leaves out.
            let mut lines = asero_cli::preparation_lines(&model, fit_report.as_ref());
            let asm = Assembler::new(&model, &approximation).map_err(|e| from::<FlutterError>(py, &e, None))?;
            let gains = match gains {
                Some(g) => {
                    let open = asm.assemble(s.flight(s.bounds().0).map_err(|e| from::<FlutterError>(py, &e, None))?);
                    let open = open.map_err(|e| from::<FlutterError>(py, &e, None))?;
                    Some(crate::system::gain_matrix::<FlutterError>(py, &open, g)?)
                }
                None => None,
            };
            let settings = LocusSettings { omega_max, ..LocusSettings::default() };
            let closed = gains.is_some();
            let r = py
                .detach(|| match gains {
                    Some(gains) => flutter_search(&ClosedLoop { open: &asm, gains }, s, &settings),
                    None => flutter_search(&asm, s, &settings),
                })
                .map_err(|e| from::<FlutterError>(py, &e, None))?;
            // The CLI's report of this search, with its p-k checks: the points' entries
            // (divergence named by its static deformation, each point's `pk_check`), the
            // sweep check and the warnings.
            let (report, warnings) = py
                .detach(|| asero_cli::statespace_report(&model, &asm, &r, closed, pk_check))
                .map_err(|e| error::<FlutterError>(py, &e, None, None))?;
            out.set_item("status", r.status.to_string())?;
            out.set_item("flutter", convert::json(py, &report["flutter"])?)?;
            out.set_item("divergence", convert::json(py, &report["divergence"])?)?;
            if let Some(c) = report.get("pk_sweep_check") {
                out.set_item("pk_sweep_check", convert::json(py, c)?)?;
            }
            lines.extend(warnings);
            set_warnings(py, &out, &lines)?;
            out.set_item("beyond_range", convert::json(py, &r.beyond_range)?)?;
            out.set_item("through_infinity", convert::json(py, &r.through_infinity)?)?;
            out.set_item("unstable_at_start", convert::json(py, &r.unstable_at_start)?)?;
            out.set_item("diagnostics", convert::json(py, &r.diagnostics)?)?;
            out.set_item("forced", convert::json(py, &r.forced)?)?;
            out.set_item("loci", locus(py, &r.locus)?)?;
        }
        "pk" | "k" if gains.is_some() => {
            return Err(error::<FlutterError>(
                py,
                "gains: the p-k and k methods here are open loop; use method='statespace' for a closed loop",
                None,
                Some("gains".into()),
            ));
        }
        "pk" => {
            // The CLI's budget: the run ends (a stop is `not_converged`, with a warning).
            let settings = asero_flutter::pk::PkSettings {
                max_eigen_solves: Some(asero_cli::PK_MAX_SOLVES),
                ..Default::default()
            };
            let r = py
                .detach(|| asero_flutter::pk::pk_flutter(&model, s, &settings))
                .map_err(|e| from::<FlutterError>(py, &e, None))?;
            set_warnings(py, &out, &asero_cli::pk_warnings(&model, &r))?;
            out.set_item("status", r.status.to_string())?;
            out.set_item("flutter", convert::json(py, &r.flutter)?)?;
            out.set_item("divergence", divergence(py, &model, &r.divergence)?)?;
            out.set_item("excluded", convert::json(py, &r.excluded)?)?;
            out.set_item("beyond_table", convert::json(py, &r.beyond_table)?)?;
            out.set_item("untracked", convert::json(py, &r.untracked)?)?;
            out.set_item("ambiguous", convert::json(py, &r.ambiguous_steps())?)?;
            out.set_item("unstable_at_start", convert::json(py, &r.unstable_at_start)?)?;
            out.set_item("diagnostics", convert::json(py, &r.diagnostics)?)?;
            out.set_item("loci", convert::json(py, &r.branches)?)?;
        }
        "k" => {
            let r = py
                .detach(|| asero_flutter::kmethod::k_method(&model, s, &Default::default()))
                .map_err(|e| from::<FlutterError>(py, &e, None))?;
            set_warnings(py, &out, &asero_cli::k_warnings(&model, &r))?;
            out.set_item("status", r.status.to_string())?;
            out.set_item("flutter", convert::json(py, &r.flutter)?)?;
            out.set_item("divergence", pyo3::types::PyList::empty(py))?;
            out.set_item("excluded", convert::json(py, &r.excluded)?)?;
            out.set_item("ambiguous", convert::json(py, &r.ambiguous_steps())?)?;
            out.set_item("unstable_at_start", convert::json(py, &r.unstable_at_start)?)?;
            out.set_item("diagnostics", convert::json(py, &r.diagnostics)?)?;
            out.set_item("loci", convert::json(py, &r.branches)?)?;
        }
        other => {
            return Err(error::<FlutterError>(
                py,
                &format!("method: '{other}' is not 'statespace', 'pk' or 'k'"),
                None,
                Some("method".into()),
            ));
        }
    }
    Ok(out)
}
