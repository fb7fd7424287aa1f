//! The default model: a flexible fighter-like wing on a roll sting.

use crate::build::build;
use crate::planform::Planform;
use asero_model::{Format, Model};

/// The planform of the default model (`fixtures/planform/fighter-wing.ron`).
pub const FIGHTER_WING_PLANFORM: &str = include_str!("../../../fixtures/planform/fighter-wing.ron");

/// A flight condition for the study of the default model: the density of the sweep and
/// its speed range (`asero study --density RHO --v-min V0 --v-max V1`), SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flight {
    /// Air density (kg/m³).
    pub density: f64,
    /// Lowest speed of the sweep (m/s).
    pub v_min: f64,
    /// Highest speed of the sweep (m/s).
    pub v_max: f64,
}

/// The sample models of `asero-wing`.
pub struct Samples;

impl Samples {
    /// The planform of the default model, parsed.
    pub fn fighter_wing_planform() -> Planform {
        Planform::parse(FIGHTER_WING_PLANFORM, Format::Ron).expect("the embedded planform parses (tested)")
    }

    /// The default model: the fighter wing built from its embedded planform
    /// ([`FIGHTER_WING_PLANFORM`]; its numbers and flutter results are in the crate
    /// documentation and `docs/planform-format.md`). 11 modes (`roll`, `elastic_1` …
    /// `elastic_10`), controls `le_inboard`, `le_outboard`, `te_inboard`, `te_outboard`,
    /// one gust column `gust` (antisymmetric, with a Dryden filter: `σ = 1` m/s,
    /// `L = 533.4` m), the sensor `roll_rate`; SI units. The same model as
    /// `fixtures/fighter-wing.ron`.
    pub fn fighter_wing() -> Model {
        build(&Samples::fighter_wing_planform()).expect("the embedded planform builds (tested)")
    }

    /// The default gain vector `G_c` (`n_controls × n_sensors`, row by row, as the CLI's
    /// `--gains` reads it): roll-rate feedback to the four surfaces (le_inboard,
    /// le_outboard, te_inboard, te_outboard), in rad of surface command per rad/s of roll
    /// rate — the pattern of the seed's `G_c = [0, −0.124, 0.1, 0.05]`, scaled to this
    /// wing. It lowers the flutter speed by about 6 % (see the crate documentation).
    pub fn fighter_wing_gains() -> Vec<f64> {
        vec![0.0, -0.005, 0.005, 0.0025]
    }

    /// The default flight condition of the study: sea level (`ρ = 1.225` kg/m³), speeds
    /// from 22.5 to 450 m/s (`v_min = v_max/20`, the CLI's default). The open-loop flutter
    /// speed, about 302 m/s, is near the Mach 0.9 speed at sea level (306 m/s), so the Mach
    /// number of the aerodynamics matches the flutter point.
    pub fn fighter_wing_flight() -> Flight {
        Flight { density: 1.225, v_min: 22.5, v_max: 450.0 }
    }
}
