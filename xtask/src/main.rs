//! `cargo xtask`: asero's automation, written in Rust instead of shell scripts.
//!
//! - `cargo xtask ci`: what CI runs (`.ci/run` calls it): the layering and tidy checks,
//!   `cargo fmt --check`, `cargo clippy --workspace --all-targets -- -D warnings`, the
//!   workspace tests, the Python binding's pytest suite (`python`), then `validate`; its
//!   child cargo commands build without debug information ([`CI_ENV`]).
//! - `cargo xtask validate [--bless]`: the study on every fixture model with regular and
//!   special constraints against the golden files in `fixtures/expected/`.
//! - `cargo xtask layers`: checks that workspace dependencies follow the layers of
//!   `ARCHITECTURE.md` (also a `cargo test` of this crate).

mod layers;
mod python;
mod tidy;
mod validate;

use anyhow::{Result, bail};
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};

/// The environment of every cargo command `cargo xtask ci` runs (and of maturin's build,
/// so that the binding reuses the dependencies the tests compiled): no debug information
/// (less to generate and to link into the ~40 test binaries; CI reads panic messages, not
/// debuggers) and no incremental cache (a clean clone never reuses it). With them and the
/// dev profile's opt-level 0 for what only runs while compiling (the workspace
/// `Cargo.toml`), a clean clone's whole run took 691 s on the 2-vCPU machine (2026-12-24:
/// clippy 112 s, the tests' build and run 431 s, Python 71 s, validate 61 s), against
/// 1052 s without that profile entry (clippy 264 s, tests 815 s) the day before.
pub const CI_ENV: [(&str, &str); 2] = [("CARGO_PROFILE_DEV_DEBUG", "0"), ("CARGO_INCREMENTAL", "0")];

/// Whether this run is `cargo xtask ci` (its cargo commands get [`CI_ENV`]).
static IN_CI: AtomicBool = AtomicBool::new(false);

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("ci") => ci(),
        Some("validate") => validate::run(args.iter().any(|a| a == "--bless")),
        Some("layers") => {
            let problems = layers::check()?;
            report_layers(&problems)
        }
        _ => {
            eprintln!("usage: cargo xtask <ci|layers|validate [--bless]>");
            eprintln!(
                "  validate  run the study on the fixtures and compare with fixtures/expected/ (--bless rewrites)"
            );
            eprintln!(
                "  ci      layering, tidy, fmt and clippy checks, the workspace tests, the Python tests, validate (what CI runs)"
            );
            eprintln!("  layers  check the crate dependency direction of ARCHITECTURE.md");
            bail!("unknown or missing task")
        }
    }
}

fn report_layers(problems: &[String]) -> Result<()> {
    if problems.is_empty() {
        println!("layers: every workspace dependency follows ARCHITECTURE.md");
        Ok(())
    } else {
        for p in problems {
            eprintln!("layers: {p}");
        }
        bail!("{} layering violation(s)", problems.len())
    }
}

/// A cargo command (the cargo that runs xtask), with [`CI_ENV`] inside `cargo xtask ci`.
pub fn cargo() -> Command {
    let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    if IN_CI.load(Ordering::Relaxed) {
        cmd.envs(CI_ENV);
    }
    cmd
}

/// Runs a command, its output on the terminal; an error when it fails.
pub fn run(mut cmd: Command) -> Result<()> {
    eprintln!("xtask: running {cmd:?}");
    let status = cmd.status()?;
    if !status.success() {
        bail!("{cmd:?} failed with {status}");
    }
    Ok(())
}

fn ci() -> Result<()> {
    IN_CI.store(true, Ordering::Relaxed);
    // Before any build: a machine without python3 fails here, not after the Rust tests.
    let python = python::find()?;
    let started = std::time::Instant::now();
    let step = |name: &str| eprintln!("xtask: {name} done at {:.0} s", started.elapsed().as_secs_f64());
    report_layers(&layers::check()?)?;
    let tidy = tidy::check();
    if !tidy.is_empty() {
        bail!("tidy:\n{}", tidy.join("\n"));
    }
    let mut fmt = cargo();
    fmt.args(["fmt", "--all", "--check"]);
    run(fmt)?;
    step("layers, tidy, fmt");
    let mut clippy = cargo();
    clippy.args(["clippy", "--workspace", "--all-targets", "--locked", "--", "-D", "warnings"]);
    run(clippy)?;
    step("clippy");
    let mut test = cargo();
    test.args(["test", "--workspace", "--locked"]);
    run(test)?;
    step("cargo test");
    python::test(&python)?;
    step("python tests");
    validate::run(false)?;
    step("validate");
    Ok(())
}
