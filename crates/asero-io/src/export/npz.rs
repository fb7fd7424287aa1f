//! NumPy `.npz` writer: a zip archive (PKWARE APPNOTE, method 0 "stored", no Zip64 entries)
//! of `.npy` files in format version 1.0 (NumPy NEP 1). The archive is written by the `zip`
//! crate into memory; the entries carry the fixed DOS date 1980-01-01 00:00, so the output is
//! reproducible.

use super::{ExportError, Var};
use std::io::{Cursor, Write as _};
use zip::write::{SimpleFileOptions, ZipWriter};
use zip::{CompressionMethod, DateTime};

/// The archive of every variable as `NAME.npy`.
///
/// [`ExportError::TooLarge`] when an entry is over 4 GiB (no Zip64 entries are written); the
/// writer goes to memory, so that is the only way it fails.
pub(crate) fn write(vars: &[Var]) -> Result<Vec<u8>, ExportError> {
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Stored)
        .last_modified_time(DateTime::DEFAULT)
        .large_file(false);
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    for var in vars {
        let name = format!("{}.npy", var.name());
        zip.start_file(name.as_str(), options).map_err(|_| too_large(&name))?;
        zip.write_all(&npy(var)).map_err(|_| too_large(&name))?;
    }
    let archive = zip.finish().map_err(|_| too_large("central directory"))?;
    Ok(archive.into_inner())
}

/// [`ExportError::TooLarge`] for `name` in the `npz` format.
fn too_large(name: &str) -> ExportError {
    ExportError::TooLarge { name: name.to_string(), format: "npz" }
}

/// One `.npy` file: magic, version 1.0, header dictionary, row-major little-endian data.
pub(crate) fn npy(var: &Var) -> Vec<u8> {
    let (descr, shape, data): (String, String, Vec<u8>) = match var {
        Var::Matrix { rows, cols, data, .. } => {
            ("<f8".into(), format!("({rows}, {cols})"), data.iter().flat_map(|v| v.to_le_bytes()).collect())
        }
        Var::Vector { data, .. } => {
            ("<f8".into(), format!("({},)", data.len()), data.iter().flat_map(|v| v.to_le_bytes()).collect())
        }
        Var::Scalar { value, .. } => ("<f8".into(), "()".into(), value.to_le_bytes().to_vec()),
        Var::Text { text, .. } => {
            let width = text.chars().count().max(1);
            (format!("<U{width}"), "()".into(), utf32(text, width))
        }
        Var::TextList { items, .. } => {
            let width = items.iter().map(|s| s.chars().count()).max().unwrap_or(0).max(1);
            let data = items.iter().flat_map(|s| utf32(s, width)).collect();
            (format!("<U{width}"), format!("({},)", items.len()), data)
        }
    };
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    // Magic (6) + version (2) + length (2) + header, padded with spaces and ended by a
    // newline to a multiple of 64 bytes (NumPy's own alignment).
    let total = (10 + header.len() + 1).next_multiple_of(64);
    while 10 + header.len() + 1 < total {
        header.push(' ');
    }
    header.push('\n');
    let mut out = Vec::with_capacity(total + data.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    // The header is short (names are fixed, shapes are a few numbers): it fits a u16.
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(&data);
    out
}

/// `s` as UTF-32LE code points, NUL-padded to `width` (NumPy's `'<U'` dtype).
fn utf32(s: &str, width: usize) -> Vec<u8> {
    let mut out: Vec<u8> = s.chars().flat_map(|c| u32::from(c).to_le_bytes()).collect();
    out.resize(4 * width, 0);
    out
}
