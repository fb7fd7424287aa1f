//! The error of the OUTPUT4 reader and writer: where (byte offset or line), which matrix,
//! and what is wrong.

use std::fmt;
use thiserror::Error;

/// Where in a file an error was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// Byte offset from the start of a binary file (0-based), or of the first byte that is
    /// not UTF-8 in a text file.
    Byte(u64),
    /// Line of an ASCII file (1-based).
    Line(usize),
    /// No place in a file (writer errors, I/O errors).
    Unknown,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Byte(b) => write!(f, "byte {b}"),
            Location::Line(l) => write!(f, "line {l}"),
            Location::Unknown => Ok(()),
        }
    }
}

/// What is wrong with an OUTPUT4 file or with a matrix to be written.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum Op4ErrorKind {
    /// The file ends inside a record or a matrix.
    #[error("the file ends early: {0}")]
    Truncated(String),
    /// A record's markers disagree, or a record's length disagrees with its `NW`.
    #[error("wrong record length: {0}")]
    RecordLength(String),
    /// A word count (`NW`, a string's `L`) that does not fit the data.
    #[error("wrong length: {0}")]
    BadLength(String),
    /// A matrix header that cannot be read or holds impossible values.
    #[error("bad matrix header: {0}")]
    BadHeader(String),
    /// A column number outside `1..=NCOL+1`.
    #[error("column {column} is past the matrix (it has {ncols} columns)")]
    ColumnOutOfRange {
        /// The column number read (1-based).
        column: i64,
        /// Columns of the matrix.
        ncols: usize,
    },
    /// A column number not after the previous one.
    #[error("column {column} follows column {previous}: columns must increase")]
    ColumnOrder {
        /// The column number read.
        column: usize,
        /// The column before it.
        previous: usize,
    },
    /// A string of entries reaching outside `1..=NROW`.
    #[error("{len} entries from row {row} do not fit the matrix's {nrows} rows")]
    RowOutOfRange {
        /// The first row read (1-based).
        row: i64,
        /// Number of entries of the string.
        len: usize,
        /// Rows of the matrix.
        nrows: usize,
    },
    /// A NaN or infinite entry.
    #[error("entry ({row}, {column}) is {value}, not a finite number")]
    NonFinite {
        /// The value read.
        value: f64,
        /// Row (1-based).
        row: usize,
        /// Column (1-based).
        column: usize,
    },
    /// Text that should be a number and is not.
    #[error("'{0}' is not a number")]
    BadNumber(String),
    /// A header asking for more entries than [`crate::op4::MAX_ENTRIES`].
    #[error("{nrows} x {ncols} is more than this reader holds (at most 2^27 entries)")]
    TooLarge {
        /// Rows in the header.
        nrows: usize,
        /// Columns in the header.
        ncols: usize,
    },
    /// A header that takes the entries of the file's matrices past what its size allows
    /// ([`crate::op4::max_file_entries`]).
    #[error(
        "the matrices up to this one hold {entries} entries in full storage, more than this reader gives a \
         file of {bytes} bytes: at most {allowed} (2^22 + 256 per byte of the file, and never more than 2^27; \
         the constants FREE_ENTRIES, ENTRIES_PER_BYTE and MAX_FILE_ENTRIES of asero_io::op4)"
    )]
    FileTooLarge {
        /// Entries (`nrows × ncols`) of the matrices read so far, this one included.
        entries: usize,
        /// What the file's size allows.
        allowed: usize,
        /// The file's size in bytes.
        bytes: usize,
    },
    /// A file that is neither binary OUTPUT4 nor UTF-8 text.
    #[error("neither a binary OUTPUT4 file (no 24-byte header record) nor text")]
    NotText,
    /// Bytes given to the binary reader that do not start with a header record.
    #[error("not a binary OUTPUT4 file: the first record marker is not 24 in either byte order")]
    NotBinary,
    /// A valid variant of the format that this reader does not read.
    #[error("not supported: {0}")]
    Unsupported(String),
    /// A matrix the writer cannot write.
    #[error("cannot write: {0}")]
    Unwritable(String),
    /// An I/O error of the path helpers.
    #[error("{0}")]
    Io(String),
}

/// An error of the OUTPUT4 reader or writer: [`Op4ErrorKind`] with its [`Location`] and
/// the matrix it concerns, printed as e.g.
/// `line 23 (matrix KHH): column 12 is past the matrix (it has 10 columns)`.
#[derive(Clone, Debug, PartialEq, Error)]
pub struct Op4Error {
    /// Where.
    pub location: Location,
    /// The matrix being read or written, when known.
    pub matrix: Option<String>,
    /// What.
    pub kind: Op4ErrorKind,
}

impl Op4Error {
    pub(crate) fn new(location: Location, matrix: Option<&str>, kind: Op4ErrorKind) -> Op4Error {
        Op4Error { location, matrix: matrix.map(str::to_string), kind }
    }
}

impl fmt::Display for Op4Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.location, &self.matrix) {
            (Location::Unknown, None) => write!(f, "{}", self.kind),
            (Location::Unknown, Some(m)) => write!(f, "matrix {m}: {}", self.kind),
            (l, None) => write!(f, "{l}: {}", self.kind),
            (l, Some(m)) => write!(f, "{l} (matrix {m}): {}", self.kind),
        }
    }
}
