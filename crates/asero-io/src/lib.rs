//! File formats of asero: reading and writing other tools' files, and importing them as
//! asero models.
//!
//! `asero-io` is, with `asero-cli` and `xtask`, the only crate that touches files; the
//! numerical crates take and return values. It may depend on `asero-model` and on the
//! numerical crates (it uses `asero-statespace` and `asero-rfa` for the exports); nothing but
//! the CLI depends on it.
//! Its readers and writers work on bytes and text (`&[u8]`, `&str`, `Vec<u8>`), with thin
//! path helpers ([`op4::read_file`], [`op4::write_file`]) on top.
//!
//! - [`op4`]: Nastran OUTPUT4 matrix files, ASCII and binary (both byte orders), real and
//!   complex, single and double precision, dense and sparse (string, `BIGMAT`) columns.
//!   [`op4::read`] returns [`op4::Op4Matrix`]es, [`op4::write`] writes them; a bad file is
//!   an [`op4::Op4Error`] naming the byte offset or line. See `docs/op4.md`.
//! - [`qhh`]: the layouts of tabulated aerodynamics `Q(ik)` in such files (Nastran's
//!   side-by-side `QHHL`, or one matrix per `k`) as [`qhh::ComplexMatrix`] tables.
//! - [`export`]: state-space systems and fits as MATLAB `.mat` (level 5), NumPy `.npz` and
//!   long-form CSV (JSON is their serde form), see `docs/export.md`.
//! - [`import_op4`]: a validated [`asero_model::Model`] from `MHH`, `KHH`, optional `BHH`
//!   and `QHHL`, given the `k` list and semichord that the file does not hold. Nastran's
//!   sign convention `M ü + K u = q QHH u` is the model file's: no sign changes.
//!   [`import_op4_with`] and its [`ImportSettings`] add control surfaces (Nastran's extra
//!   points), gust columns and several Mach numbers (the stacked layouts of [`qhh::Stack`]),
//!   and return an [`Imported`]: the model with what the import found and dropped.
//! - [`input`]: reading an input file safely (regular files only, a byte limit, UTF-8
//!   text with a byte-order mark dropped), for the CLI and the Python binding.
//!
//! ```
//! use asero_io::op4::{self, Encoding, Form, Op4Matrix, Precision, WriteOptions};
//! use asero_io::{import_op4, Complex64, ImportNames};
//!
//! // One mode: M = 1, K = 4, and Q at three k side by side (1 x 3, complex).
//! let mhh = Op4Matrix::real("MHH", 1, 1, Form::Symmetric, Precision::Double, vec![1.0]);
//! let khh = Op4Matrix::real("KHH", 1, 1, Form::Symmetric, Precision::Double, vec![4.0]);
//! let q = [(-0.1, 0.0), (-0.2, -0.05), (-0.3, -0.2)].map(|(re, im)| Complex64::new(re, im));
//! let qhhl = Op4Matrix::complex("QHHL", 1, 3, Form::Rectangular, Precision::Double, q.to_vec());
//!
//! let bytes = op4::write(&[mhh, khh, qhhl], &WriteOptions::new(Encoding::BinaryBigEndian))?;
//! let matrices = op4::read(&bytes)?;
//! assert_eq!(matrices[2].get(0, 1), q[1]);
//!
//! let model = import_op4(&matrices, &ImportNames::nastran(), &[0.0, 0.5, 1.0], 1.0, 0.0)?;
//! assert_eq!(model.modes, ["mode 1"]);
//! assert_eq!(model.aero.tables[2].im, [[-0.2]]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod error;
pub mod export;
mod import;
pub mod input;
pub mod op4;
pub mod qhh;

pub use error::ImportError;
pub use import::{
    ExtraRows, ImportNames, ImportSettings, Imported, MachBlocks, StructuralExtraPoints, TableLayout, import_op4,
    import_op4_with,
};
pub use num_complex::Complex64;
