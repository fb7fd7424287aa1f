//! `cargo xtask`: asero's automation, written in Rust instead of shell scripts.
//!
//! - `cargo xtask ci`: what CI runs (`.ci/run` calls it): the layering and tidy checks,
//!   `cargo fmt --check`, `cargo clippy --workspace --all-targets -- -D warnings`, the
//!   workspace tests, then `validate`.
//! - `cargo xtask validate [--bless]`: the study on every fixture model with regular and
//!   special constraints against the golden files in `fixtures/expected/`.
//! - `cargo xtask layers`: checks that workspace dependencies follow the layers of
//!   `ARCHITECTURE.md` (also a `cargo test` of this crate).

mod layers;
mod tidy;
mod validate;

use anyhow::{Result, bail};
use std::process::Command;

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
            eprintln!("  ci      layering, tidy, fmt and clippy checks, the workspace tests, validate (what CI runs)");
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

fn cargo() -> Command {
    Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
}

fn run(mut cmd: Command) -> Result<()> {
    eprintln!("xtask: running {cmd:?}");
    let status = cmd.status()?;
    if !status.success() {
        bail!("{cmd:?} failed with {status}");
    }
    Ok(())
}

fn ci() -> Result<()> {
    report_layers(&layers::check()?)?;
    let tidy = tidy::check();
    if !tidy.is_empty() {
        bail!("tidy:\n{}", tidy.join("\n"));
    }
    let mut fmt = cargo();
    fmt.args(["fmt", "--all", "--check"]);
    run(fmt)?;
    let mut clippy = cargo();
    clippy.args(["clippy", "--workspace", "--all-targets", "--locked", "--", "-D", "warnings"]);
    run(clippy)?;
    let mut test = cargo();
    test.args(["test", "--workspace", "--locked"]);
    run(test)?;
    validate::run(false)
}
