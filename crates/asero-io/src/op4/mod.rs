//! Nastran OUTPUT4 (`.op4`) matrix files: reading and writing, ASCII and binary.
//!
//! An OUTPUT4 file is a sequence of matrices. Each matrix is a header (`NCOL NROW NF NTYPE
//! NAME`), then one record per stored column (`ICOL IROW NW` and `NW` words of data), then
//! an end record whose column number is `NCOL + 1`. A column is stored either *dense*
//! (from its first to its last non-zero row, `IROW` = the first row) or as *strings*
//! (`IROW = 0`; each run of non-zero rows gets a string header: `IS = IROW + 65536 L` or,
//! for `BIGMAT` files whose header has a negative `NROW`, the two words `L IROW`; `L` is the
//! string's number of single-precision words plus one). `docs/op4.md` describes the
//! format and what this reader accepts; [`read`] detects the encoding, [`write()`] writes
//! any of them.
//!
//! All values are held as `f64` (or [`Complex64`]); a single-precision matrix holds `f32`
//! values widened exactly, and the reader rounds what it reads for such a matrix to `f32`.

mod ascii;
mod binary;
mod error;
mod fortran;

pub use error::{Location, Op4Error, Op4ErrorKind};

use num_complex::Complex64;
use std::path::Path;

/// The largest number of entries (`nrows × ncols`) the reader allocates for one matrix:
/// `2²⁷` (1 GiB of `f64`, 2 GiB complex). A header claiming more is reported as
/// [`Op4ErrorKind::TooLarge`] instead of exhausting memory; the matrices of reduced-order
/// aeroelastic models are far smaller. A constant: see also the limit for the whole file,
/// [`max_file_entries`].
pub const MAX_ENTRIES: usize = 1 << 27;

/// The largest number of entries of all the matrices of one file together, however large
/// the file: `2²⁷`, as for one matrix ([`MAX_ENTRIES`]), so that no file makes the reader
/// hold more than 1 GiB of real or 2 GiB of complex values. A constant.
pub const MAX_FILE_ENTRIES: usize = 1 << 27;

/// Entries (`nrows × ncols`, in the full storage the reader returns) that a file may hold
/// whatever its size: `2²²` (a 2048 × 2048 matrix; 32 MiB of `f64`). See
/// [`max_file_entries`].
pub const FREE_ENTRIES: usize = 1 << 22;

/// Entries a file may hold, beyond [`FREE_ENTRIES`], per byte of the file: 256. A stored
/// value takes at least 4 bytes in a binary file and a character in an ASCII one, so this
/// admits any matrix of which at least one entry in about a thousand is stored. See
/// [`max_file_entries`].
pub const ENTRIES_PER_BYTE: usize = 256;

/// The most entries (`nrows × ncols`, summed over its matrices, in full storage) that the
/// reader gives a file of `bytes` bytes: `min(MAX_FILE_ENTRIES, FREE_ENTRIES +
/// ENTRIES_PER_BYTE · bytes)`. The full storage of a matrix is zeros where the file
/// stores nothing, so a header alone could otherwise claim gigabytes; with this limit
/// the memory the reader takes is justified by the size of its input (a 120-byte file
/// gets at most `2²² + 30720` entries). A header that passes it is
/// [`Op4ErrorKind::FileTooLarge`]. The limits are constants of this crate, not settings:
/// the matrices of reduced-order aeroelastic models are far smaller.
pub fn max_file_entries(bytes: usize) -> usize {
    FREE_ENTRIES.saturating_add(ENTRIES_PER_BYTE.saturating_mul(bytes)).min(MAX_FILE_ENTRIES)
}

/// The number of rows at and above which a sparse matrix must be written in the `BIGMAT`
/// form: the non-`BIGMAT` string header `IS = IROW + 65536 L` has 16 bits for the row.
pub const BIGMAT_ROWS: usize = 65536;

/// Nastran's matrix form (the `NF` field of the header; word 4 of a matrix trailer).
///
/// Codes from the MSC Nastran DMAP Programmer's Guide (matrix trailer). The form is a
/// label: the reader stores the columns as the file holds them, with three documented
/// exceptions for files that store less than the full matrix (see [`read`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Form {
    /// 1: square.
    Square,
    /// 2: rectangular (general).
    Rectangular,
    /// 3: diagonal.
    Diagonal,
    /// 4: lower triangular factor.
    LowerTriangularFactor,
    /// 5: upper triangular factor.
    UpperTriangularFactor,
    /// 6: symmetric.
    Symmetric,
    /// 7: row vector.
    RowVector,
    /// 8: identity.
    Identity,
    /// 9: pseudo-identity.
    PseudoIdentity,
    /// 10: Cholesky factor.
    CholeskyFactor,
    /// 11: trapezoidal factor.
    TrapezoidalFactor,
    /// 13: sparse lower triangular factor.
    SparseLowerTriangularFactor,
    /// 15: sparse upper triangular factor.
    SparseUpperTriangularFactor,
}

impl Form {
    /// Every form, in code order.
    pub const ALL: [Form; 13] = [
        Form::Square,
        Form::Rectangular,
        Form::Diagonal,
        Form::LowerTriangularFactor,
        Form::UpperTriangularFactor,
        Form::Symmetric,
        Form::RowVector,
        Form::Identity,
        Form::PseudoIdentity,
        Form::CholeskyFactor,
        Form::TrapezoidalFactor,
        Form::SparseLowerTriangularFactor,
        Form::SparseUpperTriangularFactor,
    ];

    /// Nastran's code of the form.
    pub fn code(self) -> i32 {
        match self {
            Form::Square => 1,
            Form::Rectangular => 2,
            Form::Diagonal => 3,
            Form::LowerTriangularFactor => 4,
            Form::UpperTriangularFactor => 5,
            Form::Symmetric => 6,
            Form::RowVector => 7,
            Form::Identity => 8,
            Form::PseudoIdentity => 9,
            Form::CholeskyFactor => 10,
            Form::TrapezoidalFactor => 11,
            Form::SparseLowerTriangularFactor => 13,
            Form::SparseUpperTriangularFactor => 15,
        }
    }

    /// The form of a code, `None` for an unknown code.
    pub fn from_code(code: i32) -> Option<Form> {
        Form::ALL.into_iter().find(|f| f.code() == code)
    }
}

/// Precision of the stored values: Nastran's type codes 1 and 3 are single, 2 and 4 double.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Precision {
    /// 32-bit floats (`RSP`, `CSP`).
    Single,
    /// 64-bit floats (`RDP`, `CDP`).
    Double,
}

/// The values of a matrix, column-major: entry `(i, j)` is at `i + j·nrows`.
#[derive(Clone, Debug, PartialEq)]
pub enum Op4Data {
    /// A real matrix (types 1 and 2).
    Real(Vec<f64>),
    /// A complex matrix (types 3 and 4).
    Complex(Vec<Complex64>),
}

/// One matrix of an OUTPUT4 file.
#[derive(Clone, Debug, PartialEq)]
pub struct Op4Matrix {
    /// The name, at most 8 ASCII characters (upper case in Nastran's files).
    pub name: String,
    /// Number of rows.
    pub nrows: usize,
    /// Number of columns.
    pub ncols: usize,
    /// Nastran's matrix form.
    pub form: Form,
    /// Single or double precision.
    pub precision: Precision,
    /// The entries, column-major, `nrows · ncols` of them.
    pub data: Op4Data,
}

impl Op4Matrix {
    /// A real matrix from column-major values.
    ///
    /// # Panics
    /// If `values.len() != nrows · ncols` (a programming error, not a file error).
    pub fn real(
        name: &str,
        nrows: usize,
        ncols: usize,
        form: Form,
        precision: Precision,
        values: Vec<f64>,
    ) -> Op4Matrix {
        assert_eq!(values.len(), nrows * ncols, "Op4Matrix::real: {nrows} x {ncols} needs {} values", nrows * ncols);
        Op4Matrix { name: name.into(), nrows, ncols, form, precision, data: Op4Data::Real(values) }
    }

    /// A complex matrix from column-major values.
    ///
    /// # Panics
    /// If `values.len() != nrows · ncols`.
    pub fn complex(
        name: &str,
        nrows: usize,
        ncols: usize,
        form: Form,
        precision: Precision,
        values: Vec<Complex64>,
    ) -> Op4Matrix {
        assert_eq!(values.len(), nrows * ncols, "Op4Matrix::complex: {nrows} x {ncols} needs {} values", nrows * ncols);
        Op4Matrix { name: name.into(), nrows, ncols, form, precision, data: Op4Data::Complex(values) }
    }

    /// A real double-precision matrix from row-major nested rows (the model file's layout),
    /// with form square or rectangular by its shape.
    ///
    /// # Panics
    /// If the rows are ragged.
    pub fn from_rows(name: &str, rows: &[Vec<f64>]) -> Op4Matrix {
        let nrows = rows.len();
        let ncols = rows.first().map_or(0, Vec::len);
        assert!(rows.iter().all(|r| r.len() == ncols), "Op4Matrix::from_rows: ragged rows");
        let values = (0..ncols).flat_map(|j| rows.iter().map(move |r| r[j])).collect();
        let form = if nrows == ncols { Form::Square } else { Form::Rectangular };
        Op4Matrix::real(name, nrows, ncols, form, Precision::Double, values)
    }

    /// Nastran's type code: 1 real single, 2 real double, 3 complex single, 4 complex double.
    pub fn type_code(&self) -> i32 {
        match (&self.data, self.precision) {
            (Op4Data::Real(_), Precision::Single) => 1,
            (Op4Data::Real(_), Precision::Double) => 2,
            (Op4Data::Complex(_), Precision::Single) => 3,
            (Op4Data::Complex(_), Precision::Double) => 4,
        }
    }

    /// Whether the matrix is complex (types 3 and 4).
    pub fn is_complex(&self) -> bool {
        matches!(self.data, Op4Data::Complex(_))
    }

    /// The real values, column-major, or `None` for a complex matrix.
    pub fn as_real(&self) -> Option<&[f64]> {
        match &self.data {
            Op4Data::Real(v) => Some(v),
            Op4Data::Complex(_) => None,
        }
    }

    /// The complex values, column-major, or `None` for a real matrix.
    pub fn as_complex(&self) -> Option<&[Complex64]> {
        match &self.data {
            Op4Data::Complex(v) => Some(v),
            Op4Data::Real(_) => None,
        }
    }

    /// The values as complex numbers, column-major (a real matrix gets zero imaginary parts).
    pub fn to_complex(&self) -> Vec<Complex64> {
        match &self.data {
            Op4Data::Complex(v) => v.clone(),
            Op4Data::Real(v) => v.iter().map(|&x| Complex64::new(x, 0.0)).collect(),
        }
    }

    /// Entry `(i, j)` (0-based) as a complex number.
    ///
    /// # Panics
    /// If `i` or `j` is out of range.
    pub fn get(&self, i: usize, j: usize) -> Complex64 {
        assert!(
            i < self.nrows && j < self.ncols,
            "Op4Matrix::get({i}, {j}) on a {} x {} matrix",
            self.nrows,
            self.ncols
        );
        match &self.data {
            Op4Data::Real(v) => Complex64::new(v[i + j * self.nrows], 0.0),
            Op4Data::Complex(v) => v[i + j * self.nrows],
        }
    }

    /// The real matrix as row-major nested rows (the model file's layout), or `None` for a
    /// complex matrix.
    pub fn real_rows(&self) -> Option<Vec<Vec<f64>>> {
        let v = self.as_real()?;
        Some((0..self.nrows).map(|i| (0..self.ncols).map(|j| v[i + j * self.nrows]).collect()).collect())
    }
}

/// The encodings of an OUTPUT4 file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Encoding {
    /// Formatted text (`FORM=FORMATTED`).
    Ascii,
    /// Fortran unformatted sequential records, little-endian (4-byte record markers).
    BinaryLittleEndian,
    /// Fortran unformatted sequential records, big-endian.
    BinaryBigEndian,
}

/// How the columns are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Layout {
    /// Each non-zero column from its first to its last non-zero row.
    Dense,
    /// Strings of consecutive non-zero rows with the one-word header `IS = IROW + 65536 L`;
    /// a matrix with [`BIGMAT_ROWS`] rows or more is written as [`Layout::SparseBigmat`],
    /// which the one-word header cannot address.
    Sparse,
    /// Strings with the two-word header `L IROW`, flagged by a negative `NROW` in the header.
    SparseBigmat,
}

/// The number format of ASCII output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AsciiDigits {
    /// `1P,5E16.9` for single precision (10 significant digits, more than the 9 an `f32`
    /// needs) and `1P,3E23.16` for double (17, what an `f64` needs): reading the file
    /// back gives the same bits.
    RoundTrip,
    /// `1P,5E16.9` for every matrix, as Nastran prints by default (HA145B's file is such):
    /// a double is kept to 10 significant digits, a relative error of at most `5·10⁻¹⁰`.
    Nastran,
}

/// What [`write()`] writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct WriteOptions {
    /// ASCII or binary, and the byte order.
    pub encoding: Encoding,
    /// Dense columns or strings.
    pub layout: Layout,
    /// The number format of ASCII output (ignored for binary).
    pub digits: AsciiDigits,
}

impl WriteOptions {
    /// Dense columns in the given encoding, round-trip ASCII digits.
    pub fn new(encoding: Encoding) -> WriteOptions {
        WriteOptions { encoding, layout: Layout::Dense, digits: AsciiDigits::RoundTrip }
    }

    /// The same options with another layout.
    pub fn with_layout(self, layout: Layout) -> WriteOptions {
        WriteOptions { layout, ..self }
    }

    /// The same options with another ASCII number format.
    pub fn with_digits(self, digits: AsciiDigits) -> WriteOptions {
        WriteOptions { digits, ..self }
    }
}

impl Default for WriteOptions {
    fn default() -> WriteOptions {
        WriteOptions::new(Encoding::Ascii)
    }
}

/// All matrices called `name`, exactly or else ignoring case, in file order.
pub(crate) fn all_named<'a>(matrices: &'a [Op4Matrix], name: &str) -> Vec<&'a Op4Matrix> {
    let exact: Vec<&Op4Matrix> = matrices.iter().filter(|m| m.name == name).collect();
    if !exact.is_empty() {
        return exact;
    }
    matrices.iter().filter(|m| m.name.eq_ignore_ascii_case(name)).collect()
}

/// The encoding of a file's bytes: binary when the first 4 bytes, read in either byte
/// order, are the header record's length 24; ASCII otherwise.
pub fn detect_encoding(bytes: &[u8]) -> Encoding {
    match binary::detect(bytes) {
        Some(e) => e,
        None => Encoding::Ascii,
    }
}

/// Reads every matrix of an OUTPUT4 file, detecting its encoding ([`detect_encoding`]).
///
/// Dense and string (sparse, `BIGMAT` or not) columns are accepted in every encoding, and
/// several matrices per file. The matrices come back in full storage except that
///
/// - a **symmetric** matrix (form 6) stored as one triangle only (no entry on one side of
///   the diagonal, at least one on the other) gets the other triangle by symmetry;
/// - a **diagonal** matrix (form 3) stored as a single column of its `n` diagonal values
///   (only column 1 holds entries, some below row 1) is expanded onto the diagonal;
/// - an **identity** or **pseudo-identity** (forms 8, 9) stored without any column is the
///   identity (ones on the leading diagonal).
///
/// Errors name the byte offset (binary) or the line (ASCII) and what is wrong; no input
/// makes the reader panic. A header past the size limits ([`MAX_ENTRIES`] for one matrix,
/// [`max_file_entries`] for the file) is an error before anything is allocated for it.
pub fn read(bytes: &[u8]) -> Result<Vec<Op4Matrix>, Op4Error> {
    match detect_encoding(bytes) {
        Encoding::Ascii if binary::is_64_bit(bytes) => Err(Op4Error::new(
            Location::Byte(0),
            None,
            Op4ErrorKind::Unsupported("a header record of 48 bytes: a file with 8-byte integers".into()),
        )),
        Encoding::Ascii => {
            if let Some(p) = bytes.iter().position(|&b| b < 0x20 && !matches!(b, b'\t' | b'\n' | b'\r' | 0x0c)) {
                return Err(Op4Error::new(Location::Byte(p as u64), None, Op4ErrorKind::NotText));
            }
            let text = std::str::from_utf8(bytes)
                .map_err(|e| Op4Error::new(Location::Byte(e.valid_up_to() as u64), None, Op4ErrorKind::NotText))?;
            ascii::read(text)
        }
        Encoding::BinaryLittleEndian => binary::read(bytes, binary::Endian::Little),
        Encoding::BinaryBigEndian => binary::read(bytes, binary::Endian::Big),
    }
}

/// Reads every matrix of an ASCII OUTPUT4 text (see [`read`]).
pub fn read_ascii(text: &str) -> Result<Vec<Op4Matrix>, Op4Error> {
    ascii::read(text)
}

/// Reads every matrix of a binary OUTPUT4 file of either byte order (see [`read`]).
pub fn read_binary(bytes: &[u8]) -> Result<Vec<Op4Matrix>, Op4Error> {
    match binary::detect(bytes) {
        Some(Encoding::BinaryBigEndian) => binary::read(bytes, binary::Endian::Big),
        Some(_) => binary::read(bytes, binary::Endian::Little),
        None => Err(Op4Error::new(Location::Byte(0), None, Op4ErrorKind::NotBinary)),
    }
}

/// Writes matrices as an OUTPUT4 file.
///
/// Columns that are entirely zero are not stored (an entry counts as zero only when it is
/// `+0.0`, so `-0.0` survives a round trip). Single-precision matrices are written as
/// `f32`. The form is written as given: a matrix labelled symmetric is written in full.
/// Fails, naming the matrix, on a name that is not 1–8 printable ASCII characters without
/// blanks, on a non-finite value (or one that overflows `f32`), on a data length that does
/// not match the size, and on sizes the format cannot hold.
pub fn write(matrices: &[Op4Matrix], options: &WriteOptions) -> Result<Vec<u8>, Op4Error> {
    for m in matrices {
        check_writable(m, options)?;
    }
    Ok(match options.encoding {
        Encoding::Ascii => ascii::write(matrices, options).into_bytes(),
        Encoding::BinaryLittleEndian => binary::write(matrices, options, binary::Endian::Little),
        Encoding::BinaryBigEndian => binary::write(matrices, options, binary::Endian::Big),
    })
}

/// Reads a file with [`read`]; an I/O error is reported with the path.
pub fn read_file(path: &Path) -> Result<Vec<Op4Matrix>, Op4Error> {
    let bytes = std::fs::read(path)
        .map_err(|e| Op4Error::new(Location::Unknown, None, Op4ErrorKind::Io(format!("{}: {e}", path.display()))))?;
    read(&bytes)
}

/// Writes a file with [`write()`]; an I/O error is reported with the path.
pub fn write_file(path: &Path, matrices: &[Op4Matrix], options: &WriteOptions) -> Result<(), Op4Error> {
    let bytes = write(matrices, options)?;
    std::fs::write(path, bytes)
        .map_err(|e| Op4Error::new(Location::Unknown, None, Op4ErrorKind::Io(format!("{}: {e}", path.display()))))
}

fn check_writable(m: &Op4Matrix, options: &WriteOptions) -> Result<(), Op4Error> {
    let fail = |reason: String| Err(Op4Error::new(Location::Unknown, Some(&m.name), Op4ErrorKind::Unwritable(reason)));
    if m.name.is_empty() || m.name.len() > 8 || !m.name.bytes().all(|b| b.is_ascii_graphic()) {
        return fail(format!("the name '{}' is not 1 to 8 printable ASCII characters without blanks", m.name));
    }
    let len = match &m.data {
        Op4Data::Real(v) => v.len(),
        Op4Data::Complex(v) => v.len(),
    };
    if Some(len) != m.nrows.checked_mul(m.ncols) {
        return fail(format!("{} values for a {} x {} matrix", len, m.nrows, m.ncols));
    }
    // ASCII writes the sizes as I8; a string's length in words must fit the header.
    let limit = if options.encoding == Encoding::Ascii { 99_999_999 } else { i32::MAX as usize / 4 };
    if m.nrows > limit || m.ncols >= limit {
        return fail(format!("{} x {} is too large for the OUTPUT4 header", m.nrows, m.ncols));
    }
    let words_per_entry = match (&m.data, m.precision) {
        (Op4Data::Real(_), Precision::Single) => 1,
        (Op4Data::Real(_), Precision::Double) | (Op4Data::Complex(_), Precision::Single) => 2,
        (Op4Data::Complex(_), Precision::Double) => 4,
    };
    if m.nrows.saturating_mul(words_per_entry) + 2 > i32::MAX as usize / 4 {
        return fail(format!("a column of {} rows is too long for one record", m.nrows));
    }
    let check = |x: f64, i: usize, part: &str| -> Result<(), Op4Error> {
        let finite = match m.precision {
            Precision::Double => x.is_finite(),
            Precision::Single => (x as f32).is_finite(),
        };
        if finite {
            Ok(())
        } else {
            let (row, col) = (i % m.nrows.max(1) + 1, i / m.nrows.max(1) + 1);
            Err(Op4Error::new(
                Location::Unknown,
                Some(&m.name),
                Op4ErrorKind::Unwritable(format!(
                    "entry ({row}, {col}){part} = {x} is not finite{}",
                    if m.precision == Precision::Single && x.is_finite() { " in single precision" } else { "" }
                )),
            ))
        }
    };
    match &m.data {
        Op4Data::Real(v) => v.iter().enumerate().try_for_each(|(i, &x)| check(x, i, "")),
        Op4Data::Complex(v) => v.iter().enumerate().try_for_each(|(i, z)| {
            check(z.re, i, " (real part)")?;
            check(z.im, i, " (imaginary part)")
        }),
    }
}

/// Words per real number in the string headers' counts and in binary `NW`: 1 for single,
/// 2 for double precision.
fn words_per_real(precision: Precision) -> usize {
    match precision {
        Precision::Single => 1,
        Precision::Double => 2,
    }
}

/// Whether a value is stored: anything but `+0.0` (bit pattern zero).
fn is_stored(x: f64) -> bool {
    x.to_bits() != 0
}

/// Runs of stored entries in one column: `(first row, length)`, 0-based.
fn runs(stored: impl Iterator<Item = bool>) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    let mut start = None;
    let mut n = 0;
    for (i, s) in stored.enumerate() {
        n = i + 1;
        match (s, start) {
            (true, None) => start = Some(i),
            (false, Some(s0)) => {
                out.push((s0, i - s0));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s0) = start {
        out.push((s0, n - s0));
    }
    out
}

/// The stored runs of column `j` of a matrix, each as its flat list of reals (complex
/// entries give re, im pairs), for the writers.
struct ColumnPlan {
    /// 1-based column.
    col: usize,
    /// `(first row 0-based, reals)` per string; for a dense layout, one string from the
    /// first to the last stored row.
    strings: Vec<(usize, Vec<f64>)>,
}

/// The longest string (in entries) the writers emit for a precision and kind: the
/// non-`BIGMAT` header keeps `L + 1` in 15 bits (`IS` is a signed 32-bit word).
fn max_string_entries(words_per_entry: usize) -> usize {
    (32767 - 1) / words_per_entry
}

fn column_plans(m: &Op4Matrix, layout: Layout) -> Vec<ColumnPlan> {
    let n = m.nrows;
    let wpe = words_per_real(m.precision) * if m.is_complex() { 2 } else { 1 };
    let mut plans = Vec::new();
    for j in 0..m.ncols {
        let stored: Vec<bool> = match &m.data {
            Op4Data::Real(v) => v[j * n..(j + 1) * n].iter().map(|&x| is_stored(x)).collect(),
            Op4Data::Complex(v) => v[j * n..(j + 1) * n].iter().map(|z| is_stored(z.re) || is_stored(z.im)).collect(),
        };
        let mut r = runs(stored.into_iter());
        if r.is_empty() {
            continue;
        }
        match layout {
            Layout::Dense => {
                let first = r[0].0;
                let (last0, lastlen) = r[r.len() - 1];
                r = vec![(first, last0 + lastlen - first)];
            }
            Layout::Sparse | Layout::SparseBigmat => {
                let max = max_string_entries(wpe);
                r = r
                    .into_iter()
                    .flat_map(|(s, len)| (0..len.div_ceil(max)).map(move |c| (s + c * max, (len - c * max).min(max))))
                    .collect();
            }
        }
        let strings = r
            .into_iter()
            .map(|(s, len)| {
                let reals = match &m.data {
                    Op4Data::Real(v) => v[j * n + s..j * n + s + len].to_vec(),
                    Op4Data::Complex(v) => v[j * n + s..j * n + s + len].iter().flat_map(|z| [z.re, z.im]).collect(),
                };
                (s, reals)
            })
            .collect();
        plans.push(ColumnPlan { col: j + 1, strings });
    }
    plans
}

/// The layout actually written for a matrix: `Sparse` turns into `SparseBigmat` for
/// matrices the one-word string header cannot address.
fn effective_layout(m: &Op4Matrix, layout: Layout) -> Layout {
    if layout == Layout::Sparse && m.nrows >= BIGMAT_ROWS { Layout::SparseBigmat } else { layout }
}

/// What a reader has parsed of one matrix so far; shared by the ASCII and binary readers.
struct Builder {
    name: String,
    nrows: usize,
    ncols: usize,
    form: Form,
    precision: Precision,
    complex: bool,
    bigmat: bool,
    /// The values in full storage, allocated at the header (within the [`EntryBudget`]),
    /// filled as the records are read: no second copy is made at the end.
    data: Op4Data,
    any_stored: bool,
}

/// The entries a reader may still allocate for the file it reads ([`max_file_entries`]).
struct EntryBudget {
    /// The file's size in bytes.
    bytes: usize,
    /// Entries of the matrices read so far.
    used: usize,
}

impl EntryBudget {
    fn new(bytes: usize) -> EntryBudget {
        EntryBudget { bytes, used: 0 }
    }

    /// Takes `entries` more, or fails with [`Op4ErrorKind::FileTooLarge`].
    fn take(&mut self, entries: usize, at: Location, matrix: &str) -> Result<(), Op4Error> {
        let total = self.used.saturating_add(entries);
        let allowed = max_file_entries(self.bytes);
        if total > allowed {
            return Err(Op4Error::new(
                at,
                Some(matrix),
                Op4ErrorKind::FileTooLarge { entries: total, allowed, bytes: self.bytes },
            ));
        }
        self.used = total;
        Ok(())
    }
}

/// The header fields as read, before they are checked.
struct RawHeader {
    ncols: i64,
    nrows: i64,
    form: i64,
    type_code: i64,
    name: String,
}

impl Builder {
    fn new(h: RawHeader, at: Location, budget: &mut EntryBudget) -> Result<Builder, Op4Error> {
        let name = h.name.trim_matches(|c: char| c == ' ' || c == '\0').to_string();
        let bad = |reason: String| Err(Op4Error::new(at, Some(&name), Op4ErrorKind::BadHeader(reason)));
        if name.is_empty() {
            return bad("the matrix has no name".into());
        }
        if h.ncols < 0 {
            return bad(format!("NCOL = {} is negative", h.ncols));
        }
        if h.nrows == 0 && h.ncols > 0 {
            return bad("NROW = 0".into());
        }
        // COSMIC NASTRAN writes the form negated in ASCII files.
        // `unsigned_abs`: `abs` of i64::MIN (a text header may hold it) overflows.
        let Some(form) = i32::try_from(h.form.unsigned_abs()).ok().and_then(Form::from_code) else {
            return bad(format!(
                "NF = {} is not a Nastran matrix form (1-11, 13, 15: square, rectangular, diagonal, …)",
                h.form
            ));
        };
        let (precision, complex) = match h.type_code {
            1 => (Precision::Single, false),
            2 => (Precision::Double, false),
            3 => (Precision::Single, true),
            4 => (Precision::Double, true),
            t => return bad(format!("NTYPE = {t} is not a Nastran matrix type (1 RSP, 2 RDP, 3 CSP, 4 CDP)")),
        };
        let nrows = h.nrows.unsigned_abs() as usize;
        let ncols = h.ncols as usize;
        match nrows.checked_mul(ncols) {
            Some(n) if n <= MAX_ENTRIES => {}
            _ => {
                return Err(Op4Error::new(at, Some(&name), Op4ErrorKind::TooLarge { nrows, ncols }));
            }
        }
        let n = nrows * ncols;
        budget.take(n, at, &name)?;
        Ok(Builder {
            name,
            nrows,
            ncols,
            form,
            precision,
            complex,
            bigmat: h.nrows < 0 || nrows >= BIGMAT_ROWS,
            data: if complex {
                Op4Data::Complex(vec![Complex64::new(0.0, 0.0); n])
            } else {
                Op4Data::Real(vec![0.0; n])
            },
            any_stored: false,
        })
    }

    fn err(&self, at: Location, kind: Op4ErrorKind) -> Op4Error {
        Op4Error::new(at, Some(&self.name), kind)
    }

    /// Checks that a 1-based column number is in range (`ncol + 1` ends the matrix).
    fn check_column(&self, col: i64, previous: usize, repeat_ok: bool, at: Location) -> Result<usize, Op4Error> {
        if col < 1 || col as u64 > self.ncols as u64 + 1 {
            return Err(self.err(at, Op4ErrorKind::ColumnOutOfRange { column: col, ncols: self.ncols }));
        }
        let col = col as usize;
        if col < previous || (col == previous && !repeat_ok) {
            return Err(self.err(at, Op4ErrorKind::ColumnOrder { column: col, previous }));
        }
        Ok(col)
    }

    /// Checks that a string of `len` entries from 1-based row `row` fits the column.
    fn check_rows(&self, row: i64, len: usize, at: Location) -> Result<usize, Op4Error> {
        if row < 1 || (row as u64).saturating_add(len as u64) > self.nrows as u64 + 1 {
            return Err(self.err(at, Op4ErrorKind::RowOutOfRange { row, len, nrows: self.nrows }));
        }
        Ok(row as usize)
    }

    /// Number of reals a string of `words` single-precision words holds, or an error.
    fn reals_in_words(&self, words: i64, at: Location) -> Result<usize, Op4Error> {
        let w = words_per_real(self.precision) as i64;
        if words < 0 || words % w != 0 || (self.complex && (words / w) % 2 != 0) {
            return Err(self.err(
                at,
                Op4ErrorKind::BadLength(format!(
                    "{words} words is not a whole number of {} values",
                    match (self.complex, self.precision) {
                        (false, Precision::Single) => "real single-precision",
                        (false, Precision::Double) => "real double-precision",
                        (true, Precision::Single) => "complex single-precision",
                        (true, Precision::Double) => "complex double-precision",
                    }
                )),
            ));
        }
        Ok((words / w) as usize)
    }

    /// Entries (not reals) in `reals` reals.
    fn entries(&self, reals: usize) -> usize {
        if self.complex { reals / 2 } else { reals }
    }

    /// Stores real number `k` (0-based within the string) of a string starting at 1-based
    /// `row` of 1-based column `col`, after checking it is finite and rounding it to the
    /// matrix's precision.
    fn put(&mut self, col: usize, row: usize, k: usize, x: f64, at: Location) -> Result<(), Op4Error> {
        let x = match self.precision {
            Precision::Single => x as f32 as f64,
            Precision::Double => x,
        };
        let (entry, imag) = if self.complex { (k / 2, k % 2 == 1) } else { (k, false) };
        let i = row - 1 + entry;
        if !x.is_finite() {
            return Err(self.err(at, Op4ErrorKind::NonFinite { value: x, row: i + 1, column: col }));
        }
        let idx = i + (col - 1) * self.nrows;
        match &mut self.data {
            Op4Data::Real(v) => v[idx] = x,
            Op4Data::Complex(v) if imag => v[idx].im = x,
            Op4Data::Complex(v) => v[idx].re = x,
        }
        self.any_stored = true;
        Ok(())
    }

    fn finish(self) -> Op4Matrix {
        let (nrows, ncols) = (self.nrows, self.ncols);
        let mut data = self.data;
        let stored = |d: &Op4Data, idx: usize| match d {
            Op4Data::Real(v) => is_stored(v[idx]),
            Op4Data::Complex(v) => is_stored(v[idx].re) || is_stored(v[idx].im),
        };
        match self.form {
            Form::Symmetric if nrows == ncols => {
                let (mut lower, mut upper) = (false, false);
                for j in 0..ncols {
                    for i in 0..nrows {
                        if i != j && stored(&data, i + j * nrows) {
                            if i > j {
                                lower = true;
                            } else {
                                upper = true;
                            }
                        }
                    }
                }
                if lower != upper {
                    for j in 0..ncols {
                        for i in 0..j {
                            let (from, to) =
                                if lower { (j + i * nrows, i + j * nrows) } else { (i + j * nrows, j + i * nrows) };
                            match &mut data {
                                Op4Data::Real(v) => v[to] = v[from],
                                Op4Data::Complex(v) => v[to] = v[from],
                            }
                        }
                    }
                }
            }
            Form::Diagonal if nrows == ncols && nrows > 1 => {
                let only_first = (nrows..nrows * ncols).all(|idx| !stored(&data, idx));
                let below = (1..nrows).any(|i| stored(&data, i));
                if only_first && below {
                    match &mut data {
                        Op4Data::Real(v) => {
                            for i in (1..nrows).rev() {
                                v[i + i * nrows] = v[i];
                                v[i] = 0.0;
                            }
                        }
                        Op4Data::Complex(v) => {
                            for i in (1..nrows).rev() {
                                v[i + i * nrows] = v[i];
                                v[i] = Complex64::new(0.0, 0.0);
                            }
                        }
                    }
                }
            }
            Form::Identity | Form::PseudoIdentity if !self.any_stored => {
                for i in 0..nrows.min(ncols) {
                    match &mut data {
                        Op4Data::Real(v) => v[i + i * nrows] = 1.0,
                        Op4Data::Complex(v) => v[i + i * nrows] = Complex64::new(1.0, 0.0),
                    }
                }
            }
            _ => {}
        }
        Op4Matrix { name: self.name, nrows, ncols, form: self.form, precision: self.precision, data }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_split_at_zeros() {
        assert_eq!(runs([true, true, false, true].into_iter()), vec![(0, 2), (3, 1)]);
        assert_eq!(runs([false, false].into_iter()), vec![]);
        assert_eq!(runs([false, true, true].into_iter()), vec![(1, 2)]);
    }

    #[test]
    fn form_codes_round_trip() {
        for f in Form::ALL {
            assert_eq!(Form::from_code(f.code()), Some(f));
        }
        assert_eq!(Form::from_code(12), None);
    }
}
