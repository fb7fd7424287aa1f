//! Importing OUTPUT4 matrices as an asero model: HA145B, the fixture made from it, the
//! layouts of `Q`, and the errors.
//!
//! `fixtures/ha145b.ron` is produced by the importer from `fixtures/op4/ha145b.op4` and
//! is never edited by hand: `fixture_is_what_the_importer_writes` fails when they differ;
//! `ASERO_UPDATE_FIXTURES=1 cargo test -p asero-io --test import` rewrites it.

use asero_io::op4::{self, Encoding, Form, Op4Matrix, Precision, WriteOptions};
use asero_io::qhh::{ComplexMatrix, join_side_by_side, qhh_tables, split_side_by_side};
use asero_io::{Complex64, ImportError, ImportNames, import_op4};
use asero_model::{Format, Model, ModelError, Units};
use std::path::PathBuf;

/// HA145B's reduced frequencies, in the order of QHHL's tables (fixtures/op4/README.md).
const K: [f64; 7] = [1e-6, 0.001, 0.05, 0.1, 0.2, 0.5, 1.0];
/// HA145B's reference semichord b = 131.232 / 2 in.
const SEMICHORD: f64 = 65.616;
const NAME: &str = "HA145B BAH jet transport wing (MSC Nastran example)";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn ha145b_matrices() -> Vec<Op4Matrix> {
    op4::read_file(&root().join("fixtures/op4/ha145b.op4")).unwrap()
}

/// HA145B as `asero import-op4` makes it (fixtures/op4/README.md).
fn ha145b() -> Model {
    let mut m = import_op4(&ha145b_matrices(), &ImportNames::nastran(), &K, SEMICHORD, 0.0).unwrap();
    m.name = NAME.into();
    // The deck's units (`--units in_slinch`): inch, lbf·s²/in, second; its reference density
    // 1.1468e-7 lbf·s²/in⁴ is sea level's 1.225 kg/m³.
    m.units = Some(Units::InSlinch);
    m
}

#[test]
fn ha145b_imports_and_validates() {
    let ms = ha145b_matrices();
    let model = ha145b();
    model.validate().unwrap();
    assert_eq!(model.n_modes(), 10);
    assert_eq!(model.modes[0], "mode 1");
    assert_eq!(model.modes[9], "mode 10");
    assert_eq!(model.k_values(), K);
    assert_eq!((model.semichord, model.aero.mach), (SEMICHORD, 0.0));
    assert_eq!(model.damping, None);
    // The matrices go in unchanged (Nastran's sign convention is the model file's).
    let q = ms.iter().find(|m| m.name == "QHHL").unwrap();
    let mhh = ms.iter().find(|m| m.name == "MHH").unwrap();
    for l in 0..7 {
        let t = &model.aero.tables[l];
        for i in 0..10 {
            for j in 0..10 {
                let z = q.get(i, 10 * l + j);
                assert_eq!((t.re[i][j], t.im[i][j]), (z.re, z.im), "table {l} ({i},{j})");
            }
        }
    }
    assert_eq!(model.mass, mhh.real_rows().unwrap());
}

#[test]
fn ha145b_natural_frequencies_are_positive_and_ascending() {
    let model = ha145b();
    // With diagonal M and K, ω_i² = K_ii / M_ii exactly: the reference for asero-model's
    // Cholesky and symmetric eigen-solve, which agree to rounding (10 modes, tolerance
    // 1e-12 relative, ~100 ε).
    let direct: Vec<f64> = (0..10).map(|i| (model.stiffness[i][i] / model.mass[i][i]).sqrt()).collect();
    assert!(direct.iter().all(|&w| w > 0.0), "{direct:?}");
    assert!(direct.windows(2).all(|w| w[0] < w[1]), "Nastran orders the modes by frequency: {direct:?}");
    let solved: Vec<f64> = asero_model::natural_frequencies(&model).into_iter().map(|w| w.unwrap()).collect();
    for (a, b) in direct.iter().zip(&solved) {
        assert!((a - b).abs() <= 1e-12 * a, "{a} vs {b}");
    }
}

#[test]
fn fixture_is_what_the_importer_writes() {
    let path = root().join("fixtures/ha145b.ron");
    let text = ha145b().to_string_as(Format::Ron);
    if std::env::var_os("ASERO_UPDATE_FIXTURES").is_some() {
        std::fs::write(&path, &text).unwrap();
    }
    let stored = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        stored == text,
        "{} is not what the importer makes of fixtures/op4/ha145b.op4; regenerate it with \
         ASERO_UPDATE_FIXTURES=1 cargo test -p asero-io --test import",
        path.display()
    );
    assert_eq!(Model::from_ron_str(&stored).unwrap(), ha145b(), "the fixture parses back to the same model");
}

#[test]
fn one_matrix_per_k_imports_like_side_by_side() {
    let ms = ha145b_matrices();
    let q = ms.iter().find(|m| m.name == "QHHL").unwrap();
    let tables = split_side_by_side(q, 7).unwrap();
    // Per-k layout: seven 10 x 10 matrices all named QHH, written and read back.
    let mut per_k: Vec<Op4Matrix> = ms.iter().filter(|m| m.name != "QHHL").cloned().collect();
    for t in &tables {
        per_k.push(Op4Matrix::complex("QHH", 10, 10, Form::Square, Precision::Double, t.data.clone()));
    }
    let per_k = op4::read(&op4::write(&per_k, &WriteOptions::new(Encoding::BinaryLittleEndian)).unwrap()).unwrap();
    assert_eq!(qhh_tables(&per_k, "QHH", 7).unwrap(), tables);
    let names = ImportNames { aero: "qhh".into(), ..ImportNames::nastran() };
    let mut model = import_op4(&per_k, &names, &K, SEMICHORD, 0.0).unwrap();
    (model.name, model.units) = (NAME.into(), Some(Units::InSlinch));
    assert_eq!(model, ha145b());
    // Joining the tables again gives QHHL back.
    assert_eq!(join_side_by_side("QHHL", &tables, Precision::Double).unwrap(), *q);
}

#[test]
fn damping_is_imported_when_named() {
    let mut ms = ha145b_matrices();
    let b: Vec<Vec<f64>> =
        (0..10).map(|i| (0..10).map(|j| if i == j { 0.5 + i as f64 } else { 0.0 }).collect()).collect();
    ms.push(Op4Matrix::from_rows("BHH", &b));
    let names = ImportNames { damping: Some("BHH".into()), ..ImportNames::nastran() };
    let model = import_op4(&ms, &names, &K, SEMICHORD, 0.0).unwrap();
    assert_eq!(model.damping.unwrap(), b);
    assert_eq!(model.name, "imported from OUTPUT4 (MHH, KHH, BHH, QHHL)");
}

#[test]
fn import_errors_name_the_matrix() {
    let ms = ha145b_matrices();
    let names = ImportNames::nastran();
    let err = |ms: &[Op4Matrix], names: &ImportNames, k: &[f64]| import_op4(ms, names, k, SEMICHORD, 0.0).unwrap_err();

    let e = err(&ms, &names, &K[..6]);
    assert!(matches!(e, ImportError::Tables { role: "aero", .. }), "{e}");
    assert_eq!(
        e.to_string(),
        "aero: matrix QHHL (10 x 70): its 70 columns are 7 tables of 10 columns (10 modes), but 6 tables were \
         given (6 values of k)"
    );

    let e = err(&ms, &ImportNames { mass: "MAA".into(), ..names.clone() }, &K);
    assert_eq!(e.to_string(), "mass: no matrix named 'MAA' in the file (it has: KHH, MHH, QHHL)");
    // A file without matrices says so (it printed "(it has: )").
    let e = err(&[], &names, &K);
    assert_eq!(e.to_string(), "mass: no matrix named 'MHH' in the file (it has none)");

    let e = err(&ms, &ImportNames { mass: "QHHL".into(), ..names.clone() }, &K);
    assert!(matches!(e, ImportError::Shape { role: "mass", expected: (10, 10), found: (10, 70), .. }), "{e}");

    let e = err(&ms, &ImportNames { stiffness: "QHHL".into(), ..names.clone() }, &K);
    assert!(matches!(e, ImportError::Shape { role: "stiffness", .. }), "{e}");

    let e = err(&ms, &names, &[]);
    assert_eq!(e, ImportError::NoK);

    // The k list must suit the model: unsorted k is the model's validation error.
    let mut k = K;
    k.swap(2, 3);
    let e = err(&ms, &names, &k);
    assert!(matches!(e, ImportError::Model(ModelError::UnsortedK { index: 3, .. })), "{e}");

    // A complex structural matrix.
    let mut cms = ms.clone();
    let m = cms.iter_mut().find(|m| m.name == "MHH").unwrap();
    *m = Op4Matrix::complex("MHH", 10, 10, Form::Symmetric, Precision::Double, m.to_complex());
    let e = err(&cms, &names, &K);
    assert_eq!(e.to_string(), "mass: matrix MHH is complex; a structural matrix must be real");

    // Per-k matrices, but not one per k.
    let two: Vec<Op4Matrix> = (0..2)
        .map(|_| Op4Matrix::complex("Q", 1, 1, Form::Square, Precision::Single, vec![Complex64::new(0.0, 0.0)]))
        .collect();
    assert!(matches!(qhh_tables(&two, "Q", 3), Err(ImportError::AeroCount { found: 2, n_k: 3, .. })));
    let t = ComplexMatrix { nrows: 1, ncols: 2, data: vec![Complex64::new(1.0, 0.0); 2] };
    assert!(matches!(
        join_side_by_side("Q", &[t.clone(), ComplexMatrix { ncols: 1, data: vec![t.data[0]], ..t }], Precision::Double),
        Err(ImportError::Shape { .. })
    ));
}

#[test]
fn a_structural_matrix_given_twice_is_one_if_identical_and_an_error_if_not() {
    let ms = ha145b_matrices();
    let names = ImportNames::nastran();
    // Identical copies (a file written by two subcases): the same model.
    let mut twice = ms.clone();
    let mhh = ms.iter().find(|m| m.name == "MHH").unwrap().clone();
    twice.push(mhh.clone());
    let once = import_op4(&ms, &names, &K, SEMICHORD, 0.0).unwrap();
    assert_eq!(import_op4(&twice, &names, &K, SEMICHORD, 0.0).unwrap(), once);
    // A second MHH that differs (another mass case): which is meant cannot be told.
    let mut other = mhh.real_rows().unwrap();
    other[0][0] *= 2.0;
    let n = other.len();
    let data: Vec<f64> = (0..n).flat_map(|j| other.iter().map(move |row| row[j])).collect();
    let mut differ = ms.clone();
    differ.push(Op4Matrix::real("MHH", n, n, Form::Symmetric, Precision::Double, data));
    let e = import_op4(&differ, &names, &K, SEMICHORD, 0.0).unwrap_err();
    assert!(matches!(e, ImportError::Repeated { role: "mass", count: 2, .. }), "{e}");
    assert_eq!(
        e.to_string(),
        "mass: 2 matrices are named 'MHH' and they differ: the file holds more than one mass matrix; keep one, \
         or give the one to use another name"
    );
}
