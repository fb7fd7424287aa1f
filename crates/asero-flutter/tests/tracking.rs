//! Mode tracking on synthetic systems whose branches cross, veer, or sit next to a heavily
//! damped root: the labels at the end of the sweep must be the right ones.

use asero_flutter::*;
use asero_statespace::{FlightCondition, Loop, Partition, StateSpace, StateSpaceError};
use faer::Mat;

/// `ξ̈ + C ξ̇ + K(q) ξ = 0` as a state-space family with `Z = I` (no aerodynamics).
struct Synthetic {
    names: Vec<String>,
    stiffness: Box<dyn Fn(f64) -> Mat<f64>>,
    damping: Mat<f64>,
}

impl SystemFamily for Synthetic {
    type Error = StateSpaceError;
    fn system(&self, flight: FlightCondition) -> Result<StateSpace, StateSpaceError> {
        let n = self.names.len();
        let k = (self.stiffness)(flight.q);
        let mut a = Mat::<f64>::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -k[(i, j)];
                a[(n + i, n + j)] = -self.damping[(i, j)];
            }
        }
        let names: Vec<(usize, String)> = self.names.iter().cloned().enumerate().collect();
        Ok(StateSpace {
            Z: Mat::identity(2 * n, 2 * n),
            A: a,
            B: Mat::zeros(2 * n, 0),
            Bw: Mat::zeros(2 * n, 0),
            C: Mat::zeros(0, 2 * n),
            D: Mat::zeros(0, 0),
            Dw: Mat::zeros(0, 0),
            partition: Partition::standard(&names, 0, 0, 0),
            inputs: vec![],
            gust_inputs: vec![],
            gust_form: Default::default(),
            outputs: vec![],
            flight,
            loop_: Loop::Open,
        })
    }
    fn semichord(&self) -> f64 {
        1.0
    }
    fn k_max(&self) -> f64 {
        1e9
    }
}

fn branch<'a>(r: &'a FlutterSearch, label: &str) -> &'a Branch {
    r.locus.branches.iter().find(|b| b.label == label).unwrap_or_else(|| panic!("no branch {label}"))
}

fn sweep(q_max: f64) -> Sweep {
    Sweep::DynamicPressure { velocity: 1.0, q_min: 0.0, q_max }
}

/// Uncoupled: ω₁ = 1 + q and ω₂ = 3 − q cross at q = 1; eigenvectors tell them apart.
fn crossing_pair() -> Synthetic {
    Synthetic {
        names: vec!["rising".into(), "falling".into()],
        stiffness: Box::new(|q| {
            Mat::from_fn(2, 2, |i, j| {
                if i != j {
                    0.0
                } else if i == 0 {
                    (1.0 + q).powi(2)
                } else {
                    (3.0 - q).powi(2)
                }
            })
        }),
        damping: Mat::from_fn(2, 2, |i, j| if i == j { 0.01 } else { 0.0 }),
    }
}

#[test]
fn crossing_branches_keep_their_labels() {
    let fam = crossing_pair();
    let r = flutter_search(&fam, sweep(1.8), &LocusSettings::default()).unwrap();
    let rising = branch(&r, "rising").roots.last().unwrap();
    let falling = branch(&r, "falling").roots.last().unwrap();
    // ω = √(K − c²/4) for damping c: close to 2.8 and 1.2.
    assert!((rising.im - 2.8).abs() < 1e-3, "rising ends at {rising}");
    assert!((falling.im - 1.2).abs() < 1e-3, "falling ends at {falling}");
    assert_eq!(r.diagnostics.forced_steps, 0);
}

#[test]
fn veering_branches_follow_continuity() {
    // Weakly coupled modes: the frequencies veer instead of crossing. The branch that
    // starts low stays the low one (continuity), exchanging mode shapes.
    let eps = 0.2;
    let fam = Synthetic {
        names: vec!["first".into(), "second".into()],
        stiffness: Box::new(move |q| {
            Mat::from_fn(2, 2, |i, j| {
                if i != j {
                    eps
                } else if i == 0 {
                    (1.0 + q).powi(2)
                } else {
                    (3.0 - q).powi(2)
                }
            })
        }),
        damping: Mat::from_fn(2, 2, |i, j| if i == j { 0.01 } else { 0.0 }),
    };
    let r = flutter_search(&fam, sweep(1.8), &LocusSettings::default()).unwrap();
    let first = &branch(&r, "first").roots;
    let second = &branch(&r, "second").roots;
    for (a, b) in first.iter().zip(second) {
        assert!(a.im < b.im, "branches swapped: {a} vs {b}");
    }
    assert!(first.last().unwrap().im < 1.3 && second.last().unwrap().im > 2.7);
}

#[test]
fn heavily_damped_root_next_to_a_lightly_damped_one_is_not_lost() {
    // Two modes of nearly the same frequency, damping ratios 0.01 and 0.6; the light one's
    // frequency drifts across the heavy one's.
    let fam = Synthetic {
        names: vec!["light".into(), "heavy".into()],
        stiffness: Box::new(|q| {
            Mat::from_fn(2, 2, |i, j| {
                if i != j {
                    0.05
                } else if i == 0 {
                    (2.0 + 0.5 * q).powi(2)
                } else {
                    2.1f64.powi(2)
                }
            })
        }),
        damping: Mat::from_fn(2, 2, |i, j| {
            if i != j {
                0.0
            } else if i == 0 {
                2.0 * 0.01 * 2.0
            } else {
                2.0 * 0.6 * 2.1
            }
        }),
    };
    let r = flutter_search(&fam, sweep(1.0), &LocusSettings::default()).unwrap();
    for b in ["light", "heavy"] {
        let roots = &branch(&r, b).roots;
        for w in roots.windows(2) {
            // No jumps: consecutive roots of a branch are close.
            assert!((w[1] - w[0]).norm() < 0.2, "{b} jumps from {} to {}", w[0], w[1]);
        }
    }
    let light = branch(&r, "light").roots.last().unwrap();
    let heavy = branch(&r, "heavy").roots.last().unwrap();
    let zeta = |z: &faer::c64| -z.re / z.norm();
    assert!(zeta(light) < 0.05 && zeta(heavy) > 0.5, "light ζ = {}, heavy ζ = {}", zeta(light), zeta(heavy));
    assert!((light.im - 2.5).abs() < 0.05, "{light}");
}

#[test]
fn a_negative_stiffness_crossing_is_divergence_not_flutter() {
    // K(q) = 1 − q: the pair coalesces on the real axis and one root crosses zero at q = 1.
    let fam = Synthetic {
        names: vec!["twist".into()],
        stiffness: Box::new(|q| Mat::from_fn(1, 1, |_, _| 1.0 - q)),
        damping: Mat::from_fn(1, 1, |_, _| 0.1),
    };
    let r = flutter_search(&fam, sweep(2.0), &LocusSettings::default()).unwrap();
    assert!(r.flutter.is_empty(), "{:?}", r.flutter);
    assert_eq!(r.divergence.len(), 1, "{:?}", r.divergence);
    // det = λ² + 0.1 λ + 1 − q has a zero root exactly at q = 1.
    assert!((r.divergence[0].q - 1.0).abs() < 1e-10, "{} {:?}", r.divergence[0].q, r.status);
    assert_eq!(r.divergence[0].direction, Direction::Destabilizing);
}

#[test]
fn a_hump_mode_is_reported_with_its_end() {
    // Negative damping c(q) = 0.1 − 0.4 q (1 − q) on one mode: unstable for q between
    // the roots of 0.4 q² − 0.4 q + 0.1 = 0 … shifted: onset and end inside the range.
    struct Hump;
    impl SystemFamily for Hump {
        type Error = StateSpaceError;
        fn system(&self, flight: FlightCondition) -> Result<StateSpace, StateSpaceError> {
            let q = flight.q;
            let c = 0.05 - 0.4 * q * (1.0 - q);
            let fam = Synthetic {
                names: vec!["hump".into()],
                stiffness: Box::new(|_| Mat::from_fn(1, 1, |_, _| 4.0)),
                damping: Mat::from_fn(1, 1, |_, _| c),
            };
            fam.system(flight)
        }
        fn semichord(&self) -> f64 {
            1.0
        }
        fn k_max(&self) -> f64 {
            1e9
        }
    }
    let r = flutter_search(&Hump, sweep(1.0), &LocusSettings::default()).unwrap();
    // c = 0 at q = (1 ± √(1 − 0.5))/2.
    let (q1, q2) = ((1.0 - 0.5f64.sqrt()) / 2.0, (1.0 + 0.5f64.sqrt()) / 2.0);
    assert_eq!(r.flutter.len(), 2, "{:?}", r.flutter);
    assert!((r.flutter[0].q - q1).abs() < 1e-10 && r.flutter[0].direction == Direction::Destabilizing);
    assert!((r.flutter[1].q - q2).abs() < 1e-10 && r.flutter[1].direction == Direction::Stabilizing);
    assert!((r.flutter[0].restabilizes_at_q.unwrap() - q2).abs() < 1e-10);
    assert!((r.flutter[0].omega - 2.0).abs() < 1e-9, "at c = 0 the root is exactly 2i");
}

#[test]
fn a_rigid_body_mode_is_labelled_by_its_name() {
    // A free mode (zero stiffness and damping: a double root at λ = 0 whose eigenvector is
    // a pure displacement) next to an elastic one. Both zero roots belong to the rigid mode
    // (before the fix they fell through to "lag 1", the velocity part being zero).
    let fam = Synthetic {
        names: vec!["roll".into(), "bend".into()],
        stiffness: Box::new(|q| {
            Mat::from_fn(2, 2, |i, j| {
                if i == 1 && j == 1 {
                    4.0
                } else if i != j {
                    0.1 * q
                } else {
                    0.0
                }
            })
        }),
        damping: Mat::from_fn(2, 2, |i, j| if i == 1 && j == 1 { 0.02 } else { 0.0 }),
    };
    let r = flutter_search(&fam, sweep(1.0), &LocusSettings::default()).unwrap();
    let origins: Vec<&Origin> = r.locus.branches.iter().map(|b| &b.origin).collect();
    assert_eq!(origins.iter().filter(|o| ***o == Origin::Mode("roll".into())).count(), 2, "{origins:?}");
    assert_eq!(origins.iter().filter(|o| ***o == Origin::Mode("bend".into())).count(), 2, "{origins:?}");
}

/// Every forced step is listed where it was (`FlutterSearch::forced`, the `flagged`
/// status's reason, located): the crossing pair above with the step control made unable to
/// resolve them (a minimum step of 2 % of the range and a tolerance on the prediction far
/// below the roots' movement), so that steps are forced. Each forced step of the sweep
/// ends at a recorded point of the locus (a forced step is accepted), and the list is as
/// long as the counter.
#[test]
fn forced_steps_are_listed_where_they_were() {
    let fam = crossing_pair();
    let settings = LocusSettings { min_step_fraction: 0.02, max_relative_change: 1e-4, ..LocusSettings::default() };
    let r = flutter_search(&fam, sweep(1.8), &settings).unwrap();
    assert!(r.diagnostics.forced_steps > 0, "{:?}", r.diagnostics);
    assert_eq!(r.forced.len(), r.diagnostics.forced_steps);
    assert_eq!(r.status, asero_model::Status::Flagged);
    for f in r.forced.iter().filter(|f| f.leg == ForcedLeg::Sweep) {
        assert!(f.from.q < f.to.q && f.to.q <= 1.8, "{f:?}");
        assert!(r.locus.points.contains(&f.to) && r.locus.points.contains(&f.from), "{f:?} not on the locus");
    }
    // The default settings force none here (the first test), and list none.
    let r = flutter_search(&fam, sweep(1.8), &LocusSettings::default()).unwrap();
    assert!(r.forced.is_empty() && r.diagnostics.forced_steps == 0);
}

/// The crossing pair reached by a closed loop's gains rather than by `q`: the system at
/// gain fraction `t` is the pair at `q = 1.8 t` (the sweep itself then changes nothing).
struct GainCrossing(Synthetic);

impl SystemFamily for GainCrossing {
    type Error = StateSpaceError;
    fn system(&self, flight: FlightCondition) -> Result<StateSpace, StateSpaceError> {
        self.system_with_gain_fraction(flight, 1.0)
    }
    fn system_with_gain_fraction(&self, flight: FlightCondition, fraction: f64) -> Result<StateSpace, StateSpaceError> {
        let mut sys = self.0.system(FlightCondition::new(1.8 * fraction, flight.velocity)?)?;
        sys.flight = flight;
        Ok(sys)
    }
    fn has_feedback(&self) -> bool {
        true
    }
    fn semichord(&self) -> f64 {
        1.0
    }
    fn k_max(&self) -> f64 {
        1e9
    }
}

/// A forced step on the gains' lead-in says so and where: between which fractions of the
/// gains (in `0..=1`, increasing), at `q = 0` and the sweep's first speed — not the
/// uninformative `V = v0 to v0, q = 0 to 0` of the flight conditions alone.
#[test]
fn forced_steps_on_the_gain_lead_in_give_the_gain_fractions() {
    let fam = GainCrossing(crossing_pair());
    let settings = LocusSettings { min_step_fraction: 0.02, max_relative_change: 1e-4, ..LocusSettings::default() };
    let r = flutter_search(&fam, sweep(1.0), &settings).unwrap();
    assert!(!r.forced.is_empty(), "{:?}", r.diagnostics);
    for f in &r.forced {
        let ForcedLeg::GainLeadIn { from, to } = f.leg else { panic!("{f:?} is not on the gains' lead-in") };
        assert!((0.0..1.0).contains(&from) && from < to && to <= 1.0, "{f:?}");
        assert!(f.from.q == 0.0 && f.to.q == 0.0 && f.from.velocity == 1.0 && f.to.velocity == 1.0, "{f:?}");
    }
}
