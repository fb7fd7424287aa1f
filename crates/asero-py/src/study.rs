//! `asero.study`: Karpel's numerical example (`asero study --json`, docs/study-format.md)
//! as a dict, from the CLI's own study ([`asero_cli::study_report`]: the study is a command
//! of the CLI crate, which this module calls as a library, so the report is the command's
//! to the last digit).

use crate::errors::{StudyError, error};
use pyo3::prelude::*;
use std::path::PathBuf;

/// `--flag value` for a number: Rust's shortest representation that reads back exactly.
fn number(args: &mut Vec<String>, flag: &str, x: Option<f64>) {
    if let Some(x) = x {
        args.extend([flag.to_string(), x.to_string()]);
    }
}

/// The study of a model file (`None`: the default fighter wing with its gains and sweep) as
/// the dict of `asero study --json`: a speed sweep (`density`, `v_max`, `v_min`) or a `q`
/// sweep (`velocity`, `q_max`, `q_min`), `eliminate_up_to`, `constraints` (`"regular"`,
/// `"special"`: the seed's second half, or a constraint set as the CLI takes it), `gains`
/// (a flat list, row by row, for the closed loop), `lags` (the fit's), `repetitions` (Table
/// 3's timing), `pk_check`, and `jobs` (threads for the cases; `None`: one per core).
/// Notes and warnings go to stderr as the command writes them; errors raise
/// `asero.StudyError` with the command's message.
#[pyfunction]
#[pyo3(signature = (model = None, *, density = None, v_max = None, v_min = None, velocity = None, q_max = None,
    q_min = None, eliminate_up_to = None, constraints = None, gains = None, lags = None, repetitions = 200,
    pk_check = true, jobs = None))]
#[allow(clippy::too_many_arguments)]
pub fn study<'py>(
    py: Python<'py>,
    model: Option<PathBuf>,
    density: Option<f64>,
    v_max: Option<f64>,
    v_min: Option<f64>,
    velocity: Option<f64>,
    q_max: Option<f64>,
    q_min: Option<f64>,
    eliminate_up_to: Option<usize>,
    constraints: Option<String>,
    gains: Option<Vec<f64>>,
    lags: Option<usize>,
    repetitions: usize,
    pk_check: bool,
    jobs: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let mut args: Vec<String> = Vec::new();
    if let Some(m) = &model {
        args.push(m.display().to_string());
    }
    number(&mut args, "--density", density);
    number(&mut args, "--v-max", v_max);
    number(&mut args, "--v-min", v_min);
    number(&mut args, "--velocity", velocity);
    number(&mut args, "--q-max", q_max);
    number(&mut args, "--q-min", q_min);
    if let Some(n) = eliminate_up_to {
        args.extend(["--eliminate-up-to".into(), n.to_string()]);
    }
    if let Some(c) = constraints {
        args.extend(["--constraints".into(), c]);
    }
    if let Some(g) = gains {
        if g.is_empty() {
            return Err(error::<StudyError>(py, "gains: an empty list", None, Some("gains".into())));
        }
        let list: Vec<String> = g.iter().map(|x| x.to_string()).collect();
        args.extend(["--gains".into(), list.join(",")]);
    }
    if let Some(l) = lags {
        args.extend(["--lags".into(), l.to_string()]);
    }
    args.extend(["--repetitions".into(), repetitions.to_string()]);
    if !pk_check {
        args.push("--no-pk-check".into());
    }
    if jobs == Some(0) {
        return Err(error::<StudyError>(py, "jobs: must be at least 1", None, Some("jobs".into())));
    }
    let report = py.detach(|| asero_cli::study_report(&args, jobs));
    match report {
        Ok(v) => crate::convert::json(py, &v),
        Err(message) => Err(error::<StudyError>(py, &message, model.as_deref(), None)),
    }
}
