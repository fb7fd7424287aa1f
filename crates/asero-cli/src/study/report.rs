//! The study's report: one [`StudyReport`] value, serialized for `--json` (the schema of
//! docs/study-format.md, checked by the compiler and by `cargo xtask validate`) and printed
//! by [`StudyReport::text`] (Tables 1–3 of the seed and the error ratios).

use super::table4_report::Table4;
use crate::numbers::{Quantities, sig, sig_digits};
use crate::pk_check::PkCheckReport;
use crate::table::{Align, Table};
use asero_flutter::{Sweep, UnstableRoot};
use asero_model::Units;
use asero_statespace::FlightCondition;
use serde::Serialize;
use std::fmt::Write as _;

/// One flutter point of the study: the first destabilizing crossing in the range.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    /// Dynamic pressure.
    pub q: f64,
    /// Frequency, rad/s.
    pub omega: f64,
    /// True air speed.
    pub velocity: f64,
}

/// A case of the study whose system is unstable at the start of the sweep (its first
/// onset, if any, is not a crossing from a stable start).
#[derive(Serialize, Clone, Debug)]
pub struct UnstableCase {
    /// `full`, `<method> (<N> eliminated)` or `special constraints`.
    pub model: String,
    /// `open` or `closed`.
    #[serde(rename = "loop")]
    pub loop_: &'static str,
    /// The unstable roots (`branch`, `re` 1/s, `omega` rad/s, `hz`).
    pub roots: Vec<UnstableRoot>,
}

impl UnstableCase {
    /// Whether a root of the case is unstable within the tabulated `k` (not only where the
    /// fit extrapolates): the cases that are warned about and listed one by one.
    pub fn within_table(&self) -> bool {
        self.roots.iter().any(|r| !r.beyond_table)
    }
}

/// `100 (x − reference) / reference`.
pub fn pct(x: f64, reference: f64) -> f64 {
    100.0 * (x - reference) / reference
}

/// A flutter point in the report, with its errors against a reference when there is one.
#[derive(Serialize, Clone, Copy, Debug)]
pub struct PointReport {
    /// Dynamic pressure.
    pub q: f64,
    /// Frequency, rad/s.
    pub omega: f64,
    /// True air speed.
    pub velocity: f64,
    /// `q` error, % of the reference's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub q_error_pct: Option<f64>,
    /// `ω` error, % of the reference's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub omega_error_pct: Option<f64>,
}

impl PointReport {
    /// `p` against `reference` (`None` for no flutter in range).
    pub fn of(p: Option<Point>, reference: Option<Point>) -> Option<PointReport> {
        p.map(|p| PointReport {
            q: p.q,
            omega: p.omega,
            velocity: p.velocity,
            q_error_pct: reference.map(|r| pct(p.q, r.q)),
            omega_error_pct: reference.map(|r| pct(p.omega, r.omega)),
        })
    }
}

/// Open- and closed-loop flutter of one model (with its errors against the full model's).
#[derive(Serialize, Clone, Copy, Debug)]
pub struct Pair {
    /// Open loop (`null`: no flutter in range).
    pub open_loop: Option<PointReport>,
    /// Closed loop, with gains only (`null`: no flutter in range).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub closed_loop: Option<Option<PointReport>>,
}

/// How good a fit of the study is (from its report, or computed for a `--fit` file).
#[derive(Serialize, Clone, Debug)]
pub struct FitQuality {
    /// Normalized error over all terms and `k`.
    pub normalized_error: f64,
    /// The largest term error.
    pub max_term_error: f64,
    /// How the fit ended (`null` for a `--fit` file).
    pub status: Option<asero_rfa::Status>,
    /// Aerodynamic states.
    pub aero_states: usize,
}

/// One reduced model of Table 1.
#[derive(Serialize, Clone, Debug)]
pub struct Reduction {
    /// Number of eliminated modes `N`.
    pub eliminated: usize,
    /// Their names.
    pub eliminated_modes: Vec<String>,
    /// `truncation`, `static` or `dynamic`.
    pub method: &'static str,
    /// Its flutter, errors against the full model's.
    #[serde(flatten)]
    pub flutter: Pair,
}

/// One model of Table 3.
#[derive(Serialize, Clone, Debug)]
pub struct TimedModel {
    /// `full`, `truncation`, `static` or `dynamic`.
    pub model: &'static str,
    /// Its number of states.
    pub n_states: usize,
    /// Mean time of one root extraction.
    pub seconds_per_root_extraction: f64,
}

/// Table 3: sizes and time per root extraction.
#[derive(Serialize, Clone, Debug)]
pub struct Timing {
    /// Where the systems were assembled (the full model's open-loop flutter point, or the
    /// end of the sweep).
    pub flight: FlightCondition,
    /// Root extractions per model.
    pub repetitions: usize,
    /// Modes eliminated in the reduced models.
    pub eliminated: usize,
    /// The full model and the three reductions.
    pub models: Vec<TimedModel>,
}

/// Residualization `q_f` errors as fractions of truncation's, for one `N`.
#[derive(Serialize, Clone, Debug)]
pub struct Ratios {
    /// `N`.
    pub eliminated: usize,
    /// `|static error| / |truncation error|`.
    pub static_over_truncation: Option<f64>,
    /// `|dynamic error| / |truncation error|`.
    pub dynamic_over_truncation: Option<f64>,
}

/// The error ratios and their means over `N`.
#[derive(Serialize, Clone, Debug)]
pub struct Summary {
    /// Per `N`.
    pub per_eliminated: Vec<Ratios>,
    /// Mean of `static_over_truncation`.
    pub mean_static_over_truncation: Option<f64>,
    /// Mean of `dynamic_over_truncation`.
    pub mean_dynamic_over_truncation: Option<f64>,
}

/// One side of Table 2: the full model's flutter with one constraint set, and its fit.
#[derive(Serialize, Clone, Debug)]
pub struct ConstrainedFull {
    /// Flutter (special: errors against the regular fit's).
    #[serde(flatten)]
    pub flutter: Pair,
    /// The fit's quality.
    pub fit: FitQuality,
}

/// Table 2: the full model with regular and special constraints.
#[derive(Serialize, Clone, Debug)]
pub struct Constraints {
    /// The modes the special constraints are for (the `N` eliminated at the largest `N`).
    pub special_modes: Vec<String>,
    /// Regular constraints.
    pub regular: ConstrainedFull,
    /// Special constraints.
    pub special: ConstrainedFull,
}

/// One reduction of a special fit (the seed's Figs. 5–8).
#[derive(Serialize, Clone, Debug)]
pub struct SpecialReduction {
    /// `truncation`, `static` or `dynamic`.
    pub method: &'static str,
    /// Its flutter, errors against the full model with the same special fit.
    #[serde(flatten)]
    pub flutter: Pair,
}

/// One `N` of the special-constraint half: the fit with special constraints for the `N`
/// eliminated modes, its full model and its three reductions.
#[derive(Serialize, Clone, Debug)]
pub struct SpecialReductions {
    /// `N`.
    pub eliminated: usize,
    /// The eliminated modes, which the fit's constraints are for.
    pub eliminated_modes: Vec<String>,
    /// The special fit's quality.
    pub fit: FitQuality,
    /// The full model with this fit; errors against the full model with the regular fit
    /// (the constraints' own cost, Table 2 for this `N`).
    pub full: Pair,
    /// Truncation, static and dynamic residualization of this fit; errors against `full`.
    pub reductions: Vec<SpecialReduction>,
}

/// One `N`'s `q_f` errors with special constraints as fractions of those with regular
/// constraints (each against its own full model), per method.
#[derive(Serialize, Clone, Debug)]
pub struct SpecialOverRegular {
    /// `N`.
    pub eliminated: usize,
    /// Truncation.
    pub truncation: Option<f64>,
    /// Static residualization.
    #[serde(rename = "static")]
    pub static_residualization: Option<f64>,
    /// Dynamic residualization (the seed: about one half).
    #[serde(rename = "dynamic")]
    pub dynamic_residualization: Option<f64>,
}

/// The special/regular error ratios of one loop, per `N` and their means over `N`.
#[derive(Serialize, Clone, Debug)]
pub struct LoopComparison {
    /// `open` or `closed`.
    #[serde(rename = "loop")]
    pub loop_: &'static str,
    /// Per `N`.
    pub per_eliminated: Vec<SpecialOverRegular>,
    /// Mean of the truncation ratios.
    pub mean_truncation: Option<f64>,
    /// Mean of the static residualization ratios.
    pub mean_static: Option<f64>,
    /// Mean of the dynamic residualization ratios.
    pub mean_dynamic: Option<f64>,
}

/// The special-constraint half of the study (`--constraints special`): the seed's
/// Figs. 5–8 and the comparison with the regular half.
#[derive(Serialize, Clone, Debug)]
pub struct SpecialStudy {
    /// Per `N`: the special fit, its full model and its reductions.
    pub per_eliminated: Vec<SpecialReductions>,
    /// Residualization errors as fractions of truncation's, with special constraints
    /// (as `summary` with regular ones).
    pub summary: Summary,
    /// Special over regular `q_f` errors: the open loop, then the closed loop (with gains).
    pub special_over_regular: Vec<LoopComparison>,
}

/// The report of `asero study` (docs/study-format.md).
#[derive(Serialize, Clone, Debug)]
pub struct StudyReport {
    /// The model's name.
    pub model: String,
    /// The swept range.
    pub sweep: Sweep,
    /// Number of structural modes.
    pub n_modes: usize,
    /// The largest `N`.
    pub eliminate_up_to: usize,
    /// The full model's flutter.
    pub full: Pair,
    /// The p-k check of the full model's open-loop flutter point on the tabulated `Q(ik)`
    /// (`null` without one; absent with `--no-pk-check`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pk_check: Option<Option<PkCheckReport>>,
    /// The p-k method over the whole sweep of the full model's open loop: its crossings
    /// that the state-space search does not have (docs/flutter-format.md, "The p-k sweep
    /// check"; absent with `--no-pk-check`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pk_sweep_check: Option<crate::pk_check::PkSweepCheck>,
    /// The (regular) fit's quality.
    pub fit: FitQuality,
    /// Table 1: every `N` and method, in that order.
    pub reductions: Vec<Reduction>,
    /// Table 3.
    pub timing: Timing,
    /// The error ratios.
    pub summary: Summary,
    /// Table 2 (`--constraints special` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub constraints: Option<Constraints>,
    /// The special fits' reductions and their comparison with the regular ones
    /// (`--constraints special` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub special_reductions: Option<SpecialStudy>,
    /// The cases unstable at the start of the sweep (empty when none is).
    pub unstable_at_start: Vec<UnstableCase>,
    /// Table 4: the gust response errors of the reduced models (`null` when the model has
    /// no gust column; `table4_note` says so).
    pub table4: Option<Box<Table4>>,
    /// Why `table4` is `null` (absent when it is not).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub table4_note: Option<String>,
    /// What was studied, in words (the model file or the default model; text only).
    #[serde(skip)]
    pub label: String,
    /// The model's unit system, for the units of the text (`None`: "model units").
    #[serde(skip)]
    pub units: Option<Units>,
}

impl StudyReport {
    /// Whether the study has a closed loop (gains were given).
    fn closed(&self) -> bool {
        self.full.closed_loop.is_some()
    }

    /// The printed report.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let fit = &self.fit;
        writeln!(
            s,
            "study of {} ({} modes), {}",
            self.label,
            self.n_modes,
            crate::numbers::sweep(&self.sweep, self.units)
        )
        .unwrap();
        writeln!(
            s,
            "fit ({} aerodynamic states): normalized error {:.4e}, max term error {:.4e}",
            fit.aero_states, fit.normalized_error, fit.max_term_error
        )
        .unwrap();
        writeln!(s, "full model, open loop:   {}", self.point(self.full.open_loop)).unwrap();
        if let Some(Some(c)) = &self.pk_check {
            let u = Quantities::of(self.units);
            let [speed, pressure] = [u.velocity, u.pressure].map(|name| format!(" {name}"));
            writeln!(s, "  p-k check (tabulated Q(ik), p-k relative to state space): {}", c.text(&speed, &pressure))
                .unwrap();
        }
        if let Some(c) = &self.pk_sweep_check {
            let u = Quantities::of(self.units);
            let [speed, pressure] = [u.velocity, u.pressure].map(|name| format!(" {name}"));
            for line in c.text(&speed, &pressure).lines() {
                writeln!(s, "  {line}").unwrap();
            }
        }
        if let Some(c) = self.full.closed_loop {
            writeln!(s, "full model, closed loop: {}", self.point(c)).unwrap();
        }
        self.unstable_lines(&mut s);
        let special = if self.special_reductions.is_some() { ", regular constraints" } else { "" };
        for closed in [false, true] {
            if closed && !self.closed() {
                continue;
            }
            let title = format!("Table 1 ({}{special}): flutter errors, % of the full model", loop_name(closed));
            let reference = if closed { self.full.closed_loop.flatten() } else { self.full.open_loop };
            let rows = self
                .reductions
                .chunks(3)
                .map(|row| ErrorRow {
                    eliminated: row[0].eliminated,
                    names: row[0].eliminated_modes.join(", "),
                    reference: reference.is_some(),
                    points: std::array::from_fn(|j| pick(&row[j].flutter, closed)),
                })
                .collect();
            errors_table(&mut s, &title, rows);
        }
        if let Some(sp) = &self.special_reductions {
            self.special_tables(&mut s, sp);
        }
        if let Some(c) = &self.constraints {
            self.table2(&mut s, c);
        }
        self.table3(&mut s);
        let f = |x: Option<f64>| x.map(|x| format!("{} %", sig_digits(100.0 * x, 3))).unwrap_or_else(|| "-".into());
        writeln!(
            s,
            "\nopen-loop q_f error relative to truncation's (mean over N){special}: static {}, dynamic {}",
            f(self.summary.mean_static_over_truncation),
            f(self.summary.mean_dynamic_over_truncation)
        )
        .unwrap();
        if let Some(sp) = &self.special_reductions {
            writeln!(
                s,
                "open-loop q_f error relative to truncation's (mean over N), special constraints: static {}, dynamic {}",
                f(sp.summary.mean_static_over_truncation),
                f(sp.summary.mean_dynamic_over_truncation)
            )
            .unwrap();
            let r = |x: Option<f64>| x.map(|x| sig_digits(x, 3)).unwrap_or_else(|| "-".into());
            for c in &sp.special_over_regular {
                writeln!(
                    s,
                    "{}-loop q_f error, special / regular constraints (mean over N): truncation {}, static {}, dynamic {} (the seed: dynamic about 0.5, the others about 1)",
                    c.loop_,
                    r(c.mean_truncation),
                    r(c.mean_static),
                    r(c.mean_dynamic)
                )
                .unwrap();
            }
        }
        match (&self.table4, &self.table4_note) {
            (Some(t), _) => s.push_str(&t.text(self.units)),
            (None, Some(why)) => writeln!(s, "\nTable 4 omitted: {why}").unwrap(),
            (None, None) => {}
        }
        s
    }

    /// The cases unstable within the table, one line each; the reduced models'
    /// instabilities beyond the table (the fit's extrapolation, repeated by every
    /// reduction) as a count.
    fn unstable_lines(&self, s: &mut String) {
        let (listed, counted): (Vec<&UnstableCase>, Vec<&UnstableCase>) =
            self.unstable_at_start.iter().partition(|u| u.model == "full" || u.within_table());
        for u in listed {
            let roots: Vec<String> = u
                .roots
                .iter()
                .map(|r| {
                    let beyond = if r.beyond_table { ", beyond the tabulated k: the fit extrapolates" } else { "" };
                    format!(
                        "{} (Re p = {} 1/s, omega = {} rad/s ({} Hz), k = {}{beyond})",
                        r.branch,
                        sig(r.re),
                        sig(r.omega),
                        sig(r.hz),
                        sig(r.k)
                    )
                })
                .collect();
            writeln!(s, "unstable at the start of the sweep: {}, {} loop: {}", u.model, u.loop_, roots.join(", "))
                .unwrap();
        }
        if !counted.is_empty() {
            writeln!(
                s,
                "unstable at the start of the sweep beyond the tabulated k (the fit extrapolates): {} reduced-model case(s) more, listed in --json",
                counted.len()
            )
            .unwrap();
        }
    }

    /// Table 1's special block (the seed's Figs. 5–8 as numbers) and the special fits.
    fn special_tables(&self, s: &mut String, sp: &SpecialStudy) {
        for closed in [false, true] {
            if closed && !self.closed() {
                continue;
            }
            let title = format!(
                "Table 1 ({}, special constraints, one fit per N for its eliminated modes): flutter errors, % of the full model with the same fit",
                loop_name(closed)
            );
            let rows = sp
                .per_eliminated
                .iter()
                .map(|r| ErrorRow {
                    eliminated: r.eliminated,
                    names: r.eliminated_modes.join(", "),
                    reference: pick(&r.full, closed).is_some(),
                    points: std::array::from_fn(|j| pick(&r.reductions[j].flutter, closed)),
                })
                .collect();
            errors_table(s, &title, rows);
        }
        writeln!(s, "\nspecial fits (the full model with each, % of the full model with the regular fit):").unwrap();
        let mut head = vec![
            ("N", Align::Right),
            ("normalized error", Align::Right),
            ("max term error", Align::Right),
            ("q open", Align::Right),
            ("w open", Align::Right),
        ];
        if self.closed() {
            head.extend([("q closed", Align::Right), ("w closed", Align::Right)]);
        }
        head.push(("status", Align::Left));
        let mut t = Table::new(&head).indented("  ");
        let cell = |p: Option<PointReport>, q: bool| match p {
            Some(p) => match if q { p.q_error_pct } else { p.omega_error_pct } {
                Some(e) => signed(e),
                None => "-".into(),
            },
            None => "none".into(),
        };
        for r in &sp.per_eliminated {
            let mut cells = vec![
                r.eliminated.to_string(),
                format!("{:.4e}", r.fit.normalized_error),
                format!("{:.4e}", r.fit.max_term_error),
                cell(r.full.open_loop, true),
                cell(r.full.open_loop, false),
            ];
            if let Some(c) = r.full.closed_loop {
                cells.extend([cell(c, true), cell(c, false)]);
            }
            cells.push(r.fit.status.map_or("(fit file)", |st| st.as_str()).into());
            t.row(cells);
        }
        s.push_str(&t.render());
    }

    fn table2(&self, s: &mut String, c: &Constraints) {
        let shift = |x: Option<PointReport>| match x {
            Some(PointReport { q_error_pct: Some(q), omega_error_pct: Some(w), .. }) => {
                format!("  (q_f {} %, omega_f {} % of regular)", signed(q), signed(w))
            }
            _ => String::new(),
        };
        writeln!(
            s,
            "\nTable 2: full model with regular and special constraints (special: {})",
            c.special_modes.join(", ")
        )
        .unwrap();
        writeln!(s, "  regular, open loop:   {}", self.point(c.regular.flutter.open_loop)).unwrap();
        writeln!(
            s,
            "  special, open loop:   {}{}",
            self.point(c.special.flutter.open_loop),
            shift(c.special.flutter.open_loop)
        )
        .unwrap();
        if let (Some(r), Some(sp)) = (c.regular.flutter.closed_loop, c.special.flutter.closed_loop) {
            writeln!(s, "  regular, closed loop: {}", self.point(r)).unwrap();
            writeln!(s, "  special, closed loop: {}{}", self.point(sp), shift(sp)).unwrap();
        }
        writeln!(s, "  fit errors ({} aerodynamic states; the special constraints fix more coefficients, so their fit is poorer):", c.regular.fit.aero_states).unwrap();
        let mut t = Table::new(&[
            ("fit", Align::Left),
            ("normalized error", Align::Right),
            ("max term error", Align::Right),
            ("status", Align::Left),
        ])
        .indented("    ");
        for (name, q) in [("regular", &c.regular.fit), ("special", &c.special.fit)] {
            let status = q.status.map_or("(fit file)", |st| st.as_str());
            t.row(vec![
                name.into(),
                format!("{:.4e}", q.normalized_error),
                format!("{:.4e}", q.max_term_error),
                status.into(),
            ]);
        }
        s.push_str(&t.render());
    }

    fn table3(&self, s: &mut String) {
        let t = &self.timing;
        let u = Quantities::of(self.units);
        writeln!(
            s,
            "\nTable 3: size and time per root extraction ({} eliminated; {} repetitions at q = {} {}, V = {} {})",
            t.eliminated,
            t.repetitions,
            sig(t.flight.q),
            u.pressure,
            sig(t.flight.velocity),
            u.velocity
        )
        .unwrap();
        let mut table = Table::new(&[("model", Align::Left), ("n", Align::Right), ("ms per extraction", Align::Right)]);
        for m in &t.models {
            table.row(vec![m.model.into(), m.n_states.to_string(), sig_digits(m.seconds_per_root_extraction * 1e3, 4)]);
        }
        s.push_str(&table.render());
    }

    /// A flutter point in words, with units: `q_f = … Pa, V_f = … m/s, omega_f = … rad/s
    /// (… Hz)`.
    fn point(&self, p: Option<PointReport>) -> String {
        let u = Quantities::of(self.units);
        match p {
            Some(p) => format!(
                "q_f = {} {}, V_f = {} {}, omega_f = {} rad/s ({} Hz)",
                sig(p.q),
                u.pressure,
                sig(p.velocity),
                u.velocity,
                sig(p.omega),
                sig(p.omega / (2.0 * std::f64::consts::PI))
            ),
            None => "no flutter in range".into(),
        }
    }
}

/// `open loop` or `closed loop`.
fn loop_name(closed: bool) -> &'static str {
    if closed { "closed loop" } else { "open loop" }
}

/// The open- or closed-loop point of a pair.
fn pick(p: &Pair, closed: bool) -> Option<PointReport> {
    if closed { p.closed_loop.flatten() } else { p.open_loop }
}

/// One row of an error table: `N`, the eliminated modes, whether the reference has a
/// flutter point, and the three methods' points (with their errors).
struct ErrorRow {
    eliminated: usize,
    names: String,
    reference: bool,
    points: [Option<PointReport>; 3],
}

/// A table of Table 1's form: the `q_f` and `ω_f` errors of the three methods per `N`
/// (`none`: no flutter in range; `-`: the reference has none).
fn errors_table(s: &mut String, title: &str, rows: Vec<ErrorRow>) {
    writeln!(s, "\n{title} (q: dynamic pressure, w: frequency)").unwrap();
    let mut t = Table::new(&[
        ("N", Align::Right),
        ("q trunc", Align::Right),
        ("q static", Align::Right),
        ("q dynamic", Align::Right),
        ("w trunc", Align::Right),
        ("w static", Align::Right),
        ("w dynamic", Align::Right),
        ("eliminated", Align::Left),
    ]);
    for row in rows {
        let cell = |p: Option<PointReport>, q: bool| match (p, row.reference) {
            (Some(p), true) => percent(if q { p.q_error_pct } else { p.omega_error_pct }.expect("error vs reference")),
            (None, _) => "none".to_string(),
            _ => "-".to_string(),
        };
        let mut cells = vec![row.eliminated.to_string()];
        cells.extend(
            [true, false].into_iter().flat_map(|q| (0..3).map(move |j| (j, q))).map(|(j, q)| cell(row.points[j], q)),
        );
        cells.push(row.names.clone());
        t.row(cells);
    }
    s.push_str(&t.render());
}

/// A percentage error of Table 1: four decimals (the seed's tables have two to three
/// significant digits; the errors here go down to 1e-4 %), in exponent form beyond 1e6.
fn percent(x: f64) -> String {
    if x.abs() < crate::numbers::PLAIN_MAX { format!("{x:.4}") } else { sig(x) }
}

/// A signed percentage: `+1.7545`, `-18.09`.
fn signed(x: f64) -> String {
    let text = percent(x);
    if x >= 0.0 { format!("+{text}") } else { text }
}
