//! `asero study`: Karpel's "Numerical Example" on any model. The full model's open- and
//! closed-loop flutter, then for 1..=N eliminated highest-frequency modes the flutter of
//! the truncated, statically and dynamically residualized models and their errors
//! (Table 1), regular vs special constraints for the full model (Table 2), model sizes and
//! time per root extraction (Table 3), the error ratios residualization / truncation, and
//! the same reductions' errors in gust responses at 0.8 V_f (Table 4: continuous
//! turbulence σ, band-limited σ, 1-cos peaks; [`table4`]). Schema: docs/study-format.md.
//!
//! [`run`] reads the inputs ([`Inputs`]), runs the flutter cases ([`Cases`]) and Table 4's
//! gust cases, draws the plots, times the root extractions, and builds one
//! [`report::StudyReport`] from which the text and the JSON are both produced.

mod report;
mod table4;
mod table4_plot;
mod table4_report;

use crate::acquire::gains_for;
use crate::args::{FitSource, PlotArgs, SweepArgs};
use crate::pk_check::PkCheckReport;
use anyhow::{Context, Result, bail};
use asero_flutter::{
    ClosedLoop, Crossing, CrossingKind, Direction, FlutterPoint, LocusSettings, Sweep, SystemFamily, UnstableRoot,
    flutter_search,
};
use asero_model::Model;
use asero_reduce::{Method, ReducedFamily, ReductionSpec, Selection};
use asero_rfa::RationalApproximation;
use asero_statespace::{Assembler, FlightCondition, StateSpace};
use faer::Mat;
use report::{
    ConstrainedFull, Constraints, FitQuality, LoopComparison, Pair, Point, PointReport, Ratios, Reduction,
    SpecialOverRegular, SpecialReduction, SpecialReductions, SpecialStudy, StudyReport, Summary, TimedModel, Timing,
    UnstableCase, pct,
};
use std::path::PathBuf;
use std::time::Instant;

/// What the study runs on without MODEL: the default fighter-like wing
/// (`asero_wing::Samples::fighter_wing()`, built from the embedded planform
/// `fixtures/planform/fighter-wing.ron` by the doublet-lattice and beam code), its sweep
/// (`Samples::fighter_wing_flight()`: sea level, 22.5 to 450 m/s) and its gains
/// (`Samples::fighter_wing_gains()`, unless `--gains` is given).
const DEFAULT_LABEL: &str = "fighter wing (embedded default: fixtures/planform/fighter-wing.ron, built by asero-wing)";

/// `asero study [MODEL] [fit source] [(--velocity V --q-max Q | --density RHO --v-max V)]
/// [--eliminate-up-to N] [--constraints regular|special] [--gains ..] [--json]`.
///
/// Without MODEL the default fighter wing (`asero_wing::Samples::fighter_wing()`) is
/// studied with its default gains, and without a range its sweep is density 1.225, V from
/// 22.5 to 450 (SI units). `--constraints special` adds the seed's second half: for each
/// `N` a fit with special constraints for the `N` eliminated modes (one fit per `N`), its
/// full model and its three reductions (Figs. 5–8), and Table 2 (the full model with the
/// largest `N`'s special fit against the regular one); Table 1's regular block uses the
/// regular fit.
#[derive(clap::Args, Clone, Debug)]
#[command(
    after_help = "Without MODEL the default model is studied: the fighter-like wing on a roll sting built from fixtures/planform/fighter-wing.ron (docs/planform-format.md; the same as fixtures/fighter-wing.ron), with its default gains unless --gains is given; without a range its sweep is --density 1.225 with V from 22.5 to 450 (m/s). HA145B: asero study fixtures/ha145b.ron --density 1.1468e-7 --v-min 1000 --v-max 20000. Each model's first destabilizing flutter point in the range is compared with the full model's. --constraints special adds the special-constraint half of the study: for each N a fit with special constraints for the N eliminated modes, reduced by the three methods (Table 1's special block, the seed's Figs. 5-8; errors against the full model with the same fit), the ratio of special to regular reduction errors, and Table 2 (the full model's flutter with the special fit of the largest N against the regular fit). Table 4 compares the reduced models' gust responses (continuous-turbulence sigma, 1-cos peaks) with the full model's at 0.8 x its open-loop flutter speed (omitted for a model without a gust column). Without --constraints (and with --constraints special, for the regular half) the fits use the seed's regular constraints (data match at k_max), not the other commands' default, whose rigid-body columns also match Im Q at the lowest tabulated k: the full model's flutter point can differ from `asero flutter`'s by that. Output: docs/study-format.md."
)]
pub struct StudyArgs {
    /// The model file (default: the fighter wing of asero-wing, with its gains).
    pub model: Option<PathBuf>,
    /// Where the aerodynamic fit comes from (`--constraints special` compares regular
    /// and special constraints).
    #[command(flatten)]
    pub fit: FitSource,
    /// The swept range (default for the default model: --density 1.225 --v-min 22.5
    /// --v-max 450).
    #[command(flatten)]
    pub sweep: SweepArgs,
    /// Largest number N of highest-frequency modes eliminated (default min(5, n_modes - 1)).
    #[arg(long, value_name = "N", value_parser = crate::limits::at_least_one)]
    pub eliminate_up_to: Option<usize>,
    /// Closed-loop gains G_c (n_u x n_y, row by row): closed-loop flutter too; each in
    /// [-1e6, 1e6].
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = crate::limits::gain)]
    pub gains: Option<Vec<f64>>,
    /// Root extractions timed per model (Table 3), 1 to 10000.
    #[arg(long, default_value_t = 200, value_name = "COUNT", value_parser = crate::limits::repetitions)]
    pub repetitions: usize,
    /// Print JSON (docs/study-format.md).
    #[arg(long)]
    pub json: bool,
    /// Plots (docs/plots.md): `study-open-loop` (and `study-closed-loop` with --gains), the
    /// q_f and omega_f errors of the three reductions against the number of eliminated modes,
    /// and `study-gust-open-loop` (`study-gust-closed-loop`), Table 4's worst gust response
    /// errors against it.
    #[command(flatten)]
    pub plots: PlotArgs,
    /// Skip the p-k checks of the full model (by default its open-loop flutter point is
    /// checked by the p-k method on the tabulated Q(ik) near it, reported as `pk_check`,
    /// and a difference above 0.5 % is warned about with its likely cause; and the p-k
    /// method runs over the whole sweep, its crossings the full model's state space does not
    /// have reported as `pk_sweep_check` and warned about).
    #[arg(long)]
    pub no_pk_check: bool,
}

/// Open- and closed-loop flutter points of one model (before they are reported).
#[derive(Clone, Copy, Debug)]
struct Flutter {
    open: Option<Point>,
    closed: Option<Point>,
}

impl Flutter {
    /// The report of these points against `reference` (`None`: the full model itself).
    fn report(&self, reference: Option<&Flutter>, closed_loop: bool) -> Pair {
        Pair {
            open_loop: PointReport::of(self.open, reference.and_then(|r| r.open)),
            closed_loop: closed_loop.then(|| PointReport::of(self.closed, reference.and_then(|r| r.closed))),
        }
    }
}

/// The first destabilizing flutter point in the range, and the roots unstable at its start.
fn first_onset<F: SystemFamily>(
    f: F,
    sweep: Sweep,
    gains: Option<&Mat<f64>>,
) -> Result<(Option<Point>, Vec<UnstableRoot>)> {
    let settings = LocusSettings::default();
    let r = match gains {
        Some(g) => flutter_search(&ClosedLoop { open: f, gains: g.clone() }, sweep, &settings)?,
        None => flutter_search(&f, sweep, &settings)?,
    };
    let onset = r.flutter.iter().find(|p| p.direction == Direction::Destabilizing).map(|p: &FlutterPoint| Point {
        q: p.q,
        omega: p.omega,
        velocity: p.velocity,
    });
    Ok((onset, r.unstable_at_start))
}

/// The open- and closed-loop flutter of one case (`case` names it); a loop unstable at the
/// start of the sweep joins `unstable`.
fn pair<F: SystemFamily + Copy>(
    f: F,
    sweep: Sweep,
    gains: Option<&Mat<f64>>,
    case: &str,
    unstable: &mut Vec<UnstableCase>,
) -> Result<Flutter> {
    let mut note = |loop_: &'static str, roots: Vec<UnstableRoot>| {
        if !roots.is_empty() {
            unstable.push(UnstableCase { model: case.to_string(), loop_, roots });
        }
    };
    let (open, roots) = first_onset(f, sweep, None)?;
    note("open", roots);
    let closed = match gains {
        Some(g) => {
            let (closed, roots) = first_onset(f, sweep, Some(g))?;
            note("closed", roots);
            closed
        }
        None => None,
    };
    Ok(Flutter { open, closed })
}

/// The context of a reduced case's error: which case, and how to leave it out.
fn in_case(case: &str, n: usize) -> String {
    if n > 1 {
        format!("in the study's case {case}; --eliminate-up-to {} leaves it out", n - 1)
    } else {
        format!("in the study's case {case}")
    }
}

fn method_name(m: Method) -> &'static str {
    match m {
        Method::Truncation => "truncation",
        Method::StaticResidualization => "static",
        Method::DynamicResidualization => "dynamic",
    }
}

const METHODS: [Method; 3] = [Method::Truncation, Method::StaticResidualization, Method::DynamicResidualization];

/// One row of Table 1.
struct Row {
    eliminated: usize,
    names: Vec<String>,
    /// The eliminated modes' model indices (ascending).
    indices: Vec<usize>,
    results: [Flutter; 3],
}

/// Mean seconds per root extraction of `sys` over `reps` calls.
fn time_roots(sys: &StateSpace, reps: usize) -> f64 {
    let reps = reps.max(1);
    let t = Instant::now();
    for _ in 0..reps {
        let _ = std::hint::black_box(asero_flutter::eigen::system_roots(
            &sys.Z,
            &sys.A,
            asero_flutter::eigen::Vectors::None,
        ));
    }
    t.elapsed().as_secs_f64() / reps as f64
}

/// The fit of `fit` for `model`, its assembler and its quality.
fn fitted(model: &Model, fit: &FitSource, label: &str) -> Result<(Assembler, FitQuality, RationalApproximation)> {
    let f = crate::acquire::obtain_fit_with_errors(fit, model)?;
    let quality = FitQuality {
        normalized_error: f.errors.normalized_error,
        max_term_error: f.errors.max_term_error,
        status: f.status,
        aero_states: f.approximation.aero_states(),
    };
    let asm = Assembler::new(model, &f.approximation).with_context(|| label.to_string())?;
    Ok((asm, quality, f.approximation))
}

fn assembler(model: &Model, fit: &FitSource, label: &str) -> Result<(Assembler, FitQuality)> {
    fitted(model, fit, label).map(|(asm, quality, _)| (asm, quality))
}

/// What the study runs on: the model, the sweep, `N`, the fit and the gains.
struct Inputs {
    model: Model,
    label: String,
    sweep: Sweep,
    n_max: usize,
    special: bool,
    asm: Assembler,
    quality: FitQuality,
    /// The start of the sweep (where gains are sized and modes ranked).
    rest: FlightCondition,
    /// The `--gains` list, or the default model's.
    gain_list: Option<Vec<f64>>,
    gains: Option<Mat<f64>>,
}

impl Inputs {
    fn read(args: &StudyArgs) -> Result<Inputs> {
        let (model, label) = match &args.model {
            Some(p) => (
                crate::acquire::at_mach(
                    crate::files::read_model(p)?,
                    &args.fit.options.mach,
                    &p.display().to_string(),
                )?,
                p.display().to_string(),
            ),
            None => (
                crate::acquire::at_mach(asero_wing::Samples::fighter_wing(), &args.fit.options.mach, DEFAULT_LABEL)?,
                DEFAULT_LABEL.to_string(),
            ),
        };
        let s = &args.sweep;
        let sweep = if s.is_empty() && args.model.is_none() {
            let f = asero_wing::Samples::fighter_wing_flight();
            Sweep::Velocity { density: f.density, v_min: s.v_min.unwrap_or(f.v_min), v_max: f.v_max }
        } else {
            s.sweep()?
        };
        sweep.validate()?;
        let n_modes = model.n_modes();
        if n_modes < 2 {
            bail!("the model has {n_modes} mode(s): a study needs at least two (one retained, one eliminated)");
        }
        let n_max = args.eliminate_up_to.unwrap_or(5.min(n_modes - 1));
        if n_max == 0 {
            bail!("--eliminate-up-to 0: nothing to eliminate");
        }
        if n_max >= n_modes {
            bail!(
                "--eliminate-up-to {n_max}: the model has {n_modes} modes and at least one must be retained (N <= {})",
                n_modes - 1
            );
        }
        let special = args.fit.options.constraints.as_deref().map(str::trim) == Some("special");
        let mut regular_fit = args.fit.clone();
        // The seed's example: regular constraints, not the commands' default (which
        // matches rigid-body columns' damping at the lowest k, ConstraintSet::for_model).
        if special || regular_fit.options.constraints.is_none() {
            regular_fit.options.constraints = Some("regular".into());
        }
        let (asm, quality) = assembler(&model, &regular_fit, &label)?;
        crate::acquire::warn_left_out(&model)?;
        let rest = sweep.flight(sweep.bounds().0)?;
        let default_gains = args.model.is_none().then(asero_wing::Samples::fighter_wing_gains);
        let gain_list = args.gains.clone().or(default_gains);
        let gains = match &gain_list {
            Some(g) => Some(gains_for(&asm.assemble(rest)?, g)?),
            None => None,
        };
        Ok(Inputs { model, label, sweep, n_max, special, asm, quality, rest, gain_list, gains })
    }
}

/// A fit with special constraints for the `n` highest modes (`--constraints special`):
/// the zero partitions of Eqs. (26)-(28) that dynamic residualization neglects (Eq. 22),
/// for the modes the reductions of that `n` eliminate.
struct SpecialFit {
    /// `N`.
    n: usize,
    /// The eliminated modes' model indices (as the regular truncation of `N` names them:
    /// the ranking is structural, `Selection::Highest`, so every fit gives the same set).
    indices: Vec<usize>,
    asm: Assembler,
    quality: FitQuality,
    /// The fit itself (its zero partitions are checked by the tests).
    #[cfg_attr(not(test), allow(dead_code))]
    approximation: RationalApproximation,
    /// The gains sized for this fit's system.
    gains: Option<Mat<f64>>,
}

/// One `N` of the special-constraint half: the full model with that `N`'s special fit
/// and its three reductions.
struct SpecialRow {
    eliminated: usize,
    names: Vec<String>,
    quality: FitQuality,
    /// The full model with this fit (the reference of `results`).
    full: Flutter,
    results: [Flutter; 3],
}

/// The flutter cases: the full model, Table 1's reductions and, with special
/// constraints, each `N`'s special fit with its reductions.
struct Cases {
    full: Flutter,
    rows: Vec<Row>,
    /// The special-constraint rows, by `N` (`--constraints special`; empty otherwise).
    special_rows: Vec<SpecialRow>,
    /// The cases unstable at the start of the sweep.
    unstable: Vec<UnstableCase>,
}

/// One flutter case of the study: each runs on its own ([`crate::parallel::map`]).
#[derive(Clone, Copy, Debug)]
enum Case {
    /// The full model.
    Full,
    /// `n` highest modes eliminated by `METHODS[j]`.
    Reduced { n: usize, j: usize },
    /// The full model with the special fit for `n` eliminated modes (the last `n`: Table 2).
    SpecialFull { n: usize },
    /// The special fit for `n` eliminated modes, reduced by `METHODS[j]`.
    SpecialReduced { n: usize, j: usize },
}

impl Case {
    /// What progress says when the case is done.
    fn label(&self) -> String {
        match *self {
            Case::Full => "full model".into(),
            Case::Reduced { n, j } => format!("{n} eliminated, {}", method_name(METHODS[j])),
            Case::SpecialFull { n } => format!("full, special constraints for {n}"),
            Case::SpecialReduced { n, j } => {
                format!("{n} eliminated, {}, special constraints", method_name(METHODS[j]))
            }
        }
    }
}

/// What one case gives.
struct CaseResult {
    flutter: Flutter,
    unstable: Vec<UnstableCase>,
    /// The eliminated modes' model indices (reductions).
    indices: Vec<usize>,
}

/// The reduced family eliminating the `n` highest modes by `m`.
fn reduced(inp: &Inputs, n: usize, m: Method) -> Result<ReducedFamily> {
    let spec = ReductionSpec { method: m, eliminate: Selection::Highest(n) };
    ReducedFamily::new(inp.asm.clone(), spec)
        .with_context(|| format!("eliminating the {n} highest modes by {}", method_name(m)))
}

/// The special fits, one per `N` (in parallel), each constrained for the modes that `N`'s
/// reductions eliminate.
fn special_fits(inp: &Inputs, args: &StudyArgs) -> Result<Vec<SpecialFit>> {
    if !inp.special {
        return Ok(Vec::new());
    }
    let ns: Vec<usize> = (1..=inp.n_max).collect();
    crate::parallel::map(
        "special fits",
        &ns,
        |n| format!("special constraints for {n}"),
        |&n| {
            let indices = reduced(inp, n, METHODS[0])?.eliminated(inp.rest.velocity)?;
            let ix: Vec<String> = indices.iter().map(|i| i.to_string()).collect();
            let mut sf = args.fit.clone();
            sf.options.constraints = Some(format!("special:{}", ix.join(",")));
            let (asm, quality, approximation) = fitted(&inp.model, &sf, &inp.label)
                .with_context(|| format!("the fit with special constraints for the {n} highest modes"))?;
            let gains = match &inp.gain_list {
                Some(g) => Some(gains_for(&asm.assemble(inp.rest)?, g)?),
                None => None,
            };
            Ok(SpecialFit { n, indices, asm, quality, approximation, gains })
        },
    )
}

impl Case {
    fn run(self, inp: &Inputs, fits: &[SpecialFit]) -> Result<CaseResult> {
        let (sweep, gains) = (inp.sweep, inp.gains.as_ref());
        let mut unstable = Vec::new();
        let fit = |n: usize| fits.iter().find(|f| f.n == n).expect("a special fit for every N");
        let (flutter, indices) = match self {
            Case::Full => (pair(&inp.asm, sweep, gains, "full", &mut unstable)?, Vec::new()),
            Case::Reduced { n, j } => {
                let fam = reduced(inp, n, METHODS[j])?;
                let indices = fam.eliminated(inp.rest.velocity)?;
                let case = format!("{} ({n} eliminated)", method_name(METHODS[j]));
                let flutter = pair(&fam, sweep, gains, &case, &mut unstable).with_context(|| in_case(&case, n))?;
                (flutter, indices)
            }
            Case::SpecialFull { n } => {
                let f = fit(n);
                let case = format!("full, special constraints for {n}");
                (pair(&f.asm, sweep, f.gains.as_ref(), &case, &mut unstable)?, f.indices.clone())
            }
            Case::SpecialReduced { n, j } => {
                // This N's special fit, reduced: the modes it was constrained for.
                let f = fit(n);
                let spec = ReductionSpec { method: METHODS[j], eliminate: Selection::Indices(f.indices.clone()) };
                let fam = ReducedFamily::new(f.asm.clone(), spec).with_context(|| {
                    format!("eliminating the {n} highest modes by {}, special constraints", method_name(METHODS[j]))
                })?;
                let case = format!("{} ({n} eliminated, special constraints)", method_name(METHODS[j]));
                let flutter =
                    pair(&fam, sweep, f.gains.as_ref(), &case, &mut unstable).with_context(|| in_case(&case, n))?;
                (flutter, f.indices.clone())
            }
        };
        Ok(CaseResult { flutter, unstable, indices })
    }
}

impl Cases {
    /// Runs every case in parallel; the results, and what each case writes, in the order
    /// of a serial run: the full model, each reduction by eliminated count and method, the
    /// special fit.
    fn run(inp: &Inputs, args: &StudyArgs) -> Result<Cases> {
        let fits = special_fits(inp, args)?;
        let mut list = vec![Case::Full];
        list.extend((1..=inp.n_max).flat_map(|n| (0..METHODS.len()).map(move |j| Case::Reduced { n, j })));
        for f in &fits {
            let n = f.n;
            list.push(Case::SpecialFull { n });
            list.extend((0..METHODS.len()).map(|j| Case::SpecialReduced { n, j }));
        }
        let results = crate::parallel::map("study", &list, Case::label, |c| c.run(inp, &fits))?;
        let mut unstable = Vec::new();
        let mut full = None;
        let mut rows: Vec<Row> = Vec::new();
        let mut special_rows: Vec<SpecialRow> = Vec::new();
        let none = Flutter { open: None, closed: None };
        for (case, r) in list.iter().zip(results) {
            unstable.extend(r.unstable);
            match *case {
                Case::Full => full = Some(r.flutter),
                Case::Reduced { n, j } => {
                    if j == 0 {
                        let names = r.indices.iter().map(|&i| inp.model.modes[i].clone()).collect();
                        let results = [Flutter { open: None, closed: None }; 3];
                        rows.push(Row { eliminated: n, names, indices: r.indices, results });
                    }
                    rows.last_mut().expect("the row of the case's truncation").results[j] = r.flutter;
                }
                Case::SpecialFull { n } => {
                    let fit = fits.iter().find(|f| f.n == n).expect("a special fit for every N");
                    let names = r.indices.iter().map(|&i| inp.model.modes[i].clone()).collect();
                    let quality = fit.quality.clone();
                    special_rows.push(SpecialRow {
                        eliminated: n,
                        names,
                        quality,
                        full: r.flutter,
                        results: [none; 3],
                    });
                }
                Case::SpecialReduced { j, .. } => {
                    special_rows.last_mut().expect("the row of the case's special fit").results[j] = r.flutter;
                }
            }
        }
        let full = full.expect("the full model's case");
        Ok(Cases { full, rows, special_rows, unstable })
    }

    /// Table 2: the modes, the full model's flutter and the quality of the special fit of
    /// the largest `N` (`--constraints special`).
    fn special(&self) -> Option<&SpecialRow> {
        self.special_rows.last()
    }

    /// The special-constraint half of the report (`--constraints special`).
    fn special_study(&self, closed: bool) -> Option<SpecialStudy> {
        if self.special_rows.is_empty() {
            return None;
        }
        let rows = self
            .special_rows
            .iter()
            .map(|r| SpecialReductions {
                eliminated: r.eliminated,
                eliminated_modes: r.names.clone(),
                fit: r.quality.clone(),
                full: r.full.report(Some(&self.full), closed),
                reductions: METHODS
                    .iter()
                    .zip(&r.results)
                    .map(|(m, f)| SpecialReduction {
                        method: method_name(*m),
                        flutter: f.report(Some(&r.full), closed),
                    })
                    .collect(),
            })
            .collect();
        let special: Vec<(usize, Flutter, [Flutter; 3])> =
            self.special_rows.iter().map(|r| (r.eliminated, r.full, r.results)).collect();
        let regular: Vec<(usize, Flutter, [Flutter; 3])> =
            self.rows.iter().map(|r| (r.eliminated, self.full, r.results)).collect();
        let loops: &[bool] = if closed { &[false, true] } else { &[false] };
        let comparison = loops
            .iter()
            .map(|&cl| {
                let per_eliminated: Vec<SpecialOverRegular> = special
                    .iter()
                    .zip(&regular)
                    .map(|((n, sf, sr), (_, rf, rr))| {
                        let ratio = |j: usize| {
                            let s = q_error(sf, &sr[j], cl)?;
                            let r = q_error(rf, &rr[j], cl)?;
                            (r > 0.0).then(|| s / r)
                        };
                        SpecialOverRegular {
                            eliminated: *n,
                            truncation: ratio(0),
                            static_residualization: ratio(1),
                            dynamic_residualization: ratio(2),
                        }
                    })
                    .collect();
                let mean =
                    |pick: fn(&SpecialOverRegular) -> Option<f64>| mean_of(per_eliminated.iter().filter_map(pick));
                LoopComparison {
                    loop_: if cl { "closed" } else { "open" },
                    mean_truncation: mean(|r| r.truncation),
                    mean_static: mean(|r| r.static_residualization),
                    mean_dynamic: mean(|r| r.dynamic_residualization),
                    per_eliminated,
                }
            })
            .collect();
        Some(SpecialStudy { per_eliminated: rows, summary: summary(&special), special_over_regular: comparison })
    }

    fn summary(&self) -> Summary {
        summary(&self.rows.iter().map(|r| (r.eliminated, self.full, r.results)).collect::<Vec<_>>())
    }
}

/// `|q_f error|` (% of `full`'s) of `reduced`, open or closed loop.
fn q_error(full: &Flutter, reduced: &Flutter, closed: bool) -> Option<f64> {
    let (f, r) = if closed { (full.closed?, reduced.closed?) } else { (full.open?, reduced.open?) };
    Some(pct(r.q, f.q).abs())
}

/// The mean of the values (`None` for none).
fn mean_of(values: impl Iterator<Item = f64>) -> Option<f64> {
    let v: Vec<f64> = values.collect();
    if v.is_empty() { None } else { Some(v.iter().sum::<f64>() / v.len() as f64) }
}

/// The residualization error ratios of rows `(N, full model, [truncation, static,
/// dynamic])`: each open-loop `|q_f error|` as a fraction of truncation's, per `N`, and
/// their means.
fn summary(rows: &[(usize, Flutter, [Flutter; 3])]) -> Summary {
    let ratio = |full: &Flutter, results: &[Flutter; 3], j: usize| {
        let t = q_error(full, &results[0], false)?;
        let e = q_error(full, &results[j], false)?;
        (t > 0.0).then(|| e / t)
    };
    let mean = |j: usize| mean_of(rows.iter().filter_map(|(_, f, r)| ratio(f, r, j)));
    Summary {
        per_eliminated: rows
            .iter()
            .map(|(n, f, r)| Ratios {
                eliminated: *n,
                static_over_truncation: ratio(f, r, 1),
                dynamic_over_truncation: ratio(f, r, 2),
            })
            .collect(),
        mean_static_over_truncation: mean(1),
        mean_dynamic_over_truncation: mean(2),
    }
}

/// Table 3: sizes and time per root extraction at the full model's flutter condition (or
/// the end of the sweep).
fn timing(inp: &Inputs, full: &Flutter, repetitions: usize) -> Result<Timing> {
    let at = match full.open {
        Some(p) => FlightCondition::new(p.q, p.velocity)?,
        None => inp.sweep.flight(inp.sweep.bounds().1)?,
    };
    let full_sys = inp.asm.assemble(at)?;
    let mut models = vec![TimedModel {
        model: "full",
        n_states: full_sys.n_states(),
        seconds_per_root_extraction: time_roots(&full_sys, repetitions),
    }];
    for m in METHODS {
        let spec = ReductionSpec { method: m, eliminate: Selection::Highest(inp.n_max) };
        let sys = ReducedFamily::new(inp.asm.clone(), spec)?.system(at)?;
        models.push(TimedModel {
            model: method_name(m),
            n_states: sys.n_states(),
            seconds_per_root_extraction: time_roots(&sys, repetitions),
        });
    }
    Ok(Timing { flight: at, repetitions: repetitions.max(1), eliminated: inp.n_max, models })
}

/// The q_f and ω_f errors (%) of `results` against `reference`, per `N`, for a figure.
fn figure_errors<'a>(
    rows: impl Iterator<Item = (&'a Flutter, &'a [Flutter; 3])>,
    closed: bool,
) -> crate::plots::StudyErrors {
    rows.map(|(reference, results)| {
        std::array::from_fn(|j| {
            let (p, r) = if closed { (results[j].closed, reference.closed) } else { (results[j].open, reference.open) };
            match (p, r) {
                (Some(p), Some(r)) => Some((pct(p.q, r.q), pct(p.omega, r.omega))),
                _ => None,
            }
        })
    })
    .collect()
}

/// The plots of `--plot DIR`: the errors of Table 1 as bars against the number eliminated
/// (`study-<loop>`), and with special constraints (`study-special-<loop>`, the seed's Figs.
/// 5-8) the same for the special fits and the two side by side
/// (`study-regular-vs-special-<loop>`).
fn plots(inp: &Inputs, cases: &Cases, plots: &PlotArgs) -> Result<Vec<PathBuf>> {
    let mut plotted = Vec::new();
    let Some(dir) = &plots.plot else { return Ok(plotted) };
    let loops: &[(&str, bool)] =
        if inp.gains.is_some() { &[("open-loop", false), ("closed-loop", true)] } else { &[("open-loop", false)] };
    let special = !cases.special_rows.is_empty();
    for &(stem, cl) in loops {
        let title = if cl { "closed loop" } else { "open loop" };
        let loop_key = if cl { "closed" } else { "open" };
        let unstable_in = |special_case: bool| {
            cases
                .unstable
                .iter()
                .filter(|u| {
                    u.loop_ == loop_key && u.within_table() && u.model.contains("special constraints") == special_case
                })
                .count()
        };
        let regular = figure_errors(cases.rows.iter().map(|r| (&cases.full, &r.results)), cl);
        let mut figures = vec![(
            format!("study-{stem}"),
            crate::plots::study(&inp.model.name, title, "the full model", &regular, unstable_in(false)),
        )];
        if special {
            let sp = figure_errors(cases.special_rows.iter().map(|r| (&r.full, &r.results)), cl);
            figures.push((
                format!("study-special-{stem}"),
                crate::plots::study(
                    &inp.model.name,
                    &format!("{title}, special constraints"),
                    "the full model with the same fit",
                    &sp,
                    unstable_in(true),
                ),
            ));
            figures.push((
                format!("study-regular-vs-special-{stem}"),
                crate::plots::study_regular_vs_special(
                    &inp.model.name,
                    title,
                    &regular,
                    &sp,
                    unstable_in(false) + unstable_in(true),
                ),
            ));
        }
        for (stem, figure) in figures {
            match figure {
                Some(figure) => plotted.extend(crate::plots::write(dir, plots.plot_format, &stem, &figure)?),
                None => crate::terminal::errln(&format!(
                    "note: no {title} flutter errors to plot (no flutter point of the full model or of any reduced model in the range); {stem} not written"
                ))?,
            }
        }
    }
    Ok(plotted)
}

/// The p-k check of the full model's open-loop flutter point (`None` without one), with
/// its warning on stderr.
fn full_pk_check(inp: &Inputs, full: &Flutter) -> Result<Option<PkCheckReport>> {
    let Some(p) = full.open else { return Ok(None) };
    let crossing = Crossing {
        q: p.q,
        velocity: p.velocity,
        omega: p.omega,
        kind: CrossingKind::Flutter,
        direction: Direction::Destabilizing,
    };
    let check = crate::pk_check::check(&inp.model, inp.sweep, crossing);
    let what = "full model's open-loop flutter point";
    if let Some(w) = check.warning(what, crate::pk_check::k_range(&inp.model), inp.quality.aero_states) {
        crate::terminal::errln(&w)?;
    }
    Ok(Some(check))
}

/// The p-k sweep check of the full model's open loop (docs/flutter-format.md, "The p-k
/// sweep check"): the p-k method over the whole sweep and its crossings that the full
/// model's state-space search does not have, with their warnings on stderr. The search,
/// its points' checks and the comparison are `asero flutter`'s on the full model, so a
/// hump the state space passes stable (which would make the full model's `q_f`, the
/// reference of every error, the wrong crossing) is reported here too.
fn full_sweep_check(inp: &Inputs) -> Result<crate::pk_check::PkSweepCheck> {
    let r = flutter_search(&inp.asm, inp.sweep, &LocusSettings::default())?;
    let mut report = crate::flutter_cmd::FlutterReport::statespace(&r, &inp.model, false);
    report.add_pk_checks(&inp.model, false)?;
    report.add_pk_sweep_check(&inp.model, &inp.asm);
    let check = report.pk_sweep_check.expect("the sweep check was just added");
    let [velocity, _, pressure] = crate::vgf_table::unit_names(&inp.model);
    let (speed, q) = (crate::numbers::unit_suffix(velocity), crate::numbers::unit_suffix(pressure));
    for w in check.warnings(&speed, &q, crate::pk_check::k_range(&inp.model), inp.quality.aero_states) {
        crate::terminal::errln(&w)?;
    }
    Ok(check)
}

/// The report of the study.
fn report(
    inp: Inputs,
    cases: &Cases,
    timing: Timing,
    pk_check: Option<(Option<PkCheckReport>, crate::pk_check::PkSweepCheck)>,
    table4: table4::Outcome,
) -> StudyReport {
    let (pk_check, pk_sweep_check) = pk_check.map_or((None, None), |(p, s)| (Some(p), Some(s)));
    let closed = inp.gains.is_some();
    let full = &cases.full;
    let reductions = cases
        .rows
        .iter()
        .flat_map(|row| {
            METHODS.iter().zip(&row.results).map(|(m, r)| Reduction {
                eliminated: row.eliminated,
                eliminated_modes: row.names.clone(),
                method: method_name(*m),
                flutter: r.report(Some(full), closed),
            })
        })
        .collect();
    let constraints = cases.special().map(|sp| Constraints {
        special_modes: sp.names.clone(),
        regular: ConstrainedFull { flutter: full.report(None, closed), fit: inp.quality.clone() },
        special: ConstrainedFull { flutter: sp.full.report(Some(full), closed), fit: sp.quality.clone() },
    });
    StudyReport {
        model: inp.model.name.clone(),
        sweep: inp.sweep,
        n_modes: inp.model.n_modes(),
        eliminate_up_to: inp.n_max,
        full: full.report(None, closed),
        pk_check,
        pk_sweep_check,
        fit: inp.quality,
        reductions,
        timing,
        summary: cases.summary(),
        constraints,
        special_reductions: cases.special_study(closed),
        unstable_at_start: cases.unstable.clone(),
        table4_note: match &table4 {
            table4::Outcome::Omitted(why) => Some(why.clone()),
            table4::Outcome::Table(_) => None,
        },
        table4: match table4 {
            table4::Outcome::Table(t) => Some(t),
            table4::Outcome::Omitted(_) => None,
        },
        label: inp.label,
        units: inp.model.units,
    }
}

/// Runs `asero study`.
pub fn run(args: &StudyArgs) -> Result<()> {
    let (report, plotted) = build(args)?;
    if args.json {
        crate::terminal::outln(&serde_json::to_string_pretty(&report).expect("a study report serializes"))?;
        return Ok(());
    }
    crate::terminal::out(&report.text())?;
    if !plotted.is_empty() {
        crate::terminal::outln(&crate::plots::written(&plotted))?;
    }
    Ok(())
}

/// The report of `asero study` (its warnings on stderr, its plots written), not printed.
pub fn study_report(args: &StudyArgs) -> Result<StudyReport> {
    build(args).map(|(report, _)| report)
}

/// The study: the report and the plot files written.
fn build(args: &StudyArgs) -> Result<(StudyReport, Vec<PathBuf>)> {
    let inputs = Inputs::read(args)?;
    let cases = Cases::run(&inputs, args)?;
    let table4 = table4::run(&inputs, &cases)?;
    let mut plotted = plots(&inputs, &cases, &args.plots)?;
    if let table4::Outcome::Table(t) = &table4 {
        plotted.extend(table4_plot::write(&inputs.model.name, t, &args.plots)?);
    }
    let timing = timing(&inputs, &cases.full, args.repetitions)?;
    let pk_check =
        if args.no_pk_check { None } else { Some((full_pk_check(&inputs, &cases.full)?, full_sweep_check(&inputs)?)) };
    let report = report(inputs, &cases, timing, pk_check, table4);
    let inside = report.unstable_at_start.iter().filter(|u| u.within_table()).count();
    if inside > 0 {
        crate::terminal::errln(&format!(
            "warning: {inside} study case(s) unstable at the start of the sweep within the tabulated k (listed in the report): their flutter points are not crossings from a stable start"
        ))?;
    } else if !report.unstable_at_start.is_empty() {
        crate::terminal::errln(&format!(
            "note: {} study case(s) have roots unstable at the start of the sweep beyond the tabulated k (the fit extrapolates there; listed in the report)",
            report.unstable_at_start.len()
        ))?;
    }
    Ok((report, plotted))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        study: StudyArgs,
    }

    /// The Goland wing with special constraints, `N` up to 2 (the validate case's sweep;
    /// six modes, so the reduced models flutter), 4 lags to keep the fits quick.
    fn args() -> StudyArgs {
        let model = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/goland.ron");
        Cli::parse_from([
            "study",
            model,
            "--density",
            "0.002378",
            "--v-min",
            "100",
            "--v-max",
            "700",
            "--eliminate-up-to",
            "2",
            "--constraints",
            "special",
            "--lags",
            "4",
        ])
        .study
    }

    #[test]
    fn each_special_fit_zeroes_exactly_the_partitions_dynamic_residualization_neglects() {
        let args = args();
        let inp = Inputs::read(&args).unwrap();
        let fits = special_fits(&inp, &args).unwrap();
        assert_eq!(fits.iter().map(|f| f.n).collect::<Vec<_>>(), vec![1, 2], "one fit per N");
        let ns = inp.model.n_modes();
        let mut nonzero_elsewhere = 0;
        for f in &fits {
            assert_eq!(f.indices.len(), f.n);
            let e = |i: usize| f.indices.contains(&i);
            let a = &f.approximation;
            let gust0 = a.n_modes + a.n_controls;
            for i in 0..ns {
                for j in 0..a.A1[i].len() {
                    let structural = j < ns;
                    let gust = j >= gust0;
                    // [A_s1]_ee and [A_g1]_e; [A_s2]_re, [A_s2]_er, [A_s2]_ee (the seed,
                    // Eq. 22): exactly zero, not small.
                    let a1_zero = (structural && e(i) && e(j)) || (gust && e(i));
                    let a2_zero = structural && (e(i) || e(j));
                    if a1_zero {
                        assert_eq!(a.A1[i][j], 0.0, "N = {}: A1[{i}][{j}]", f.n);
                    }
                    if a2_zero {
                        assert_eq!(a.A2[i][j], 0.0, "N = {}: A2[{i}][{j}]", f.n);
                    }
                    if structural && !a2_zero && a.A2[i][j] != 0.0 {
                        nonzero_elsewhere += 1;
                    }
                }
            }
        }
        // The constraints zero those partitions only: the others are fitted.
        assert!(nonzero_elsewhere > 0);
    }

    #[test]
    fn the_special_reductions_are_built_from_each_n_s_special_fit() {
        let args = args();
        let inp = Inputs::read(&args).unwrap();
        let cases = Cases::run(&inp, &args).unwrap();
        assert_eq!(cases.special_rows.len(), 2);
        for row in &cases.special_rows {
            let n = row.eliminated;
            // Independently: the special fit for the n modes the regular truncation names,
            // its full model and its reductions, searched as the study searches.
            let ix = reduced(&inp, n, Method::Truncation).unwrap().eliminated(inp.rest.velocity).unwrap();
            let mut fit = args.fit.clone();
            fit.options.constraints =
                Some(format!("special:{}", ix.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(",")));
            let (asm, _) = assembler(&inp.model, &fit, "test").unwrap();
            let (full, _) = first_onset(&asm, inp.sweep, None).unwrap();
            assert_eq!(full.map(|p| p.q), row.full.open.map(|p| p.q), "N = {n}: the full special model");
            for (j, m) in METHODS.iter().enumerate() {
                let spec = ReductionSpec { method: *m, eliminate: Selection::Highest(n) };
                let fam = ReducedFamily::new(asm.clone(), spec).unwrap();
                let (p, _) = first_onset(&fam, inp.sweep, None).unwrap();
                let got = row.results[j].open.map(|p| p.q);
                // The same computation: bit for bit.
                assert_eq!(p.map(|p| p.q), got, "N = {n}, {}", method_name(*m));
                // And not the regular fit's reduction (which the test would otherwise not tell).
                let regular = cases.rows[n - 1].results[j].open.map(|p| p.q);
                assert!(
                    got.is_some() && got != regular,
                    "N = {n}, {}: {got:?} vs regular {regular:?}",
                    method_name(*m)
                );
            }
        }
    }
}
