//! A closed stdout or stderr ends every command quietly with status 141 (128 + SIGPIPE, as
//! a shell reports a process killed by the signal), never with a panic (status 101 and
//! "panicked" on stderr).
//!
//! The closed pipe is made deterministic: the write end of a pipe whose only reader (the
//! stdin of a process that has already exited) is gone, checked by a probe write, so the
//! command's first write fails with `BrokenPipe` however fast it runs.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_asero");

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name).to_string_lossy().into()
}

/// A fresh directory for one test, removed with everything in it when the guard drops
/// (`tempfile`: a unique name, so tests of one run never share it).
fn temp_dir(tag: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("asero-cli-{tag}-")).tempdir().unwrap()
}

/// A pipe without a reader: the stdin of `asero --version`, which has exited. A probe
/// byte confirms it: the write fails with `BrokenPipe` only when no process holds the read
/// end any more (under load a rare pipe still took a write after the reader was waited
/// for; such a pipe is not used). Once no reader is left, none can appear.
fn closed_pipe() -> Stdio {
    for _ in 0..100 {
        let mut reader = Command::new(BIN)
            .arg("--version")
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("asero runs");
        let mut write_end = reader.stdin.take().expect("a piped stdin");
        reader.wait().expect("asero --version ends");
        match write_end.write(b"x") {
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => return Stdio::from(write_end),
            _ => continue,
        }
    }
    panic!("no pipe without a reader in 100 tries");
}

/// `asero args` with stdout closed; stderr captured.
fn closed_stdout(args: &[&str]) -> Output {
    Command::new(BIN).args(args).stdout(closed_pipe()).stderr(Stdio::piped()).output().expect("asero runs")
}

/// `asero args` with stderr closed (stdout to /dev/null), with `env`.
fn closed_stderr(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(BIN);
    c.args(args).stdout(Stdio::null()).stderr(closed_pipe());
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("asero runs")
}

#[test]
fn closed_stdout_ends_quietly_with_141() {
    let model = fixture("typical-section-2dof.ron");
    let tmp = temp_dir("closed-stdout");
    let dir = tmp.path();
    let built = dir.join("wing.ron");
    let planform = fixture("planform/fighter-wing.ron");
    let fit = ["--lags", "2"];
    let cases: Vec<Vec<&str>> = vec![
        vec!["check", &model],
        vec!["sample", "typical-section-2dof"],
        vec!["sample", "--list"],
        [&["fit", &model][..], &fit].concat(),
        [&["fit", &model, "--json"][..], &fit].concat(),
        [&["roots", &model, "--q", "1", "--velocity", "2"][..], &fit].concat(),
        [&["ss", &model, "--q", "1", "--velocity", "2"][..], &fit].concat(),
        [&["flutter", &model, "--density", "1", "--v-min", "0.5", "--v-max", "4"][..], &fit].concat(),
        vec!["flutter", &model, "--method", "pk", "--density", "1", "--v-min", "0.5", "--v-max", "4"],
        [
            &["study", &model, "--density", "1", "--v-min", "0.5", "--v-max", "4", "--eliminate-up-to", "1"][..],
            &["--repetitions", "1", "--quiet"],
            &fit,
        ]
        .concat(),
        vec!["build", &planform, "--out", built.to_str().unwrap()],
        vec!["--help"],
        vec!["check", "--help"],
    ];
    for args in cases {
        let out = closed_stdout(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(141), "{args:?}: {:?}, stderr: {err}", out.status);
        // Notes of the run itself (a fit at a bound, a gust without filter) may come first;
        // nothing about the closed pipe, and no panic.
        assert!(!err.contains("panicked") && !err.contains("error"), "{args:?}: {err}");
    }
}

#[test]
fn closed_stderr_ends_quietly_with_141() {
    let model = fixture("typical-section-2dof.ron");
    let plain = [("ASERO_PROGRESS", "plain")];
    type Env<'a> = &'a [(&'a str, &'a str)];
    let cases: Vec<(Vec<&str>, Env)> = vec![
        // The error message itself.
        (vec!["check", "no/such/model.ron"], &[]),
        // A usage error (clap's message).
        (vec!["check"], &[]),
        // A warning (more lags than tables) before any output.
        (vec!["fit", &model, "--lags", "8", "--fixed-roots"], &[]),
        // Progress lines, written from inside a library's progress callback.
        (vec!["fit", &model, "--lags", "2", "--optimize-roots", "nelder-mead"], &plain),
        (vec!["flutter", &model, "--lags", "2", "--density", "1", "--v-min", "0.5", "--v-max", "4"], &plain),
    ];
    for (args, env) in cases {
        let out = closed_stderr(&args, env);
        assert_eq!(out.status.code(), Some(141), "{args:?}: {:?}", out.status);
    }
}
