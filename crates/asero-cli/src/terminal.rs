//! The one way the CLI writes to its terminal: reports on stdout, warnings, notes and errors
//! on stderr. Each function returns the `io::Error` of a failed write instead of panicking
//! as `println!` and `eprintln!` do, so a closed pipe (`asero check MODEL | head -1`) becomes
//! an error that `main` turns into [`CLOSED_PIPE_STATUS`], quietly.
//!
//! Each write is flushed at once: stdout is line-buffered, and a failure left in its buffer
//! would otherwise be lost at exit instead of ending the command.
//!
//! Work that runs in parallel ([`crate::parallel`]) writes through the same functions
//! inside [`capture`]: its lines are kept, in the order written, and replayed
//! ([`Captured::replay`]) in the order of the work's items, so stdout and stderr are the
//! same whatever the number of threads. Progress lines are not output and bypass the
//! capture ([`progress_line`]).

use std::cell::RefCell;
use std::io::{self, Write};

/// Which stream a captured write was for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Stream {
    Out,
    Err,
}

/// Writes kept in order: the stream and the bytes of each.
type Writes = Vec<(Stream, Vec<u8>)>;

thread_local! {
    /// The writes captured on this thread, when it runs inside [`capture`].
    static CAPTURED: RefCell<Option<Writes>> = const { RefCell::new(None) };
}

/// What a piece of work wrote to stdout and stderr, in order, not yet written.
#[derive(Debug, Default)]
pub struct Captured {
    writes: Writes,
}

impl Captured {
    /// Writes what was captured, in order (into an enclosing capture, if any).
    pub fn replay(self) -> io::Result<()> {
        for (stream, bytes) in self.writes {
            write_to(stream, &[&bytes])?;
        }
        Ok(())
    }

    /// Puts `prefix` before every line written to stderr (several models in one run: each
    /// model's warnings and notes named by its file, `a.ron: warning: …`).
    pub fn prefix_stderr_lines(&mut self, prefix: &str) {
        let mut at_start = true;
        for (stream, bytes) in &mut self.writes {
            if *stream != Stream::Err {
                continue;
            }
            let mut out = Vec::with_capacity(bytes.len() + prefix.len());
            for &b in bytes.iter() {
                if at_start {
                    out.extend_from_slice(prefix.as_bytes());
                }
                out.push(b);
                at_start = b == b'\n';
            }
            *bytes = out;
        }
    }

    /// The lines captured for stderr, in order, without their newlines (the warnings and
    /// notes of a study that the Python module returns instead of printing).
    pub fn stderr_lines(&self) -> Vec<String> {
        String::from_utf8_lossy(&self.bytes(Stream::Err)).lines().map(str::to_string).collect()
    }

    /// What was captured for stdout, as text (tests).
    #[cfg(test)]
    pub fn stdout_text(&self) -> String {
        String::from_utf8_lossy(&self.bytes(Stream::Out)).into_owned()
    }

    /// The bytes captured for `stream`, in order.
    fn bytes(&self, stream: Stream) -> Vec<u8> {
        self.writes.iter().filter(|(s, _)| *s == stream).flat_map(|(_, b)| b.iter().copied()).collect()
    }
}

/// Runs `f` with its writes to stdout and stderr (through this module) kept instead of
/// written; the enclosing capture of this thread, if any, is restored after it. A rayon
/// thread that waits for other work may run another item meanwhile: that item runs inside
/// its own `capture` (every parallel item does, [`crate::parallel::map`]), so writes never
/// land in another item's record.
pub fn capture<R>(f: impl FnOnce() -> R) -> (R, Captured) {
    let outer = CAPTURED.with(|c| c.replace(Some(Vec::new())));
    let r = f();
    let writes = CAPTURED.with(|c| c.replace(outer)).unwrap_or_default();
    (r, Captured { writes })
}

/// `f`, each line it writes to stderr prefixed by `prefix` (its model's file, its flight
/// condition's header): so that one item's warnings can be told from another's. Its stdout
/// passes unchanged; both keep their order.
pub fn with_stderr_prefix<R>(prefix: &str, f: impl FnOnce() -> anyhow::Result<R>) -> anyhow::Result<R> {
    let (r, mut captured) = capture(f);
    captured.prefix_stderr_lines(prefix);
    captured.replay()?;
    r
}

/// Whether this thread's writes are being captured (a parallel item is running).
pub fn capturing() -> bool {
    CAPTURED.with(|c| c.borrow().is_some())
}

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
    write_to(Stream::Out, &[text.as_bytes(), b"\n"])
}

/// Writes raw bytes to stdout (`asero ss` without `--out`).
pub fn out_bytes(bytes: &[u8]) -> io::Result<()> {
    write_to(Stream::Out, &[bytes])
}

/// Writes `text` and a newline to stderr (`eprintln!`): warnings, notes, progress lines,
/// errors.
pub fn errln(text: &str) -> io::Result<()> {
    write_to(Stream::Err, &[text.as_bytes(), b"\n"])
}

/// Writes a progress line to stderr at once, never captured: progress says what is being
/// done now, so it is not held back with the output of parallel work.
pub fn progress_line(text: &str) -> io::Result<()> {
    write_all(&mut io::stderr().lock(), &[text.as_bytes(), b"\n"])
}

/// Writes `parts` to the stream, or appends them to this thread's capture.
fn write_to(stream: Stream, parts: &[&[u8]]) -> io::Result<()> {
    let kept = CAPTURED.with(|c| match c.borrow_mut().as_mut() {
        Some(writes) => {
            writes.push((stream, parts.concat()));
            true
        }
        None => false,
    });
    if kept {
        return Ok(());
    }
    match stream {
        Stream::Out => write_all(&mut io::stdout().lock(), parts),
        Stream::Err => write_all(&mut io::stderr().lock(), parts),
    }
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

#[cfg(test)]
mod prefix_tests {
    #[test]
    fn stderr_lines_are_prefixed_and_stdout_is_not() {
        let ((), mut c) = super::capture(|| {
            super::outln("table").unwrap();
            super::errln("warning: one\nsecond line").unwrap();
            super::errln("note: two").unwrap();
        });
        // The lines as written (a write of two lines is two), stdout's left out.
        assert_eq!(c.stderr_lines(), ["warning: one", "second line", "note: two"]);
        c.prefix_stderr_lines("a.ron: ");
        assert_eq!(
            String::from_utf8(c.bytes(super::Stream::Err)).unwrap(),
            "a.ron: warning: one\na.ron: second line\na.ron: note: two\n"
        );
        assert_eq!(c.stdout_text(), "table\n");
    }
}
