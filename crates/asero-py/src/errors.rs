//! The Python exceptions of the module and the one way a library error becomes one.
//!
//! Every exception is a `ValueError` subclass under `asero.AseroError`, with two
//! attributes: `file` (the path read, or `None`) and `field` (the model field the message
//! names, such as `mass` or `controls[0].actuator.a0`, or `None`). The message is the
//! library's, prefixed with the file, as the CLI prints it.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::type_object::PyTypeInfo;
use std::path::Path;

pyo3::create_exception!(asero, AseroError, PyValueError, "Every error of asero: a ValueError with `file` and `field`.");
pyo3::create_exception!(
    asero,
    FileError,
    AseroError,
    "A file that cannot be read (missing, not a regular file, too large, not UTF-8)."
);
pyo3::create_exception!(asero, ModelError, AseroError, "An invalid model (the checks of `asero check`).");
pyo3::create_exception!(asero, FitError, AseroError, "Bad fit settings or a fit that failed.");
pyo3::create_exception!(
    asero,
    StateSpaceError,
    AseroError,
    "A flight condition, gains or a system that cannot be assembled."
);
pyo3::create_exception!(asero, ReduceError, AseroError, "A reduction that cannot be made.");
pyo3::create_exception!(asero, FlutterError, AseroError, "A sweep or flutter solve that cannot be made.");
pyo3::create_exception!(asero, StudyError, AseroError, "A study that cannot be made (the message of `asero study`).");
pyo3::create_exception!(
    asero,
    ImportOp4Error,
    AseroError,
    "An OUTPUT4 file or import settings that do not fit together."
);

pyo3::create_exception!(
    asero,
    AseroWarning,
    pyo3::exceptions::PyUserWarning,
    "A result that may be off, as the CLI warns on stderr (a p-k check that differs, a root \
     unstable at the start of a sweep, a p-k budget spent): the result's `warnings` list has \
     every such line."
);

/// Issues each line of `lines` that starts `warning: ` as an [`AseroWarning`] (the prefix
/// left out; notes are not warned about, only listed): under a `warnings` filter of
/// `error`, the first raises.
pub fn warn_all(py: Python<'_>, lines: &[String]) -> PyResult<()> {
    for line in lines {
        if let Some(text) = line.strip_prefix("warning: ") {
            let text = std::ffi::CString::new(text.replace('\0', " ")).expect("no NUL left");
            PyErr::warn(py, &py.get_type::<AseroWarning>(), &text, 1)?;
        }
    }
    Ok(())
}

/// The field a library message names: the first of its `": "`-separated parts (the last
/// aside, which is the text) that is a field path: a letter, then letters, digits, `_`,
/// `.` and brackets, no spaces (`mass`, `controls[0].actuator.a0`, `aero.tables[2].re`;
/// `the imported model is invalid: semichord: ...` names `semichord`).
pub fn field_of(message: &str) -> Option<String> {
    let parts: Vec<&str> = message.split(": ").collect();
    let path_like = |p: &str| {
        p.starts_with(|c: char| c.is_ascii_alphabetic())
            && p.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '[' | ']'))
    };
    parts[..parts.len().saturating_sub(1)].iter().find(|p| path_like(p)).map(|p| p.to_string())
}

/// An exception of type `E` with the message `message` (prefixed with `file` when given),
/// its `file` and its `field` ([`field_of`] the message, unless given).
pub fn error<E: PyTypeInfo>(py: Python<'_>, message: &str, file: Option<&Path>, field: Option<String>) -> PyErr {
    let field = field.or_else(|| field_of(message));
    let text = match file {
        Some(f) => format!("{}: {message}", f.display()),
        None => message.to_string(),
    };
    let err = PyErr::new::<E, _>(text);
    let value = err.value(py);
    // Setting an attribute on a fresh exception instance cannot fail.
    let _ = value.setattr("file", file.map(|p| p.display().to_string()));
    let _ = value.setattr("field", field);
    err
}

/// [`error`] from any library error (its `Display`, the CLI's text).
pub fn from<E: PyTypeInfo>(py: Python<'_>, e: &dyn std::fmt::Display, file: Option<&Path>) -> PyErr {
    error::<E>(py, &e.to_string(), file, None)
}

/// Adds the exception types to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("AseroError", py.get_type::<AseroError>())?;
    m.add("FileError", py.get_type::<FileError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("FitError", py.get_type::<FitError>())?;
    m.add("StateSpaceError", py.get_type::<StateSpaceError>())?;
    m.add("ReduceError", py.get_type::<ReduceError>())?;
    m.add("FlutterError", py.get_type::<FlutterError>())?;
    m.add("StudyError", py.get_type::<StudyError>())?;
    m.add("ImportOp4Error", py.get_type::<ImportOp4Error>())?;
    m.add("AseroWarning", py.get_type::<AseroWarning>())?;
    Ok(())
}
