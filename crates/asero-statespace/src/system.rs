//! The state-space system type shared by full and reduced models, its partition, the
//! closed loop (Eqs. 13–14 and 25) and the frequency response.

use crate::error::StateSpaceError;
use crate::flight::FlightCondition;
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};
use serde::{Deserialize, Serialize};

/// The kind of a block of the state vector `x = {ξ, ξ̇, x_a, x_c, x_g}` (Eq. 9).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BlockKind {
    /// Structural displacements `ξ_s`.
    Xi,
    /// Structural velocities `ξ̇_s`.
    XiDot,
    /// Aerodynamic lag states `x_a`.
    Aero,
    /// Control-system (actuator) states `x_c`.
    Control,
    /// Gust-filter states `x_g`.
    Gust,
}

impl BlockKind {
    /// The block's name in files: `xi`, `xi_dot`, `x_a`, `x_c`, `x_g`.
    pub fn name(self) -> &'static str {
        match self {
            BlockKind::Xi => "xi",
            BlockKind::XiDot => "xi_dot",
            BlockKind::Aero => "x_a",
            BlockKind::Control => "x_c",
            BlockKind::Gust => "x_g",
        }
    }
}

/// A contiguous block of the state vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Block {
    /// What the block holds.
    pub kind: BlockKind,
    /// Index of its first state.
    pub start: usize,
    /// Number of states.
    pub len: usize,
}

/// Where a structural mode lives in the state vector.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ModeStates {
    /// The mode's name (from the model).
    pub name: String,
    /// Index of the mode in the model (`0..n_s`).
    pub model_index: usize,
    /// State index of its displacement `ξ_i`.
    pub displacement: usize,
    /// State index of its velocity `ξ̇_i`.
    pub velocity: usize,
}

/// The partition of the state vector: blocks in order, retained structural modes, and
/// the modes a reduction eliminated (empty for a full model).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Partition {
    /// The blocks `ξ, ξ̇, x_a, x_c, x_g` in state order (empty blocks included, `len = 0`).
    pub blocks: Vec<Block>,
    /// The structural modes kept in the state vector, in state order.
    pub modes: Vec<ModeStates>,
    /// Names of the modes removed by a reduction.
    pub eliminated: Vec<String>,
}

impl Partition {
    /// The partition `{ξ, ξ̇, x_a, x_c, x_g}` with the given block sizes and mode names.
    pub fn standard(mode_names: &[(usize, String)], n_aero: usize, n_control: usize, n_gust: usize) -> Partition {
        let ns = mode_names.len();
        let sizes = [
            (BlockKind::Xi, ns),
            (BlockKind::XiDot, ns),
            (BlockKind::Aero, n_aero),
            (BlockKind::Control, n_control),
            (BlockKind::Gust, n_gust),
        ];
        let mut start = 0;
        let blocks = sizes
            .iter()
            .map(|&(kind, len)| {
                let b = Block { kind, start, len };
                start += len;
                b
            })
            .collect();
        let modes = mode_names
            .iter()
            .enumerate()
            .map(|(i, (model_index, name))| ModeStates {
                name: name.clone(),
                model_index: *model_index,
                displacement: i,
                velocity: ns + i,
            })
            .collect();
        Partition { blocks, modes, eliminated: Vec::new() }
    }

    /// The block of a kind.
    pub fn block(&self, kind: BlockKind) -> Block {
        *self.blocks.iter().find(|b| b.kind == kind).expect("every partition has all five blocks")
    }

    /// Total number of states.
    pub fn n_states(&self) -> usize {
        self.blocks.iter().map(|b| b.len).sum()
    }
}

/// What the gust input of an assembled system is ([`GustInput`] without the data); kept
/// in [`StateSpace::gust_form`] and in files (`gust_input`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GustForm {
    /// `w` is unit-intensity white noise through the shaping filters ([`crate::GustInput::Filters`]).
    #[default]
    Noise,
    /// `w` is `{w_g, ẇ_g}` per gust column ([`crate::GustInput::Velocity`]).
    Velocity,
    /// The gust states are given realizations ([`crate::GustInput::Realizations`]).
    Given,
}

/// Open or closed loop, with the gains used.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Loop {
    /// `u` is the control command input.
    Open,
    /// `u = G_c y + r`: `r` is the input; the gains `G_c` (`n_u × n_y`, row-major).
    Closed {
        /// `G_c`.
        gains: Vec<Vec<f64>>,
    },
}

/// An aeroservoelastic system in descriptor form (Eqs. 9–12, 17–18):
///
/// `Z ẋ = A x + B u + B_w w`,  `y = C x + D u + D_w w`.
///
/// `u` are the control commands (one per actuated surface), `w` unit white noise (one per
/// filtered gust), `y` the sensor outputs. Full and reduced models are this type;
/// `D = 0` for a full model.
#[derive(Clone, Debug)]
pub struct StateSpace {
    /// `Z`, `n × n`.
    pub Z: Mat<f64>,
    /// `A`, `n × n`.
    pub A: Mat<f64>,
    /// `B`, `n × n_u`.
    pub B: Mat<f64>,
    /// `B_w`, `n × n_w`.
    pub Bw: Mat<f64>,
    /// `C`, `n_y × n`.
    pub C: Mat<f64>,
    /// `D`, `n_y × n_u` (the feedthrough `D̃` of a reduced model).
    pub D: Mat<f64>,
    /// `D_w`, `n_y × n_w`.
    pub Dw: Mat<f64>,
    /// The state partition.
    pub partition: Partition,
    /// Names of the inputs `u` (actuated control surfaces).
    pub inputs: Vec<String>,
    /// Names of the gust inputs `w` (the filtered gusts' noise for the default
    /// [`GustForm::Noise`]; `<gust>.w_g`, `<gust>.w_g_dot` for [`GustForm::Velocity`]).
    pub gust_inputs: Vec<String>,
    /// What the gust inputs `w` are ([`crate::GustInput`]).
    pub gust_form: GustForm,
    /// Names of the outputs `y` (sensors).
    pub outputs: Vec<String>,
    /// The flight condition of the matrices.
    pub flight: FlightCondition,
    /// Open or closed loop.
    pub loop_: Loop,
}

/// Which input a frequency response starts from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Input {
    /// The control commands `u` (`B`, `D`).
    Control,
    /// The gust noise `w` (`B_w`, `D_w`).
    Gust,
}

/// Which output a frequency response ends at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    /// The sensors `y` (`C`, `D`).
    Sensors,
    /// The retained structural displacements `ξ`.
    Modes,
}

impl StateSpace {
    /// Number of states `n`.
    pub fn n_states(&self) -> usize {
        self.A.nrows()
    }

    /// The gain matrix `G_c` (`n_u × n_y`) from a flat list: `n_u` values when there is one
    /// output, otherwise `n_u · n_y` values row by row.
    pub fn gains_from_list(&self, values: &[f64]) -> Result<Mat<f64>, StateSpaceError> {
        let (nu, ny) = (self.inputs.len(), self.outputs.len());
        if values.len() != nu * ny {
            return Err(StateSpaceError::GainLength {
                expected: nu * ny,
                inputs: nu,
                outputs: ny,
                found: values.len(),
            });
        }
        if let Some((i, &v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(StateSpaceError::NonFiniteGain { index: i, value: v });
        }
        Ok(Mat::from_fn(nu, ny, |i, j| values[i * ny + j]))
    }

    /// The closed loop `u = G_c y + r` (Eq. 25, which is Eq. 14 when `D = 0`):
    ///
    /// `Ā = A + B G_c W C`, `B̄_w = B_w + B G_c W D_w`, `B̄ = B (I + G_c W D)`,
    /// `C̄ = W C`, `D̄ = W D`, `D̄_w = W D_w`, with `W = (I − D G_c)⁻¹`,
    ///
    /// where `r` is an external command added to `u`. Errors when `I − D G_c` is singular
    /// or `gains` has the wrong size or non-finite entries.
    pub fn closed_loop(&self, gains: &Mat<f64>) -> Result<StateSpace, StateSpaceError> {
        let (nu, ny) = (self.inputs.len(), self.outputs.len());
        if gains.nrows() != nu || gains.ncols() != ny {
            return Err(StateSpaceError::GainLength {
                expected: nu * ny,
                inputs: nu,
                outputs: ny,
                found: gains.nrows() * gains.ncols(),
            });
        }
        for i in 0..nu {
            for j in 0..ny {
                if !gains[(i, j)].is_finite() {
                    return Err(StateSpaceError::NonFiniteGain { index: i * ny + j, value: gains[(i, j)] });
                }
            }
        }
        let i_dg = Mat::<f64>::identity(ny, ny) - &self.D * gains;
        let w = crate::linalg::inverse(&i_dg).ok_or(StateSpaceError::SingularFeedthroughLoop)?;
        let gw = gains * &w;
        let bg = &self.B * &gw;
        let mut cl = self.clone();
        cl.A = &self.A + &bg * &self.C;
        cl.Bw = &self.Bw + &bg * &self.Dw;
        cl.B = &self.B + &bg * &self.D;
        cl.C = &w * &self.C;
        cl.D = &w * &self.D;
        cl.Dw = &w * &self.Dw;
        cl.loop_ = Loop::Closed { gains: (0..nu).map(|i| (0..ny).map(|j| gains[(i, j)]).collect()).collect() };
        cl.check_finite()?;
        Ok(cl)
    }

    /// `Ok` when every entry of `Z, A, B, B_w, C, D, D_w` is finite; else
    /// [`StateSpaceError::NonFinite`] naming the first matrix and entry (an overflow of
    /// the model, the fit, the gains or the flight condition). The assembler and the
    /// closed loop call it, so no non-finite system leaves this layer.
    pub fn check_finite(&self) -> Result<(), StateSpaceError> {
        let named = [
            ("Z", &self.Z),
            ("A", &self.A),
            ("B", &self.B),
            ("Bw", &self.Bw),
            ("C", &self.C),
            ("D", &self.D),
            ("Dw", &self.Dw),
        ];
        for (matrix, m) in named {
            if let Some((row, col, value)) = crate::linalg::first_non_finite(m) {
                let (q, velocity) = (self.flight.q, self.flight.velocity);
                return Err(StateSpaceError::NonFinite { matrix, row, col, value, q, velocity });
            }
        }
        Ok(())
    }

    /// The transfer function at complex `s` (rad/s): `H(s) = C_o (s Z − A)⁻¹ B_i + D_oi`,
    /// from `input` to `output`. Returns `None` where `s Z − A` is singular (at a root).
    pub fn frequency_response(&self, s: c64, input: Input, output: Output) -> Option<Mat<c64>> {
        let n = self.n_states();
        let (b, d) = match input {
            Input::Control => (&self.B, &self.D),
            Input::Gust => (&self.Bw, &self.Dw),
        };
        let m = Mat::<c64>::from_fn(n, n, |i, j| s * self.Z[(i, j)] - self.A[(i, j)]);
        let bc = Mat::<c64>::from_fn(n, b.ncols(), |i, j| c64::new(b[(i, j)], 0.0));
        let lu = m.partial_piv_lu();
        let x = lu.solve(&bc);
        if !(0..x.nrows()).all(|i| (0..x.ncols()).all(|j| x[(i, j)].re.is_finite() && x[(i, j)].im.is_finite())) {
            return None;
        }
        Some(match output {
            Output::Sensors => {
                let c = Mat::<c64>::from_fn(self.C.nrows(), n, |i, j| c64::new(self.C[(i, j)], 0.0));
                let dc = Mat::<c64>::from_fn(d.nrows(), d.ncols(), |i, j| c64::new(d[(i, j)], 0.0));
                &c * &x + dc
            }
            Output::Modes => {
                let modes = &self.partition.modes;
                Mat::<c64>::from_fn(modes.len(), x.ncols(), |i, j| x[(modes[i].displacement, j)])
            }
        })
    }
}
