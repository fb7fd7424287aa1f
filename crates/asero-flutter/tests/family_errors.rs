//! A family's own error reaches the caller of a flutter search as it is: inside
//! `SearchError::System`, displayed as itself.

use asero_flutter::*;
use asero_statespace::{FlightCondition, StateSpace, StateSpaceError};

/// A family error of another crate's kind.
#[derive(Debug, PartialEq, thiserror::Error)]
enum Refused {
    #[error("no system at q = {0}")]
    At(f64),
    #[error(transparent)]
    StateSpace(#[from] StateSpaceError),
}

/// A family that produces no system at all.
struct Nothing;

impl SystemFamily for Nothing {
    type Error = Refused;
    fn system(&self, flight: FlightCondition) -> Result<StateSpace, Refused> {
        Err(Refused::At(flight.q))
    }
    fn semichord(&self) -> f64 {
        1.0
    }
    fn k_max(&self) -> f64 {
        1.0
    }
}

#[test]
fn the_family_error_is_carried_not_turned_into_text() {
    let sweep = Sweep::DynamicPressure { velocity: 1.0, q_min: 0.0, q_max: 1.0 };
    let err = flutter_search(&Nothing, sweep, &LocusSettings::default()).unwrap_err();
    assert_eq!(err.to_string(), "no system at q = 0");
    match err {
        SearchError::System(e) => assert_eq!(e.downcast_ref::<Refused>(), Some(&Refused::At(0.0))),
        other => panic!("expected SearchError::System, got {other:?}"),
    }
}
