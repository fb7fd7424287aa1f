//! The k-method (American or V-g method) on the tabulated `Q(ik)`: flutter points from
//! harmonic motion with an artificial structural damping `g`, the classical reference of
//! the p-k method ([`crate::pk`]).
//!
//! # Equations
//!
//! In the model file's sign (aerodynamic force `+q Q ξ`), harmonic motion `ξ e^{iωt}` of
//! the undamped structure obeys `(−ω² M + K − q Q(ik)) ξ = 0` with `q = ½ ρ V²` and
//! `V = ω b / k`, so `q = ½ ρ ω² (b/k)²`. The k-method (Smilg & Wasserman, "Application of
//! Three-Dimensional Flutter Theory to Aircraft Structures", USAAF ACTR 4798, 1942; Scanlan
//! & Rosenbaum, *Aircraft Vibration and Flutter*, 1951; Nastran's K method, MSC Nastran
//! *Aeroelastic Analysis User's Guide*) adds a structural damping `g` that makes harmonic
//! motion possible at every `k`:
//!
//! ```text
//! K (1 + i g) ξ = ω² (M + ½ ρ (b/k)² Q(ik)) ξ,
//! ```
//!
//! a linear eigenproblem at each `k`. We solve `(M + ½ρ(b/k)² Q)⁻¹ K ξ = ν ξ`, whose
//! eigenvalue `ν = ω² / (1 + i g)` stays finite for rigid-body modes, and report the
//! k-method's eigenvalue `Λ = 1/ν = (1 + i g) / ω²`: `ω² = 1 / Re Λ`, `g = Im Λ / Re Λ`,
//! `V = ω b / k`. A root with `Re Λ ≤ 0` has no real frequency
//! ([`KRootKind::NoRealFrequency`]). `g` is not a physical damping, except at `g = 0`,
//! where the equations are the p-k method's at `Re p = 0`: a flutter point of one is a
//! flutter point of the other. `g > 0` is the damping the structure would need, so a
//! branch whose `g` grows through zero with the speed is a flutter onset.
//!
//! **Viscous damping.** With `B ≠ 0` the equation `(−ω² M + iω B + K − qQ) ξ = 0` is not
//! linear in `1/ω²`; the k-method here refuses such models ([`FlutterError::Unsupported`]);
//! use [`crate::pk::pk_flutter`].
//!
//! # The two sweeps
//!
//! - [`Sweep::Velocity`] (fixed density): the classical V-g scan above. `k` runs from high
//!   to low ([`KGrid`]), so `V` increases along each branch; flutter points whose speed lies
//!   in `v_min ..= v_max` are reported with `q_f = ½ ρ V_f²`. A crossing is an onset where
//!   `g` rises with `V`; where the branch's speed turns back across it (the k-method's loop
//!   near a coalescence) that reading fails, and the neutral point is excluded as
//!   [`Exclusion::DirectionUndetermined`] (counted in [`KDiagnostics::undecided_directions`],
//!   which flags the status).
//! - [`Sweep::DynamicPressure`] (fixed `V`, the density varies): at each `k` the frequency
//!   is fixed, `ω = k V / b`, and the unknown is `q`:
//!   `(K − ω² M) ξ = z Q(ik) ξ`, solved as `(K − ω² M)⁻¹ Q ξ = (1/z) ξ`. A real positive
//!   eigenvalue `z` is a neutral point, `q_f = z`. Here the reported `damping_g` is
//!   `Im z / Re z` (an artificial *aerodynamic* damping; zero exactly at the neutral
//!   points, without the stability meaning of `g`). Which side of the point is unstable is
//!   decided by the classical k-method at fixed density on either side of the matched
//!   density `ρ_f = 2 q_f / V²`: at `ρ_f (1 ± δ)` ([`KSettings::density_perturbation`]) the
//!   branch's `g` at the `k` where its speed is `V`. Points with `q_f` in `q_min ..= q_max`
//!   are reported.
//!
//! Branches are labelled by structural mode: for the fixed-density scan by a lead-in from
//! `ρ = 0` (in vacuo) at the first `k`, for the fixed-speed scan by the kinetic-energy
//! shares of the eigenvectors at the first `k`. Tracking from one `k` to the next and the
//! refinement of the crossings (Brent's method on the tracked branch's `g`, to a relative
//! width [`KSettings::refine_tolerance`] in `k`) are those of [`crate::pk`]. The k-method's
//! branches are curves in `k` (each point at its own speed), the p-k method's curves in
//! the swept parameter: they share their neutral points, not their paths, so where two
//! branches coalesce near flutter the two methods may give the flutter point different
//! labels (Edwards' 3-DOF section does: `alpha` here, `h` by p-k).
//!
//! The complex eigenproblems (`n_s × n_s`) are solved with faer's complex eigensolver
//! without balancing: they are small, and scaled by `M` or `K − ω² M`.

use crate::crossing::{ExcludedCrossing, Exclusion, mark_restabilization};
use crate::error::{FlutterError, check_count, check_positive};
use crate::interp::{Interpolation, TabulatedQ};
use crate::modes::{label_modes, mat};
use crate::root1d::{MAX_BRENT, brent};
use crate::sweep::Sweep;
use crate::tracking::{
    self, Candidate, Effort, Pred, Root, Tracking, TrackingSettings, continuation, interpolate, linspace,
};
use crate::types::{Direction, FlutterPoint, UnstableRoot, unstable};
use asero_model::FieldError;
use asero_model::{Model, Status};
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// The reduced frequencies of the k-method scan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KGrid {
    /// The positive tabulated `k`, each interval split into `subdivisions` equal parts.
    Tabulated {
        /// Parts per table interval (1: the tabulated `k` only).
        subdivisions: usize,
    },
    /// `count` equally spaced values from `k_max` down to `k_min`.
    Uniform {
        /// Smallest `k`, positive.
        k_min: f64,
        /// Largest `k`, at most the largest tabulated `k`.
        k_max: f64,
        /// Number of values, at least 2.
        count: usize,
    },
    /// Given values (positive, within the table; sorted and deduplicated here).
    Values(Vec<f64>),
}

/// Settings of [`k_method`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KSettings {
    /// The `k` scan. Default `Tabulated { subdivisions: 4 }`: four points per table
    /// interval, so that tracking and bracketing see the branches between the tables.
    pub grid: KGrid,
    /// Interpolation of `Q` in `k`. Default [`Interpolation::CubicSpline`].
    pub interpolation: Interpolation,
    /// Relative width in `k` to which a crossing is refined. Default `1e-12`.
    pub refine_tolerance: f64,
    /// Steps of the lead-in from `ρ = 0` at the first `k` (fixed density). Default 10.
    pub lead_in_steps: usize,
    /// Relative density step `δ` that decides the direction of a fixed-speed crossing.
    /// Default `1e-3`: large against the refinement tolerance, small against the distance
    /// to any other crossing.
    pub density_perturbation: f64,
    /// Mode tracking.
    pub tracking: TrackingSettings,
}

impl Default for KSettings {
    fn default() -> Self {
        KSettings {
            grid: KGrid::Tabulated { subdivisions: 4 },
            interpolation: Interpolation::CubicSpline,
            refine_tolerance: 1e-12,
            lead_in_steps: 10,
            density_perturbation: 1e-3,
            tracking: TrackingSettings::default(),
        }
    }
}

/// Which eigenproblem a [`KResult`] comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KFormulation {
    /// `K (1 + ig) ξ = ω² (M + ½ρ(b/k)² Q) ξ` at the sweep's density.
    FixedDensity,
    /// `(K − ω² M) ξ = z Q ξ` with `ω = k V / b` at the sweep's speed.
    FixedVelocity,
}

/// Whether a k-method root is physical.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KRootKind {
    /// A real frequency and, for the fixed-speed form, a positive `q`.
    Oscillatory,
    /// Fixed density: `Re Λ ≤ 0` (no real `ω`); `omega`, `velocity`, `q` and `damping_g`
    /// are NaN.
    NoRealFrequency,
    /// Fixed speed: `Re z ≤ 0` or `z` infinite (`Q ξ = 0`; no positive `q`); `q`, `density` and
    /// `damping_g` are NaN.
    NoPositivePressure,
}

/// One root of one branch at one `k`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KPoint {
    /// Reduced frequency.
    pub k: f64,
    /// Frequency `ω`, rad/s.
    pub omega: f64,
    /// True air speed `V = ω b / k`.
    pub velocity: f64,
    /// Dynamic pressure.
    pub q: f64,
    /// Density.
    pub density: f64,
    /// Fixed density: the k-method's `g = Im Λ / Re Λ`; fixed speed: `Im z / Re z`.
    pub damping_g: f64,
    /// Fixed density: `Λ = (1 + ig)/ω²`; fixed speed: `z`.
    pub eigenvalue: Complex64,
    /// Whether the root is physical.
    pub kind: KRootKind,
    /// How the step was assigned.
    pub tracking: Tracking,
}

/// One tracked k-method branch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KBranch {
    /// The structural mode it is labelled with.
    pub label: String,
    /// Its roots, from the largest `k` to the smallest.
    pub points: Vec<KPoint>,
}

/// Counters of a k-method solution.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct KDiagnostics {
    /// Steps accepted as [`Tracking::Ambiguous`] where a branch so marked is inside the
    /// swept range (its speed, or `q` at fixed speed, at either end of the step or between
    /// them), but for the benign ones below: what flags the status.
    pub ambiguous_steps: usize,
    /// Steps accepted as ambiguous in the range with one branch so marked, well damped at
    /// both ends ([`crate::pk::AmbiguousStep::damped`]): listed and counted, not flagging,
    /// since no labels can swap and no crossing can hide there.
    #[serde(default)]
    pub damped_ambiguous_steps: usize,
    /// Steps accepted as ambiguous where every branch so marked is outside the swept range
    /// (the k grid gives each branch the speeds its `k` asks for, beyond the range too):
    /// counted, neither listed nor flagging the status, since no reported point or
    /// in-range root depends on them.
    pub ambiguous_steps_outside_range: usize,
    /// Fixed speed: branches whose stability at the sweep's start `q_min` could not be
    /// decided (the classical k-method's speed at the start's density passes the fixed
    /// speed between two grid points, but the refinement found no point there; see
    /// [`KResult::unstable_at_start`]): flags the status. Always 0 at fixed density, where
    /// the start is read off the scan.
    pub start_undetermined: usize,
    /// Fixed speed: branches whose start is not judged because their speed at the start's
    /// density does not reach `V` on the grid (the `k` it needs lies beyond the table):
    /// counted, not flagging (as a branch without a point in the range at fixed density);
    /// the p-k method judges them.
    pub start_not_judged: usize,
    /// Neutral points in the range whose unstable side could not be determined
    /// ([`Exclusion::DirectionUndetermined`] in [`KResult::excluded`]): flags the status.
    pub undecided_directions: usize,
    /// Eigenvalue problems solved, lead-in and refinement included.
    pub eigen_solves: usize,
}

impl KDiagnostics {
    /// The verdict of these counters: [`Status::Flagged`] when steps were accepted as
    /// ambiguous (`ambiguous_steps > 0`), a branch's stability at the start could not be
    /// decided (`start_undetermined > 0`) or a neutral point's direction could not
    /// (`undecided_directions > 0`), else [`Status::Converged`] (the k-method has no
    /// iteration that can fail to converge: each `k` is one eigen-solve).
    pub fn status(&self) -> Status {
        let flagged = self.ambiguous_steps > 0 || self.start_undetermined > 0 || self.undecided_directions > 0;
        if flagged { Status::Flagged } else { Status::Converged }
    }
}

/// The result of [`k_method`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KResult {
    /// The sweep solved.
    pub sweep: Sweep,
    /// The eigenproblem used.
    pub formulation: KFormulation,
    /// One branch per structural mode, in the order of the model's modes.
    pub branches: Vec<KBranch>,
    /// Flutter crossings (both directions) within the sweep's range, by increasing `q`.
    pub flutter: Vec<FlutterPoint>,
    /// Crossings not reported, with the reason.
    pub excluded: Vec<ExcludedCrossing>,
    /// Branches already unstable at the start of the sweep. Fixed density: `g > 0` at the
    /// branch's first physical point in the range (its lowest speed). Fixed speed: the
    /// fixed-speed form's `damping_g` is an aerodynamic ratio without stability meaning, so
    /// the start `q_min` is decided by the classical k-method at the density
    /// `2 q_min / V²`, `g > 0` at the `k` where the branch's speed is `V` (in vacuo, `q_min =
    /// 0`, every root is neutral: `g = 0`).
    pub unstable_at_start: Vec<UnstableRoot>,
    /// The verdict, from the counters by [`KDiagnostics::status`]: `flagged` if steps were
    /// ambiguous, a fixed-speed start undecided or a neutral point's direction undecided,
    /// else `converged`.
    pub status: Status,
    /// The counters behind the status.
    pub diagnostics: KDiagnostics,
}

/// The two k-method eigenproblems of one model.
struct KSystem<'m> {
    model: &'m Model,
    n: usize,
    b: f64,
    m: Mat<c64>,
    k: Mat<c64>,
    q: TabulatedQ,
    /// The first failed eigen-solve of the scan (see [`KSystem::eig`]).
    failure: std::cell::RefCell<Option<FlutterError>>,
}

fn complex(a: &Mat<f64>) -> Mat<c64> {
    Mat::from_fn(a.nrows(), a.ncols(), |i, j| c64::new(a[(i, j)], 0.0))
}

impl<'m> KSystem<'m> {
    /// `Q_ss(ik)` as a complex matrix.
    fn q_at(&self, k: f64) -> Mat<c64> {
        let qa = self.q.eval(k).expect("k-method grids lie within the table");
        Mat::from_fn(self.n, self.n, |i, j| c64::new(qa.re[(i, j)], qa.im[(i, j)]))
    }

    /// Records the first failure of the scan and returns placeholder pairs (distinct real
    /// values, unit vectors) so that the tracking ends without a panic.
    fn fail(&self, k: f64, what: &'static str) -> Vec<Candidate> {
        self.failure.borrow_mut().get_or_insert(FlutterError::Singular { k, what });
        let n = self.n;
        (0..n)
            .map(|j| Candidate {
                value: Complex64::new(1.0 + j as f64, 0.0),
                vector: (0..n).map(|i| Complex64::new(f64::from(u8::from(i == j)), 0.0)).collect(),
            })
            .collect()
    }

    /// Eigenpairs of `X` (unit-norm vectors). A non-finite `X` (an overflow or a singular
    /// solve at this `k`) or faer's non-convergence is recorded in `failure` (the first
    /// one, which [`k_method`] returns as a [`FlutterError::Singular`]) and answered with
    /// placeholder pairs, so that the scan ends without a panic.
    fn eig(&self, x: &Mat<c64>, k: f64, solves: &mut usize) -> Vec<Candidate> {
        *solves += 1;
        let n = self.n;
        let finite = (0..n).all(|i| (0..n).all(|j| x[(i, j)].re.is_finite() && x[(i, j)].im.is_finite()));
        let evd = if finite { x.eigen().ok() } else { None };
        let Some(evd) = evd else {
            return self.fail(
                k,
                if finite { "the eigensolver did not converge" } else { "the k-method matrix is not finite" },
            );
        };
        (0..n)
            .map(|j| {
                let mut v: Vec<Complex64> = (0..n).map(|i| evd.U()[(i, j)]).collect();
                let norm = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
                if norm > 0.0 {
                    v.iter_mut().for_each(|z| *z /= norm);
                }
                Candidate { value: evd.S()[j], vector: v }
            })
            .collect()
    }

    /// Fixed density: the eigenpairs `ν = ω²/(1+ig)` of `(M + c Q(ik))⁻¹ K`, `c = ½ρ(b/k)²`
    /// (`c = 0`: in vacuo).
    fn nu(&self, k: f64, c: f64, solves: &mut usize) -> Vec<Candidate> {
        let a = if c == 0.0 {
            self.m.clone()
        } else {
            let q = self.q_at(k);
            Mat::from_fn(self.n, self.n, |i, j| self.m[(i, j)] + q[(i, j)] * c)
        };
        let x = a.partial_piv_lu().solve(&self.k);
        self.eig(&x, k, solves)
    }

    /// Fixed speed: the eigenvalues `μ` of `(K − ω² M)⁻¹ Q(ik)`, `ω = k V / b`, returned as
    /// `z = 1/μ` (tracked in `z`, which passes smoothly through zero where `ω` is a natural
    /// frequency, while `μ` has a pole there; `μ = 0` gives `z = 10³⁰⁰`). A singular
    /// `K − ω² M` (ω exactly a natural frequency) is avoided by a relative shift of `k` by
    /// 10⁻⁹.
    fn z(&self, k: f64, v: f64, solves: &mut usize) -> Vec<Candidate> {
        let mut kk = k;
        for _ in 0..4 {
            let w2 = (kk * v / self.b).powi(2);
            let a = Mat::from_fn(self.n, self.n, |i, j| self.k[(i, j)] - self.m[(i, j)] * w2);
            let x = a.partial_piv_lu().solve(self.q_at(kk.min(self.q.k_max())));
            if (0..self.n).all(|i| (0..self.n).all(|j| x[(i, j)].re.is_finite() && x[(i, j)].im.is_finite())) {
                let mut c = self.eig(&x, kk, solves);
                for ci in &mut c {
                    ci.value =
                        if ci.value == Complex64::new(0.0, 0.0) { Complex64::new(1e300, 0.0) } else { 1.0 / ci.value };
                }
                return c;
            }
            kk *= 1.0 - 1e-9;
        }
        self.fail(k, "K - omega^2 M is singular at four shifted k (a degenerate structure)")
    }
}

/// The roots of all branches from one eigen-solve, assigned to the predictions.
fn assigned(cands: Vec<Candidate>, preds: &[Pred], floor: f64, t: &TrackingSettings) -> Vec<Root<()>> {
    let (a, amb) = tracking::assign(preds, &cands, floor, t.mac_weight);
    (0..preds.len())
        .map(|b| Root { value: cands[a[b]].value, vector: cands[a[b]].vector.clone(), ambiguity: amb[b], extra: () })
        .collect()
}

/// The point of a fixed-density root `ν` at `k`.
fn density_point(nu: Complex64, k: f64, rho: f64, b: f64) -> KPoint {
    let lam = if nu == Complex64::new(0.0, 0.0) { Complex64::new(f64::INFINITY, 0.0) } else { 1.0 / nu };
    if !(lam.re > 0.0 && lam.re.is_finite()) {
        return KPoint {
            k,
            omega: f64::NAN,
            velocity: f64::NAN,
            q: f64::NAN,
            density: rho,
            damping_g: f64::NAN,
            eigenvalue: lam,
            kind: KRootKind::NoRealFrequency,
            tracking: Tracking::Clear,
        };
    }
    let omega = 1.0 / lam.re.sqrt();
    let v = omega * b / k;
    KPoint {
        k,
        omega,
        velocity: v,
        q: 0.5 * rho * v * v,
        density: rho,
        damping_g: lam.im / lam.re,
        eigenvalue: lam,
        kind: KRootKind::Oscillatory,
        tracking: Tracking::Clear,
    }
}

/// The point of a fixed-speed root `z` at `k`.
fn velocity_point(z: Complex64, k: f64, v: f64, b: f64) -> KPoint {
    let omega = k * v / b;
    if !(z.re > 0.0 && z.norm() < 1e299) {
        return KPoint {
            k,
            omega,
            velocity: v,
            q: f64::NAN,
            density: f64::NAN,
            damping_g: f64::NAN,
            eigenvalue: z,
            kind: KRootKind::NoPositivePressure,
            tracking: Tracking::Clear,
        };
    }
    KPoint {
        k,
        omega,
        velocity: v,
        q: z.re,
        density: 2.0 * z.re / (v * v),
        damping_g: z.im / z.re,
        eigenvalue: z,
        kind: KRootKind::Oscillatory,
        tracking: Tracking::Clear,
    }
}

impl KSettings {
    fn check(&self) -> Result<(), FlutterError> {
        match &self.grid {
            KGrid::Tabulated { subdivisions } => check_count("settings.grid.tabulated.subdivisions", *subdivisions)?,
            KGrid::Uniform { k_min, k_max, count } => {
                check_positive("settings.grid.uniform.k_min", *k_min)?;
                check_positive("settings.grid.uniform.k_max", *k_max)?;
                if k_max <= k_min {
                    return Err(FlutterError::Field(FieldError::OutOfRange {
                        field: "settings.grid.uniform.k_max".into(),
                        value: *k_max,
                        reason: "must exceed k_min".into(),
                    }));
                }
                if *count < 2 {
                    return Err(FlutterError::Field(FieldError::CountOutOfRange {
                        field: "settings.grid.uniform.count".into(),
                        value: *count,
                        reason: "must be at least 2".into(),
                    }));
                }
            }
            KGrid::Values(v) => {
                if v.len() < 2 {
                    return Err(FlutterError::Field(FieldError::CountOutOfRange {
                        field: "settings.grid.values".into(),
                        value: v.len(),
                        reason: "needs at least 2 values".into(),
                    }));
                }
                for (i, &k) in v.iter().enumerate() {
                    check_positive(&format!("settings.grid.values[{i}]"), k)?;
                }
            }
        }
        check_positive("settings.refine_tolerance", self.refine_tolerance)?;
        check_count("settings.lead_in_steps", self.lead_in_steps)?;
        check_positive("settings.density_perturbation", self.density_perturbation)?;
        if self.density_perturbation >= 0.5 {
            return Err(FlutterError::Field(FieldError::OutOfRange {
                field: "settings.density_perturbation".into(),
                value: self.density_perturbation,
                reason: "must be below 0.5".into(),
            }));
        }
        self.tracking.check("settings.tracking")
    }

    /// The scan, from the largest `k` to the smallest.
    fn grid(&self, model: &Model) -> Result<Vec<f64>, FlutterError> {
        let top = model.k_max();
        let mut ks = match &self.grid {
            KGrid::Tabulated { subdivisions } => {
                let t: Vec<f64> = model.k_values().into_iter().filter(|&k| k > 0.0).collect();
                let mut out = vec![t[0]];
                for w in t.windows(2) {
                    for j in 1..=*subdivisions {
                        out.push(if j == *subdivisions {
                            w[1]
                        } else {
                            w[0] + (w[1] - w[0]) * j as f64 / *subdivisions as f64
                        });
                    }
                }
                out
            }
            KGrid::Uniform { k_min, k_max, count } => {
                if *k_max > top {
                    return Err(FlutterError::Field(FieldError::OutOfRange {
                        field: "settings.grid.uniform.k_max".into(),
                        value: *k_max,
                        reason: "must not exceed the largest tabulated k (no extrapolation)".into(),
                    }));
                }
                linspace(*k_min, *k_max, count - 1)
            }
            KGrid::Values(v) => {
                for (i, &k) in v.iter().enumerate() {
                    if k > top {
                        return Err(FlutterError::Field(FieldError::OutOfRange {
                            field: format!("settings.grid.values[{i}]"),
                            value: k,
                            reason: "must not exceed the largest tabulated k (no extrapolation)".into(),
                        }));
                    }
                }
                v.clone()
            }
        };
        ks.sort_by(|a, b| b.total_cmp(a));
        ks.dedup();
        Ok(ks)
    }
}

/// Flutter points of `model` by the k-method over `sweep` (see the module docs for how
/// each [`Sweep`] variant is solved).
///
/// # Errors
/// [`FlutterError`] naming the field: an empty or reversed range, a non-positive density
/// or speed, a NaN, a grid outside the table, settings out of range, a model that fails
/// validation, or a model with viscous damping (`damping ≠ 0`:
/// [`FlutterError::Unsupported`]).
pub fn k_method(model: &Model, sweep: Sweep, settings: &KSettings) -> Result<KResult, FlutterError> {
    sweep.range()?;
    settings.check()?;
    model.validate()?;
    if model.damping.as_ref().is_some_and(|d| d.iter().flatten().any(|&x| x != 0.0)) {
        return Err(FlutterError::Unsupported {
            field: "damping".into(),
            reason: "the k-method needs B = 0 (its eigenproblem is linear in 1/omega^2 only without viscous damping); \
                     use the p-k method",
        });
    }
    let grid = settings.grid(model)?;
    let n = model.n_modes();
    let sys = KSystem {
        model,
        n,
        b: model.semichord,
        m: complex(&mat(&model.mass)),
        k: complex(&mat(&model.stiffness)),
        q: TabulatedQ::new(model, settings.interpolation),
        failure: std::cell::RefCell::new(None),
    };
    let t = &settings.tracking;
    let mut solves = 0usize;
    let (formulation, steps, floor) = match sweep {
        Sweep::Velocity { density, .. } => {
            let (steps, floor) = density_scan(&sys, &grid, density, settings, &mut solves);
            (KFormulation::FixedDensity, steps, floor)
        }
        Sweep::DynamicPressure { velocity, .. } => {
            let cands = sys.z(grid[0], velocity, &mut solves);
            let modes = label_modes(sys.model, &cands.iter().map(|c| c.vector.clone()).collect::<Vec<_>>());
            let mut first: Vec<Option<Root<()>>> = vec![None; n];
            for (c, &m) in cands.into_iter().zip(&modes) {
                first[m] = Some(Root { value: c.value, vector: c.vector, ambiguity: 0.0, extra: () });
            }
            let first: Vec<Root<()>> = first.into_iter().map(|r| r.expect("one root per mode")).collect();
            let mut floor = 1e-3 * first.iter().map(|r| r.value.norm()).filter(|&z| z < 1e299).fold(0.0, f64::max);
            if floor.is_nan() || floor <= 0.0 {
                floor = 1e-3;
            }
            let mut scan = |k: f64, preds: &[Pred], _: Option<usize>, _: Effort| {
                assigned(sys.z(k, velocity, &mut solves), preds, floor, t)
            };
            (
                KFormulation::FixedVelocity,
                continuation(&grid, first, t, floor, &[Effort::Robust], &mut scan, &|_| false),
                floor,
            )
        }
    };

    if let Some(e) = sys.failure.borrow_mut().take() {
        return Err(e);
    }
    let point = |value: Complex64, k: f64| match sweep {
        Sweep::Velocity { density, .. } => density_point(value, k, density, sys.b),
        Sweep::DynamicPressure { velocity, .. } => velocity_point(value, k, velocity, sys.b),
    };
    let branches: Vec<KBranch> = (0..n)
        .map(|b| KBranch {
            label: model.modes[b].clone(),
            points: steps
                .iter()
                .map(|st| KPoint {
                    tracking: if st.flagged[b] { Tracking::Ambiguous } else { Tracking::Clear },
                    ..point(st.roots[b].value, st.s)
                })
                .collect(),
        })
        .collect();

    let mut flutter = Vec::new();
    let mut excluded = Vec::new();
    for j in 0..steps.len() - 1 {
        for b in 0..n {
            let (p0, p1) = (&branches[b].points[j], &branches[b].points[j + 1]);
            if p0.kind != KRootKind::Oscillatory || p1.kind != KRootKind::Oscillatory {
                continue;
            }
            let (g0, g1) = (p0.damping_g, p1.damping_g);
            // Unstable beyond round-off, with the start's tolerance (`g_unstable`, as
            // `unstable_at_start`): at a density so small that the aerodynamic forces are
            // below round-off, `g` is noise of either sign (about 1e-16), and its sign
            // changes made rows of onsets and ends at `q ≈ 1e-296` (density 1e-300).
            if g_unstable(g0) == g_unstable(g1) {
                continue;
            }
            let (a, z) = (&steps[j], &steps[j + 1]);
            let label = model.modes[b].clone();
            let solve_at = |k: f64, solves: &mut usize| -> Root<()> {
                let preds = interpolate(a, z, k);
                let cands = match sweep {
                    Sweep::Velocity { density, .. } => sys.nu(k, 0.5 * density * (sys.b / k).powi(2), solves),
                    Sweep::DynamicPressure { velocity, .. } => sys.z(k, velocity, solves),
                };
                assigned(cands, &preds, floor, t).swap_remove(b)
            };
            // Where `g` does not change sign, the end that is not unstable has `0 ≤ g ≤ 2e-9`:
            // the crossing is that step, to the tolerance (no bracket for Brent).
            let k_star = if g0 * g1 >= 0.0 {
                Some(if g_unstable(g0) { z.s } else { a.s })
            } else {
                let mut f = |k: f64| {
                    let p = point(solve_at(k, &mut solves).value, k);
                    if p.kind == KRootKind::Oscillatory { p.damping_g } else { f64::NAN }
                };
                brent(&mut f, a.s, z.s, g0, g1, settings.refine_tolerance, MAX_BRENT).map(|r| r.x)
            };
            let Some(k_star) = k_star else {
                // Listed where the step meets the range (a crossing far outside it, at
                // q = 1e11 in a sweep to 80, is none of the user's business).
                if !step_in_range(&sweep, param(&sweep, p0), param(&sweep, p1)) {
                    continue;
                }
                excluded.push(ExcludedCrossing {
                    q: p0.q,
                    velocity: p0.velocity,
                    k: p0.k,
                    branch: label,
                    reason: Exclusion::RefinementFailed,
                });
                continue;
            };
            let root = solve_at(k_star, &mut solves);
            let p = point(root.value, k_star);
            let (direction, in_range) = match sweep {
                Sweep::Velocity { v_min, v_max, .. } => {
                    // g rising with V is an onset: `g ≈ 2 Re p / ω` to first order near the
                    // neutral point, so `dg/dk = (dg/dV)(dV/dk)`. Where the branch's speed
                    // turns back across the step (`V` falls as `k` falls: the k-method's loop
                    // near a coalescence, `dV/dk ≈ 0`) that first-order reading fails: the
                    // 2-DOF section at density 0.046 crosses there as an onset by p-k and state
                    // space, an end by the rule. The direction is then not decided.
                    let rising = (g1 - g0) * (p1.velocity - p0.velocity) > 0.0;
                    let turning = p1.velocity <= p0.velocity; // both finite: oscillatory points
                    (
                        (!turning).then_some(if rising { Direction::Destabilizing } else { Direction::Stabilizing }),
                        (v_min..=v_max).contains(&p.velocity),
                    )
                }
                Sweep::DynamicPressure { velocity, q_min, q_max } => {
                    let inside = (q_min..=q_max).contains(&p.q);
                    let d = if inside { side(&sys, settings, velocity, k_star, &p, &root, &mut solves) } else { None };
                    (d, inside)
                }
            };
            if !in_range {
                continue;
            }
            let Some(direction) = direction else {
                excluded.push(ExcludedCrossing {
                    q: p.q,
                    velocity: p.velocity,
                    k: k_star,
                    branch: label,
                    reason: Exclusion::DirectionUndetermined,
                });
                continue;
            };
            flutter.push(FlutterPoint {
                q: p.q,
                omega: p.omega,
                velocity: p.velocity,
                density: p.density,
                k: k_star,
                branch: label,
                direction,
                restabilizes_at_q: None,
            });
        }
    }
    flutter.sort_by(|x: &FlutterPoint, y| x.q.total_cmp(&y.q));
    mark_restabilization(&mut flutter, |f| f.q);
    let in_range =
        |b: &KBranch, j: usize| step_in_range(&sweep, param(&sweep, &b.points[j - 1]), param(&sweep, &b.points[j]));
    // Per ambiguous step: whether a branch so marked is in the range, and whether the step
    // is benign (one such branch, well damped at both ends: then it does not flag).
    let ambiguous: Vec<(bool, bool)> = (1..steps.len())
        .filter(|&j| steps[j].ambiguous())
        .map(|j| {
            // Benign as the listing judges it (tracking::ambiguous_steps): over every branch
            // marked in the step, in the range or not (two marked branches may swap labels).
            let marked: Vec<usize> = (0..n).filter(|&b| steps[j].flagged[b]).collect();
            let inside = marked.iter().any(|&b| in_range(&branches[b], j));
            (inside, tracking::benign_step(&marked, j, |b, i| branches[b].points[i].damping_g))
        })
        .collect();
    let ambiguous_steps = ambiguous.iter().filter(|&&(inside, damped)| inside && !damped).count();
    let damped_ambiguous_steps = ambiguous.iter().filter(|&&(inside, damped)| inside && damped).count();
    let (unstable_at_start, undetermined, not_judged) = match sweep {
        Sweep::Velocity { .. } => (unstable_at_start(&sweep, &branches), 0, 0),
        Sweep::DynamicPressure { velocity, q_min, .. } => {
            unstable_at_fixed_speed_start(&sys, settings, &grid, velocity, q_min, &mut solves)
        }
    };
    let diagnostics = KDiagnostics {
        ambiguous_steps,
        damped_ambiguous_steps,
        ambiguous_steps_outside_range: ambiguous.iter().filter(|&&(inside, _)| !inside).count(),
        start_undetermined: undetermined,
        start_not_judged: not_judged,
        undecided_directions: excluded.iter().filter(|e| e.reason == Exclusion::DirectionUndetermined).count(),
        eigen_solves: solves,
    };
    Ok(KResult {
        sweep,
        formulation,
        branches,
        flutter,
        excluded,
        unstable_at_start,
        status: diagnostics.status(),
        diagnostics,
    })
}

impl KResult {
    /// The steps accepted as ambiguous inside the swept range, branch by branch (what makes
    /// the status `flagged`; [`KDiagnostics::ambiguous_steps_outside_range`] counts the
    /// others): where, and the branch's root (its frequency and required damping `g`) on
    /// either side, in the branches' order of decreasing `k`.
    pub fn ambiguous_steps(&self) -> Vec<tracking::AmbiguousStep> {
        let steps = tracking::ambiguous_steps(self.branches.iter().map(|b| {
            // The k method's roots all have a frequency and a finite g: no Re p needed.
            (
                b.label.as_str(),
                b.points.iter().map(|p| (p.velocity, p.q, p.omega, p.damping_g, p.tracking, 0.0)).collect(),
            )
        }));
        let ends = |a: &tracking::AmbiguousStep| match self.sweep {
            Sweep::Velocity { .. } => (a.velocity_from, a.velocity_to),
            Sweep::DynamicPressure { .. } => (a.q_from, a.q_to),
        };
        steps.into_iter().filter(|a| step_in_range(&self.sweep, ends(a).0, ends(a).1)).collect()
    }
}

/// Whether a k-method root needing structural damping `g` is unstable beyond round-off:
/// `g / 2 > START_TOLERANCE` (`Re p ≈ g ω / 2`, the state-space test with unit scale).
fn g_unstable(g: f64) -> bool {
    unstable(0.5 * g, 1.0, 1.0)
}

/// The swept parameter of a k-method point: its speed, or `q` at fixed speed.
fn param(sweep: &Sweep, p: &KPoint) -> f64 {
    match sweep {
        Sweep::Velocity { .. } => p.velocity,
        Sweep::DynamicPressure { .. } => p.q,
    }
}

/// Whether a step of a branch from parameter `a` to `b` meets the swept range. A point
/// without a physical speed (NaN) counts as inside: where it is cannot be told.
fn step_in_range(sweep: &Sweep, a: f64, b: f64) -> bool {
    let (lo, hi) = sweep.bounds();
    !(a.max(b) < lo || a.min(b) > hi)
}

/// The branches whose first physical point in the range (lowest speed, or lowest `q` at
/// fixed speed) needs positive structural damping, `g > 2·`[`crate::START_TOLERANCE`]:
/// unstable where they enter the range, with `Re p ≈ g ω / 2`.
fn unstable_at_start(sweep: &Sweep, branches: &[KBranch]) -> Vec<UnstableRoot> {
    let (s_min, s_max) = sweep.bounds();
    let param = |p: &KPoint| param(sweep, p);
    branches
        .iter()
        .filter_map(|br| {
            let first = br
                .points
                .iter()
                .filter(|p| p.kind == KRootKind::Oscillatory && (s_min..=s_max).contains(&param(p)))
                .min_by(|a, b| param(a).total_cmp(&param(b)))?;
            g_unstable(first.damping_g)
                .then(|| UnstableRoot::new(&br.label, 0.5 * first.damping_g * first.omega, first.omega, first.k, false))
        })
        .collect()
}

/// The classical k-method's scan at fixed `density` over `grid`: a lead-in from `ρ = 0`
/// (in vacuo, labelled by mode) at the first `k`, then `k` down the grid. The steps (one
/// root per mode, in the model's order) and the tracking's floor.
fn density_scan(
    sys: &KSystem<'_>,
    grid: &[f64],
    density: f64,
    settings: &KSettings,
    solves: &mut usize,
) -> (Vec<tracking::Step<()>>, f64) {
    let t = &settings.tracking;
    let n = sys.n;
    let c_of = |k: f64| 0.5 * density * (sys.b / k).powi(2);
    // In vacuo at the first k, labelled by mode.
    let cands = sys.nu(grid[0], 0.0, solves);
    let modes = label_modes(sys.model, &cands.iter().map(|c| c.vector.clone()).collect::<Vec<_>>());
    let mut first: Vec<Option<Root<()>>> = vec![None; n];
    for (c, &m) in cands.into_iter().zip(&modes) {
        first[m] = Some(Root { value: c.value, vector: c.vector, ambiguity: 0.0, extra: () });
    }
    let first: Vec<Root<()>> = first.into_iter().map(|r| r.expect("one root per mode")).collect();
    let mut floor = 1e-3 * first.iter().map(|r| r.value.norm()).fold(0.0, f64::max);
    if floor.is_nan() || floor <= 0.0 {
        floor = 1e-3;
    }
    let k0 = grid[0];
    let lead_grid = linspace(0.0, c_of(k0), settings.lead_in_steps);
    let mut lead =
        |c: f64, preds: &[Pred], _: Option<usize>, _: Effort| assigned(sys.nu(k0, c, solves), preds, floor, t);
    let start = continuation(&lead_grid, first, t, floor, &[Effort::Robust], &mut lead, &|_| false)
        .pop()
        .expect("a step")
        .roots;
    let mut scan =
        |k: f64, preds: &[Pred], _: Option<usize>, _: Effort| assigned(sys.nu(k, c_of(k), solves), preds, floor, t);
    (continuation(grid, start, t, floor, &[Effort::Robust], &mut scan, &|_| false), floor)
}

/// Fixed speed: the branches unstable at the start `q_min` of the sweep, how many could not
/// be decided, and how many were not judged (their speed does not reach `V` on the grid).
///
/// The fixed-speed form's `damping_g` has no stability meaning, so the start is the
/// classical k-method's scan ([`density_scan`]) at the start's density `ρ = 2 q_min / V²`:
/// on each branch, every grid step across which its speed passes `V` is refined to the `k`
/// where it equals `V` ([`g_in_bracket`]), and the branch is unstable where one of these has
/// `g > 2·`[`crate::START_TOLERANCE`] (`Re p ≈ g ω / 2`), undecided where a step passes `V`
/// but no point is found. A branch whose speed does not reach `V` on the grid (its `k` there
/// lies beyond the table) is not judged, as at fixed density a branch without a point in the
/// range is not. At `q_min = 0` (in vacuo, and without viscous damping, which the k-method
/// refuses) every root is neutral and nothing is solved.
fn unstable_at_fixed_speed_start(
    sys: &KSystem<'_>,
    s: &KSettings,
    grid: &[f64],
    v: f64,
    q_min: f64,
    solves: &mut usize,
) -> (Vec<UnstableRoot>, usize, usize) {
    if q_min <= 0.0 {
        return (Vec::new(), 0, 0);
    }
    let rho = 2.0 * q_min / (v * v);
    let (steps, _) = density_scan(sys, grid, rho, s, solves);
    let mut unstable = Vec::new();
    let (mut undetermined, mut not_judged) = (0, 0);
    for b in 0..sys.n {
        let points: Vec<KPoint> = steps.iter().map(|st| density_point(st.roots[b].value, st.s, rho, sys.b)).collect();
        let mut worst: Option<KPoint> = None;
        let (mut bracketed, mut decided) = (false, false);
        for j in 0..points.len().saturating_sub(1) {
            let (p0, p1) = (&points[j], &points[j + 1]);
            let osc = p0.kind == KRootKind::Oscillatory && p1.kind == KRootKind::Oscillatory;
            if !(osc && (p0.velocity - v) * (p1.velocity - v) < 0.0) {
                continue;
            }
            bracketed = true;
            let Some(at) = g_in_bracket(sys, s, v, rho, (p1.k, p0.k), p0.omega, &steps[j].roots[b].vector, solves)
            else {
                continue;
            };
            decided = true;
            if g_unstable(at.damping_g) && worst.as_ref().is_none_or(|w| at.damping_g > w.damping_g) {
                worst = Some(at);
            }
        }
        match worst {
            Some(at) => unstable.push(UnstableRoot::new(
                &sys.model.modes[b],
                0.5 * at.damping_g * at.omega,
                at.omega,
                at.k,
                false,
            )),
            None if !bracketed => not_judged += 1,
            None if !decided => undetermined += 1,
            None => {}
        }
    }
    (unstable, undetermined, not_judged)
}

/// The classical (fixed-density) k-method's point of a branch at density `rho` where its
/// speed is `v`, for `k` in `bracket` (across which the speed passes `v`), by Brent's
/// method; the branch is the root nearest `omega_guess²` and `vector`
/// ([`tracking::cost`]). `None` when the speed is not bracketed there, rises with `k`
/// across the bracket (`ka < kb`), or `g` is not finite.
#[allow(clippy::too_many_arguments)]
fn g_in_bracket(
    sys: &KSystem<'_>,
    s: &KSettings,
    v: f64,
    rho: f64,
    (ka, kb): (f64, f64),
    omega_guess: f64,
    vector: &[Complex64],
    solves: &mut usize,
) -> Option<KPoint> {
    let pred = Pred {
        value: Complex64::new(omega_guess * omega_guess, 0.0),
        vector: vector.to_vec(),
        movement: None,
        last_regime: 0,
    };
    let floor = 1e-3 * omega_guess * omega_guess;
    let mut branch_point = |k: f64| {
        let cands = sys.nu(k, 0.5 * rho * (sys.b / k).powi(2), solves);
        let best = cands
            .iter()
            .min_by(|x, y| {
                tracking::cost(&pred, x, floor, s.tracking.mac_weight).total_cmp(&tracking::cost(
                    &pred,
                    y,
                    floor,
                    s.tracking.mac_weight,
                ))
            })
            .expect("n ≥ 1");
        density_point(best.value, k, rho, sys.b)
    };
    let (pa, pb) = (branch_point(ka), branch_point(kb));
    let (ha, hb) = (pa.velocity - v, pb.velocity - v);
    // The speed must fall as `k` rises (`ka < kb`): where it rises the branch turns back in
    // `V` (the k-method's loop near a coalescence) and its `g` is no reading of the damping
    // at `V` (see the fixed-density direction in `k_method`).
    if !(ha > 0.0 && hb < 0.0) {
        return None;
    }
    let mut h = |k: f64| branch_point(k).velocity - v;
    let k = brent(&mut h, ka, kb, ha, hb, 1e-12, MAX_BRENT)?.x;
    let p = branch_point(k);
    p.damping_g.is_finite().then_some(p)
}

/// [`g_in_bracket`] within ±5 %, then ±20 %, of `k_guess` (not above the table).
#[allow(clippy::too_many_arguments)]
fn g_at_speed(
    sys: &KSystem<'_>,
    s: &KSettings,
    v: f64,
    rho: f64,
    k_guess: f64,
    omega_guess: f64,
    vector: &[Complex64],
    solves: &mut usize,
) -> Option<KPoint> {
    let k_top = sys.q.k_max();
    [0.05, 0.2].into_iter().find_map(|w| {
        let bracket = (k_guess * (1.0 - w), (k_guess * (1.0 + w)).min(k_top));
        g_in_bracket(sys, s, v, rho, bracket, omega_guess, vector, solves)
    })
}

/// Direction of a fixed-speed neutral point `(k_f, q_f)`: the fixed-density k-method's `g`
/// of the branch at the `k` where its speed equals `V`, at `ρ_f (1 − δ)` and `ρ_f (1 + δ)`.
/// `None` when the speed cannot be matched or `g` does not change sign.
fn side(
    sys: &KSystem<'_>,
    s: &KSettings,
    v: f64,
    k_f: f64,
    p: &KPoint,
    root: &Root<()>,
    solves: &mut usize,
) -> Option<Direction> {
    let rho_f = p.density;
    let mut g_at = |rho: f64| g_at_speed(sys, s, v, rho, k_f, p.omega, &root.vector, solves).map(|q| q.damping_g);
    let g_minus = g_at(rho_f * (1.0 - s.density_perturbation))?;
    let g_plus = g_at(rho_f * (1.0 + s.density_perturbation))?;
    if g_minus < 0.0 && g_plus > 0.0 {
        Some(Direction::Destabilizing)
    } else if g_minus > 0.0 && g_plus < 0.0 {
        Some(Direction::Stabilizing)
    } else {
        None
    }
}
