//! Wing models from a planform: beam modes on doublet-lattice boxes, control surfaces, a
//! gust and sensors, assembled into an [`asero_model::Model`]; and the default model.
//!
//! `asero-wing` has one job: turn a [`Planform`] (the serde schema of
//! `docs/planform-format.md`: panels and their box division, a beam along `y`, control
//! surfaces, gust, sensors, Mach and the reduced frequencies) into the data of the seed's
//! Eq. (1). It sits on `asero-model` (the output), `asero-beam` (the structure) and
//! `asero-dlm` (the aerodynamics), and knows nothing about fits, state space or flutter.
//! No file I/O: [`Planform::parse`] takes text, [`build`] returns a value.
//!
//! - [`Planform`], [`Planform::parse`]; [`build`]`(&Planform) -> Result<Model, WingError>`.
//! - [`Wing`]: the prepared geometry (lattice, modes, each box's modal displacement and
//!   slope, each surface's boxes), its normalwash columns and `Q(ik)` tables.
//! - [`Samples::fighter_wing`]: the default model (below), with
//!   [`Samples::fighter_wing_gains`] and [`Samples::fighter_wing_flight`].
//! - [`WingError`]: bad input, naming the field.
//!
//! **Method.** The beam's mass-normalized modes (`M_s = I`, `K_s = diag(ω²)`,
//! `B_s = diag(2 ζ_i ω_i)`) are carried to the boxes on rigid streamwise chords:
//! `h_i(x, y) = w_i(y) − θ_i(y) (x − x_ea(y))`, `∂h_i/∂x = −θ_i(y)` (`θ` nose up, `z` up).
//! A control surface rotating by `δ` (the streamwise angle, positive nose up about its
//! hinge line: trailing edge down for a trailing-edge surface, leading edge *up* for a
//! leading-edge surface) moves its boxes by `h = −δ (x − x_hinge(y))`. The normalwash of
//! each column is `w/U = ∂h/∂x + i (k/b) h` at the boxes' collocation points, and a unit
//! gust angle `w_g/V` gives `w/U = −e^{−i k (x − x₀)/b}` (the gust phase lag). The box
//! pressures `Δcp` come from `asero_dlm::pressures(D(k), w/U)`, and
//! `Q_ij = Σ_boxes h_i(doublet point) Δcp_j A_box`: the box force `q Δcp A` acts up at the
//! doublet point, so this is the generalized force in the model file's sign
//! (`M ξ̈ + K ξ = q Q ξ`), with gust columns per unit gust angle.
//!
//! **Half models.** With a symmetry image the lattice and the beam are the right half
//! only; `D(k)` contains the image, and `Q` sums the right half's boxes only. Mass,
//! stiffness and `Q` are then all those of the half wing: the full wing's equations for a
//! symmetric or antisymmetric motion are exactly twice these, so the factor cancels (a
//! roll inertia given on the sting is the half carried by the right wing). An
//! antisymmetric model's gust column is an antisymmetric gust (up on the right wing, down
//! on the left).
//!
//! **The default model** ([`Samples::fighter_wing`], `fixtures/planform/fighter-wing.ron`;
//! SI units: m, kg, s, N, Pa; all numbers in `docs/planform-format.md`): a flexible
//! fighter-like half wing on a roll sting, antisymmetric — semi-span 3.8 m, root chord
//! 4.0 m, taper 0.3, leading-edge sweep 35°, 100 boxes, elastic axis at 40 % chord,
//! `EI` 2.5·10⁶ → 7.5·10⁴ N m², `GJ` 2.0·10⁶ → 6.0·10⁴ N m², 180 → 40 kg/m, a 150 kg tip
//! store, sting roll inertia 500 kg m², `ζ = 0.01`; 11 modes (roll, then 5.33, 8.42,
//! 13.11, 23.80, 26.59, 40.45, 54.54, 60.59, 68.92, 83.54 Hz); four surfaces (LE and TE,
//! inboard and outboard) with 40 Hz third-order actuators; a roll-rate sensor; an
//! antisymmetric gust column with a Dryden filter (`σ = 1` m/s, `L = 533.4` m, the
//! MIL-F-8785C scale length above 2000 ft: RMS responses per unit RMS gust velocity; its
//! two states are decoupled from flutter); Mach 0.9 at `k` = 0 … 0.6 (10 values),
//! `b = 1.4` m. At sea level (`ρ = 1.225`) its open-loop flutter (state space, default
//! fit; `fixtures/expected/fighter-wing.json`) is `q_f = 5.605·10⁴` Pa, `V_f = 302.5` m/s
//! (near the Mach 0.9 speed, 306 m/s), `ω_f = 21.40` rad/s (p-k: 300.4 m/s); with the
//! default gains [`Samples::fighter_wing_gains`] `[0, −0.005, 0.005, 0.0025]` it is
//! `q_f = 4.976·10⁴` Pa, `V_f = 285.0` m/s, `ω_f = 23.30` rad/s (−6 % in speed).
//!
//! ```
//! use asero_wing::{Samples, Wing};
//! let planform = Samples::fighter_wing_planform();
//! let wing = Wing::new(&planform)?;
//! assert_eq!(wing.n_modes(), 11);
//! assert_eq!(wing.modes.omega[0], 0.0); // the rigid roll mode
//! // A steady roll angle changes no angle of attack: the roll column of the steady
//! // normalwash is zero.
//! let w0 = wing.normalwash(0.0);
//! assert!((0..wing.lattice.len()).all(|i| w0[(i, 0)].norm() == 0.0));
//! # Ok::<(), asero_wing::WingError>(())
//! ```
#![deny(missing_docs)]
#![allow(non_snake_case)]

mod build;
mod error;
mod planform;
mod samples;

pub use build::{EDGE_TOLERANCE, Wing, build};
pub use error::WingError;
pub use planform::{
    BeamSpec, ControlSpec, Damping, DivisionSpec, Edge, ElasticAxis, GUST_SCALE_RANGE_IN_SEMICHORDS, GustSpec,
    MAGNITUDE_RANGE, MAX_AIC_ENTRIES, MAX_BEAM_ELEMENTS, MAX_BOXES, MAX_DAMPING_RATIO, MAX_LENGTH_IN_SEMICHORDS,
    MAX_MODES, MAX_REDUCED_FREQUENCIES, MAX_REDUCED_FREQUENCY, PanelSpec, Planform, PointMassSpec, RootSpec,
    SEMICHORD_RANGE, SensorSpec, Station, SymmetrySpec,
};
pub use samples::{FIGHTER_WING_PLANFORM, Flight, Samples};
