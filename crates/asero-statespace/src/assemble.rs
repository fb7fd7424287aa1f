//! Assembly of the full-size ASE model, Eqs. (4)–(12).
//!
//! **The one place where the sign of `Q` changes.** The model file and the fit use the
//! force convention (`+q Q ξ`, Nastran); the paper's equations use `Q_paper = −Q_file`.
//! [`Assembler::new`] negates `A0`, `A1`, `A2` and `D` once (so `D_paper E = −D_file E`)
//! and everything after follows the paper literally.
//!
//! **Gust convention.** Gust columns are per unit gust angle `w_g/V` (the model file's
//! rule, the paper's Eq. 1), so the `1/V` appears in `K̄_g = (q/V) A_g0`,
//! `B̄_g = (q b/V²) A_g1` and in the lag-state gust term `(1/V) E_g ẇ_g`. The paper's
//! printed Eq. (5) omits it; the frequency-response identity test decides.

use crate::error::StateSpaceError;
use crate::filters::{Realization, actuator, gust_filter};
use crate::flight::FlightCondition;
use crate::linalg::{from_rows, inverse, put};
use crate::system::{BlockKind, GustForm, Loop, Partition, StateSpace};
use asero_model::{Model, SensorKind};
use asero_rfa::RationalApproximation;
use faer::{Mat, Scale};

/// The flight-condition-independent data of Eqs. (4)–(12), prepared once from a model and
/// a fit; [`Assembler::assemble`] builds the matrices at one flight condition (cheap:
/// scalings and block copies), so sweeps over `q` reuse everything here.
#[derive(Clone, Debug)]
pub struct Assembler {
    b: f64,
    ns: usize,
    mode_names: Vec<(usize, String)>,
    Ms: Mat<f64>,
    Bs: Mat<f64>,
    Ks: Mat<f64>,
    /// `M_c` for the actuated controls.
    Mc: Mat<f64>,
    /// Paper-sign coefficients, split by column group (structure, actuated controls,
    /// every gust column).
    As: [Mat<f64>; 3],
    Ac: [Mat<f64>; 3],
    Ag: [Mat<f64>; 2],
    /// Paper-sign `D`.
    Dp: Mat<f64>,
    Es: Mat<f64>,
    Ec: Mat<f64>,
    /// `E` of every gust column.
    Eg: Mat<f64>,
    R: Vec<f64>,
    actuators: Vec<Realization>,
    /// Every gust column: name and shaping filter (none: not an input of the
    /// [`GustInput::Filters`] form).
    gusts: Vec<(String, Option<asero_model::GustFilter>)>,
    sensors: Vec<(String, SensorKind, Mat<f64>)>,
    inputs: Vec<String>,
    k_max: f64,
}

/// How the gusts enter an assembled system (`docs/statespace-format.md`, "Gust inputs").
/// Every form uses the same gust columns of the fit: the gust velocity `w_g` enters
/// through `K̄_g = (q/V) A_g0`, its rate `ẇ_g` through `B̄_g = (q b/V²) A_g1` and the
/// lag-state term `(1/V) E_g ẇ_g` (Eqs. 4–5, 10).
#[derive(Clone, Debug, Default)]
pub enum GustInput {
    /// The default: each gust with a shaping filter (Eq. 8) is driven by unit-intensity
    /// white noise `w`; the filter states are `x_g`, `w_g = C_g0 x_g`,
    /// `ẇ_g = C_g1 x_g + D_g1 w`. Gusts without a filter are not inputs. For continuous
    /// turbulence (RMS, PSD).
    #[default]
    Filters,
    /// The gust velocity and its rate are the inputs, two per gust column of `Q` (filter
    /// or not): `w = {w_g,1, ẇ_g,1, w_g,2, ẇ_g,2, …}`; no gust states. For a gust history
    /// given in time (a discrete gust, a measured record). Columns of `B_w` are named
    /// `<gust>.w_g` and `<gust>.w_g_dot`.
    Velocity,
    /// Given realizations of `w_g` as gust states, `(gust column, realization)`: the
    /// realization's states join `x_g` and its input (if any) is a column of `w`. A
    /// deterministic gust is a realization without input (a signal generator, e.g. the
    /// 1-cos gust of `asero-response`) started from its initial state; gust columns not
    /// listed are not inputs.
    Realizations(Vec<(usize, Realization)>),
}

/// The gust part of Eq. (10) for one [`GustInput`]: states `x_g` (`ẋ_g = A x_g + B w`),
/// and the gust velocity and rate of the used gust columns,
/// `w_g = C0 x_g + D0 w`, `ẇ_g = C1 x_g + D1 w`.
struct GustPart {
    cols: Vec<usize>,
    A: Mat<f64>,
    B: Mat<f64>,
    C0: Mat<f64>,
    C1: Mat<f64>,
    D0: Mat<f64>,
    D1: Mat<f64>,
    names: Vec<String>,
    form: GustForm,
}

fn columns(m: &Mat<f64>, cols: &[usize]) -> Mat<f64> {
    Mat::from_fn(m.nrows(), cols.len(), |i, j| m[(i, cols[j])])
}

fn block_diag(parts: &[&Mat<f64>]) -> Mat<f64> {
    let (r, c) = parts.iter().fold((0, 0), |(r, c), p| (r + p.nrows(), c + p.ncols()));
    let mut out = Mat::zeros(r, c);
    let (mut i, mut j) = (0, 0);
    for p in parts {
        put(&mut out, i, j, p);
        i += p.nrows();
        j += p.ncols();
    }
    out
}

/// The combined control or gust system: `A = blkdiag(A_i)`, `B = blkdiag(B_i)`,
/// `C_k = blkdiag(C_k,i)`, `D1 = diag(D1_i)`.
struct Combined {
    A: Mat<f64>,
    B: Mat<f64>,
    C0: Mat<f64>,
    C1: Mat<f64>,
    C2: Mat<f64>,
    D1: Mat<f64>,
}

fn combine(rs: &[Realization]) -> Combined {
    let pick = |f: fn(&Realization) -> &Mat<f64>| block_diag(&rs.iter().map(f).collect::<Vec<_>>());
    Combined {
        A: pick(|r| &r.A),
        B: pick(|r| &r.B),
        C0: pick(|r| &r.C0),
        C1: pick(|r| &r.C1),
        C2: pick(|r| &r.C2),
        D1: Mat::from_fn(rs.len(), rs.len(), |i, j| if i == j { rs[i].D1 } else { 0.0 }),
    }
}

impl Assembler {
    /// Prepares the assembly of `model` with the aerodynamic fit `fit`. Checks that the
    /// fit belongs to the model (sizes and `k` list) and that gust columns have `A2 = 0`.
    pub fn new(model: &Model, fit: &RationalApproximation) -> Result<Assembler, StateSpaceError> {
        model.validate()?;
        let (ns, nc, ng) = (model.n_modes(), model.n_controls(), model.n_gusts());
        if (fit.n_modes, fit.n_controls, fit.n_gusts) != (ns, nc, ng) {
            return Err(StateSpaceError::FitMismatch {
                what: format!(
                    "fit has {} modes, {} controls, {} gusts; the model has {ns}, {nc}, {ng}",
                    fit.n_modes, fit.n_controls, fit.n_gusts
                ),
            });
        }
        let k = model.k_values();
        let same_k =
            fit.k.len() == k.len() && fit.k.iter().zip(&k).all(|(a, b)| (a - b).abs() <= 1e-12 * b.abs().max(1.0));
        if !same_k {
            return Err(StateSpaceError::FitMismatch {
                what: format!("fit k list {:?} differs from the model's {:?}", fit.k, k),
            });
        }
        let nq = ns + nc + ng;
        let na = fit.aero_states();
        let shape_ok = [&fit.A0, &fit.A1, &fit.A2].iter().all(|m| m.len() == ns && m.iter().all(|r| r.len() == nq))
            && fit.D.len() == ns
            && fit.D.iter().all(|r| r.len() == na)
            && fit.E.len() == na
            && fit.E.iter().all(|r| r.len() == nq);
        if !shape_ok {
            return Err(StateSpaceError::FitMismatch { what: "coefficient matrices have inconsistent sizes".into() });
        }
        let coefficients = [("A0", &fit.A0), ("A1", &fit.A1), ("A2", &fit.A2), ("D", &fit.D), ("E", &fit.E)];
        for (name, m) in coefficients {
            let bad = m.iter().enumerate().find_map(|(i, row)| {
                row.iter()
                    .position(|x| !(x.is_finite() && x.abs() <= asero_model::field::MAX_MAGNITUDE))
                    .map(|j| (i, j))
            });
            if let Some((i, j)) = bad {
                return Err(StateSpaceError::FitMismatch {
                    what: format!(
                        "coefficient {name}[{i}][{j}] = {} is not finite or beyond 1e100 (the assembly would overflow)",
                        m[i][j]
                    ),
                });
            }
        }
        if let Some(&r) = fit.R.iter().find(|r| !(r.is_finite() && **r < 0.0)) {
            return Err(StateSpaceError::FitMismatch { what: format!("lag root R = {r} is not negative") });
        }
        if let Some(&r) = fit.R.iter().find(|r| r.abs() > asero_model::field::MAX_MAGNITUDE) {
            return Err(StateSpaceError::FitMismatch {
                what: format!(
                    "lag root R = {} is beyond -1e100 (the assembly would overflow)",
                    asero_model::field::number(r)
                ),
            });
        }
        for i in 0..ns {
            for j in ns + nc..nq {
                if fit.A2[i][j] != 0.0 {
                    return Err(StateSpaceError::GustApparentMass { row: i, col: j, value: fit.A2[i][j] });
                }
            }
        }
        // Paper sign: Q_paper = −Q_file.
        let neg = |rows: &Vec<Vec<f64>>, c: usize| from_rows(rows, rows.len(), c) * Scale(-1.0);
        let (a0, a1, a2) = (neg(&fit.A0, nq), neg(&fit.A1, nq), neg(&fit.A2, nq));
        let e = from_rows(&fit.E, na, nq);
        let structure: Vec<usize> = (0..ns).collect();
        let controls: Vec<usize> = (0..nc).filter(|&j| model.controls[j].actuator.is_some()).collect();
        let ccols: Vec<usize> = controls.iter().map(|j| ns + j).collect();
        let gcols: Vec<usize> = (0..ng).map(|j| ns + nc + j).collect();
        let mc_all = from_rows(&model.control_mass_coupling(), ns, nc);
        let sensors =
            model.sensors.iter().map(|s| (s.name.clone(), s.kind, Mat::from_fn(1, ns, |_, j| s.modal[j]))).collect();
        Ok(Assembler {
            b: model.semichord,
            ns,
            mode_names: model.modes.iter().cloned().enumerate().collect(),
            Ms: from_rows(&model.mass, ns, ns),
            Bs: from_rows(&model.damping_or_zero(), ns, ns),
            Ks: from_rows(&model.stiffness, ns, ns),
            Mc: columns(&mc_all, &controls),
            As: [columns(&a0, &structure), columns(&a1, &structure), columns(&a2, &structure)],
            Ac: [columns(&a0, &ccols), columns(&a1, &ccols), columns(&a2, &ccols)],
            Ag: [columns(&a0, &gcols), columns(&a1, &gcols)],
            Dp: neg(&fit.D, na),
            Es: columns(&e, &structure),
            Ec: columns(&e, &ccols),
            Eg: columns(&e, &gcols),
            R: fit.R.clone(),
            actuators: controls.iter().map(|&j| actuator(model.controls[j].actuator.as_ref().unwrap())).collect(),
            gusts: model.gusts.iter().map(|g| (g.name.clone(), g.filter.clone())).collect(),
            sensors,
            inputs: controls.iter().map(|&j| model.controls[j].name.clone()).collect(),
            k_max: model.k_max(),
        })
    }

    /// The reference semichord `b`.
    pub fn semichord(&self) -> f64 {
        self.b
    }

    /// The largest tabulated reduced frequency of the fit: the fit is data-backed only
    /// for `k ≤ k_max`.
    pub fn k_max(&self) -> f64 {
        self.k_max
    }

    /// Number of aerodynamic (lag) states `n_a` of the fit (`n_L` for the minimum-state
    /// method).
    pub fn aero_states(&self) -> usize {
        self.R.len()
    }

    /// Names of the inputs: the actuated control surfaces (`u`) and the filtered gusts
    /// (`w` of the default [`GustInput::Filters`]). Surfaces without an actuator are
    /// locked and gusts without a filter are not inputs (see `docs/model-format.md`).
    pub fn inputs(&self) -> (&[String], Vec<String>) {
        let filtered = self.gusts.iter().filter(|g| g.1.is_some()).map(|g| g.0.clone()).collect();
        (&self.inputs, filtered)
    }

    /// Names of every gust column of the model, filtered or not (the columns that
    /// [`GustInput::Velocity`] and [`GustInput::Realizations`] index).
    pub fn gust_columns(&self) -> Vec<String> {
        self.gusts.iter().map(|g| g.0.clone()).collect()
    }

    /// The gust part of Eq. (10) at speed `v` for `input`.
    fn gust_part(&self, input: &GustInput, v: f64) -> Result<GustPart, StateSpaceError> {
        let (cols, rs, form): (Vec<usize>, Vec<Realization>, GustForm) = match input {
            GustInput::Filters => {
                let cols: Vec<usize> = (0..self.gusts.len()).filter(|&j| self.gusts[j].1.is_some()).collect();
                let rs = cols.iter().map(|&j| gust_filter(self.gusts[j].1.as_ref().unwrap(), v)).collect();
                (cols, rs, GustForm::Noise)
            }
            GustInput::Velocity => {
                let ng = self.gusts.len();
                let pick = |off: usize| Mat::from_fn(ng, 2 * ng, |i, j| if j == 2 * i + off { 1.0 } else { 0.0 });
                let names = self.gusts.iter().flat_map(|g| [format!("{}.w_g", g.0), format!("{}.w_g_dot", g.0)]);
                return Ok(GustPart {
                    cols: (0..ng).collect(),
                    A: Mat::zeros(0, 0),
                    B: Mat::zeros(0, 2 * ng),
                    C0: Mat::zeros(ng, 0),
                    C1: Mat::zeros(ng, 0),
                    D0: pick(0),
                    D1: pick(1),
                    names: names.collect(),
                    form: GustForm::Velocity,
                });
            }
            GustInput::Realizations(given) => {
                let mut cols = Vec::with_capacity(given.len());
                for (j, r) in given {
                    let n = r.order();
                    let shapes_ok = *j < self.gusts.len()
                        && !cols.contains(j)
                        && r.A.ncols() == n
                        && r.B.nrows() == n
                        && r.B.ncols() == 1
                        && r.C0.nrows() == 1
                        && r.C0.ncols() == n
                        && r.C1.nrows() == 1
                        && r.C1.ncols() == n;
                    if !shapes_ok {
                        return Err(StateSpaceError::GustRealization {
                            what: format!(
                                "gust column {j} (the model has {}; each once) with a realization of {} states: A must be n x n, B n x 1, C0 and C1 1 x n",
                                self.gusts.len(),
                                n
                            ),
                        });
                    }
                    cols.push(*j);
                }
                (cols, given.iter().map(|g| g.1.clone()).collect(), GustForm::Given)
            }
        };
        let c = combine(&rs);
        let m = cols.len();
        Ok(GustPart {
            names: cols.iter().map(|&j| self.gusts[j].0.clone()).collect(),
            cols,
            A: c.A,
            B: c.B,
            C0: c.C0,
            C1: c.C1,
            D0: Mat::zeros(m, m),
            D1: c.D1,
            form,
        })
    }

    /// The open-loop system at one flight condition, Eqs. (5)–(12), with the gusts
    /// through their shaping filters ([`GustInput::Filters`]).
    pub fn assemble(&self, flight: FlightCondition) -> Result<StateSpace, StateSpaceError> {
        self.assemble_with(flight, &GustInput::Filters)
    }

    /// The open-loop system at one flight condition, Eqs. (5)–(12), with the gusts
    /// entering as `gust` says.
    pub fn assemble_with(&self, flight: FlightCondition, gust: &GustInput) -> Result<StateSpace, StateSpaceError> {
        let (q, v, b, ns) = (flight.q, flight.velocity, self.b, self.ns);
        let qb_v = q * b / v;
        let qb2_v2 = q * b * b / (v * v);
        // Eq. (5)
        let Mbar = &self.Ms + &self.As[2] * Scale(qb2_v2);
        let Bbar = &self.Bs + &self.As[1] * Scale(qb_v);
        let Kbar = &self.Ks + &self.As[0] * Scale(q);
        let Kc = &self.Ac[0] * Scale(q);
        let Bc = &self.Ac[1] * Scale(qb_v);
        let Mcbar = &self.Mc + &self.Ac[2] * Scale(qb2_v2);
        let gst = self.gust_part(gust, v)?;
        let Kg = columns(&self.Ag[0], &gst.cols) * Scale(q / v);
        let Bg = columns(&self.Ag[1], &gst.cols) * Scale(q * b / (v * v));
        let Eg = columns(&self.Eg, &gst.cols);
        let Dbar = &self.Dp * Scale(q);
        let na = self.R.len();
        let Rbar = Mat::from_fn(na, na, |i, j| if i == j { self.R[i] * v / b } else { 0.0 });
        // Eqs. (6), (8)
        let ctl = combine(&self.actuators);
        // Eq. (10)
        let Fc = &Kc * &ctl.C0 + &Bc * &ctl.C1 + &Mcbar * &ctl.C2;
        let Fg = &Kg * &gst.C0 + &Bg * &gst.C1;
        let Fw = &Kg * &gst.D0 + &Bg * &gst.D1;
        let (nx, nc, ng) = (ctl.A.nrows(), ctl.B.ncols(), gst.B.ncols());
        let nxg = gst.A.nrows();
        let partition = Partition::standard(&self.mode_names, na, nx, nxg);
        let n = partition.n_states();
        let at = |k: BlockKind| partition.block(k).start;
        let (ix, iv, ia, ic, ig) =
            (at(BlockKind::Xi), at(BlockKind::XiDot), at(BlockKind::Aero), at(BlockKind::Control), at(BlockKind::Gust));
        let mut Z = Mat::<f64>::identity(n, n);
        put(&mut Z, iv, iv, &Mbar);
        let mut A = Mat::<f64>::zeros(n, n);
        put(&mut A, ix, iv, &Mat::identity(ns, ns));
        let row2 = [(ix, &Kbar), (iv, &Bbar), (ia, &Dbar), (ic, &Fc), (ig, &Fg)];
        for (col, m) in row2 {
            put(&mut A, iv, col, &(m * Scale(-1.0)));
        }
        put(&mut A, ia, iv, &self.Es);
        put(&mut A, ia, ia, &Rbar);
        put(&mut A, ia, ic, &(&self.Ec * &ctl.C1));
        put(&mut A, ia, ig, &(&Eg * &gst.C1 * Scale(1.0 / v)));
        put(&mut A, ic, ic, &ctl.A);
        put(&mut A, ig, ig, &gst.A);
        let mut B = Mat::<f64>::zeros(n, nc);
        put(&mut B, ic, 0, &ctl.B);
        let mut Bw = Mat::<f64>::zeros(n, ng);
        put(&mut Bw, iv, 0, &(&Fw * Scale(-1.0)));
        put(&mut Bw, ia, 0, &(&Eg * &gst.D1 * Scale(1.0 / v)));
        put(&mut Bw, ig, 0, &gst.B);
        // Eqs. (11)–(12)
        let ny = self.sensors.len();
        let mut C = Mat::<f64>::zeros(ny, n);
        let mut Dw = Mat::<f64>::zeros(ny, ng);
        let mut minv: Option<Mat<f64>> = None;
        for (r, (name, kind, phi)) in self.sensors.iter().enumerate() {
            match kind {
                SensorKind::AngularVelocity => put(&mut C, r, iv, phi),
                SensorKind::Acceleration => {
                    if minv.is_none() {
                        minv = Some(
                            inverse(&Mbar).ok_or_else(|| StateSpaceError::SingularMass { sensor: name.clone(), q })?,
                        );
                    }
                    let pm = phi * minv.as_ref().unwrap();
                    // φ ξ̈ = φ M̄⁻¹ (row 2 of A x + B_w w)
                    let row = A.as_ref().submatrix(iv, 0, ns, n).to_owned();
                    put(&mut C, r, 0, &(&pm * &row));
                    let bw = Bw.as_ref().submatrix(iv, 0, ns, ng).to_owned();
                    put(&mut Dw, r, 0, &(&pm * &bw));
                }
            }
        }
        let system = StateSpace {
            Z,
            A,
            B,
            Bw,
            C,
            D: Mat::zeros(ny, nc),
            Dw,
            partition,
            inputs: self.inputs.clone(),
            gust_inputs: gst.names,
            gust_form: gst.form,
            outputs: self.sensors.iter().map(|s| s.0.clone()).collect(),
            flight,
            loop_: Loop::Open,
        };
        system.check_finite()?;
        Ok(system)
    }
}

/// Assembles the open-loop system of `model` with `fit` at `flight` (Eqs. 4–12); for
/// many flight conditions, build an [`Assembler`] once.
pub fn assemble(
    model: &Model,
    fit: &RationalApproximation,
    flight: FlightCondition,
) -> Result<StateSpace, StateSpaceError> {
    Assembler::new(model, fit)?.assemble(flight)
}
