//! How a fit ended ([`FitReport`]: its [`Status`], the [`FitLimit`] it stopped on) and how good
//! it is ([`ErrorReport`]).

use crate::approximation::{Method, RationalApproximation};
use crate::data::AeroData;
use crate::error::{FitError, mismatch};
use crate::weights::{ResolvedWeights, Weighting};
use asero_model::{Rows, Status};
use serde::{Deserialize, Serialize};

/// The limit a fit stopped on before its tolerance ([`FitReport::limit`]; the status is
/// then [`Status::NotConverged`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FitLimit {
    /// The alternation at the final roots stopped on [`crate::FitSettings::max_iterations`].
    MaxIterations,
    /// The root search stopped on [`crate::NelderMead::max_evaluations`]; the alternation
    /// at the roots it returns converged.
    MaxEvaluations,
}

impl FitLimit {
    /// The word used in reports and the CLI's JSON (`max_iterations`, `max_evaluations`).
    pub fn as_str(self) -> &'static str {
        match self {
            FitLimit::MaxIterations => "max_iterations",
            FitLimit::MaxEvaluations => "max_evaluations",
        }
    }
}

/// The error of one term.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TermError {
    /// Row of `Q` (mode).
    pub row: usize,
    /// Column of `Q` (mode, control, gust).
    pub column: usize,
    /// Its relative RMS error ([`ErrorReport::term_errors`]).
    pub error: f64,
}

/// The accuracy of an approximation against tabulated data, with weights
/// `w_ijl = w_ij w_l` ([`Weighting`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ErrorReport {
    /// `sqrt(Σ_ijl w_ijl² |Q̃_ij(ik_l) − Q_ij(ik_l)|² / Σ_ijl w_ijl² |Q_ij(ik_l)|²)`, over
    /// all terms and tabulated `k` (the square root of the fit's cost, normalized).
    pub normalized_error: f64,
    /// Relative RMS error per term, `n_s × n_q`:
    /// `sqrt(Σ_l w_l² |Q̃_ij − Q_ij|² / Σ_l w_l² |Q_ij|²)` (the term weight cancels). A
    /// term whose data are all zero reports the absolute RMS of `Q̃_ij` instead.
    pub term_errors: Rows,
    /// The largest entry of `term_errors`.
    pub max_term_error: f64,
    /// The normalized error at each tabulated `k`:
    /// `sqrt(Σ_ij w_ij² |Q̃_ij − Q_ij|² / Σ_ij w_ij² |Q_ij|²)` (absolute where `Q = 0`).
    pub error_per_k: Vec<f64>,
    /// The weighted cost `Σ_ijl w_ijl² |Q̃_ij − Q_ij|²`.
    pub cost: f64,
    /// Number of aerodynamic states `n_a`.
    pub aero_states: usize,
}

impl ErrorReport {
    /// The errors of `approximation` against `data` with `weighting`. The approximation
    /// must have the data's sizes and `k` list (see [`RationalApproximation::check_against`]).
    pub fn compute(
        approximation: &RationalApproximation,
        data: &AeroData,
        weighting: &Weighting,
    ) -> Result<ErrorReport, FitError> {
        approximation.check_against(data)?;
        let w = weighting.resolve(data)?;
        Ok(ErrorReport::with_weights(approximation, data, &w))
    }

    pub(crate) fn with_weights(a: &RationalApproximation, data: &AeroData, w: &ResolvedWeights) -> ErrorReport {
        let (ns, nq, nk) = (data.n_modes(), data.n_columns(), data.n_tables());
        let mut term_num = vec![0.0; ns * nq];
        let mut term_den = vec![0.0; ns * nq];
        let mut term_cnt = vec![0.0; ns * nq];
        let mut k_num = vec![0.0; nk];
        let mut k_den = vec![0.0; nk];
        for l in 0..nk {
            let qt = a.evaluate_at_k(data.k()[l]);
            let wl2 = w.per_k[l] * w.per_k[l];
            for i in 0..ns {
                for j in 0..nq {
                    let q = data.value(l, i, j);
                    let d2 = (qt[i][j] - q).norm_sqr();
                    let q2 = q.norm_sqr();
                    let wij2 = w.term(nq, i, j).powi(2);
                    term_num[i * nq + j] += wl2 * d2;
                    term_den[i * nq + j] += wl2 * q2;
                    term_cnt[i * nq + j] += wl2;
                    k_num[l] += wij2 * d2;
                    k_den[l] += wij2 * q2;
                }
            }
        }
        let ratio = |num: f64, den: f64, count: f64| -> f64 {
            if den > 0.0 {
                (num / den).sqrt()
            } else if count > 0.0 {
                (num / count).sqrt()
            } else {
                0.0
            }
        };
        let mut term_errors = vec![vec![0.0; nq]; ns];
        let mut max_term_error: f64 = 0.0;
        for i in 0..ns {
            for j in 0..nq {
                let n = i * nq + j;
                let e = ratio(term_num[n], term_den[n], term_cnt[n]);
                term_errors[i][j] = e;
                max_term_error = max_term_error.max(e);
            }
        }
        let error_per_k = (0..nk).map(|l| ratio(k_num[l], k_den[l], 1.0)).collect();
        let cost: f64 = (0..nk).map(|l| w.per_k[l] * w.per_k[l] * k_num[l]).sum();
        let total: f64 = (0..nk).map(|l| w.per_k[l] * w.per_k[l] * k_den[l]).sum();
        let normalized_error = if total > 0.0 { (cost / total).sqrt() } else { cost.sqrt() };
        ErrorReport { normalized_error, term_errors, max_term_error, error_per_k, cost, aero_states: a.aero_states() }
    }

    /// The `n` terms with the largest errors, largest first.
    pub fn worst_terms(&self, n: usize) -> Vec<TermError> {
        let mut all: Vec<TermError> = self
            .term_errors
            .iter()
            .enumerate()
            .flat_map(|(i, row)| row.iter().enumerate().map(move |(j, &e)| TermError { row: i, column: j, error: e }))
            .collect();
        all.sort_by(|a, b| b.error.total_cmp(&a.error).then(a.row.cmp(&b.row)).then(a.column.cmp(&b.column)));
        all.truncate(n);
        all
    }
}

/// The account of a fit: how it ended, its work counters, its errors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FitReport {
    /// How the fit ended, in asero's one vocabulary: [`Status::Converged`];
    /// [`Status::AtBound`] when the root search converged with a root within its
    /// `x_tolerance` of a bound of [`crate::NelderMead::bounds`] (the best root may lie
    /// beyond; [`FitReport::roots_at_bound`] says which); [`Status::NotConverged`] when a
    /// limit stopped it ([`FitReport::limit`] says which). Never an error: a fit that
    /// stopped on a limit is still a usable fit, and says so here.
    pub status: Status,
    /// The limit the fit stopped on (`None` unless the status is
    /// [`Status::NotConverged`]).
    #[serde(default)]
    pub limit: Option<FitLimit>,
    /// Indices into [`FitReport::roots`] of the roots the root search left at a bound.
    #[serde(default)]
    pub roots_at_bound: Vec<usize>,
    /// The method.
    pub method: Method,
    /// The final lag coefficients `γ` (distinct, positive; `R = −diag(γ)` for MS).
    pub roots: Vec<f64>,
    /// The lag coefficients the fit started from.
    pub initial_roots: Vec<f64>,
    /// Sweeps (one `E` and one `D` solve) of the alternation at the final roots; 0 for
    /// Roger's method, which needs none.
    pub iterations: usize,
    /// Sweeps over the whole fit, the root search included.
    pub total_iterations: usize,
    /// Cost evaluations (alternations) of the root search; 0 when it is off.
    pub evaluations: usize,
    /// The cost at the start of the final alternation (when the start has an `E`: Roger's
    /// start), then after each half-sweep (`E` solve, `D` solve, …), as the alternation
    /// computes it from its reduced least squares; never increasing. Empty for Roger's
    /// method.
    pub cost_history: Vec<f64>,
    /// The errors of the result.
    pub errors: ErrorReport,
}

impl RationalApproximation {
    /// Checks that the approximation is well formed: matrix sizes consistent with
    /// `n_modes`, `n_controls`, `n_gusts` and `R`, entries finite, roots negative,
    /// `A2 = 0` in gust columns. A loaded fit file should pass this before use.
    pub fn validate(&self) -> Result<(), FitError> {
        let (ns, nq, na) = (self.n_modes, self.n_columns(), self.aero_states());
        if ns == 0 {
            return Err(mismatch("n_modes", "must be at least 1"));
        }
        let check = |name: &str, m: &Rows, rows: usize, cols: usize| -> Result<(), FitError> {
            if m.len() != rows {
                return Err(mismatch(name, format!("has {} rows, expected {rows}", m.len())));
            }
            for (i, r) in m.iter().enumerate() {
                if r.len() != cols {
                    return Err(mismatch(format!("{name}[{i}]"), format!("has {} entries, expected {cols}", r.len())));
                }
                if let Some(j) = r.iter().position(|v| !v.is_finite()) {
                    return Err(mismatch(format!("{name}[{i}][{j}]"), format!("value {} is not finite", r[j])));
                }
            }
            Ok(())
        };
        check("A0", &self.A0, ns, nq)?;
        check("A1", &self.A1, ns, nq)?;
        check("A2", &self.A2, ns, nq)?;
        check("D", &self.D, ns, na)?;
        check("E", &self.E, na, nq)?;
        for (m, &r) in self.R.iter().enumerate() {
            if !(r.is_finite() && r < 0.0) {
                return Err(mismatch(
                    format!("R[{m}]"),
                    format!("value {} must be negative and finite", asero_model::field::number(r)),
                ));
            }
        }
        if self.method == Method::MinimumState {
            for b in 0..na {
                for a in 0..b {
                    if self.R[a] == self.R[b] {
                        return Err(mismatch(
                            format!("R[{b}]"),
                            format!(
                                "repeats R[{a}] = {}; minimum-state roots are distinct",
                                asero_model::field::number(self.R[a])
                            ),
                        ));
                    }
                }
            }
        }
        for i in 0..ns {
            for j in ns + self.n_controls..nq {
                if self.A2[i][j] != 0.0 {
                    return Err(mismatch(
                        format!("A2[{i}][{j}]"),
                        "must be 0 in a gust column (no gust-acceleration term)",
                    ));
                }
            }
        }
        for (l, &k) in self.k.iter().enumerate() {
            if !(k.is_finite() && k >= 0.0) || (l > 0 && k <= self.k[l - 1]) {
                return Err(mismatch(
                    format!("k[{l}]"),
                    format!(
                        "value {}: the k list must be finite, non-negative and increasing",
                        asero_model::field::number(k)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Checks that the approximation is well formed ([`validate`](Self::validate)) and
    /// belongs to `data`: the same `n_s`, `n_c`, `n_g` and the same `k` list (to a
    /// relative `1e-12`, the precision of a round-tripped decimal).
    pub fn check_against(&self, data: &AeroData) -> Result<(), FitError> {
        self.validate()?;
        for (name, a, b) in [
            ("n_modes", self.n_modes, data.n_modes()),
            ("n_controls", self.n_controls, data.n_controls()),
            ("n_gusts", self.n_gusts, data.n_gusts()),
        ] {
            if a != b {
                return Err(mismatch(name, format!("the fit has {a}, the model has {b}")));
            }
        }
        let same = self.k.len() == data.n_tables()
            && self.k.iter().zip(data.k()).all(|(a, b)| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()));
        if !same {
            let fmt = |v: &[f64]| v.iter().map(|x| format!("{x}")).collect::<Vec<_>>().join(", ");
            return Err(mismatch(
                "k",
                format!("the fit was made at k = [{}], the model tabulates k = [{}]", fmt(&self.k), fmt(data.k())),
            ));
        }
        if let (Some(a), Some(b)) = (self.mach, data.mach()) {
            if (a - b).abs() > asero_model::MACH_MATCH {
                return Err(mismatch(
                    "mach",
                    format!("the fit was made from the Mach {a} tables, the model's set in use is Mach {b}"),
                ));
            }
        }
        Ok(())
    }
}
