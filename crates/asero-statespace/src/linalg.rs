//! Small dense helpers on faer matrices.

use faer::Mat;
use faer::linalg::solvers::Solve;

/// The inverse of a square matrix by LU with partial pivoting, or `None` when it is
/// singular to working precision (non-finite result, or `‖A X − I‖_max > 1e-8`: a
/// residual that large means fewer than about half the digits survive).
pub fn inverse(a: &Mat<f64>) -> Option<Mat<f64>> {
    let n = a.nrows();
    assert_eq!(a.ncols(), n, "inverse of a non-square matrix");
    let x = a.partial_piv_lu().solve(Mat::<f64>::identity(n, n));
    let r = a * &x - Mat::<f64>::identity(n, n);
    let ok = (0..n).all(|i| (0..n).all(|j| x[(i, j)].is_finite() && r[(i, j)].abs() <= 1e-8));
    ok.then_some(x)
}

/// Copies `src` into `dst` at `(row, col)`.
pub fn put(dst: &mut Mat<f64>, row: usize, col: usize, src: &Mat<f64>) {
    dst.as_mut().submatrix_mut(row, col, src.nrows(), src.ncols()).copy_from(src);
}

/// `Rows` (row-major nested vectors) to a matrix.
pub fn from_rows(rows: &[Vec<f64>], nrows: usize, ncols: usize) -> Mat<f64> {
    Mat::from_fn(nrows, ncols, |i, j| rows[i][j])
}

/// A matrix to `Rows`.
pub fn to_rows(m: &Mat<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
}

/// The first non-finite entry of `m`, column by column, as `(row, col, value)`.
pub fn first_non_finite(m: &Mat<f64>) -> Option<(usize, usize, f64)> {
    (0..m.ncols()).flat_map(|col| (0..m.nrows()).map(move |row| (row, col))).find_map(|(row, col)| {
        let value = m[(row, col)];
        (!value.is_finite()).then_some((row, col, value))
    })
}
