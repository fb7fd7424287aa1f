//! What the CLI accepts: its resource limits and the ranges of its numeric flags.
//!
//! `docs/limits.md` is the one list of every limit of asero (these, and those of
//! `asero-wing` and `asero-io`), each with its value, its reason, where it is checked and
//! how to raise it. Each limit here is checked before the allocation it bounds, and its
//! error names the limit, its value and this file. The flag ranges are clap value parsers
//! ([`Range::parse`] and the functions below), so a value out of range is a usage error
//! (status 2) that states the range, before any file is read.

/// Most bytes read from one input file (model, planform, fit, constraint set, OUTPUT4):
/// 256 MiB. The largest real models (200 modes, 20 control and gust columns, 30 tables)
/// are about 60 MB as RON or JSON text and 20 MB as binary OUTPUT4; the cap is four times
/// that, and keeps a file that never ends (a link to `/dev/zero`) from exhausting memory.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// Most modes of a model: 1000, five times the largest real models (50–200 modes). The
/// state space has `2 n_s` structural states and is solved densely (`O(n³)` per root
/// extraction), so this keeps one extraction of the largest model at seconds.
pub const MAX_MODES: usize = 1000;

/// Most control and gust columns of `Q` (controls + gusts): 200; real models have up to
/// about 20 surfaces and a few gusts, and each column adds states (actuators, filters,
/// Roger lags) and a column to every fitted term.
pub const MAX_COLUMNS: usize = 200;

/// Most tabulated reduced frequencies of a model: 200; real tabulations have 6–30, and
/// every table adds two equations to each term's least squares.
pub const MAX_TABLES: usize = 200;

/// Most aerodynamic (lag) states of a fit: 4000 — `n_L` for the minimum-state method,
/// `n_L` times the columns of `Q` for Roger's. Roger's method with 6 lags on the largest
/// real model (220 columns) has 1320; the state matrices are dense, 4000 lag states make
/// them about 0.3 GB each.
pub const MAX_AERO_STATES: usize = 4000;

/// Most root extractions timed per model by `asero study --repetitions`: 10,000 (the
/// default is 200; the mean of Table 3 settles within a few hundred, and 10,000 take about
/// 5 s per model for the fighter wing's 42 states, 0.5 ms each in a release build).
pub const MAX_REPETITIONS: usize = 10_000;

/// Most worker threads of `--jobs`: 1024, far above the cores of one machine (asero's
/// work items are CPU-bound, more threads than cores only add switching), and low enough
/// that a mistyped `--jobs 100000` is refused rather than exhausting the process's threads.
pub const MAX_JOBS: usize = 1024;

/// The file these limits live in, for the errors that say how to raise one.
pub const FILE: &str = "crates/asero-cli/src/limits.rs";

/// The allowed values of a numeric flag: finite, in `[lo, hi]` (or `(lo, hi]` with
/// `lo_open`), with the reason for the range.
#[derive(Clone, Copy, Debug)]
pub struct Range {
    /// The quantity, as the message names it (`velocity`, `q`, `gain`).
    pub what: &'static str,
    /// The lower end.
    pub lo: f64,
    /// Whether the lower end itself is excluded.
    pub lo_open: bool,
    /// The upper end (included).
    pub hi: f64,
    /// Why the range is what it is (part of the message).
    pub reason: &'static str,
}

impl Range {
    /// `v` if it lies in the range, else the message that states the range.
    pub fn check(&self, v: f64) -> Result<f64, String> {
        let above_lo = if self.lo_open { v > self.lo } else { v >= self.lo };
        if v.is_finite() && above_lo && v <= self.hi {
            return Ok(v);
        }
        let problem = if v.is_finite() { "is outside" } else { "is not finite; the range is" };
        Err(format!("{} = {} {problem} {} ({})", self.what, number(v), self.text(), self.reason))
    }

    /// Parses `text` as a number in the range.
    pub fn parse(&self, text: &str) -> Result<f64, String> {
        let v: f64 = text.trim().parse().map_err(|_| format!("'{text}' is not a number"))?;
        self.check(v)
    }

    /// The range as text: `[0, 1e12]`, `(0, 1e8]`.
    pub fn text(&self) -> String {
        format!("{}{}, {}]", if self.lo_open { "(" } else { "[" }, number(self.lo), number(self.hi))
    }
}

/// A number as the messages write it: plain, or `1e-300` form when very large or small
/// (Rust's plain form of `1e-300` has 300 digits).
pub fn number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-3..1e4).contains(&v.abs()) { format!("{v:e}") } else { format!("{v}") }
}

/// Speeds: `--velocity`, `--v-min`, `--v-max`.
pub const VELOCITY: Range = Range {
    what: "velocity",
    lo: 1e-6,
    lo_open: false,
    hi: 1e8,
    reason: "model units: m/s, ft/s, in/s, mm/s or nondimensional; the state space holds V/b, (V/b)^2 and q/V^2, \
             which lose all precision or overflow outside it",
};

/// Dynamic pressures: `--q`, `--q-min`, `--q-max`.
pub const DYNAMIC_PRESSURE: Range = Range {
    what: "q",
    lo: 0.0,
    lo_open: false,
    hi: 1e12,
    reason: "model units: the highest flight dynamic pressures are about 1e5 Pa, so 1e12 leaves room for any \
             unit system; larger values come from typos and overflow q Q",
};

/// Air densities: `--density`.
pub const DENSITY: Range = Range {
    what: "density",
    lo: 0.0,
    lo_open: false,
    hi: 1e6,
    reason: "model units: sea-level air is 1.225 kg/m^3, 1.1e-7 slinch/in^3, 1.2e-12 t/mm^3; 1e6 is beyond water \
             in any of them",
};

/// `asero flutter --omega-max`, rad/s.
pub const OMEGA_MAX: Range = Range {
    what: "omega_max",
    lo: 0.0,
    lo_open: true,
    hi: 1e8,
    reason: "rad/s: the upper end of the frequency range of interest; zero or a negative value would count every \
             crossing as beyond the tabulated k",
};

/// Lag coefficients `γ` of `--roots` (reduced-frequency units, like `k`).
pub const ROOT: Range = Range {
    what: "lag root gamma",
    lo: 0.0,
    lo_open: true,
    hi: 1e3,
    reason: "reduced-frequency units like k: tabulated k end at 0.5-5, and the root search keeps roots within \
             1e-3 k_max .. 10 k_max; a root far beyond lags nowhere in the tables",
};

/// Closed-loop gains of `--gains`.
pub const GAIN: Range = Range {
    what: "gain",
    lo: -1e6,
    lo_open: false,
    hi: 1e6,
    reason: "a control deflection (rad) per sensor unit; beyond 1e6 no loop is physical and the closed-loop \
             matrices lose all precision",
};

/// Reduced frequencies of `asero import-op4 --k`.
pub const REDUCED_FREQUENCY: Range =
    Range { what: "k", lo: 0.0, lo_open: false, hi: 1e3, reason: "k = omega b / V: tabulations end at 0.5-5" };

/// The reference semichord of `asero import-op4 --semichord`.
pub const SEMICHORD: Range =
    Range { what: "semichord", lo: 1e-6, lo_open: false, hi: 1e9, reason: "model units: m, ft, in or mm" };

/// The Mach number of `asero import-op4 --mach` (recorded in the model).
pub const MACH: Range = Range {
    what: "mach",
    lo: 0.0,
    lo_open: false,
    hi: 100.0,
    reason: "tabulated aerodynamics reach hypersonic Mach numbers, not beyond",
};

/// clap value parser of [`VELOCITY`].
pub fn velocity(text: &str) -> Result<f64, String> {
    VELOCITY.parse(text)
}

/// clap value parser of [`DYNAMIC_PRESSURE`].
pub fn dynamic_pressure(text: &str) -> Result<f64, String> {
    DYNAMIC_PRESSURE.parse(text)
}

/// clap value parser of [`DENSITY`].
pub fn density(text: &str) -> Result<f64, String> {
    DENSITY.parse(text)
}

/// clap value parser of [`OMEGA_MAX`].
pub fn omega_max(text: &str) -> Result<f64, String> {
    OMEGA_MAX.parse(text)
}

/// clap value parser of [`ROOT`].
pub fn root(text: &str) -> Result<f64, String> {
    ROOT.parse(text)
}

/// clap value parser of [`GAIN`].
pub fn gain(text: &str) -> Result<f64, String> {
    GAIN.parse(text)
}

/// clap value parser of [`REDUCED_FREQUENCY`].
pub fn reduced_frequency(text: &str) -> Result<f64, String> {
    REDUCED_FREQUENCY.parse(text)
}

/// clap value parser of [`SEMICHORD`].
pub fn semichord(text: &str) -> Result<f64, String> {
    SEMICHORD.parse(text)
}

/// clap value parser of [`MACH`].
pub fn mach(text: &str) -> Result<f64, String> {
    MACH.parse(text)
}

/// clap value parser of `asero study --repetitions`: `1..=`[`MAX_REPETITIONS`].
pub fn repetitions(text: &str) -> Result<usize, String> {
    let n = whole(text).ok_or_else(|| format!("'{text}' is not a whole number of repetitions"))?;
    if n == 0 || n > MAX_REPETITIONS {
        return Err(format!(
            "{} repetitions is outside 1..={MAX_REPETITIONS} (the limit MAX_REPETITIONS: the mean time per root \
             extraction settles within a few hundred; raise the constant in {FILE} for more)",
            text.trim()
        ));
    }
    Ok(n)
}

/// clap value parser of the global `--jobs`: `1..=`[`MAX_JOBS`] threads.
pub fn jobs(text: &str) -> Result<usize, String> {
    let n = whole(text).ok_or_else(|| {
        format!("'{text}' is not a whole number of threads (1 runs serially; leave --jobs out for one per core)")
    })?;
    if n == 0 {
        return Err("0 threads: at least 1 (1 runs serially; leave --jobs out for one per core)".into());
    }
    if n > MAX_JOBS {
        return Err(format!(
            "{} threads is more than the limit of {MAX_JOBS} (MAX_JOBS: far above the cores of one machine; raise \
             the constant in {FILE} for more)",
            text.trim()
        ));
    }
    Ok(n)
}

/// `text` (trimmed) as a whole number, `None` if it is not one; digits beyond `usize` read
/// as `usize::MAX`, above every limit here, so that the caller's message says the number is
/// too large (quoting the text) rather than that it is no number.
pub fn whole(text: &str) -> Option<usize> {
    match text.trim().parse::<usize>() {
        Ok(n) => Some(n),
        Err(e) if *e.kind() == std::num::IntErrorKind::PosOverflow => Some(usize::MAX),
        Err(_) => None,
    }
}

/// clap value parser of a count that must be at least 1 (`--eliminate-up-to`,
/// `--eliminate-highest`) and at most [`MAX_MODES`]; the model bounds it more closely.
pub fn at_least_one(text: &str) -> Result<usize, String> {
    let n = whole(text).ok_or_else(|| format!("'{text}' is not a whole number"))?;
    if n == 0 {
        return Err("0: at least one mode must be eliminated".into());
    }
    if n > MAX_MODES {
        return Err(format!("{} is more than the modes of any model (MAX_MODES = {MAX_MODES})", text.trim()));
    }
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_state_the_range() {
        assert_eq!(VELOCITY.text(), "[1e-6, 1e8]");
        assert_eq!(OMEGA_MAX.text(), "(0, 1e8]");
        let e = velocity("1e-300").unwrap_err();
        assert!(e.starts_with("velocity = 1e-300 is outside [1e-6, 1e8]"), "{e}");
        let e = omega_max("-5").unwrap_err();
        assert!(e.starts_with("omega_max = -5 is outside (0, 1e8]"), "{e}");
        let e = gain("NaN").unwrap_err();
        assert!(e.starts_with("gain = NaN is not finite; the range is [-1e6, 1e6]"), "{e}");
        assert_eq!(dynamic_pressure("0"), Ok(0.0));
        assert!(dynamic_pressure("-1").unwrap_err().starts_with("q = -1 is outside [0, 1e12]"));
        assert_eq!(root("0.3"), Ok(0.3));
        assert!(root("1e300").unwrap_err().starts_with("lag root gamma = 1e300 is outside (0, 1000]"));
        assert_eq!(number(2000.0), "2000");
        assert_eq!(number(-1e6), "-1e6");
        assert!(repetitions("99999999999").unwrap_err().contains("MAX_REPETITIONS"));
        assert_eq!(jobs("2"), Ok(2));
        assert!(jobs("0").unwrap_err().starts_with("0 threads: at least 1"));
        assert!(jobs("two").unwrap_err().starts_with("'two' is not a whole number of threads"));
        assert!(jobs("-1").unwrap_err().starts_with("'-1' is not a whole number of threads"));
        assert!(jobs("5000").unwrap_err().contains("MAX_JOBS"));
        // Digits beyond usize are a number too large, quoted as given, not "no number".
        let huge = "1000000000000000000000000000000";
        assert!(jobs(huge).unwrap_err().starts_with(&format!("{huge} threads is more than the limit")));
        assert!(repetitions(huge).unwrap_err().starts_with(&format!("{huge} repetitions is outside")));
        assert!(at_least_one(huge).unwrap_err().starts_with(&format!("{huge} is more than the modes of any model")));
        assert_eq!(at_least_one("1000"), Ok(1000), "MAX_MODES itself: the model bounds it");
        assert_eq!((whole(" 7 "), whole("-1"), whole("1e3"), whole("")), (Some(7), None, None, None));
    }
}
