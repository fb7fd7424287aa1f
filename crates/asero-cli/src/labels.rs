//! Names and derived quantities that the reports and the plots share.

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
