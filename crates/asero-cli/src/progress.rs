//! Progress of long work (the root search of a fit, the study's cases, later the flutter
//! sweeps) on stderr.
//!
//! Where it goes is decided once, by [`init`]: with `--quiet`, nowhere; else with the
//! environment variable `ASERO_PROGRESS=plain`, as plain lines on stderr (for logs, and
//! for tests, whose stderr is a pipe); else a bar (`indicatif`) when stderr is a terminal
//! (`std::io::IsTerminal`); else nowhere. So a run whose stderr is redirected or piped
//! prints no progress, and stdout (tables, `--json`) is never touched.
//!
//! A task makes a [`Reporter`] with its total and calls [`Reporter::tick`] as it goes; a
//! `Reporter` in the "nowhere" mode does nothing. A `Reporter` is `Sync`: the items of
//! parallel work ([`crate::parallel::map`]) tick one shared reporter. A reporter made
//! inside a parallel item draws no bar (several bars at once would overwrite each other;
//! the parallel work's own reporter shows its progress), and plain lines are written at
//! once, not held back with the item's output ([`crate::terminal::progress_line`]).
//!
//! Nothing here panics on a closed stderr: plain lines go through `crate::terminal`, and the
//! first failed write stops the reporter and is returned by [`Reporter::finish`] (a tick
//! runs inside a library's progress callback, which cannot return an error); the bar's
//! writes are `indicatif`'s, which ignores their errors.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::{Mutex, OnceLock};

/// Where progress goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Nowhere (`--quiet`, or stderr is not a terminal).
    Off,
    /// An `indicatif` bar on stderr (stderr is a terminal).
    Bar,
    /// Plain lines on stderr, at most about one per tenth of the task
    /// (`ASERO_PROGRESS=plain`).
    Plain,
}

/// The environment variable that asks for plain progress lines.
pub const ENV: &str = "ASERO_PROGRESS";

static MODE: OnceLock<Mode> = OnceLock::new();

/// Decides where progress goes for this run (the first call wins).
pub fn init(quiet: bool) -> Mode {
    *MODE.get_or_init(|| {
        if quiet {
            Mode::Off
        } else if std::env::var(ENV).is_ok_and(|v| v == "plain") {
            Mode::Plain
        } else if std::io::stderr().is_terminal() {
            Mode::Bar
        } else {
            Mode::Off
        }
    })
}

/// The mode [`init`] chose (off if it was never called).
pub fn mode() -> Mode {
    MODE.get().copied().unwrap_or(Mode::Off)
}

/// The progress of one task of `total` steps.
pub struct Reporter {
    task: String,
    total: u64,
    bar: Option<ProgressBar>,
    plain: bool,
    /// Plain mode: the last tenth printed, and the first failed write (nothing is written
    /// after it).
    plain_state: Mutex<(Option<u64>, Option<std::io::Error>)>,
}

impl Reporter {
    /// A reporter for `task` (shown before the count) of `total` steps.
    pub fn new(task: impl Into<String>, total: u64) -> Reporter {
        let task = task.into();
        let total = total.max(1);
        let mode = mode();
        let bar = (mode == Mode::Bar && !crate::terminal::capturing()).then(|| {
            let b = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} {msg} ({elapsed})")
                .expect("a valid template")
                .progress_chars("=> ");
            b.set_style(style);
            b.set_prefix(task.clone());
            b
        });
        Reporter { task, total, bar, plain: mode == Mode::Plain, plain_state: Mutex::new((None, None)) }
    }

    /// `done` of the total steps are done; `message` says what was just done.
    pub fn tick(&self, done: u64, message: &str) {
        if let Some(b) = &self.bar {
            b.set_position(done.min(self.total));
            b.set_message(message.to_string());
        } else if self.plain {
            let tenth = done.min(self.total) * 10 / self.total;
            let mut state = self.plain_state.lock().unwrap_or_else(|e| e.into_inner());
            let (printed, failed) = &mut *state;
            if *printed != Some(tenth) && failed.is_none() {
                *printed = Some(tenth);
                if let Err(e) =
                    crate::terminal::progress_line(&format!("progress: {}: {done}/{} {message}", self.task, self.total))
                {
                    *failed = Some(e);
                }
            }
        }
    }

    /// The task is over: the bar is cleared (plain mode prints a last line, `done` and
    /// `message` if not empty).
    ///
    /// # Errors
    /// The first failed write of plain mode (a closed stderr), then or at an earlier tick.
    pub fn finish(self, message: &str) -> std::io::Result<()> {
        if let Some(e) = self.plain_state.into_inner().unwrap_or_else(|e| e.into_inner()).1 {
            return Err(e);
        }
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        } else if self.plain {
            let done = if message.is_empty() { "done".to_string() } else { format!("done {message}") };
            crate::terminal::progress_line(&format!("progress: {}: {done}", self.task))?;
        }
        Ok(())
    }
}
