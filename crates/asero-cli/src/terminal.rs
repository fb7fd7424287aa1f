//! The one way the CLI writes to its terminal: reports on stdout, warnings, notes and errors
//! on stderr. Each function returns the `io::Error` of a failed write instead of panicking
//! as `println!` and `eprintln!` do, so a closed pipe (`asero check MODEL | head -1`) becomes
//! an error that `main` turns into [`CLOSED_PIPE_STATUS`], quietly.
//!
//! Each write is flushed at once: stdout is line-buffered, and a failure left in its buffer
//! would otherwise be lost at exit instead of ending the command.

use std::io::{self, Write};

/// The exit status of a command whose stdout or stderr was closed: `128 + 13`, what a shell
/// reports for a process killed by `SIGPIPE` (Rust ignores the signal, so the write fails
/// with `BrokenPipe` instead and the CLI ends as if killed).
pub const CLOSED_PIPE_STATUS: u8 = 141;

/// Writes `text` to stdout (`print!`).
pub fn out(text: &str) -> io::Result<()> {
    out_bytes(text.as_bytes())
}

/// Writes `text` and a newline to stdout (`println!`).
pub fn outln(text: &str) -> io::Result<()> {
    write_all(&mut io::stdout().lock(), &[text.as_bytes(), b"\n"])
}

/// Writes raw bytes to stdout (`asero ss` without `--out`).
pub fn out_bytes(bytes: &[u8]) -> io::Result<()> {
    write_all(&mut io::stdout().lock(), &[bytes])
}

/// Writes `text` and a newline to stderr (`eprintln!`): warnings, notes, progress lines,
/// errors.
pub fn errln(text: &str) -> io::Result<()> {
    write_all(&mut io::stderr().lock(), &[text.as_bytes(), b"\n"])
}

fn write_all(w: &mut impl Write, parts: &[&[u8]]) -> io::Result<()> {
    for p in parts {
        w.write_all(p)?;
    }
    w.flush()
}

/// Whether an error is, anywhere in its chain, a write to a closed pipe.
pub fn is_closed_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| c.downcast_ref::<io::Error>().is_some_and(|io| io.kind() == io::ErrorKind::BrokenPipe))
}
