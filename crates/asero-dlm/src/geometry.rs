//! Panels, their division into boxes, and the lattice of boxes.

use crate::DlmError;
use serde::{Deserialize, Serialize};

/// Box division of one edge of a panel: counts with spacing.
///
/// The fractions run along the edge from 0 (the root for `spanwise`, the leading edge for
/// `chordwise`) to 1 (the tip, the trailing edge); box `i` lies between fractions `i` and
/// `i + 1`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Division {
    /// `n` equal boxes: fractions `i / n`.
    Uniform(usize),
    /// `n` boxes with cosine spacing, fine at both ends: fractions `(1 − cos(π i / n)) / 2`.
    Cosine(usize),
    /// Explicit fractions: the first is 0, the last 1, strictly increasing; `len − 1` boxes.
    Fractions(Vec<f64>),
}

impl Division {
    /// The box boundaries as fractions of the edge, from 0 to 1.
    pub fn fractions(&self, panel: &str, field: &'static str) -> Result<Vec<f64>, DlmError> {
        let empty = || DlmError::EmptyDivision { panel: panel.to_string(), field };
        match self {
            Division::Uniform(0) | Division::Cosine(0) => Err(empty()),
            Division::Uniform(n) => Ok((0..=*n).map(|i| i as f64 / *n as f64).collect()),
            Division::Cosine(n) => Ok((0..=*n)
                .map(|i| {
                    if i == 0 {
                        0.0
                    } else if i == *n {
                        1.0
                    } else {
                        0.5 * (1.0 - (std::f64::consts::PI * i as f64 / *n as f64).cos())
                    }
                })
                .collect()),
            Division::Fractions(f) => {
                let bad =
                    |reason| DlmError::BadFractions { panel: panel.to_string(), field, fractions: f.clone(), reason };
                if f.len() < 2 {
                    return Err(if f.is_empty() { empty() } else { bad("need at least two fractions (0 and 1)") });
                }
                if f.iter().any(|v| !v.is_finite()) {
                    return Err(bad("every fraction must be finite"));
                }
                if f[0] != 0.0 {
                    return Err(bad("the first fraction must be 0"));
                }
                if f[f.len() - 1] != 1.0 {
                    return Err(bad("the last fraction must be 1"));
                }
                if f.windows(2).any(|w| w[1] <= w[0]) {
                    return Err(bad("fractions must increase strictly"));
                }
                Ok(f.clone())
            }
        }
    }
}

/// A flat trapezoidal lifting surface in the `z = 0` plane.
///
/// Axes: `x` streamwise (aft), `y` spanwise (towards the right wing tip), `z` up. The root
/// and tip edges are streamwise; `y_tip > y_root`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Panel {
    /// Name, used in error messages.
    pub name: String,
    /// Leading edge of the root chord, `(x, y)`.
    pub root_leading_edge: [f64; 2],
    /// Root chord (streamwise), > 0.
    pub root_chord: f64,
    /// Leading edge of the tip chord, `(x, y)`, `y_tip > y_root`.
    pub tip_leading_edge: [f64; 2],
    /// Tip chord (streamwise), >= 0.
    pub tip_chord: f64,
    /// Division of the span into strips.
    pub spanwise: Division,
    /// Division of each strip's chord into boxes (fractions of the local chord).
    pub chordwise: Division,
}

/// One box of the lattice: a trapezoid with streamwise side edges.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DlmBox {
    /// Index of its panel in the slice given to [`Lattice::new`].
    pub panel: usize,
    /// Spanwise index in its panel (0 at the root).
    pub span_index: usize,
    /// Chordwise index in its panel (0 at the leading edge).
    pub chord_index: usize,
    /// Corners `(x, y)`: inboard leading edge, outboard leading edge, outboard trailing
    /// edge, inboard trailing edge.
    pub corners: [[f64; 2]; 4],
    /// Quarter-chord point at mid-span: where the doublet line's middle and the box force
    /// act.
    pub doublet: [f64; 2],
    /// Three-quarter-chord point at mid-span: where the normalwash is imposed.
    pub collocation: [f64; 2],
    /// Area, `chord · width`.
    pub area: f64,
    /// Streamwise chord at mid-span.
    pub chord: f64,
    /// Spanwise width.
    pub width: f64,
    /// Ends of the doublet line (the box's quarter-chord line), inboard then outboard.
    pub doublet_line: [[f64; 2]; 2],
}

/// The boxes of a set of panels, in panel order; within a panel strip by strip from the
/// root, and in each strip from the leading edge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Lattice {
    /// The boxes.
    pub boxes: Vec<DlmBox>,
    /// Panel names, by panel index.
    pub panel_names: Vec<String>,
    /// For each panel, the range of its boxes in `boxes`.
    pub panel_ranges: Vec<std::ops::Range<usize>>,
}

fn finite(panel: &str, field: &'static str, value: f64) -> Result<(), DlmError> {
    if value.is_finite() { Ok(()) } else { Err(DlmError::NotFinite { panel: panel.to_string(), field, value }) }
}

impl Lattice {
    /// Divides the panels into boxes. Fails on a non-finite field, an empty division, bad
    /// fractions, or a box of zero or negative area (naming the panel and the box).
    pub fn new(panels: &[Panel]) -> Result<Lattice, DlmError> {
        if panels.is_empty() {
            return Err(DlmError::NoPanels);
        }
        let mut boxes = Vec::new();
        let mut panel_ranges = Vec::new();
        for (ip, p) in panels.iter().enumerate() {
            let name = p.name.as_str();
            finite(name, "root_leading_edge.x", p.root_leading_edge[0])?;
            finite(name, "root_leading_edge.y", p.root_leading_edge[1])?;
            finite(name, "tip_leading_edge.x", p.tip_leading_edge[0])?;
            finite(name, "tip_leading_edge.y", p.tip_leading_edge[1])?;
            finite(name, "root_chord", p.root_chord)?;
            finite(name, "tip_chord", p.tip_chord)?;
            let eta = p.spanwise.fractions(name, "spanwise")?;
            let xi = p.chordwise.fractions(name, "chordwise")?;
            let [xr, yr] = p.root_leading_edge;
            let [xt, yt] = p.tip_leading_edge;
            // Point at span fraction e, chord fraction c.
            let at = |e: f64, c: f64| -> [f64; 2] {
                let le = xr + e * (xt - xr);
                let chord = p.root_chord + e * (p.tip_chord - p.root_chord);
                [le + c * chord, yr + e * (yt - yr)]
            };
            let start = boxes.len();
            for s in 0..eta.len() - 1 {
                let (e0, e1) = (eta[s], eta[s + 1]);
                for c in 0..xi.len() - 1 {
                    let (c0, c1) = (xi[c], xi[c + 1]);
                    let corners = [at(e0, c0), at(e1, c0), at(e1, c1), at(e0, c1)];
                    let width = corners[1][1] - corners[0][1];
                    let chord_in = corners[3][0] - corners[0][0];
                    let chord_out = corners[2][0] - corners[1][0];
                    let chord = 0.5 * (chord_in + chord_out);
                    let area = chord * width;
                    if !(area > 0.0 && width > 0.0 && chord > 0.0) {
                        return Err(DlmError::DegenerateBox {
                            panel: name.to_string(),
                            span_index: s,
                            chord_index: c,
                            area,
                            width,
                            chord,
                        });
                    }
                    let quarter =
                        |a: [f64; 2], b: [f64; 2], f: f64| [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
                    let line_in = quarter(corners[0], corners[3], 0.25);
                    let line_out = quarter(corners[1], corners[2], 0.25);
                    let mid = |a: [f64; 2], b: [f64; 2]| [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
                    let doublet = mid(line_in, line_out);
                    let colloc = mid(quarter(corners[0], corners[3], 0.75), quarter(corners[1], corners[2], 0.75));
                    boxes.push(DlmBox {
                        panel: ip,
                        span_index: s,
                        chord_index: c,
                        corners,
                        doublet,
                        collocation: colloc,
                        area,
                        chord,
                        width,
                        doublet_line: [line_in, line_out],
                    });
                }
            }
            panel_ranges.push(start..boxes.len());
        }
        Ok(Lattice { boxes, panel_names: panels.iter().map(|p| p.name.clone()).collect(), panel_ranges })
    }

    /// Number of boxes.
    pub fn len(&self) -> usize {
        self.boxes.len()
    }

    /// Whether there are no boxes (never true for a lattice built by [`Lattice::new`]).
    pub fn is_empty(&self) -> bool {
        self.boxes.is_empty()
    }

    /// Total area of the boxes (the planform area of the panels given).
    pub fn area(&self) -> f64 {
        self.boxes.iter().map(|b| b.area).sum()
    }
}
