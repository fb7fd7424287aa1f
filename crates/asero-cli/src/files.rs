//! The CLI's file I/O: every read names the file in its error, every write is atomic
//! (a temporary file in the same folder, renamed into place), so a failure never leaves a
//! half-written output.
//!
//! Reads are bounded ([`read_bytes`]): only regular files are read (a device such as
//! `/dev/zero` would never end, a FIFO could block for ever), at most
//! [`MAX_INPUT_BYTES`] of them. Every file read is remembered, and a write to any of them —
//! the same path, or the same file through a symbolic or hard link — is refused
//! ([`refuse_input`]), so `asero fit M.ron --out M.ron` cannot replace its own model.

use crate::limits::{FILE, MAX_COLUMNS, MAX_INPUT_BYTES, MAX_MODES, MAX_TABLES};
use anyhow::{Context, Result, bail};
use asero_model::{Format, Model};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// An input file of this run: the path as given, its canonical form, its `(device, inode)`.
struct Input {
    path: PathBuf,
    canonical: Option<PathBuf>,
    id: Option<(u64, u64)>,
}

/// The files read so far.
static INPUTS: Mutex<Vec<Input>> = Mutex::new(Vec::new());

#[cfg(unix)]
fn file_id(meta: &std::fs::Metadata) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    Some((meta.dev(), meta.ino()))
}

#[cfg(not(unix))]
fn file_id(_: &std::fs::Metadata) -> Option<(u64, u64)> {
    None
}

fn too_large(path: &Path, what: &str) -> anyhow::Error {
    anyhow::anyhow!(
        "{}: {what} is more than the limit of {MAX_INPUT_BYTES} bytes (256 MiB) for an input file (MAX_INPUT_BYTES: \
         four times the largest real models; raise the constant in {FILE} for a larger file)",
        path.display()
    )
}

/// Reads an input file: a regular file (checked on the resolved path before opening it,
/// and again on the file opened) of at most [`MAX_INPUT_BYTES`] (read through
/// `Read::take`, so a file that grows meanwhile is still bounded). The file is remembered
/// as an input ([`refuse_input`]).
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    let (bytes, meta) = asero_io::input::read_bytes(path, MAX_INPUT_BYTES).map_err(|e| match e {
        asero_io::input::InputError::TooLarge { what, .. } => too_large(path, &what),
        e => anyhow::Error::new(e),
    })?;
    let input = Input { path: path.to_path_buf(), canonical: std::fs::canonicalize(path).ok(), id: file_id(&meta) };
    INPUTS.lock().unwrap_or_else(|e| e.into_inner()).push(input);
    Ok(bytes)
}

/// [`read_bytes`] as UTF-8 text, without a leading UTF-8 byte-order mark (`EF BB BF`, which
/// Windows editors write and neither RON nor JSON accepts). A file that starts with a
/// UTF-16 or UTF-32 byte-order mark is refused with an error that says so (`asero_io::input::text_of`).
pub fn read_text(path: &Path) -> Result<String> {
    asero_io::input::text_of(read_bytes(path)?).map_err(|e| anyhow::anyhow!("{}: cannot read: {e}", path.display()))
}

/// Refuses to write `out` when its folder does not exist or is not a folder
/// ([`check_folder`]), or when it is one of the files read so far: the same canonical
/// path, or, when it exists, the same `(device, inode)` (a hard or symbolic link to it).
/// Commands call it before their work, so that a long fit or build does not end in an
/// error that was known at the start.
pub fn refuse_input(out: &Path) -> Result<()> {
    check_folder(out)?;
    let id = std::fs::metadata(out).ok().as_ref().and_then(file_id);
    let canonical = canonical_target(out);
    let inputs = INPUTS.lock().unwrap_or_else(|e| e.into_inner());
    for input in inputs.iter() {
        let same_id = id.is_some() && id == input.id;
        let same_path = canonical.is_some() && canonical == input.canonical;
        if same_id || same_path {
            let how = if same_path { "" } else { " through a link" };
            bail!(
                "{}: is the input file {}{how}; refusing to overwrite an input: choose another output path",
                out.display(),
                input.path.display()
            );
        }
    }
    Ok(())
}

/// The canonical path of a file that may not exist yet: its folder's canonical path and
/// its name.
fn canonical_target(path: &Path) -> Option<PathBuf> {
    if let Ok(c) = std::fs::canonicalize(path) {
        return Some(c);
    }
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    Some(std::fs::canonicalize(dir).ok()?.join(path.file_name()?))
}

/// Reads and validates a model file; the format follows the extension. Its sizes are
/// checked against the limits of [`crate::limits`] ([`check_model_size`]).
pub fn read_model(path: &Path) -> Result<Model> {
    let format = Format::from_path(path).with_context(|| format!("{}", path.display()))?;
    let text = read_text(path)?;
    let model = Model::from_str_as(&text, format).with_context(|| format!("{}", path.display()))?;
    check_model_size(&model).with_context(|| format!("{}", path.display()))?;
    Ok(model)
}

/// The model's sizes against [`MAX_MODES`], [`MAX_COLUMNS`] and [`MAX_TABLES`], checked
/// before any work on it allocates by them.
pub fn check_model_size(model: &Model) -> Result<()> {
    let limit = |what: &str, n: usize, max: usize, name: &str, reason: &str| -> Result<()> {
        if n > max {
            bail!("{n} {what} is more than the limit of {max} ({name}: {reason}; raise the constant in {FILE})");
        }
        Ok(())
    };
    limit("modes", model.n_modes(), MAX_MODES, "MAX_MODES", "five times the largest real models")?;
    limit(
        "control and gust columns",
        model.n_controls() + model.n_gusts(),
        MAX_COLUMNS,
        "MAX_COLUMNS",
        "real models have up to about 20 surfaces and a few gusts",
    )?;
    limit("aerodynamic tables", model.aero.tables.len(), MAX_TABLES, "MAX_TABLES", "real tabulations have 6-30 k")
}

/// Writes a model file in the format of the extension.
pub fn write_model(path: &Path, model: &Model) -> Result<()> {
    let format = Format::from_path(path).with_context(|| format!("{}", path.display()))?;
    write_atomic(path, model.to_string_as(format).as_bytes())
}

/// The folder `path` is to be written in exists and is a folder; the error names `path`
/// as given (never a temporary file) and the folder.
pub fn check_folder(path: &Path) -> Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    match std::fs::metadata(dir) {
        Ok(meta) if !meta.is_dir() => {
            bail!("{}: cannot write: {} is not a folder", path.display(), dir.display())
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            bail!("{}: cannot write: the folder {} does not exist (create it first)", path.display(), dir.display())
        }
        _ => Ok(()),
    }
}

/// Writes `bytes` to `path` through a temporary file and a rename; refused when `path` is
/// an input of this run or its folder is missing ([`refuse_input`]). Errors name `path`,
/// never the temporary file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    refuse_input(path)?;
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().with_context(|| format!("{}: not a file name", path.display()))?;
    let tmp = dir.join(format!(".{}.tmp{}", name.to_string_lossy(), std::process::id()));
    let cannot = |e: std::io::Error| anyhow::Error::new(e).context(format!("{}: cannot write", path.display()));
    std::fs::write(&tmp, bytes).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        cannot(e)
    })?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        cannot(e)
    })
}

/// The line that says a command wrote a file: `<what> written to <path>` (`model written
/// to fit.ron`). Every command that writes a file prints it once per file, on stdout after
/// its text report (as `plots written: …` and `import-op4`'s `model written to …`); with
/// `--json` stdout holds the JSON alone.
pub fn written(what: &str, path: &Path) -> String {
    format!("{what} written to {}", path.display())
}

/// Prints [`written`] on stdout.
pub fn announce(what: &str, path: &Path) -> std::io::Result<()> {
    crate::terminal::outln(&written(what, path))
}
