//! [`Status`]: the one verdict vocabulary of asero's iterative results.
//!
//! Every iterative computation (the rational-function fit, the state-space flutter search,
//! p-k and k) ends with a [`Status`], and beside it the counters that explain it (its
//! iterations, eigen-solves, forced steps, points beyond the table, …). The words are the
//! same in text reports (`Display`) and in JSON and RON files (serde): `converged`,
//! `at_bound`, `flagged`, `not_converged`. A status is never an error: a result that did
//! not converge is still returned, and says so.

use serde::{Deserialize, Serialize};
use std::fmt;

/// How an iterative computation ended, from best to worst (the derived order is that
/// severity, so [`Status::worst`] of several parts is their maximum).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Every tolerance met and nothing to report.
    Converged,
    /// The tolerances were met, but a parameter sits at a bound of its allowed range (for
    /// example an optimized lag root held at its `10 k_max` cap), so the best value may lie
    /// beyond the range.
    AtBound,
    /// Finished, but the counters beside the status record something to look at (steps
    /// accepted as ambiguous, points beyond the tabulated `k`, a sweep cut at its point
    /// limit).
    Flagged,
    /// An iteration or evaluation limit was reached before the tolerance; the result is
    /// the last iterate.
    NotConverged,
}

impl Status {
    /// The word used in text and files: `converged`, `at_bound`, `flagged`, `not_converged`.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::AtBound => "at_bound",
            Status::Flagged => "flagged",
            Status::NotConverged => "not_converged",
        }
    }

    /// Whether there is nothing to report ([`Status::Converged`]).
    pub fn is_converged(self) -> bool {
        self == Status::Converged
    }

    /// The more severe of two statuses (a result made of parts is as good as its worst).
    pub fn worst(self, other: Status) -> Status {
        self.max(other)
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::Status;

    #[test]
    fn display_and_serde_use_the_same_words() {
        for s in [Status::Converged, Status::AtBound, Status::Flagged, Status::NotConverged] {
            assert_eq!(serde_json::to_string(&s).unwrap(), format!("\"{s}\""));
            assert_eq!(serde_json::from_str::<Status>(&format!("\"{s}\"")).unwrap(), s);
            assert_eq!(ron::to_string(&s).unwrap(), s.to_string());
            assert_eq!(ron::from_str::<Status>(s.as_str()).unwrap(), s);
        }
    }

    #[test]
    fn worst_is_the_most_severe() {
        assert_eq!(Status::Converged.worst(Status::Flagged), Status::Flagged);
        assert_eq!(Status::NotConverged.worst(Status::AtBound), Status::NotConverged);
        assert_eq!(Status::Converged.worst(Status::Converged), Status::Converged);
    }
}
