//! `asero import-op4`: a model file from the matrices of a Nastran OUTPUT4 file.
//!
//! ```text
//! asero import-op4 FILE.op4 --mass MHH --stiffness KHH [--damping BHH] --aero QHHL \
//!     --k 0.001,0.05,... --semichord B [--mach M] [--name NAME] --out MODEL.ron
//! ```
//!
//! The file (ASCII or binary, any byte order; `docs/op4.md`) is read here, the model is
//! built by `asero_io::import_op4` and written atomically through `crate::files`.

use anyhow::{Context, Result};
use asero_io::{ImportNames, import_op4, op4};
use std::path::PathBuf;

/// Import a Nastran OUTPUT4 file (MHH, KHH, optional BHH, QHHL) as a model file.
///
/// The aerodynamic matrix is Nastran's QHHL, the tables Q(k_1) ... Q(k_n) side by side
/// (n_modes x n_modes·n_k), or n_k matrices of the same name, one per k. Nastran's sign
/// convention (M ü + K u = q QHH u) is the model file's: nothing changes sign.
#[derive(clap::Args, Debug, Clone)]
pub struct ImportOp4Args {
    /// The OUTPUT4 file (ASCII or binary).
    pub file: PathBuf,
    /// Name of the generalized mass matrix in the file.
    #[arg(long, value_name = "NAME")]
    pub mass: String,
    /// Name of the generalized stiffness matrix.
    #[arg(long, value_name = "NAME")]
    pub stiffness: String,
    /// Name of the generalized damping matrix, if the model has one.
    #[arg(long, value_name = "NAME")]
    pub damping: Option<String>,
    /// Name of the generalized aerodynamic force matrix (side by side, or one per k).
    #[arg(long, value_name = "NAME")]
    pub aero: String,
    /// The reduced frequencies of the aerodynamic tables, in file order, comma-separated;
    /// the first must be 0 or at most 1e-3 (the steady table).
    #[arg(long, value_name = "K,K,...", value_delimiter = ',', required = true, allow_hyphen_values = true, value_parser = crate::limits::reduced_frequency)]
    pub k: Vec<f64>,
    /// Reference semichord b of the reduced frequencies (k = ω b / V), in model units
    /// (1e-6 to 1e9).
    #[arg(long, value_name = "B", allow_hyphen_values = true, value_parser = crate::limits::semichord)]
    pub semichord: f64,
    /// Mach number of the aerodynamics (recorded in the model; 0 to 100).
    #[arg(long, value_name = "M", default_value_t = 0.0, allow_hyphen_values = true, value_parser = crate::limits::mach)]
    pub mach: f64,
    /// The model's name (default: the file name and matrix names).
    #[arg(long)]
    pub name: Option<String>,
    /// Output model file (.ron or .json); written atomically.
    #[arg(long, value_name = "MODEL")]
    pub out: PathBuf,
}

/// Runs `asero import-op4`.
pub fn run(args: &ImportOp4Args) -> Result<()> {
    let file = &args.file;
    let bytes = crate::files::read_bytes(file)?;
    let matrices = op4::read(&bytes).with_context(|| format!("{}", file.display()))?;
    let names = ImportNames {
        mass: args.mass.clone(),
        stiffness: args.stiffness.clone(),
        damping: args.damping.clone(),
        aero: args.aero.clone(),
    };
    let mut model = import_op4(&matrices, &names, &args.k, args.semichord, args.mach)
        .with_context(|| format!("{}", file.display()))?;
    model.name = match &args.name {
        Some(name) => name.clone(),
        None => format!(
            "{} ({}, {}{}, {})",
            file.file_name().map_or_else(|| file.display().to_string(), |n| n.to_string_lossy().into_owned()),
            names.mass,
            names.stiffness,
            names.damping.as_deref().map(|d| format!(", {d}")).unwrap_or_default(),
            names.aero
        ),
    };
    crate::files::write_model(&args.out, &model)
}
