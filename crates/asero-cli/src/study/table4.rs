//! Table 4 of `asero study`: the gust response errors of the reduced models against the
//! full model, at one flight condition well below flutter (docs/study-format.md).
//!
//! Every system is assembled by the study's [`Assembler`] and reduced by
//! `asero_reduce::reduce_modes` with the modes of the study's rows, exactly as the flutter
//! cases' `ReducedFamily` does; the closed loop is `StateSpace::closed_loop` (Eq. 25 with
//! the reduced `D̃`), as `ClosedLoop` does for them. Continuous turbulence
//! (`asero_response::continuous_turbulence`) runs on the systems in the default gust
//! form (white noise through the filters), the 1-cos gusts
//! (`asero_response::one_minus_cosine`) on the systems assembled with the gust's signal
//! generator on the model's first gust column, each reduced model with the full model's
//! time step and record length.

use super::table4_report::{
    CasePeaks, CaseTurbulence, Compared, FullGust, FullResponses, FullTurbulenceOutput, GustCase, GustPeaks,
    GustSummary, GustWarning, PeakOutput, Ratios, Table4, TurbulenceOutput, worst,
};
use super::{Cases, Inputs, METHODS, Row, method_name};
use anyhow::{Context, Result};
use asero_flutter::Sweep;
use asero_response::{OneMinusCosine, ResponseError, TimeSettings, TimeWarning, Turbulence, TurbulenceSettings};
use asero_statespace::{FlightCondition, StateSpace};
use faer::Mat;

/// Table 4's speed as a fraction of the full model's open-loop flutter speed (or of the
/// top of a speed sweep without one): well below flutter, so that the stationary
/// response exists in every model.
pub const SPEED_FRACTION: f64 = 0.8;

/// The 1-cos gust gradients `H`, in semichords of the model (so in its length units).
pub const GRADIENTS_SEMICHORDS: [f64; 3] = [10.0, 25.0, 50.0];

/// `U_ds`, model velocity units: the response is linear and the errors relative.
pub const AMPLITUDE: f64 = 1.0;

/// What the study prints for Table 4: the table, or why there is none.
pub enum Outcome {
    /// The table.
    Table(Box<Table4>),
    /// Why there is no Table 4 (the model has no gust column).
    Omitted(String),
}

/// Table 4's flight condition and how it was chosen.
fn flight(inp: &Inputs, cases: &Cases) -> Result<(FlightCondition, String)> {
    let f = SPEED_FRACTION;
    let (p, basis) = match (inp.sweep, cases.full.open) {
        (Sweep::Velocity { .. }, Some(pt)) => (
            f * pt.velocity,
            format!(
                "{f} x the full model's open-loop flutter speed (well below flutter, so the stationary response exists in every model; closed loop at the same speed)"
            ),
        ),
        (Sweep::Velocity { v_max, .. }, None) => (
            f * v_max,
            format!(
                "{f} x the top speed of the sweep (the full model has no open-loop flutter point in the range; closed loop at the same speed)"
            ),
        ),
        (Sweep::DynamicPressure { .. }, Some(pt)) => (
            f * f * pt.q,
            format!(
                "{} x the full model's open-loop flutter q at the sweep's speed, i.e. {f} x its flutter equivalent airspeed (well below flutter; closed loop at the same q)",
                crate::numbers::sig(f * f)
            ),
        ),
        (Sweep::DynamicPressure { q_max, .. }, None) => (
            f * f * q_max,
            format!(
                "{} x the top q of the sweep at its speed (the full model has no open-loop flutter point in the range; closed loop at the same q)",
                crate::numbers::sig(f * f)
            ),
        ),
    };
    Ok((inp.sweep.flight(p)?, basis))
}

/// The peaks of one 1-cos response (the record itself is dropped).
struct PeakRun {
    dt: f64,
    steps: usize,
    outputs: Vec<String>,
    peaks: Vec<f64>,
    warnings: Vec<TimeWarning>,
}

impl PeakRun {
    fn of(sys: &StateSpace, gust: &OneMinusCosine, settings: &TimeSettings) -> Result<PeakRun, ResponseError> {
        let r = asero_response::one_minus_cosine(sys, gust, settings)?;
        Ok(PeakRun {
            dt: r.dt,
            steps: r.time.len() - 1,
            outputs: r.outputs,
            peaks: r.peaks.iter().map(|p| p.abs()).collect(),
            warnings: r.warnings,
        })
    }

    /// The settings that give a reduced model this run's time step and samples: `dt` a
    /// hair above this one's (`one_minus_cosine` rounds it down to end the gust on a step:
    /// the same step), and a record half a step short of this one's end (rounded up: the
    /// same number of steps).
    fn same_record(&self) -> TimeSettings {
        TimeSettings { dt: Some(self.dt * (1.0 + 1e-9)), duration: Some((self.steps as f64 - 0.5) * self.dt) }
    }
}

fn close(sys: StateSpace, gains: Option<&Mat<f64>>) -> Result<StateSpace> {
    Ok(match gains {
        Some(g) => sys.closed_loop(g)?,
        None => sys,
    })
}

/// The full model's responses in one loop: continuous turbulence (when the model has a
/// filtered gust) and one 1-cos run per gradient.
struct FullLoop {
    loop_: &'static str,
    gains: Option<Mat<f64>>,
    turbulence: Option<Result<Turbulence, ResponseError>>,
    peaks: Vec<Result<PeakRun, ResponseError>>,
}

/// The systems every case starts from (open loop): the turbulence system, one 1-cos
/// system per gradient.
struct Systems {
    noise: Option<StateSpace>,
    gusts: Vec<(OneMinusCosine, StateSpace)>,
    band: f64,
}

fn turbulence(sys: &StateSpace, band: f64) -> Result<Turbulence, ResponseError> {
    let settings = TurbulenceSettings { band: Some(band), ..Default::default() };
    asero_response::continuous_turbulence(sys, &settings)
}

/// Whether a response failed because the system is unstable: no stationary response, or
/// a 1-cos response that overflows (`one_minus_cosine` says so in its message).
fn unstable(e: &ResponseError) -> bool {
    match e {
        ResponseError::NotStationary { .. } => true,
        ResponseError::Form { what } => what.contains("overflows"),
        _ => false,
    }
}

fn compare_turbulence(full: &Turbulence, red: &Turbulence) -> CaseTurbulence {
    let outputs: Vec<TurbulenceOutput> = red
        .outputs
        .iter()
        .filter_map(|r| {
            let f = full.outputs.iter().find(|f| f.name == r.name)?;
            let band = |o: &asero_response::OutputTurbulence| {
                o.band_limited.as_ref().expect("a band was asked for").rms.clone()
            };
            Some(TurbulenceOutput {
                name: r.name.clone(),
                rms: Compared::figures(&f.rms, &r.rms),
                band_rms: Compared::figures(&band(f), &band(r)),
            })
        })
        .collect();
    let rms_infinite: Vec<String> =
        outputs.iter().filter(|o| o.rms.infinite_in_one()).map(|o| o.name.clone()).collect();
    let converged = |t: &Turbulence| t.outputs.iter().all(|o| o.band_limited.as_ref().is_none_or(|b| b.converged));
    CaseTurbulence {
        worst_rms_error: if rms_infinite.is_empty() { worst(outputs.iter().map(|o| &o.rms)) } else { None },
        rms_infinite,
        worst_band_rms_error: worst(outputs.iter().map(|o| &o.band_rms)),
        band_converged: converged(full) && converged(red),
        outputs,
    }
}

fn compare_peaks(h: f64, full: &PeakRun, red: &PeakRun) -> GustPeaks {
    let outputs: Vec<PeakOutput> = red
        .outputs
        .iter()
        .zip(&red.peaks)
        .filter_map(|(name, &r)| {
            let f = full.outputs.iter().position(|n| n == name)?;
            Some(PeakOutput { name: name.clone(), peak: Compared::values(full.peaks[f], r) })
        })
        .collect();
    GustPeaks { gradient_semichords: h, worst_error: worst(outputs.iter().map(|o| &o.peak)), outputs }
}

fn warnings_of(h: f64, run: &PeakRun) -> impl Iterator<Item = GustWarning> + '_ {
    run.warnings.iter().map(move |w| GustWarning { gradient_semichords: h, warning: w.clone() })
}

impl FullLoop {
    fn run(sys: &Systems, loop_: &'static str, gains: Option<&Mat<f64>>) -> Result<FullLoop> {
        let turbulence = match &sys.noise {
            Some(s) => Some(turbulence(&close(s.clone(), gains)?, sys.band)),
            None => None,
        };
        let mut peaks = Vec::new();
        for (gust, s) in &sys.gusts {
            peaks.push(PeakRun::of(&close(s.clone(), gains)?, gust, &TimeSettings::default()));
        }
        Ok(FullLoop { loop_, gains: gains.cloned(), turbulence, peaks })
    }

    fn report(&self, sys: &Systems) -> FullResponses {
        let (turbulence, turbulence_note) = match &self.turbulence {
            None => (None, Some(no_filter_note())),
            Some(Err(e)) => (None, Some(e.to_string())),
            Some(Ok(t)) => (
                Some(
                    t.outputs
                        .iter()
                        .map(|o| FullTurbulenceOutput {
                            name: o.name.clone(),
                            rms: o.rms.value(),
                            rms_infinite: match &o.rms {
                                asero_response::Figure::Infinite { reason } => Some(reason.clone()),
                                asero_response::Figure::Finite { .. } => None,
                            },
                            band_rms: o.band_limited.as_ref().and_then(|b| b.rms.value()),
                        })
                        .collect(),
                ),
                None,
            ),
        };
        let mut gusts = Vec::new();
        let mut notes = Vec::new();
        let mut warnings = Vec::new();
        for (h, run) in GRADIENTS_SEMICHORDS.iter().zip(&self.peaks) {
            match run {
                Ok(r) => {
                    warnings.extend(warnings_of(*h, r));
                    gusts.push(FullGust {
                        gradient_semichords: *h,
                        dt: r.dt,
                        record: r.steps as f64 * r.dt,
                        peaks: r.outputs.iter().cloned().zip(r.peaks.iter().copied()).collect(),
                    })
                }
                Err(e) => notes.push(format!("H = {h}: {e}")),
            }
        }
        let (one_minus_cosine, one_minus_cosine_note) =
            if notes.is_empty() { (Some(gusts), None) } else { (None, Some(notes.join("; "))) };
        FullResponses {
            loop_: self.loop_,
            n_states: sys.noise.as_ref().map_or(sys.gusts[0].1.n_states() - 3, StateSpace::n_states),
            turbulence,
            turbulence_note,
            one_minus_cosine,
            one_minus_cosine_note,
            warnings,
        }
    }

    /// One reduced model in this loop.
    fn case(&self, sys: &Systems, row: &Row, j: usize) -> Result<GustCase> {
        let method = METHODS[j];
        let gains = self.gains.as_ref();
        let reduce = |s: &StateSpace| -> Result<StateSpace> {
            let r = asero_reduce::reduce_modes(s, &row.indices, method).with_context(|| {
                format!("Table 4: eliminating the {} highest modes by {}", row.eliminated, method_name(method))
            })?;
            close(r, gains)
        };
        let mut is_unstable = false;
        let (turbulence, turbulence_note, n_states) = match (&self.turbulence, &sys.noise) {
            (Some(Ok(full)), Some(noise)) => {
                let red = reduce(noise)?;
                let n = red.n_states();
                match turbulence(&red, sys.band) {
                    Ok(t) => (Some(compare_turbulence(full, &t)), None, n),
                    Err(e) => {
                        is_unstable |= unstable(&e);
                        (None, Some(e.to_string()), n)
                    }
                }
            }
            (Some(Err(e)), Some(noise)) => {
                (None, Some(format!("the full model's: {e}")), noise.n_states() - 2 * row.indices.len())
            }
            _ => (None, Some(no_filter_note()), sys.gusts[0].1.n_states() - 3 - 2 * row.indices.len()),
        };
        let mut gusts = Vec::new();
        let mut notes = Vec::new();
        let mut warnings = Vec::new();
        for ((h, (gust, s)), full) in GRADIENTS_SEMICHORDS.iter().zip(&sys.gusts).zip(&self.peaks) {
            let full = match full {
                Ok(f) => f,
                Err(e) => {
                    notes.push(format!("H = {h}: the full model's: {e}"));
                    continue;
                }
            };
            match PeakRun::of(&reduce(s)?, gust, &full.same_record()) {
                Ok(r) if r.steps != full.steps || r.dt != full.dt => notes.push(format!(
                    "H = {h}: the record differs from the full model's ({} steps of {:e} s against {} of {:e} s)",
                    r.steps, r.dt, full.steps, full.dt
                )),
                Ok(r) => {
                    warnings.extend(warnings_of(*h, &r));
                    gusts.push(compare_peaks(*h, full, &r));
                }
                Err(e) => {
                    is_unstable |= unstable(&e);
                    notes.push(format!("H = {h}: {e}"))
                }
            }
        }
        let (one_minus_cosine, one_minus_cosine_note) = if notes.is_empty() {
            let worst_error = gusts.iter().filter_map(|g| g.worst_error).reduce(f64::max);
            (Some(CasePeaks { gusts, worst_error }), None)
        } else {
            (None, Some(notes.join("; ")))
        };
        Ok(GustCase {
            eliminated: row.eliminated,
            method: method_name(method),
            loop_: self.loop_,
            n_states,
            unstable: is_unstable,
            turbulence,
            turbulence_note,
            one_minus_cosine,
            one_minus_cosine_note,
            warnings,
        })
    }
}

fn no_filter_note() -> String {
    "no gust has a shaping filter (dryden or von_karman): continuous turbulence needs one".into()
}

/// The summary of one response in one loop.
fn summary(cases: &[GustCase], loop_: &'static str, response: &'static str) -> GustSummary {
    let pick = |c: &GustCase| -> (Option<f64>, bool) {
        match response {
            "rms" => c.turbulence.as_ref().map_or((None, false), |t| (t.worst_rms_error, !t.rms_infinite.is_empty())),
            "band_rms" => (c.turbulence.as_ref().and_then(|t| t.worst_band_rms_error), false),
            _ => (c.one_minus_cosine.as_ref().and_then(|p| p.worst_error), false),
        }
    };
    let in_loop: Vec<&GustCase> = cases.iter().filter(|c| c.loop_ == loop_).collect();
    let mut infinite = [0usize; 3];
    let mut per_eliminated = Vec::new();
    for row in in_loop.chunks(3) {
        let v: Vec<(Option<f64>, bool)> = row.iter().map(|c| pick(c)).collect();
        for j in 0..3 {
            infinite[j] += usize::from(v[j].1);
        }
        let ratio = |j: usize| match (v[0].0, v[j].0) {
            (Some(t), Some(x)) if t > 0.0 => Some(x / t),
            _ => None,
        };
        per_eliminated.push(Ratios {
            eliminated: row[0].eliminated,
            static_over_truncation: ratio(1),
            dynamic_over_truncation: ratio(2),
        });
    }
    let mean = |f: fn(&Ratios) -> Option<f64>| {
        let v: Vec<f64> = per_eliminated.iter().filter_map(f).collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    let (s, d) = (mean(|r| r.static_over_truncation), mean(|r| r.dynamic_over_truncation));
    let verdict = verdict(s, d, infinite);
    GustSummary {
        loop_,
        response,
        per_eliminated,
        mean_static_over_truncation: s,
        mean_dynamic_over_truncation: d,
        truncation_infinite: infinite[0],
        static_infinite: infinite[1],
        dynamic_infinite: infinite[2],
        verdict,
    }
}

/// The ordering of the means in words (`infinite`: the `N` with an infinite worst error,
/// truncation, static, dynamic).
fn verdict(s: Option<f64>, d: Option<f64>, infinite: [usize; 3]) -> String {
    let mut words = Vec::new();
    for (name, n) in
        [("truncation", infinite[0]), ("static residualization", infinite[1]), ("dynamic residualization", infinite[2])]
    {
        if n > 0 {
            words.push(format!("{name} makes an output's sigma infinite at {n} N (a white-noise feedthrough)"));
        }
    }
    if let Some(s) = s.filter(|&s| s >= 1.0) {
        words.push(format!("static residualization does not beat truncation ({:.1} %)", 100.0 * s));
    }
    if let Some(d) = d.filter(|&d| d >= 1.0) {
        words.push(format!("dynamic residualization does not beat truncation ({:.1} %)", 100.0 * d));
    }
    match (s, d) {
        _ if infinite[2] > infinite[1] => words.push("so dynamic residualization does NOT beat static here".into()),
        (Some(s), Some(d)) if d < s => words.push("dynamic residualization beats static".into()),
        (Some(_), Some(_)) => words.push("dynamic residualization does NOT beat static".into()),
        _ => words.push("no ratio to compare (errors missing, or truncation's zero)".into()),
    }
    words.join("; ")
}

/// Counts of the 1-cos warnings, as notes.
fn warning_notes(full: &[FullResponses], cases: &[GustCase]) -> Vec<String> {
    let all = full.iter().flat_map(|f| f.warnings.iter()).chain(cases.iter().flat_map(|c| c.warnings.iter()));
    let (mut unstable, mut coarse, mut lengthened, mut unsettled) = (0, 0, 0, std::collections::BTreeSet::new());
    let mut n_unsettled = 0;
    for w in all {
        match &w.warning {
            TimeWarning::Unstable { .. } => unstable += 1,
            TimeWarning::CoarseStep { .. } => coarse += 1,
            TimeWarning::Lengthened { .. } => lengthened += 1,
            TimeWarning::NotSettled { output, .. } => {
                n_unsettled += 1;
                unsettled.insert(output.clone());
            }
        }
    }
    let mut notes = Vec::new();
    if unstable > 0 {
        notes.push(format!("{unstable} 1-cos response(s) of unstable systems (the response grows; listed in --json)"));
    }
    if coarse > 0 {
        notes
            .push(format!("{coarse} 1-cos response(s) with a coarse time step (a peak between samples may be missed)"));
    }
    if lengthened > 0 {
        notes.push(format!(
            "{lengthened} 1-cos record(s) lengthened to the gust (the record asked for ended before it)"
        ));
    }
    if n_unsettled > 0 {
        let names: Vec<String> = unsettled.into_iter().collect();
        notes.push(format!(
            "{n_unsettled} 1-cos output record(s) not settled by the end of the record (last tenth above 5 % of the peak: {}); the peaks compare the same record",
            names.join(", ")
        ));
    }
    notes
}

/// Table 4 of the study, or why there is none.
pub fn run(inp: &Inputs, cases: &Cases) -> Result<Outcome> {
    if inp.model.gusts.is_empty() {
        return Ok(Outcome::Omitted("the model has no gust column, so no gust responses to compare".into()));
    }
    let (flight, flight_basis) = flight(inp, cases)?;
    let asm = &inp.asm;
    let b = asm.semichord();
    let band = asm.k_max() * flight.velocity / b;
    let filtered: Vec<String> = inp.model.gusts.iter().filter(|g| g.filter.is_some()).map(|g| g.name.clone()).collect();
    let noise = if filtered.is_empty() { None } else { Some(asm.assemble(flight)?) };
    let mut gusts = Vec::new();
    for h in GRADIENTS_SEMICHORDS {
        let gust = OneMinusCosine::new(h * b, AMPLITUDE)?;
        gusts.push((gust, gust.assemble(asm, flight, 0)?));
    }
    let sys = Systems { noise, gusts, band };
    let loops: Vec<(&'static str, Option<&Mat<f64>>)> = match &inp.gains {
        Some(g) => vec![("open", None), ("closed", Some(g))],
        None => vec![("open", None)],
    };
    // The full model in each loop, then every reduced model in each loop, in parallel
    // (each case on its own; results in the order of a serial run).
    let full_loops = crate::parallel::map(
        "study, table 4 (full model)",
        &loops,
        |(l, _)| format!("{l} loop"),
        |&(l, g)| FullLoop::run(&sys, l, g),
    )?;
    let list: Vec<(usize, &Row, usize)> = (0..full_loops.len())
        .flat_map(|i| cases.rows.iter().flat_map(move |row| (0..METHODS.len()).map(move |j| (i, row, j))))
        .collect();
    let label = |&(i, row, j): &(usize, &Row, usize)| {
        format!("{} loop, {} eliminated, {}", full_loops[i].loop_, row.eliminated, method_name(METHODS[j]))
    };
    let out = crate::parallel::map("study, table 4", &list, label, |&(i, row, j)| full_loops[i].case(&sys, row, j))?;
    let full: Vec<FullResponses> = full_loops.iter().map(|f| f.report(&sys)).collect();
    let mut summaries = Vec::new();
    for f in &full {
        let responses: &[&'static str] = if sys.noise.is_some() { &["rms", "band_rms", "peak"] } else { &["peak"] };
        for r in responses {
            summaries.push(summary(&out, f.loop_, r));
        }
    }
    let mut notes = warning_notes(&full, &out);
    let unconverged = out.iter().filter(|c| c.turbulence.as_ref().is_some_and(|t| !t.band_converged)).count();
    if unconverged > 0 {
        notes.push(format!("{unconverged} band-limited sigma quadrature(s) did not meet their tolerance"));
    }
    // Responses that could not be computed: the full model's once, each case's own.
    let sigma_note = |n: &Option<String>| n.clone().filter(|_| sys.noise.is_some());
    for f in &full {
        for (what, n) in [("sigma", sigma_note(&f.turbulence_note)), ("1-cos", f.one_minus_cosine_note.clone())] {
            if let Some(n) = n {
                notes.push(format!("full model, {} loop, {what}: {n}", f.loop_));
            }
        }
    }
    for c in &out {
        for (what, n) in [("sigma", sigma_note(&c.turbulence_note)), ("1-cos", c.one_minus_cosine_note.clone())] {
            if let Some(n) = n.filter(|n| !n.contains("the full model's")) {
                notes.push(format!("{} loop, {} ({} eliminated), {what}: {n}", c.loop_, c.method, c.eliminated));
            }
        }
    }
    Ok(Outcome::Table(Box::new(Table4 {
        flight,
        flight_basis,
        k_max: asm.k_max(),
        semichord: b,
        band: sys.noise.is_some().then_some(band),
        turbulence_gusts: filtered,
        discrete_gust: inp.model.gusts[0].name.clone(),
        gradients_semichords: GRADIENTS_SEMICHORDS.to_vec(),
        gradients: sys.gusts.iter().map(|(g, _)| g.gradient).collect(),
        amplitude: AMPLITUDE,
        full,
        cases: out,
        summary: summaries,
        notes,
    })))
}
