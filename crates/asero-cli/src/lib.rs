//! `asero-cli` as a library: the modules of the `asero` command, for the binary
//! (`src/main.rs`, which is [`main_entry`]) and for callers that want a command's report as
//! a value: the Python module's `asero.study` calls [`study_report`].
//!
//! This is the top layer: it reads and writes files, parses arguments with clap and
//! prints reports; the numerical work is done by the library crates it calls. Errors from
//! any layer are printed once, by [`main_entry`], with the file name, and exit with status 1
//! (2 for bad command-line syntax, clap's convention). A closed stdout or stderr ends any
//! command quietly with status 141, as if killed by `SIGPIPE` (`terminal`).
//!
//! ```no_run
//! // The report of `asero study fixtures/goland.ron --density 0.002378 --v-min 100 --v-max 700`.
//! let args: Vec<String> =
//!     ["fixtures/goland.ron", "--density", "0.002378", "--v-min", "100", "--v-max", "700"].map(String::from).into();
//! let run = asero_cli::study_report(&args, Some(1)).unwrap();
//! println!("{}", run.report["full"]["open_loop"]["q"]);
//! for line in &run.lines {
//!     eprintln!("{line}"); // the notes and warnings the command would print
//! }
//! ```

mod acquire;
mod args;
mod build_cmd;
mod conditions;
mod files;
mod fit;
mod flutter_cmd;
mod flutter_conditions;
mod flutter_models;
mod import_op4;
mod labels;
mod lag_sweep;
mod limits;
mod matched_cmd;
mod model_cmd;
mod numbers;
mod parallel;
mod pk_check;
mod plots;
mod progress;
mod reduce_cmd;
mod response_cmd;
mod study;
mod system_cmd;
mod table;
mod terminal;
mod vgf_plot;
mod vgf_table;

use anyhow::Result;
use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Reduced-order aeroservoelastic models (Karpel's minimum-state method and dynamic
/// residualization).
#[derive(Parser)]
#[command(name = "asero", version, about, long_about = None)]
struct Cli {
    /// No progress reports on stderr (they appear only when stderr is a terminal, or with
    /// ASERO_PROGRESS=plain); warnings and errors still do.
    #[arg(long, global = true)]
    quiet: bool,
    /// Threads for independent work (the study's cases, flight conditions, several model
    /// files), at least 1 (default: one per core; 1 runs serially). The output is the same
    /// for every value.
    #[arg(long, global = true, value_name = "N", allow_hyphen_values = true, value_parser = limits::jobs)]
    jobs: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a model file (.ron or .json) and summarize it: sizes, natural
    /// frequencies from K and M, the tabulated k range.
    Check(model_cmd::CheckArgs),
    /// Write one of the built-in sample models (RON to stdout, or to --out by extension).
    Sample(model_cmd::SampleArgs),
    /// Fit Q(ik) with the minimum-state (or Roger) rational approximation, Eqs. (2), (26)-(28).
    Fit(fit::FitArgs),
    /// Write the state-space ASE system (Eqs. 4-14) at one flight condition (JSON, .mat, .npz, .csv).
    Ss(system_cmd::SsArgs),
    /// Print the roots at one flight condition, labelled by their q = 0 origin.
    Roots(system_cmd::RootsArgs),
    /// Root loci, flutter and divergence points over a q or V range, of one model or several
    /// (MODEL.., --batch FILE).
    Flutter(flutter_cmd::FlutterArgs),
    /// Build a model file from Nastran OUTPUT4 matrices (MHH, KHH, BHH, QHHL).
    #[command(name = "import-op4")]
    ImportOp4(import_op4::ImportOp4Args),
    /// Reduce the state-space system at one flight condition (truncation, static or dynamic residualization, Eqs. 15-25).
    Reduce(reduce_cmd::ReduceArgs),
    /// Karpel's numerical example on a model: flutter of truncated and residualized models vs. the full model.
    Study(study::StudyArgs),
    /// Gust and control responses at one flight condition: frequency responses, continuous-turbulence RMS, 1-cos gusts (docs/response-format.md).
    Response(response_cmd::ResponseArgs),
    /// Build a model file from a planform: beam modes, doublet-lattice aerodynamics, control surfaces (docs/planform-format.md).
    Build(build_cmd::BuildArgs),
}

/// The `asero` command: parses the process's arguments, runs the command, prints its
/// errors once and returns the exit status (`src/main.rs` is this call).
pub fn main_entry() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // Help, version and syntax errors: clap's text and status (0 or 2), or 141 when
        // the stream it writes to is closed (`Error::exit` would swallow that).
        Err(e) => {
            return match e.print() {
                Err(io) if io.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::from(terminal::CLOSED_PIPE_STATUS),
                _ => ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2)),
            };
        }
    };
    progress::init(cli.quiet);
    match parallel::init(cli.jobs).and_then(|()| run(cli)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if terminal::is_closed_pipe(&e) => ExitCode::from(terminal::CLOSED_PIPE_STATUS),
        Err(e) => match terminal::errln(&format!("error: {e:#}")) {
            Err(io) if io.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::from(terminal::CLOSED_PIPE_STATUS),
            _ => ExitCode::FAILURE,
        },
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Check(args) => model_cmd::run_check(&args),
        Command::Fit(args) => fit::run(&args),
        Command::Ss(args) => system_cmd::run_ss(&args),
        Command::Roots(args) => system_cmd::run_roots(&args),
        Command::Flutter(args) => flutter_models::run(&args),
        Command::ImportOp4(args) => import_op4::run(&args),
        Command::Reduce(args) => reduce_cmd::run(&args),
        Command::Study(args) => study::run(&args),
        Command::Build(args) => build_cmd::run(&args),
        Command::Response(args) => response_cmd::run(&args),
        Command::Sample(args) => model_cmd::run_sample(&args),
    }
}

/// A clap error of [`study_report`]'s arguments as one line: `--flag: why` (the value
/// parser's own message) where clap names the argument, else clap's first line without its
/// `error: ` prefix (the usage hint, `For more information, try '--help'`, is the command
/// line's, not a library caller's).
fn argument_error(e: clap::Error) -> String {
    use clap::error::{ContextKind, ContextValue};
    let flag = match e.get(ContextKind::InvalidArg) {
        Some(ContextValue::String(s)) => s.split_whitespace().next().map(str::to_string),
        _ => None,
    };
    let why = std::error::Error::source(&e).map(|s| s.to_string());
    match (flag, why) {
        (Some(flag), Some(why)) => format!("{flag}: {why}"),
        _ => {
            let text = e.to_string();
            let line = text.lines().next().unwrap_or_default();
            line.strip_prefix("error: ").unwrap_or(line).to_string()
        }
    }
}

/// `--jobs`'s value parser: `text` as a number of threads, `1..=MAX_JOBS` (1024), or the
/// message that says why not (for callers that take the number elsewhere, such as the
/// Python module's `jobs=`).
pub fn parse_jobs(text: &str) -> std::result::Result<usize, String> {
    limits::jobs(text)
}

/// The state-space report of `asero flutter --json` (docs/flutter-format.md) for a search
/// the caller made of `model` (assembled as `family`; `closed`: through gains), as a JSON
/// value, with the warnings the command writes to stderr, in its order. With `pk_check`, as
/// the command without `--no-pk-check`: every flutter and divergence point checked by the
/// p-k method on the tabulated `Q(ik)` (`pk_check`; `null` for a closed loop) and, for an
/// open loop, the p-k method over the whole sweep (`pk_sweep_check`). For the Python
/// module's `asero.flutter`; an error is the check's message.
pub fn statespace_report(
    model: &asero_model::Model,
    family: &asero_statespace::Assembler,
    search: &asero_flutter::FlutterSearch,
    closed: bool,
    pk_check: bool,
) -> std::result::Result<(serde_json::Value, Vec<String>), String> {
    let mut report = flutter_cmd::FlutterReport::statespace(search, model, closed);
    let mut warnings = Vec::new();
    if pk_check {
        report.add_pk_checks(model, closed).map_err(|e| format!("{e:#}"))?;
        if !closed {
            report.add_pk_sweep_check(model, family);
        }
        warnings = report.pk_warnings(pk_check::k_range(model), family.aero_states());
    }
    warnings.extend(report.json_warnings());
    Ok((serde_json::to_value(&report).map_err(|e| e.to_string())?, warnings))
}

/// The lines `asero flutter` writes to stderr before its search, as it fits and assembles
/// `model`: the fit's status where it did not simply converge (`fit`: the report of a fit
/// made now, `None` for one given), then what the state-space model leaves out (controls
/// without actuators, gusts without filters). For the Python module's `warnings`.
pub fn preparation_lines(model: &asero_model::Model, fit: Option<&asero_rfa::FitReport>) -> Vec<String> {
    let fit = fit.and_then(|r| acquire::fit_status_line(&model.name, r));
    fit.into_iter().chain(acquire::left_out_lines(model)).collect()
}

/// The warnings `asero flutter --method pk --json` writes to stderr for the p-k solution
/// `r` of `model`: a budget spent, real roots on no tracked branch, roots unstable at the
/// start.
pub fn pk_warnings(model: &asero_model::Model, r: &asero_flutter::pk::PkResult) -> Vec<String> {
    flutter_cmd::FlutterReport::pk(r, model).json_warnings()
}

/// `keyword`'s value checked against the range the CLI's flag of that quantity takes
/// (crates/asero-cli/src/limits.rs): `velocity`, `v_min`, `v_max` (speeds), `q_min`, `q_max`
/// (dynamic pressures), `density`, `gains` (each gain); the value, or the message that
/// states the range and why. For the Python module, whose keywords are the flags'.
///
/// # Panics
/// On another keyword (a caller's bug).
pub fn check_range(keyword: &str, value: f64) -> std::result::Result<f64, String> {
    let range = match keyword {
        "velocity" | "v_min" | "v_max" => limits::VELOCITY,
        "q_min" | "q_max" => limits::DYNAMIC_PRESSURE,
        "density" => limits::DENSITY,
        "gains" => limits::GAIN,
        other => panic!("check_range: no range for the keyword {other}"),
    };
    range.check(value)
}

/// The budget of `asero flutter --method pk`'s sweep in eigen-solves (the run ends; the
/// Python module's `method="pk"` has it too).
pub const PK_MAX_SOLVES: usize = flutter_cmd::PK_MAX_SOLVES;

/// The warnings `asero flutter --method k` writes to stderr for the k-method solution `r`
/// of `model` (roots unstable at the start).
pub fn k_warnings(model: &asero_model::Model, r: &asero_flutter::kmethod::KResult) -> Vec<String> {
    flutter_cmd::FlutterReport::k(r, model).json_warnings()
}

/// What [`study_report`] returns: the report of `asero study --json` and the lines the
/// command writes to stderr for it, in its order (its notes and warnings).
#[derive(Debug)]
pub struct StudyRun {
    /// The report (docs/study-format.md).
    pub report: serde_json::Value,
    /// The notes and warnings, `note: …` and `warning: …`, as the command prints them.
    pub lines: Vec<String>,
}

/// The report of `asero study ARGS --json` as a JSON value (docs/study-format.md), without
/// printing it: `args` are the arguments after `study`; the notes and warnings the command
/// writes to stderr are returned with it instead ([`StudyRun::lines`]), progress reports are
/// never made. The cases run on a pool of `jobs` threads (`None`: one per core; `Some(n)`
/// within `--jobs`'s `1..=MAX_JOBS`, [`parse_jobs`]) made for this call. An error is the
/// command's message (argument errors in clap's words); the lines written before it go to
/// stderr.
pub fn study_report(args: &[String], jobs: Option<usize>) -> std::result::Result<StudyRun, String> {
    if let Some(n) = jobs {
        limits::jobs(&n.to_string()).map_err(|e| format!("jobs: {e}"))?;
    }
    let argv = ["asero", "--quiet", "study"].into_iter().map(String::from).chain(args.iter().cloned());
    let cli = Cli::try_parse_from(argv).map_err(argument_error)?;
    let Command::Study(study_args) = cli.command else { unreachable!("the subcommand given is study") };
    if study_args.json {
        return Err("--json: the report is returned, not printed".into());
    }
    progress::init(true);
    let run = parallel::in_pool(jobs, || {
        let (report, captured) = terminal::capture(|| study::study_report(&study_args));
        match report {
            Ok(report) => Ok(StudyRun { report: serde_json::to_value(report)?, lines: captured.stderr_lines() }),
            Err(e) => {
                captured.replay()?;
                Err(e)
            }
        }
    });
    run.map_err(|e| format!("{e:#}"))
}
