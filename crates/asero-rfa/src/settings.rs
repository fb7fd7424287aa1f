//! [`FitSettings`]: every knob of a fit, with documented defaults.

use crate::approximation::Method;
use crate::constraints::ConstraintSet;
use crate::error::{FitError, settings};
use crate::weights::Weighting;
use asero_model::Rows;
use serde::{Deserialize, Serialize};

/// The lag roots `R_m = −γ_m` of Eq. (2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Roots {
    /// [`automatic_lags`] roots by [`default_roots`] (the default).
    Automatic,
    /// `lags` roots by [`default_roots`]: `γ_i = 1.7 k_max (i / (n_L + 1))²`.
    Default {
        /// `n_L`, the number of lag roots (for Roger's method, per column).
        lags: usize,
    },
    /// The given lag coefficients `γ_m > 0`, distinct (`R = −diag(γ)`), as they are
    /// written for the lag terms `s̄ / (s̄ + γ)`.
    Given(Vec<f64>),
}

impl Default for Roots {
    /// [`Roots::Automatic`].
    fn default() -> Roots {
        Roots::Automatic
    }
}

/// The most lags [`Roots::Automatic`] takes.
pub const DEFAULT_LAGS: usize = 6;

/// The number of lags of [`Roots::Automatic`] for `n_tables` tabulated reduced
/// frequencies: `min(DEFAULT_LAGS, n_tables − 1)`, six for every table of seven or more
/// `k`.
///
/// Measured (issue #13) with the default gradient root search, state-space flutter
/// against p-k on the same tables (`asero fit --lags 2..8` with a speed range prints the
/// curve): on Nastran's HA145B (7 tables) the speed is +0.72 % / +0.43 % / +0.08 % /
/// −0.28 % off with 4 / 5 / 6 / 7 lags and the frequency −0.40 % / −0.37 % / −0.13 % /
/// +0.05 %, the fit and flutter search 0.18 s with six: six is the fewest within 0.3 %.
/// On random Theodorsen typical sections (8 tables, `asero-flutter`'s
/// `tests/default_accuracy.rs`) four lags already give 0.03 %, six 0.005 %. The fighter
/// wing (10 tables, Mach 0.9) stays 0.5–0.8 % off with 4 to 6 lags and takes 1.3 s with six
/// (0.24 s with four); with seven the search does not converge in its 1000 iterations there.
/// `asero flutter` checks every state-space point by p-k and names too few lags
/// as the likely cause above 0.5 %. At most one lag per table with `k > 0`, so that the
/// fit stays a least squares (the CLI warns from `n_L = n_k` on): with four lags on the
/// four tables of `fixtures/two-mode-example.ron` the optimized fit nears interpolation,
/// puts roots at `10⁻³ k_max` and makes `M_s + (q b²/V²) A_s2` singular inside the study's
/// sweep.
pub fn automatic_lags(n_tables: usize) -> usize {
    DEFAULT_LAGS.min(n_tables.saturating_sub(1)).max(1)
}

/// The default lag coefficients `γ_i = 1.7 k_max (i / (n_L + 1))²`, `i = 1..n_L`: the
/// default of ZAERO's minimum-state fit (ZONA Technology, ZAERO Theoretical Manual,
/// "Minimum-state method"). They spread the roots over `(0, 1.7 k_max)`, denser at low
/// `k`, where the lags of `Q(ik)` matter most.
pub fn default_roots(lags: usize, k_max: f64) -> Vec<f64> {
    (1..=lags).map(|i| 1.7 * k_max * (i as f64 / (lags as f64 + 1.0)).powi(2)).collect()
}

/// Where the alternation of the minimum-state fit starts.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Start {
    /// From Roger's fit with the same roots and constraints: `D_{:,m} E_{m,:}` is the
    /// best rank-1 approximation (SVD) of Roger's lag matrix `m`. Exact when the data are
    /// of the minimum-state form.
    #[default]
    Roger,
    /// From this `D` (`n_s × n_L`, finite). Roger's method ignores the start.
    Given(Rows),
}

/// Optimization of the lag roots.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum RootOptimization {
    /// Keep the roots as given.
    Off,
    /// Levenberg–Marquardt on the roots (`ln γ`) together with `D` and `E` (minimum
    /// state), or on the roots alone by variable projection (Roger), from the given or
    /// default roots: the default, see [`GradientSearch`].
    Gradient(GradientSearch),
    /// Nelder–Mead over `ln γ` of the converged cost (the alternation is the inner solve):
    /// derivative-free and about 50–300 times slower than [`RootOptimization::Gradient`]
    /// (`benches/README.md`); kept as an independent second method.
    NelderMead(NelderMead),
}

impl Default for RootOptimization {
    /// [`RootOptimization::Gradient`] with its defaults: on the Theodorsen sections,
    /// Goland's wing and HA145B, the optimized roots lower the normalized error 1.5–10
    /// times from ZAERO's formula, and they are what brings the state-space flutter point
    /// to within 0.2 % of the exact one (issue #13; `benches/README.md` has the figures).
    fn default() -> RootOptimization {
        RootOptimization::Gradient(GradientSearch::default())
    }
}

/// Settings of the gradient root search ([`RootOptimization::Gradient`]): Levenberg–Marquardt
/// with Nielsen's damping update on the weighted residuals, the Jacobian in `ln γ`
/// analytic (`src/lm.rs` explains the structure).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GradientSearch {
    /// Most iterations (each one a Cholesky solve of the `n_L (n_s + n_q + 1)` normal
    /// equations, minimum state). Default 500: on the fixtures and samples the search
    /// meets its tolerance in 10–200.
    pub max_iterations: usize,
    /// Stop when an accepted step lowers the cost by at most `tolerance` times the cost
    /// (with the damping small, or twice in a row). Default `1e-10`: Levenberg–Marquardt
    /// converges fast near the minimum, so this costs a few iterations and leaves the
    /// normalized error converged to about 10 digits.
    pub tolerance: f64,
    /// … or when 25 accepted steps together lowered the cost by at most
    /// `stall_tolerance` of it. Default `1e-3` (the normalized error then moves by 2e-5
    /// relative per step): where the least squares would push roots beyond the table
    /// (towards the upper bound, where a lag acts like a polynomial term) Gauss–Newton
    /// crawls along a flat valley, on HA145B with 8 lags by 0.15 % of the cost in 100
    /// steps; the flutter point moves by less than 0.01 % over such a crawl.
    pub stall_tolerance: f64,
    /// … or when the normalized error is at most `target_error`. Default `1e-5`: tabulated
    /// aerodynamics (doublet lattice, Nastran's `QHHL`) carry four or five significant
    /// digits, and on the Theodorsen sections a fit at `1e-5` puts the state-space flutter
    /// point within `1e-5` relative of the exact one; below it the search only chases the
    /// data's round-off (with as many lags as tables it would crawl towards
    /// interpolation).
    pub target_error: f64,
    /// Smallest relative separation of two roots, `γ_b ≥ (1 + min_separation) γ_a`; a
    /// step that would bring two roots closer is shortened, and roots that end at this
    /// separation are reported ([`crate::FitReport::roots_at_bound`]). Default 0.1, as
    /// [`NelderMead::min_separation`] (the reason is given there).
    pub min_separation: f64,
    /// Bounds on `γ / k_max`, widened to include the initial roots. Default `[1e-3, 10]`,
    /// as [`NelderMead::bounds`].
    pub bounds: [f64; 2],
}

impl Default for GradientSearch {
    fn default() -> GradientSearch {
        GradientSearch {
            max_iterations: 1000,
            tolerance: 1e-10,
            stall_tolerance: 1e-3,
            target_error: 1e-5,
            min_separation: 0.1,
            bounds: [1e-3, 10.0],
        }
    }
}

/// How the minimum-state fit solves for `D` and `E` at fixed roots.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Solver {
    /// Levenberg–Marquardt on `D` and `E` together (the default): it converges in tens of
    /// iterations where the alternation crawls for thousands (HA145B with six lags: 1,597
    /// sweeps); `benches/README.md` has the measurement.
    #[default]
    LevenbergMarquardt,
    /// The alternation of exact least squares for `E` and `D` ([`crate::fit()`]), with its
    /// line search: the cost never increases, but it converges linearly.
    Alternation,
}

/// Settings of the Nelder–Mead search over `x = ln γ`. The coefficients are the
/// dimension-adaptive ones of Gao and Han ("Implementing the Nelder–Mead simplex algorithm
/// with adaptive parameters", Comput. Optim. Appl. 51, 2012): reflection 1, expansion
/// `1 + 2/n`, contraction `0.75 − 1/(2n)`, shrink `1 − 1/n` for `n ≥ 2` roots; for one
/// root the classic ones of Nelder and Mead (1965), 1, 2, ½, ½ (Gao and Han's shrink
/// factor would be 0 there).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NelderMead {
    /// Most cost evaluations (each one an alternation, warm-started). Default 1000: with
    /// four roots the search meets its tolerance in about 150–1000 evaluations on the
    /// sample and fixture problems (Goland, HA145B), though the cost hardly moves in the
    /// last few hundred.
    pub max_evaluations: usize,
    /// Stop when the costs over the simplex differ by at most `tolerance` times the best
    /// one (and the simplex is within `x_tolerance`). Default `1e-6`: the error (the
    /// square root of the cost) then changes by about `5e-7` relative, far below what the
    /// choice of roots is worth.
    pub tolerance: f64,
    /// … and every vertex is within `x_tolerance` of the best in `ln γ`. Default `1e-3`
    /// (0.1 % in `γ`: finer placement of a root does not change a fit measurably).
    pub x_tolerance: f64,
    /// Size of the initial simplex in `ln γ`. Default 0.3 (about ±35 % in `γ`).
    pub initial_step: f64,
    /// Smallest relative separation of two roots, `γ_b ≥ (1 + min_separation) γ_a`; a
    /// simplex point closer than that is rejected (infinite cost). Default 0.1: the roots
    /// of Eq. (2) must be distinct, and the search likes to cluster them (a cluster acts
    /// like a multiple pole, which the minimum-state form lacks); lags closer than ~10 %
    /// are nearly the same function of `k`, so `D`, `E` grow large with opposite signs
    /// and the alternation crawls (on the Goland wing with 1 % it did not converge in
    /// 2000 sweeps).
    pub min_separation: f64,
    /// Bounds on `γ / k_max`, widened to include the initial roots. Default `[1e-3, 10]`:
    /// a lag far outside the tabulated range is indistinguishable from a constant or a
    /// linear term there.
    pub bounds: [f64; 2],
    /// Tolerance of each evaluation's alternation (warm-started from the `D` of the best
    /// point so far). Default `1e-6`: enough to rank simplex points whose costs differ
    /// by more than the search's own `tolerance`; the final alternation at the best
    /// roots uses [`FitSettings::tolerance`].
    pub inner_tolerance: f64,
    /// Most sweeps of each evaluation's alternation. Default 100; the warm start carries
    /// the progress of one evaluation to the next.
    pub inner_max_iterations: usize,
}

impl Default for NelderMead {
    fn default() -> NelderMead {
        NelderMead {
            max_evaluations: 1000,
            tolerance: 1e-6,
            x_tolerance: 1e-3,
            initial_step: 0.3,
            min_separation: 0.1,
            bounds: [1e-3, 10.0],
            inner_tolerance: 1e-6,
            inner_max_iterations: 100,
        }
    }
}

/// All settings of a fit ([`crate::fit`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FitSettings {
    /// Minimum-state (default) or Roger's method.
    pub method: Method,
    /// The lag roots (default [`Roots::Automatic`]).
    pub roots: Roots,
    /// The constraints of Eqs. (26)–(28) (default [`ConstraintSet::Regular`], the seed's
    /// first choice in its example).
    pub constraints: ConstraintSet,
    /// The least-squares weights (default normalized per term).
    pub weighting: Weighting,
    /// Most sweeps (one `E` solve and one `D` solve) of the alternation at one set of
    /// roots. Default 2000: the alternation converges linearly; it meets the default
    /// tolerance in one sweep on the Theodorsen sections (rank-1 lag matrices), in about
    /// 250–500 on the Goland wing and Nastran's HA145B tables (`fixtures/`), and a sweep
    /// costs tens of microseconds at those sizes. The limit catches the slow "swamps"
    /// alternating least squares is known for, and says so in the status.
    pub max_iterations: usize,
    /// Stop the alternation when a sweep lowers the cost by at most `tolerance` times the
    /// cost. Default `1e-8`: the normalized error (the square root of the cost) then
    /// changes by at most `5e-9` relative per sweep. In the slow valleys of alternating
    /// least squares (close roots after a root search) the cost can go on falling at that
    /// rate for thousands of sweeps by a total of `1e-4` relative or so, far below the
    /// accuracy of tabulated aerodynamics.
    pub tolerance: f64,
    /// Where the alternation starts (default from Roger's fit).
    pub start: Start,
    /// Whether and how to optimize the roots (default [`RootOptimization::Gradient`]).
    pub root_optimization: RootOptimization,
    /// The minimum-state solver at fixed roots (default Levenberg–Marquardt). The gradient
    /// root search always uses Levenberg–Marquardt; this chooses the solve at fixed roots
    /// (before it, or alone) and the inner solve of the Nelder–Mead search's final roots.
    pub solver: Solver,
}

impl Default for FitSettings {
    fn default() -> FitSettings {
        FitSettings {
            method: Method::MinimumState,
            roots: Roots::default(),
            constraints: ConstraintSet::Regular,
            weighting: Weighting::default(),
            max_iterations: 2000,
            tolerance: 1e-8,
            start: Start::Roger,
            root_optimization: RootOptimization::default(),
            solver: Solver::default(),
        }
    }
}

/// The range of a given lag coefficient, as multiples of the largest tabulated `k`:
/// `10⁻⁶ k_max ≤ γ ≤ 10⁴ k_max`. Beyond it a lag term `ik/(ik + γ)` is, to every digit the
/// tables carry, a pure stiffness (`γ ≫ k`) or a pure apparent mass (`γ ≪ k`) term, and
/// the state-space root `−γ V / b` is 10⁴ times faster than the fastest tabulated motion or
/// a near-zero mode of the model; the root search's own bounds are `10⁻³ .. 10 k_max`
/// ([`GradientSearch::bounds`]). A `γ` of `1e300` lost the flutter point silently.
pub const GIVEN_ROOT_RANGE: (f64, f64) = (1e-6, 1e4);

/// Relative closeness at which two roots count as repeated.
pub(crate) const REPEATED_ROOT: f64 = 1e-8;

/// Checks a list of lag coefficients: positive, finite, distinct.
pub fn check_roots(gamma: &[f64]) -> Result<(), FitError> {
    if gamma.is_empty() {
        return Err(settings("roots", "at least one lag root is needed"));
    }
    for (i, &g) in gamma.iter().enumerate() {
        if !(g.is_finite() && g > 0.0) {
            return Err(FitError::NonNegativeRoot { index: i, value: g });
        }
    }
    for b in 0..gamma.len() {
        for a in 0..b {
            if (gamma[a] - gamma[b]).abs() <= REPEATED_ROOT * gamma[a].max(gamma[b]) {
                return Err(FitError::RepeatedRoot { first: a, second: b, value: gamma[b] });
            }
        }
    }
    Ok(())
}

impl FitSettings {
    /// The lag coefficients `γ` these settings give for data with largest `k` `k_max` and
    /// `n_tables` tables, checked.
    pub fn gammas(&self, k_max: f64, n_tables: usize) -> Result<Vec<f64>, FitError> {
        let g = match &self.roots {
            Roots::Automatic => default_roots(automatic_lags(n_tables), k_max),
            Roots::Default { lags } => {
                if *lags == 0 {
                    return Err(settings("roots.default.lags", "at least one lag root is needed"));
                }
                default_roots(*lags, k_max)
            }
            Roots::Given(g) => g.clone(),
        };
        check_roots(&g)?;
        let (min, max) = (GIVEN_ROOT_RANGE.0 * k_max, GIVEN_ROOT_RANGE.1 * k_max);
        if let Some((index, &value)) = g.iter().enumerate().find(|(_, x)| !(min..=max).contains(*x)) {
            return Err(FitError::RootOutOfRange { index, value, k_max, min, max });
        }
        Ok(g)
    }

    pub(crate) fn check(&self) -> Result<(), FitError> {
        if self.max_iterations == 0 {
            return Err(settings("max_iterations", "must be at least 1"));
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(settings("tolerance", format!("value {} must be positive and finite", self.tolerance)));
        }
        if let RootOptimization::Gradient(gs) = &self.root_optimization {
            let f = "root_optimization.gradient";
            if gs.max_iterations == 0 {
                return Err(settings(format!("{f}.max_iterations"), "must be at least 1"));
            }
            if !(gs.tolerance.is_finite() && gs.tolerance > 0.0) {
                return Err(settings(
                    format!("{f}.tolerance"),
                    format!("value {} must be positive and finite", gs.tolerance),
                ));
            }
            check_box(f, gs.min_separation, gs.bounds)?;
        }
        if let RootOptimization::NelderMead(nm) = &self.root_optimization {
            let f = "root_optimization.nelder_mead";
            if nm.max_evaluations == 0 {
                return Err(settings(format!("{f}.max_evaluations"), "must be at least 1"));
            }
            if nm.inner_max_iterations == 0 {
                return Err(settings(format!("{f}.inner_max_iterations"), "must be at least 1"));
            }
            for (name, v) in [
                ("tolerance", nm.tolerance),
                ("x_tolerance", nm.x_tolerance),
                ("initial_step", nm.initial_step),
                ("inner_tolerance", nm.inner_tolerance),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(settings(format!("{f}.{name}"), format!("value {v} must be positive and finite")));
                }
            }
            check_box(f, nm.min_separation, nm.bounds)?;
        }
        Ok(())
    }
}

/// Checks a root search's separation and bounds.
fn check_box(f: &str, min_separation: f64, bounds: [f64; 2]) -> Result<(), FitError> {
    if !(min_separation.is_finite() && min_separation >= 0.0) {
        return Err(settings(
            format!("{f}.min_separation"),
            format!("value {min_separation} must be finite and non-negative"),
        ));
    }
    let [lo, hi] = bounds;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
        return Err(settings(format!("{f}.bounds"), format!("[{lo}, {hi}] must satisfy 0 < lower < upper")));
    }
    Ok(())
}
