//! Names and derived quantities that the reports and the plots share.

use asero_flutter::Sweep;
use asero_model::Model;

/// The names of the columns of `Q`: modes, controls, gusts.
pub fn column_names(model: &Model) -> Vec<String> {
    model
        .modes
        .iter()
        .cloned()
        .chain(model.controls.iter().map(|c| c.name.clone()))
        .chain(model.gusts.iter().map(|g| g.name.clone()))
        .collect()
}

/// `ζ = −Re λ / |λ|` (1 for a root at zero).
pub fn damping_ratio(l: faer::c64) -> f64 {
    if l.norm() == 0.0 { 1.0 } else { -l.re / l.norm() }
}

/// Why a token of a mode or column list names no entry ([`name_or_index`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unresolved {
    /// Neither one of the names nor a non-negative integer.
    Neither,
    /// An index past the end of the list.
    OutOfRange(usize),
}

/// The entry of `names` that `token` names: a token that is one of the names is that
/// entry, otherwise it must be a 0-based index (the rule of `--eliminate`,
/// `--constraints special:<modes>` and `--plot-terms`). Each caller words its own error.
pub fn name_or_index(token: &str, names: &[String]) -> Result<usize, Unresolved> {
    if let Some(i) = names.iter().position(|n| n == token) {
        return Ok(i);
    }
    let i: usize = token.parse().map_err(|_| Unresolved::Neither)?;
    if i < names.len() { Ok(i) } else { Err(Unresolved::OutOfRange(i)) }
}

/// The swept parameter's symbol: `V` for a speed sweep, `q` for a dynamic-pressure sweep.
pub fn swept_symbol(s: &Sweep) -> &'static str {
    match s {
        Sweep::Velocity { .. } => "V",
        Sweep::DynamicPressure { .. } => "q",
    }
}

/// A swept range in words (`V from 0.5 to 4 at density 1`, `… at density 1.1468e-7`), for
/// titles and reports.
pub fn sweep_text(s: &Sweep) -> String {
    let n = crate::numbers::sig;
    match *s {
        Sweep::DynamicPressure { velocity, q_min, q_max } => {
            format!("q from {} to {} at V = {}", n(q_min), n(q_max), n(velocity))
        }
        Sweep::Velocity { density, v_min, v_max } => {
            format!("V from {} to {} at density {}", n(v_min), n(v_max), n(density))
        }
    }
}
