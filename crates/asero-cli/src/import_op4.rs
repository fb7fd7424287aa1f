//! `asero import-op4`: a model file from the matrices of a Nastran OUTPUT4 file.
//!
//! ```text
//! asero import-op4 FILE.op4 --mass MHH --stiffness KHH [--damping BHH] --aero QHHL \
//!     --k 0.001,0.05,... [--k ...] --semichord B [--mach M[,M...]] \
//!     [--controls NAME,... [--actuator A0,A1,A2]...] [--gusts NAME,... [--gust-matrix QHG]] \
//!     [--units si|mm_tonne|ft_slug|in_slinch] [--name NAME] --out MODEL.ron
//! ```
//!
//! The file (ASCII or binary, any byte order; `docs/op4.md`) is read here, the model is
//! built by `asero_io::import_op4_with` and written atomically through `crate::files`; what
//! the import found (layout, dropped rows, controls without actuators, gusts without
//! filters, the unit system) is printed, then `model written to PATH`.

use anyhow::{Context, Result, bail};
use asero_io::{ExtraRows, ImportNames, ImportSettings, Imported, MachBlocks, StructuralExtraPoints, op4};
use asero_model::field::number;
use asero_model::{Actuator, Control, Gust, Units};
use std::path::PathBuf;

/// Import a Nastran OUTPUT4 file (MHH, KHH, optional BHH, QHH) as a model file.
///
/// The aerodynamic matrix is Nastran's QHHL, the tables side by side, or one matrix per
/// (Mach, k) under one repeated name (Mach outer, k inner), or any mix of the two. Columns
/// of a table: the modes, then the controls (Nastran's extra points), then the gusts
/// (per unit gust angle w_g/V). Nastran's sign convention (M ü + K u = q QHH u) is the
/// model file's: nothing changes sign. docs/op4.md has the layouts and examples.
#[derive(clap::Args, Debug, Clone)]
pub struct ImportOp4Args {
    /// The OUTPUT4 file (ASCII or binary).
    pub file: PathBuf,
    /// Name of the generalized mass matrix in the file (modes, or modes and the controls'
    /// extra points).
    #[arg(long, value_name = "NAME")]
    pub mass: String,
    /// Name of the generalized stiffness matrix.
    #[arg(long, value_name = "NAME")]
    pub stiffness: String,
    /// Name of the generalized damping matrix, if the model has one.
    #[arg(long, value_name = "NAME")]
    pub damping: Option<String>,
    /// Name of the generalized aerodynamic force matrix (side by side, or repeated once per
    /// Mach number and k).
    #[arg(long, value_name = "NAME")]
    pub aero: String,
    /// The reduced frequencies of the tables, in file order, comma-separated; the first must
    /// be 0 or at most 1e-3 (the steady table). Once for every Mach number, or once per
    /// Mach number in the order of --mach (Mach sets with their own k lists).
    #[arg(long, value_name = "K,K,...", required = true, allow_hyphen_values = true, value_parser = k_list)]
    pub k: Vec<KList>,
    /// Reference semichord b of the reduced frequencies (k = ω b / V), in model units
    /// (1e-6 to 1e9).
    #[arg(long, value_name = "B", allow_hyphen_values = true, value_parser = crate::limits::semichord)]
    pub semichord: f64,
    /// Mach numbers of the tables, in file order (0 to 100; the file does not hold them).
    /// Default: 0, one Mach set.
    #[arg(long, value_name = "M,M,...", value_delimiter = ',', allow_hyphen_values = true, value_parser = crate::limits::mach)]
    pub mach: Vec<f64>,
    /// Names of the control surfaces: the last columns of the modal set (Nastran's extra
    /// points), in order. Their rows in QHH (hinge moments) are dropped.
    #[arg(long, value_name = "NAME,NAME,...", value_delimiter = ',')]
    pub controls: Vec<String>,
    /// A third-order actuator a0/(s³ + a2 s² + a1 s + a0) for the controls: once for all,
    /// or once per control in order. Without it a control is locked (δ = 0) in the
    /// state-space model.
    #[arg(long, value_name = "A0,A1,A2", allow_hyphen_values = true, value_parser = actuator)]
    pub actuator: Vec<Actuator>,
    /// Names of the gust inputs: columns per unit gust angle w_g/V after the controls', in
    /// the aerodynamic matrix or in --gust-matrix.
    #[arg(long, value_name = "NAME,NAME,...", value_delimiter = ',')]
    pub gusts: Vec<String>,
    /// Name of a matrix holding the gust columns, laid out like the aerodynamic matrix (one
    /// table of one column per gust for each Mach number and k).
    #[arg(long, value_name = "NAME", requires = "gusts")]
    pub gust_matrix: Option<String>,
    /// The unit system of the file's numbers (the file does not say); written into the
    /// model, where the standard atmosphere and --eas need it.
    #[arg(long, value_enum)]
    pub units: Option<UnitsArg>,
    /// The model's name (default: the file name and matrix names).
    #[arg(long)]
    pub name: Option<String>,
    /// Output model file (.ron or .json); written atomically.
    #[arg(long, value_name = "MODEL")]
    pub out: PathBuf,
}

/// One `--k` list.
#[derive(Clone, Debug, PartialEq)]
pub struct KList(pub Vec<f64>);

/// clap value parser of one `--k` list: comma-separated reduced frequencies, each in the
/// range of [`crate::limits::REDUCED_FREQUENCY`].
fn k_list(text: &str) -> Result<KList, String> {
    let k = text.split(',').map(crate::limits::reduced_frequency).collect::<Result<Vec<f64>, String>>()?;
    // In the order of the file's tables, which a model keeps sorted: an unsorted list is
    // said here, in the flag's words (the model's check named `aero[0].tables[2].k`).
    if let Some(i) = (1..k.len()).find(|&i| k[i] <= k[i - 1]) {
        return Err(format!(
            "value {} (k = {}) does not exceed value {} (k = {}): the k of the file's tables, in increasing order \
             without duplicates",
            i + 1,
            crate::limits::number(k[i]),
            i,
            crate::limits::number(k[i - 1])
        ));
    }
    Ok(KList(k))
}

/// clap value parser of `--actuator a0,a1,a2` (the model's validation checks the ranges
/// and the stability).
fn actuator(text: &str) -> Result<Actuator, String> {
    let v: Vec<f64> = text
        .split(',')
        .map(|t| t.trim().parse::<f64>().map_err(|_| format!("'{t}' is not a number")))
        .collect::<Result<_, _>>()?;
    match *v.as_slice() {
        [a0, a1, a2] if v.iter().all(|x| x.is_finite()) => Ok(Actuator::ThirdOrder { a0, a1, a2 }),
        [_, _, _] => Err(format!("'{text}': the coefficients must be finite")),
        _ => Err(format!("'{text}': an actuator is three numbers a0,a1,a2 (a0/(s^3 + a2 s^2 + a1 s + a0))")),
    }
}

/// The unit systems of the model file, as `--units` spells them.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
#[clap(rename_all = "snake_case")]
pub enum UnitsArg {
    /// m, kg, s (N, Pa, kg/m^3).
    Si,
    /// mm, tonne, s (N, MPa, t/mm^3).
    MmTonne,
    /// ft, slug, s (lbf, lbf/ft^2, slug/ft^3).
    FtSlug,
    /// in, slinch, s (lbf, psi, lbf s^2/in^4), as Nastran's HA145B.
    InSlinch,
}

impl From<UnitsArg> for Units {
    fn from(u: UnitsArg) -> Units {
        match u {
            UnitsArg::Si => Units::Si,
            UnitsArg::MmTonne => Units::MmTonne,
            UnitsArg::FtSlug => Units::FtSlug,
            UnitsArg::InSlinch => Units::InSlinch,
        }
    }
}

/// Runs `asero import-op4`.
pub fn run(args: &ImportOp4Args) -> Result<()> {
    let settings = settings(args)?;
    let file = &args.file;
    let bytes = crate::files::read_bytes(file)?;
    let matrices = op4::read(&bytes).with_context(|| format!("{}", file.display()))?;
    let mut imported =
        asero_io::import_op4_with(&matrices, &settings).with_context(|| format!("{}", file.display()))?;
    imported.model.name = match &args.name {
        Some(name) => name.clone(),
        None => default_name(args),
    };
    // The limits every command applies when it reads a model (crate::limits): a model
    // beyond them is refused here, not written for every later command to refuse.
    crate::files::check_model_size(&imported.model).with_context(|| format!("{}", file.display()))?;
    crate::files::write_model(&args.out, &imported.model)?;
    crate::terminal::out(&report(args, &imported))?;
    crate::terminal::outln(&format!("model written to {}", args.out.display()))?;
    Ok(())
}

/// The library's settings from the flags; the counts of `--k`, `--mach` and `--actuator`
/// are checked here, before the file is read.
fn settings(args: &ImportOp4Args) -> Result<ImportSettings> {
    let machs = if args.mach.is_empty() { vec![0.0] } else { args.mach.clone() };
    let k_lists: Vec<Vec<f64>> = match args.k.as_slice() {
        [one] => vec![one.0.clone(); machs.len()],
        many if many.len() == machs.len() => many.iter().map(|k| k.0.clone()).collect(),
        many => bail!(
            "--k is given {} times for {} Mach numbers (--mach {}): give one k list for every Mach number, or one \
             per Mach number in the order of --mach",
            many.len(),
            machs.len(),
            machs.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(",")
        ),
    };
    let n_c = args.controls.len();
    let actuators: Vec<Option<Actuator>> = match args.actuator.as_slice() {
        [] => vec![None; n_c],
        [_, ..] if n_c == 0 => bail!("--actuator is given, but no control is named (--controls NAME,...)"),
        [one] => vec![Some(one.clone()); n_c],
        many if many.len() == n_c => many.iter().cloned().map(Some).collect(),
        many => bail!(
            "--actuator is given {} times for {n_c} controls ({}): give it once for all, or once per control",
            many.len(),
            args.controls.join(", ")
        ),
    };
    // One OP4 matrix named for two roles is a slip of the command line (M = K makes every
    // mode 1 rad/s), not a model.
    let roles = [
        ("--mass", Some(&args.mass)),
        ("--stiffness", Some(&args.stiffness)),
        ("--damping", args.damping.as_ref()),
        ("--aero", Some(&args.aero)),
        ("--gust-matrix", args.gust_matrix.as_ref()),
    ];
    for (i, (flag, name)) in roles.iter().enumerate() {
        let Some(name) = name else { continue };
        if let Some((other, _)) = roles[i + 1..].iter().find(|(_, n)| n.is_some_and(|n| n == *name)) {
            bail!("{flag} and {other} both name the matrix {name}: each role needs its own matrix of the file");
        }
    }
    let names = ImportNames {
        mass: args.mass.clone(),
        stiffness: args.stiffness.clone(),
        damping: args.damping.clone(),
        aero: args.aero.clone(),
    };
    let mach_sets = machs.iter().zip(k_lists).map(|(&mach, k)| MachBlocks { mach, k }).collect();
    Ok(ImportSettings {
        controls: args
            .controls
            .iter()
            .zip(actuators)
            .map(|(name, actuator)| Control { name: name.clone(), mass_coupling: None, actuator })
            .collect(),
        gusts: args.gusts.iter().map(|name| Gust { name: name.clone(), filter: None }).collect(),
        gust_matrix: args.gust_matrix.clone(),
        units: args.units.map(Units::from),
        ..ImportSettings::new(names, args.semichord, mach_sets)
    })
}

/// `ha145b.op4 (MHH, KHH, QHHL)`.
fn default_name(args: &ImportOp4Args) -> String {
    let file = &args.file;
    let matrices: Vec<&str> =
        [Some(args.mass.as_str()), Some(args.stiffness.as_str()), args.damping.as_deref(), Some(args.aero.as_str())]
            .into_iter()
            .chain([args.gust_matrix.as_deref()])
            .flatten()
            .collect();
    format!(
        "{} ({})",
        file.file_name().map_or_else(|| file.display().to_string(), |n| n.to_string_lossy().into_owned()),
        matrices.join(", ")
    )
}

/// What the import read and did, one line each.
fn report(args: &ImportOp4Args, imported: &Imported) -> String {
    let m = &imported.model;
    let a = &imported.aero;
    let mut lines = vec![format!(
        "read {}: {} tables of {} x {} (columns: {}), {}",
        a.name,
        a.tables,
        a.nrows,
        a.width,
        columns_in_words(m, imported.gust.is_none()),
        stored_as(a.matrices, a.tables)
    )];
    if let Some(g) = &imported.gust {
        lines.push(format!(
            "read {}: {} gust tables of {} x {}, {}",
            g.name,
            g.tables,
            g.nrows,
            g.width,
            stored_as(g.matrices, g.tables)
        ));
    }
    for set in std::iter::once(&m.aero).chain(&m.other_mach) {
        let k: Vec<String> = set.tables.iter().map(|t| t.k.to_string()).collect();
        lines.push(format!("Mach {}: k = {}", set.mach, k.join(", ")));
    }
    if args.mach.is_empty() {
        lines.push("Mach number not given (--mach): recorded as 0".into());
    }
    lines.extend(control_lines(args, imported));
    for g in &m.gusts {
        lines.push(format!(
            "gust '{}': per unit gust angle w_g/V; no filter: not an input of the state-space model until the model \
             file gives one (docs/model-format.md)",
            g.name
        ));
    }
    lines.push(match m.units {
        Some(u) => format!("units: {} ({}, {}, s)", u.name(), u.length(), u.density()),
        None => "units not given (--units): the model cannot use the standard atmosphere or --eas".into(),
    });
    lines.iter().map(|l| format!("{l}\n")).collect()
}

/// `1 side-by-side matrix`, `8 matrices of that name, one per table`.
fn stored_as(matrices: usize, tables: usize) -> String {
    match matrices {
        1 if tables > 1 => "side by side in one matrix".into(),
        1 => "one matrix".into(),
        n if n == tables => format!("{n} matrices of that name, one per table"),
        n => format!("{n} matrices of that name, side by side"),
    }
}

/// `3 modes, 2 controls, 1 gust` (the gusts when `gusts` says so: their columns are in the
/// aerodynamic matrix).
fn columns_in_words(m: &asero_model::Model, gusts: bool) -> String {
    let plural = |n: usize, one: &str| format!("{n} {one}{}", if n == 1 { "" } else { "s" });
    let mut parts = vec![plural(m.n_modes(), "mode")];
    if m.n_controls() > 0 {
        parts.push(plural(m.n_controls(), "control"));
    }
    if gusts && m.n_gusts() > 0 {
        parts.push(plural(m.n_gusts(), "gust"));
    }
    parts.join(", ")
}

/// The controls' lines: dropped rows, mass coupling, actuators.
fn control_lines(args: &ImportOp4Args, imported: &Imported) -> Vec<String> {
    let m = &imported.model;
    let mut lines = Vec::new();
    if let ExtraRows::Dropped(n) = imported.extra_rows {
        lines.push(format!(
            "dropped the {n} extra-point rows of {} (the controls' hinge moments; the model has one equation per mode)",
            imported.aero.name
        ));
    }
    if imported.structure == StructuralExtraPoints::Taken {
        let damping = args.damping.as_deref().map(|d| format!(", {d}")).unwrap_or_default();
        lines.push(format!(
            "{}, {}{damping} hold the extra points: mass coupling from {}'s columns, their own rows and columns dropped",
            args.mass, args.stiffness, args.mass
        ));
    }
    let n = m.n_modes();
    for (j, c) in m.controls.iter().enumerate() {
        let actuator = match &c.actuator {
            Some(Actuator::ThirdOrder { a0, a1, a2 }) => {
                format!("actuator a0 = {}, a1 = {}, a2 = {}", number(*a0), number(*a1), number(*a2))
            }
            None => "no actuator: locked (delta = 0) in the state-space model until one is given (--actuator, or the \
                     model file)"
                .into(),
        };
        let coupling = if c.mass_coupling.is_some() { "mass coupling" } else { "no mass coupling" };
        lines.push(format!("control '{}': column {}, {coupling}, {actuator}", c.name, n + j + 1));
    }
    lines
}
