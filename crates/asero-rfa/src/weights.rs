//! Weights of the least-squares fit: `w_ijl = w_ij · w_l`, a weight per term times a
//! weight per tabulated `k`.

use crate::data::AeroData;
use crate::error::FitError;
use asero_model::Rows;
use serde::{Deserialize, Serialize};

/// The weight per term `w_ij`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum TermWeights {
    /// `w_ij = 1 / max(1, max_l |Q_ij(ik_l)|)`: every term counts relative to its own
    /// size, and terms smaller than 1 are not blown up. This is the normalization of
    /// Tiffany and Adams (NASA TP-2776, 1988, the seed's Ref. 9), which the minimum-state
    /// codes (ISAC, ZAERO) use by default.
    #[default]
    Normalized,
    /// `w_ij = 1`.
    Uniform,
    /// Given weights, `n_s × n_q`, finite and non-negative (0 drops a term from the fit).
    Given(Rows),
}

/// The weighting of the fit. The cost is `J = Σ_ijl w_ij² w_l² |Q̃_ij(ik_l) − Q_ij(ik_l)|²`,
/// and the report's normalized error is `sqrt(J / Σ_ijl w_ij² w_l² |Q_ij(ik_l)|²)`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Weighting {
    /// The weight per term (default [`TermWeights::Normalized`]).
    #[serde(default)]
    pub terms: TermWeights,
    /// A weight per tabulated `k` (`n_k` finite non-negative numbers); all 1 when absent.
    #[serde(default)]
    pub per_k: Option<Vec<f64>>,
}

/// Resolved weights: `terms[i * n_q + j] = w_ij`, `per_k[l] = w_l`.
#[derive(Clone, Debug)]
pub(crate) struct ResolvedWeights {
    pub terms: Vec<f64>,
    pub per_k: Vec<f64>,
}

impl ResolvedWeights {
    pub fn term(&self, nq: usize, i: usize, j: usize) -> f64 {
        self.terms[i * nq + j]
    }
}

fn check_weight(field: String, w: f64) -> Result<(), FitError> {
    if !w.is_finite() || w < 0.0 {
        return Err(FitError::Weights { field, message: format!("value {w} must be finite and non-negative") });
    }
    Ok(())
}

impl Weighting {
    pub(crate) fn resolve(&self, data: &AeroData) -> Result<ResolvedWeights, FitError> {
        let (ns, nq, nk) = (data.n_modes(), data.n_columns(), data.n_tables());
        let terms = match &self.terms {
            TermWeights::Normalized => {
                let mut w = vec![0.0; ns * nq];
                for i in 0..ns {
                    for j in 0..nq {
                        let m = (0..nk).map(|l| data.value(l, i, j).norm()).fold(0.0, f64::max);
                        w[i * nq + j] = 1.0 / m.max(1.0);
                    }
                }
                w
            }
            TermWeights::Uniform => vec![1.0; ns * nq],
            TermWeights::Given(rows) => {
                if rows.len() != ns {
                    return Err(FitError::Weights {
                        field: "weighting.terms.given".into(),
                        message: format!("has {} rows, expected {ns}", rows.len()),
                    });
                }
                let mut w = Vec::with_capacity(ns * nq);
                for (i, row) in rows.iter().enumerate() {
                    if row.len() != nq {
                        return Err(FitError::Weights {
                            field: format!("weighting.terms.given[{i}]"),
                            message: format!("has {} entries, expected {nq}", row.len()),
                        });
                    }
                    for (j, &x) in row.iter().enumerate() {
                        check_weight(format!("weighting.terms.given[{i}][{j}]"), x)?;
                        w.push(x);
                    }
                }
                w
            }
        };
        let per_k = match &self.per_k {
            None => vec![1.0; nk],
            Some(v) => {
                if v.len() != nk {
                    return Err(FitError::Weights {
                        field: "weighting.per_k".into(),
                        message: format!("has {} entries, expected one per table ({nk})", v.len()),
                    });
                }
                for (l, &x) in v.iter().enumerate() {
                    check_weight(format!("weighting.per_k[{l}]"), x)?;
                }
                v.clone()
            }
        };
        if terms.iter().all(|&w| w == 0.0) {
            return Err(FitError::Weights {
                field: "weighting.terms".into(),
                message: "every term weight is 0: nothing to fit".into(),
            });
        }
        if per_k.iter().all(|&w| w == 0.0) {
            return Err(FitError::Weights {
                field: "weighting.per_k".into(),
                message: "every weight is 0: nothing to fit".into(),
            });
        }
        Ok(ResolvedWeights { terms, per_k })
    }
}
