//! `asero.study`: Karpel's numerical example (`asero study --json`, docs/study-format.md)
//! as a dict, from the CLI's own study ([`asero_cli::study_report`]: the study is a command
//! of the CLI crate, which this module calls as a library, so the report is the command's
//! to the last digit).

use crate::errors::{StudyError, error};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyInt};
use std::path::PathBuf;

/// `--flag value` for a number: Rust's shortest representation that reads back exactly.
fn number(args: &mut Vec<String>, flag: &str, x: Option<f64>) {
    if let Some(x) = x {
        args.extend([flag.to_string(), x.to_string()]);
    }
}

/// A whole-number argument (`eliminate_up_to`, `lags`, `repetitions`, `jobs`) as decimal
/// text for the command's parser, which checks its range and names its flag: a Python `int`
/// of any size. Refused here, naming the argument: a `bool` (an `int` to Python, not a
/// count), anything else that is not an `int`, a negative number (PyO3's conversion to an
/// unsigned integer would raise an `OverflowError` that names nothing).
fn whole(py: Python<'_>, x: &Bound<'_, PyAny>, name: &str) -> PyResult<String> {
    let refuse = |why: String| error::<StudyError>(py, &format!("{name}: {why}"), None, Some(name.into()));
    if x.is_instance_of::<PyBool>() || !x.is_instance_of::<PyInt>() {
        return Err(refuse(format!("{} is not an int", x.repr()?)));
    }
    if x.lt(0)? {
        return Err(refuse(format!("{x} is negative")));
    }
    Ok(x.str()?.to_string())
}

/// The study of a model file (`None`: the default fighter wing with its gains and sweep) as
/// the dict of `asero study --json`: a speed sweep (`density`, `v_max`, `v_min`) or a `q`
/// sweep (`velocity`, `q_max`, `q_min`), `eliminate_up_to`, `constraints` (`"regular"`,
/// `"special"`: the seed's second half, or a constraint set as the CLI takes it), `gains`
/// (a flat list, row by row, for the closed loop), `lags` (the fit's), `repetitions` (Table
/// 3's timing; `None`: the command's 200), `pk_check`, and `jobs` (threads for the cases;
/// `None`: one per core).
/// The dict's `warnings` lists the notes and warnings the command writes to stderr, in its
/// order (each `warning: ` line also issued as an `asero.AseroWarning`); errors raise
/// `asero.StudyError` with the command's message.
#[pyfunction]
#[pyo3(signature = (model = None, *, density = None, v_max = None, v_min = None, velocity = None, q_max = None,
    q_min = None, eliminate_up_to = None, constraints = None, gains = None, lags = None, repetitions = None,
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
    eliminate_up_to: Option<&Bound<'py, PyAny>>,
    constraints: Option<String>,
    gains: Option<Vec<f64>>,
    lags: Option<&Bound<'py, PyAny>>,
    repetitions: Option<&Bound<'py, PyAny>>,
    pk_check: bool,
    jobs: Option<&Bound<'py, PyAny>>,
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
        args.push(format!("--eliminate-up-to={}", whole(py, n, "eliminate_up_to")?));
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
        args.push(format!("--lags={}", whole(py, l, "lags")?));
    }
    // Left out, the command's default: 200.
    if let Some(r) = repetitions {
        args.push(format!("--repetitions={}", whole(py, r, "repetitions")?));
    }
    if !pk_check {
        args.push("--no-pk-check".into());
    }
    let jobs = match jobs {
        None => None,
        Some(j) => Some(
            asero_cli::parse_jobs(&whole(py, j, "jobs")?)
                .map_err(|e| error::<StudyError>(py, &format!("jobs: {e}"), None, Some("jobs".into())))?,
        ),
    };
    let report = py.detach(|| asero_cli::study_report(&args, jobs));
    match report {
        Ok(run) => {
            let out = crate::convert::json(py, &run.report)?;
            // The command's notes and warnings, in its order, as `asero.flutter` lists its
            // own (those that start `warning: ` are also issued as `AseroWarning`s).
            out.cast::<pyo3::types::PyDict>()?.set_item("warnings", &run.lines)?;
            crate::errors::warn_all(py, &run.lines)?;
            Ok(out)
        }
        // An argument the command refused (`--lags: why`): named as this function's
        // keyword, and no file's fault.
        Err(message) if message.starts_with("--") => {
            let end = message.find([' ', ':']).unwrap_or(message.len());
            let name = message[..end].trim_start_matches('-').replace('-', "_");
            Err(error::<StudyError>(py, &format!("{name}{}", &message[end..]), None, Some(name.clone())))
        }
        Err(message) => Err(error::<StudyError>(py, &message, model.as_deref(), None)),
    }
}
