//! What the OUTPUT4 fuzz targets share: the checks on the matrices a read returns, and the
//! import of them into a model.

use asero_io::op4::{Op4Data, Op4Matrix};
use asero_io::{ImportNames, import_op4};

/// The most reduced frequencies the import is tried with: the `k` list is made up here
/// (an OUTPUT4 file holds none), and a longer one only repeats the same code.
const MAX_K: usize = 64;

/// Checks what the reader promises of every matrix it returns (`nrows · ncols` values,
/// all finite), then imports the matrices as a model the way `asero import-op4` would:
/// the first matrix as the mass, the second as the stiffness, the third as the damping
/// when there are four or more, the last as the aerodynamics, with as many `k` as its
/// columns hold tables. The import must return `Ok` or `Err`, never panic.
pub fn check_and_import(matrices: &[Op4Matrix]) {
    for m in matrices {
        let (len, finite) = match &m.data {
            Op4Data::Real(v) => (v.len(), v.iter().all(|x| x.is_finite())),
            Op4Data::Complex(v) => (v.len(), v.iter().all(|z| z.re.is_finite() && z.im.is_finite())),
        };
        assert_eq!(Some(len), m.nrows.checked_mul(m.ncols), "matrix {} holds nrows x ncols values", m.name);
        assert!(finite, "matrix {}: the reader rejects non-finite entries", m.name);
    }
    let (Some(mass), Some(stiffness), Some(aero)) = (matrices.first(), matrices.get(1), matrices.last()) else {
        return;
    };
    let damping = (matrices.len() >= 4).then(|| matrices[2].name.clone());
    let names =
        ImportNames { mass: mass.name.clone(), stiffness: stiffness.name.clone(), damping, aero: aero.name.clone() };
    let n_k = aero.ncols.checked_div(mass.nrows).unwrap_or(1).clamp(1, MAX_K);
    let k: Vec<f64> = (0..n_k).map(|l| 0.05 * l as f64).collect();
    let _ = import_op4(matrices, &names, &k, 1.0, 0.5);
}
