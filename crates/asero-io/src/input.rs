//! Reading input files safely: only regular files (a device such as `/dev/zero` would
//! never end, a FIFO could block for ever), at most a given number of bytes (read through
//! `Read::take`, so a file that grows meanwhile is still bounded), and as text only UTF-8,
//! a leading UTF-8 byte-order mark dropped ([`text_of`]). The CLI and the Python binding
//! read every model, fit, planform and OUTPUT4 file through [`read_bytes`]; each adds its
//! own limit and wording (the CLI names its constant in the message of a file too large).

use std::io::Read;
use std::path::{Path, PathBuf};

/// Why an input file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The operating system's error (a missing file, no permission).
    #[error("{}: cannot read: {error}", path.display())]
    Io {
        /// The path as given.
        path: PathBuf,
        /// The error (in the message, not a `source`: the message is the whole story).
        error: std::io::Error,
    },
    /// Not a regular file.
    #[error(
        "{}: is {kind} (after following links); inputs are read from regular files only (a device may never end, \
         a FIFO may block)",
        path.display()
    )]
    NotRegular {
        /// The path as given.
        path: PathBuf,
        /// What it is instead (`a directory`, `a device`, ...).
        kind: &'static str,
    },
    /// More bytes than the limit.
    #[error("{}: {what} is more than the limit of {limit} bytes for an input file", path.display())]
    TooLarge {
        /// The path as given.
        path: PathBuf,
        /// What was too large (`its size, N bytes,` or what was read).
        what: String,
        /// The limit in bytes.
        limit: u64,
    },
    /// Not UTF-8 text ([`text_of`]'s message).
    #[error("{}: cannot read: {message}", path.display())]
    Encoding {
        /// The path as given.
        path: PathBuf,
        /// What is wrong with the bytes.
        message: String,
    },
}

/// What a path that is not a regular file is, for the error.
fn kind(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

fn check_regular(path: &Path, meta: &std::fs::Metadata) -> Result<(), InputError> {
    if meta.is_file() { Ok(()) } else { Err(InputError::NotRegular { path: path.to_path_buf(), kind: kind(meta) }) }
}

/// Reads a regular file (checked on the resolved path before opening it, and again on the
/// file opened) of at most `limit` bytes; returns its bytes and the metadata of the file
/// read.
///
/// # Errors
/// [`InputError::Io`], [`InputError::NotRegular`] or [`InputError::TooLarge`], naming `path`.
pub fn read_bytes(path: &Path, limit: u64) -> Result<(Vec<u8>, std::fs::Metadata), InputError> {
    let io = |error| InputError::Io { path: path.to_path_buf(), error };
    let too_large = |what: String| InputError::TooLarge { path: path.to_path_buf(), what, limit };
    let meta = std::fs::metadata(path).map_err(io)?;
    check_regular(path, &meta)?;
    if meta.len() > limit {
        return Err(too_large(format!("its size, {} bytes,", meta.len())));
    }
    let file = std::fs::File::open(path).map_err(io)?;
    let meta = file.metadata().map_err(io)?;
    check_regular(path, &meta)?;
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len().min(limit)).unwrap_or(0));
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(too_large("what was read (it grew while being read)".into()));
    }
    Ok((bytes, meta))
}

/// [`read_bytes`] as UTF-8 text ([`text_of`]).
///
/// # Errors
/// [`read_bytes`]'s, or [`InputError::Encoding`].
pub fn read_text(path: &Path, limit: u64) -> Result<String, InputError> {
    let (bytes, _) = read_bytes(path, limit)?;
    text_of(bytes).map_err(|message| InputError::Encoding { path: path.to_path_buf(), message })
}

/// The byte-order marks of the encodings that are not UTF-8, longest first (the UTF-32
/// little-endian mark begins with the UTF-16 one).
const OTHER_MARKS: [(&[u8], &str); 4] = [
    (&[0xFF, 0xFE, 0x00, 0x00], "UTF-32 little-endian"),
    (&[0x00, 0x00, 0xFE, 0xFF], "UTF-32 big-endian"),
    (&[0xFF, 0xFE], "UTF-16 little-endian"),
    (&[0xFE, 0xFF], "UTF-16 big-endian"),
];

/// The UTF-8 text of a file's bytes, a leading UTF-8 byte-order mark (`EF BB BF`, which
/// Windows editors write and neither RON nor JSON accepts) dropped; the error (without the
/// file name) names a UTF-16 or UTF-32 byte-order mark, or the offset of the first byte
/// that is not UTF-8.
///
/// # Errors
/// The message above.
pub fn text_of(mut bytes: Vec<u8>) -> Result<String, String> {
    const UTF8_MARK: [u8; 3] = [0xEF, 0xBB, 0xBF];
    if let Some((mark, name)) = OTHER_MARKS.iter().find(|(m, _)| bytes.starts_with(m)) {
        let hex: Vec<String> = mark.iter().map(|b| format!("{b:02X}")).collect();
        return Err(format!(
            "the file is {name} text (it starts with the byte-order mark {}); asero reads UTF-8: save it as UTF-8 \
             (for example `iconv -f UTF-16 -t UTF-8`, or \"UTF-8\" in the editor's encoding menu)",
            hex.join(" ")
        ));
    }
    if bytes.starts_with(&UTF8_MARK) {
        bytes.drain(..UTF8_MARK.len());
    }
    String::from_utf8(bytes)
        .map_err(|e| format!("not UTF-8 text (invalid byte at offset {})", e.utf8_error().valid_up_to()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_byte_order_mark_is_dropped_and_utf16_refused() {
        assert_eq!(text_of(b"\xEF\xBB\xBF(a: 1)".to_vec()).unwrap(), "(a: 1)");
        assert!(text_of(vec![0xFF, 0xFE, b'(', 0]).unwrap_err().contains("UTF-16 little-endian"));
        assert!(text_of(vec![b'a', 0xC3]).unwrap_err().contains("offset 1"));
    }

    #[test]
    fn a_directory_and_a_missing_file_are_errors_naming_the_path() {
        let dir = std::env::temp_dir();
        assert!(matches!(read_bytes(&dir, 10), Err(InputError::NotRegular { kind: "a directory", .. })));
        let missing = dir.join("asero-io-no-such-file.ron");
        let e = read_text(&missing, 10).unwrap_err();
        assert!(e.to_string().starts_with(&format!("{}: cannot read", missing.display())), "{e}");
    }

    #[test]
    fn a_file_over_the_limit_is_refused() {
        // A unique file, removed when `file` is dropped (whether the test passes or not).
        let file = tempfile::NamedTempFile::new().unwrap();
        let p = file.path();
        std::fs::write(p, b"0123456789").unwrap();
        assert!(matches!(read_bytes(p, 9), Err(InputError::TooLarge { limit: 9, .. })));
        assert_eq!(read_text(p, 10).unwrap(), "0123456789");
    }
}
