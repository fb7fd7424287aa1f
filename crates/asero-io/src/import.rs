//! Building an asero [`Model`] from the matrices of an OUTPUT4 file: generalized mass,
//! stiffness, optional damping, and the tabulated aerodynamics, with control-surface and
//! gust columns and several Mach numbers.
//!
//! Nastran's convention `M ü + B u̇ + K u = q QHH u` is the model file's, so the matrices go
//! in unchanged: `MHH → mass`, `KHH → stiffness`, `BHH → damping`, and `QHH(m, k_l) →
//! aero.tables[l]` of Mach set `m`. The modes are named `mode 1 … mode n`.
//!
//! **Controls** are Nastran's extra points: the last `n_c` columns of the modal set `h`
//! (modes first, then extra points). Their rows of `QHH` (the hinge moments), when the file
//! has them, are dropped: an asero model has one equation per mode, and a surface's
//! rotation is set by its actuator. When `MHH`, `KHH`, `BHH` hold the extra points too,
//! `MHH`'s coupling columns become the controls' `mass_coupling`, the extra points' own
//! rows and columns are dropped, and a stiffness or damping coupling of a mode with an
//! extra point is refused ([`ImportError::Coupling`]).
//!
//! **Gusts** are columns per unit gust angle `w_g / V` after the controls' (the model
//! file's convention, and Nastran's: its gust load is `q · QHJ · W_J · WG` with `WG` the
//! gust angle of the `GUST` entry, so `QHJ · W_J` is such a column), either in the
//! aerodynamic matrix itself or in a matrix of their own laid out like it.

use crate::error::ImportError;
use crate::op4::{Op4Matrix, all_named};
use crate::qhh::{ComplexMatrix, Stack};
use asero_model::field::{MAX_MAGNITUDE, number};
use asero_model::{Aero, AeroTable, Control, Gust, Model, Rows, SYMMETRY_TOLERANCE, Units};

/// The names of the matrices [`import_op4`] reads.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ImportNames {
    /// Generalized mass (Nastran: `MHH`).
    pub mass: String,
    /// Generalized stiffness (`KHH`).
    pub stiffness: String,
    /// Generalized damping (`BHH`), if any.
    pub damping: Option<String>,
    /// Generalized aerodynamic forces, side by side or one matrix per `k` (`QHHL`, `QHH`).
    pub aero: String,
}

impl ImportNames {
    /// Nastran's names of an aeroelastic solution's output: `MHH`, `KHH`, no damping, `QHHL`.
    pub fn nastran() -> ImportNames {
        ImportNames { mass: "MHH".into(), stiffness: "KHH".into(), damping: None, aero: "QHHL".into() }
    }
}

/// One Mach number's tables as the file holds them: the Mach number and its reduced
/// frequencies, in file order (an OUTPUT4 file holds neither).
#[derive(Clone, Debug, PartialEq)]
pub struct MachBlocks {
    /// The Mach number of these tables (recorded in the model's Mach set).
    pub mach: f64,
    /// The reduced frequencies `k = ω b / V` of its tables, in file order.
    pub k: Vec<f64>,
}

/// What [`import_op4_with`] reads and how.
///
/// The tables of the aerodynamic matrix are taken in file order, Mach set by Mach set (the
/// order of `mach_sets`, each in the order of its `k`): Nastran's order, Mach outer and `k`
/// inner, for the `QHH` of every `MKAERO1` pair.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportSettings {
    /// The matrices' names.
    pub names: ImportNames,
    /// The reference semichord `b` of the reduced frequencies, in model units.
    pub semichord: f64,
    /// The Mach sets, in file order; at least one, each with at least one `k`.
    pub mach_sets: Vec<MachBlocks>,
    /// The control surfaces, in the order of their columns (the extra points, after the
    /// modes). Each `mass_coupling` is replaced by `MHH`'s column when `MHH` holds the extra
    /// points; `actuator` is kept as given (`None`: the surface is locked in the state-space
    /// model).
    pub controls: Vec<Control>,
    /// The gust inputs, in the order of their columns, after the controls'.
    pub gusts: Vec<Gust>,
    /// The name of a matrix holding the gust columns, laid out like the aerodynamic matrix
    /// (one table of `gusts.len()` columns per Mach number and `k`); `None`: the gust
    /// columns are the aerodynamic matrix's last columns.
    pub gust_matrix: Option<String>,
    /// The unit system of the file's numbers (the file does not say).
    pub units: Option<Units>,
}

impl ImportSettings {
    /// Modes only (no controls, gusts or unit system) from the given matrices and Mach sets.
    pub fn new(names: ImportNames, semichord: f64, mach_sets: Vec<MachBlocks>) -> ImportSettings {
        ImportSettings {
            names,
            semichord,
            mach_sets,
            controls: Vec::new(),
            gusts: Vec::new(),
            gust_matrix: None,
            units: None,
        }
    }

    /// Number of tables the settings ask for: every `k` of every Mach set.
    pub fn n_tables(&self) -> usize {
        self.mach_sets.iter().map(|m| m.k.len()).sum()
    }

    /// The tables asked for, in words: `7 values of k` or `Mach 0.5: 7 k, Mach 0.8: 4 k`.
    pub fn describe_tables(&self) -> String {
        match self.mach_sets.as_slice() {
            [one] => format!("{} values of k", one.k.len()),
            sets => sets.iter().map(|m| format!("Mach {}: {} k", m.mach, m.k.len())).collect::<Vec<_>>().join(", "),
        }
    }
}

/// Where one kind of table (aerodynamic or gust) lay in the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TableLayout {
    /// The matrices' name, as the file spells it.
    pub name: String,
    /// How many matrices of that name: 1 for a side-by-side `QHHL`, one per table for a
    /// repeated `QHH`.
    pub matrices: usize,
    /// Rows of each table.
    pub nrows: usize,
    /// Columns of each table.
    pub width: usize,
    /// Number of tables (every Mach number and `k`).
    pub tables: usize,
}

/// The rows of the aerodynamic (and gust) tables beyond the modes'.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExtraRows {
    /// One row per mode: nothing dropped.
    Absent,
    /// The extra points' rows (the controls' hinge moments), this many, were dropped.
    Dropped(usize),
}

/// Whether the structural matrices held the controls' extra points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StructuralExtraPoints {
    /// `n_s × n_s`: modes only.
    Absent,
    /// `(n_s + n_c)²`: `MHH`'s coupling columns became the controls' `mass_coupling`; the
    /// extra points' own rows and columns were dropped (stiffness and damping couplings are
    /// zero, or the import fails).
    Taken,
}

/// The result of [`import_op4_with`]: the validated model and what the import found, for
/// the report a user reads.
#[derive(Clone, Debug, PartialEq)]
pub struct Imported {
    /// The model, validated.
    pub model: Model,
    /// Where the aerodynamic tables lay.
    pub aero: TableLayout,
    /// Where the gust tables lay, when they had a matrix of their own.
    pub gust: Option<TableLayout>,
    /// The rows dropped from the tables.
    pub extra_rows: ExtraRows,
    /// Whether the structural matrices held the extra points.
    pub structure: StructuralExtraPoints,
}

/// A real `n × n` structural matrix as rows; `n = None` takes the matrix's own size.
fn structural(
    matrices: &[Op4Matrix],
    role: &'static str,
    name: &str,
    n: Option<usize>,
) -> Result<Vec<Vec<f64>>, ImportError> {
    let all = all_named(matrices, name);
    let m = *all.first().ok_or_else(|| ImportError::missing(role, name, matrices))?;
    // Identical copies (several subcases writing the same matrix) are one matrix; copies
    // that differ leave no way to tell which is meant.
    if all.iter().skip(1).any(|o| **o != *m) {
        return Err(ImportError::Repeated { role, name: m.name.clone(), count: all.len() });
    }
    let n = n.unwrap_or(m.nrows);
    if (m.nrows, m.ncols) != (n, n) {
        return Err(ImportError::Shape { role, name: m.name.clone(), expected: (n, n), found: (m.nrows, m.ncols) });
    }
    m.real_rows().ok_or_else(|| ImportError::NotReal { role, name: m.name.clone() })
}

/// Builds and validates a [`Model`] from OUTPUT4 matrices: modes only, one Mach set.
///
/// `k` lists the reduced frequencies of the aerodynamic tables in their order in the file
/// (an OUTPUT4 file does not hold them); `semichord` is the reference length of that `k`,
/// `mach` is recorded. The aerodynamic matrix is either one side-by-side matrix of
/// `n × (n · k.len())` (Nastran's `QHHL`) or `k.len()` matrices of `n × n` with the same
/// name. The model is named `imported from OUTPUT4 (MASS, STIFFNESS, AERO)`; set
/// [`Model::name`] afterwards for another name. A first `k ≤ 10⁻³` serves as the steady
/// table ([`asero_model::K_ZERO_THRESHOLD`]). [`import_op4_with`] reads controls, gusts and
/// several Mach numbers.
pub fn import_op4(
    matrices: &[Op4Matrix],
    names: &ImportNames,
    k: &[f64],
    semichord: f64,
    mach: f64,
) -> Result<Model, ImportError> {
    let settings = ImportSettings::new(names.clone(), semichord, vec![MachBlocks { mach, k: k.to_vec() }]);
    import_op4_with(matrices, &settings).map(|i| i.model)
}

/// Builds and validates a [`Model`] from OUTPUT4 matrices as `settings` say (module docs:
/// controls as extra points, gust columns, several Mach numbers).
///
/// The aerodynamic matrices of `settings.names.aero`, in file order and joined side by
/// side, must hold [`ImportSettings::n_tables`] tables of `n_s + n_c + n_g` columns (the
/// gust columns only when they have no matrix of their own), with `n_s` or `n_s + n_c` rows;
/// `MHH` is `n_s` or `n_s + n_c` square. Each mismatch is an [`ImportError`] naming the
/// matrix and the counts.
pub fn import_op4_with(matrices: &[Op4Matrix], settings: &ImportSettings) -> Result<Imported, ImportError> {
    check_settings(settings)?;
    let n_tables = settings.n_tables();
    let names = &settings.names;
    let mass = structural(matrices, "mass", &names.mass, None)?;
    let n_c = settings.controls.len();
    let aero = Stack::find(matrices, "aero", &names.aero)?;
    let gust_stack = settings.gust_matrix.as_deref().map(|name| Stack::find(matrices, "gust", name)).transpose()?;
    let (width, n_s) = aero_width(&aero, mass.len(), settings)?;
    let extra_rows = extra_rows(&aero, n_s, n_c)?;
    let aero_tables = aero.tables(width, n_tables)?;
    let (gust, gust_tables) = match &gust_stack {
        Some(g) => {
            let (layout, tables) = gust_tables(g, &aero, settings)?;
            (Some(layout), tables)
        }
        None => (None, Vec::new()),
    };
    let stiffness = structural(matrices, "stiffness", &names.stiffness, Some(mass.len()))?;
    let damping = names.damping.as_deref().map(|d| structural(matrices, "damping", d, Some(mass.len()))).transpose()?;
    let structure = if mass.len() == n_s { StructuralExtraPoints::Absent } else { StructuralExtraPoints::Taken };
    check_structural("mass", &names.mass, &mass, n_s, mass.len())?;
    check_structural("stiffness", &names.stiffness, &stiffness, n_s, n_s)?;
    check_no_coupling("stiffness", &names.stiffness, &stiffness, n_s, &settings.controls)?;
    if let (Some(d), Some(name)) = (&damping, &names.damping) {
        check_structural("damping", name, d, n_s, n_s)?;
        check_no_coupling("damping", name, d, n_s, &settings.controls)?;
    }
    check_coupling_symmetric(&names.mass, &mass, n_s, &settings.controls)?;
    check_tables(&aero, width, &aero_tables, n_s, settings)?;
    if let Some(g) = &gust_stack {
        check_tables(g, settings.gusts.len(), &gust_tables, n_s, settings)?;
    }
    let controls = settings
        .controls
        .iter()
        .enumerate()
        .map(|(j, c)| Control { mass_coupling: mass_coupling(&mass, n_s, j).or(c.mass_coupling.clone()), ..c.clone() })
        .collect();
    let tables: Vec<(Rows, Rows)> =
        (0..n_tables).map(|l| model_table(&aero_tables[l], gust_tables.get(l), n_s, width)).collect();
    let mut sets = aero_sets(settings, tables).into_iter();
    let first = sets.next().expect("check_settings: at least one Mach set");
    let model = Model {
        name: model_name(settings),
        units: settings.units,
        semichord: settings.semichord,
        modes: (1..=n_s).map(|i| format!("mode {i}")).collect(),
        mass: leading(&mass, n_s),
        stiffness: leading(&stiffness, n_s),
        damping: damping.map(|d| leading(&d, n_s)),
        controls,
        gusts: settings.gusts.clone(),
        sensors: Vec::new(),
        aero: first,
        other_mach: sets.collect(),
    };
    model.validate()?;
    let aero = TableLayout {
        name: aero.name.clone(),
        matrices: aero.matrices.len(),
        nrows: aero.nrows(),
        width,
        tables: n_tables,
    };
    Ok(Imported { model, aero, gust, extra_rows, structure })
}

/// At least one Mach set, each with a `k`; gust names for a gust matrix.
fn check_settings(settings: &ImportSettings) -> Result<(), ImportError> {
    if settings.mach_sets.is_empty() || settings.mach_sets.iter().any(|m| m.k.is_empty()) {
        return Err(ImportError::NoK);
    }
    if let (Some(name), true) = (&settings.gust_matrix, settings.gusts.is_empty()) {
        return Err(ImportError::Settings(format!(
            "gust: the gust columns are to be read from {name}, but no gust is named (one name per column)"
        )));
    }
    Ok(())
}

/// The width of one aerodynamic table and the number of modes `n_s`: `MHH` holds the modes
/// (width `n + n_c + n_g`), or, with controls, the modes and their extra points (width
/// `n + n_g`, `n_s = n − n_c`); the one whose tables the stack holds, as many as asked.
fn aero_width(aero: &Stack, n_mass: usize, settings: &ImportSettings) -> Result<(usize, usize), ImportError> {
    let n_c = settings.controls.len();
    let n_g = if settings.gust_matrix.is_some() { 0 } else { settings.gusts.len() };
    let n_tables = settings.n_tables();
    let mut candidates = vec![(n_mass + n_c + n_g, n_mass)];
    if n_c > 0 && n_mass > n_c {
        candidates.push((n_mass + n_g, n_mass - n_c));
    }
    if let Some(&found) = candidates.iter().find(|&&(w, _)| aero.holds_tables_of(w) && aero.ncols() == w * n_tables) {
        return Ok(found);
    }
    let explain = |&(w, n_s): &(usize, usize)| {
        let parts = columns_in_words(n_s, n_c, n_g);
        if aero.holds_tables_of(w) {
            format!("{} tables of {w} columns ({parts})", aero.ncols() / w)
        } else {
            format!("not a whole number of {w}-column tables ({parts})")
        }
    };
    let mut reason = format!("its {} columns are {}", aero.ncols(), explain(&candidates[0]));
    // The other reading, unless the first holds whole tables and it does not (then it only
    // distracts from the count).
    if let Some(other) =
        candidates.get(1).filter(|o| aero.holds_tables_of(o.0) || !aero.holds_tables_of(candidates[0].0))
    {
        reason += &format!(", or, if {} holds the controls' extra points, {}", settings.names.mass, explain(other));
    }
    reason += &format!(", but {n_tables} tables were given ({})", settings.describe_tables());
    Err(ImportError::Tables { role: "aero", stack: aero.describe(), reason })
}

/// `10 modes, 1 control, 2 gusts`.
fn columns_in_words(n_s: usize, n_c: usize, n_g: usize) -> String {
    let plural = |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
    let mut parts = vec![plural(n_s, "mode", "modes")];
    if n_c > 0 {
        parts.push(plural(n_c, "control", "controls"));
    }
    if n_g > 0 {
        parts.push(plural(n_g, "gust", "gusts"));
    }
    parts.join(", ")
}

/// One row per mode, or per mode and extra point (whose rows are dropped).
fn extra_rows(aero: &Stack, n_s: usize, n_c: usize) -> Result<ExtraRows, ImportError> {
    match aero.nrows() {
        r if r == n_s => Ok(ExtraRows::Absent),
        r if n_c > 0 && r == n_s + n_c => Ok(ExtraRows::Dropped(n_c)),
        r => Err(ImportError::Tables {
            role: "aero",
            stack: aero.describe(),
            reason: if n_c > 0 {
                format!("{r} rows, but a table has one per mode ({n_s}), or per mode and control ({})", n_s + n_c)
            } else {
                format!("{r} rows, but a table has one per mode ({n_s})")
            },
        }),
    }
}

/// The gust tables of the stack `gust`: as many as the aerodynamic ones, with their rows,
/// of one column per gust.
fn gust_tables(
    gust: &Stack,
    aero: &Stack,
    settings: &ImportSettings,
) -> Result<(TableLayout, Vec<ComplexMatrix>), ImportError> {
    if gust.nrows() != aero.nrows() {
        return Err(ImportError::Tables {
            role: "gust",
            stack: gust.describe(),
            reason: format!("{} rows, but the aerodynamic tables ({}) have {}", gust.nrows(), aero.name, aero.nrows()),
        });
    }
    let (width, n_tables) = (settings.gusts.len(), settings.n_tables());
    if !(gust.holds_tables_of(width) && gust.ncols() == width * n_tables) {
        let holds = if gust.holds_tables_of(width) {
            format!("{} tables", gust.ncols() / width)
        } else {
            format!("not a whole number of {width}-column tables")
        };
        return Err(ImportError::Tables {
            role: "gust",
            stack: gust.describe(),
            reason: format!(
                "its {} columns are {holds} (one column per gust: {width}), but {n_tables} tables were given ({})",
                gust.ncols(),
                settings.describe_tables()
            ),
        });
    }
    let tables = gust.tables(width, n_tables)?;
    let layout = TableLayout {
        name: gust.name.clone(),
        matrices: gust.matrices.len(),
        nrows: gust.nrows(),
        width,
        tables: n_tables,
    };
    Ok((layout, tables))
}

/// Whether `x` is beyond [`MAX_MAGNITUDE`] or not a number.
fn beyond(x: f64) -> bool {
    x.is_nan() || x.abs() > MAX_MAGNITUDE
}

/// The first entry of `m`'s leading `rows × cols` block (the entries the model takes:
/// `MHH`'s coupling columns too) beyond [`MAX_MAGNITUDE`], as an error naming the matrix
/// and the entry as Nastran counts (1-based). The OUTPUT4 reader has already refused
/// non-finite entries.
fn check_structural(role: &'static str, name: &str, m: &Rows, rows: usize, cols: usize) -> Result<(), ImportError> {
    for (i, row) in m.iter().enumerate().take(rows) {
        if let Some((j, &value)) = row.iter().enumerate().take(cols).find(|(_, x)| beyond(**x)) {
            return Err(ImportError::Magnitude {
                role,
                matrix: name.to_string(),
                row: i + 1,
                col: j + 1,
                value,
                table: String::new(),
            });
        }
    }
    Ok(())
}

/// The first real or imaginary part beyond [`MAX_MAGNITUDE`] in the modes' rows (the first
/// `n_s`; the extra points' rows are dropped) of the `width`-column `tables` of `stack`, as
/// an error naming the matrix of the stack, the entry in it (1-based) and the table's Mach
/// number and `k`.
fn check_tables(
    stack: &Stack,
    width: usize,
    tables: &[ComplexMatrix],
    n_s: usize,
    settings: &ImportSettings,
) -> Result<(), ImportError> {
    for (l, t) in tables.iter().enumerate() {
        for j in 0..t.ncols {
            for i in 0..n_s.min(t.nrows) {
                let z = t.get(i, j);
                let Some(value) = [z.re, z.im].into_iter().find(|&x| beyond(x)) else {
                    continue;
                };
                let (index, first) = stack.origin(width, l).expect("the tables were split from this stack");
                let table = settings
                    .mach_sets
                    .iter()
                    .flat_map(|m| m.k.iter().map(move |&k| (m.mach, k)))
                    .nth(l)
                    .map(|(mach, k)| format!("; in the table of Mach {}, k = {}", number(mach), number(k)))
                    .unwrap_or_default();
                return Err(ImportError::Magnitude {
                    role: stack.role,
                    matrix: stack.matrix_in_words(index),
                    row: i + 1,
                    col: first + j + 1,
                    value,
                    table,
                });
            }
        }
    }
    Ok(())
}

/// A stiffness or damping entry coupling a mode with an extra point, beyond
/// [`SYMMETRY_TOLERANCE`] of the matrix's largest entry (the round-off of a printed zero).
fn check_no_coupling(
    role: &'static str,
    name: &str,
    m: &Rows,
    n_s: usize,
    controls: &[Control],
) -> Result<(), ImportError> {
    let scale = m.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
    for (j, c) in controls.iter().enumerate().filter(|_| m.len() > n_s) {
        let e = n_s + j;
        for i in 0..n_s {
            for (row, col) in [(i, e), (e, i)] {
                let value = m[row][col];
                if value.abs() > SYMMETRY_TOLERANCE * scale {
                    return Err(ImportError::Coupling {
                        role,
                        name: name.to_string(),
                        row: row + 1,
                        col: col + 1,
                        value,
                        mode: format!("mode {}", i + 1),
                        control: c.name.clone(),
                        extra: e + 1,
                    });
                }
            }
        }
    }
    Ok(())
}

/// `MHH`'s coupling entries `(i, e)` and `(e, i)` of each mode `i` and extra point `e` agree
/// to [`SYMMETRY_TOLERANCE`] of its largest entry (the model takes the column).
fn check_coupling_symmetric(name: &str, mass: &Rows, n_s: usize, controls: &[Control]) -> Result<(), ImportError> {
    let scale = mass.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
    for (j, c) in controls.iter().enumerate().filter(|_| mass.len() > n_s) {
        let e = n_s + j;
        for i in 0..n_s {
            let (value, transposed) = (mass[i][e], mass[e][i]);
            if (value - transposed).abs() > SYMMETRY_TOLERANCE * scale {
                return Err(ImportError::NotSymmetric {
                    role: "mass",
                    name: name.to_string(),
                    row: i + 1,
                    col: e + 1,
                    value,
                    transposed,
                    control: c.name.clone(),
                });
            }
        }
    }
    Ok(())
}

/// `MHH`'s column of control `j` over the modes, when `MHH` holds the extra points and the
/// column is not all zero.
fn mass_coupling(mass: &Rows, n_s: usize, j: usize) -> Option<Vec<f64>> {
    let e = n_s + j;
    if mass.len() <= e {
        return None;
    }
    let col: Vec<f64> = (0..n_s).map(|i| mass[i][e]).collect();
    col.iter().any(|&x| x != 0.0).then_some(col)
}

/// The leading `n × n` block.
fn leading(m: &Rows, n: usize) -> Rows {
    m[..n].iter().map(|r| r[..n].to_vec()).collect()
}

/// One model table: the modes' rows of the aerodynamic table's columns, then the gust
/// table's.
fn model_table(aero: &ComplexMatrix, gust: Option<&ComplexMatrix>, n_s: usize, width: usize) -> (Rows, Rows) {
    let entry = |i: usize, j: usize| match gust {
        Some(g) if j >= width => g.get(i, j - width),
        _ => aero.get(i, j),
    };
    let ncols = width + gust.map_or(0, |g| g.ncols);
    let part = |f: fn(num_complex::Complex64) -> f64| -> Rows {
        (0..n_s).map(|i| (0..ncols).map(|j| f(entry(i, j))).collect()).collect()
    };
    (part(|z| z.re), part(|z| z.im))
}

/// The tables, in file order, as the Mach sets of the settings.
fn aero_sets(settings: &ImportSettings, tables: Vec<(Rows, Rows)>) -> Vec<Aero> {
    let mut tables = tables.into_iter();
    settings
        .mach_sets
        .iter()
        .map(|set| Aero {
            mach: set.mach,
            tables: set.k.iter().zip(tables.by_ref()).map(|(&k, (re, im))| AeroTable { k, re, im }).collect(),
        })
        .collect()
}

/// `imported from OUTPUT4 (MHH, KHH, BHH, QHHL, QHG)`.
fn model_name(settings: &ImportSettings) -> String {
    let n = &settings.names;
    let names: Vec<&str> =
        [Some(n.mass.as_str()), Some(n.stiffness.as_str()), n.damping.as_deref(), Some(n.aero.as_str())]
            .into_iter()
            .chain([settings.gust_matrix.as_deref()])
            .flatten()
            .collect();
    format!("imported from OUTPUT4 ({})", names.join(", "))
}
