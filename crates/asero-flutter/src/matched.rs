//! The matched-point analysis: at a fixed Mach number `M`, the altitude where the flutter
//! speed equals the speed of the Mach number, `V_f(h) = M a(h)`, as ZAERO and Nastran
//! users run it (a flutter analysis is matched when the Mach number of its aerodynamics
//! is the Mach number of its speed at its density).
//!
//! This module knows no atmosphere: the caller gives the matched speed `V_m(h) = M a(h)`
//! and the instability speed `V_f(h)` (a flutter search at the density of `h`, any
//! method) as closures. [`matched_points`] evaluates them on the caller's grid of
//! altitudes, finds where the margin `V_f(h) − V_m(h)` changes sign, and refines each
//! sign change by Brent's method (module `root1d`) to the tolerance.
//!
//! Below a matched altitude the flutter speed is below the Mach number's speed (flutter
//! in the flight envelope at that Mach number); above it, above. A grid point where the
//! search finds no instability up to its top speed `v_max` counts as a positive margin
//! when `v_max ≥ V_m(h)` and as undetermined otherwise (the search did not reach the
//! matched speed): the result says so ([`MatchedStatus`]), it never guesses.

use serde::Serialize;

/// The instability speed at one altitude, as the caller's search found it.
#[derive(Clone, Debug, PartialEq)]
pub enum InstabilitySpeed<T> {
    /// The lowest speed of an instability (a flutter onset or a divergence), with the
    /// caller's description of it (`T`: its point, branch, frequency).
    At(f64, T),
    /// No instability up to the search's top speed (the argument).
    NoneUpTo(f64),
}

/// One altitude of the grid or of the refinement.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MatchedSample {
    /// Altitude (the caller's unit).
    pub altitude: f64,
    /// `V_m = M a(h)`.
    pub matched_speed: f64,
    /// The lowest instability speed `V_f(h)`; `None` when none was found up to
    /// `searched_to`.
    pub instability_speed: Option<f64>,
    /// The top of the search's speed range.
    pub searched_to: Option<f64>,
}

impl MatchedSample {
    /// The margin `V_f − V_m`: `Some(> 0)` without an instability up to `v_max ≥ V_m`;
    /// `None` where undetermined.
    pub fn margin(&self) -> Option<f64> {
        match (self.instability_speed, self.searched_to) {
            (Some(v), _) => Some(v - self.matched_speed),
            (None, Some(top)) if top >= self.matched_speed => Some(top - self.matched_speed),
            _ => None,
        }
    }
}

/// The verdict of a matched-point analysis over its altitude range.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MatchedStatus {
    /// At least one matched point found and refined to the tolerance.
    Matched,
    /// A sign change found, but Brent's method did not reach the tolerance.
    NotConverged,
    /// `V_f > V_m` at every altitude of the grid: no flutter at this Mach number in the
    /// range (a matched point, if any, lies below the lowest altitude).
    StableInRange,
    /// `V_f < V_m` at every altitude of the grid: flutter at this Mach number at every
    /// altitude of the range (a matched point, if any, lies above the highest).
    UnstableInRange,
    /// Some grid points undetermined (no instability found, but the search stopped below
    /// the matched speed) and no sign change between determined ones.
    Undetermined,
}

/// One matched point: a sign change of the margin, refined.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MatchedPoint<T> {
    /// The matched altitude.
    pub altitude: f64,
    /// `V_f = V_m` there (the instability speed of the final evaluation).
    pub speed: f64,
    /// The caller's description of the instability there (from the final evaluation).
    pub instability: Option<T>,
    /// Whether the margin grows with altitude across the point (the usual case: flutter
    /// below it, none above it); `false` for a point where flutter begins again above.
    pub stable_above: bool,
    /// Whether Brent's method reached the tolerance.
    pub converged: bool,
}

/// The result of [`matched_points`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MatchedResult<T> {
    /// The matched points, by increasing altitude.
    pub points: Vec<MatchedPoint<T>>,
    /// The grid evaluations, by the grid's order.
    pub grid: Vec<MatchedSample>,
    /// The verdict.
    pub status: MatchedStatus,
    /// Evaluations of the instability speed in all (grid and refinement).
    pub evaluations: usize,
}

/// The matched points of the margin `V_f(h) − V_m(h)` on `altitudes` (increasing, at least
/// two), each sign change refined to `tolerance` (in altitude) by Brent's method.
/// `matched_speed(h)` is `M a(h)`; `instability_speed(h)` runs the caller's search.
/// Errors of the search are passed on as they are.
pub fn matched_points<T: Clone, E>(
    altitudes: &[f64],
    tolerance: f64,
    matched_speed: impl Fn(f64) -> f64,
    mut instability_speed: impl FnMut(f64) -> Result<InstabilitySpeed<T>, E>,
) -> Result<MatchedResult<T>, E> {
    assert!(altitudes.len() >= 2 && altitudes.windows(2).all(|w| w[0] < w[1]), "an increasing grid of altitudes");
    assert!(tolerance > 0.0, "a positive tolerance");
    let mut evaluations = 0;
    let mut sample = |h: f64| -> Result<(MatchedSample, Option<T>), E> {
        evaluations += 1;
        let v_m = matched_speed(h);
        Ok(match instability_speed(h)? {
            InstabilitySpeed::At(v, t) => (
                MatchedSample { altitude: h, matched_speed: v_m, instability_speed: Some(v), searched_to: None },
                Some(t),
            ),
            InstabilitySpeed::NoneUpTo(top) => (
                MatchedSample { altitude: h, matched_speed: v_m, instability_speed: None, searched_to: Some(top) },
                None,
            ),
        })
    };
    let mut grid = Vec::with_capacity(altitudes.len());
    for &h in altitudes {
        grid.push(sample(h)?.0);
    }
    let mut points = Vec::new();
    for w in grid.windows(2) {
        let (Some(fa), Some(fb)) = (w[0].margin(), w[1].margin()) else { continue };
        if fa.signum() == fb.signum() && fa != 0.0 && fb != 0.0 {
            continue;
        }
        // Brent's closure cannot fail: the first error is kept and stops it (NaN).
        let mut failure = None;
        let mut last: Option<(MatchedSample, Option<T>)> = None;
        let solution = crate::root1d::brent(
            |h| match sample(h) {
                Ok(s) => {
                    let m = s.0.margin().unwrap_or(f64::NAN);
                    last = Some(s);
                    m
                }
                Err(e) => {
                    failure = Some(e);
                    f64::NAN
                }
            },
            w[0].altitude,
            w[1].altitude,
            fa,
            fb,
            tolerance / w[0].altitude.abs().max(w[1].altitude.abs()).max(tolerance),
            crate::root1d::MAX_BRENT,
        );
        if let Some(e) = failure {
            return Err(e);
        }
        let stable_above = fb > fa;
        let (altitude, converged) = match solution {
            Some(s) => (s.x, s.converged),
            // An undetermined margin inside the bracket stopped it: the bracket's middle.
            None => (0.5 * (w[0].altitude + w[1].altitude), false),
        };
        // The description at the reported altitude: Brent's best point need not be its
        // last evaluation, so evaluate there once more where it is not.
        let (s, t) = match last {
            Some(l) if l.0.altitude == altitude => l,
            _ => sample(altitude)?,
        };
        let (speed, instability) = (s.instability_speed.unwrap_or(s.matched_speed), t);
        points.push(MatchedPoint { altitude, speed, instability, stable_above, converged });
    }
    let margins: Vec<Option<f64>> = grid.iter().map(MatchedSample::margin).collect();
    let status = if !points.is_empty() {
        if points.iter().all(|p| p.converged) { MatchedStatus::Matched } else { MatchedStatus::NotConverged }
    } else if margins.iter().any(Option::is_none) {
        MatchedStatus::Undetermined
    } else if margins.iter().all(|m| m.is_some_and(|m| m > 0.0)) {
        MatchedStatus::StableInRange
    } else {
        MatchedStatus::UnstableInRange
    };
    Ok(MatchedResult { points, grid, status, evaluations })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An exponential atmosphere `ρ = ρ0 e^{−h/H}` with a constant speed of sound `a0`
    /// and a flutter point at a constant equivalent airspeed `E`, `V_f = E e^{h/(2H)}`:
    /// by hand, `E e^{h/(2H)} = M a0` at `h = 2H ln(M a0 / E)`. With H = 8000 m, a0 =
    /// 300 m/s, M = 0.8, E = 150 m/s: h = 16000 ln 1.6 = 7520.06 m.
    #[test]
    fn the_exponential_atmosphere_by_hand() {
        let (scale, a0, mach, eas) = (8000.0, 300.0, 0.8, 150.0);
        let grid: Vec<f64> = (0..=15).map(|i| i as f64 * 1000.0).collect();
        let r = matched_points(
            &grid,
            1e-3,
            |_| mach * a0,
            |h| Ok::<_, ()>(InstabilitySpeed::At(eas * (h / (2.0 * scale)).exp(), "bend-torsion")),
        )
        .unwrap();
        assert_eq!(r.status, MatchedStatus::Matched);
        assert_eq!(r.points.len(), 1);
        let p = &r.points[0];
        let by_hand = 2.0 * scale * (mach * a0 / eas).ln();
        assert!((by_hand - 7520.06).abs() < 0.01);
        // Within the tolerance asked, 1e-3 m.
        assert!((p.altitude - by_hand).abs() < 1e-3, "{} vs {by_hand}", p.altitude);
        assert!(p.stable_above && p.converged);
        assert!((p.speed - mach * a0).abs() < 1e-3);
        assert_eq!(p.instability, Some("bend-torsion"));
        // The grid plus a handful of Brent steps.
        assert!(r.evaluations < grid.len() + 20, "{}", r.evaluations);
    }

    #[test]
    fn no_sign_change_is_reported_as_such() {
        let grid = [0.0, 1000.0, 2000.0];
        let stable = matched_points(&grid, 1.0, |_| 100.0, |_| Ok::<_, ()>(InstabilitySpeed::<()>::NoneUpTo(200.0)));
        assert_eq!(stable.unwrap().status, MatchedStatus::StableInRange);
        let unstable = matched_points(&grid, 1.0, |_| 100.0, |_| Ok::<_, ()>(InstabilitySpeed::At(50.0, ())));
        assert_eq!(unstable.unwrap().status, MatchedStatus::UnstableInRange);
        // A search that stopped below the matched speed cannot tell.
        let short = matched_points(&grid, 1.0, |_| 100.0, |_| Ok::<_, ()>(InstabilitySpeed::<()>::NoneUpTo(90.0)));
        let short = short.unwrap();
        assert_eq!(short.status, MatchedStatus::Undetermined);
        assert_eq!(short.grid[0].margin(), None);
    }

    #[test]
    fn a_search_error_is_passed_on() {
        let r = matched_points(
            &[0.0, 1.0],
            0.1,
            |_| 1.0,
            |h| if h > 0.5 { Err("boom") } else { Ok(InstabilitySpeed::At(0.5, ())) },
        );
        assert_eq!(r.unwrap_err(), "boom");
    }
}
