//! `asero flutter --matched-point`: at each Mach number, the altitude of the 1976 U.S.
//! Standard Atmosphere where the lowest instability speed equals Mach times the speed of
//! sound ([`asero_flutter::matched`]), by the method of `--method`.

use crate::conditions::{AltitudeKind, Length, atmosphere, sea_level_density, units_for};
use crate::flutter_cmd::{FlutterArgs, MethodArg};
use crate::numbers::sig;
use crate::table::{Align, Table};
use anyhow::{Context, Result, bail};
use asero_flutter::matched::{InstabilitySpeed, MatchedResult, MatchedStatus, matched_points};
use asero_flutter::{Direction, DivergencePoint, FlutterPoint, LocusSettings, Sweep, UnstableRoot};
use asero_model::{Model, Units};
use serde::Serialize;
use std::fmt::Write as _;

/// The default altitude grid: 0 to 20 km by 1 km (geometric), the range of most flutter
/// clearances; Brent's method refines between its points.
const DEFAULT_GRID_M: (f64, f64, f64) = (0.0, 20_000.0, 1_000.0);

/// The altitude tolerance of the refinement, m: 0.1 m, far below what a flutter clearance
/// reads (the density changes by 1e-5 relative over it) and above the searches' noise.
const TOLERANCE_M: f64 = 0.1;

/// The speed range of each altitude's search when --v-max is not given: up to 1.5 M a(h),
/// so that the matched speed is inside it with margin; from a twentieth of that.
const DEFAULT_TOP: f64 = 1.5;

/// What the instability at one altitude is.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Instability {
    /// `flutter`, `divergence` or `unstable_at_start` (already unstable at the sweep's
    /// lowest speed: its speed is that lowest speed, an upper bound).
    pub kind: &'static str,
    /// The branch.
    pub branch: String,
    /// Speed, model units.
    pub velocity: f64,
    /// Dynamic pressure, model units.
    pub q: f64,
    /// Frequency, rad/s (0 for divergence).
    pub omega: f64,
    /// Frequency, Hz.
    pub hz: f64,
}

/// One Mach number's analysis, as `--json` writes it.
#[derive(Clone, Debug, Serialize)]
pub struct MatchedReport {
    /// The Mach number.
    pub mach: f64,
    /// `statespace`, `pk` or `k`.
    pub method: &'static str,
    /// The altitude unit of `altitude` fields (`m`, `km`, `ft` or the model's length unit).
    pub altitude_unit: String,
    /// Geometric or geopotential.
    pub altitude_kind: AltitudeKind,
    /// The matched points with their flight condition.
    pub points: Vec<MatchedPointReport>,
    /// The verdict (docs/flight-conditions.md).
    pub status: MatchedStatus,
    /// The grid: altitude, `M a`, the instability speed, the margin.
    pub grid: Vec<GridRow>,
    /// Searches run in all.
    pub evaluations: usize,
}

/// A matched point with its flight condition, model units.
#[derive(Clone, Debug, Serialize)]
pub struct MatchedPointReport {
    /// Altitude in `altitude_unit`.
    pub altitude: f64,
    /// Density.
    pub density: f64,
    /// Speed of sound.
    pub speed_of_sound: f64,
    /// True air speed `V = M a`.
    pub velocity: f64,
    /// Equivalent airspeed (where the model states its units).
    pub eas: Option<f64>,
    /// Dynamic pressure `ρ V² / 2`.
    pub q: f64,
    /// The instability there.
    pub instability: Option<Instability>,
    /// Whether the margin grows with altitude (no flutter above, flutter below).
    pub stable_above: bool,
    /// Whether the refinement reached its tolerance.
    pub converged: bool,
}

/// A grid altitude.
#[derive(Clone, Debug, Serialize)]
pub struct GridRow {
    /// Altitude in `altitude_unit`.
    pub altitude: f64,
    /// `M a(h)`.
    pub matched_speed: f64,
    /// The lowest instability speed (`null`: none up to `searched_to`).
    pub instability_speed: Option<f64>,
    /// The top of the search's range where none was found.
    pub searched_to: Option<f64>,
    /// `V_f − M a` (`null`: undetermined; a lower bound where `instability_speed` is null).
    pub margin: Option<f64>,
}

/// The lowest instability of one search: the first flutter onset, divergence or a root
/// unstable at the start (roots beyond the tabulated k are not counted: the fit or the
/// table extrapolates there; the plain flutter run reports them).
fn lowest(
    sweep: Sweep,
    flutter: &[FlutterPoint],
    divergence: &[DivergencePoint],
    start: &[UnstableRoot],
) -> InstabilitySpeed<Instability> {
    let Sweep::Velocity { density, v_min, v_max } = sweep else {
        unreachable!("matched-point sweeps are speed sweeps")
    };
    let mut found: Vec<Instability> = Vec::new();
    for f in flutter.iter().filter(|f| f.direction == Direction::Destabilizing) {
        let hz = f.omega / std::f64::consts::TAU;
        found.push(Instability {
            kind: "flutter",
            branch: f.branch.clone(),
            velocity: f.velocity,
            q: f.q,
            omega: f.omega,
            hz,
        });
    }
    for d in divergence.iter().filter(|d| d.direction == Direction::Destabilizing) {
        found.push(Instability {
            kind: "divergence",
            branch: d.branch.clone(),
            velocity: d.velocity,
            q: d.q,
            omega: 0.0,
            hz: 0.0,
        });
    }
    for r in start.iter().filter(|r| !r.beyond_table) {
        let q = 0.5 * density * v_min * v_min;
        let branch = r.branch.clone();
        found.push(Instability { kind: "unstable_at_start", branch, velocity: v_min, q, omega: r.omega, hz: r.hz });
    }
    match found.into_iter().min_by(|a, b| a.velocity.total_cmp(&b.velocity)) {
        Some(i) => InstabilitySpeed::At(i.velocity, i),
        None => InstabilitySpeed::NoneUpTo(v_max),
    }
}

/// The search at one density by `--method`.
struct Searcher {
    method: MethodArg,
    model: Model,
    asm: Option<asero_statespace::Assembler>,
    gains: Option<Vec<f64>>,
    settings: LocusSettings,
}

impl Searcher {
    fn new(args: &FlutterArgs, model: &Model, mach: f64) -> Result<Searcher> {
        let model = model.at_mach(mach).with_context(|| format!("--mach {mach}"))?;
        let asm = match args.method {
            MethodArg::Statespace => {
                let approximation = crate::acquire::obtain_fit(&args.fit, &model)?;
                let asm = asero_statespace::Assembler::new(&model, &approximation);
                Some(asm.with_context(|| args.model.display().to_string())?)
            }
            _ if args.gains.is_some() => {
                bail!("--gains: the p-k and k methods here are open loop; use --method statespace for a closed loop")
            }
            _ => None,
        };
        let settings = LocusSettings { omega_max: args.omega_max, ..LocusSettings::default() };
        Ok(Searcher { method: args.method, model, asm, gains: args.gains.clone(), settings })
    }

    fn run(&self, sweep: Sweep) -> Result<InstabilitySpeed<Instability>> {
        Ok(match (self.method, &self.asm) {
            (MethodArg::Statespace, Some(asm)) => {
                let r = crate::flutter_cmd::search(asm, sweep, self.gains.as_deref(), &self.settings)?;
                lowest(sweep, &r.flutter, &r.divergence, &r.unstable_at_start)
            }
            (MethodArg::Pk, _) => {
                let r = asero_flutter::pk::pk_flutter(&self.model, sweep, &asero_flutter::pk::PkSettings::default())?;
                lowest(sweep, &r.flutter, &r.divergence, &r.unstable_at_start)
            }
            (MethodArg::K, _) => {
                let r = asero_flutter::kmethod::k_method(
                    &self.model,
                    sweep,
                    &asero_flutter::kmethod::KSettings::default(),
                )?;
                lowest(sweep, &r.flutter, &[], &r.unstable_at_start)
            }
            (MethodArg::Statespace, None) => unreachable!("the state-space searcher has its assembler"),
        })
    }
}

/// The grid of `--altitude` (default [`DEFAULT_GRID_M`]), increasing, at least two.
fn grid(args: &FlutterArgs) -> Result<Vec<Length>> {
    let mut g: Vec<Length> = args.conditions.altitude.iter().flatten().copied().collect();
    if g.is_empty() {
        let (from, to, step) = DEFAULT_GRID_M;
        let n = ((to - from) / step).round() as usize;
        let m = Some(crate::conditions::LengthUnit::M);
        g = (0..=n).map(|i| Length { value: from + i as f64 * step, unit: m }).collect();
    }
    if g.len() < 2 || g.windows(2).any(|w| w[0].unit != w[1].unit || w[0].value >= w[1].value) {
        bail!(
            "--matched-point: --altitude must be at least two increasing altitudes in one unit (a range FROM:TO:STEP, e.g. 0:20km:1km)"
        );
    }
    Ok(g)
}

/// One Mach number's analysis.
fn analyse(args: &FlutterArgs, model: &Model, units: Units, mach: f64, grid: &[Length]) -> Result<MatchedReport> {
    if mach.is_nan() || mach <= 0.0 {
        // The matched speed M a is zero: there is no speed at which to match.
        let from = if args.fit.options.mach.is_empty() { "the model's aero.mach" } else { "--mach" };
        bail!(
            "Mach {} (from {from}): the matched point needs a positive Mach number (the flight speed is M a); give --mach M",
            sig(mach)
        );
    }
    let searcher = Searcher::new(args, model, mach)?;
    let unit = grid[0].unit;
    let at = |h: f64| atmosphere(Length { value: h, unit }, args.conditions.altitude_kind, units);
    // Check the whole range first: an altitude outside the atmosphere is a usage error.
    for l in grid {
        at(l.value)?;
    }
    let speeds = |h: f64| -> Result<Sweep> {
        let a = at(h)?;
        let v_max = args.sweep.v_max.unwrap_or(DEFAULT_TOP * mach * a.speed_of_sound);
        Ok(Sweep::Velocity { density: a.density, v_min: args.sweep.v_min.unwrap_or(v_max / 20.0), v_max })
    };
    let metres_per_unit = Length { value: 1.0, unit }.metres(units);
    let values: Vec<f64> = grid.iter().map(|l| l.value).collect();
    let r: MatchedResult<Instability> = matched_points(
        &values,
        TOLERANCE_M / metres_per_unit,
        |h| at(h).map_or(f64::NAN, |a| mach * a.speed_of_sound),
        |h| searcher.run(speeds(h)?),
    )?;
    let rho0 = sea_level_density(model);
    let points = r
        .points
        .iter()
        .map(|p| {
            let a = at(p.altitude)?;
            let velocity = mach * a.speed_of_sound;
            Ok(MatchedPointReport {
                altitude: p.altitude,
                density: a.density,
                speed_of_sound: a.speed_of_sound,
                velocity,
                eas: rho0.map(|r0| velocity * (a.density / r0).sqrt()),
                q: 0.5 * a.density * velocity * velocity,
                instability: p.instability.clone(),
                stable_above: p.stable_above,
                converged: p.converged,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let grid = r
        .grid
        .iter()
        .map(|s| GridRow {
            altitude: s.altitude,
            matched_speed: s.matched_speed,
            instability_speed: s.instability_speed,
            searched_to: s.searched_to,
            margin: s.margin(),
        })
        .collect();
    Ok(MatchedReport {
        mach,
        method: method_name(args.method),
        altitude_unit: Length { value: 0.0, unit }.unit_name(units),
        altitude_kind: args.conditions.altitude_kind,
        points,
        status: r.status,
        grid,
        evaluations: r.evaluations,
    })
}

fn method_name(m: MethodArg) -> &'static str {
    match m {
        MethodArg::Statespace => "statespace",
        MethodArg::Pk => "pk",
        MethodArg::K => "k",
    }
}

/// The matched-point analysis of one model: one report per Mach number.
pub struct Matched {
    reports: Vec<MatchedReport>,
    units: Units,
}

/// Runs `asero flutter --matched-point` on `args.model` (the Mach numbers in parallel),
/// without printing it.
pub fn compute(args: &FlutterArgs) -> Result<Matched> {
    let model = crate::files::read_model(&args.model)?;
    let label = args.model.display().to_string();
    let units = units_for(&model, "--matched-point").with_context(|| label.clone())?;
    let grid = grid(args)?;
    let machs = if args.fit.options.mach.is_empty() { vec![model.aero.mach] } else { args.fit.options.mach.clone() };
    let reports = crate::parallel::map(
        "matched points",
        &machs,
        |m| format!("Mach {m}"),
        |&m| analyse(args, &model, units, m, &grid).with_context(|| format!("{label}: matched point at Mach {m}")),
    )?;
    Ok(Matched { reports, units })
}

impl Matched {
    /// The `--json` value: `{"matched_point": [...]}`.
    pub fn json(&self) -> serde_json::Value {
        serde_json::json!({ "matched_point": self.reports })
    }

    /// The warnings of results that are not a clean match (stderr).
    pub fn warnings(&self) -> Result<()> {
        for r in &self.reports {
            if let Some(w) = warning(r) {
                crate::terminal::errln(&w)?;
            }
        }
        Ok(())
    }

    /// Prints the warnings (stderr) and the analysis (text or `--json`).
    pub fn print(&self, json: bool) -> Result<()> {
        self.warnings()?;
        if json {
            return Ok(crate::terminal::outln(
                &serde_json::to_string_pretty(&self.json()).expect("a matched-point report serializes"),
            )?);
        }
        for r in &self.reports {
            crate::terminal::out(&text(r, self.units))?;
        }
        Ok(())
    }
}

/// The stderr warning of a result that is not a clean match.
fn warning(r: &MatchedReport) -> Option<String> {
    let range = match (r.grid.first(), r.grid.last()) {
        (Some(a), Some(b)) => format!("{} to {} {}", a.altitude, b.altitude, r.altitude_unit),
        _ => String::new(),
    };
    let m = r.mach;
    match r.status {
        MatchedStatus::Matched => None,
        MatchedStatus::StableInRange => Some(format!(
            "warning: Mach {m}: no matched point in {range}: the instability speed exceeds M a at every altitude \
             (no flutter at this Mach number in the range; a matched point, if any, lies below it)"
        )),
        MatchedStatus::UnstableInRange => Some(format!(
            "warning: Mach {m}: no matched point in {range}: the instability speed is below M a at every altitude \
             (flutter at this Mach number throughout the range; a matched point, if any, lies above it)"
        )),
        MatchedStatus::Undetermined => Some(format!(
            "warning: Mach {m}: undetermined: at some altitudes the search found no instability but stopped below \
             M a; raise --v-max (or leave it out: the default searches to 1.5 M a)"
        )),
        MatchedStatus::NotConverged => {
            Some(format!("warning: Mach {m}: a matched point did not converge to {TOLERANCE_M} m"))
        }
    }
}

/// The printed analysis: the grid table and the matched points.
fn text(r: &MatchedReport, units: Units) -> String {
    let (vel, rho, p) = (units.velocity(), units.density(), units.pressure());
    let mut s = String::new();
    let kind = match r.altitude_kind {
        AltitudeKind::Geometric => "geometric",
        AltitudeKind::Geopotential => "geopotential",
    };
    writeln!(
        s,
        "matched-point analysis at Mach {} ({} method), 1976 U.S. Standard Atmosphere, {kind} altitude",
        sig(r.mach),
        r.method
    )
    .unwrap();
    let (au, ma, vf) = (format!("altitude ({})", r.altitude_unit), format!("M a ({vel})"), format!("V_f ({vel})"));
    let mut t = Table::new(&[
        (au.as_str(), Align::Right),
        (ma.as_str(), Align::Right),
        (vf.as_str(), Align::Right),
        ("V_f - M a", Align::Right),
    ])
    .indented("  ");
    for g in &r.grid {
        let vf = match (g.instability_speed, g.searched_to) {
            (Some(v), _) => sig(v),
            (None, Some(top)) => format!("> {}", sig(top)),
            _ => "-".into(),
        };
        // Without an instability the margin is a lower bound (the search's top minus M a).
        let bound = if g.instability_speed.is_none() { "> " } else { "" };
        let margin = g.margin.map_or("undetermined".into(), |m| {
            let sign = if m >= 0.0 { "+" } else { "" };
            format!("{bound}{sign}{}", sig(m))
        });
        t.row(vec![sig(g.altitude), sig(g.matched_speed), vf, margin]);
    }
    s.push_str(&t.render());
    if r.points.is_empty() {
        let status =
            serde_json::to_value(r.status).ok().and_then(|v| v.as_str().map(str::to_owned)).unwrap_or_default();
        writeln!(s, "no matched point in the range (status {status})").unwrap();
    }
    for m in &r.points {
        let flag = if m.converged { "" } else { " (NOT CONVERGED)" };
        writeln!(s, "matched point: altitude {} {}{flag}", sig(m.altitude), r.altitude_unit).unwrap();
        let eas = m.eas.map_or(String::new(), |e| format!(" (EAS {} {vel})", sig(e)));
        writeln!(
            s,
            "  V = M a = {} {vel}{eas}, q = {} {p}, density {} {rho}, a = {} {vel}",
            sig(m.velocity),
            sig(m.q),
            sig(m.density),
            sig(m.speed_of_sound)
        )
        .unwrap();
        if let Some(i) = &m.instability {
            writeln!(
                s,
                "  {} of branch {} at {} Hz ({} rad/s)",
                i.kind.replace('_', " "),
                i.branch,
                sig(i.hz),
                sig(i.omega)
            )
            .unwrap();
        }
        let (below, above) = if m.stable_above { ("flutter", "none") } else { ("none", "flutter") };
        writeln!(s, "  at Mach {}: {below} below this altitude, {above} above it", sig(r.mach)).unwrap();
    }
    s
}
