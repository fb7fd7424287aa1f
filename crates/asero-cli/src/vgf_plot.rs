//! The `damping-frequency` figure of `asero flutter`, the same for every method: the V-g-f
//! table ([`VgfTable`]) drawn as `g` (left) and `f` in Hz (right) against the swept
//! variable (`V` for a speed sweep, `q` for a pressure sweep), one series per branch,
//! the two panels with the same series in the same order (so in the same colours).
//!
//! Axis ranges are those of interest, not of every root: the swept axis is the sweep's
//! range (a k-method branch runs to `V = ω b / k` far beyond it at small `k`), and the `g`
//! axis the branches' range of `g` widened to include `g = 0` and clipped to
//! `[−G_CLIP, G_CLIP]` (a p-k root near the real axis has `|g|` in the thousands). A
//! line that leaves the swept range is cut where it leaves; a line beyond the `g` range
//! is cut at the axes (asero-plot's fixed limits), the axis title says `clipped` and the
//! note under the chart names what runs beyond. Branches of real roots only (lag roots:
//! `g` is not defined) are not drawn; the panel title counts them. Flutter and divergence
//! points are marked (a diamond and a square) with their speed (or pressure) and frequency.

use asero_flutter::Sweep;
use asero_flutter::vgf::{GDefinition, VgfBranch, VgfMethod, VgfTable};
use asero_plot::{Content, Figure, Legend, Limits, Mark, MarkerShape, Panel, Series, Style};

/// The `g` axis is clipped to `[−G_CLIP, G_CLIP]`: structural damping of a few per cent
/// and the flutter crossing are what a V-g plot is read for (Nastran users plot about
/// this range; `|g| = 0.5` is a damping ratio of 25 %).
pub const G_CLIP: f64 = 0.5;

/// The most legend entries a 600-pixel-high panel holds; beyond, only the structural
/// modes are named (the other series are drawn unlabelled). The root locus of `plots`
/// uses it too.
pub const LEGEND_MAX: usize = 16;

/// What the caller knows about the figure besides the table.
pub struct VgfFigure<'a> {
    /// The model's name (title).
    pub model: &'a str,
    /// The swept range.
    pub sweep: Sweep,
    /// The units of speed and pressure (`model units` when the model states none).
    pub units: [&'static str; 3],
    /// Appended to the title (e.g. roots unstable at the start of the sweep).
    pub title_note: String,
    /// The report's flutter and divergence points, marked on both panels (their text in the
    /// frequency panel).
    pub points: Vec<PointMark>,
}

/// A flutter or divergence point of a report, as the figures mark it.
#[derive(Clone, Debug)]
pub struct PointMark {
    /// `flutter` or `divergence`.
    pub kind: &'static str,
    /// The branch (mode) it belongs to.
    pub branch: String,
    /// Its true airspeed.
    pub velocity: f64,
    /// Its dynamic pressure.
    pub q: f64,
    /// Its circular frequency, rad/s (0 for divergence).
    pub omega: f64,
}

impl PointMark {
    /// The point's place on the swept axis (`V` or `q`).
    pub fn x(&self, sweep: &Sweep) -> f64 {
        match sweep {
            Sweep::Velocity { .. } => self.velocity,
            Sweep::DynamicPressure { .. } => self.q,
        }
    }

    /// Its frequency in Hz.
    pub fn hz(&self) -> f64 {
        self.omega / (2.0 * std::f64::consts::PI)
    }

    /// The mark's text: `flutter mode 2: V = 302.5 m/s, 7.12 Hz` (`units`: speed,
    /// density, pressure as [`VgfFigure::units`]).
    pub fn label(&self, sweep: &Sweep, units: [&str; 3]) -> String {
        let at = match sweep {
            Sweep::Velocity { .. } => format!("V = {} {}", crate::numbers::sig_digits(self.velocity, 4), units[0]),
            Sweep::DynamicPressure { .. } => format!("q = {} {}", crate::numbers::sig_digits(self.q, 4), units[2]),
        };
        if self.kind == "flutter" {
            format!("{} {}: {at}, {} Hz", self.kind, self.branch, crate::numbers::sig_digits(self.hz(), 3))
        } else {
            format!("{} {}: {at}", self.kind, self.branch)
        }
    }

    /// The asero-plot mark at `(x, y)`: a diamond for flutter, a square for divergence.
    pub fn mark(&self, x: f64, y: f64, label: String) -> Mark {
        let shape = if self.kind == "flutter" { MarkerShape::Diamond } else { MarkerShape::Square };
        Mark { x, y, label, shape }
    }
}

/// A branch's points as `(x, g, f)`, in order, where `g` is defined.
fn branch_points(b: &VgfBranch, sweep: &Sweep) -> Vec<(f64, f64, f64)> {
    b.points
        .iter()
        .filter_map(|p| {
            let x = match sweep {
                Sweep::Velocity { .. } => p.velocity,
                Sweep::DynamicPressure { .. } => p.q,
            };
            let g = p.g?;
            [x, g, p.hz].iter().all(|v| v.is_finite()).then_some((x, g, p.hz))
        })
        .collect()
}

/// The polyline `pts` inside `lo ..= hi` in x: points outside are dropped, and where a
/// segment crosses a bound the crossing is inserted (so that the frequency panel's automatic
/// y range is that of the part drawn).
fn cut_x(pts: &[(f64, f64)], (lo, hi): (f64, f64)) -> Vec<(f64, f64)> {
    let inside = |p: &(f64, f64)| (lo..=hi).contains(&p.0);
    let mut out = Vec::with_capacity(pts.len());
    for (i, p) in pts.iter().enumerate() {
        if i > 0 {
            let a = pts[i - 1];
            // Crossings of the bounds between a and p, in the segment's order.
            let mut ts: Vec<f64> = [lo, hi]
                .iter()
                .filter(|&&bound| (a.0 - bound) * (p.0 - bound) < 0.0)
                .map(|&bound| (bound - a.0) / (p.0 - a.0))
                .collect();
            ts.sort_by(f64::total_cmp);
            for t in ts {
                out.push(((a.0 + t * (p.0 - a.0)).clamp(lo, hi), a.1 + t * (p.1 - a.1)));
            }
        }
        if inside(p) {
            out.push(*p);
        }
    }
    out
}

/// The `g` window: the range of `gs` widened to include 0, clipped to `±G_CLIP`; and
/// whether any value lies outside it.
fn g_window(gs: impl Iterator<Item = f64>) -> ((f64, f64), bool) {
    let (mut lo, mut hi) = (0.0_f64, 0.0_f64);
    for g in gs {
        (lo, hi) = (lo.min(g), hi.max(g));
    }
    let clipped = lo < -G_CLIP || hi > G_CLIP;
    ((lo.max(-G_CLIP), hi.min(G_CLIP)), clipped)
}

/// The y-axis title of the `g` panel.
fn g_title(def: GDefinition, clipped: bool) -> String {
    let what = match def {
        GDefinition::Root => "damping g = 2 Re p / |Im p|, g > 0 unstable",
        GDefinition::KMethod => "k-method damping g = Im Λ / Re Λ, g > 0 unstable",
        GDefinition::KMethodFixedSpeed => "Im z / Re z of the fixed-speed k method, 0 at neutral points",
    };
    if clipped { format!("{what}, clipped to ±{G_CLIP} (–)") } else { format!("{what} (–)") }
}

/// The `damping-frequency` figure of a V-g-f table (module doc). An error when no branch
/// has a point to draw in the swept range.
pub fn figure(table: &VgfTable, f: &VgfFigure) -> anyhow::Result<Figure> {
    let range = f.sweep.bounds();
    let (x_title, style) = (
        match f.sweep {
            Sweep::Velocity { .. } => format!("true airspeed V ({})", f.units[0]),
            Sweep::DynamicPressure { .. } => format!("dynamic pressure q ({})", f.units[2]),
        },
        if table.method == VgfMethod::Statespace { Style::Line } else { Style::LineAndMarkers },
    );
    // Per branch: (label, structural, g line, f line), cut to the swept range.
    let mut lines = Vec::new();
    let mut real_only = 0;
    for b in &table.branches {
        let pts = branch_points(b, &f.sweep);
        let g = cut_x(&pts.iter().map(|p| (p.0, p.1)).collect::<Vec<_>>(), range);
        let hz = cut_x(&pts.iter().map(|p| (p.0, p.2)).collect::<Vec<_>>(), range);
        if pts.is_empty() {
            real_only += 1;
        } else if !g.is_empty() {
            lines.push((b.branch.as_str(), matches!(b.origin, asero_flutter::Origin::Mode(_)), g, hz));
        }
    }
    if lines.is_empty() {
        anyhow::bail!("--plot: the {} method has no oscillatory root in the swept range to plot", table.method.name());
    }
    let (window, clipped) = g_window(lines.iter().flat_map(|l| l.2.iter().map(|p| p.1)));
    let structural_only = lines.len() > LEGEND_MAX;
    let (mut damping, mut frequency) = (Vec::new(), Vec::new());
    for (label, structural, g, hz) in &lines {
        let label = if structural_only && !structural { "" } else { label };
        damping.push(Series::new(label, g.clone(), style));
        frequency.push(Series::new(label, hz.clone(), style));
    }
    let damping_title = match real_only {
        0 => "damping".to_string(),
        n => format!("damping ({n} branch(es) of real roots only, no g: not drawn)"),
    };
    // The axes: the sweep's range in x (a k-method branch runs far beyond it at small k),
    // the g window (0 and the branches' g, within ±G_CLIP) padded by 5 % as asero-plot pads
    // an automatic range; what lies beyond is cut at the axes and counted in the note.
    let x_limits = Limits::Fixed { min: range.0, max: range.1 };
    let w = (window.1 - window.0).max(1e-3);
    let g_limits = Limits::Fixed { min: window.0 - 0.05 * w, max: window.1 + 0.05 * w };
    let mut g_panel =
        Panel::new(damping_title, x_title.clone(), g_title(table.g_definition, clipped), Content::Lines(damping));
    (g_panel.legend, g_panel.x_limits, g_panel.y_limits) = (Legend::Auto, x_limits, g_limits);
    let mut f_panel = Panel::new("frequency", x_title, "frequency f (Hz)", Content::Lines(frequency));
    (f_panel.legend, f_panel.x_limits) = (Legend::Hidden, x_limits);
    // Flutter and divergence points: at g = 0 in the damping panel (all on one line, where
    // texts would collide: symbols only) and at their frequency, with their text, in the
    // frequency panel.
    for p in &f.points {
        let x = p.x(&f.sweep);
        g_panel.marks.push(p.mark(x, 0.0, String::new()));
        f_panel.marks.push(p.mark(x, p.hz(), p.label(&f.sweep, f.units)));
    }
    Ok(Figure::new(
        format!("{}: V-g-f ({} method){}", f.model, table.method.name(), f.title_note),
        vec![g_panel, f_panel],
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cut_line_ends_on_the_bounds() {
        let pts = [(0.0, 0.0), (2.0, 2.0), (4.0, -2.0)];
        // x in [1, 3]: the crossings at x = 1 (y = 1) and x = 3 (y = 0) are inserted.
        assert_eq!(cut_x(&pts, (1.0, 3.0)), [(1.0, 1.0), (2.0, 2.0), (3.0, 0.0)]);
    }

    #[test]
    fn the_g_window_includes_zero_and_is_clipped() {
        assert_eq!(g_window([-0.1, -0.05].into_iter()), ((-0.1, 0.0), false));
        assert_eq!(g_window([-65000.0, 0.2].into_iter()), ((-G_CLIP, 0.2), true));
    }
}
