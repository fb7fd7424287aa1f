//! `asero flutter`: root loci, flutter and divergence points by the state-space method
//! (and, where `asero-flutter` provides them, the p-k and k methods on the tabulated data).
//!
//! Every method's result becomes one [`FlutterReport`]: `--json` serializes it (the schema
//! of docs/flutter-format.md) and [`FlutterReport::text`] prints it.

use crate::acquire::{gains_for, prepare};
use crate::args::{FitSource, PlotArgs, SweepArgs};
use crate::conditions::sea_level_density;
use crate::numbers::{MODEL_UNITS, unit_suffix};
use crate::numbers::{sig, sig_range};
use crate::pk_check::PkCheckReport;
use crate::table::{Align, Table};
use crate::vgf_table::unit_names;
use anyhow::{Result, bail};
use asero_flutter::kmethod::KDiagnostics;
use asero_flutter::pk::{AmbiguousStep, ExcludedCrossing, Exclusion, FlutterError, PkDiagnostics};
use asero_flutter::vgf::VgfTable;
use asero_flutter::{
    Direction, DivergencePoint, FlutterPoint, FlutterSearch, ForcedLeg, LocusSettings, SearchDiagnostics, SearchError,
    Status, Sweep, SweepProgress, UnstableRoot, flutter_search_with_progress,
};
use asero_model::Model;
use asero_statespace::Assembler;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

/// `asero flutter MODEL.. [--batch FILE] [fit source] (--velocity V --q-max Q | --density
/// RHO --v-max V) ...`.
#[derive(clap::Args, Clone, Debug)]
pub struct FlutterArgs {
    /// The model file(s): several are solved with the same options, in parallel, each
    /// report in the order given, then a summary (`--json`: an array in that order).
    #[arg(value_name = "MODEL", required_unless_present = "batch")]
    pub models: Vec<PathBuf>,
    /// A file listing model files, one per line (`#` starts a comment; blank lines are
    /// skipped; a relative path is relative to the list's folder), after any MODEL given.
    #[arg(long, value_name = "FILE")]
    pub batch: Option<PathBuf>,
    /// The one model this run works on (set from `models` for each model).
    #[arg(skip)]
    pub model: PathBuf,
    /// Where the aerodynamic fit comes from.
    #[command(flatten)]
    pub fit: FitSource,
    /// The swept range.
    #[command(flatten)]
    pub sweep: SweepArgs,
    /// Flight conditions: altitudes, EAS, the matched-point analysis.
    #[command(flatten)]
    pub conditions: crate::conditions::ConditionArgs,
    /// Closed-loop gains G_c (n_u x n_y, row by row; n_u values for one sensor; each in
    /// [-1e6, 1e6]).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = crate::limits::gain)]
    pub gains: Option<Vec<f64>>,
    /// Upper end of the frequency range of interest, rad/s, in (0, 1e8] (default: k_max V /
    /// b, the largest tabulated k at the crossing's speed).
    #[arg(long, allow_hyphen_values = true, value_parser = crate::limits::omega_max)]
    pub omega_max: Option<f64>,
    /// Write the V-g-f table (every method: one row per branch and point; the columns of
    /// --vgf, units in the header names) to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub loci: Option<PathBuf>,
    /// Print the V-g-f table per branch (every method): V, density, q, the root p, g
    /// (Nastran's, g > 0 unstable), zeta (> 0 stable), f in Hz, omega in rad/s, k.
    #[arg(long)]
    pub vgf: bool,
    /// Print JSON (a stable interface, docs/flutter-format.md).
    #[arg(long)]
    pub json: bool,
    /// Method: the state-space model with the fit (default), or the p-k / k method on the
    /// tabulated Q(ik) (no fit; open loop only; cubic-spline interpolation in k).
    #[arg(long, value_enum, default_value_t = MethodArg::Statespace)]
    pub method: MethodArg,
    /// Plots (docs/plots.md): `root-locus` (state space) and `damping-frequency` (every
    /// method).
    #[command(flatten)]
    pub plots: PlotArgs,
    /// Skip the p-k checks. By default each flutter and divergence point of an open-loop
    /// state-space search is checked by the p-k method on the tabulated Q(ik) near it (a
    /// few solves): the difference is printed, written to --json as `pk_check`, and above
    /// 0.5 % warned about with its likely cause; and the p-k method is run over the whole
    /// sweep (at most 5000 eigen-solves), its crossings the state space does not have
    /// printed, warned about and written as `pk_sweep_check`.
    #[arg(long)]
    pub no_pk_check: bool,
}

/// The `--method` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MethodArg {
    /// State-space model (Eqs. 4-14) with the rational fit.
    Statespace,
    /// Nastran-style p-k method on the tabulated Q(ik).
    Pk,
    /// k-method (V-g) on the tabulated Q(ik).
    K,
}

/// The flutter search of the options: the open loop, or the closed loop with `--gains`.
pub fn search(asm: &Assembler, sweep: Sweep, gains: Option<&[f64]>, settings: &LocusSettings) -> Result<FlutterSearch> {
    // Progress in per-mille of the sweep range (stderr, terminal only; see `progress`).
    let reporter = crate::progress::Reporter::new("flutter sweep", 1000);
    let name = crate::labels::swept_symbol(&sweep);
    let mut report = |p: SweepProgress| {
        reporter.tick(
            (p.fraction * 1000.0).round() as u64,
            &format!("{} points, at {name} = {:.6e}", p.points, p.parameter),
        )
    };
    let result: Result<FlutterSearch, SearchError> = match gains {
        Some(g) => {
            let gains = gains_for(&asm.assemble(sweep.flight(sweep.bounds().0)?)?, g)?;
            flutter_search_with_progress(&asero_flutter::ClosedLoop { open: asm, gains }, sweep, settings, &mut report)
        }
        None => flutter_search_with_progress(asm, sweep, settings, &mut report),
    };
    reporter.finish("")?;
    Ok(result?)
}

/// The counters behind a method's status.
#[derive(Serialize, Clone, Debug)]
#[serde(untagged)]
pub enum Counters {
    /// The state-space search.
    StateSpace(SearchDiagnostics),
    /// p-k.
    Pk(PkDiagnostics),
    /// k.
    K(KDiagnostics),
}

/// A flutter or divergence point of the report, with its p-k check.
#[derive(Serialize, Clone, Debug)]
pub struct Checked<P> {
    /// The point (its fields at the top level of the entry).
    #[serde(flatten)]
    pub point: P,
    /// State space: the p-k check of the point (docs/flutter-format.md); absent with
    /// `--no-pk-check` and for the p-k and k methods, `null` where it cannot be done (a
    /// closed loop).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pk_check: Option<Option<PkCheckReport>>,
    /// Divergence: the name of the tracked branch, where the point is named by the mode of
    /// its static deformation and the tracked branch had another name (state space:
    /// `lag 1` for HA145B's `mode 1`); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tracked_branch: Option<String>,
    /// Divergence: the strain-energy share of the mode that names the point in its static
    /// deformation (below one half, [`asero_flutter::MIN_SHARE`], the deformation is mixed
    /// and the mode holds the most of it); absent where the point is not named by its mode
    /// (a closed loop).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub deformation_share: Option<f64>,
}

impl<P: Clone> Checked<P> {
    fn unchecked(points: &[P]) -> Vec<Checked<P>> {
        points
            .iter()
            .map(|p| Checked { point: p.clone(), pk_check: None, tracked_branch: None, deformation_share: None })
            .collect()
    }
}

/// Names each divergence point by the structural mode of its static deformation
/// ([`asero_flutter::divergence_mode`]), so that every method names it the same; the
/// tracked branch's name is kept in `tracked_branch` where it differs.
fn name_divergence(model: &Model, points: &mut [Checked<DivergencePoint>]) {
    for d in points {
        if let Some(m) = asero_flutter::divergence_mode(model, d.point.q, d.point.velocity) {
            d.deformation_share = Some(m.share);
            if m.name != d.point.branch {
                d.tracked_branch = Some(std::mem::replace(&mut d.point.branch, m.name));
            }
        }
    }
}

/// Where an untracked divergence lies: `at q = …`, or the step it was not refined in.
fn untracked_at(u: &asero_flutter::pk::UntrackedRoot, q_unit: &str) -> String {
    match u.within {
        None => format!("at q = {}{q_unit}", sig(u.q)),
        Some([a, b]) => {
            let (a, b) = sig_range(a, b);
            format!("between q = {a} and {b}{q_unit} (not refined: the determinant is not finite inside the step)")
        }
    }
}

/// The warning of a p-k real root no tracked branch shows (`speed_unit` and `q_unit` with
/// their leading space, or empty).
fn untracked_line(u: &asero_flutter::pk::UntrackedRoot, speed_unit: &str, q_unit: &str) -> String {
    use asero_flutter::pk::UntrackedKind;
    let (what, how) = match u.kind {
        UntrackedKind::Divergence { direction } => {
            let at = untracked_at(u, q_unit);
            (
                format!(
                    "the divergence {} {at}, V = {}{speed_unit}",
                    if direction == Direction::Destabilizing { "onset" } else { "end" },
                    sig(u.velocity)
                ),
                "found where the p-k equations' determinant at p = 0 (of K - q Re Q(0); a rigid-body mode's column, if \
                 any, by its damping) changes sign while no tracked root crosses zero, and by eigen-solves at k = 0",
            )
        }
        UntrackedKind::DivergenceInAmbiguousStep { direction } => {
            let at = untracked_at(u, q_unit);
            return format!(
                "warning: the divergence {} {at}, V = {}{speed_unit} (its eigenvector mostly {}) lies in a step the \
                 p-k tracking accepted as ambiguous, where no branch's crossing shows it: found where the p-k \
                 equations' determinant at p = 0 (of K - q Re Q(0); a rigid-body mode's column, if any, by its \
                 damping) changes sign, and by eigen-solves at k = 0 on either side; the V-g-f table does not show it",
                if direction == Direction::Destabilizing { "onset" } else { "end" },
                sig(u.velocity),
                u.branch
            );
        }
        UntrackedKind::UnstableAtStart => (
            format!("the real root p = {} 1/s unstable at the start", sig(u.re.unwrap_or(f64::NAN))),
            "found by an eigen-solve at k = 0 at the first point",
        ),
    };
    format!(
        "warning: {what} is a root no p-k branch follows (its eigenvector mostly {}; each branch follows one \
         root of its mode: a rigid-body mode's stays at p = 0, a pair split on the real axis leaves its second \
         root): {how}; the V-g-f table does not show it",
        u.branch
    )
}

/// The report of `asero flutter`, every method: `--json` is this value
/// (docs/flutter-format.md), the text is [`FlutterReport::text`].
#[derive(Serialize, Clone, Debug)]
pub struct FlutterReport {
    /// `statespace`, `pk` or `k`.
    pub method: &'static str,
    /// The swept range.
    pub sweep: Sweep,
    /// Flutter crossings (onsets and ends) in the range.
    pub flutter: Vec<Checked<FlutterPoint>>,
    /// Divergence crossings (empty for the k method).
    pub divergence: Vec<Checked<DivergencePoint>>,
    /// State space: crossings above the tabulated `k` (the fit extrapolates there).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beyond_range: Option<Vec<FlutterPoint>>,
    /// State space: real roots that change sign through infinity (`M̄_s` singular), not
    /// divergence.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub through_infinity: Option<Vec<DivergencePoint>>,
    /// p-k and k: crossings not reported, with the reason.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub excluded: Option<Vec<ExcludedCrossing>>,
    /// p-k: per branch with roots above the table, their speed range (once per branch).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beyond_table: Option<Vec<asero_flutter::pk::BeyondTableRange>>,
    /// p-k: real roots in the right half plane that no tracked branch shows (also in
    /// `divergence` or `unstable_at_start`; they flag the status).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub untracked: Option<Vec<asero_flutter::pk::UntrackedRoot>>,
    /// p-k and k: the steps accepted as ambiguous (what flags the status), where and
    /// between which roots.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ambiguous: Option<Vec<AmbiguousStep>>,
    /// State space: the steps forced at the minimum size (what flags the status), where.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub forced: Option<Vec<asero_flutter::ForcedStep>>,
    /// Roots already unstable at the first point of the sweep (`branch`, `re` in 1/s,
    /// `omega` in rad/s, `hz`): an instability the range does not show as a crossing.
    pub unstable_at_start: Vec<UnstableRoot>,
    /// How the method ended: `converged`, `flagged` or `not_converged`
    /// (docs/flutter-format.md).
    pub status: Status,
    /// The counters behind the status.
    pub diagnostics: Counters,
    /// The V-g-f table of every branch over the sweep (docs/flutter-format.md, "V-g-f
    /// tables").
    pub vgf: VgfTable,
    /// State space: the p-k method over the whole sweep, its crossings that no point's
    /// `pk_check` found (docs/flutter-format.md, "p-k sweep check"); absent with
    /// `--no-pk-check`, for a closed loop and for the p-k and k methods.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pk_sweep_check: Option<crate::pk_check::PkSweepCheck>,
    /// State space: the number of points of the locus (text only).
    #[serde(skip)]
    pub points: usize,
    /// The unit names of speed, density and pressure (text only; `model units` when the
    /// model states none).
    #[serde(skip)]
    pub units: [&'static str; 3],
}

impl FlutterReport {
    /// The report of a state-space search of `model`; `closed`: a closed loop, whose
    /// divergence points keep their tracked names (the open-loop `K − q Q(0)` does not
    /// describe their static deformation).
    pub fn statespace(r: &FlutterSearch, model: &Model, closed: bool) -> FlutterReport {
        let mut report = FlutterReport {
            method: "statespace",
            sweep: r.locus.sweep,
            flutter: Checked::unchecked(&r.flutter),
            divergence: Checked::unchecked(&r.divergence),
            beyond_range: Some(r.beyond_range.clone()),
            through_infinity: Some(r.through_infinity.clone()),
            excluded: None,
            beyond_table: None,
            untracked: None,
            ambiguous: None,
            forced: Some(r.forced.clone()),
            unstable_at_start: r.unstable_at_start.clone(),
            status: r.status,
            diagnostics: Counters::StateSpace(r.diagnostics.clone()),
            vgf: VgfTable::from_search(r, model, sea_level_density(model)),
            pk_sweep_check: None,
            points: r.locus.points.len(),
            units: unit_names(model),
        };
        if !closed {
            name_divergence(model, &mut report.divergence);
        }
        report
    }

    /// The report of a p-k solution of `model`.
    pub fn pk(r: &asero_flutter::pk::PkResult, model: &Model) -> FlutterReport {
        let mut report = FlutterReport {
            method: "pk",
            sweep: r.sweep,
            flutter: Checked::unchecked(&r.flutter),
            divergence: Checked::unchecked(&r.divergence),
            beyond_range: None,
            through_infinity: None,
            excluded: Some(r.excluded.clone()),
            beyond_table: Some(r.beyond_table.clone()),
            untracked: Some(r.untracked.clone()),
            ambiguous: Some(r.ambiguous_steps()),
            forced: None,
            unstable_at_start: r.unstable_at_start.clone(),
            status: r.status,
            diagnostics: Counters::Pk(r.diagnostics),
            vgf: VgfTable::from_pk(r, model, sea_level_density(model)),
            pk_sweep_check: None,
            points: 0,
            units: unit_names(model),
        };
        name_divergence(model, &mut report.divergence);
        report
    }

    /// The report of a k-method solution of `model`.
    pub fn k(r: &asero_flutter::kmethod::KResult, model: &Model) -> FlutterReport {
        FlutterReport {
            method: "k",
            sweep: r.sweep,
            flutter: Checked::unchecked(&r.flutter),
            divergence: Vec::new(),
            beyond_range: None,
            through_infinity: None,
            excluded: Some(r.excluded.clone()),
            beyond_table: None,
            untracked: None,
            ambiguous: Some(r.ambiguous_steps()),
            forced: None,
            unstable_at_start: r.unstable_at_start.clone(),
            status: r.status,
            diagnostics: Counters::K(r.diagnostics),
            vgf: VgfTable::from_k(r, model, sea_level_density(model)),
            pk_sweep_check: None,
            points: 0,
            units: unit_names(model),
        }
    }

    /// The printed report: the flutter table, divergence, crossings beyond the table, and
    /// the work summary (state space) or the status with its counters (p-k, k).
    pub fn text(&self) -> String {
        let mut s = String::new();
        if self.method != "statespace" {
            writeln!(s, "{} method on the tabulated Q(ik)", self.method).unwrap();
        }
        for line in unstable_lines(&self.unstable_at_start, self.method) {
            writeln!(s, "{line}").unwrap();
        }
        self.flutter_table(&mut s);
        // Unit names with their leading space, or nothing in model units (the table's header
        // says `model units` once).
        let [velocity_unit, _, pressure_unit] = self.units;
        let (speed_unit, q_unit) = (unit_suffix(velocity_unit), unit_suffix(pressure_unit));
        for Checked { point: d, tracked_branch, deformation_share, .. } in &self.divergence {
            let what = if d.direction == Direction::Destabilizing { "onset" } else { "end" };
            let mixed = deformation_share
                .filter(|&s| s < asero_flutter::MIN_SHARE)
                .map(|s| format!("mixed deformation: {:.0} % of its strain energy", 100.0 * s));
            let tracked = tracked_branch.as_ref().map(|t| format!("tracked as {t}"));
            let notes: Vec<String> = mixed.into_iter().chain(tracked).collect();
            let tracked = if notes.is_empty() { String::new() } else { format!(" ({})", notes.join("; ")) };
            writeln!(
                s,
                "divergence {what}: branch {}{tracked} at q = {}{q_unit}, V = {}{speed_unit}",
                d.branch,
                sig(d.q),
                sig(d.velocity)
            )
            .unwrap();
        }
        self.pk_check_lines(&mut s, &speed_unit, &q_unit);
        self.pk_sweep_lines(&mut s, &speed_unit, &q_unit);
        for u in self.untracked.iter().flatten() {
            writeln!(s, "{}", untracked_line(u, &speed_unit, &q_unit)).unwrap();
        }
        self.excluded_lines(&mut s, &speed_unit, &q_unit);
        for b in self.beyond_table.iter().flatten() {
            let range = if b.v_min == b.v_max {
                format!("V = {}{speed_unit}", sig(b.v_min))
            } else {
                format!("V = {} to {}{speed_unit}", sig(b.v_min), sig(b.v_max))
            };
            writeln!(
                s,
                "beyond the table: branch {} at {} point(s), {range}, asks for k up to {} (the table ends at {}): \
                 solved with Q at the top of the table, not valid p-k roots",
                b.branch,
                b.points,
                sig(b.k_wanted_max),
                sig(b.k_max)
            )
            .unwrap();
        }
        for d in self.through_infinity.iter().flatten() {
            writeln!(
                s,
                "not divergence: branch {} changes sign through infinity at q = {}{q_unit}, V = {}{speed_unit} (the mass \
                 matrix M_s + q (b/V)^2 A_s2 of the fit is singular there: its apparent mass cancels the structure's; \
                 the model is not valid beyond)",
                d.branch,
                sig(d.q),
                sig(d.velocity)
            )
            .unwrap();
        }
        for f in self.beyond_range.iter().flatten() {
            writeln!(
                s,
                "beyond the tabulated k (not flutter: the fit extrapolates): branch {} crosses at q = {}{q_unit}, \
                 omega = {} rad/s ({} Hz), k = {}",
                f.branch,
                sig(f.q),
                sig(f.omega),
                sig(f.omega / std::f64::consts::TAU),
                sig(f.k)
            )
            .unwrap();
        }
        for line in self.ambiguous.iter().flatten().map(|a| ambiguous_line(a, &speed_unit, &q_unit)) {
            writeln!(s, "{line}").unwrap();
        }
        for line in self.forced.iter().flatten().map(|f| forced_line(f, &speed_unit, &q_unit)) {
            writeln!(s, "{line}").unwrap();
        }
        self.status_lines(&mut s, &speed_unit, &q_unit);
        s
    }

    /// The closing lines: the status with its counters, and what stopped or did not
    /// converge.
    fn status_lines(&self, s: &mut String, speed_unit: &str, q_unit: &str) {
        match &self.diagnostics {
            Counters::StateSpace(st) => {
                writeln!(
                    s,
                    "status: {} ({} eigenvalue solves, {} points, {} forced steps{})",
                    self.status,
                    st.eigen_solves,
                    self.points,
                    st.forced_steps,
                    if st.truncated { ", TRUNCATED at max_points" } else { "" }
                )
                .unwrap();
                if st.unconverged_refinements > 0 {
                    writeln!(
                        s,
                        "warning: {} crossing(s) did not converge to the refinement tolerance",
                        st.unconverged_refinements
                    )
                    .unwrap();
                }
            }
            counters => {
                if let Some(line) = self.budget_warning(speed_unit, q_unit) {
                    writeln!(s, "{line}").unwrap();
                }
                // The counters behind the status (a `flagged` status says which points to look at).
                let counts = serde_json::to_value(counters).expect("counters serialize");
                let counts: Vec<String> =
                    counts.as_object().map(|m| m.iter().map(|(k, v)| format!("{k} {v}")).collect()).unwrap_or_default();
                writeln!(s, "status: {} ({})", self.status, counts.join(", ")).unwrap();
            }
        }
    }

    /// The p-k and k methods' crossings not called flutter, a line each (`speed_unit` and
    /// `q_unit` with their leading space, or empty).
    fn excluded_lines(&self, s: &mut String, speed_unit: &str, q_unit: &str) {
        for e in self.excluded.iter().flatten() {
            let why = match e.reason {
                Exclusion::BeyondTable { k_wanted } => {
                    format!("its root asks for k = {} above the table", sig(k_wanted))
                }
                Exclusion::NotConverged => "the k iteration did not converge there".to_string(),
                Exclusion::RefinementFailed => "the refinement could not evaluate the branch".to_string(),
                Exclusion::NoZeroCrossing => {
                    writeln!(
                        s,
                        "not divergence: branch {}'s real root changes sign at V = {}{speed_unit}, q = {}{q_unit}, but \
                         the p-k equations' determinant at p = 0 keeps its sign across the step: no root crossed zero \
                         there (the branch jumped between roots, or met another real root)",
                        e.branch,
                        sig(e.velocity),
                        sig(e.q)
                    )
                    .unwrap();
                    continue;
                }
                Exclusion::OneRootTwoBranches if e.k > 0.0 => {
                    writeln!(
                        s,
                        "not flutter: branch {}'s crossing at V = {}{speed_unit}, q = {}{q_unit} (k = {}) is another \
                         branch's, listed above, at the same q and frequency: one root, taken by both branches",
                        e.branch,
                        sig(e.velocity),
                        sig(e.q),
                        sig(e.k)
                    )
                    .unwrap();
                    continue;
                }
                Exclusion::OneRootTwoBranches => {
                    writeln!(
                        s,
                        "not divergence: branch {}'s real root changes sign at V = {}{speed_unit}, q = {}{q_unit}, where \
                         another branch's real root changes sign the other way while the p-k equations' determinant at \
                         p = 0 changes sign only once: one root crossed, taken by both branches (the count of unstable \
                         real roots on either side keeps the other's)",
                        e.branch,
                        sig(e.velocity),
                        sig(e.q)
                    )
                    .unwrap();
                    continue;
                }
                Exclusion::AtDivergence { omega } => {
                    writeln!(
                        s,
                        "not flutter: branch {} changes damping sign at V = {}{speed_unit}, q = {}{q_unit} at omega = {} \
                         rad/s (k = {}), far below every structural frequency and the first tabulated k > 0, within 1 % \
                         of q where a real root crosses p = 0: the divergence there (listed above), not an oscillation",
                        e.branch,
                        sig(e.velocity),
                        sig(e.q),
                        sig(omega),
                        sig(e.k)
                    )
                    .unwrap();
                    continue;
                }
                Exclusion::Jump { zeta } => {
                    writeln!(
                        s,
                        "not flutter: branch {}'s damping changes sign at V = {}{speed_unit}, q = {}{q_unit} by a jump, \
                         not through zero: its root there has zeta = {} (the branch took another root inside an \
                         ambiguous step, listed below)",
                        e.branch,
                        sig(e.velocity),
                        sig(e.q),
                        sig(zeta)
                    )
                    .unwrap();
                    continue;
                }
                Exclusion::DirectionUndetermined => {
                    writeln!(
                        s,
                        "neutral point of undecided direction: branch {} at V = {}{speed_unit}, q = {}{q_unit} (the k method cannot tell its unstable side; --method pk decides it)",
                        e.branch,
                        sig(e.velocity),
                        sig(e.q)
                    )
                    .unwrap();
                    continue;
                }
            };
            writeln!(
                s,
                "not flutter: branch {} changes damping sign at V = {}{speed_unit}, q = {}{q_unit} ({why})",
                e.branch,
                sig(e.velocity),
                sig(e.q)
            )
            .unwrap();
        }
    }

    fn flutter_table(&self, s: &mut String) {
        if self.flutter.is_empty() {
            let undecided = self.excluded.iter().flatten().any(|e| e.reason == Exclusion::DirectionUndetermined);
            if undecided && self.unstable_at_start.iter().all(|u| u.beyond_table) {
                writeln!(s, "no flutter onset decided in range (a neutral point's direction is undecided: below)")
                    .unwrap();
            } else if self.unstable_at_start.iter().all(|u| u.beyond_table) {
                writeln!(s, "no flutter in range").unwrap();
            } else {
                writeln!(s, "no flutter crossing in range: the system is already unstable at its start (above)")
                    .unwrap();
            }
            return;
        }
        let unit = |name: &str, u: &str| if u == MODEL_UNITS { name.to_string() } else { format!("{name} ({u})") };
        let [velocity, density, pressure] = self.units;
        let mut t = Table::new(&[
            ("branch", Align::Left),
            (&unit("q", pressure), Align::Right),
            ("omega (rad/s)", Align::Right),
            ("f (Hz)", Align::Right),
            (&unit("V", velocity), Align::Right),
            (&unit("density", density), Align::Right),
            ("k", Align::Right),
            ("direction", Align::Left),
        ]);
        for Checked { point: f, .. } in &self.flutter {
            let dir = match f.direction {
                Direction::Destabilizing => match f.restabilizes_at_q {
                    Some(q) => format!("onset (hump: stable again at q = {})", sig(q)),
                    None => "onset".into(),
                },
                Direction::Stabilizing => "end".into(),
            };
            t.row(vec![
                f.branch.clone(),
                sig(f.q),
                sig(f.omega),
                sig(f.omega / std::f64::consts::TAU),
                sig(f.velocity),
                sig(f.density),
                sig(f.k),
                dir,
            ]);
        }
        s.push_str(&t.render());
    }
}

/// The text line of one forced step: where it was (on the sweep between two speeds; on a
/// lead-in, which the locus does not record, between two `q` or two fractions of the gains).
fn forced_line(f: &asero_flutter::ForcedStep, speed_unit: &str, q_unit: &str) -> String {
    let (q0, q1) = sig_range(f.from.q, f.to.q);
    let where_ = match f.leg {
        // A q sweep: the speed is fixed.
        ForcedLeg::Sweep if f.from.velocity == f.to.velocity => {
            format!("at V = {}{speed_unit}, between q = {q0} and {q1}{q_unit}", sig(f.from.velocity))
        }
        ForcedLeg::Sweep => {
            let (v0, v1) = sig_range(f.from.velocity, f.to.velocity);
            format!("between V = {v0} and {v1}{speed_unit} (q = {q0} to {q1}{q_unit})")
        }
        ForcedLeg::PressureLeadIn => format!(
            "on the lead-in from q = 0 at V = {}{speed_unit} (not in the locus), between q = {q0} and {q1}{q_unit}",
            sig(f.from.velocity)
        ),
        ForcedLeg::GainLeadIn { from, to } => {
            let (g0, g1) = sig_range(from, to);
            format!(
                "on the lead-in of the gains at q = 0, V = {}{speed_unit} (not in the locus), between {g0} and {g1} \
                 of their values",
                sig(f.from.velocity)
            )
        }
    };
    format!(
        "forced step: {where_}: the roots did not match unambiguously at the smallest step; a branch may have \
         switched roots there"
    )
}

/// The text's line for an ambiguous step (`speed_unit` and `q_unit` with their leading
/// space, or empty).
fn ambiguous_line(a: &AmbiguousStep, speed_unit: &str, q_unit: &str) -> String {
    // A point without a finite `g`: a real root (p-k, `g = ±∞`; the k method at fixed
    // density, no real frequency), or at fixed speed (k method) a root without a positive
    // `q` (no `q`; its `omega` is `k V / b`).
    let root = |omega: f64, g: f64, q: f64| {
        if g.is_finite() {
            format!("omega = {} rad/s, g = {}", sig(omega), sig(g))
        } else if q.is_nan() && omega.is_finite() {
            format!("a root at omega = {} rad/s without a positive q", sig(omega))
        } else {
            "a real root".into()
        }
    };
    let speeds = if a.velocity_from == a.velocity_to {
        format!("at V = {}{speed_unit}", sig(a.velocity_from))
    } else {
        let (v0, v1) = sig_range(a.velocity_from, a.velocity_to);
        format!("between V = {v0} and {v1}{speed_unit}")
    };
    let pressures = if a.q_from.is_finite() && a.q_to.is_finite() {
        let (q0, q1) = sig_range(a.q_from, a.q_to);
        format!(" (q = {q0} to {q1}{q_unit})")
    } else if a.q_from.is_finite() || a.q_to.is_finite() {
        let q = |q: f64| if q.is_finite() { sig(q) } else { "none".into() };
        format!(" (q = {} to {}{q_unit})", q(a.q_from), q(a.q_to))
    } else {
        String::new()
    };
    // Well damped at both ends: no crossing can hide in the step, and the status is not
    // flagged by it (asero_flutter::tracking::DAMPED_G).
    let why = if a.damped {
        "; well damped on both sides (g <= -0.1): no crossing there, the status is not flagged by it"
    } else {
        ""
    };
    format!(
        "ambiguous step: branch {} {speeds}{pressures}, from {} to {}: not resolved at the smallest step (the \
         branch's solution jumps, or branches pass too close to tell apart){why}",
        a.branch,
        root(a.omega_from, a.g_from, a.q_from),
        root(a.omega_to, a.g_to, a.q_to)
    )
}

/// Why a root beyond the tabulated `k` is not flutter, by method: the state space's fit
/// extrapolates there; p-k solves it with `Q` at the end of the table.
fn beyond_table_reason(method: &str) -> &'static str {
    if method == "statespace" { "the fit extrapolates there" } else { "solved with Q at the end of the table" }
}

/// One line per root unstable at the start of a sweep of `method` (`statespace`, `pk` or
/// `k`; the report's text).
pub fn unstable_lines(roots: &[UnstableRoot], method: &str) -> Vec<String> {
    roots
        .iter()
        .map(|u| {
            let beyond = if u.beyond_table {
                format!(" (beyond the tabulated k: {}; not flutter)", beyond_table_reason(method))
            } else {
                String::new()
            };
            format!(
                "unstable at the start of the sweep: branch {}, Re p = {} 1/s, omega = {} rad/s ({} Hz), k = {}{beyond}",
                u.branch,
                sig(u.re),
                sig(u.omega),
                sig(u.hz),
                sig(u.k),
            )
        })
        .collect()
}

/// The stderr warning for roots unstable at the start of a sweep within the tabulated `k`
/// (printed with `--json` too): the sweep cannot show this instability as a crossing.
/// Roots beyond the table get a note instead (like a crossing beyond the table). The
/// gains are named only for the state space, the one method with a closed loop.
pub fn unstable_warning(roots: &[UnstableRoot], what: &str, method: &str) -> Option<String> {
    let (inside, beyond): (Vec<&UnstableRoot>, Vec<&UnstableRoot>) = roots.iter().partition(|u| !u.beyond_table);
    let names = |list: &[&UnstableRoot]| list.iter().map(|u| u.branch.as_str()).collect::<Vec<_>>().join(", ");
    let check = if method == "statespace" {
        "the damping, the stiffness and the gains"
    } else {
        "the damping and the stiffness"
    };
    if !inside.is_empty() {
        Some(format!(
            "warning: {what} is unstable at the start of the sweep ({} root(s) with Re p > 0: {}); \
             this is not a crossing in the range: check {check}, or start the sweep lower",
            inside.len(),
            names(&inside)
        ))
    } else if !beyond.is_empty() {
        Some(format!(
            "note: {what} has root(s) unstable at the start of the sweep beyond the tabulated k ({}; not flutter): {}",
            beyond_table_reason(method),
            names(&beyond)
        ))
    } else {
        None
    }
}

/// What each checked point is called in the text and the warnings.
fn flutter_name(f: &FlutterPoint) -> String {
    crate::pk_check::crossing_name(asero_flutter::CrossingKind::Flutter, f.direction, &f.branch)
}

fn divergence_name(d: &DivergencePoint) -> String {
    crate::pk_check::crossing_name(asero_flutter::CrossingKind::Divergence, d.direction, &d.branch)
}

impl FlutterReport {
    /// The warnings written to stderr beside `--json`, whose stdout is the JSON alone: a
    /// p-k budget spent and the p-k real roots no branch follows (in the text's own lines
    /// otherwise), the roots unstable at the start (stderr with the text too). The JSON
    /// holds them all (`diagnostics.stopped_at_q`, `untracked`, `unstable_at_start`);
    /// these make sure a script's user sees them.
    pub fn json_warnings(&self) -> Vec<String> {
        let [velocity_unit, _, pressure_unit] = self.units;
        let (speed_unit, q_unit) = (unit_suffix(velocity_unit), unit_suffix(pressure_unit));
        // The text has the budget's line among its status lines (stdout); --json has it here.
        self.budget_warning(&speed_unit, &q_unit)
            .into_iter()
            .chain(unstable_warning(&self.unstable_at_start, "the system", self.method))
            .chain(self.untracked.iter().flatten().map(|u| untracked_line(u, &speed_unit, &q_unit)))
            .collect()
    }

    /// The line of a p-k sweep that spent its budget of [`PK_MAX_SOLVES`] eigen-solves
    /// (`--method pk`; `q_unit` as the text's): where it stopped.
    pub fn budget_warning(&self, speed_unit: &str, q_unit: &str) -> Option<String> {
        let Counters::Pk(PkDiagnostics { stopped_at_q: Some(q), eigen_solves, .. }) = &self.diagnostics else {
            return None;
        };
        // A speed sweep says where in speed too.
        let speed = match self.sweep {
            Sweep::Velocity { density, .. } if density > 0.0 => {
                format!(" (V = {}{speed_unit})", sig((2.0 * q / density).sqrt()))
            }
            _ => String::new(),
        };
        Some(format!(
            "warning: the p-k sweep stopped at q = {}{q_unit}{speed} after {eigen_solves} eigen-solves (its budget: \
             {PK_MAX_SOLVES}): crossings above it are not known",
            sig(*q)
        ))
    }

    /// The checks of the report, each with the name of its point.
    fn checks(&self) -> impl Iterator<Item = (String, &Option<PkCheckReport>)> {
        let f = self.flutter.iter().filter_map(|c| Some((flutter_name(&c.point), c.pk_check.as_ref()?)));
        let d = self.divergence.iter().filter_map(|c| Some((divergence_name(&c.point), c.pk_check.as_ref()?)));
        f.chain(d)
    }

    /// The p-k check lines of the text, after the points.
    fn pk_check_lines(&self, s: &mut String, speed_unit: &str, q_unit: &str) {
        let mut checks = self.checks().peekable();
        if checks.peek().is_none() {
            return;
        }
        writeln!(s, "p-k check on the tabulated Q(ik) (differences: p-k relative to state space):").unwrap();
        for (name, check) in checks {
            match check {
                Some(c) => writeln!(s, "  {name}: {}", c.text(speed_unit, q_unit)).unwrap(),
                None => writeln!(s, "  {name}: not done (closed loop: the p-k method here is open loop)").unwrap(),
            }
        }
    }

    /// The p-k sweep check's lines of the text (none when every p-k crossing is a checked
    /// point's).
    fn pk_sweep_lines(&self, s: &mut String, speed_unit: &str, q_unit: &str) {
        if let Some(c) = &self.pk_sweep_check {
            s.push_str(&c.text(speed_unit, q_unit));
        }
    }

    /// Checks every flutter and divergence point of a state-space report of `model`: the
    /// open loop by the p-k method, a closed loop (`closed`) not (`null`).
    pub fn add_pk_checks(&mut self, model: &asero_model::Model, closed: bool) -> Result<()> {
        let sweep = self.sweep;
        let check = |c: asero_flutter::Crossing| -> Result<Option<PkCheckReport>> {
            if closed { Ok(None) } else { Ok(Some(crate::pk_check::check(model, sweep, c))) }
        };
        for f in &mut self.flutter {
            f.pk_check = Some(check((&f.point).into())?);
        }
        for d in &mut self.divergence {
            d.pk_check = Some(check((&d.point).into())?);
        }
        Ok(())
    }

    /// The p-k method over the whole sweep of this open-loop state-space report of
    /// `model` (after [`Self::add_pk_checks`]), compared with the points' checks: the p-k
    /// crossings none of them found, each with the state-space root nearest it (`family`'s
    /// roots at that flight condition).
    pub fn add_pk_sweep_check(&mut self, model: &asero_model::Model, family: &Assembler) {
        use asero_statespace::SystemFamily as _;
        let flutter = self.flutter.iter().filter_map(|f| Some((f.pk_check.as_ref()?.as_ref()?.q?, f.point.direction)));
        let divergence =
            self.divergence.iter().filter_map(|d| Some((d.pk_check.as_ref()?.as_ref()?.q?, d.point.direction)));
        let checked: Vec<(f64, Direction)> = flutter.chain(divergence).collect();
        let roots = |f: asero_statespace::FlightCondition| {
            let sys = family.system(f).ok()?;
            Some(asero_flutter::eigen::system_roots(&sys.Z, &sys.A, asero_flutter::eigen::Vectors::None).ok()?.values)
        };
        let flutter = self.flutter.iter().map(|f| asero_flutter::Crossing::from(&f.point));
        let beyond = self.beyond_range.iter().flatten().map(asero_flutter::Crossing::from);
        let divergence = self.divergence.iter().map(|d| (&d.point).into());
        let crossings: Vec<_> = flutter.chain(beyond).chain(divergence).collect();
        let unstable: Vec<f64> = self.unstable_at_start.iter().map(|u| u.omega).collect();
        self.pk_sweep_check =
            Some(crate::pk_check::sweep_check(model, self.sweep, &checked, &crossings, &unstable, &roots));
    }

    /// The warnings of the p-k checks (stderr): differences above 0.5 % with their likely
    /// cause, flagged checks and checks without a p-k point; then the p-k sweep's
    /// crossings the state space does not have, and a stopped or failed p-k sweep.
    pub fn pk_warnings(&self, k_range: (f64, f64), aero_states: usize) -> Vec<String> {
        let [velocity_unit, _, pressure_unit] = self.units;
        let (speed_unit, q_unit) = (unit_suffix(velocity_unit), unit_suffix(pressure_unit));
        let points = self.checks().filter_map(|(name, c)| c.as_ref()?.warning(&name, k_range, aero_states));
        let sweep = self.pk_sweep_check.iter().flat_map(|c| c.warnings(&speed_unit, &q_unit, k_range, aero_states));
        points.chain(sweep).collect()
    }
}

/// The budget of `--method pk`'s sweep in full eigen-solves
/// ([`asero_flutter::pk::PkSettings::max_eigen_solves`]): never a hang. Sane ranges need
/// 4 to about 1,000 (the samples), HA145B at 1,000 in/s to 100 psi, far above its envelope,
/// 443,922 (45 s, and it ends); the fighter wing at a density of 1e-300 did not end
/// (helper-47; its cause, an underflow in the Newton iteration, is mended). At about 10,000
/// solves a second for these sizes, 1,000,000 is a minute or two.
pub const PK_MAX_SOLVES: usize = 1_000_000;

/// A p-k or k run: its report (with the V-g-f table) and the figures written.
fn frequency_domain(args: &FlutterArgs) -> Result<(FlutterReport, Vec<PathBuf>)> {
    if args.gains.is_some() {
        bail!("--gains: the p-k and k methods here are open loop; use --method statespace for a closed loop");
    }
    let model = crate::files::read_model(&args.model)?;
    let model = crate::acquire::at_mach(model, &args.fit.options.mach, &args.model.display().to_string())?;
    let sweep = args.sweep.sweep()?;
    if let Some(p) = &args.loci {
        crate::files::refuse_input(p)?;
    }
    let report = match args.method {
        MethodArg::Pk => {
            // Progress in per-mille of the swept range (stderr, terminal or ASERO_PROGRESS=plain).
            let reporter = crate::progress::Reporter::new("p-k sweep", 1000);
            let ((lo, hi), name) = (sweep.bounds(), crate::labels::swept_symbol(&sweep));
            let tick = |fraction: f64| {
                reporter
                    .tick((fraction * 1000.0).round() as u64, &format!("at {name} = {:.6e}", lo + fraction * (hi - lo)))
            };
            let settings =
                asero_flutter::pk::PkSettings { max_eigen_solves: Some(PK_MAX_SOLVES), ..Default::default() };
            let r = asero_flutter::pk::pk_flutter_with_progress(&model, sweep, &settings, &tick);
            reporter.finish("")?;
            FlutterReport::pk(&r?, &model)
        }
        MethodArg::K => {
            let r = asero_flutter::kmethod::k_method(&model, sweep, &Default::default())
                .map_err(|e| k_method_error(e, args))?;
            FlutterReport::k(&r, &model)
        }
        MethodArg::Statespace => unreachable!("handled by run"),
    };
    finish(args, &model, report, None)
}

/// The k method's error, with the flag to use instead where the model needs another
/// method (viscous damping: `--method pk`).
fn k_method_error(e: FlutterError, args: &FlutterArgs) -> anyhow::Error {
    match e {
        FlutterError::Unsupported { .. } => {
            anyhow::anyhow!("{}: {e} (--method pk)", args.model.display())
        }
        e => e.into(),
    }
}

/// The report's flutter and divergence points as the figures mark them.
fn point_marks(report: &FlutterReport) -> Vec<crate::vgf_plot::PointMark> {
    use crate::vgf_plot::PointMark;
    let flutter = report.flutter.iter().map(|f| PointMark {
        kind: "flutter",
        branch: f.point.branch.clone(),
        velocity: f.point.velocity,
        q: f.point.q,
        omega: f.point.omega,
    });
    let divergence = report.divergence.iter().map(|d| PointMark {
        kind: "divergence",
        branch: d.point.branch.clone(),
        velocity: d.point.velocity,
        q: d.point.q,
        omega: 0.0,
    });
    flutter.chain(divergence).collect()
}

/// What every method ends with: the `--loci` CSV, the `--plot` figures (`locus`: the
/// state-space search, for its root locus) and the printed report.
fn finish(
    args: &FlutterArgs,
    model: &Model,
    report: FlutterReport,
    locus: Option<&FlutterSearch>,
) -> Result<(FlutterReport, Vec<PathBuf>)> {
    if let Some(p) = &args.loci {
        crate::files::write_atomic(p, crate::vgf_table::csv(&report.vgf).as_bytes())?;
    }
    let mut plotted = Vec::new();
    if let Some(dir) = &args.plots.plot {
        let figure = crate::vgf_plot::VgfFigure {
            model: &model.name,
            sweep: report.sweep,
            units: crate::vgf_table::unit_names(model),
            title_note: crate::plots::unstable_note(&report.unstable_at_start),
            points: point_marks(&report),
        };
        let figures = match locus {
            Some(r) => crate::plots::flutter_statespace(&model.name, r, &report.vgf, &figure)?,
            None => vec![("damping-frequency", crate::plots::flutter_frequency_domain(&report.vgf, &figure)?)],
        };
        for (stem, figure) in figures {
            plotted.extend(crate::plots::write(dir, args.plots.plot_format, stem, &figure)?);
        }
    }
    Ok((report, plotted))
}

/// Prints one report (text or `--json`) with the warning of roots unstable at the start;
/// `vgf`: the text also prints the V-g-f table (`--vgf`; JSON always has it).
pub fn print_report(report: &FlutterReport, json: bool, vgf: bool, plotted: &[PathBuf]) -> std::io::Result<()> {
    use crate::terminal;
    if json {
        for w in report.json_warnings() {
            terminal::errln(&w)?;
        }
        return terminal::outln(&serde_json::to_string_pretty(report).expect("a flutter report serializes"));
    }
    if let Some(w) = unstable_warning(&report.unstable_at_start, "the system", report.method) {
        terminal::errln(&w)?;
    }
    terminal::out(&report.text())?;
    if vgf {
        terminal::out(&crate::vgf_table::text(&report.vgf, report.units))?;
    }
    if !plotted.is_empty() {
        terminal::outln(&crate::plots::written(plotted))?;
    }
    Ok(())
}

/// Runs `asero flutter` at the one flight condition of `args.sweep` (the model's Mach set
/// of `--mach`): the report and the plot files written.
pub fn run_one(args: &FlutterArgs) -> Result<(FlutterReport, Vec<PathBuf>)> {
    if args.method != MethodArg::Statespace {
        return frequency_domain(args);
    }
    let sweep = args.sweep.sweep()?;
    sweep.validate()?;
    let (model, asm) = prepare(&args.model, &args.fit)?;
    if let Some(p) = &args.loci {
        crate::files::refuse_input(p)?;
    }
    let settings = LocusSettings { omega_max: args.omega_max, ..LocusSettings::default() };
    let r = search(&asm, sweep, args.gains.as_deref(), &settings)?;
    let mut report = FlutterReport::statespace(&r, &model, args.gains.is_some());
    if !args.no_pk_check {
        report.add_pk_checks(&model, args.gains.is_some())?;
        if args.gains.is_none() {
            report.add_pk_sweep_check(&model, &asm);
        }
        for w in report.pk_warnings(crate::pk_check::k_range(&model), asm.aero_states()) {
            crate::terminal::errln(&w)?;
        }
    }
    finish(args, &model, report, Some(&r))
}

#[cfg(test)]
mod tests {
    use super::*;
    use asero_flutter::{ForcedStep, LocusPoint};

    fn point(q: f64, velocity: f64) -> LocusPoint {
        LocusPoint { q, velocity, density: 1.0 }
    }

    /// An ambiguous step says what it has: a fixed speed once, `q` where defined, and a
    /// k-method root without a positive `q` as such (it printed `q = NaN to NaN` and `a real
    /// root` for a root with a frequency).
    #[test]
    fn an_ambiguous_step_prints_no_nan() {
        let step = |v1: f64, q0: f64, q1: f64, w: f64, g: f64| AmbiguousStep {
            branch: "mode 1".into(),
            velocity_from: 20.0,
            velocity_to: v1,
            q_from: q0,
            q_to: q1,
            omega_from: w,
            omega_to: w,
            g_from: g,
            g_to: g,
            damped: false,
        };
        // p-k: a real root has g = ±∞ and omega = 0, with its q.
        let pk = ambiguous_line(&step(20.0, 1.0, 1.5, 0.0, f64::INFINITY), " ft/s", " psi");
        assert!(pk.contains("(q = 1 to 1.5 psi), from a real root to a real root"), "{pk}");
        let fixed_speed = ambiguous_line(&step(20.0, f64::NAN, f64::NAN, 0.1, f64::NAN), " ft/s", " psi");
        assert!(
            fixed_speed.starts_with(
                "ambiguous step: branch mode 1 at V = 20 ft/s, from a root at omega = 0.1 rad/s without a positive q to "
            ),
            "{fixed_speed}"
        );
        let half = ambiguous_line(&step(20.0, 1.5, f64::NAN, 0.1, 0.01), " ft/s", " psi");
        assert!(half.contains("at V = 20 ft/s (q = 1.5 to none psi), from omega = 0.1 rad/s, g = 0.01 to "), "{half}");
        let sweep = ambiguous_line(&step(21.0, 1.0, 2.0, f64::NAN, f64::NAN), " ft/s", " psi");
        assert!(
            sweep.contains("between V = 20 and 21 ft/s (q = 1 to 2 psi), from a real root to a real root"),
            "{sweep}"
        );
        for line in [fixed_speed, half, sweep] {
            assert!(!line.contains("NaN"), "{line}");
        }
    }

    /// Each leg says where its step was in the parameter that moved: the speeds on the
    /// sweep, `q` on the pressure lead-in, the gains' fractions on their lead-in (whose
    /// flight condition does not move).
    #[test]
    fn a_forced_step_names_what_moved() {
        let at = |from, to, leg| forced_line(&ForcedStep { from, to, leg }, " ft/s", " lbf/ft^2");
        let sweep = at(point(10.0, 100.0), point(12.1, 110.0), ForcedLeg::Sweep);
        assert!(sweep.starts_with("forced step: between V = 100 and 110 ft/s (q = 10 to 12.1 lbf/ft^2): "), "{sweep}");
        // A q sweep's speed once (it printed `between V = 100 and 100`).
        let q_sweep = at(point(3.7, 100.0), point(3.77, 100.0), ForcedLeg::Sweep);
        assert!(q_sweep.starts_with("forced step: at V = 100 ft/s, between q = 3.7 and 3.77 lbf/ft^2: "), "{q_sweep}");
        let q = at(point(0.0, 100.0), point(5.0, 100.0), ForcedLeg::PressureLeadIn);
        assert!(
            q.contains("lead-in from q = 0 at V = 100 ft/s (not in the locus), between q = 0 and 5 lbf/ft^2:"),
            "{q}"
        );
        let gains = at(point(0.0, 100.0), point(0.0, 100.0), ForcedLeg::GainLeadIn { from: 0.25, to: 0.375 });
        assert!(
            gains.contains("gains at q = 0, V = 100 ft/s (not in the locus), between 0.25 and 0.375 of"),
            "{gains}"
        );
    }
}
