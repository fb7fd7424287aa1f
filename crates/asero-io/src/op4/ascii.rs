//! The ASCII (formatted) OUTPUT4 encoding.
//!
//! ```text
//!       10      10       6       2KHH     1P,5E16.9          header: NCOL NROW NF NTYPE (4I8) NAME (A8) FORMAT
//!        1       1       1                                   column: ICOL IROW NW (3I8)
//!  1.336571171E+03                                           NW numbers, FORMAT per line
//!       11       1       1                                   end record: NCOL+1
//!  1.050931931E+01
//! ```
//!
//! In the dense form `NW` counts the numbers printed (a complex entry is two). In the
//! string form the column header has `IROW = 0`, `NW` counts single-precision words (a
//! double is two) including the string headers, and each string starts on its own line
//! with its header, `IS` (one integer) or, for `BIGMAT`, `L IROW` (two integers), its
//! values on the lines after it. A negative `IROW` (COSMIC NASTRAN's sparse ASCII) is a
//! string of `NW` numbers from row `−IROW`, and a column may then have several records.

use super::fortran::{format_e, parse_int, parse_real};
use super::{
    AsciiDigits, Builder, EntryBudget, Layout, Location, Op4Error, Op4ErrorKind, Op4Matrix, Precision, RawHeader,
    WriteOptions, column_plans, effective_layout, words_per_real,
};
use std::fmt::Write;

/// The lines of a text, one at a time (no list of them is made: a text of many short lines
/// costs no more memory than its own).
struct Lines<'a> {
    lines: std::iter::Peekable<std::str::Split<'a, char>>,
    /// Lines taken so far.
    taken: usize,
}

impl<'a> Lines<'a> {
    fn new(text: &'a str) -> Lines<'a> {
        Lines { lines: text.split('\n').peekable(), taken: 0 }
    }

    /// The next line (without its `\r\n` or `\n`) and its 1-based number.
    fn next(&mut self) -> Option<(usize, &'a str)> {
        let l = self.lines.next()?;
        self.taken += 1;
        Some((self.taken, l.strip_suffix('\r').unwrap_or(l)))
    }

    /// The number the next line would have (for errors at the end of the file).
    fn next_number(&self) -> usize {
        self.taken + 1
    }

    /// Skips blank lines; whether a non-blank line remains.
    fn skip_blank(&mut self) -> bool {
        while let Some(l) = self.lines.peek() {
            if !l.trim().is_empty() {
                return true;
            }
            self.next();
        }
        false
    }
}

/// The number format of a matrix: numbers per line and field width.
#[derive(Clone, Copy)]
struct NumberFormat {
    per_line: usize,
    width: usize,
}

/// Parses `1P,5E16.9`, `1P,3E23.16`, `5E16.9`, `(1P,3D23.16)`.
fn parse_format(s: &str) -> Option<NumberFormat> {
    let s = s.trim().trim_start_matches('(').trim_end_matches(')').to_ascii_uppercase();
    let s = s.strip_prefix("1P").map(|r| r.trim_start_matches(',')).unwrap_or(&s);
    let p = s.find(['E', 'D'])?;
    let per_line = if p == 0 { 1 } else { s[..p].trim().parse().ok()? };
    let rest = &s[p + 1..];
    let width: usize = rest.split('.').next()?.trim().parse().ok()?;
    if let Some(d) = rest.split('.').nth(1) {
        d.trim().parse::<usize>().ok()?;
    }
    (per_line >= 1 && (1..=100).contains(&width)).then_some(NumberFormat { per_line, width })
}

fn parse_header(line: &str, ln: usize) -> Result<(RawHeader, NumberFormat), Op4Error> {
    let bad = |reason: String| Op4Error::new(Location::Line(ln), None, Op4ErrorKind::BadHeader(reason));
    let field = |a: usize, b: usize| line.get(a..b.min(line.len())).unwrap_or("");
    let fixed = (0..4).map(|i| parse_int(field(8 * i, 8 * i + 8))).collect::<Option<Vec<i64>>>();
    let (ints, name, format) = match fixed {
        Some(ints) if line.len() > 32 => (ints, field(32, 40).to_string(), field(40, line.len()).to_string()),
        _ => {
            // Free-format fallback: `NCOL NROW NF NTYPE NAME [FORMAT]` separated by blanks.
            let t: Vec<&str> = line.split_whitespace().collect();
            let ints = t.iter().take(4).map(|s| parse_int(s)).collect::<Option<Vec<i64>>>();
            match ints {
                Some(ints) if t.len() >= 5 => (ints, t[4].to_string(), t.get(5).copied().unwrap_or("").to_string()),
                _ => {
                    return Err(bad(format!(
                        "expected NCOL NROW NF NTYPE as four 8-character integers and a name, found '{}'",
                        line.trim_end()
                    )));
                }
            }
        }
    };
    if !name.is_ascii() || name.chars().any(|c| c.is_ascii_control()) {
        return Err(bad(format!("the name '{name}' is not printable ASCII")));
    }
    let format = if format.trim().is_empty() {
        NumberFormat { per_line: 5, width: 16 }
    } else {
        parse_format(&format)
            .ok_or_else(|| bad(format!("the number format '{}' is not a Fortran Ew.d format", format.trim())))?
    };
    Ok((RawHeader { ncols: ints[0], nrows: ints[1], form: ints[2], type_code: ints[3], name }, format))
}

/// Integers of a line (a column or string header): blank-separated, or in 8-character
/// fields when numbers touch.
fn parse_ints(line: &str, n: usize) -> Option<Vec<i64>> {
    let t: Vec<&str> = line.split_whitespace().collect();
    if t.len() == n {
        return t.iter().map(|s| parse_int(s)).collect();
    }
    (0..n).map(|i| line.get(8 * i..8 * i + 8).and_then(parse_int)).collect()
}

/// Reads `count` numbers from the lines after the current one, `per_line` per line, and
/// gives each (index, value, line) to `put`.
fn read_values(
    lines: &mut Lines<'_>,
    b: &mut Builder,
    count: usize,
    fmt: NumberFormat,
    mut put: impl FnMut(&mut Builder, usize, f64, Location) -> Result<(), Op4Error>,
) -> Result<(), Op4Error> {
    let mut k = 0;
    while k < count {
        let Some((ln, line)) = lines.next() else {
            return Err(b.err(
                Location::Line(lines.next_number()),
                Op4ErrorKind::Truncated(format!("{} of {count} numbers of a column are missing", count - k)),
            ));
        };
        let n = fmt.per_line.min(count - k);
        for f in 0..n {
            let (a, e) = (f * fmt.width, (f + 1) * fmt.width);
            let Some(text) = line.get(a..e) else {
                return Err(b.err(
                    Location::Line(ln),
                    Op4ErrorKind::Truncated(format!(
                        "expected {n} numbers of {} characters, the line has {} characters",
                        fmt.width,
                        line.len()
                    )),
                ));
            };
            let x = parse_real(text)
                .ok_or_else(|| b.err(Location::Line(ln), Op4ErrorKind::BadNumber(text.trim().into())))?;
            put(b, k, x, Location::Line(ln))?;
            k += 1;
        }
    }
    Ok(())
}

fn read_matrix(lines: &mut Lines<'_>, b: &mut Builder, fmt: NumberFormat) -> Result<(), Op4Error> {
    let mut previous = 0;
    loop {
        let Some((ln, line)) = lines.next() else {
            return Err(b.err(
                Location::Line(lines.next_number()),
                Op4ErrorKind::Truncated(format!("no end record (column {}) after the last column", b.ncols + 1)),
            ));
        };
        let at = Location::Line(ln);
        let ints = parse_ints(line, 3).ok_or_else(|| {
            b.err(
                at,
                Op4ErrorKind::BadHeader(format!("expected a column header ICOL IROW NW, found '{}'", line.trim_end())),
            )
        })?;
        let (icol, irow, nw) = (ints[0], ints[1], ints[2]);
        let col = b.check_column(icol, previous, irow < 0, at)?;
        if nw < 0 {
            return Err(b.err(at, Op4ErrorKind::BadLength(format!("NW = {nw} is negative"))));
        }
        let nw = nw as usize;
        if col == b.ncols + 1 {
            // The end record: its values (one dummy number) are skipped.
            let mut skipped = 0;
            while skipped < nw {
                if lines.next().is_none() {
                    break;
                }
                skipped += fmt.per_line;
            }
            return Ok(());
        }
        if irow != 0 {
            // Dense (or COSMIC's string record): NW numbers from row |IROW|.
            if b.complex && nw % 2 != 0 {
                return Err(b.err(
                    at,
                    Op4ErrorKind::BadLength(format!("NW = {nw} numbers is not a whole number of complex entries")),
                ));
            }
            // IROW = i64::MIN has no absolute value: no row of any matrix.
            let first = irow.checked_abs().ok_or_else(|| {
                b.err(at, Op4ErrorKind::RowOutOfRange { row: irow, len: b.entries(nw), nrows: b.nrows })
            })?;
            let row = b.check_rows(first, b.entries(nw), at)?;
            read_values(lines, b, nw, fmt, |b, k, x, at| b.put(col, row, k, x, at))?;
        } else {
            let header_words = if b.bigmat { 2 } else { 1 };
            let mut left = nw;
            while left > 0 {
                let Some((ln, line)) = lines.next() else {
                    return Err(b.err(
                        Location::Line(lines.next_number()),
                        Op4ErrorKind::Truncated(format!("column {col} ends inside its strings")),
                    ));
                };
                let at = Location::Line(ln);
                let (l_field, row) = if b.bigmat {
                    let v = parse_ints(line, 2).ok_or_else(|| {
                        b.err(
                            at,
                            Op4ErrorKind::BadHeader(format!(
                                "expected a BIGMAT string header L IROW, found '{}'",
                                line.trim_end()
                            )),
                        )
                    })?;
                    (v[0], v[1])
                } else {
                    let v = parse_ints(line, 1).ok_or_else(|| {
                        b.err(
                            at,
                            Op4ErrorKind::BadHeader(format!(
                                "expected a string header IS, found '{}'",
                                line.trim_end()
                            )),
                        )
                    })?;
                    (v[0].div_euclid(65536), v[0].rem_euclid(65536))
                };
                // A BIGMAT L is any integer of the line: L - 1 may overflow (L = i64::MIN).
                let words = l_field.checked_sub(1).ok_or_else(|| {
                    b.err(at, Op4ErrorKind::BadLength(format!("a string length L = {l_field} is negative")))
                })?;
                let reals = b.reals_in_words(words, at)?;
                let consumed = words as usize + header_words;
                if consumed > left {
                    return Err(b.err(
                        at,
                        Op4ErrorKind::BadLength(format!(
                            "a string of {consumed} words (header included) runs past the {left} words left of the column's NW = {nw}"
                        )),
                    ));
                }
                let row = b.check_rows(row, b.entries(reals), at)?;
                read_values(lines, b, reals, fmt, |b, k, x, at| b.put(col, row, k, x, at))?;
                left -= consumed;
            }
        }
        previous = col;
    }
}

pub(super) fn read(text: &str) -> Result<Vec<Op4Matrix>, Op4Error> {
    let mut lines = Lines::new(text);
    let mut budget = EntryBudget::new(text.len());
    let mut out = Vec::new();
    while lines.skip_blank() {
        let (ln, line) = lines.next().expect("skip_blank saw a line");
        let (raw, fmt) = parse_header(line, ln)?;
        let mut b = Builder::new(raw, Location::Line(ln), &mut budget)?;
        read_matrix(&mut lines, &mut b, fmt)?;
        out.push(b.finish());
    }
    Ok(out)
}

fn write_values(out: &mut String, reals: &[f64], per_line: usize, width: usize, digits: usize) {
    for chunk in reals.chunks(per_line) {
        for &x in chunk {
            out.push_str(&format_e(x, width, digits));
        }
        out.push('\n');
    }
}

pub(super) fn write(matrices: &[Op4Matrix], options: &WriteOptions) -> String {
    let mut out = String::new();
    for m in matrices {
        let layout = effective_layout(m, options.layout);
        let (per_line, width, digits, format) = match (m.precision, options.digits) {
            (Precision::Double, AsciiDigits::RoundTrip) => (3, 23, 16, "1P,3E23.16"),
            _ => (5, 16, 9, "1P,5E16.9"),
        };
        let nrows = if layout == Layout::SparseBigmat { -(m.nrows as i64) } else { m.nrows as i64 };
        writeln!(out, "{:8}{:8}{:8}{:8}{:<8}{format}", m.ncols, nrows, m.form.code(), m.type_code(), m.name)
            .expect("writing to a String");
        let wpr = words_per_real(m.precision);
        for plan in column_plans(m, layout) {
            match layout {
                Layout::Dense => {
                    let (s, reals) = &plan.strings[0];
                    writeln!(out, "{:8}{:8}{:8}", plan.col, s + 1, reals.len()).expect("writing to a String");
                    write_values(&mut out, reals, per_line, width, digits);
                }
                Layout::Sparse | Layout::SparseBigmat => {
                    let bigmat = layout == Layout::SparseBigmat;
                    let header_words = if bigmat { 2 } else { 1 };
                    let nw: usize = plan.strings.iter().map(|(_, r)| header_words + r.len() * wpr).sum();
                    writeln!(out, "{:8}{:8}{:8}", plan.col, 0, nw).expect("writing to a String");
                    for (s, reals) in &plan.strings {
                        let l_field = reals.len() * wpr + 1;
                        if bigmat {
                            writeln!(out, "{:8}{:8}", l_field, s + 1).expect("writing to a String");
                        } else {
                            writeln!(out, "{:12}", (s + 1) + 65536 * l_field).expect("writing to a String");
                        }
                        write_values(&mut out, reals, per_line, width, digits);
                    }
                }
            }
        }
        writeln!(out, "{:8}{:8}{:8}", m.ncols + 1, 1, 1).expect("writing to a String");
        write_values(&mut out, &[1.0], per_line, width, digits);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats() {
        let f = parse_format("1P,5E16.9").unwrap();
        assert_eq!((f.per_line, f.width), (5, 16));
        let f = parse_format("1P,3E23.16").unwrap();
        assert_eq!((f.per_line, f.width), (3, 23));
        let f = parse_format("(1P,3D25.17)").unwrap();
        assert_eq!((f.per_line, f.width), (3, 25));
        assert!(parse_format("1P,5X16.9").is_none());
        assert!(parse_format("1P,0E16.9").is_none());
    }
}
