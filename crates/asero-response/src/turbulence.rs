//! Continuous turbulence: the stationary RMS of each output under unit-intensity white
//! noise through the gust filters, from the Lyapunov equation, and its characteristic
//! frequency `N₀`.
//!
//! With `ẋ = M x + B_w w`, `E[w(t) wᵀ(t+θ)] = I δ(θ)`, the state covariance `P` solves
//! `M P + P Mᵀ + B_w B_wᵀ = 0`, and an output `y = c x` has variance `σ_y² = c P cᵀ`
//! (`= (1/π) ∫₀^∞ |H(iω)|² dω`, the identity the tests check). Its rate
//! `ẏ = c M x + c B_w w` has `σ_ẏ² = (c M) P (c M)ᵀ` when `c B_w = 0`, and Rice's
//! formula gives the expected number of zero up-crossings per second,
//! `N₀ = σ_ẏ / (2π σ_y)` (Hoblit, "Gust Loads on Aircraft", 1988, Eq. 2.36). An output
//! with a white-noise feedthrough (`D_w ≠ 0`, an accelerometer) has infinite variance; an
//! output whose rate has one (`c B_w ≠ 0`, a rate sensor behind a Dryden filter) has an
//! infinite `N₀`. Both are then reported as such, with the band-limited values
//! `(1/π) ∫₀^{ω_max} |H|² dω` (and `ω²|H|²`) when a band is given.

use crate::error::{ResponseError, format_roots};
use crate::explicit::{Explicit, INTEGRATOR_TOLERANCE, SchurForm, row_norm};
use crate::quadrature::{Tolerance, integrate};
use asero_statespace::{GustForm, StateSpace};
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;
use serde::Serialize;

/// Relative size of `c B_w` (against `‖c‖ ‖B_w‖`) above which an output's rate counts as
/// having a white-noise part: 1e-10, far above round-off (~1e-16 n) and far below any
/// physical feedthrough.
pub const FEEDTHROUGH_TOLERANCE: f64 = 1e-10;

/// A variance-derived figure: finite, or infinite with the reason.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Figure {
    /// A finite value.
    Finite {
        /// The value.
        value: f64,
    },
    /// Infinite under white noise.
    Infinite {
        /// Why.
        reason: Infinite,
    },
}

impl Figure {
    /// The value when finite.
    pub fn value(&self) -> Option<f64> {
        match self {
            Figure::Finite { value } => Some(*value),
            Figure::Infinite { .. } => None,
        }
    }
}

/// Why a figure is infinite.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Infinite {
    /// `D_w ≠ 0`: white noise reaches the output directly (an accelerometer behind a
    /// filter with a direct term, or a residualized model's feedthrough).
    Feedthrough,
    /// `c B_w ≠ 0`: the output's rate has a white-noise part, so `N₀` is infinite.
    RateFeedthrough,
    /// The output reads a free integrator (a state nothing depends on, e.g. a
    /// free-rolling wing's roll angle): a random walk.
    Integrator {
        /// The state.
        state: String,
    },
}

/// The band-limited figures over `0 ≤ ω ≤ ω_max`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BandLimited {
    /// `sqrt((1/π) ∫₀^{ω_max} |H|² dω)`.
    pub rms: Figure,
    /// `sqrt(∫ω²|H|² / ∫|H|²) / 2π`, Hz.
    pub n0_hz: Figure,
    /// Whether the adaptive quadrature met its tolerance.
    pub converged: bool,
}

/// The turbulence figures of one output.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutputTurbulence {
    /// The output's name (a sensor, or `xi.<mode>`).
    pub name: String,
    /// `σ_y`, in the output's units per unit gust RMS of the filters' `σ`.
    pub rms: Figure,
    /// `N₀`, Hz (zero up-crossings per second).
    pub n0_hz: Figure,
    /// The band-limited figures, when a band was asked for.
    pub band_limited: Option<BandLimited>,
}

/// Settings of [`continuous_turbulence`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TurbulenceSettings {
    /// `ω_max`, rad/s, of the band-limited figures; none (the default) computes the
    /// exact stationary figures only.
    pub band: Option<f64>,
    /// Quadrature tolerance of the band-limited figures.
    pub tolerance: Tolerance,
}

/// The continuous-turbulence response of a system.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Turbulence {
    /// The gust noise inputs (independent, unit intensity).
    pub gust_inputs: Vec<String>,
    /// Free integrators removed from the Lyapunov solve.
    pub integrators: Vec<String>,
    /// One entry per output (sensors, then modal displacements).
    pub outputs: Vec<OutputTurbulence>,
    /// `ω_max` of the band-limited figures, rad/s.
    pub band: Option<f64>,
}

/// The stationary response of `sys` (gusts through their filters, [`GustForm::Noise`])
/// to independent unit-intensity white noises on all its gust inputs.
pub fn continuous_turbulence(sys: &StateSpace, settings: &TurbulenceSettings) -> Result<Turbulence, ResponseError> {
    if sys.gust_form != GustForm::Noise || sys.Bw.ncols() == 0 {
        return Err(ResponseError::Form {
            what: "continuous turbulence needs a gust with a shaping filter (dryden or von_karman) as a white-noise input; the system has none".into(),
        });
    }
    if let Some(b) = settings.band
        && !(b.is_finite() && b > 0.0)
    {
        return Err(ResponseError::Setting {
            field: "omega_max".into(),
            value: asero_model::field::number(b),
            reason: "must be a positive finite frequency (rad/s)".into(),
        });
    }
    let ex = Explicit::new(sys)?;
    let sf = SchurForm::new(&ex)?;
    let unstable = sf.unstable_roots();
    if !unstable.is_empty() {
        return Err(ResponseError::NotStationary {
            listing: format_roots(&unstable),
            roots: unstable,
            q: sys.flight.q,
            velocity: sys.flight.velocity,
        });
    }
    let bw = sf.project_rows(&ex.Bw);
    let x = sf.lyapunov(&(&bw * bw.adjoint()));
    let cm = &ex.C * &ex.M;
    let ct = sf.project_columns(&ex.C);
    let cmt = sf.project_columns(&cm);
    let var = diag_re(&(&ct * &x * ct.adjoint()));
    let var_rate = diag_re(&(&cmt * &x * cmt.adjoint()));
    let cbw = &ex.C * &ex.Bw;
    let bw_norm = ex.Bw.norm();
    let reads_integrator = |o: usize| {
        let scale = row_norm(&ex.C, o);
        sf.integrators
            .iter()
            .find(|&&j| ex.C[(o, j)].abs() > INTEGRATOR_TOLERANCE * scale)
            .map(|&j| ex.states[j].clone())
    };
    let band = settings.band.map(|w| band_limited(&ex, &sf, w, settings.tolerance));
    let outputs = (0..ex.C.nrows())
        .map(|o| {
            let integ = reads_integrator(o);
            let feed = ex.Dw.row(o).iter().any(|v| *v != 0.0);
            let rate_feed = row_norm(&cbw, o) > FEEDTHROUGH_TOLERANCE * row_norm(&ex.C, o) * bw_norm;
            let (rms, n0) = if let Some(state) = integ.clone() {
                (
                    Figure::Infinite { reason: Infinite::Integrator { state: state.clone() } },
                    Figure::Infinite { reason: Infinite::Integrator { state } },
                )
            } else if feed {
                (Figure::Infinite { reason: Infinite::Feedthrough }, Figure::Infinite { reason: Infinite::Feedthrough })
            } else {
                let s = var[o].max(0.0).sqrt();
                let n0 = if rate_feed {
                    Figure::Infinite { reason: Infinite::RateFeedthrough }
                } else {
                    Figure::Finite { value: var_rate[o].max(0.0).sqrt() / (2.0 * std::f64::consts::PI * s) }
                };
                (Figure::Finite { value: s }, n0)
            };
            let band_limited = band.as_ref().map(|(v, vr, converged)| match integ {
                Some(state) => BandLimited {
                    rms: Figure::Infinite { reason: Infinite::Integrator { state: state.clone() } },
                    n0_hz: Figure::Infinite { reason: Infinite::Integrator { state } },
                    converged: *converged,
                },
                None => BandLimited {
                    rms: Figure::Finite { value: v[o].max(0.0).sqrt() },
                    n0_hz: Figure::Finite {
                        value: (vr[o].max(0.0) / v[o].max(f64::MIN_POSITIVE)).sqrt() / (2.0 * std::f64::consts::PI),
                    },
                    converged: *converged,
                },
            });
            OutputTurbulence { name: ex.outputs[o].clone(), rms, n0_hz: n0, band_limited }
        })
        .collect();
    Ok(Turbulence {
        gust_inputs: sys.gust_inputs.clone(),
        integrators: sf.integrators.iter().map(|&j| ex.states[j].clone()).collect(),
        outputs,
        band: settings.band,
    })
}

fn diag_re(m: &DMatrix<C64>) -> Vec<f64> {
    (0..m.nrows()).map(|i| m[(i, i)].re).collect()
}

/// `(1/π) ∫₀^{ω_max} Σ_w |H_ow|² dω` and the same with `ω²`, for every output, by
/// adaptive Gauss–Kronrod split at the kept roots' frequencies; the free integrators are
/// left out (the outputs that read them are reported infinite).
fn band_limited(ex: &Explicit, sf: &SchurForm, w_max: f64, tol: Tolerance) -> (Vec<f64>, Vec<f64>, bool) {
    let bw = sf.project_rows(&ex.Bw);
    let ct = sf.project_columns(&ex.C);
    let dw = ex.Dw.map(|v| C64::new(v, 0.0));
    let no = ex.C.nrows();
    let mut f = |w: f64| -> Vec<f64> {
        let mut out = vec![0.0; 2 * no];
        let Some(x) = sf.resolvent(C64::new(0.0, w), &bw) else { return out };
        let h = &ct * x + &dw;
        for o in 0..no {
            let p: f64 = h.row(o).iter().map(|c| c.norm_sqr()).sum();
            out[o] = p;
            out[no + o] = w * w * p;
        }
        out
    };
    let breaks: Vec<f64> =
        sf.eigenvalues().iter().map(|l| if l.im.abs() > 0.0 { l.im.abs() } else { l.norm() }).collect();
    let r = integrate(&mut f, 0.0, w_max, &breaks, tol);
    let inv_pi = 1.0 / std::f64::consts::PI;
    let v = r.value[..no].iter().map(|x| x * inv_pi).collect();
    let vr = r.value[no..].iter().map(|x| x * inv_pi).collect();
    (v, vr, r.converged)
}
