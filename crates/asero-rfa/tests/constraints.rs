//! Every constraint a term was given holds in the result (identity 2 of theory.md), the
//! presets are the partitions the seed names, and constraint sets and fits are serde data.

mod common;

use asero_model::parse::{Format, from_str, to_string};
use asero_rfa::{
    AeroData, Coefficient, ColumnSelection, ConstraintSet, FitSettings, Method, Override, RationalApproximation, Roots,
    RowSelection, Rule, fit,
};
use common::*;

const NS: usize = 4;
const NC: usize = 2;
const NG: usize = 1;

fn data() -> AeroData {
    transcendental_data(&mut Rng(11), NS, NC, NG, &k_list(9, 0.8))
}

fn sets() -> Vec<ConstraintSet> {
    vec![
        ConstraintSet::Regular,
        ConstraintSet::Special { eliminated: vec![1, 3] },
        ConstraintSet::Custom {
            base: Box::new(ConstraintSet::Special { eliminated: vec![2] }),
            overrides: vec![
                Override {
                    rows: RowSelection::Modes(vec![0, 3]),
                    columns: ColumnSelection::All,
                    a1: Some(Coefficient::MatchAt(0.3)),
                    a2: Some(Coefficient::MatchAt(0.5)),
                },
                Override {
                    rows: RowSelection::All,
                    columns: ColumnSelection::Modes(vec![1]),
                    a1: Some(Coefficient::Zero),
                    a2: Some(Coefficient::MatchAt(0.1)),
                },
                Override {
                    rows: RowSelection::Modes(vec![1]),
                    columns: ColumnSelection::Gusts,
                    a1: Some(Coefficient::MatchHighest),
                    a2: None,
                },
            ],
        },
    ]
}

/// Checks identity 2 on one fit.
fn check_constraints(a: &RationalApproximation, data: &AeroData, set: &ConstraintSet) {
    let terms = set.resolve(data).unwrap();
    let nq = data.n_columns();
    let mut matches = 0;
    for i in 0..NS {
        for j in 0..nq {
            // Eq. (26): A0 is copied from the steady table, bit for bit.
            assert_eq!(a.A0[i][j], data.value(0, i, j).re);
            let t = terms.get(i, j);
            // The scale of the sum that forms Q̃_ij(ik): round-off is ~1e-16 of it; 1e-13
            // leaves room for the few operations of the substitution.
            let scale = |k: f64| {
                1.0 + a.A0[i][j].abs()
                    + a.A1[i][j].abs() * k
                    + a.A2[i][j].abs() * k * k
                    + (0..a.aero_states()).map(|m| (a.D[i][m] * a.E[m][j]).abs()).sum::<f64>()
            };
            match t.a1 {
                Rule::Match { table, k } => {
                    matches += 1;
                    let q = a.evaluate_at_k(k)[i][j];
                    assert!((q.im - data.value(table, i, j).im).abs() < 1e-13 * scale(k), "Im match ({i},{j}) at {k}");
                }
                Rule::Zero => assert_eq!(a.A1[i][j], 0.0, "A1[{i}][{j}]"),
            }
            match t.a2 {
                Rule::Match { table, k } => {
                    matches += 1;
                    let q = a.evaluate_at_k(k)[i][j];
                    assert!((q.re - data.value(table, i, j).re).abs() < 1e-13 * scale(k), "Re match ({i},{j}) at {k}");
                }
                Rule::Zero => assert_eq!(a.A2[i][j], 0.0, "A2[{i}][{j}]"),
            }
            if data.is_gust_column(j) {
                assert_eq!(a.A2[i][j], 0.0, "gust column: A2 = 0");
            }
        }
    }
    assert!(matches > 0, "the test must exercise data matches");
}

#[test]
fn every_constraint_holds_to_round_off_for_ms_and_roger() {
    let data = data();
    for set in sets() {
        for method in [Method::MinimumState, Method::Roger] {
            let s = FitSettings {
                method,
                roots: Roots::Given(vec![0.05, 0.2, 0.6]),
                constraints: set.clone(),
                ..FitSettings::default()
            };
            let f = fit(&data, &s).unwrap();
            // Not an exact fit: the constraints hold although the data are not rational.
            assert!(f.report.errors.normalized_error > 1e-6);
            check_constraints(&f.approximation, &data, &set);
            assert_eq!(f.approximation.constraints, set);
        }
    }
}

#[test]
fn the_special_preset_zeroes_the_partitions_the_seed_names() {
    // Read from the seed's text, independently of the code that builds the preset:
    // [A_s1]_ee = [A_g1]_e = [A_s2]_re = [A_s2]_er = [A_s2]_ee = 0, all else data match at k_max.
    let data = data();
    let e = [1usize, 3];
    let terms = ConstraintSet::Special { eliminated: e.to_vec() }.resolve(&data).unwrap();
    let highest = Rule::Match { table: data.n_tables() - 1, k: data.k_max() };
    let is_e = |m: usize| e.contains(&m);
    for i in 0..NS {
        for j in 0..NS + NC + NG {
            let t = terms.get(i, j);
            let gust = j >= NS + NC;
            let structural = j < NS;
            let a1_zero = (structural && is_e(i) && is_e(j)) || (gust && is_e(i));
            let a2_zero = gust || (structural && (is_e(i) || is_e(j)));
            assert_eq!(t.a1, if a1_zero { Rule::Zero } else { highest }, "a1 ({i},{j})");
            assert_eq!(t.a2, if a2_zero { Rule::Zero } else { highest }, "a2 ({i},{j})");
        }
    }
}

#[test]
fn constraint_sets_read_from_ron_and_json() {
    let cases = [
        ("regular", "\"regular\"", ConstraintSet::Regular),
        (
            "special(eliminated: [2, 3])",
            r#"{"special": {"eliminated": [2, 3]}}"#,
            ConstraintSet::Special { eliminated: vec![2, 3] },
        ),
        (
            "custom(base: special(eliminated: [1]), overrides: [(columns: gusts, a1: zero), (rows: modes([0]), a2: match_at(0.3))])",
            r#"{"custom": {"base": {"special": {"eliminated": [1]}}, "overrides": [{"columns": "gusts", "a1": "zero"}, {"rows": {"modes": [0]}, "a2": {"match_at": 0.3}}]}}"#,
            ConstraintSet::Custom {
                base: Box::new(ConstraintSet::Special { eliminated: vec![1] }),
                overrides: vec![
                    Override { columns: ColumnSelection::Gusts, a1: Some(Coefficient::Zero), ..Override::default() },
                    Override {
                        rows: RowSelection::Modes(vec![0]),
                        a2: Some(Coefficient::MatchAt(0.3)),
                        ..Override::default()
                    },
                ],
            },
        ),
    ];
    for (ron, json, expected) in cases {
        assert_eq!(from_str::<ConstraintSet>(ron, Format::Ron).unwrap(), expected, "{ron}");
        assert_eq!(from_str::<ConstraintSet>(json, Format::Json).unwrap(), expected, "{json}");
        for format in [Format::Ron, Format::Json] {
            assert_eq!(from_str::<ConstraintSet>(&to_string(&expected, format), format).unwrap(), expected);
        }
    }
    // A misspelt field is an error naming it, with a position.
    let err = from_str::<ConstraintSet>("special(eliminate: [1])", Format::Ron).unwrap_err().to_string();
    assert!(err.contains("eliminate") && err.contains("line 1"), "{err}");
}

#[test]
fn a_fit_round_trips_through_ron_and_json_bit_for_bit() {
    let data = data();
    for method in [Method::MinimumState, Method::Roger] {
        let s = FitSettings {
            method,
            roots: Roots::Default { lags: 3 },
            constraints: sets().pop().unwrap(),
            ..FitSettings::default()
        };
        let a = fit(&data, &s).unwrap().approximation;
        for format in [Format::Ron, Format::Json] {
            let text = to_string(&a, format);
            let back: RationalApproximation = from_str(&text, format).unwrap();
            assert_eq!(back, a, "{format:?}");
            back.check_against(&data).unwrap();
        }
    }
}

/// A two-mode model with stiffness `diag(k0, 4)` and tables at `k`.
fn two_mode_model(k0: f64, k: &[f64]) -> asero_model::Model {
    scaled_two_mode_model(1.0, k0, k)
}

/// The same with mass `diag(m0, 1)`.
fn scaled_two_mode_model(m0: f64, k0: f64, k: &[f64]) -> asero_model::Model {
    let tables: Vec<String> = k
        .iter()
        .map(|&k| format!("(k: {k:?}, re: [[0.0, 0.1], [0.2, 0.3]], im: [[{:?}, 0.1], [0.2, {:?}]])", -0.5 * k, -k))
        .collect();
    let text = format!(
        "(name: \"two\", semichord: 1.0, modes: [\"roll\", \"bend\"], mass: [[{m0:?}, 0.0], [0.0, 1.0]], stiffness: \
         [[{k0:?}, 0.0], [0.0, 4.0]], aero: (mach: 0.0, tables: [{}]))",
        tables.join(", ")
    );
    asero_model::Model::from_ron_str(&text).unwrap()
}

#[test]
fn the_default_for_a_model_matches_the_rigid_body_columns_damping_at_the_lowest_k() {
    let k = [0.0, 0.1, 0.5];
    let rigid = two_mode_model(0.0, &k);
    assert_eq!(asero_model::rigid_body_modes(&rigid), vec![0]);
    let expected = ConstraintSet::Custom {
        base: Box::new(ConstraintSet::Regular),
        overrides: vec![Override {
            rows: RowSelection::All,
            columns: ColumnSelection::Modes(vec![0]),
            a1: Some(Coefficient::MatchAt(0.1)),
            a2: None,
        }],
    };
    assert_eq!(ConstraintSet::for_model(&rigid), expected);
    // Resolved: the roll column's A1 matches Im at k = 0.1, the other column's at k_max,
    // A2 at k_max everywhere.
    let data = AeroData::from_model(&rigid).unwrap();
    let terms = expected.resolve(&data).unwrap();
    for i in 0..2 {
        assert_eq!(terms.get(i, 0).a1, Rule::Match { table: 1, k: 0.1 });
        assert_eq!(terms.get(i, 1).a1, Rule::Match { table: 2, k: 0.5 });
        assert_eq!(terms.get(i, 0).a2, Rule::Match { table: 2, k: 0.5 });
    }
    // Round-off stiffness of a normal-modes solution is still a rigid-body mode; a
    // stiffness of 1e-7 of the largest (a frequency 3e-4 of the highest) is not.
    assert_eq!(asero_model::rigid_body_modes(&two_mode_model(4e-9, &k)), vec![0]);
    assert_eq!(ConstraintSet::for_model(&two_mode_model(4e-7, &k)), ConstraintSet::Regular);
    // The test is mass-normalized: an elastic mode at the other's frequency, scaled by
    // 1e-5 (M and K by 1e-10), is no rigid-body mode; scaled the same, a rigid one still is.
    assert_eq!(asero_model::rigid_body_modes(&scaled_two_mode_model(1e-10, 4e-10, &k)), Vec::<usize>::new());
    assert_eq!(asero_model::rigid_body_modes(&scaled_two_mode_model(1e-10, 4e-19, &k)), vec![0]);
}
