//! The binary (Fortran unformatted sequential) OUTPUT4 encoding.
//!
//! Every record is framed by its length in bytes, a 4-byte integer before and after it.
//! The header record holds `NCOL NROW NF NTYPE` (four 4-byte integers) and the 8-byte
//! name; each column record holds `ICOL IROW NW` and `NW` 4-byte words of data (a double
//! is two words); the end record has `ICOL = NCOL + 1`. The byte order is the one in which
//! the first record marker reads 24. String columns (`IROW = 0`) hold, per string, the
//! one-word header `IS = IROW + 65536 L` (or, `BIGMAT`, the two words `L IROW`) and
//! `L − 1` words of values.

use super::{
    Builder, Encoding, EntryBudget, Layout, Location, Op4Error, Op4ErrorKind, Op4Matrix, Precision, RawHeader,
    WriteOptions, column_plans, effective_layout, words_per_real,
};

/// Byte order of a binary file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Endian {
    Little,
    Big,
}

/// The encoding whose first record marker reads 24 (the header record), if either does.
pub(super) fn detect(bytes: &[u8]) -> Option<Encoding> {
    let first: [u8; 4] = bytes.get(..4)?.try_into().ok()?;
    if i32::from_le_bytes(first) == 24 {
        Some(Encoding::BinaryLittleEndian)
    } else if i32::from_be_bytes(first) == 24 {
        Some(Encoding::BinaryBigEndian)
    } else {
        None
    }
}

/// Whether the file starts like a binary OUTPUT4 file with 8-byte integers (header record
/// of 48 bytes), which this reader does not read.
pub(super) fn is_64_bit(bytes: &[u8]) -> bool {
    bytes
        .get(..4)
        .and_then(|b| <[u8; 4]>::try_from(b).ok())
        .is_some_and(|b| i32::from_le_bytes(b) == 48 || i32::from_be_bytes(b) == 48)
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
    endian: Endian,
    budget: EntryBudget,
}

/// One record: where it starts (its leading marker) and its payload.
struct Record<'a> {
    start: usize,
    payload_start: usize,
    payload: &'a [u8],
}

impl<'a> Reader<'a> {
    fn i32_at(&self, b: &[u8], at: usize) -> i32 {
        let w: [u8; 4] = b[at..at + 4].try_into().expect("4 bytes");
        match self.endian {
            Endian::Little => i32::from_le_bytes(w),
            Endian::Big => i32::from_be_bytes(w),
        }
    }

    fn f32_at(&self, b: &[u8], at: usize) -> f32 {
        let w: [u8; 4] = b[at..at + 4].try_into().expect("4 bytes");
        match self.endian {
            Endian::Little => f32::from_le_bytes(w),
            Endian::Big => f32::from_be_bytes(w),
        }
    }

    fn f64_at(&self, b: &[u8], at: usize) -> f64 {
        let w: [u8; 8] = b[at..at + 8].try_into().expect("8 bytes");
        match self.endian {
            Endian::Little => f64::from_le_bytes(w),
            Endian::Big => f64::from_be_bytes(w),
        }
    }

    fn record(&mut self, matrix: Option<&str>) -> Result<Record<'a>, Op4Error> {
        let start = self.pos;
        let left = self.bytes.len() - start;
        let err = |at: usize, kind| Op4Error::new(Location::Byte(at as u64), matrix, kind);
        if left < 4 {
            return Err(err(start, Op4ErrorKind::Truncated(format!("a record marker needs 4 bytes, {left} remain"))));
        }
        let len = self.i32_at(self.bytes, start);
        if len < 0 {
            return Err(err(
                start,
                Op4ErrorKind::Unsupported(format!("negative record marker {len} (a record split into subrecords)")),
            ));
        }
        let len = len as usize;
        if left - 4 < len.saturating_add(4) {
            return Err(err(
                start,
                Op4ErrorKind::Truncated(format!(
                    "the record claims {len} bytes and its closing marker, {} bytes remain",
                    left - 4
                )),
            ));
        }
        let trailer = self.i32_at(self.bytes, start + 4 + len);
        if trailer as i64 != len as i64 {
            return Err(err(
                start + 4 + len,
                Op4ErrorKind::RecordLength(format!(
                    "the record at byte {start} opens with length {len} but closes with {trailer}"
                )),
            ));
        }
        self.pos = start + 8 + len;
        Ok(Record { start, payload_start: start + 4, payload: &self.bytes[start + 4..start + 4 + len] })
    }

    /// Reads `reals` numbers from `payload[at..]` into the builder.
    fn values(
        &self,
        b: &mut Builder,
        rec: &Record<'_>,
        at: usize,
        col: usize,
        row: usize,
        reals: usize,
    ) -> Result<(), Op4Error> {
        let size = 4 * words_per_real(b.precision);
        for k in 0..reals {
            let p = at + k * size;
            let x = match b.precision {
                Precision::Single => self.f32_at(rec.payload, p) as f64,
                Precision::Double => self.f64_at(rec.payload, p),
            };
            b.put(col, row, k, x, Location::Byte((rec.payload_start + p) as u64))?;
        }
        Ok(())
    }

    fn matrix(&mut self) -> Result<Op4Matrix, Op4Error> {
        let h = self.record(None)?;
        if h.payload.len() != 24 {
            let kind = if h.payload.len() == 48 {
                Op4ErrorKind::Unsupported("a header record of 48 bytes: a file with 8-byte integers".into())
            } else {
                Op4ErrorKind::RecordLength(format!(
                    "a matrix header record holds 24 bytes, this one {}",
                    h.payload.len()
                ))
            };
            return Err(Op4Error::new(Location::Byte(h.start as u64), None, kind));
        }
        let name_bytes = &h.payload[16..24];
        let name = if name_bytes.iter().all(|&c| c == 0 || c.is_ascii_graphic() || c == b' ') {
            String::from_utf8_lossy(name_bytes).to_string()
        } else {
            return Err(Op4Error::new(
                Location::Byte(h.payload_start as u64 + 16),
                None,
                Op4ErrorKind::BadHeader(format!("the name bytes {name_bytes:?} are not printable ASCII")),
            ));
        };
        let raw = RawHeader {
            ncols: self.i32_at(h.payload, 0) as i64,
            nrows: self.i32_at(h.payload, 4) as i64,
            form: self.i32_at(h.payload, 8) as i64,
            type_code: self.i32_at(h.payload, 12) as i64,
            name,
        };
        let mut b = Builder::new(raw, Location::Byte(h.start as u64), &mut self.budget)?;
        let mut previous = 0;
        loop {
            if self.pos >= self.bytes.len() {
                return Err(b.err(
                    Location::Byte(self.pos as u64),
                    Op4ErrorKind::Truncated(format!("no end record (column {}) after the last column", b.ncols + 1)),
                ));
            }
            let rec = self.record(Some(&b.name))?;
            let at = |p: usize| Location::Byte((rec.payload_start + p) as u64);
            if rec.payload.len() < 12 {
                return Err(b.err(
                    Location::Byte(rec.start as u64),
                    Op4ErrorKind::RecordLength(format!(
                        "a column record holds at least ICOL IROW NW (12 bytes), this one {}",
                        rec.payload.len()
                    )),
                ));
            }
            let (icol, irow, nw) = (
                self.i32_at(rec.payload, 0) as i64,
                self.i32_at(rec.payload, 4) as i64,
                self.i32_at(rec.payload, 8) as i64,
            );
            let col = b.check_column(icol, previous, false, at(0))?;
            if nw < 0 || 12 + 4 * nw as u64 != rec.payload.len() as u64 {
                return Err(b.err(
                    Location::Byte(rec.start as u64),
                    Op4ErrorKind::RecordLength(format!(
                        "the record holds {} bytes of data but NW = {nw} words",
                        rec.payload.len() - 12
                    )),
                ));
            }
            if col == b.ncols + 1 {
                return Ok(b.finish());
            }
            if irow > 0 {
                let reals = b.reals_in_words(nw, at(8))?;
                let row = b.check_rows(irow, b.entries(reals), at(4))?;
                self.values(&mut b, &rec, 12, col, row, reals)?;
            } else if irow == 0 {
                let header = if b.bigmat { 8 } else { 4 };
                let mut p = 12;
                while p < rec.payload.len() {
                    if p + header > rec.payload.len() {
                        return Err(
                            b.err(at(p), Op4ErrorKind::BadLength("a string header runs past the record".into()))
                        );
                    }
                    let (l_field, row) = if b.bigmat {
                        (self.i32_at(rec.payload, p) as i64, self.i32_at(rec.payload, p + 4) as i64)
                    } else {
                        let is = self.i32_at(rec.payload, p) as i64;
                        (is.div_euclid(65536), is.rem_euclid(65536))
                    };
                    let words = l_field - 1;
                    let reals = b.reals_in_words(words, at(p))?;
                    let end = p + header + 4 * words as usize;
                    if end > rec.payload.len() {
                        return Err(b.err(
                            at(p),
                            Op4ErrorKind::BadLength(format!(
                                "a string of {words} words runs past the end of its record"
                            )),
                        ));
                    }
                    let row = b.check_rows(row, b.entries(reals), at(p))?;
                    self.values(&mut b, &rec, p + header, col, row, reals)?;
                    p = end;
                }
            } else {
                return Err(b.err(
                    at(4),
                    Op4ErrorKind::BadHeader(format!("IROW = {irow} is negative in a binary column record")),
                ));
            }
            previous = col;
        }
    }
}

pub(super) fn read(bytes: &[u8], endian: Endian) -> Result<Vec<Op4Matrix>, Op4Error> {
    let mut r = Reader { bytes, pos: 0, endian, budget: EntryBudget::new(bytes.len()) };
    let mut out = Vec::new();
    while r.pos < bytes.len() {
        out.push(r.matrix()?);
    }
    Ok(out)
}

struct Out {
    bytes: Vec<u8>,
    endian: Endian,
}

impl Out {
    fn i32(&mut self, x: i32) {
        self.bytes.extend_from_slice(&match self.endian {
            Endian::Little => x.to_le_bytes(),
            Endian::Big => x.to_be_bytes(),
        });
    }

    fn real(&mut self, x: f64, precision: Precision) {
        match (precision, self.endian) {
            (Precision::Single, Endian::Little) => self.bytes.extend_from_slice(&(x as f32).to_le_bytes()),
            (Precision::Single, Endian::Big) => self.bytes.extend_from_slice(&(x as f32).to_be_bytes()),
            (Precision::Double, Endian::Little) => self.bytes.extend_from_slice(&x.to_le_bytes()),
            (Precision::Double, Endian::Big) => self.bytes.extend_from_slice(&x.to_be_bytes()),
        }
    }

    /// A column record `ICOL IROW NW data`, with its markers.
    fn column(&mut self, col: usize, irow: i32, nw: usize, data: impl FnOnce(&mut Out)) {
        let len = (12 + 4 * nw) as i32;
        self.i32(len);
        let start = self.bytes.len();
        self.i32(col as i32);
        self.i32(irow);
        self.i32(nw as i32);
        data(self);
        debug_assert_eq!(self.bytes.len() - start, len as usize, "record length agrees with NW");
        self.i32(len);
    }
}

pub(super) fn write(matrices: &[Op4Matrix], options: &WriteOptions, endian: Endian) -> Vec<u8> {
    let mut out = Out { bytes: Vec::new(), endian };
    for m in matrices {
        let layout = effective_layout(m, options.layout);
        let nrows = if layout == Layout::SparseBigmat { -(m.nrows as i32) } else { m.nrows as i32 };
        out.i32(24);
        out.i32(m.ncols as i32);
        out.i32(nrows);
        out.i32(m.form.code());
        out.i32(m.type_code());
        out.bytes.extend_from_slice(format!("{:<8}", m.name).as_bytes());
        out.i32(24);
        let wpr = words_per_real(m.precision);
        for plan in column_plans(m, layout) {
            match layout {
                Layout::Dense => {
                    let (s, reals) = &plan.strings[0];
                    out.column(plan.col, *s as i32 + 1, reals.len() * wpr, |o| {
                        reals.iter().for_each(|&x| o.real(x, m.precision))
                    });
                }
                Layout::Sparse | Layout::SparseBigmat => {
                    let bigmat = layout == Layout::SparseBigmat;
                    let header_words = if bigmat { 2 } else { 1 };
                    let nw = plan.strings.iter().map(|(_, r)| header_words + r.len() * wpr).sum();
                    out.column(plan.col, 0, nw, |o| {
                        for (s, reals) in &plan.strings {
                            let l_field = (reals.len() * wpr + 1) as i32;
                            if bigmat {
                                o.i32(l_field);
                                o.i32(*s as i32 + 1);
                            } else {
                                o.i32(*s as i32 + 1 + 65536 * l_field);
                            }
                            reals.iter().for_each(|&x| o.real(x, m.precision));
                        }
                    });
                }
            }
        }
        out.column(m.ncols + 1, 1, wpr, |o| o.real(1.0, m.precision));
    }
    out.bytes
}
