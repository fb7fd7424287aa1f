//! `asero response`: frequency responses, continuous-turbulence RMS and 1-cos gust
//! responses of the state-space model at one flight condition (full, reduced or closed
//! loop), from `asero-response`. Output formats: docs/response-format.md.

use crate::acquire::{gains_for, prepare};
use crate::args::{PlotArgs, SystemArgs};
use crate::numbers::{sig, sig_digits};
use crate::reduce_cmd::{ReduceMethod, selection};
use crate::table::{Align, Table};
use anyhow::{Context, Result, bail};
use asero_model::field::number as num;
use asero_plot::{Content, Figure, Legend, Panel, Series, Style, XTicks};
use asero_response::{
    Figure as Fig, FrequencyResponse, Infinite, OneMinusCosine, TimeResponse, TimeSettings, TimeWarning, Turbulence,
    TurbulenceSettings,
};
use asero_statespace::{FlightCondition, GustInput, StateSpace};
use serde::Serialize;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// `asero response MODEL [fit source] --q Q|--density RHO --velocity V [options]`.
#[derive(clap::Args, Clone, Debug)]
pub struct ResponseArgs {
    /// Model, fit, flight condition, gains.
    #[command(flatten)]
    pub system: SystemArgs,
    /// Modes to eliminate (names or 0-based indices), with --method: the responses of the
    /// reduced model.
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "MODES",
        conflicts_with = "eliminate_highest",
        requires = "method"
    )]
    pub eliminate: Option<Vec<String>>,
    /// Eliminate the N modes of highest natural frequency, with --method.
    #[arg(long, value_name = "N", value_parser = crate::limits::at_least_one, requires = "method")]
    pub eliminate_highest: Option<usize>,
    /// Reduction method for --eliminate / --eliminate-highest.
    #[arg(long, value_enum)]
    pub method: Option<ReduceMethod>,
    /// Lowest frequency of the frequency responses, rad/s (default: a tenth of the lowest
    /// non-zero natural frequency).
    #[arg(long, value_parser = crate::limits::omega_max)]
    pub omega_min: Option<f64>,
    /// Highest frequency of the frequency responses, rad/s (default: three times the
    /// highest natural frequency). When given, the band-limited RMS over 0..omega-max is
    /// reported too.
    #[arg(long, value_parser = crate::limits::omega_max)]
    pub omega_max: Option<f64>,
    /// Points of the logarithmic frequency grid (2 to 100000).
    #[arg(long, default_value_t = 400, value_parser = clap::value_parser!(u32).range(2..=100_000))]
    pub points: u32,
    /// The gust column (name) of the 1-cos and frequency responses (default: the first).
    #[arg(long)]
    pub gust: Option<String>,
    /// 1-cos gust gradients H, comma-separated, model length units (default: 10, 25 and
    /// 50 reference semichords).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub gust_gradients: Option<Vec<f64>>,
    /// 1-cos design gust velocity U_ds, model velocity units (default 1: peaks per unit
    /// gust velocity).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub gust_velocity: f64,
    /// Time step of the 1-cos responses, s (default: 40 steps per period of the fastest
    /// oscillatory root, at most a hundredth of the gust).
    #[arg(long, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// Record length of the 1-cos responses, s (default: the gust plus three periods of
    /// the slowest root).
    #[arg(long, allow_hyphen_values = true)]
    pub duration: Option<f64>,
    /// Print the whole result as JSON (frequency responses, turbulence, time histories).
    #[arg(long)]
    pub json: bool,
    /// Write CSV files into this folder: frequency-response.csv, turbulence.csv,
    /// one-minus-cosine.csv (peaks) and one-minus-cosine-H<i>.csv (time histories).
    #[arg(long, value_name = "DIR", value_parser = crate::args::output_folder)]
    pub csv: Option<PathBuf>,
    /// Plots (Bode plots per input, 1-cos time histories per output).
    #[command(flatten)]
    pub plot: PlotArgs,
}

/// The whole result (the JSON of `--json`).
#[derive(Serialize)]
struct Report {
    model: String,
    flight: FlightCondition,
    #[serde(rename = "loop")]
    loop_: &'static str,
    eliminated: Vec<String>,
    method: Option<&'static str>,
    n_states: usize,
    /// The control inputs come first among the frequency responses' inputs.
    #[serde(skip)]
    n_controls: usize,
    /// The model's unit system, for the units of the text (`None`: "model units").
    #[serde(skip)]
    units: Option<asero_model::Units>,
    /// The unit of each output by name ([`output_units`]), for the text and the figures.
    #[serde(skip)]
    output_units: Vec<(String, String)>,
    gust: Option<GustInfo>,
    frequency_response: FrequencyResponse,
    turbulence: Result<Turbulence, String>,
    one_minus_cosine: Vec<TimeResponse>,
}

#[derive(Serialize)]
struct GustInfo {
    name: String,
    column: usize,
    filter: Option<asero_model::GustFilter>,
}

/// The flag checks that need no model (a bad value fails before any work).
fn check_flags(args: &ResponseArgs) -> Result<()> {
    if !(args.gust_velocity.is_finite() && args.gust_velocity != 0.0 && args.gust_velocity.abs() <= 1e6) {
        bail!("--gust-velocity {}: must be finite, non-zero and at most 1e6 in size", num(args.gust_velocity));
    }
    if let Some(dt) = args.dt
        && !(dt.is_finite() && dt > 0.0)
    {
        bail!("--dt {}: must be a positive time step (s)", num(dt));
    }
    if let Some(d) = args.duration
        && !(d.is_finite() && d > 0.0 && d <= 1e6)
    {
        bail!("--duration {}: must be a positive time up to 1e6 s", num(d));
    }
    if let (Some(lo), Some(hi)) = (args.omega_min, args.omega_max)
        && lo >= hi
    {
        bail!("--omega-min {} must be below --omega-max {}", num(lo), num(hi));
    }
    Ok(())
}

/// The 1-cos gust gradients: `--gust-gradients`, or 10, 25 and 50 semichords.
fn gradients(args: &ResponseArgs, model: &asero_model::Model) -> Result<Vec<f64>> {
    Ok(match &args.gust_gradients {
        Some(list) => {
            if list.is_empty() {
                bail!("--gust-gradients: give at least one gradient H");
            }
            if let Some(h) = list.iter().find(|h| !(h.is_finite() && **h > 0.0 && **h <= 1e6)) {
                bail!("--gust-gradients: H = {} must be a positive length up to 1e6 (model units)", num(*h));
            }
            if list.len() > 100 {
                bail!("--gust-gradients: at most 100 gradients ({} given)", list.len());
            }
            list.clone()
        }
        None => [10.0, 25.0, 50.0].iter().map(|c| c * model.semichord).collect(),
    })
}

/// Runs `asero response`.
pub fn run(args: &ResponseArgs) -> Result<()> {
    let a = &args.system;
    let flight = a.flight.flight()?;
    check_flags(args)?;
    let (model, asm) = prepare(&a.model, &a.fit)?;
    let reduce = match (&args.eliminate, args.eliminate_highest, args.method) {
        (None, None, None) => None,
        (e, h, Some(m)) => {
            if e.is_none() && h.is_none() {
                bail!("--method needs --eliminate MODES or --eliminate-highest N");
            }
            Some((selection(e.as_deref(), h, &model)?, m))
        }
        (_, _, None) => bail!("--eliminate and --eliminate-highest need --method truncation|static|dynamic"),
    };
    let column = match &args.gust {
        None => (!model.gusts.is_empty()).then_some(0),
        Some(name) => Some(model.gusts.iter().position(|g| &g.name == name).with_context(|| {
            let known: Vec<&str> = model.gusts.iter().map(|g| g.name.as_str()).collect();
            format!(
                "--gust '{name}': no such gust column (gusts: {})",
                if known.is_empty() { "none".into() } else { known.join(", ") }
            )
        })?),
    };
    let gradients = gradients(args, &model)?;
    // The system builder: assemble, close the loop, reduce (as `asero reduce`: the
    // selection is resolved on the open-loop full system, then the loop is closed).
    let build = |input: &GustInput| -> Result<StateSpace> {
        let mut sys = asm.assemble_with(flight, input)?;
        if let Some((sel, m)) = &reduce {
            let spec = asero_reduce::ReductionSpec { method: m.method(), eliminate: sel.clone() };
            sys = asero_reduce::reduce(&sys, &spec)?;
        }
        if let Some(g) = &a.gains {
            let gains = gains_for(&sys, g)?;
            sys = sys.closed_loop(&gains)?;
        }
        Ok(sys)
    };
    let noise = build(&GustInput::Filters)?;
    // Frequency responses: controls, then each filtered gust per unit gust velocity.
    let w = asero_model::natural_frequencies(&model);
    let mut positive: Vec<f64> = w.iter().flatten().copied().filter(|x| *x > 1e-9).collect();
    positive.sort_by(f64::total_cmp);
    let lo = args.omega_min.unwrap_or_else(|| 0.1 * positive.first().copied().unwrap_or(1.0));
    let hi = args.omega_max.unwrap_or_else(|| 3.0 * positive.last().copied().unwrap_or(10.0)).max(lo * 10.0);
    let grid = asero_response::log_grid(lo, hi, args.points as usize)?;
    let mut fr = asero_response::frequency_response(&noise, &grid)?;
    let filtered: Vec<asero_model::GustFilter> = model.gusts.iter().filter_map(|g| g.filter.clone()).collect();
    let filters: Vec<_> = filtered.iter().map(|f| asero_statespace::filters::gust_filter(f, flight.velocity)).collect();
    asero_response::per_gust_velocity(&mut fr, noise.inputs.len(), &filters);
    // Continuous turbulence.
    let turbulence = if noise.gust_inputs.is_empty() {
        Err("no gust has a shaping filter (dryden or von_karman in the model file): no continuous-turbulence input"
            .into())
    } else {
        asero_response::continuous_turbulence(
            &noise,
            &TurbulenceSettings { band: args.omega_max, ..Default::default() },
        )
        .map_err(|e| e.to_string())
    };
    // Discrete gusts.
    let mut discrete = Vec::new();
    if let Some(col) = column {
        for &h in &gradients {
            let gust = OneMinusCosine::new(h, args.gust_velocity)?;
            let sys = build(&GustInput::Realizations(vec![(col, gust.generator(flight.velocity))]))?;
            let r =
                asero_response::one_minus_cosine(&sys, &gust, &TimeSettings { dt: args.dt, duration: args.duration })
                    .with_context(|| {
                    format!("1-cos gust H = {h} (set by --gust-gradients; --dt and --duration set its record)")
                })?;
            discrete.push(r);
        }
    }
    let report = Report {
        model: model.name.clone(),
        flight,
        loop_: if a.gains.is_some() { "closed" } else { "open" },
        eliminated: noise.partition.eliminated.clone(),
        method: reduce.as_ref().map(|(_, m)| match m {
            ReduceMethod::Truncation => "truncation",
            ReduceMethod::Static => "static",
            ReduceMethod::Dynamic => "dynamic",
        }),
        n_states: noise.n_states(),
        n_controls: noise.inputs.len(),
        units: model.units,
        output_units: output_units(&model),
        gust: column.map(|c| GustInfo {
            name: model.gusts[c].name.clone(),
            column: c,
            filter: model.gusts[c].filter.clone(),
        }),
        frequency_response: fr,
        turbulence,
        one_minus_cosine: discrete,
    };
    emit(args, &report)
}

/// Writes the report: warnings, CSV, plots, then text or JSON on stdout.
fn emit(args: &ResponseArgs, report: &Report) -> Result<()> {
    warn(report)?;
    let csv = match &args.csv {
        Some(dir) => write_csv(dir, report)?,
        None => Vec::new(),
    };
    let mut plotted = Vec::new();
    if let Some(dir) = &args.plot.plot {
        for (stem, fig) in figures(report) {
            plotted.extend(crate::plots::write(dir, args.plot.plot_format, &stem, &fig)?);
        }
    }
    if args.json {
        crate::terminal::outln(&serde_json::to_string(report).expect("a response report serializes"))?;
    } else {
        crate::terminal::out(&text(report, args.omega_max.is_some()))?;
        if let Some(dir) = &args.csv {
            let what = format!("CSV ({})", csv.join(", "));
            crate::files::announce(&what, dir)?;
        }
        if !plotted.is_empty() {
            crate::terminal::outln(&crate::plots::written(&plotted))?;
        }
    }
    Ok(())
}

/// The warnings on stderr (also with --json): time-step, settling and stability.
fn warn(r: &Report) -> Result<()> {
    if let Err(e) = &r.turbulence {
        crate::terminal::errln(&format!("warning: continuous turbulence: {e}"))?;
    }
    for t in &r.one_minus_cosine {
        let h = sig(t.gust.gradient);
        let mut unsettled = Vec::new();
        for w in &t.warnings {
            match w {
                TimeWarning::CoarseStep { dt, omega, samples_per_period } => crate::terminal::errln(&format!(
                    "warning: 1-cos H = {h}: the time step {dt:.3e} s gives {samples_per_period:.1} samples per period of the fastest root ({:.2} Hz): the samples are exact, but peaks between them may be missed",
                    omega / (2.0 * PI)
                ))?,
                TimeWarning::Unstable { roots } => crate::terminal::errln(&format!(
                    "warning: 1-cos H = {h}: the system is unstable at this flight condition ({} root(s) with Re > 0, e.g. {} {} {}i rad/s): the response grows",
                    roots.len(),
                    sig_digits(roots[0].0, 5),
                    if roots[0].1 < 0.0 { '-' } else { '+' },
                    sig_digits(roots[0].1.abs(), 5)
                ))?,
                TimeWarning::Lengthened { requested, used } => crate::terminal::errln(&format!(
                    "warning: 1-cos H = {h}: --duration {} s ends before the gust (2H/V = {} s): the record was lengthened to the gust",
                    sig_digits(*requested, 4),
                    sig_digits(*used, 4)
                ))?,
                TimeWarning::NotSettled { output, ratio } => {
                    unsettled.push(format!("{output} ({:.0} %)", 100.0 * ratio))
                }
            }
        }
        if !unsettled.is_empty() {
            crate::terminal::errln(&format!(
                "warning: 1-cos H = {h}: not settled by the end of the record ({:.3} s; last tenth vs peak): {}; a later peak is possible (--duration)",
                t.time.last().copied().unwrap_or(0.0),
                unsettled.join(", ")
            ))?;
        }
    }
    Ok(())
}

fn figure_text(f: &Fig) -> String {
    match f {
        Fig::Finite { value } => sig(*value),
        Fig::Infinite { reason } => match reason {
            Infinite::Feedthrough => "inf (white-noise feedthrough Dw)".into(),
            Infinite::RateFeedthrough => "inf (rate has white noise)".into(),
            Infinite::Integrator { state } => format!("inf (free integrator {state})"),
        },
    }
}

/// The unit of every output the responses can have: a rate gyro's `φ' ξ̇` in rad/s, an
/// accelerometer's `φ ξ̈` in the model's length per s² (Eqs. 11-12), a modal displacement
/// `xi.<mode>` in the mode's own (generalized) coordinate.
fn output_units(model: &asero_model::Model) -> Vec<(String, String)> {
    let length = crate::numbers::Quantities::of(model.units).length;
    let sensors = model.sensors.iter().map(|s| {
        let unit = match s.kind {
            asero_model::SensorKind::AngularVelocity => "rad/s".to_string(),
            asero_model::SensorKind::Acceleration => format!("{length}/s^2"),
        };
        (s.name.clone(), unit)
    });
    let modes = model.modes.iter().map(|m| (format!("xi.{m}"), "modal coordinate".to_string()));
    sensors.chain(modes).collect()
}

impl Report {
    /// `name (unit)` of an output (the name alone when its unit is not known).
    fn with_unit(&self, name: &str) -> String {
        match self.output_units.iter().find(|(n, _)| n == name) {
            Some((_, unit)) => format!("{name} ({unit})"),
            None => name.to_string(),
        }
    }
}

/// The text report.
fn text(r: &Report, band: bool) -> String {
    let mut s = String::new();
    let u = crate::numbers::Quantities::of(r.units);
    let _ = writeln!(
        s,
        "{}: {} loop, q = {} {}, V = {} {}, density {} {}; {} states{}",
        r.model,
        r.loop_,
        sig(r.flight.q),
        u.pressure,
        sig(r.flight.velocity),
        u.velocity,
        sig(r.flight.density),
        u.density,
        r.n_states,
        match r.method {
            Some(m) => format!(", {m} reduction eliminating {}", r.eliminated.join(", ")),
            None => String::new(),
        }
    );
    let _ = writeln!(
        s,
        "\nContinuous turbulence (unit-intensity white noise through the gust filters; RMS per the filters' sigma):"
    );
    match &r.turbulence {
        Err(e) => {
            let _ = writeln!(s, "  not computed: {e}");
        }
        Ok(t) => {
            let mut columns = vec![
                ("output", Align::Left),
                ("RMS sigma_y", Align::Right),
                ("N0 (Hz, zero up-crossings/s)", Align::Right),
            ];
            if band {
                columns.extend([("RMS over 0..w_max", Align::Right), ("N0 over 0..w_max (Hz)", Align::Right)]);
            }
            let mut table = Table::new(&columns).indented("  ");
            for o in &t.outputs {
                let mut cells = vec![r.with_unit(&o.name), figure_text(&o.rms), figure_text(&o.n0_hz)];
                if let Some(b) = &o.band_limited {
                    cells.extend([figure_text(&b.rms), figure_text(&b.n0_hz)]);
                }
                table.row(cells);
            }
            s.push_str(&table.render());
            if let Some(w) = t.band {
                let _ = writeln!(s, "  band: 0 to {} rad/s ({} Hz)", sig(w), sig(w / (2.0 * PI)));
            }
        }
    }
    if let Some(gust) = &r.gust {
        let _ = writeln!(
            s,
            "\nDiscrete 1-cos gusts (gust '{}', CS-25.341 shape, U_ds = {} {}; peak |y| and its time):",
            gust.name,
            r.one_minus_cosine.first().map_or("-".into(), |t| sig(t.gust.amplitude)),
            u.velocity
        );
        let heads: Vec<String> =
            r.one_minus_cosine.iter().map(|t| format!("H = {} {}", sig(t.gust.gradient), u.length)).collect();
        let columns: Vec<(&str, Align)> =
            std::iter::once(("output", Align::Left)).chain(heads.iter().map(|h| (h.as_str(), Align::Left))).collect();
        let mut table = Table::new(&columns).indented("  ");
        for (o, name) in r.frequency_response.outputs.iter().enumerate() {
            let mut cells = vec![r.with_unit(name)];
            for t in &r.one_minus_cosine {
                let p = t.peaks[o];
                let tp = if p.max.abs() >= p.min.abs() { p.t_max } else { p.t_min };
                cells.push(format!("{} at {} s", sig(p.abs()), sig_digits(tp, 4)));
            }
            table.row(cells);
        }
        s.push_str(&table.render());
        for t in &r.one_minus_cosine {
            let _ = writeln!(
                s,
                "  H = {} {}: gust {} s, step {} s, record {} s",
                sig(t.gust.gradient),
                u.length,
                sig_digits(t.gust_duration, 4),
                sig_digits(t.dt, 4),
                sig_digits(t.time.last().copied().unwrap_or(0.0), 4)
            );
        }
    } else {
        let _ = writeln!(s, "\nDiscrete gusts: the model has no gust column.");
    }
    let f = &r.frequency_response;
    if f.inputs.is_empty() {
        let _ = writeln!(
            s,
            "\nFrequency responses: none (the model has no actuated control surface and no filtered gust)."
        );
        return s;
    }
    let _ = writeln!(
        s,
        "\nFrequency responses: {} outputs x {} inputs ({}), {} points from {} to {} rad/s ({} to {} Hz); --json, --csv DIR, --plot DIR",
        f.outputs.len(),
        f.inputs.len(),
        f.inputs.join(", "),
        f.omega.len(),
        sig(f.omega[0]),
        sig(*f.omega.last().unwrap()),
        sig(f.omega[0] / (2.0 * PI)),
        sig(*f.omega.last().unwrap() / (2.0 * PI)),
    );
    s
}

fn csv_name(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

/// Writes the CSV files of the report into `dir` (created if need be); returns their names.
fn write_csv(dir: &Path, r: &Report) -> Result<Vec<String>> {
    let mut names = Vec::new();
    let mut write = |name: String, text: &str| -> Result<()> {
        crate::files::write_atomic(&dir.join(&name), text.as_bytes())?;
        names.push(name);
        Ok(())
    };
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create the CSV folder", dir.display()))?;
    let f = &r.frequency_response;
    let mut s = String::from("omega_rad_s,f_hz,output,input,magnitude,phase_deg,re,im\n");
    for (k, h) in f.h.iter().enumerate() {
        let Some(h) = h else { continue };
        for (o, row) in h.iter().enumerate() {
            for (i, (re, im)) in row.iter().enumerate() {
                let _ = writeln!(
                    s,
                    "{:e},{:e},{},{},{:e},{:.6},{:e},{:e}",
                    f.omega[k],
                    f.omega[k] / (2.0 * PI),
                    csv_name(&f.outputs[o]),
                    csv_name(&f.inputs[i]),
                    re.hypot(*im),
                    im.atan2(*re).to_degrees(),
                    re,
                    im
                );
            }
        }
    }
    write("frequency-response.csv".into(), &s)?;
    if let Ok(t) = &r.turbulence {
        let mut s = String::from("output,rms,rms_note,n0_hz,n0_note,band_rms,band_n0_hz\n");
        let cell = |f: &Fig| match f {
            Fig::Finite { value } => (format!("{value:e}"), String::new()),
            Fig::Infinite { reason } => ("inf".into(), format!("{reason:?}").to_lowercase()),
        };
        for o in &t.outputs {
            let (a, an) = cell(&o.rms);
            let (b, bn) = cell(&o.n0_hz);
            let (c, d) =
                o.band_limited.as_ref().map_or((String::new(), String::new()), |b| (cell(&b.rms).0, cell(&b.n0_hz).0));
            let _ = writeln!(s, "{},{a},{},{b},{},{c},{d}", csv_name(&o.name), csv_name(&an), csv_name(&bn));
        }
        write("turbulence.csv".into(), &s)?;
    }
    if !r.one_minus_cosine.is_empty() {
        let mut s = String::from("H,U_ds,output,max,t_max,min,t_min,peak_abs\n");
        for t in &r.one_minus_cosine {
            for (o, p) in t.peaks.iter().enumerate() {
                let _ = writeln!(
                    s,
                    "{:e},{:e},{},{:e},{:e},{:e},{:e},{:e}",
                    t.gust.gradient,
                    t.gust.amplitude,
                    csv_name(&t.outputs[o]),
                    p.max,
                    p.t_max,
                    p.min,
                    p.t_min,
                    p.abs()
                );
            }
        }
        write("one-minus-cosine.csv".into(), &s)?;
        for (i, t) in r.one_minus_cosine.iter().enumerate() {
            let mut s = String::from("t_s,w_g");
            for o in &t.outputs {
                let _ = write!(s, ",{}", csv_name(o));
            }
            s.push('\n');
            for k in 0..t.time.len() {
                let _ = write!(s, "{:e},{:e}", t.time[k], t.gust_velocity[k]);
                for y in &t.values {
                    let _ = write!(s, ",{:e}", y[k]);
                }
                s.push('\n');
            }
            write(format!("one-minus-cosine-H{}.csv", i + 1), &s)?;
        }
    }
    Ok(names)
}

/// Bode plots (one figure per input: magnitude in dB and phase against frequency in Hz on
/// a log axis, one series per output) and 1-cos time histories (one figure per output,
/// one series per gust gradient).
fn figures(r: &Report) -> Vec<(String, Figure)> {
    let mut out = Vec::new();
    let f = &r.frequency_response;
    let units = crate::numbers::Quantities::of(r.units);
    let (speed, length) = (crate::numbers::unit_suffix(units.velocity), crate::numbers::unit_suffix(units.length));
    let tag = format!("{} loop, V = {}{speed}", r.loop_, sig(r.flight.velocity));
    for (i, input) in f.inputs.iter().enumerate() {
        let mut mag = Vec::new();
        let mut phase = Vec::new();
        for (o, name) in f.outputs.iter().enumerate() {
            let pts: Vec<(f64, f64, f64)> =
                f.h.iter()
                    .zip(&f.omega)
                    .filter_map(|(h, w)| {
                        let (re, im) = h.as_ref()?[o][i];
                        let m = re.hypot(im);
                        (m > 0.0 && m.is_finite())
                            .then(|| ((w / (2.0 * PI)).log10(), 20.0 * m.log10(), im.atan2(re).to_degrees()))
                    })
                    .collect();
            if pts.is_empty() {
                continue;
            }
            mag.push(Series::new(name.clone(), pts.iter().map(|p| (p.0, p.1)).collect(), Style::Line));
            phase.push(Series::new(name.clone(), pts.iter().map(|p| (p.0, p.2)).collect(), Style::Line));
        }
        if mag.is_empty() {
            continue;
        }
        let unit = if i < r.n_controls { "per unit command" } else { "per unit gust velocity" };
        let mut pm = Panel::new(format!("magnitude, {unit}"), "frequency f (Hz)", "|H| (dB)", Content::Lines(mag));
        pm.x_ticks = XTicks::Log10;
        let mut pp = Panel::new("phase", "frequency f (Hz)", "phase (deg)", Content::Lines(phase));
        pp.x_ticks = XTicks::Log10;
        pp.legend = Legend::Hidden;
        out.push((
            format!("bode-{}", file_stem(input)),
            Figure::new(format!("{}: input {input} ({tag})", r.model), vec![pm, pp]),
        ));
    }
    if !r.one_minus_cosine.is_empty() {
        for (o, name) in f.outputs.iter().enumerate() {
            let series: Vec<Series> = r
                .one_minus_cosine
                .iter()
                .map(|t| {
                    Series::new(
                        format!("H = {}{length}", sig(t.gust.gradient)),
                        t.time.iter().zip(&t.values[o]).map(|(a, b)| (*a, *b)).collect(),
                        Style::Line,
                    )
                })
                .collect();
            let p = Panel::new("", "time t (s)", r.with_unit(name), Content::Lines(series));
            let u = format!("{}{speed}", sig(r.one_minus_cosine[0].gust.amplitude));
            out.push((
                format!("one-minus-cosine-{}", file_stem(name)),
                Figure::new(format!("1-cos gust: {name}, U_ds = {u} ({tag})"), vec![p]),
            ));
        }
    }
    out
}

fn file_stem(s: &str) -> String {
    s.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' { c } else { '_' }).collect()
}
