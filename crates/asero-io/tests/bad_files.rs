//! Bad OUTPUT4 files: each is a typed error naming the byte offset (binary) or the line
//! (ASCII) and what is wrong; no input makes the reader panic.
//!
//! The binary cases patch a file of known layout (little-endian, one 3 x 2 real double
//! matrix `A`, dense):
//!
//! | bytes   | record                                                    |
//! | ------- | --------------------------------------------------------- |
//! | 0–31    | header: marker 24, NCOL NROW NF NTYPE, name, marker 24    |
//! | 32–75   | column 1: marker 36, ICOL (36) IROW (40) NW (44), values at 48, 56, 64, marker (72) |
//! | 76–119  | column 2: ICOL at 80, values at 92, 100, 108              |
//! | 120–147 | end record: column 3, one double                          |
//!
//! The ASCII cases edit lines of `fixtures/op4/ha145b.op4`.

use asero_io::op4::{self, Encoding, Form, Location, Op4Error, Op4ErrorKind, Op4Matrix, Precision, WriteOptions};
use proptest::prelude::*;
use std::path::PathBuf;

fn small_binary() -> Vec<u8> {
    let a = Op4Matrix::real("A", 3, 2, Form::Rectangular, Precision::Double, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    let bytes = op4::write(&[a], &WriteOptions::new(Encoding::BinaryLittleEndian)).unwrap();
    assert_eq!(bytes.len(), 148, "the layout in the module doc");
    bytes
}

fn patch_i32(bytes: &mut [u8], at: usize, x: i32) {
    bytes[at..at + 4].copy_from_slice(&x.to_le_bytes());
}

fn ha145b_lines() -> Vec<String> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/op4/ha145b.op4");
    std::fs::read_to_string(p).unwrap().lines().map(str::to_string).collect()
}

/// Reads `bytes`, which must fail at `location` for matrix `matrix`, with a message
/// containing `fragment`; returns the error for further checks.
fn check(bytes: &[u8], location: Location, matrix: Option<&str>, fragment: &str) -> Op4Error {
    let e = op4::read(bytes).expect_err("a bad file must not read");
    assert_eq!(e.location, location, "{e}");
    assert_eq!(e.matrix.as_deref(), matrix, "{e}");
    let message = e.to_string();
    assert!(message.contains(fragment), "'{message}' lacks '{fragment}'");
    let place = match location {
        Location::Byte(b) => format!("byte {b}"),
        Location::Line(l) => format!("line {l}"),
        Location::Unknown => String::new(),
    };
    assert!(message.starts_with(&place), "'{message}' does not start with '{place}'");
    e
}

fn edited(line: usize, text: &str) -> Vec<u8> {
    let mut lines = ha145b_lines();
    lines[line - 1] = text.to_string();
    (lines.join("\n") + "\n").into_bytes()
}

#[test]
fn truncated_binary_record() {
    let bytes = small_binary();
    let e = check(&bytes[..140], Location::Byte(120), Some("A"), "the file ends early");
    assert!(matches!(e.kind, Op4ErrorKind::Truncated(_)));
    // Cut inside the header record: no matrix name known yet.
    check(&bytes[..20], Location::Byte(0), None, "the record claims 24 bytes");
    // Cut between records, before the end record.
    check(&bytes[..120], Location::Byte(120), Some("A"), "no end record (column 3)");
}

#[test]
fn truncated_ascii_file() {
    let mut lines = ha145b_lines();
    lines.truncate(30); // inside MHH, whose header is line 24
    let text = lines.join("\n");
    let e = check(text.as_bytes(), Location::Line(31), Some("MHH"), "no end record (column 11)");
    assert!(matches!(e.kind, Op4ErrorKind::Truncated(_)));
    // A column header promising more numbers than the file has (line 48: QHHL column 1).
    let mut lines = ha145b_lines();
    lines.truncate(50);
    check(lines.join("\n").as_bytes(), Location::Line(51), Some("QHHL"), "10 of 20 numbers");
}

#[test]
fn wrong_record_length() {
    let mut bytes = small_binary();
    patch_i32(&mut bytes, 72, 40); // closing marker of column 1
    let e = check(&bytes, Location::Byte(72), Some("A"), "opens with length 36 but closes with 40");
    assert!(matches!(e.kind, Op4ErrorKind::RecordLength(_)));
    // NW disagrees with the record's length.
    let mut bytes = small_binary();
    patch_i32(&mut bytes, 44, 4);
    check(&bytes, Location::Byte(32), Some("A"), "holds 24 bytes of data but NW = 4 words");
}

#[test]
fn column_past_the_matrix() {
    let mut bytes = small_binary();
    patch_i32(&mut bytes, 80, 5);
    let e = check(&bytes, Location::Byte(80), Some("A"), "column 5 is past the matrix (it has 2 columns)");
    assert_eq!(e.kind, Op4ErrorKind::ColumnOutOfRange { column: 5, ncols: 2 });
    // ASCII: line 20 is KHH's column-10 header.
    let e = check(&edited(20, "      12      10       1"), Location::Line(20), Some("KHH"), "column 12 is past");
    assert_eq!(e.kind, Op4ErrorKind::ColumnOutOfRange { column: 12, ncols: 10 });
}

#[test]
fn nan_entry() {
    let mut bytes = small_binary();
    bytes[56..64].copy_from_slice(&f64::NAN.to_le_bytes());
    let e = check(&bytes, Location::Byte(56), Some("A"), "entry (2, 1) is NaN, not a finite number");
    assert!(matches!(e.kind, Op4ErrorKind::NonFinite { row: 2, column: 1, .. }));
    // ASCII: line 26 holds MHH(1,1); Fortran prints a NaN as `NaN`.
    check(&edited(26, "             NaN"), Location::Line(26), Some("MHH"), "entry (1, 1) is NaN");
    check(&edited(26, "       -Infinity"), Location::Line(26), Some("MHH"), "entry (1, 1) is -inf");
}

#[test]
fn bad_header() {
    // Type 7 does not exist (line 1 is KHH's header).
    let e = check(
        &edited(1, "      10      10       6       7KHH     1P,5E16.9"),
        Location::Line(1),
        Some("KHH"),
        "bad matrix header: NTYPE = 7",
    );
    assert!(matches!(e.kind, Op4ErrorKind::BadHeader(_)));
    check(
        &edited(24, "      10      1O       6       2MHH     1P,5E16.9"),
        Location::Line(24),
        None,
        "expected NCOL NROW NF NTYPE",
    );
    check(
        &edited(47, "      70      10       2       4QHHL    1P,5X16.9"),
        Location::Line(47),
        None,
        "'1P,5X16.9' is not a Fortran Ew.d format",
    );
    // Binary: form 12 does not exist.
    let mut bytes = small_binary();
    patch_i32(&mut bytes, 12, 12);
    check(&bytes, Location::Byte(0), Some("A"), "NF = 12 is not a Nastran matrix form");
}

#[test]
fn other_bad_content() {
    // Rows past the matrix: column 1 of KHH from row 10 with 2 numbers.
    let e = check(
        &edited(2, "       1      10       2"),
        Location::Line(2),
        Some("KHH"),
        "2 entries from row 10 do not fit the matrix's 10 rows",
    );
    assert!(matches!(e.kind, Op4ErrorKind::RowOutOfRange { row: 10, len: 2, nrows: 10 }));
    // Text where a number belongs.
    check(&edited(3, " 1.336571171X+03"), Location::Line(3), Some("KHH"), "'1.336571171X+03' is not a number");
    // A short line.
    check(
        &edited(49, " 1.649469876E+00-9.973875097E-04"),
        Location::Line(49),
        Some("QHHL"),
        "expected 5 numbers of 16 characters",
    );
    // Columns out of order (line 4: KHH's column 2 becomes column 1 again).
    check(&edited(4, "       1       2       1"), Location::Line(4), Some("KHH"), "column 1 follows column 1");
    // An odd number of reals in a complex column (line 48: QHHL column 1).
    check(
        &edited(48, "       1       1      19"),
        Location::Line(48),
        Some("QHHL"),
        "not a whole number of complex entries",
    );
    // A string header whose length runs past the column's NW.
    let sparse = op4::write(
        &[Op4Matrix::real("S", 4, 1, Form::Rectangular, Precision::Double, vec![1.0, 0.0, 2.0, 3.0])],
        &WriteOptions::new(Encoding::Ascii).with_layout(op4::Layout::Sparse),
    )
    .unwrap();
    let text = String::from_utf8(sparse).unwrap().replace("       1       0       8", "       1       0       6");
    check(text.as_bytes(), Location::Line(5), Some("S"), "runs past the 3 words left of the column's NW = 6");
    // A header asking for more than the reader allocates.
    let mut bytes = small_binary();
    patch_i32(&mut bytes, 4, 1 << 20);
    patch_i32(&mut bytes, 8, 1 << 20);
    check(&bytes, Location::Byte(0), Some("A"), "more than this reader holds");
    // Binary files with 8-byte integers: a 48-byte header record.
    let mut bytes = vec![0u8; 56];
    patch_i32(&mut bytes, 0, 48);
    check(&bytes, Location::Byte(0), None, "8-byte integers");
}

#[test]
fn every_cut_of_a_binary_file_is_an_error_or_whole_matrices() {
    let one = small_binary();
    let mut two = one.clone();
    two.extend_from_slice(&one);
    for cut in 0..=two.len() {
        match op4::read(&two[..cut]) {
            Ok(ms) => {
                assert!(cut == 0 || cut == one.len() || cut == two.len(), "cut {cut} read as {} matrices", ms.len())
            }
            Err(e) => assert!(matches!(e.location, Location::Byte(b) if b as usize <= cut), "cut {cut}: {e}"),
        }
    }
}

#[test]
fn every_cut_of_an_ascii_file_reads_or_fails_without_panic() {
    let text = ha145b_lines()[..50].join("\n");
    for cut in (0..text.len()).filter(|&c| text.is_char_boundary(c)) {
        if let Err(e) = op4::read(&text.as_bytes()[..cut]) {
            assert!(matches!(e.location, Location::Line(_)), "{e}");
        }
    }
}

proptest! {
    /// Any byte changed after the first header: the reader returns, it never panics.
    #[test]
    fn corrupted_binary_never_panics(edits in prop::collection::vec((32usize..148, any::<u8>()), 1..6)) {
        let mut bytes = small_binary();
        for (at, b) in edits {
            bytes[at] = b;
        }
        let _ = op4::read(&bytes);
    }

    /// Any character of the ASCII file changed: the reader returns, it never panics.
    #[test]
    fn corrupted_ascii_never_panics(edits in prop::collection::vec((0usize..2000, prop::sample::select(b" 0123456789-+.EDN\n".to_vec())), 1..6)) {
        let mut bytes = ha145b_lines()[..60].join("\n").into_bytes();
        for (at, b) in edits {
            let at = at % bytes.len();
            bytes[at] = b;
        }
        let _ = op4::read(&bytes);
    }
}

/// A binary header record (little-endian) for an `ncols × nrows` matrix of `type_code`,
/// form rectangular, and its end record (`NCOL + 1`, one double): a whole matrix with no
/// stored column, `32 + 28 = 60` bytes.
fn empty_matrix(name: &[u8; 8], nrows: i32, ncols: i32, type_code: i32) -> Vec<u8> {
    let mut b = Vec::new();
    for x in [24, ncols, nrows, 2, type_code] {
        b.extend_from_slice(&x.to_le_bytes());
    }
    b.extend_from_slice(name);
    b.extend_from_slice(&24i32.to_le_bytes());
    for x in [20, ncols + 1, 1, 2] {
        b.extend_from_slice(&x.to_le_bytes());
    }
    b.extend_from_slice(&1.0f64.to_le_bytes());
    b.extend_from_slice(&20i32.to_le_bytes());
    b
}

/// Issue 14's 120-byte file: two complex double matrices of 11585 x 11585 (each just under
/// the per-matrix limit MAX_ENTRIES = 2^27, 2 GiB of values) without a stored column. The
/// reader held 2 GiB for it before; the file's size now bounds what it allocates, so the
/// first header fails, naming the limit and the constants that set it.
#[test]
fn a_small_file_cannot_claim_gigabytes() {
    let n = 11585;
    assert!(n * n <= op4::MAX_ENTRIES, "each matrix alone passes the per-matrix limit");
    let mut bytes = empty_matrix(b"QHHL    ", n as i32, n as i32, 4);
    bytes.extend(empty_matrix(b"QHHL2   ", n as i32, n as i32, 4));
    assert_eq!(bytes.len(), 120);
    let allowed = op4::FREE_ENTRIES + 120 * op4::ENTRIES_PER_BYTE;
    assert_eq!(op4::max_file_entries(120), allowed);
    let e = check(&bytes, Location::Byte(0), Some("QHHL"), "more than this reader gives a file of 120 bytes");
    assert_eq!(e.kind, Op4ErrorKind::FileTooLarge { entries: n * n, allowed, bytes: 120 });
    let message = e.to_string();
    for name in ["FREE_ENTRIES", "ENTRIES_PER_BYTE", "MAX_FILE_ENTRIES", &allowed.to_string()] {
        assert!(message.contains(name), "'{message}' names {name}");
    }
    // The same file as ASCII text is refused alike (a text's size is its length).
    let ascii = format!("{n:8}{n:8}       2       4QHHL    1P,3E23.16\n{:8}       1       2\n", n + 1);
    let e = op4::read(ascii.as_bytes()).expect_err("a short text claiming 2^27 entries");
    assert!(matches!(e.kind, Op4ErrorKind::FileTooLarge { .. }), "{e}");
}

/// The limit is for the whole file: matrices that each fit it may not add up past it,
/// and the error names the matrix that does.
#[test]
fn the_entry_limit_counts_every_matrix_of_the_file() {
    // 1448^2 = 2,096,704 entries each: two fit in FREE_ENTRIES (2^22 = 4,194,304) and the
    // 180 bytes of three matrices add 46,080, so the third passes the limit.
    let n: i32 = 1448;
    let mut bytes = empty_matrix(b"A       ", n, n, 2);
    bytes.extend(empty_matrix(b"B       ", n, n, 2));
    let two = op4::read(&bytes).expect("two matrices within the limit");
    assert_eq!(two.len(), 2);
    assert!(two[1].as_real().unwrap().iter().all(|&x| x == 0.0), "no stored column: zeros");
    bytes.extend(empty_matrix(b"C       ", n, n, 2));
    let e = check(&bytes, Location::Byte(120), Some("C"), "more than this reader gives a file of 180 bytes");
    assert_eq!(
        e.kind,
        Op4ErrorKind::FileTooLarge { entries: 3 * (n * n) as usize, allowed: op4::max_file_entries(180), bytes: 180 }
    );
    // The size-dependent part never passes the absolute limit.
    assert_eq!(op4::max_file_entries(usize::MAX), op4::MAX_FILE_ENTRIES);
}

/// ASCII integers are read as i64, so a text may hold i64::MIN, which has no absolute
/// value and no predecessor: the header's form (COSMIC's negated NF), a COSMIC column's
/// negative IROW and a BIGMAT string's L each overflowed (a panic in debug builds, a
/// wrapped value in release). Each is now an error naming the value. Found by review of
/// the fuzz targets' reach: libFuzzer does not guess 19-digit integers (the OUTPUT4
/// dictionary, fuzz/dicts/op4.dict, now gives it them).
#[test]
fn ascii_integers_at_i64_min_are_errors_not_overflows() {
    let e = check(
        b"1 1 -9223372036854775808 2 A\n2 1 1\n 1.0E+00\n",
        Location::Line(1),
        Some("A"),
        "NF = -9223372036854775808 is not a Nastran matrix form",
    );
    assert!(matches!(e.kind, Op4ErrorKind::BadHeader(_)));
    let e = check(b"1 1 2 2 A\n1 -9223372036854775808 1\n", Location::Line(2), Some("A"), "do not fit");
    assert_eq!(e.kind, Op4ErrorKind::RowOutOfRange { row: i64::MIN, len: 1, nrows: 1 });
    // NROW = -1: BIGMAT, whose string headers are `L IROW`.
    let e = check(
        b"1 -1 2 2 A\n1 0 4\n-9223372036854775808 1\n",
        Location::Line(3),
        Some("A"),
        "a string length L = -9223372036854775808 is negative",
    );
    assert!(matches!(e.kind, Op4ErrorKind::BadLength(_)));
}
