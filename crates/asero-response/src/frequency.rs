//! Frequency responses `H(iω) = C (iωZ − A)⁻¹ B + D` of every output to every input on a
//! frequency grid.

use crate::error::ResponseError;
use crate::explicit::Explicit;
use asero_statespace::{GustForm, StateSpace};
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};
use serde::Serialize;

/// A logarithmic frequency grid: `points` values from `omega_min` to `omega_max` (rad/s).
pub fn log_grid(omega_min: f64, omega_max: f64, points: usize) -> Result<Vec<f64>, ResponseError> {
    let bad = |field: &str, value: String, reason: &str| ResponseError::Setting {
        field: field.into(),
        value,
        reason: reason.into(),
    };
    if !(omega_min.is_finite() && omega_min > 0.0) {
        return Err(bad(
            "omega_min",
            asero_model::field::number(omega_min),
            "must be a positive finite frequency (rad/s)",
        ));
    }
    if !(omega_max.is_finite() && omega_max > omega_min) {
        return Err(bad("omega_max", asero_model::field::number(omega_max), "must be finite and above omega_min"));
    }
    if points < 2 {
        return Err(bad("points", format!("{points}"), "must be at least 2"));
    }
    let (a, b) = (omega_min.ln(), omega_max.ln());
    Ok((0..points).map(|i| (a + (b - a) * i as f64 / (points - 1) as f64).exp()).collect())
}

/// `H(iω)` at one frequency: `[output][input]` = `(re, im)`.
pub type ResponseMatrix = Vec<Vec<(f64, f64)>>;

/// The frequency responses of a system.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrequencyResponse {
    /// Frequencies, rad/s.
    pub omega: Vec<f64>,
    /// Input names: the control commands, then the gusts. For a
    /// [`GustForm::Velocity`] system each gust is one input, per unit gust velocity
    /// (`w_g` and `ẇ_g = iω w_g` combined); for [`GustForm::Noise`] per unit white noise.
    pub inputs: Vec<String>,
    /// Output names: the sensors, then `xi.<mode>` (as [`Explicit`]).
    pub outputs: Vec<String>,
    /// `h[k][o][i]` = `(re, im)` of `H_oi(iω_k)`; `None` where `iωZ − A` is singular.
    pub h: Vec<Option<ResponseMatrix>>,
}

/// The frequency responses of `sys` at `omega` (rad/s), by one LU factorization of
/// `iωZ − A` per frequency (independent of the Schur form that the Lyapunov solve uses).
pub fn frequency_response(sys: &StateSpace, omega: &[f64]) -> Result<FrequencyResponse, ResponseError> {
    if let Some(w) = omega.iter().find(|w| !w.is_finite()) {
        return Err(ResponseError::Setting {
            field: "omega".into(),
            value: format!("{w}"),
            reason: "must be finite".into(),
        });
    }
    let ex = Explicit::new(sys)?;
    let n = sys.n_states();
    let (nu, nw) = (sys.B.ncols(), sys.Bw.ncols());
    let no = ex.C.nrows();
    let velocity = sys.gust_form == GustForm::Velocity;
    let mut inputs = sys.inputs.clone();
    if velocity {
        inputs.extend(sys.gust_inputs.chunks(2).map(|p| p[0].trim_end_matches(".w_g").to_string()));
    } else {
        inputs.extend(sys.gust_inputs.iter().cloned());
    }
    let b =
        Mat::<c64>::from_fn(n, nu + nw, |i, j| c64::new(if j < nu { sys.B[(i, j)] } else { sys.Bw[(i, j - nu)] }, 0.0));
    let d =
        Mat::<c64>::from_fn(no, nu + nw, |i, j| c64::new(if j < nu { ex.Du[(i, j)] } else { ex.Dw[(i, j - nu)] }, 0.0));
    let c = Mat::<c64>::from_fn(no, n, |i, j| c64::new(ex.C[(i, j)], 0.0));
    let h = omega
        .iter()
        .map(|&w| {
            let s = c64::new(0.0, w);
            let m = Mat::<c64>::from_fn(n, n, |i, j| s * sys.Z[(i, j)] - sys.A[(i, j)]);
            let x = m.partial_piv_lu().solve(&b);
            let full = &c * &x + &d;
            let finite =
                (0..no).all(|i| (0..nu + nw).all(|j| full[(i, j)].re.is_finite() && full[(i, j)].im.is_finite()));
            if !finite {
                return None;
            }
            Some(
                (0..no)
                    .map(|o| {
                        let mut row: Vec<(f64, f64)> = (0..nu).map(|j| (full[(o, j)].re, full[(o, j)].im)).collect();
                        if velocity {
                            for g in 0..nw / 2 {
                                let v = full[(o, nu + 2 * g)] + s * full[(o, nu + 2 * g + 1)];
                                row.push((v.re, v.im));
                            }
                        } else {
                            row.extend((0..nw).map(|j| (full[(o, nu + j)].re, full[(o, nu + j)].im)));
                        }
                        row
                    })
                    .collect(),
            )
        })
        .collect();
    Ok(FrequencyResponse { omega: omega.to_vec(), inputs, outputs: ex.outputs, h })
}

/// `F(iω) = C0 (iωI − A)⁻¹ B` of a single-input filter realization: the gust velocity per
/// unit white noise.
pub fn filter_response(r: &asero_statespace::filters::Realization, omega: f64) -> c64 {
    let n = r.order();
    let s = c64::new(0.0, omega);
    let m = Mat::<c64>::from_fn(n, n, |i, j| {
        let a = c64::new(r.A[(i, j)], 0.0);
        if i == j { s - a } else { -a }
    });
    let b = Mat::<c64>::from_fn(n, 1, |i, _| c64::new(r.B[(i, 0)], 0.0));
    let x = m.partial_piv_lu().solve(&b);
    (0..n).map(|j| c64::new(r.C0[(0, j)], 0.0) * x[(j, 0)]).sum()
}

/// Turns the gust columns of a [`GustForm::Noise`] response into responses per unit gust
/// velocity, `H_noise(iω) / F(iω)`, with `filters[g]` the realization of the system's
/// `g`-th gust input at its speed. Exact for full and reduced models alike (the filter is
/// a factor of every gust path), unlike a residualized gust-velocity form (which neglects
/// the rate of the eliminated modes' gust forces, `docs/statespace-format.md`).
pub fn per_gust_velocity(
    fr: &mut FrequencyResponse,
    n_controls: usize,
    filters: &[asero_statespace::filters::Realization],
) {
    for (k, h) in fr.h.iter_mut().enumerate() {
        let Some(h) = h else { continue };
        for (g, r) in filters.iter().enumerate() {
            let f = filter_response(r, fr.omega[k]);
            for row in h.iter_mut() {
                let (re, im) = row[n_controls + g];
                let v = c64::new(re, im) / f;
                row[n_controls + g] = (v.re, v.im);
            }
        }
    }
}
