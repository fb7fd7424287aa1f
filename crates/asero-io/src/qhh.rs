//! Layouts of tabulated generalized aerodynamic forces `Q(ik)` in OUTPUT4 files.
//!
//! Nastran's `QHHL` holds the tables side by side, `[Q(k₁) Q(k₂) … Q(k_n)]`, an
//! `nrow × (ncol·n_k)` matrix; other decks write one matrix per `k`, all with the same
//! name, one after the other. [`qhh_tables`] reads either into one [`ComplexMatrix`] per
//! `k`; [`split_side_by_side`] and [`join_side_by_side`] convert between the side-by-side
//! matrix and the tables.

use crate::error::ImportError;
use crate::op4::{Form, Op4Data, Op4Matrix, Precision, all_named};
use num_complex::Complex64;

/// A dense complex matrix, column-major: entry `(i, j)` at `i + j·nrows`.
#[derive(Clone, Debug, PartialEq)]
pub struct ComplexMatrix {
    /// Number of rows.
    pub nrows: usize,
    /// Number of columns.
    pub ncols: usize,
    /// The entries, column-major.
    pub data: Vec<Complex64>,
}

impl ComplexMatrix {
    /// Entry `(i, j)`, 0-based.
    ///
    /// # Panics
    /// If `i` or `j` is out of range.
    pub fn get(&self, i: usize, j: usize) -> Complex64 {
        assert!(i < self.nrows && j < self.ncols, "ComplexMatrix::get({i}, {j}) on {} x {}", self.nrows, self.ncols);
        self.data[i + j * self.nrows]
    }

    /// The real parts as row-major nested rows (the model file's layout).
    pub fn re_rows(&self) -> Vec<Vec<f64>> {
        (0..self.nrows).map(|i| (0..self.ncols).map(|j| self.get(i, j).re).collect()).collect()
    }

    /// The imaginary parts as row-major nested rows.
    pub fn im_rows(&self) -> Vec<Vec<f64>> {
        (0..self.nrows).map(|i| (0..self.ncols).map(|j| self.get(i, j).im).collect()).collect()
    }
}

impl From<&Op4Matrix> for ComplexMatrix {
    /// The matrix's values as complex numbers (a real matrix gets zero imaginary parts).
    fn from(m: &Op4Matrix) -> ComplexMatrix {
        ComplexMatrix { nrows: m.nrows, ncols: m.ncols, data: m.to_complex() }
    }
}

/// Splits a side-by-side matrix `[Q(k₁) … Q(k_n)]` into its `n_k` tables of
/// `ncols / n_k` columns each.
pub fn split_side_by_side(m: &Op4Matrix, n_k: usize) -> Result<Vec<ComplexMatrix>, ImportError> {
    if n_k == 0 || m.ncols % n_k != 0 {
        return Err(ImportError::AeroColumns {
            name: m.name.clone(),
            nrows: m.nrows,
            ncols: m.ncols,
            n_k,
            reason: format!("{} columns do not split into {n_k} tables of equal width", m.ncols),
        });
    }
    let width = m.ncols / n_k;
    // Each table is copied once from the matrix's own values (no whole complex copy first:
    // the largest matrices the reader returns are gigabytes).
    let table = |l: usize| {
        let range = l * width * m.nrows..(l + 1) * width * m.nrows;
        match &m.data {
            Op4Data::Complex(v) => v[range].to_vec(),
            Op4Data::Real(v) => v[range].iter().map(|&x| Complex64::new(x, 0.0)).collect(),
        }
    };
    Ok((0..n_k).map(|l| ComplexMatrix { nrows: m.nrows, ncols: width, data: table(l) }).collect())
}

/// Joins tables of equal size side by side into one complex matrix (form rectangular), as
/// Nastran's `QHHL`: the inverse of [`split_side_by_side`].
pub fn join_side_by_side(name: &str, tables: &[ComplexMatrix], precision: Precision) -> Result<Op4Matrix, ImportError> {
    let Some(first) = tables.first() else {
        return Err(ImportError::NoK);
    };
    if let Some((l, t)) = tables.iter().enumerate().find(|(_, t)| (t.nrows, t.ncols) != (first.nrows, first.ncols)) {
        return Err(ImportError::Shape {
            role: "aero",
            name: format!("{name} table {}", l + 1),
            expected: (first.nrows, first.ncols),
            found: (t.nrows, t.ncols),
        });
    }
    let data = tables.iter().flat_map(|t| t.data.iter().copied()).collect();
    Ok(Op4Matrix::complex(name, first.nrows, first.ncols * tables.len(), Form::Rectangular, precision, data))
}

/// The `n_k` tables of the aerodynamic matrix called `name`: one side-by-side matrix split
/// into `n_k` (Nastran's `QHHL`), or `n_k` matrices of that name, one per `k`, in file
/// order. Names match exactly, or else ignoring case.
pub fn qhh_tables(matrices: &[Op4Matrix], name: &str, n_k: usize) -> Result<Vec<ComplexMatrix>, ImportError> {
    if n_k == 0 {
        return Err(ImportError::NoK);
    }
    let found = all_named(matrices, name);
    match found.as_slice() {
        [] => Err(ImportError::missing("aero", name, matrices)),
        [one] => split_side_by_side(one, n_k),
        several if several.len() == n_k => {
            let tables: Vec<ComplexMatrix> = several.iter().map(|m| ComplexMatrix::from(*m)).collect();
            let (r, c) = (tables[0].nrows, tables[0].ncols);
            if let Some((l, t)) = tables.iter().enumerate().find(|(_, t)| (t.nrows, t.ncols) != (r, c)) {
                return Err(ImportError::Shape {
                    role: "aero",
                    name: format!("{name} (matrix {} of that name)", l + 1),
                    expected: (r, c),
                    found: (t.nrows, t.ncols),
                });
            }
            Ok(tables)
        }
        several => Err(ImportError::AeroCount { name: name.into(), found: several.len(), n_k }),
    }
}
