//! The structural side of the frequency-domain methods: the model's matrices and the
//! labelling of branches by structural mode (kinetic-energy shares).

use crate::tracking::hungarian;
use asero_model::Model;
use faer::Mat;
use num_complex::Complex64;

/// For each branch (a structural eigenvector), the mode it is labelled with: an optimal
/// one-to-one assignment maximizing the kinetic-energy shares `|x_i|² M_ii / Σ_j |x_j|² M_jj`.
pub(crate) fn label_modes(model: &Model, vectors: &[Vec<Complex64>]) -> Vec<usize> {
    let n = model.n_modes();
    let cost: Vec<Vec<f64>> = vectors
        .iter()
        .map(|x| {
            let e: Vec<f64> = (0..n).map(|i| x[i].norm_sqr() * model.mass[i][i].abs()).collect();
            let total: f64 = e.iter().sum::<f64>().max(f64::MIN_POSITIVE);
            e.iter().map(|ei| 1.0 - ei / total).collect()
        })
        .collect();
    hungarian(&cost)
}

/// Matrix of a model's rows.
pub(crate) fn mat(rows: &[Vec<f64>]) -> Mat<f64> {
    Mat::from_fn(rows.len(), rows.len(), |i, j| rows[i][j])
}
