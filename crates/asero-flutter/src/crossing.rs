//! Crossings of the p-k and k methods that are not called flutter ([`ExcludedCrossing`]),
//! and the marking of hump modes among the reported ones.

use crate::types::{Direction, FlutterPoint};
use serde::{Deserialize, Serialize};

/// Why a crossing is not reported as flutter or divergence.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Exclusion {
    /// The root's `k` lies above the table.
    BeyondTable {
        /// The reduced frequency the root asks for.
        k_wanted: f64,
    },
    /// The `k` iteration did not converge at the crossing.
    NotConverged,
    /// The refinement could not evaluate the branch (k-method: a root without a real
    /// frequency inside the bracket).
    RefinementFailed,
    /// k-method: the unstable side of the neutral point could not be determined (at fixed
    /// speed by the density test at the matched point; at fixed density where the branch's
    /// speed turns back across the crossing, so that `g` rising with `V` does not tell an
    /// onset). A neutral point all the same: the p-k method decides its direction.
    DirectionUndetermined,
    /// p-k: a branch's real root changed sign across a step where the zero-root determinant
    /// did not, so no real root crossed `p = 0` there (the branch jumped between roots, or two
    /// real roots in the right half plane met).
    NoZeroCrossing,
    /// p-k: a branch's real root changed sign across a step where another branch's changed
    /// sign the other way, while the determinant changed sign once: one root crossed, taken
    /// by both branches (one jumped); the count of unstable real roots on either side kept
    /// the other branch's crossing. Or (`k > 0`) a flutter crossing of the same direction,
    /// `q` and frequency (to `1e-9`) as another branch's: one root two branches converged
    /// to, the first in `q` order keeping it.
    OneRootTwoBranches,
    /// p-k: an oscillatory root crossing at a frequency below the in-vacuo floor (`10⁻³` of
    /// the largest in-vacuo root) and a `k` below a tenth of the first tabulated `k > 0`,
    /// within 1 % in `q` of a zero of the zero-root determinant: the divergence a real root
    /// makes there (reported as such), seen by a branch whose slow pair the `k`-dependence
    /// of `Q` near `k = 0` split off two roots near `p = 0`.
    AtDivergence {
        /// The frequency of the crossing root, rad/s.
        omega: f64,
    },
    /// p-k: the refinement of a sign change of `Re p` ended at an oscillatory root well off
    /// the axis (`|ζ|` above `10⁻⁶`): the branch's root jumped there, inside an ambiguous
    /// step (it took another root), rather than crossing `Re p = 0`.
    Jump {
        /// The damping ratio `ζ = −Re p / |p|` of the branch's root at the jump.
        zeta: f64,
    },
}

/// A sign change of the damping that is not reported as flutter or divergence.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExcludedCrossing {
    /// Dynamic pressure at the crossing.
    pub q: f64,
    /// True air speed at the crossing.
    pub velocity: f64,
    /// Reduced frequency of the root (the wanted one when beyond the table).
    pub k: f64,
    /// Branch label.
    pub branch: String,
    /// Why it is excluded.
    pub reason: Exclusion,
}

/// Sets `restabilizes_at_q` of each onset to the next end on the same branch.
pub(crate) fn mark_restabilization(flutter: &mut [FlutterPoint], order: impl Fn(&FlutterPoint) -> f64) {
    let n = flutter.len();
    for i in 0..n {
        if flutter[i].direction != Direction::Destabilizing {
            continue;
        }
        let key = order(&flutter[i]);
        let next = (0..n)
            .filter(|&j| flutter[j].branch == flutter[i].branch && order(&flutter[j]) > key)
            .min_by(|&x, &y| order(&flutter[x]).total_cmp(&order(&flutter[y])));
        if let Some(j) = next {
            if flutter[j].direction == Direction::Stabilizing {
                flutter[i].restabilizes_at_q = Some(flutter[j].q);
            }
        }
    }
}
