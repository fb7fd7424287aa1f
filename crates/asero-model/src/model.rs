//! The serde schema of the model file: one struct per table of `docs/model-format.md`.
//!
//! Every struct denies unknown fields, so a misspelt field is an error naming it rather
//! than a silently ignored line. Optional fields are `#[serde(default)]`.

use serde::{Deserialize, Serialize};

/// A dense real matrix as it is written in a model file: row-major nested arrays.
pub type Rows = Vec<Vec<f64>>;

/// An aeroservoelastic model in generalized coordinates: structure, control surfaces,
/// gust inputs, sensors and the tabulated generalized aerodynamic forces `Q(ik)`.
///
/// This is the data of the paper's Eq. (1), in the model file's sign convention: the
/// generalized aerodynamic force is `+q Q ξ` (Nastran's `M ü + K u = q QHH u`), the
/// negative of the paper's `Q`. A value of this type is not necessarily valid; call
/// [`Model::validate`] (the parsers in [`crate::parse`] do) before using it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    /// A name for reports.
    pub name: String,
    /// Reference semichord `b`, the length that defines `k = ω b / V`.
    pub semichord: f64,
    /// Names of the `n_s` structural modes (rigid-body modes included), in the order of
    /// the generalized coordinates `ξ_s`.
    pub modes: Vec<String>,
    /// Generalized mass `M_s`, `n_s × n_s`, symmetric positive definite.
    pub mass: Rows,
    /// Generalized stiffness `K_s`, `n_s × n_s`.
    pub stiffness: Rows,
    /// Generalized structural damping `B_s`, `n_s × n_s`; zero when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<Rows>,
    /// Control surfaces, in the order of the control columns of `Q`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub controls: Vec<Control>,
    /// Gust inputs, in the order of the gust columns of `Q`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gusts: Vec<Gust>,
    /// Sensors, in the order of the output vector `y`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sensors: Vec<Sensor>,
    /// Tabulated unsteady aerodynamics.
    pub aero: Aero,
}

/// A control surface: one column of `M_c` and of `Q_c`, and its actuator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Control {
    /// A name for reports.
    pub name: String,
    /// The column of the structure–control inertia coupling `M_c` (length `n_s`);
    /// zero when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_coupling: Option<Vec<f64>>,
    /// The actuator from command `u` to surface rotation `δ`; a surface without one is
    /// locked (`δ = 0`) in the state-space model: it has no states and no command.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuator: Option<Actuator>,
}

/// Actuator dynamics from command to surface rotation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Actuator {
    /// `δ/u = a0 / (s³ + a2 s² + a1 s + a0)` (the seed's third-order actuator, Eq. 6):
    /// `δ̈` is a state, which the inertia term `M̄_c δ̈` needs.
    ThirdOrder {
        /// Constant coefficient (also the numerator: unit static gain).
        a0: f64,
        /// Coefficient of `s`.
        a1: f64,
        /// Coefficient of `s²`.
        a2: f64,
    },
}

/// A gust input: one column of `Q_g`, per unit gust angle `w_g / V` (the paper's Eq. 1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gust {
    /// A name for reports.
    pub name: String,
    /// The shaping filter from unit white noise to gust velocity `w_g` (Eq. 8); a gust
    /// without one is not an input of the state-space model (`w_g = 0`; the columns stay
    /// in `Q` and in the fit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub filter: Option<GustFilter>,
}

/// Gust shaping filters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum GustFilter {
    /// The Dryden vertical-gust spectrum with RMS velocity `sigma` and scale length
    /// `scale_length` (model units).
    Dryden {
        /// RMS gust velocity.
        sigma: f64,
        /// Turbulence scale length `L`.
        scale_length: f64,
    },
    /// A third-order rational fit of the von Kármán vertical-gust spectrum with RMS
    /// velocity `sigma` and scale length `scale_length`.
    VonKarman {
        /// RMS gust velocity.
        sigma: f64,
        /// Turbulence scale length `L`.
        scale_length: f64,
    },
}

/// A sensor: one output `y`, without sensor dynamics (Eq. 7).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sensor {
    /// A name for reports.
    pub name: String,
    /// What the sensor measures.
    pub kind: SensorKind,
    /// Modal displacements `φ` (accelerometer) or slopes `φ'` (rate gyro) at the sensor,
    /// one per structural mode.
    pub modal: Vec<f64>,
}

/// The two sensor kinds of the seed's Eq. (7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorKind {
    /// `y_av = φ' ξ̇` (Eq. 11).
    AngularVelocity,
    /// `y_ac = φ ξ̈` (Eq. 12).
    Acceleration,
}

/// The tabulated generalized aerodynamic forces.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Aero {
    /// Mach number at which the tables were computed (recorded, not used by the fit).
    pub mach: f64,
    /// `Q(ik_l)` for increasing reduced frequencies `k_l`.
    pub tables: Vec<AeroTable>,
}

/// `Q(ik)` at one reduced frequency: `n_s × (n_s + n_c + n_g)`, columns in the order
/// modes, controls, gusts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroTable {
    /// Reduced frequency `k = ω b / V`.
    pub k: f64,
    /// `Re Q(ik)`, row-major.
    pub re: Rows,
    /// `Im Q(ik)`, row-major.
    pub im: Rows,
}

impl Model {
    /// Number of structural modes `n_s`.
    pub fn n_modes(&self) -> usize {
        self.modes.len()
    }

    /// Number of control surfaces `n_c`.
    pub fn n_controls(&self) -> usize {
        self.controls.len()
    }

    /// Number of gust inputs `n_g`.
    pub fn n_gusts(&self) -> usize {
        self.gusts.len()
    }

    /// Number of sensors (outputs).
    pub fn n_sensors(&self) -> usize {
        self.sensors.len()
    }

    /// Number of columns of `Q`: `n_s + n_c + n_g`.
    pub fn n_columns(&self) -> usize {
        self.n_modes() + self.n_controls() + self.n_gusts()
    }

    /// The tabulated reduced frequencies, in file order.
    pub fn k_values(&self) -> Vec<f64> {
        self.aero.tables.iter().map(|t| t.k).collect()
    }

    /// Largest tabulated reduced frequency (0 for a model without tables).
    pub fn k_max(&self) -> f64 {
        self.aero.tables.iter().map(|t| t.k).fold(0.0, f64::max)
    }

    /// `B_s`, with the absent matrix read as zero.
    pub fn damping_or_zero(&self) -> Rows {
        self.damping.clone().unwrap_or_else(|| vec![vec![0.0; self.n_modes()]; self.n_modes()])
    }

    /// `M_c` (`n_s × n_c`), with absent columns read as zero.
    pub fn control_mass_coupling(&self) -> Rows {
        let n = self.n_modes();
        let mut mc = vec![vec![0.0; self.n_controls()]; n];
        for (j, c) in self.controls.iter().enumerate() {
            if let Some(col) = &c.mass_coupling {
                for i in 0..n.min(col.len()) {
                    mc[i][j] = col[i];
                }
            }
        }
        mc
    }

    /// Index of the mode called `name`.
    pub fn mode_index(&self, name: &str) -> Option<usize> {
        self.modes.iter().position(|m| m == name)
    }
}
