//! The serde form of a state-space system: the JSON schema of `docs/statespace-format.md`,
//! written by `asero ss` and `asero reduce` (the CLI does the writing).

use crate::flight::FlightCondition;
use crate::linalg::to_rows;
use crate::system::{GustForm, Loop, ModeStates, StateSpace};
use serde::{Deserialize, Serialize};

/// A block of the partition as written to files.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BlockEntry {
    /// `xi`, `xi_dot`, `x_a`, `x_c` or `x_g`.
    pub name: String,
    /// First state index (0-based).
    pub start: usize,
    /// Number of states.
    pub len: usize,
}

/// A state-space system as written to files: matrices as row-major nested arrays.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[allow(non_snake_case)]
pub struct SystemFile {
    /// Model name.
    pub name: String,
    /// `Z`.
    pub Z: Vec<Vec<f64>>,
    /// `A`.
    pub A: Vec<Vec<f64>>,
    /// `B`.
    pub B: Vec<Vec<f64>>,
    /// `B_w`.
    pub Bw: Vec<Vec<f64>>,
    /// `C`.
    pub C: Vec<Vec<f64>>,
    /// `D`.
    pub D: Vec<Vec<f64>>,
    /// `D_w`.
    pub Dw: Vec<Vec<f64>>,
    /// Blocks of the state vector.
    pub partition: Vec<BlockEntry>,
    /// Retained structural modes and their state indices.
    pub modes: Vec<ModeStates>,
    /// Modes removed by a reduction.
    pub eliminated: Vec<String>,
    /// Names of the control inputs `u`.
    pub inputs: Vec<String>,
    /// Names of the gust inputs `w`.
    pub gust_inputs: Vec<String>,
    /// What `w` is: `noise` (unit white noise through the shaping filters, the default),
    /// `velocity` (`w_g` and `ẇ_g` per gust column) or `given` (gust states from given
    /// realizations). Files without the key are `noise`.
    #[serde(default)]
    pub gust_input: GustForm,
    /// Names of the outputs `y`.
    pub outputs: Vec<String>,
    /// Flight condition.
    pub flight: FlightCondition,
    /// Open or closed loop (with gains).
    #[serde(rename = "loop")]
    pub loop_: Loop,
}

impl SystemFile {
    /// The file form of a system.
    pub fn from_system(name: &str, s: &StateSpace) -> SystemFile {
        SystemFile {
            name: name.into(),
            Z: to_rows(&s.Z),
            A: to_rows(&s.A),
            B: to_rows(&s.B),
            Bw: to_rows(&s.Bw),
            C: to_rows(&s.C),
            D: to_rows(&s.D),
            Dw: to_rows(&s.Dw),
            partition: s
                .partition
                .blocks
                .iter()
                .map(|b| BlockEntry { name: b.kind.name().into(), start: b.start, len: b.len })
                .collect(),
            modes: s.partition.modes.clone(),
            eliminated: s.partition.eliminated.clone(),
            inputs: s.inputs.clone(),
            gust_inputs: s.gust_inputs.clone(),
            gust_input: s.gust_form,
            outputs: s.outputs.clone(),
            flight: s.flight,
            loop_: s.loop_.clone(),
        }
    }
}
