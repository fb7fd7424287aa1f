//! The V-g-f table of `asero flutter` (every method) as text (`--vgf`) and as CSV
//! (`--loci`), from one [`VgfTable`]; `--json` serializes the same value
//! (docs/flutter-format.md, "V-g-f tables").

use crate::numbers::{MODEL_UNITS, sig};
use asero_flutter::vgf::{GDefinition, VgfPoint, VgfTable};
use asero_model::Model;
use std::fmt::Write as _;

/// The unit names of a model's speed, density and pressure: its unit system's symbols, or
/// `model units` when the model states none.
pub fn unit_names(model: &Model) -> [&'static str; 3] {
    match model.units {
        Some(u) => [u.velocity(), u.density(), u.pressure()],
        None => [MODEL_UNITS; 3],
    }
}

/// A cell of the text table: [`sig`]'s six significant digits (an exponent outside
/// `1e-4 .. 1e6`, so at most 13 characters), `-` for a value that is not defined (`g` of a
/// real root).
fn cell(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), sig)
}

/// The columns of the text table: name, unit, and the value of a row.
type Column = (&'static str, &'static str, fn(&VgfPoint) -> Option<f64>);

/// The columns of `table`'s text: the k method has no root, so no `Re p`, `Im p`, `zeta`.
fn columns(table: &VgfTable) -> Vec<Column> {
    let root = table.g_definition == GDefinition::Root;
    let all: [(Column, bool); 11] = [
        (("V", "", |p| Some(p.velocity)), true),
        (("EAS", "", |p| p.eas), table.rho0.is_some()),
        (("density", "", |p| Some(p.density)), true),
        (("q", "", |p| Some(p.q)), true),
        (("Re p", "1/s", |p| p.re), root),
        (("Im p", "rad/s", |p| p.im), root),
        (("g", "", |p| p.g), true),
        (("zeta", "", |p| p.zeta), root),
        (("f", "Hz", |p| Some(p.hz)), true),
        (("omega", "rad/s", |p| Some(p.omega)), true),
        (("k", "", |p| Some(p.k)), true),
    ];
    all.into_iter().filter(|c| c.1).map(|c| c.0).collect()
}

/// The unit printed under a column: the model's units for `V`, `EAS`, density and `q`
/// (none when the model states no unit system: the legend says so once).
fn unit_of(name: &str, unit: &'static str, units: [&'static str; 3]) -> &'static str {
    let model = |u: &'static str| if u == MODEL_UNITS { "" } else { u };
    match name {
        "V" | "EAS" => model(units[0]),
        "density" => model(units[1]),
        "q" => model(units[2]),
        _ => unit,
    }
}

/// Width of a text column.
const WIDTH: usize = 13;

/// The lines above the tables: what the columns mean.
fn legend(table: &VgfTable, units: [&'static str; 3]) -> String {
    let mut s = String::new();
    writeln!(s, "V-g-f table ({} method), one block per branch:", table.method.name()).unwrap();
    writeln!(s, "  {}", table.g_definition.text()).unwrap();
    if table.g_definition == GDefinition::Root {
        writeln!(s, "  zeta = -Re p / |p| (zeta > 0 stable): g = -2 zeta to first order (opposite signs)").unwrap();
    } else {
        writeln!(s, "  the k method has no root p and no zeta").unwrap();
    }
    writeln!(s, "  f = omega / 2 pi; k = omega b / V; q = rho V^2 / 2; '-': not defined").unwrap();
    if units[0] == MODEL_UNITS {
        writeln!(s, "  V, density and q in the model's units (the model states no unit system)").unwrap();
    }
    if let Some(r0) = table.rho0 {
        writeln!(s, "  EAS = V sqrt(rho / rho0), rho0 = {}", sig(r0)).unwrap();
    }
    if table.left_out > 0 {
        writeln!(s, "  {} point(s) of the k scan left out: no real frequency or no positive q", table.left_out)
            .unwrap();
    }
    s
}

/// The `--vgf` text: a legend, then per branch a header (names and units, aligned) and
/// one row per point, with its note (`beyond table`, `not converged`).
pub fn text(table: &VgfTable, units: [&'static str; 3]) -> String {
    let cols = columns(table);
    let mut s = legend(table, units);
    let names: Vec<String> = cols.iter().map(|c| format!("{:>WIDTH$}", c.0)).collect();
    let unit_row: Vec<String> = cols.iter().map(|c| format!("{:>WIDTH$}", unit_of(c.0, c.1, units))).collect();
    for b in &table.branches {
        writeln!(s, "branch {}", b.branch).unwrap();
        writeln!(s, "{}  note", names.join(" ")).unwrap();
        writeln!(s, "{}", unit_row.join(" ").trim_end()).unwrap();
        for p in &b.points {
            let cells: Vec<String> = cols.iter().map(|c| format!("{:>WIDTH$}", cell((c.2)(p)))).collect();
            let note = p.note.map_or("", |n| n.text());
            writeln!(s, "{}", format!("{}  {note}", cells.join(" ")).trim_end()).unwrap();
        }
    }
    s
}

/// The header of the `--loci` CSV (units in the names; `model` for the model's units).
pub const CSV_HEADER: &str = "branch,velocity_model_units,eas_model_units,density_model_units,q_model_units,\
                              re_p_per_s,im_p_rad_s,g,zeta,f_hz,omega_rad_s,k,note";

/// The `--loci` CSV: one row per branch and point, the columns of the table (an empty
/// cell where a value is not defined), full precision.
pub fn csv(table: &VgfTable) -> String {
    let mut s = String::from(CSV_HEADER);
    s.push('\n');
    let opt = |v: Option<f64>| v.map_or_else(String::new, |v| format!("{v:e}"));
    for b in &table.branches {
        let label = if b.branch.contains([',', '"', '\n']) {
            format!("\"{}\"", b.branch.replace('"', "\"\""))
        } else {
            b.branch.clone()
        };
        for p in &b.points {
            writeln!(
                s,
                "{label},{:e},{},{:e},{:e},{},{},{},{},{:e},{:e},{:e},{}",
                p.velocity,
                opt(p.eas),
                p.density,
                p.q,
                opt(p.re),
                opt(p.im),
                opt(p.g),
                opt(p.zeta),
                p.hz,
                p.omega,
                p.k,
                p.note.map_or("", |n| n.text())
            )
            .unwrap();
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::cell;

    #[test]
    fn cells_fit_the_column_width() {
        assert_eq!(cell(None), "-");
        assert_eq!(cell(Some(1.1468000000000002e-7)), "1.1468e-7");
        // WIDTH = 13: a sign, six digits, the point and a three-digit exponent.
        for v in [1e300, -1.234567e-300, 999_999.7, -0.000_099_999_97, f64::MIN_POSITIVE, 12709.845411] {
            assert!(cell(Some(v)).len() <= super::WIDTH, "{v}: {}", cell(Some(v)));
        }
    }
}
