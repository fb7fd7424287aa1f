//! `asero flutter` over several flight conditions: Mach sets (`--mach 0.5,0.8`), altitudes
//! (`--altitude`), densities (`--density 1.225,0.9`), equivalent airspeeds (`--eas`), and
//! the matched-point analysis (`--matched-point`, [`crate::matched_cmd`]). One condition
//! without any of these is [`crate::flutter_cmd::run_one`] as it always was.
//!
//! Each condition runs the one-condition command with its own sweep and Mach set, the
//! conditions (and the fits of the Mach sets) in parallel ([`crate::parallel::map`]); its
//! plots go to a subfolder of `--plot` and its loci to a file of its own
//! (`loci.csv` → `loci-1.csv`, …, numbered as the conditions are listed).

use crate::conditions::{Condition, conditions};
use crate::flutter_cmd::{FlutterArgs, FlutterReport, print_report, run_one};
use crate::numbers::sig;
use anyhow::{Context, Result};
use asero_flutter::Sweep;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

/// One condition's report, as `--json` writes it: the condition and the report's fields.
#[derive(Serialize)]
struct ConditionReport<'a> {
    condition: &'a Condition,
    #[serde(flatten)]
    report: &'a FlutterReport,
}

/// Whether `args` asks for more than the one condition of its sweep.
fn several(args: &FlutterArgs) -> bool {
    let c = &args.conditions;
    !c.altitude.is_empty() || c.eas || args.sweep.density.len() > 1 || args.fit.options.mach.len() > 1
}

/// `V-g-f table written to PATH` for each `--loci` file written (nothing with `--json`,
/// whose stdout is the JSON alone).
fn announce_loci<'a>(json: bool, paths: impl Iterator<Item = &'a std::path::PathBuf>) -> std::io::Result<()> {
    if !json {
        for p in paths {
            crate::files::announce("V-g-f table", p)?;
        }
    }
    Ok(())
}

/// What `asero flutter` on one model gives, before it is printed: one condition's report,
/// several conditions' reports, or the matched-point analysis.
pub enum Outcome {
    /// One flight condition: the report, the figures and the `--loci` file written.
    One { report: Box<FlutterReport>, plotted: Vec<PathBuf>, loci: Option<PathBuf> },
    /// Several flight conditions, each with its report; the figures and `--loci` files.
    Conditions {
        list: Vec<Condition>,
        reports: Vec<FlutterReport>,
        plotted: Vec<PathBuf>,
        loci: Vec<PathBuf>,
        model: Box<asero_model::Model>,
    },
    /// `--matched-point`.
    Matched(crate::matched_cmd::Matched),
}

/// One model's `--json`, as [`Outcome::json`] gives it.
#[derive(Serialize)]
#[serde(untagged)]
pub enum Json<'a> {
    /// One condition: the report itself.
    One(&'a FlutterReport),
    /// Several conditions (`{"conditions": [...]}`) or the matched-point analysis
    /// (`{"matched_point": [...]}`).
    Value(serde_json::Value),
}

/// Runs `asero flutter` on the one model of `args.model`, without printing its report.
pub fn compute(args: &FlutterArgs) -> Result<Outcome> {
    if args.conditions.matched_point {
        return Ok(Outcome::Matched(crate::matched_cmd::compute(args)?));
    }
    if !several(args) {
        let (report, plotted) = run_one(args)?;
        return Ok(Outcome::One { report: Box::new(report), plotted, loci: args.loci.clone() });
    }
    let model = crate::files::read_model(&args.model)?;
    let label = args.model.display().to_string();
    let list =
        conditions(&model, &args.fit.options.mach, &args.sweep, &args.conditions).with_context(|| label.clone())?;
    // Each Mach set fitted once (the state-space method without --fit), not per altitude;
    // the Mach sets in parallel.
    let mut fit = args.fit.clone();
    if args.method == crate::flutter_cmd::MethodArg::Statespace && fit.fit.is_none() {
        let mut machs: Vec<f64> = list.iter().map(|c| c.mach).collect();
        machs.dedup();
        let made = crate::parallel::map(
            "fits",
            &machs,
            |m| format!("Mach {m}"),
            |&m| {
                let at = model.at_mach(m)?;
                let made = crate::acquire::obtain_fit_with_errors(&args.fit, &at)
                    .with_context(|| format!("{label}: Mach {m}"))?;
                Ok((made.approximation, made.errors))
            },
        )?;
        fit.made.extend(made);
    }
    let numbered = list.len() > 1;
    let items: Vec<(usize, &Condition)> = list.iter().enumerate().collect();
    let header = |(_, c): &(usize, &Condition)| c.header(model.units);
    let runs = crate::parallel::map("flight conditions", &items, header, |&(i, c)| {
        let mut one = one_condition_args(args, c, if numbered { Some(i + 1) } else { None });
        one.fit.made = fit.made.clone();
        // Its warnings (the p-k check's, the fit's notes) under its header: several
        // conditions warn alike (helper-46).
        let (report, files) = under_header(numbered, c, model.units, || {
            run_one(&one).with_context(|| format!("{label}: {}", c.header(model.units)))
        })?;
        Ok((report, files, one.loci))
    })?;
    let (mut reports, mut plotted, mut loci) = (Vec::new(), Vec::new(), Vec::new());
    for (report, files, l) in runs {
        reports.push(report);
        plotted.extend(files);
        loci.extend(l);
    }
    Ok(Outcome::Conditions { list, reports, plotted, loci, model: Box::new(model) })
}

impl Outcome {
    /// The `--json` of this model.
    pub fn json(&self) -> Json<'_> {
        match self {
            Outcome::One { report, .. } => Json::One(report),
            Outcome::Conditions { list, reports, .. } => {
                let all: Vec<ConditionReport> =
                    list.iter().zip(reports).map(|(condition, report)| ConditionReport { condition, report }).collect();
                Json::Value(serde_json::json!({ "conditions": all }))
            }
            Outcome::Matched(m) => Json::Value(m.json()),
        }
    }

    /// Prints the report (text, or `--json`), its warnings and the files written.
    pub fn print(&self, args: &FlutterArgs) -> Result<()> {
        match self {
            Outcome::One { report, plotted, loci } => {
                print_report(report, args.json, args.vgf, plotted)?;
                Ok(announce_loci(args.json, loci.iter())?)
            }
            Outcome::Conditions { .. } if args.json => {
                self.json_warnings()?;
                let text = serde_json::to_string_pretty(&self.json()).expect("flutter reports serialize");
                Ok(crate::terminal::outln(&text)?)
            }
            Outcome::Conditions { list, reports, plotted, loci, model } => {
                for (c, r) in list.iter().zip(reports) {
                    crate::terminal::outln(&format!("== {} ==", c.header(model.units)))?;
                    under_header(list.len() > 1, c, model.units, || Ok(print_report(r, false, args.vgf, &[])?))?;
                    crate::terminal::outln("")?;
                }
                crate::terminal::out(&summary(list, reports, model))?;
                if !plotted.is_empty() {
                    crate::terminal::outln(&crate::plots::written(plotted))?;
                }
                Ok(announce_loci(false, loci.iter())?)
            }
            Outcome::Matched(m) => m.print(args.json),
        }
    }

    /// The warnings [`Outcome::print`] writes to stderr with `--json` (roots unstable at
    /// the start, p-k real roots no branch follows, each under its flight condition's
    /// header where there are several; matched points that are not a clean match), for a
    /// run that writes this model's JSON itself.
    pub fn json_warnings(&self) -> Result<()> {
        match self {
            Outcome::One { report, .. } => {
                for w in report.json_warnings() {
                    crate::terminal::errln(&w)?;
                }
                Ok(())
            }
            Outcome::Conditions { list, reports, model, .. } => {
                for (c, r) in list.iter().zip(reports) {
                    under_header(list.len() > 1, c, model.units, || {
                        for w in r.json_warnings() {
                            crate::terminal::errln(&w)?;
                        }
                        Ok(())
                    })?;
                }
                Ok(())
            }
            Outcome::Matched(m) => m.warnings(),
        }
    }

    /// The summary's words for this model (several models in one call): its lowest
    /// flutter onset and, beside it, its lowest divergence, roots unstable at the start and
    /// a status other than converged ([`summary_words`]).
    pub fn summary_words(&self) -> String {
        match self {
            Outcome::One { report, .. } => summary_words(&[(report, None)], None, false),
            Outcome::Conditions { list, reports, model, .. } => {
                let listed: Vec<(&FlutterReport, Option<String>)> =
                    reports.iter().zip(list).map(|(r, c)| (r, Some(c.header(model.units)))).collect();
                let eas = list.iter().any(|c| c.eas_range.is_some());
                summary_words(&listed, crate::conditions::sea_level_density(model), eas)
            }
            Outcome::Matched(_) => "matched-point analysis (above)".into(),
        }
    }
}

/// `f` with each stderr line under the condition's header (`Mach 0.8, altitude 5 km …:
/// warning: …`) where there are several conditions.
fn under_header<R>(
    several: bool,
    c: &Condition,
    units: Option<asero_model::Units>,
    f: impl FnOnce() -> Result<R>,
) -> Result<R> {
    if several { crate::terminal::with_stderr_prefix(&format!("{}: ", c.header(units)), f) } else { f() }
}

/// Runs `asero flutter` on one model and prints its report.
pub fn run(args: &FlutterArgs) -> Result<()> {
    compute(args)?.print(args)
}

/// Where a point of `r` lies, in its sweep's variable: `V = …` (with its equivalent
/// airspeed where the model's units give a sea-level density `rho0`), or in a q sweep,
/// whose speed is fixed, `q = …`.
fn place(r: &FlutterReport, velocity: f64, q: f64, density: f64, rho0: Option<f64>) -> String {
    match r.sweep {
        Sweep::DynamicPressure { .. } => format!("q = {} {}", sig(q), r.units[2]),
        Sweep::Velocity { .. } => format!(
            "V = {} {}{}",
            sig(velocity),
            r.units[0],
            rho0.map_or(String::new(), |r0| format!(" (EAS {} {})", sig(velocity * (density / r0).sqrt()), r.units[0]))
        ),
    }
}

/// The order of points along `r`'s sweep: the speed (with `eas`, the sea-level density
/// `ρ0` of an `--eas` run, the equivalent airspeed), or in a q sweep the dynamic pressure.
fn along(r: &FlutterReport, velocity: f64, q: f64, density: f64, eas: Option<f64>) -> f64 {
    match (r.sweep, eas) {
        (Sweep::DynamicPressure { .. }, _) => q,
        (Sweep::Velocity { .. }, Some(r0)) => velocity * (density / r0).sqrt(),
        (Sweep::Velocity { .. }, None) => velocity,
    }
}

/// The item of the lowest key, the first in order among keys equal to `1e-9` relative
/// (far below the six digits printed): a divergence at one `q` has the same EAS at every
/// altitude but for round-off, which picked the second condition (helper-46).
fn first_lowest<T>(items: impl Iterator<Item = T>, key: impl Fn(&T) -> f64) -> Option<T> {
    let items: Vec<T> = items.collect();
    let min = items.iter().map(&key).fold(f64::INFINITY, f64::min);
    items.into_iter().find(|i| key(i) <= min + 1e-9 * min.abs())
}

/// The summary's words for one model's reports, each with the header of its flight
/// condition (`None` for one condition): the lowest destabilizing flutter onset (and its
/// condition; lowest in EAS with `eas`, an `--eas` run), then what must not be missed
/// beside it, each after a `;`: the lowest divergence onset, the roots unstable at the
/// start of a range (within and beyond the tabulated `k` apart, as the reports word them),
/// the k method's neutral points of undecided direction, the state space's crossings above
/// the tabulated `k`, the p-k sweep check's crossings the state space does not have (and
/// whether it stopped at its budget), and the worst status where it is not `converged` (the
/// reports above say why).
pub fn summary_words(reports: &[(&FlutterReport, Option<String>)], rho0: Option<f64>, eas: bool) -> String {
    // In an `--eas` run the critical condition is the lowest equivalent airspeed (helper-45:
    // the lowest true airspeed picked sea level over 11 km, 10 % lower in EAS).
    let eas = rho0.filter(|_| eas);
    let at = |c: &Option<String>| c.as_ref().map_or(String::new(), |c| format!(", at {c}"));
    let onset = reports.iter().flat_map(|(r, c)| {
        r.flutter
            .iter()
            .map(|f| &f.point)
            .filter(|p| p.direction == asero_flutter::Direction::Destabilizing)
            .map(move |p| (along(r, p.velocity, p.q, p.density, eas), *r, c, p))
    });
    let mut s = match first_lowest(onset, |o| o.0) {
        Some((_, r, c, p)) => format!(
            "{}, f = {} Hz ({} rad/s), branch {}{}",
            place(r, p.velocity, p.q, p.density, rho0),
            sig(p.omega / std::f64::consts::TAU),
            sig(p.omega),
            p.branch,
            at(c)
        ),
        None => "no flutter onset in the range".into(),
    };
    let divergence = reports.iter().flat_map(|(r, c)| {
        r.divergence
            .iter()
            .map(|d| &d.point)
            .filter(|p| p.direction == asero_flutter::Direction::Destabilizing)
            .map(move |p| (along(r, p.velocity, p.q, p.density, eas), *r, c, p))
    });
    if let Some((_, r, c, p)) = first_lowest(divergence, |d| d.0) {
        write!(s, "; divergence at {}, branch {}{}", place(r, p.velocity, p.q, p.density, rho0), p.branch, at(c))
            .unwrap();
    }
    // As the reports word them: a root unstable at the start within the tabulated k is a
    // warning, one beyond it (where the fit or the table extrapolates) a note, not flutter.
    // With several conditions, in how many of them (the roots of each are its own).
    let count = |beyond: bool| -> (usize, usize) {
        let per: Vec<usize> = reports
            .iter()
            .map(|(r, _)| r.unstable_at_start.iter().filter(|u| u.beyond_table == beyond).count())
            .collect();
        (per.iter().sum(), per.iter().filter(|&&n| n > 0).count())
    };
    let roots = |n: usize| if n == 1 { "root" } else { "roots" };
    let within = |c: usize| (reports.len() > 1).then(|| format!("in {c} of {} conditions", reports.len()));
    let ((inside, c_in), (beyond, c_out)) = (count(false), count(true));
    if inside > 0 {
        let at = within(c_in).map_or(String::new(), |w| format!(" ({w})"));
        write!(s, "; {inside} {} unstable at the start of the range{at}", roots(inside)).unwrap();
    }
    if beyond > 0 {
        let at = within(c_out).map_or(String::new(), |w| format!("; {w}"));
        write!(s, "; {beyond} {} unstable at the start beyond the tabulated k (not flutter{at})", roots(beyond))
            .unwrap();
    }
    // A count over the conditions, and in how many of them (with several).
    let tally = |per: &dyn Fn(&FlutterReport) -> usize| -> (usize, String) {
        let n: Vec<usize> = reports.iter().map(|(r, _)| per(r)).collect();
        let some = n.iter().filter(|&&k| k > 0).count();
        (n.iter().sum(), within(some).unwrap_or_default())
    };
    let (undecided, in_) = tally(&|r| {
        r.excluded
            .iter()
            .flatten()
            .filter(|e| matches!(e.reason, asero_flutter::pk::Exclusion::DirectionUndetermined))
            .count()
    });
    if undecided > 0 {
        let points = if undecided == 1 { "neutral point" } else { "neutral points" };
        let in_ = if in_.is_empty() { in_ } else { format!("; {in_}") };
        write!(s, "; {undecided} {points} of undecided direction (--method pk decides{in_})").unwrap();
    }
    let (beyond_range, in_) = tally(&|r| r.beyond_range.as_ref().map_or(0, Vec::len));
    if beyond_range > 0 {
        let crossings = if beyond_range == 1 { "crossing" } else { "crossings" };
        let in_ = if in_.is_empty() { in_ } else { format!("; {in_}") };
        write!(s, "; {beyond_range} {crossings} above the tabulated k (not flutter{in_})").unwrap();
    }
    let (pk_only, in_) = tally(&|r| r.pk_sweep_check.as_ref().map_or(0, |c| c.unmatched.len()));
    if pk_only > 0 {
        let crossings = if pk_only == 1 { "crossing" } else { "crossings" };
        let in_ = if in_.is_empty() { in_ } else { format!(" ({in_})") };
        write!(s, "; the p-k sweep has {pk_only} {crossings} the state space does not{in_}").unwrap();
    }
    let stopped = reports.iter().filter(|(r, _)| r.pk_sweep_check.as_ref().is_some_and(|c| c.stopped_at_q.is_some()));
    if stopped.count() > 0 {
        write!(s, "; the p-k sweep check stopped at its budget").unwrap();
    }
    let status = reports.iter().fold(asero_model::Status::Converged, |w, (r, _)| w.worst(r.status));
    if !status.is_converged() {
        write!(s, "; status {status}").unwrap();
    }
    s
}

/// The arguments of one condition: its sweep, its Mach set, its own plot folder and loci
/// file (numbered from 1 when there are several).
fn one_condition_args(args: &FlutterArgs, c: &Condition, number: Option<usize>) -> FlutterArgs {
    let mut one = args.clone();
    one.conditions = Default::default();
    one.fit.options.mach = vec![c.mach];
    match c.sweep {
        Sweep::Velocity { density, v_min, v_max } => {
            one.sweep.density = vec![density];
            one.sweep.v_min = Some(v_min);
            one.sweep.v_max = Some(v_max);
        }
        Sweep::DynamicPressure { .. } => {}
    }
    if let Some(n) = number {
        one.plots.plot = args.plots.plot.as_ref().map(|d| d.join(format!("condition-{n}")));
        one.loci = args.loci.as_ref().map(|p| {
            let stem = p.file_stem().map_or("loci".into(), |s| s.to_string_lossy().into_owned());
            let ext = p.extension().map_or("csv".into(), |s| s.to_string_lossy().into_owned());
            p.with_file_name(format!("{stem}-{n}.{ext}"))
        });
    }
    one
}

/// The closing table: one row per condition with its lowest flutter onset and what
/// [`summary_words`] adds.
fn summary(list: &[Condition], reports: &[FlutterReport], model: &asero_model::Model) -> String {
    let rho0 = crate::conditions::sea_level_density(model);
    let mut s = String::from("summary: the lowest flutter onset of each condition\n");
    let rows: Vec<(String, String)> = list
        .iter()
        .zip(reports)
        .map(|(c, r)| (c.header(model.units), summary_words(&[(r, None)], rho0, false)))
        .collect();
    let width = rows.iter().map(|(h, _)| h.chars().count()).max().unwrap_or(0);
    for (h, w) in rows {
        writeln!(s, "  {h:<width$}  {w}").unwrap();
    }
    s
}

#[cfg(test)]
mod tests {
    use super::first_lowest;

    /// Among keys equal but for round-off the first in order is taken (the first flight
    /// condition listed), else the lowest.
    #[test]
    fn the_lowest_key_ties_go_to_the_first() {
        let tie = [(1070.0 * (1.0 + 4e-16), "sea level"), (1070.0, "5 km"), (1070.0 * (1.0 + 2e-16), "11 km")];
        assert_eq!(first_lowest(tie.into_iter(), |t| t.0).map(|t| t.1), Some("sea level"));
        let clear = [(1070.1, "sea level"), (1070.0, "5 km"), (1070.2, "11 km")];
        assert_eq!(first_lowest(clear.into_iter(), |t| t.0).map(|t| t.1), Some("5 km"));
        assert_eq!(first_lowest(std::iter::empty::<(f64, &str)>(), |t| t.0), None);
    }
}
