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
#[serde(from = "ModelFile", into = "ModelFile")]
pub struct Model {
    /// A name for reports.
    pub name: String,
    /// The unit system of every dimensional number of the file ([`Units`]); `None` when
    /// the file does not say (then nothing that needs it, such as the standard atmosphere
    /// or the equivalent airspeed, can be computed, and the commands say so).
    pub units: Option<Units>,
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
    /// Tabulated unsteady aerodynamics at the Mach number in use (the first Mach set of
    /// the file, or the one [`Model::at_mach`] chose).
    pub aero: Aero,
    /// The model's other Mach sets, in file order (empty for a file with one). The file
    /// writes `aero` as one set or as a list of sets; this is the rest of the list.
    pub other_mach: Vec<Aero>,
}

/// The unit system of a model file: every dimensional number (semichord, mass, stiffness,
/// speeds, densities, dynamic pressures) is in it. It matters where asero brings in a
/// number from outside the file: the standard atmosphere (density and speed of sound,
/// computed in SI) and the equivalent airspeed (the sea-level density).
///
/// Time is in seconds in every system, angles in radians.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Units {
    /// Metre, kilogram, second (N, Pa, kg/m³).
    Si,
    /// Millimetre, tonne, second (N, MPa = N/mm², t/mm³), common in European Nastran decks.
    MmTonne,
    /// Foot, slug, second (lbf, lbf/ft², slug/ft³).
    FtSlug,
    /// Inch, slinch (lbf·s²/in), second (lbf, psi, slinch/in³ = lbf·s²/in⁴), the unit
    /// system of many Nastran decks (HA145B).
    InSlinch,
}

/// Exact conversion factors (NIST SP 811): 1 ft = 0.3048 m, 1 lbf = 4.4482216152605 N,
/// so 1 slug = 1 lbf·s²/ft = 4.4482216152605 / 0.3048 kg and 1 slinch = 12 slug.
const FOOT: f64 = 0.3048;
const INCH: f64 = 0.0254;
const LBF: f64 = 4.4482216152605;

impl Units {
    /// Every unit system, in the order of the docs.
    pub const ALL: [Units; 4] = [Units::Si, Units::MmTonne, Units::FtSlug, Units::InSlinch];

    /// Metres in one model length unit.
    pub fn length_in_m(self) -> f64 {
        match self {
            Units::Si => 1.0,
            Units::MmTonne => 1e-3,
            Units::FtSlug => FOOT,
            Units::InSlinch => INCH,
        }
    }

    /// Kilograms in one model mass unit.
    pub fn mass_in_kg(self) -> f64 {
        match self {
            Units::Si => 1.0,
            Units::MmTonne => 1e3,
            Units::FtSlug => LBF / FOOT,
            Units::InSlinch => LBF / INCH,
        }
    }

    /// kg/m³ in one model density unit (mass / length³).
    pub fn density_in_kg_m3(self) -> f64 {
        self.mass_in_kg() / self.length_in_m().powi(3)
    }

    /// Pa in one model pressure unit (mass / (length · s²)).
    pub fn pressure_in_pa(self) -> f64 {
        self.mass_in_kg() / self.length_in_m()
    }

    /// The name of the system as the file writes it (`si`, `mm_tonne`, `ft_slug`, `in_slinch`).
    pub fn name(self) -> &'static str {
        match self {
            Units::Si => "si",
            Units::MmTonne => "mm_tonne",
            Units::FtSlug => "ft_slug",
            Units::InSlinch => "in_slinch",
        }
    }

    /// The length unit's symbol.
    pub fn length(self) -> &'static str {
        match self {
            Units::Si => "m",
            Units::MmTonne => "mm",
            Units::FtSlug => "ft",
            Units::InSlinch => "in",
        }
    }

    /// The speed unit's symbol.
    pub fn velocity(self) -> &'static str {
        match self {
            Units::Si => "m/s",
            Units::MmTonne => "mm/s",
            Units::FtSlug => "ft/s",
            Units::InSlinch => "in/s",
        }
    }

    /// The density unit's symbol.
    pub fn density(self) -> &'static str {
        match self {
            Units::Si => "kg/m^3",
            Units::MmTonne => "t/mm^3",
            Units::FtSlug => "slug/ft^3",
            Units::InSlinch => "lbf s^2/in^4",
        }
    }

    /// The pressure unit's symbol.
    pub fn pressure(self) -> &'static str {
        match self {
            Units::Si => "Pa",
            Units::MmTonne => "MPa",
            Units::FtSlug => "lbf/ft^2",
            Units::InSlinch => "psi",
        }
    }
}

/// The file's form of a [`Model`]: `aero` is one Mach set or a list of them. Reading a
/// model goes through it (`serde(from)`), so a file with one set, the form of every file
/// before Mach lists, reads as before.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelFile {
    name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    units: Option<Units>,
    semichord: f64,
    modes: Vec<String>,
    mass: Rows,
    stiffness: Rows,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    damping: Option<Rows>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    controls: Vec<Control>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    gusts: Vec<Gust>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    sensors: Vec<Sensor>,
    aero: MachSets,
}

/// `aero` as the file writes it.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
enum MachSets {
    One(Aero),
    Many(Vec<Aero>),
}

impl<'de> Deserialize<'de> for MachSets {
    /// A list is several sets, anything else one set: decided by the first token, so that
    /// an error inside a set is the set's own error (an untagged enum would hide it behind
    /// "did not match any variant").
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<MachSets, D::Error> {
        struct Sets;
        impl<'de> serde::de::Visitor<'de> for Sets {
            type Value = MachSets;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a Mach set (mach, tables) or a list of Mach sets")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, seq: A) -> Result<MachSets, A::Error> {
                Vec::<Aero>::deserialize(serde::de::value::SeqAccessDeserializer::new(seq)).map(MachSets::Many)
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<MachSets, A::Error> {
                Aero::deserialize(serde::de::value::MapAccessDeserializer::new(map)).map(MachSets::One)
            }
        }
        d.deserialize_any(Sets)
    }
}

impl From<ModelFile> for Model {
    fn from(f: ModelFile) -> Model {
        let (aero, other_mach) = match f.aero {
            MachSets::One(a) => (a, Vec::new()),
            MachSets::Many(mut sets) if !sets.is_empty() => {
                let first = sets.remove(0);
                (first, sets)
            }
            // An empty list: a set without tables, which validation reports (`aero.tables: 0 tables, …`).
            MachSets::Many(_) => (Aero { mach: 0.0, tables: Vec::new() }, Vec::new()),
        };
        Model {
            name: f.name,
            units: f.units,
            semichord: f.semichord,
            modes: f.modes,
            mass: f.mass,
            stiffness: f.stiffness,
            damping: f.damping,
            controls: f.controls,
            gusts: f.gusts,
            sensors: f.sensors,
            aero,
            other_mach,
        }
    }
}

impl From<Model> for ModelFile {
    fn from(m: Model) -> ModelFile {
        let aero = if m.other_mach.is_empty() {
            MachSets::One(m.aero)
        } else {
            MachSets::Many(std::iter::once(m.aero).chain(m.other_mach).collect())
        };
        ModelFile {
            name: m.name,
            units: m.units,
            semichord: m.semichord,
            modes: m.modes,
            mass: m.mass,
            stiffness: m.stiffness,
            damping: m.damping,
            controls: m.controls,
            gusts: m.gusts,
            sensors: m.sensors,
            aero,
        }
    }
}

/// How close `--mach M` must be to a set's Mach number to pick it: Mach numbers are written
/// with 2-4 decimals (Nastran's MKAERO1 cards hold 8 characters), so 1e-6 tells them apart
/// and forgives a rounding of the last digit of a converted value.
pub const MACH_MATCH: f64 = 1e-6;

/// [`Model::at_mach`]: the model has no Mach set at the asked Mach number.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("the model has no Mach set at Mach {mach}; its Mach numbers are {}", list(available))]
pub struct NoMachSet {
    /// The asked Mach number.
    pub mach: f64,
    /// The model's Mach numbers.
    pub available: Vec<f64>,
}

fn list(v: &[f64]) -> String {
    v.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(", ")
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
    /// The Mach numbers of the model's sets: the one in use first, then the others.
    pub fn mach_numbers(&self) -> Vec<f64> {
        std::iter::once(self.aero.mach).chain(self.other_mach.iter().map(|a| a.mach)).collect()
    }

    /// The model with the Mach set at `mach` in use (within [`MACH_MATCH`]); the other sets
    /// keep their order after it.
    pub fn at_mach(&self, mach: f64) -> Result<Model, NoMachSet> {
        let all = self.mach_numbers();
        let Some(i) = all.iter().position(|&m| (m - mach).abs() <= MACH_MATCH) else {
            return Err(NoMachSet { mach, available: all });
        };
        let mut sets: Vec<Aero> = std::iter::once(self.aero.clone()).chain(self.other_mach.iter().cloned()).collect();
        let chosen = sets.remove(i);
        Ok(Model { aero: chosen, other_mach: sets, ..self.clone() })
    }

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

    /// Smallest tabulated reduced frequency above the steady table's
    /// ([`K_ZERO_THRESHOLD`](crate::K_ZERO_THRESHOLD)): the first unsteady `k`; `None`
    /// without an unsteady table.
    pub fn k_lowest_unsteady(&self) -> Option<f64> {
        self.aero.tables.iter().map(|t| t.k).filter(|&k| k > crate::K_ZERO_THRESHOLD).reduce(f64::min)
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
