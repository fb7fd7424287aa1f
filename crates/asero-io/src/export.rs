//! Exports of a state-space system ([`SystemFile`]) and of a rational approximation
//! ([`RationalApproximation`]) to other tools' formats: bytes or text out, no file I/O.
//!
//! - **MATLAB `.mat`, level 5** (MathWorks, *MAT-File Format*, the "Level 5 MAT-File
//!   Format" chapter): a 128-byte header (116 bytes of text, 8 bytes of subsystem offset,
//!   version `0x0100`, endian indicator `IM`), then one uncompressed `miMATRIX` element per
//!   variable with its array flags (`mxDOUBLE_CLASS` or `mxCHAR_CLASS`), dimensions, name
//!   and real part (`miDOUBLE`, column-major; `miUINT16` UTF-16 code units for text), every
//!   sub-element padded to 8 bytes. Little-endian. Read by MATLAB's `load` and SciPy's
//!   `scipy.io.loadmat`. See [`system_to_mat`], [`fit_to_mat`].
//! - **NumPy `.npz`** (NumPy NEP 1, *A Simple File Format for NumPy Arrays*, `.npy`
//!   format version 1.0): a zip archive (stored, no compression; PKWARE APPNOTE) of one
//!   `NAME.npy` per variable, `'<f8'` with `fortran_order: False` and row-major data;
//!   text as `'<U…'` (UTF-32) arrays, so `numpy.load` needs no pickle. See
//!   [`system_to_npz`], [`fit_to_npz`].
//! - **CSV**, "long" form: one header `matrix,row,col,value`, then one line per entry,
//!   0-based `row` and `col`, values in Rust's shortest round-trip form. See
//!   [`system_to_csv`], [`fit_to_csv`].
//! - **JSON** is the serde form of [`SystemFile`] itself (`serde_json`), written by the CLI;
//!   [`ExportFormat::Json`] only names it.
//!
//! The variables, their shapes and their names in each format are listed in
//! `docs/export.md`. Matrices are checked to be rectangular ([`ExportError::Ragged`]) and
//! every number to be finite ([`ExportError::NonFinite`], in every format: the CLI checks
//! its JSON and RON writes with [`check_system`] and [`check_fit`]); an empty matrix (no
//! rows) takes the column count the system implies (`C` with no outputs is `0 × n`).
//!
//! ```
//! use asero_io::export::{self, ExportFormat};
//! use std::path::Path;
//!
//! assert_eq!(ExportFormat::from_path(Path::new("out/system.MAT"))?, ExportFormat::Mat);
//! assert!(ExportFormat::from_path(Path::new("system.txt")).is_err());
//! # Ok::<(), export::ExportError>(())
//! ```

mod mat;
mod npz;

use asero_rfa::{AeroData, Method, RationalApproximation, Rule};
use asero_statespace::{Loop, SystemFile};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Why an export failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExportError {
    /// A matrix's rows differ in length.
    #[error("matrix {matrix}: row {row} has {found} columns, expected {expected}")]
    Ragged {
        /// The matrix's variable name.
        matrix: String,
        /// The first row (0-based) of another length.
        row: usize,
        /// The length of row 0 (or the implied column count).
        expected: usize,
        /// The length of this row.
        found: usize,
    },
    /// A NaN or infinite entry (JSON would write it as `null`, the binary formats would
    /// carry it without a word): an export holds finite numbers only.
    #[error(
        "{matrix}: entry [{row}][{col}] = {value} is not finite; an export holds finite numbers only (JSON has no NaN or infinity)"
    )]
    NonFinite {
        /// The variable's name (`A`, `Z`, `q`, …).
        matrix: String,
        /// The entry's row (0-based; 0 for a scalar).
        row: usize,
        /// The entry's column (0-based; 0 for a vector or a scalar).
        col: usize,
        /// The entry.
        value: f64,
    },
    /// A variable is too large for the format (over 2³¹ − 1 elements for a `.mat`
    /// dimension, over 4 GiB for a `.mat` element or a zip entry without Zip64).
    #[error("variable {name} is too large for the {format} format")]
    TooLarge {
        /// The variable's name.
        name: String,
        /// `"mat"` or `"npz"`.
        format: &'static str,
    },
    /// The fit's constraint set does not resolve against the fit's own sizes and `k` list
    /// (a hand-edited fit file), so its per-term form cannot be written.
    #[error("the fit's constraints do not resolve: {message}")]
    Constraints {
        /// The resolution error.
        message: String,
    },
    /// The path has no extension to tell the format by.
    #[error("{}: no file extension; expected .json, .mat, .npz or .csv", path.display())]
    NoExtension {
        /// The path.
        path: PathBuf,
    },
    /// The path's extension is not one of the export formats.
    #[error("{}: unknown extension '{extension}'; expected .json, .mat, .npz or .csv", path.display())]
    UnknownExtension {
        /// The path.
        path: PathBuf,
        /// The extension as found.
        extension: String,
    },
}

/// An export format, told by a file's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ExportFormat {
    /// `.json`: the serde form of [`SystemFile`] (written elsewhere, with `serde_json`).
    Json,
    /// `.mat`: MATLAB level 5 ([`system_to_mat`], [`fit_to_mat`]).
    Mat,
    /// `.npz`: NumPy zip of `.npy` arrays ([`system_to_npz`], [`fit_to_npz`]).
    Npz,
    /// `.csv`: long form `matrix,row,col,value` ([`system_to_csv`], [`fit_to_csv`]).
    Csv,
}

impl ExportFormat {
    /// The format of `path` by its extension, case-insensitive (`a.MAT` is [`Self::Mat`]).
    pub fn from_path(path: &Path) -> Result<ExportFormat, ExportError> {
        let Some(ext) = path.extension() else {
            return Err(ExportError::NoExtension { path: path.to_path_buf() });
        };
        let ext = ext.to_string_lossy();
        match ext.to_ascii_lowercase().as_str() {
            "json" => Ok(ExportFormat::Json),
            "mat" => Ok(ExportFormat::Mat),
            "npz" => Ok(ExportFormat::Npz),
            "csv" => Ok(ExportFormat::Csv),
            _ => Err(ExportError::UnknownExtension { path: path.to_path_buf(), extension: ext.into_owned() }),
        }
    }

    /// The extension without the dot: `"json"`, `"mat"`, `"npz"` or `"csv"`.
    pub fn extension(self) -> &'static str {
        match self {
            ExportFormat::Json => "json",
            ExportFormat::Mat => "mat",
            ExportFormat::Npz => "npz",
            ExportFormat::Csv => "csv",
        }
    }
}

/// A variable to export, format-neutral.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Var {
    /// A 2-D matrix, row-major `data` of `rows * cols` values.
    Matrix { name: &'static str, rows: usize, cols: usize, data: Vec<f64> },
    /// A vector: a column `n × 1` in `.mat`, 1-D `(n,)` in `.npy`.
    Vector { name: &'static str, data: Vec<f64> },
    /// A scalar: `1 × 1` in `.mat`, shape `()` in `.npy`.
    Scalar { name: &'static str, value: f64 },
    /// A string: `1 × len` char in `.mat`, a `'<U…'` scalar in `.npy`.
    Text { name: &'static str, text: String },
    /// A list of strings: an `n × width` char matrix padded with spaces in `.mat`, a 1-D
    /// `'<U…'` array in `.npy`.
    TextList { name: &'static str, items: Vec<String> },
}

impl Var {
    pub(crate) fn name(&self) -> &'static str {
        match self {
            Var::Matrix { name, .. }
            | Var::Vector { name, .. }
            | Var::Scalar { name, .. }
            | Var::Text { name, .. }
            | Var::TextList { name, .. } => name,
        }
    }
}

/// A matrix variable from rows, checked rectangular; `cols_if_empty` when it has no rows.
fn matrix(name: &'static str, rows: &[Vec<f64>], cols_if_empty: usize) -> Result<Var, ExportError> {
    let cols = rows.first().map_or(cols_if_empty, Vec::len);
    let mut data = Vec::with_capacity(rows.len() * cols);
    for (i, row) in rows.iter().enumerate() {
        if row.len() != cols {
            return Err(ExportError::Ragged { matrix: name.to_string(), row: i, expected: cols, found: row.len() });
        }
        data.extend_from_slice(row);
    }
    Ok(Var::Matrix { name, rows: rows.len(), cols, data })
}

/// The first non-finite number of the variables, as [`ExportError::NonFinite`].
fn check_vars(vars: Vec<Var>) -> Result<Vec<Var>, ExportError> {
    let bad = |matrix: &str, row: usize, col: usize, value: f64| ExportError::NonFinite {
        matrix: matrix.to_string(),
        row,
        col,
        value,
    };
    for var in &vars {
        match var {
            Var::Matrix { name, cols, data, .. } => {
                if let Some((i, v)) = data.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                    return Err(bad(name, i / cols, i % cols, *v));
                }
            }
            Var::Vector { name, data } => {
                if let Some((i, v)) = data.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                    return Err(bad(name, i, 0, *v));
                }
            }
            Var::Scalar { name, value } if !value.is_finite() => return Err(bad(name, 0, 0, *value)),
            Var::Scalar { .. } | Var::Text { .. } | Var::TextList { .. } => {}
        }
    }
    Ok(vars)
}

/// Checks a system for export in any format, JSON included (its serde form would write a
/// non-finite entry as `null`): rectangular matrices, finite numbers.
///
/// # Errors
/// [`ExportError::Ragged`] or [`ExportError::NonFinite`], naming the matrix and the entry.
pub fn check_system(system: &SystemFile) -> Result<(), ExportError> {
    system_vars(system).map(|_| ())
}

/// Checks a fit for export or for its RON/JSON file, as [`check_system`].
///
/// # Errors
/// [`ExportError::Ragged`], [`ExportError::NonFinite`] or [`ExportError::Constraints`].
pub fn check_fit(fit: &RationalApproximation) -> Result<(), ExportError> {
    fit_vars(fit).map(|_| ())
}

/// The variables of a system, in file order, checked finite.
fn system_vars(s: &SystemFile) -> Result<Vec<Var>, ExportError> {
    let n = s.A.len();
    let n_u = s.B.first().map_or(s.inputs.len(), Vec::len);
    let n_w = s.Bw.first().map_or(s.gust_inputs.len(), Vec::len);
    let mut vars = vec![
        Var::Text { name: "name", text: s.name.clone() },
        matrix("Z", &s.Z, n)?,
        matrix("A", &s.A, n)?,
        matrix("B", &s.B, n_u)?,
        matrix("Bw", &s.Bw, n_w)?,
        matrix("C", &s.C, n)?,
        matrix("D", &s.D, n_u)?,
        matrix("Dw", &s.Dw, n_w)?,
    ];
    let mut start_len = Vec::with_capacity(2 * s.partition.len());
    for b in &s.partition {
        start_len.extend([b.start as f64, b.len as f64]);
    }
    vars.push(Var::Matrix { name: "partition_start_len", rows: s.partition.len(), cols: 2, data: start_len });
    vars.push(Var::TextList { name: "partition_names", items: s.partition.iter().map(|b| b.name.clone()).collect() });
    let mut mode_states = Vec::with_capacity(3 * s.modes.len());
    for m in &s.modes {
        mode_states.extend([m.model_index as f64, m.displacement as f64, m.velocity as f64]);
    }
    vars.push(Var::Matrix { name: "mode_states", rows: s.modes.len(), cols: 3, data: mode_states });
    vars.push(Var::TextList { name: "mode_names", items: s.modes.iter().map(|m| m.name.clone()).collect() });
    vars.push(Var::TextList { name: "eliminated", items: s.eliminated.clone() });
    vars.push(Var::TextList { name: "inputs", items: s.inputs.clone() });
    vars.push(Var::TextList { name: "gust_inputs", items: s.gust_inputs.clone() });
    let form = match s.gust_input {
        asero_statespace::GustForm::Noise => "noise",
        asero_statespace::GustForm::Velocity => "velocity",
        asero_statespace::GustForm::Given => "given",
    };
    vars.push(Var::TextList { name: "gust_input", items: vec![form.into()] });
    vars.push(Var::TextList { name: "outputs", items: s.outputs.clone() });
    vars.push(Var::Scalar { name: "q", value: s.flight.q });
    vars.push(Var::Scalar { name: "velocity", value: s.flight.velocity });
    vars.push(Var::Scalar { name: "density", value: s.flight.density });
    if let Loop::Closed { gains } = &s.loop_ {
        vars.push(matrix("Gc", gains, s.outputs.len())?);
    }
    check_vars(vars)
}

/// The variables of a fit, in file order, checked finite.
fn fit_vars(f: &RationalApproximation) -> Result<Vec<Var>, ExportError> {
    let n_q = f.n_modes + f.n_controls + f.n_gusts;
    let n_a = f.R.len();
    let method = match f.method {
        Method::MinimumState => "minimum_state",
        Method::Roger => "roger",
    };
    let (a1_k, a2_k) = match_k(f)?;
    check_vars(vec![
        Var::Text { name: "method", text: method.to_string() },
        Var::Scalar { name: "n_modes", value: f.n_modes as f64 },
        Var::Scalar { name: "n_controls", value: f.n_controls as f64 },
        Var::Scalar { name: "n_gusts", value: f.n_gusts as f64 },
        matrix("A0", &f.A0, n_q)?,
        matrix("A1", &f.A1, n_q)?,
        matrix("A2", &f.A2, n_q)?,
        matrix("D", &f.D, n_a)?,
        matrix("E", &f.E, n_q)?,
        Var::Vector { name: "R", data: f.R.clone() },
        Var::Vector { name: "k", data: f.k.clone() },
        Var::Matrix { name: "A1_match_k", rows: f.n_modes, cols: n_q, data: a1_k },
        Var::Matrix { name: "A2_match_k", rows: f.n_modes, cols: n_q, data: a2_k },
        Var::Text {
            name: "constraints",
            text: serde_json::to_string(&f.constraints).expect("a constraint set serializes to JSON"),
        },
    ])
}

/// The constraints per term (Eqs. 27–28), row-major `n_s × n_q`: the `k` of the `Im` data
/// match that fixes `A1` and of the `Re` match that fixes `A2`, or 0 where the coefficient
/// is constrained to zero (a match is never at the steady table, so 0 is unambiguous).
fn match_k(f: &RationalApproximation) -> Result<(Vec<f64>, Vec<f64>), ExportError> {
    let n_q = f.n_modes + f.n_controls + f.n_gusts;
    let err = |e: asero_rfa::FitError| ExportError::Constraints { message: e.to_string() };
    // Resolution looks only at the sizes and the k list, so zero tables stand in for Q.
    let zeros = vec![vec![vec![num_complex::Complex64::new(0.0, 0.0); n_q]; f.n_modes]; f.k.len()];
    let data = AeroData::from_complex(f.n_modes, f.n_controls, f.n_gusts, f.k.clone(), zeros).map_err(err)?;
    let terms = f.constraints.resolve(&data).map_err(err)?;
    let k = |r: Rule| match r {
        Rule::Match { k, .. } => k,
        Rule::Zero => 0.0,
    };
    let mut a1 = Vec::with_capacity(f.n_modes * n_q);
    let mut a2 = Vec::with_capacity(f.n_modes * n_q);
    for i in 0..f.n_modes {
        for j in 0..n_q {
            let t = terms.get(i, j);
            a1.push(k(t.a1));
            a2.push(k(t.a2));
        }
    }
    Ok((a1, a2))
}

/// A system as a MATLAB level-5 `.mat` file (variables in `docs/export.md`).
pub fn system_to_mat(system: &SystemFile) -> Result<Vec<u8>, ExportError> {
    mat::write(&system_vars(system)?)
}

/// A system as a NumPy `.npz` archive (variables in `docs/export.md`).
pub fn system_to_npz(system: &SystemFile) -> Result<Vec<u8>, ExportError> {
    npz::write(&system_vars(system)?)
}

/// A system as long-form CSV `matrix,row,col,value`: every numeric variable of
/// [`system_to_mat`] (`Z`, `A`, `B`, `Bw`, `C`, `D`, `Dw`, `partition_start_len`,
/// `mode_states`, `q`, `velocity`, `density` as `1 × 1`, `Gc` when closed-loop), in that
/// order; text (names) is left out.
pub fn system_to_csv(system: &SystemFile) -> Result<String, ExportError> {
    Ok(csv(&system_vars(system)?))
}

/// A fit as a MATLAB level-5 `.mat` file: `A0`, `A1`, `A2`, `D`, `E`, `R` and `k` as
/// columns, `method`, `n_modes`, `n_controls`, `n_gusts`, and the constraints: per term
/// `A1_match_k`, `A2_match_k` (the `k` of the data match, 0 for a zero coefficient) and
/// `constraints`, the constraint set as JSON text (as in the fit's JSON file).
pub fn fit_to_mat(fit: &RationalApproximation) -> Result<Vec<u8>, ExportError> {
    mat::write(&fit_vars(fit)?)
}

/// A fit as a NumPy `.npz` archive: as [`fit_to_mat`], with `R` and `k` 1-D.
pub fn fit_to_npz(fit: &RationalApproximation) -> Result<Vec<u8>, ExportError> {
    npz::write(&fit_vars(fit)?)
}

/// A fit as long-form CSV: `n_modes`, `n_controls`, `n_gusts`, `A0`, `A1`, `A2`, `D`, `E`,
/// `R` and `k` as columns (`col` 0), `A1_match_k`, `A2_match_k`; the text variables
/// (`method`, `constraints`) are left out.
pub fn fit_to_csv(fit: &RationalApproximation) -> Result<String, ExportError> {
    Ok(csv(&fit_vars(fit)?))
}

/// The long CSV of the numeric variables (text is left out).
fn csv(vars: &[Var]) -> String {
    let mut out = String::from("matrix,row,col,value\n");
    let mut line = |name: &str, r: usize, c: usize, v: f64| {
        // `{:?}` of an f64 is the shortest string that parses back to the same bits.
        let _ = writeln!(out, "{name},{r},{c},{v:?}");
    };
    for var in vars {
        match var {
            Var::Matrix { name, cols, data, .. } => {
                for (i, v) in data.iter().enumerate() {
                    line(name, i / cols, i % cols, *v);
                }
            }
            Var::Vector { name, data } => {
                for (i, v) in data.iter().enumerate() {
                    line(name, i, 0, *v);
                }
            }
            Var::Scalar { name, value } => line(name, 0, 0, *value),
            Var::Text { .. } | Var::TextList { .. } => {}
        }
    }
    out
}
