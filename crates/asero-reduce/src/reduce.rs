//! The general reduction of Eqs. (16)–(18) and the constraint matrices of the three
//! methods (truncation, Eqs. 19–20, Eqs. 21–24).

use crate::error::ReduceError;
use asero_statespace::linalg::inverse;
use asero_statespace::{Block, ModeStates, Partition, StateSpace};
use faer::{Mat, Scale};
use serde::{Deserialize, Serialize};

/// How the eliminated states `x_e = {ξ_e, ξ̇_e}` are expressed through the retained ones.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Mode truncation: `x_e = 0` (`F = G = G_w = H = 0`).
    Truncation,
    /// Static residualization, Eqs. (19)–(20): the eliminated equations of motion without
    /// their `ξ̈_e`, `ξ̇_e` terms; `ξ̇_e = 0`.
    StaticResidualization,
    /// Dynamic residualization, Eqs. (21)–(24): `ξ̇_e` from the time derivative of the
    /// eliminated equations (neglecting `ξ̈_e`, `ξ⃛_r`, `ẇ`, `u̇`).
    DynamicResidualization,
}

impl Method {
    /// Whether the method needs `K̄_ee⁻¹` (every method but truncation).
    pub fn residualizes(self) -> bool {
        !matches!(self, Method::Truncation)
    }
}

/// Which structural modes to eliminate.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Selection {
    /// By index in the model (`ModeStates::model_index`).
    Indices(Vec<usize>),
    /// By mode name.
    Names(Vec<String>),
    /// The `n` retained modes of highest natural frequency. **Rule:** each mode `i` is
    /// ranked by `ω_i² = K̄_ii / M̄_ii`, the diagonal entries of the stiffness and mass of
    /// the system given (`K̄_ii ≤ 0`, a rigid-body mode, ranks as `ω = 0`); ties go to the
    /// higher model index. For normal modes (diagonal `M_s`, `K_s`) at `q = 0` this is the
    /// natural frequency; for coupled modes it is the Rayleigh quotient of the modal
    /// coordinate, not an eigenvalue of the coupled system, so the set is always a set of
    /// the model's own coordinates. [`crate::ReducedFamily`] ranks on the system at
    /// `q = 0` (structural `K_s`, `M_s`), so the set is the same at every flight condition;
    /// [`reduce`] ranks on the system it is given.
    Highest(usize),
}

/// What to reduce and how.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ReductionSpec {
    /// The method.
    pub method: Method,
    /// The modes to eliminate.
    pub eliminate: Selection,
}

/// The constraint matrices of Eq. (16), `x_e = F x_r + G u + G_w w + H ẋ_r`, each with
/// `2 n_e` rows (`ξ_e` over `ξ̇_e`) and `n_r`, `n_u`, `n_w`, `n_r` columns.
#[derive(Clone, Debug)]
pub struct Constraint {
    /// `F`, `2 n_e × n_r`.
    pub F: Mat<f64>,
    /// `G`, `2 n_e × n_u`.
    pub G: Mat<f64>,
    /// `G_w`, `2 n_e × n_w`.
    pub Gw: Mat<f64>,
    /// `H`, `2 n_e × n_r`.
    pub H: Mat<f64>,
}

/// The split `x = {x_r, x_e}` (Eq. 15) of a system for a set of eliminated modes.
#[derive(Clone, Debug)]
pub struct Split {
    /// Positions in `partition.modes` of the eliminated modes, in state order.
    pub eliminated: Vec<usize>,
    /// State indices of `x_e = {ξ_e, ξ̇_e}`.
    pub e: Vec<usize>,
    /// State indices of `x_r`, in state order.
    pub r: Vec<usize>,
}

impl Split {
    /// The split of `sys` for the modes with the given model indices (which must be
    /// retained modes of `sys`; see [`Selection::resolve`]).
    pub fn new(sys: &StateSpace, model_indices: &[usize]) -> Result<Split, ReduceError> {
        let modes = &sys.partition.modes;
        for &i in model_indices {
            if !modes.iter().any(|m| m.model_index == i) {
                return Err(ReduceError::IndexOutOfRange {
                    index: i,
                    present: modes.iter().map(|m| m.model_index).collect(),
                });
            }
        }
        let eliminated: Vec<usize> =
            (0..modes.len()).filter(|&p| model_indices.contains(&modes[p].model_index)).collect();
        if !modes.is_empty() && eliminated.len() == modes.len() {
            return Err(ReduceError::AllModesEliminated { n_modes: modes.len() });
        }
        let mut e: Vec<usize> = eliminated.iter().map(|&p| modes[p].displacement).collect();
        e.extend(eliminated.iter().map(|&p| modes[p].velocity));
        let r = (0..sys.n_states()).filter(|i| !e.contains(i)).collect();
        Ok(Split { eliminated, e, r })
    }

    /// Number of eliminated modes `n_e`.
    pub fn n_e(&self) -> usize {
        self.eliminated.len()
    }
}

fn sub(m: &Mat<f64>, rows: &[usize], cols: &[usize]) -> Mat<f64> {
    Mat::from_fn(rows.len(), cols.len(), |i, j| m[(rows[i], cols[j])])
}

fn rows_of(m: &Mat<f64>, rows: &[usize]) -> Mat<f64> {
    Mat::from_fn(rows.len(), m.ncols(), |i, j| m[(rows[i], j)])
}

fn stack(top: &Mat<f64>, bottom: &Mat<f64>) -> Mat<f64> {
    let n = top.nrows();
    Mat::from_fn(n + bottom.nrows(), top.ncols(), |i, j| if i < n { top[(i, j)] } else { bottom[(i - n, j)] })
}

fn is_zero(m: &Mat<f64>) -> bool {
    (0..m.nrows()).all(|i| (0..m.ncols()).all(|j| m[(i, j)] == 0.0))
}

impl Selection {
    /// The model indices of the modes to eliminate from `sys`, ascending and without
    /// repeats. Errors on unknown names, indices that are not retained modes of `sys`,
    /// and a selection of every mode.
    pub fn resolve(&self, sys: &StateSpace) -> Result<Vec<usize>, ReduceError> {
        let modes = &sys.partition.modes;
        let mut out: Vec<usize> = match self {
            Selection::Indices(ix) => {
                for &i in ix {
                    if !modes.iter().any(|m| m.model_index == i) {
                        return Err(ReduceError::IndexOutOfRange {
                            index: i,
                            present: modes.iter().map(|m| m.model_index).collect(),
                        });
                    }
                }
                ix.clone()
            }
            Selection::Names(names) => names
                .iter()
                .map(|n| {
                    modes.iter().find(|m| &m.name == n).map(|m| m.model_index).ok_or_else(|| ReduceError::UnknownMode {
                        name: n.clone(),
                        known: modes.iter().map(|m| m.name.clone()).collect(),
                    })
                })
                .collect::<Result<_, _>>()?,
            Selection::Highest(n) => {
                if *n >= modes.len() && !modes.is_empty() {
                    return Err(ReduceError::AllModesEliminated { n_modes: modes.len() });
                }
                let mut ranked: Vec<(f64, usize)> = modes
                    .iter()
                    .map(|m| {
                        let k = -sys.A[(m.velocity, m.displacement)];
                        let mass = sys.Z[(m.velocity, m.velocity)];
                        let w2 = if k > 0.0 && mass > 0.0 { k / mass } else { 0.0 };
                        (w2, m.model_index)
                    })
                    .collect();
                ranked.sort_by(|a, b| b.0.total_cmp(&a.0).then(b.1.cmp(&a.1)));
                ranked.iter().take(*n).map(|r| r.1).collect()
            }
        };
        out.sort_unstable();
        out.dedup();
        if !modes.is_empty() && out.len() == modes.len() {
            return Err(ReduceError::AllModesEliminated { n_modes: modes.len() });
        }
        Ok(out)
    }
}

/// The blocks of the full system read off its matrices (module docs of the crate):
/// `K̄_ee⁻¹` with the check for rigid-body modes.
fn stiffness_inverse(sys: &StateSpace, split: &Split) -> Result<Mat<f64>, ReduceError> {
    let ne = split.n_e();
    let (de, ve) = (&split.e[..ne], &split.e[ne..]);
    let kee = sub(&sys.A, ve, de) * Scale(-1.0);
    inverse(&kee).ok_or_else(|| {
        let disp: Vec<usize> = sys.partition.modes.iter().map(|m| m.displacement).collect();
        let kmax = (0..ne)
            .flat_map(|i| disp.iter().map(move |&j| (i, j)))
            .map(|(i, j)| sys.A[(ve[i], j)].abs())
            .fold(0.0, f64::max);
        let rigid: Vec<String> = (0..ne)
            .filter(|&i| disp.iter().all(|&j| sys.A[(ve[i], j)].abs() <= 1e-12 * kmax.max(f64::MIN_POSITIVE)))
            .map(|i| sys.partition.modes[split.eliminated[i]].name.clone())
            .collect();
        if rigid.is_empty() {
            let modes = split.eliminated.iter().map(|&p| sys.partition.modes[p].name.clone()).collect();
            ReduceError::SingularStiffness { modes, q: sys.flight.q }
        } else {
            ReduceError::RigidBodyModes { modes: rigid, q: sys.flight.q }
        }
    })
}

/// The constraint matrices of `method` for the split `split` of the full system `sys`
/// (Eqs. 19–20 and 21–24, read off the assembled matrices as described in the crate docs).
pub fn constraint(sys: &StateSpace, split: &Split, method: Method) -> Result<Constraint, ReduceError> {
    let ne = split.n_e();
    let (nr, nu, nw) = (split.r.len(), sys.B.ncols(), sys.Bw.ncols());
    let zero = Constraint {
        F: Mat::zeros(2 * ne, nr),
        G: Mat::zeros(2 * ne, nu),
        Gw: Mat::zeros(2 * ne, nw),
        H: Mat::zeros(2 * ne, nr),
    };
    if method == Method::Truncation || ne == 0 {
        return Ok(zero);
    }
    if !sys.partition.eliminated.is_empty() {
        return Err(ReduceError::AlreadyReduced { eliminated: sys.partition.eliminated.clone() });
    }
    let kinv = stiffness_inverse(sys, split)?;
    let ve = &split.e[ne..];
    let r = &split.r;
    // Columns of x_r that are retained velocities ξ̇_r.
    let vel: Vec<usize> = sys.partition.modes.iter().map(|m| m.velocity).collect();
    let is_vel_r: Vec<bool> = r.iter().map(|i| vel.contains(i)).collect();
    // Top rows (Eq. 19): K̄_ee ξ_e = F_1 x_r − F̄_w,e w − M̄_er ξ̈_r (− B̄_ee ξ̇_e).
    let F1 = sub(&sys.A, ve, r); // [−K̄_er −B̄_er −D̄_e −F̄_c,e −F̄_g,e]
    let Gw1 = rows_of(&sys.Bw, ve); // −F̄_w,e
    let H1 = Mat::from_fn(ne, nr, |i, j| if is_vel_r[j] { -sys.Z[(ve[i], r[j])] } else { 0.0 }); // −[0 M̄_er 0 0 0]
    if method == Method::StaticResidualization {
        return Ok(Constraint {
            F: stack(&(&kinv * &F1), &Mat::zeros(ne, nr)),
            G: Mat::zeros(2 * ne, nu),
            Gw: stack(&(&kinv * &Gw1), &Mat::zeros(ne, nw)),
            H: stack(&(&kinv * &H1), &Mat::zeros(ne, nr)),
        });
    }
    // Dynamic (Eqs. 21–24). o = the non-structural states {x_a, x_c, x_g}; their rows of
    // Eq. (9) are ẋ_o = A_o· x + B_o u + B_w,o w (Z is an identity there).
    let disp: Vec<usize> = sys.partition.modes.iter().map(|m| m.displacement).collect();
    let o: Vec<usize> = (0..sys.n_states()).filter(|i| !disp.contains(i) && !vel.contains(i)).collect();
    let Aeo = sub(&sys.A, ve, &o); // −[D̄_e F̄_c,e F̄_g,e]
    let X22 = sub(&sys.A, ve, &split.e[..ne]) * Scale(-1.0) - &Aeo * sub(&sys.A, &o, ve); // K̄_ee + D̄_e E_s,e
    let x22inv = inverse(&X22).ok_or(ReduceError::SingularX22 { q: sys.flight.q })?;
    // F_2 = [0  −(K̄_er + D̄_e E_s,r)  −D̄_e R̄  −(D̄_e E_c C_c1 + F̄_c,e A_c)  −(D̄_e E_g C_g1 + F̄_g,e A_g)]:
    // the derivative of F_1 x_r with ẋ_o from its own rows; −K̄_er ξ̇_r lands in the ξ̇_r columns.
    let mut F2 = &Aeo * sub(&sys.A, &o, r);
    let pos = |state: usize| r.iter().position(|&x| x == state);
    for m in &sys.partition.modes {
        if let (Some(jd), Some(jv)) = (pos(m.displacement), pos(m.velocity)) {
            for i in 0..ne {
                F2[(i, jv)] += sys.A[(ve[i], r[jd])];
            }
        }
    }
    let G2 = &Aeo * rows_of(&sys.B, &o); // −F̄_c,e B_c
    let Gw2 = &Aeo * rows_of(&sys.Bw, &o); // −F̄_g,e B_g − D̄_e E_g D_g1 / V (kept)
    let H2 = Mat::from_fn(ne, nr, |i, j| if is_vel_r[j] { sys.A[(ve[i], r[j])] } else { 0.0 }); // −[0 B̄_er 0 0 0]
    // X⁻¹ in block form: bottom = X22⁻¹ rhs₂, top = K̄_ee⁻¹ (rhs₁ − B̄_ee bottom).
    let Bee = sub(&sys.A, ve, ve) * Scale(-1.0);
    let solve = |top: &Mat<f64>, bottom: &Mat<f64>| {
        let b = &x22inv * bottom;
        let t = &kinv * (top - &Bee * &b);
        stack(&t, &b)
    };
    Ok(Constraint { F: solve(&F1, &F2), G: solve(&Mat::zeros(ne, nu), &G2), Gw: solve(&Gw1, &Gw2), H: solve(&H1, &H2) })
}

/// The reduction of Eqs. (17)–(18) of `sys` for the split `split` and any constraint
/// `x_e = F x_r + G u + G_w w + H ẋ_r` (Eq. 16): the one code path of every method.
///
/// `Z̃ = Z_rr − A_re H`, `Ã = A_rr + A_re F`, `B̃ = B_r + A_re G`, `B̃_w = B_w,r + A_re G_w`,
/// `C̃ = C_r + C_e (F + H Z̃⁻¹ Ã)`, `D̃ = D + C_e (G + H Z̃⁻¹ B̃)`,
/// `D̃_w = D_w + C_e (G_w + H Z̃⁻¹ B̃_w)`. The `Z_re ẋ_e` term of the retained rows is
/// neglected (as in the paper); `B_e = 0` is not needed (any `B_e` is dropped).
pub fn reduce_with(sys: &StateSpace, split: &Split, c: &Constraint) -> Result<StateSpace, ReduceError> {
    let ne = split.n_e();
    let r = &split.r;
    let e = &split.e;
    let (nr, nu, nw) = (r.len(), sys.B.ncols(), sys.Bw.ncols());
    for (which, m, cols) in [("F", &c.F, nr), ("G", &c.G, nu), ("G_w", &c.Gw, nw), ("H", &c.H, nr)] {
        if m.nrows() != 2 * ne || m.ncols() != cols {
            return Err(ReduceError::ConstraintShape {
                which,
                rows: 2 * ne,
                cols,
                found_rows: m.nrows(),
                found_cols: m.ncols(),
            });
        }
    }
    if ne == 0 {
        return Ok(sys.clone());
    }
    let Are = sub(&sys.A, r, e);
    let Ce = sub(&sys.C, &(0..sys.C.nrows()).collect::<Vec<_>>(), e);
    let Zt = sub(&sys.Z, r, r) - &Are * &c.H;
    let At = sub(&sys.A, r, r) + &Are * &c.F;
    let Bt = rows_of(&sys.B, r) + &Are * &c.G;
    let Bwt = rows_of(&sys.Bw, r) + &Are * &c.Gw;
    let Cr = sub(&sys.C, &(0..sys.C.nrows()).collect::<Vec<_>>(), r);
    let (Ct, Dt, Dwt) = if is_zero(&c.H) {
        (&Cr + &Ce * &c.F, &sys.D + &Ce * &c.G, &sys.Dw + &Ce * &c.Gw)
    } else {
        let zinv = inverse(&Zt).ok_or(ReduceError::SingularReducedMass { q: sys.flight.q })?;
        let hz = &c.H * &zinv;
        (&Cr + &Ce * (&c.F + &hz * &At), &sys.D + &Ce * (&c.G + &hz * &Bt), &sys.Dw + &Ce * (&c.Gw + &hz * &Bwt))
    };
    let partition = reduced_partition(&sys.partition, split);
    Ok(StateSpace { Z: Zt, A: At, B: Bt, Bw: Bwt, C: Ct, D: Dt, Dw: Dwt, partition, ..sys.clone() })
}

/// The partition of the reduced system: blocks shortened and renumbered, retained modes
/// renumbered, eliminated names appended.
fn reduced_partition(p: &Partition, split: &Split) -> Partition {
    let new_index = |old: usize| split.r.iter().position(|&x| x == old).expect("retained state");
    let mut start = 0;
    let blocks = p
        .blocks
        .iter()
        .map(|b| {
            let len = (b.start..b.start + b.len).filter(|i| !split.e.contains(i)).count();
            let nb = Block { kind: b.kind, start, len };
            start += len;
            nb
        })
        .collect();
    let modes = p
        .modes
        .iter()
        .enumerate()
        .filter(|(k, _)| !split.eliminated.contains(k))
        .map(|(_, m)| ModeStates {
            name: m.name.clone(),
            model_index: m.model_index,
            displacement: new_index(m.displacement),
            velocity: new_index(m.velocity),
        })
        .collect();
    let mut eliminated = p.eliminated.clone();
    eliminated.extend(split.eliminated.iter().map(|&k| p.modes[k].name.clone()));
    Partition { blocks, modes, eliminated }
}

/// Reduces `sys` by eliminating the modes with the given model indices with `method`.
pub fn reduce_modes(sys: &StateSpace, model_indices: &[usize], method: Method) -> Result<StateSpace, ReduceError> {
    let split = Split::new(sys, model_indices)?;
    let c = constraint(sys, &split, method)?;
    reduce_with(sys, &split, &c)
}

/// Reduces `sys` as `spec` says (the selection is resolved on `sys` itself, see
/// [`Selection::Highest`]).
pub fn reduce(sys: &StateSpace, spec: &ReductionSpec) -> Result<StateSpace, ReduceError> {
    let ix = spec.eliminate.resolve(sys)?;
    reduce_modes(sys, &ix, spec.method)
}
