//! Property tests: identities of `section_q` and validity of assembled models over random
//! settings.

use asero_aero::{Flap, GustColumn, SectionSensor, TypicalSection, section_q};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The leading-edge-hinge identity (see `tests/section.rs`) at random a, b, k:
    /// with c = −1, β = α + (1 + a) b · h in every column and row, gust included.
    #[test]
    fn leading_edge_hinge_identity(a in -1.0f64..1.0, b in 0.05f64..20.0, k in 0.0f64..8.0) {
        let q = section_q(k, a, b, -1.0);
        let d = (1.0 + a) * b;
        let scale = q.iter().flatten().map(|z| z.norm()).fold(0.0, f64::max);
        // Round-off relative to the largest entry.
        let tol = 1e-12 * scale;
        for i in 0..2 {
            prop_assert!((q[i][2] - (q[i][1] + d * q[i][0])).norm() <= tol);
        }
        for j in [0, 1, 3] {
            prop_assert!((q[2][j] - (q[1][j] + d * q[0][j])).norm() <= tol);
        }
    }

    /// Q(−ik) = conj Q(ik): the tables are the frequency response of a real system.
    #[test]
    fn negative_frequency_is_the_conjugate(a in -1.0f64..1.0, c in -1.0f64..1.0, k in 0.0f64..5.0) {
        let qp = section_q(k, a, 1.3, c);
        let qm = section_q(-k, a, 1.3, c);
        for i in 0..3 {
            for j in 0..4 {
                prop_assert!((qm[i][j] - qp[i][j].conj()).norm() <= 1e-14 * (1.0 + qp[i][j].norm()));
            }
        }
    }

    /// Every valid setting assembles a model that passes `Model::validate`.
    #[test]
    fn valid_settings_give_valid_models(
        a in -0.9f64..0.9,
        x_alpha in -0.3f64..0.3,
        extra in 0.01f64..1.0,
        mu in 1.0f64..200.0,
        b in 0.1f64..5.0,
        c in -1.0f64..1.0,
        structural in any::<bool>(),
    ) {
        // With x_β = 0 the 3×3 mass is positive definite when r_β² < r_α² − x_α² (the flap's
        // inertia is part of the section's); r_β² = (r_α² − x_α²)/1000 keeps it so.
        let flap = if structural {
            Flap::Structural { c, x_beta: 0.0, r_beta2: 0.001 * extra, omega_beta: 3.0 }
        } else {
            Flap::None
        };
        let section = TypicalSection {
            a,
            x_alpha,
            r_alpha2: x_alpha * x_alpha + extra,
            mu,
            semichord: b,
            flap,
            gust: GustColumn::Sears { filter: None },
            sensors: vec![SectionSensor::Acceleration { name: "az".into(), x: 0.5 }],
            ..TypicalSection::default()
        };
        let model = section.model();
        prop_assert!(model.is_ok(), "{:?}", model);
    }
}
