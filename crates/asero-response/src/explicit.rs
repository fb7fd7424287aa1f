//! The explicit form of a descriptor system, `ẋ = M x + B_u u + B_w w` with `M = Z⁻¹A`,
//! its outputs (the sensors and the retained structural displacements), and the complex
//! Schur form `M = U T Uᴴ` that the Lyapunov solve and the band-limited integrals use.

use crate::error::ResponseError;
use asero_statespace::{BlockKind, StateSpace};
use nalgebra::{DMatrix, Schur};
use num_complex::Complex64 as C64;

/// The explicit state equation and the response outputs of a [`StateSpace`]:
/// `ẋ = M x + B_u u + B_w w`, `y = C x + D_u u + D_w w`, where `M = Z⁻¹A`,
/// `B_u = Z⁻¹B`, `B_w = Z⁻¹B_w`, and the outputs are the system's sensors followed by
/// the displacement `ξ_i` of each retained structural mode (named `xi.<mode>`).
#[derive(Clone, Debug)]
pub struct Explicit {
    /// `M = Z⁻¹A`, `n × n`.
    pub M: DMatrix<f64>,
    /// `Z⁻¹B`, `n × n_u`.
    pub Bu: DMatrix<f64>,
    /// `Z⁻¹B_w`, `n × n_w`.
    pub Bw: DMatrix<f64>,
    /// Output matrix, `n_o × n` (sensors, then modal displacements).
    pub C: DMatrix<f64>,
    /// Control feedthrough, `n_o × n_u`.
    pub Du: DMatrix<f64>,
    /// Gust feedthrough, `n_o × n_w`.
    pub Dw: DMatrix<f64>,
    /// Output names: the sensors, then `xi.<mode>`.
    pub outputs: Vec<String>,
    /// State names: `xi.<mode>`, `xi_dot.<mode>`, `x_a[i]`, `x_c[i]`, `x_g[i]`.
    pub states: Vec<String>,
    /// Whether each state is structural or an aerodynamic lag (`xi`, `xi_dot`, `x_a`),
    /// not an actuator's or a gust filter's: the states whose columns set the scale of
    /// "zero" in the search for free integrators ([`SchurForm::new`]).
    pub physical: Vec<bool>,
}

pub(crate) fn to_na(m: &faer::Mat<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

impl Explicit {
    /// The explicit form of `sys`; [`ResponseError::SingularZ`] when `Z` is singular.
    pub fn new(sys: &StateSpace) -> Result<Explicit, ResponseError> {
        let n = sys.n_states();
        let z = to_na(&sys.Z);
        let lu = z.lu();
        let solve = |b: &faer::Mat<f64>| -> Result<DMatrix<f64>, ResponseError> {
            if b.ncols() == 0 {
                return Ok(DMatrix::zeros(n, 0));
            }
            let x = lu.solve(&to_na(b)).ok_or(ResponseError::SingularZ)?;
            if x.iter().all(|v| v.is_finite()) { Ok(x) } else { Err(ResponseError::SingularZ) }
        };
        let M = if n == 0 { DMatrix::zeros(0, 0) } else { solve(&sys.A)? };
        let (Bu, Bw) = (solve(&sys.B)?, solve(&sys.Bw)?);
        let (ny, nm) = (sys.C.nrows(), sys.partition.modes.len());
        let mut C = DMatrix::zeros(ny + nm, n);
        C.view_mut((0, 0), (ny, n)).copy_from(&to_na(&sys.C));
        for (i, m) in sys.partition.modes.iter().enumerate() {
            C[(ny + i, m.displacement)] = 1.0;
        }
        let mut Du = DMatrix::zeros(ny + nm, sys.B.ncols());
        Du.view_mut((0, 0), (ny, sys.B.ncols())).copy_from(&to_na(&sys.D));
        let mut Dw = DMatrix::zeros(ny + nm, sys.Bw.ncols());
        Dw.view_mut((0, 0), (ny, sys.Bw.ncols())).copy_from(&to_na(&sys.Dw));
        let mut outputs = sys.outputs.clone();
        outputs.extend(sys.partition.modes.iter().map(|m| format!("xi.{}", m.name)));
        let mut states = vec![String::new(); n];
        for m in &sys.partition.modes {
            states[m.displacement] = format!("xi.{}", m.name);
            states[m.velocity] = format!("xi_dot.{}", m.name);
        }
        let mut physical = vec![true; n];
        for b in &sys.partition.blocks {
            if matches!(b.kind, BlockKind::Aero | BlockKind::Control | BlockKind::Gust) {
                for k in 0..b.len {
                    states[b.start + k] = format!("{}[{k}]", b.kind.name());
                    physical[b.start + k] = b.kind == BlockKind::Aero;
                }
            }
        }
        Ok(Explicit { M, Bu, Bw, C, Du, Dw, outputs, states, physical })
    }

    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.M.nrows()
    }
}

/// The relative size below which an entry of `M` counts as zero when looking for free
/// integrators: 1e-12 of the largest entry in the columns of the structural and lag
/// states (round-off of the assembly is ~1e-16 of it; a rigid-body mode's aerodynamic
/// stiffness from a fit is exactly zero or at round-off). The actuators' and gust filters'
/// columns are left out of that scale: a gust filter's `sigma` of 1e20 or a scale length of
/// 1e-6 made every structural state look free beside them (`inf (free integrator ...)` on
/// every output of a stiff, stable structure).
pub const INTEGRATOR_TOLERANCE: f64 = 1e-12;

/// The stability margin of the stationary response: every kept root must have
/// `Re λ < −10⁻⁹ max|λ|` (the flutter layer's `START_TOLERANCE` in the same form).
pub const STABILITY_TOLERANCE: f64 = 1e-9;

/// The deflation tolerances tried in turn by the Schur decomposition: `ε`, then `4ε`,
/// `16ε` and `64ε` (`ε` = `f64::EPSILON`). nalgebra's QR iteration deflates a
/// subdiagonal entry below `eps (|t_ii| + |t_i+1,i+1|)`, and with `eps = ε` it can stall
/// for good (millions of iterations) where the iteration's round-off keeps that entry
/// just above the threshold: the default fighter wing's closed loop (its roll-rate gains)
/// at 150 of 200 speeds from 30 to 289 m/s, of which 127 converge at `4ε` and the other
/// 23 at `16ε` (the open loop converges at `ε` everywhere). A deflation at `64ε` is a
/// backward perturbation of that relative size, still far below the assembly's own
/// round-off; the first tolerance that converges is used, so results that converged at
/// `ε` before are unchanged.
pub const SCHUR_DEFLATION: [f64; 4] = [f64::EPSILON, 4.0 * f64::EPSILON, 16.0 * f64::EPSILON, 64.0 * f64::EPSILON];

/// The complex Schur form `M_k = U T Uᴴ` of the explicit system with its free
/// integrators removed: states whose column of `M` is zero (nothing depends on them,
/// e.g. the roll angle of a free-rolling wing), found repeatedly. Removing them is exact
/// for every other state; an output that reads one is unbounded under white noise.
#[derive(Clone, Debug)]
pub struct SchurForm {
    /// The kept states (indices into the explicit system).
    pub kept: Vec<usize>,
    /// The removed free integrators.
    pub integrators: Vec<usize>,
    /// The diagonal balancing `d` (powers of two): the Schur form is that of
    /// `D⁻¹ M_k D`, `D = diag(d)` (Parlett & Reinsch 1969, as LAPACK's `gebal`), since
    /// the ASE states span many orders of magnitude (actuator coefficients ~1e7 beside
    /// modal stiffnesses ~1e2) and an unbalanced Schur form loses the small responses.
    pub d: Vec<f64>,
    /// `U`, unitary.
    pub U: DMatrix<C64>,
    /// `T`, upper triangular; its diagonal holds the eigenvalues of the kept system.
    pub T: DMatrix<C64>,
}

impl SchurForm {
    /// The Schur form of `ex.M` after removing free integrators.
    pub fn new(ex: &Explicit) -> Result<SchurForm, ResponseError> {
        let n = ex.n_states();
        let column_max = |j: usize| ex.M.column(j).iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let physical = (0..n).filter(|&j| ex.physical[j]).map(column_max).fold(0.0f64, f64::max);
        let scale = if physical > 0.0 { physical } else { (0..n).map(column_max).fold(0.0f64, f64::max) };
        let tiny = INTEGRATOR_TOLERANCE * scale;
        let mut kept: Vec<usize> = (0..n).collect();
        let mut integrators = Vec::new();
        loop {
            let free = kept.iter().position(|&j| kept.iter().all(|&i| ex.M[(i, j)].abs() <= tiny));
            match free {
                Some(p) if kept.len() > 1 => integrators.push(kept.remove(p)),
                _ => break,
            }
        }
        integrators.sort_unstable();
        let nk = kept.len();
        let real = DMatrix::from_fn(nk, nk, |i, j| ex.M[(kept[i], kept[j])]);
        if real.iter().any(|v| !v.is_finite()) {
            return Err(ResponseError::Schur { n: nk });
        }
        let d = balance(&real);
        let mk = DMatrix::from_fn(nk, nk, |i, j| C64::new(real[(i, j)] * d[j] / d[i], 0.0));
        let schur = SCHUR_DEFLATION
            .iter()
            .find_map(|&eps| Schur::try_new(mk.clone(), eps, 1000 * nk.max(1)))
            .ok_or(ResponseError::Schur { n: nk })?;
        let (U, mut T) = schur.unpack();
        for j in 0..nk {
            for i in j + 1..nk {
                T[(i, j)] = C64::new(0.0, 0.0);
            }
        }
        Ok(SchurForm { kept, integrators, d, U, T })
    }

    /// The eigenvalues of the kept system (diagonal of `T`).
    pub fn eigenvalues(&self) -> Vec<C64> {
        (0..self.T.nrows()).map(|i| self.T[(i, i)]).collect()
    }

    /// The roots that are not asymptotically stable ([`STABILITY_TOLERANCE`]).
    pub fn unstable_roots(&self) -> Vec<(f64, f64)> {
        let ev = self.eigenvalues();
        let big = ev.iter().map(|l| l.norm()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
        ev.iter().filter(|l| l.re >= -STABILITY_TOLERANCE * big).map(|l| (l.re, l.im)).collect()
    }

    /// `Uᴴ D⁻¹ X` for the kept rows of a real matrix `X` (`n × m`, explicit-system rows).
    pub fn project_rows(&self, x: &DMatrix<f64>) -> DMatrix<C64> {
        let xk = DMatrix::from_fn(self.kept.len(), x.ncols(), |i, j| C64::new(x[(self.kept[i], j)] / self.d[i], 0.0));
        self.U.adjoint() * xk
    }

    /// `Y D U` for the kept columns of a real matrix `Y` (`m × n`).
    pub fn project_columns(&self, y: &DMatrix<f64>) -> DMatrix<C64> {
        let yk = DMatrix::from_fn(y.nrows(), self.kept.len(), |i, j| C64::new(y[(i, self.kept[j])] * self.d[j], 0.0));
        yk * &self.U
    }

    /// `(s I − T)⁻¹ R` by back substitution (`R` in Schur coordinates); `None` at a root.
    pub fn resolvent(&self, s: C64, r: &DMatrix<C64>) -> Option<DMatrix<C64>> {
        let n = self.T.nrows();
        let mut x = r.clone();
        for c in 0..r.ncols() {
            for i in (0..n).rev() {
                let mut acc = x[(i, c)];
                for k in i + 1..n {
                    acc += self.T[(i, k)] * x[(k, c)];
                }
                let d = s - self.T[(i, i)];
                if d.norm() == 0.0 {
                    return None;
                }
                x[(i, c)] = acc / d;
            }
        }
        Some(x)
    }

    /// The Lyapunov equation `M_k P + P M_kᵀ + Q = 0` in Schur coordinates: given
    /// `Q̃ = Uᴴ Q U`, returns `X = Uᴴ P U` from `T X + X Tᴴ = −Q̃` (Bartels & Stewart,
    /// 1972, complex form: column by column from the last, each entry by back
    /// substitution; `n³` operations). The kept system must be stable.
    pub fn lyapunov(&self, q: &DMatrix<C64>) -> DMatrix<C64> {
        let n = self.T.nrows();
        assert!(q.nrows() == n && q.ncols() == n, "lyapunov: Q is {}x{}, T is {n}x{n}", q.nrows(), q.ncols());
        let t = &self.T;
        let mut x = DMatrix::<C64>::zeros(n, n);
        for j in (0..n).rev() {
            for i in (0..n).rev() {
                let mut s = -q[(i, j)];
                for k in i + 1..n {
                    s -= t[(i, k)] * x[(k, j)];
                }
                for k in j + 1..n {
                    s -= x[(i, k)] * t[(j, k)].conj();
                }
                x[(i, j)] = s / (t[(i, i)] + t[(j, j)].conj());
            }
        }
        x
    }
}

/// The most powers of two a balancing factor may have: `2^±100` (the ASE models here
/// need ~2^±30; the bound keeps the loop finite on pathological matrices).
const MAX_BALANCE_EXPONENT: i32 = 100;

/// Diagonal balancing factors `d` (powers of two) making the row and column norms of
/// `D⁻¹ M D` comparable (Parlett & Reinsch 1969, without permutations).
fn balance(m: &DMatrix<f64>) -> Vec<f64> {
    let n = m.nrows();
    let mut e = vec![0i32; n];
    let scale = |e: i32| 2f64.powi(e);
    for _ in 0..100 {
        let mut changed = false;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += (m[(j, i)] * scale(e[i] - e[j])).abs();
                    r += (m[(i, j)] * scale(e[j] - e[i])).abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let mut f = 0i32;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / 2.0 && e[i] + f < MAX_BALANCE_EXPONENT {
                cc *= 2.0;
                rr /= 2.0;
                f += 1;
            }
            while cc >= rr * 2.0 && e[i] + f > -MAX_BALANCE_EXPONENT {
                cc /= 2.0;
                rr *= 2.0;
                f -= 1;
            }
            if f != 0 && cc + rr < 0.95 * (c + r) {
                e[i] += f;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    e.iter().map(|&k| scale(k)).collect()
}

/// The eigenvalues of a real matrix: balanced, then nalgebra's real Schur form with the
/// [`SCHUR_DEFLATION`] retries and a bounded number of iterations (nalgebra's own
/// `complex_eigenvalues` iterates without bound, and stalls on some ASE matrices).
pub(crate) fn eigenvalues_of(m: &DMatrix<f64>) -> Result<Vec<C64>, ResponseError> {
    let n = m.nrows();
    if m.iter().any(|v| !v.is_finite()) {
        return Err(ResponseError::Schur { n });
    }
    let d = balance(m);
    let mb = DMatrix::from_fn(n, n, |i, j| m[(i, j)] * d[j] / d[i]);
    let schur = SCHUR_DEFLATION
        .iter()
        .find_map(|&eps| Schur::try_new(mb.clone(), eps, 1000 * n.max(1)))
        .ok_or(ResponseError::Schur { n })?;
    Ok(schur.complex_eigenvalues().iter().copied().collect())
}

/// `‖v‖₂` of a row of a real matrix.
pub(crate) fn row_norm(m: &DMatrix<f64>, i: usize) -> f64 {
    m.row(i).iter().map(|v| v * v).sum::<f64>().sqrt()
}
