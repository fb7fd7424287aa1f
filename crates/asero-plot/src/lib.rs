//! Plots as SVG text and PNG bytes, from plain data: no file I/O, no aeroelasticity.
//!
//! `asero-plot` is a leaf of the layers (it depends on no other asero crate): the CLI turns
//! root loci, V-g/V-f curves, fit comparisons and the study's error tables into a
//! [`Figure`], and writes what [`to_svg`] and [`to_png`] return. A figure is one or more
//! [`Panel`]s side by side, each either line/marker [`Series`] of `(x, y)` points
//! ([`Content::Lines`]) or grouped bars over named categories ([`Content::Bars`]), with a
//! title, axis titles and a legend of the series labels.
//!
//! Drawing is done by [`plotters`] (its SVG and bitmap backends). Text in a PNG comes from a
//! font embedded in the crate (a subset of DejaVu Sans, `src/font/LICENSE.txt`), through
//! plotters' `ab_glyph` feature: no system fonts or fontconfig are needed. The SVG names
//! the `sans-serif` family and leaves the text to the viewer.
//!
//! What the SVG holds, for those who read it back (the tests do): every line series is one
//! `<polyline>` stroked in its series' colour ([`series_color`]; the grid and axes are
//! grey and black polylines), every marker one `<circle>`, every bar one `<rect>` filled
//! with its series' colour, every legend sample a `<rect>` filled likewise.
//!
//! ```
//! use asero_plot::{Content, Figure, Panel, Series, Style};
//!
//! let parabola = Series::new("x^2", (0..=10).map(|i| (i as f64, (i * i) as f64)).collect(), Style::Line);
//! let figure = Figure::new("a parabola", vec![Panel::new("", "x", "y", Content::Lines(vec![parabola]))]);
//! let svg = asero_plot::to_svg(&figure)?;
//! assert!(svg.starts_with("<svg") && svg.contains("stroke=\"#1F77B4\"")); // series 0's colour
//! let png = asero_plot::to_png(&figure)?;
//! assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
//! # Ok::<(), asero_plot::PlotError>(())
//! ```

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::sync::Once;

/// The embedded font (a subset of DejaVu Sans; licence in `src/font/LICENSE.txt`).
const FONT: &[u8] = include_bytes!("font/DejaVuSans-subset.ttf");
/// The family name the font is registered under, and the one the SVG names.
const FAMILY: &str = "sans-serif";

/// The colours series take in turn (Matplotlib's "tab10" palette, which stays legible for
/// the common forms of colour blindness), as `(r, g, b)`.
pub const PALETTE: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

/// The colour of the series with index `i` in its panel: [`PALETTE`] in turn.
pub fn series_color(i: usize) -> (u8, u8, u8) {
    PALETTE[i % PALETTE.len()]
}

/// Why a figure could not be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// The figure has no panels.
    #[error("the figure '{figure}' has no panels")]
    NoPanels {
        /// The figure's title.
        figure: String,
    },
    /// A panel has nothing to draw (no series, no points, or no bar values).
    #[error("panel {panel} ('{title}'): nothing to draw")]
    Empty {
        /// Index of the panel (0-based).
        panel: usize,
        /// Its title.
        title: String,
    },
    /// A coordinate is NaN or infinite.
    #[error("panel {panel}, series '{series}', point {point}: coordinate ({x}, {y}) is not finite")]
    NonFinite {
        /// Index of the panel (0-based).
        panel: usize,
        /// The series' label.
        series: String,
        /// Index of the point (0-based; for bars, the category).
        point: usize,
        /// Its x (for bars, the category index).
        x: f64,
        /// Its y.
        y: f64,
    },
    /// A bar series has another number of values than the panel has categories.
    #[error("panel {panel}, bar series '{series}': {found} values for {expected} categories")]
    BarCount {
        /// Index of the panel (0-based).
        panel: usize,
        /// The series' label.
        series: String,
        /// Number of categories.
        expected: usize,
        /// Number of values.
        found: usize,
    },
    /// The image size is too small to hold a plot.
    #[error("image size {width} x {height} is too small (at least {MIN_SIZE} x {MIN_SIZE} pixels per panel)")]
    TooSmall {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    /// The drawing backend or the PNG encoder failed (a bug or an out-of-memory, not bad
    /// data: the data are checked before drawing).
    #[error("drawing failed: {0}")]
    Backend(String),
}

/// Smallest width and height of a panel, in pixels.
pub const MIN_SIZE: u32 = 160;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Style {
    /// A line through the points in order (one `<polyline>` in SVG).
    #[default]
    Line,
    /// A circle at each point, no line (one `<circle>` per point).
    Markers,
    /// Both.
    LineAndMarkers,
}

/// One labelled series of `(x, y)` points.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Series {
    /// The legend label; an empty label draws the series without a legend entry.
    pub label: String,
    /// The points, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Line, markers or both.
    pub style: Style,
}

impl Series {
    /// A series.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Series {
        Series { label: label.into(), points, style }
    }
}

/// One labelled series of a bar chart: one value per category, `None` for no bar.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct BarSeries {
    /// The legend label.
    pub label: String,
    /// One value per category of the panel.
    pub values: Vec<Option<f64>>,
}

/// Grouped bars: in each category, one bar per series side by side, from 0 to the value.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Bars {
    /// The category names along x, in order.
    pub categories: Vec<String>,
    /// The series.
    pub series: Vec<BarSeries>,
}

/// What a panel shows.
#[derive(Clone, Debug, PartialEq)]
pub enum Content {
    /// Line and marker series on linear axes.
    Lines(Vec<Series>),
    /// Grouped bars over categories.
    Bars(Bars),
}

/// Whether a panel draws its legend.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Legend {
    /// In the upper right corner (default).
    #[default]
    UpperRight,
    /// In the upper left corner.
    UpperLeft,
    /// In the lower right corner.
    LowerRight,
    /// No legend.
    Hidden,
}

/// Where a line panel labels its x axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum XTicks {
    /// At round numbers of plotters' choosing (default).
    #[default]
    Auto,
    /// At whole numbers only: for an x that counts something (a number of lags, of modes).
    Integers,
    /// A logarithmic axis: the x values are `log10` of the quantity, labelled at the
    /// decades as the quantity itself (`0.1`, `1`, `10`, …), e.g. frequency in a Bode plot.
    Log10,
}

/// One chart: axes, series, legend.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Title above the chart (may be empty).
    pub title: String,
    /// Title of the x axis.
    pub x_label: String,
    /// Title of the y axis.
    pub y_label: String,
    /// The data.
    pub content: Content,
    /// Where the legend goes (default upper right).
    pub legend: Legend,
    /// Where the x axis is labelled (line panels; bars label their categories).
    pub x_ticks: XTicks,
}

impl Panel {
    /// A panel with the legend in the upper right corner.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        content: Content,
    ) -> Panel {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            content,
            legend: Legend::default(),
            x_ticks: XTicks::default(),
        }
    }
}

/// A figure: a title and panels side by side.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Title at the top (may be empty).
    pub title: String,
    /// The panels, left to right.
    pub panels: Vec<Panel>,
    /// Width in pixels (SVG user units). Default of [`Figure::new`]: 800 per panel.
    pub width: u32,
    /// Height in pixels. Default of [`Figure::new`]: 600.
    pub height: u32,
}

impl Figure {
    /// A figure of 800 × 600 pixels per panel.
    pub fn new(title: impl Into<String>, panels: Vec<Panel>) -> Figure {
        let n = panels.len().max(1) as u32;
        Figure { title: title.into(), panels, width: 800 * n, height: 600 }
    }
}

/// The figure as an SVG document.
pub fn to_svg(figure: &Figure) -> Result<String, PlotError> {
    let ranges = check(figure)?;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (figure.width, figure.height)).into_drawing_area();
        draw(&root, figure, &ranges)?;
        root.present().map_err(backend)?;
    }
    Ok(out)
}

/// The figure as a PNG image (8-bit RGB, `width × height` pixels).
pub fn to_png(figure: &Figure) -> Result<Vec<u8>, PlotError> {
    let ranges = check(figure)?;
    let (w, h) = (figure.width, figure.height);
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        draw(&root, figure, &ranges)?;
        root.present().map_err(backend)?;
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(|e| PlotError::Backend(e.to_string()))?;
        writer.write_image_data(&rgb).map_err(|e| PlotError::Backend(e.to_string()))?;
    }
    Ok(out)
}

fn backend<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> PlotError {
    PlotError::Backend(e.to_string())
}

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is a constant of the crate; a failure here is a build defect.
        assert!(plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok(), "the embedded font parses");
    });
}

/// The axis ranges of one panel: `x0..x1`, `y0..y1`.
type Range = ((f64, f64), (f64, f64));

/// Checks the data; returns each panel's axis ranges.
fn check(figure: &Figure) -> Result<Vec<Range>, PlotError> {
    if figure.panels.is_empty() {
        return Err(PlotError::NoPanels { figure: figure.title.clone() });
    }
    let n = figure.panels.len() as u32;
    if figure.width < MIN_SIZE * n || figure.height < MIN_SIZE {
        return Err(PlotError::TooSmall { width: figure.width, height: figure.height });
    }
    let mut ranges = Vec::with_capacity(figure.panels.len());
    for (p, panel) in figure.panels.iter().enumerate() {
        let empty = || PlotError::Empty { panel: p, title: panel.title.clone() };
        let mut xs = (f64::INFINITY, f64::NEG_INFINITY);
        let mut ys = (f64::INFINITY, f64::NEG_INFINITY);
        let grow = |r: &mut (f64, f64), v: f64| {
            r.0 = r.0.min(v);
            r.1 = r.1.max(v);
        };
        match &panel.content {
            Content::Lines(series) => {
                for s in series {
                    for (i, &(x, y)) in s.points.iter().enumerate() {
                        if !(x.is_finite() && y.is_finite()) {
                            return Err(PlotError::NonFinite { panel: p, series: s.label.clone(), point: i, x, y });
                        }
                        grow(&mut xs, x);
                        grow(&mut ys, y);
                    }
                }
                if xs.0 > xs.1 {
                    return Err(empty());
                }
                ranges.push((pad(xs), pad(ys)));
            }
            Content::Bars(bars) => {
                let nc = bars.categories.len();
                for s in &bars.series {
                    if s.values.len() != nc {
                        return Err(PlotError::BarCount {
                            panel: p,
                            series: s.label.clone(),
                            expected: nc,
                            found: s.values.len(),
                        });
                    }
                    for (i, v) in s.values.iter().enumerate() {
                        if let Some(v) = *v {
                            if !v.is_finite() {
                                return Err(PlotError::NonFinite {
                                    panel: p,
                                    series: s.label.clone(),
                                    point: i,
                                    x: i as f64,
                                    y: v,
                                });
                            }
                            grow(&mut ys, v);
                        }
                    }
                }
                if ys.0 > ys.1 {
                    return Err(empty());
                }
                // Bars start at zero, so zero is on the axis.
                grow(&mut ys, 0.0);
                ranges.push(((-0.5, nc as f64 - 0.5), pad(ys)));
            }
        }
    }
    Ok(ranges)
}

/// The range widened by 5 % on each side (a point range by 1, or 10 % of its value).
fn pad((lo, hi): (f64, f64)) -> (f64, f64) {
    let span = hi - lo;
    if span > 0.0 && span.is_finite() {
        (lo - 0.05 * span, hi + 0.05 * span)
    } else {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - d, hi + d)
    }
}

fn color(i: usize) -> RGBColor {
    let (r, g, b) = series_color(i);
    RGBColor(r, g, b)
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, figure: &Figure, ranges: &[Range]) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    register_font();
    root.fill(&WHITE).map_err(backend)?;
    let area = if figure.title.is_empty() {
        root.clone()
    } else {
        root.titled(&figure.title, (FAMILY, 24)).map_err(backend)?
    };
    let areas = area.split_evenly((1, figure.panels.len()));
    for ((panel, area), range) in figure.panels.iter().zip(&areas).zip(ranges) {
        draw_panel(area, panel, *range)?;
    }
    Ok(())
}

/// A number for an axis label on an axis of width `span`: plain for moderate magnitudes,
/// else exponential; zero when it is round-off of the axis' key-point arithmetic.
fn tick(v: f64, span: f64) -> String {
    let a = v.abs();
    if a <= 1e-9 * span {
        "0".into()
    } else if (1e-3..1e5).contains(&a) {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" { "0".into() } else { s.to_string() }
    } else {
        format!("{v:.2e}")
    }
}

/// A legend entry's sample: a small filled rectangle of the series' colour.
fn legend_sample(c: RGBColor) -> impl Fn((i32, i32)) -> Rectangle<(i32, i32)> {
    move |(x, y)| Rectangle::new([(x, y - 4), (x + 16, y + 4)], c.filled())
}

/// The legend box of a chart at `position` (none when `None`).
fn draw_legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    position: Option<SeriesLabelPosition>,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let Some(pos) = position else { return Ok(()) };
    chart
        .configure_series_labels()
        .position(pos)
        .label_font((FAMILY, 13))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(backend)
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel, range: Range) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let ((x0, x1), (y0, y1)) = range;
    let mut builder = ChartBuilder::on(area);
    builder.margin(12).x_label_area_size(48).y_label_area_size(76);
    if !panel.title.is_empty() {
        builder.caption(&panel.title, (FAMILY, 18));
    }
    let legend_position = match panel.legend {
        Legend::UpperRight => Some(SeriesLabelPosition::UpperRight),
        Legend::UpperLeft => Some(SeriesLabelPosition::UpperLeft),
        Legend::LowerRight => Some(SeriesLabelPosition::LowerRight),
        Legend::Hidden => None,
    };
    let fmt_x = |v: &f64| tick(*v, x1 - x0);
    let fmt_y = |v: &f64| tick(*v, y1 - y0);
    // Whole numbers named, the key points between them left blank.
    let fmt_integer = |v: &f64| if (v - v.round()).abs() < 1e-9 { tick(v.round(), x1 - x0) } else { String::new() };
    let fmt_decade = |v: &f64| {
        if (v - v.round()).abs() < 1e-9 {
            let d = 10f64.powf(v.round());
            tick(d, d)
        } else {
            String::new()
        }
    };
    match &panel.content {
        Content::Lines(series) => {
            let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(backend)?;
            let mut mesh = chart.configure_mesh();
            mesh.x_desc(panel.x_label.as_str())
                .y_desc(panel.y_label.as_str())
                .y_label_formatter(&fmt_y)
                .label_style((FAMILY, 13))
                .axis_desc_style((FAMILY, 15))
                .light_line_style(RGBColor(235, 235, 235));
            match panel.x_ticks {
                XTicks::Auto => mesh.x_label_formatter(&fmt_x),
                // As for bars: with at most (whole numbers in range) + 2 key points, plotters
                // puts them on the whole numbers (or halves, for a narrow range), and at most
                // 20 keep the labels apart.
                XTicks::Integers => {
                    let whole = (x1.floor() - x0.ceil()).max(0.0) as usize + 1;
                    mesh.x_labels((whole + 2).min(20)).x_label_formatter(&fmt_integer)
                }
                XTicks::Log10 => {
                    let whole = (x1.floor() - x0.ceil()).max(0.0) as usize + 1;
                    mesh.x_labels((whole + 2).min(20)).x_label_formatter(&fmt_decade)
                }
            };
            mesh.draw().map_err(backend)?;
            for (i, s) in series.iter().enumerate() {
                let c = color(i);
                // One legend entry per labelled series (an unlabelled one gets none).
                let mut needs_entry = !s.label.is_empty();
                if matches!(s.style, Style::Line | Style::LineAndMarkers) {
                    let a = chart
                        .draw_series(LineSeries::new(s.points.iter().copied(), c.stroke_width(2)))
                        .map_err(backend)?;
                    if needs_entry {
                        a.label(s.label.as_str()).legend(legend_sample(c));
                        needs_entry = false;
                    }
                }
                if matches!(s.style, Style::Markers | Style::LineAndMarkers) {
                    let a =
                        chart.draw_series(s.points.iter().map(|&p| Circle::new(p, 4, c.filled()))).map_err(backend)?;
                    if needs_entry {
                        a.label(s.label.as_str()).legend(legend_sample(c));
                    }
                }
            }
            if !series.is_empty() {
                draw_legend(&mut chart, legend_position)?;
            }
        }
        Content::Bars(bars) => {
            let nc = bars.categories.len();
            let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(backend)?;
            let cat = |v: &f64| {
                let i = v.round();
                if (v - i).abs() < 1e-9 && i >= 0.0 && (i as usize) < nc {
                    bars.categories[i as usize].clone()
                } else {
                    String::new()
                }
            };
            chart
                .configure_mesh()
                .x_desc(panel.x_label.as_str())
                .y_desc(panel.y_label.as_str())
                // With at most nc + 2 labels over a range of width nc the key points fall
                // on the integers (or halves, for one category), and only integers are named.
                .x_labels(nc + 2)
                .x_label_formatter(&cat)
                .y_label_formatter(&fmt_y)
                .label_style((FAMILY, 13))
                .axis_desc_style((FAMILY, 15))
                .light_line_style(RGBColor(235, 235, 235))
                .disable_x_mesh()
                .draw()
                .map_err(backend)?;
            let ns = bars.series.len().max(1) as f64;
            // Each category's group of bars fills 80 % of its unit width.
            let width = 0.8 / ns;
            for (j, s) in bars.series.iter().enumerate() {
                let c = color(j);
                let rects = s.values.iter().enumerate().filter_map(|(i, v)| {
                    v.map(|v| {
                        let left = i as f64 - 0.4 + j as f64 * width;
                        Rectangle::new([(left, 0.0), (left + width, v)], c.filled())
                    })
                });
                let a = chart.draw_series(rects).map_err(backend)?;
                a.label(s.label.as_str()).legend(legend_sample(c));
            }
            chart.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], BLACK.stroke_width(1))).map_err(backend)?;
            if !bars.series.is_empty() {
                draw_legend(&mut chart, legend_position)?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(0.0, 1.0), "0");
        assert_eq!(tick(-1.11e-16, 1.8), "0");
        assert_eq!(tick(2.5, 1.0), "2.5");
        assert_eq!(tick(-0.00001, 1e-4), "-1.00e-5");
        assert_eq!(tick(1000.0, 1.0), "1000");
    }

    /// Integer ticks name whole numbers only (plotters writes a text's content on a line of
    /// its own).
    #[test]
    fn integer_ticks_name_whole_numbers() {
        let s = Series::new("", (3..=8).map(|n| (n as f64, 1.0 / n as f64)).collect(), Style::Line);
        let panel = Panel { x_ticks: XTicks::Integers, ..Panel::new("", "n", "y", Content::Lines(vec![s])) };
        let svg = to_svg(&Figure::new("", vec![panel])).unwrap();
        let texts: Vec<&str> = svg.lines().map(str::trim).collect();
        for n in 3..=8 {
            assert!(texts.contains(&n.to_string().as_str()), "no tick {n}");
        }
        assert!(!texts.iter().any(|t| ["3.5", "4.5", "7.5"].contains(t)), "a half-integer tick");
    }

    #[test]
    fn padding_keeps_the_data_inside() {
        let (lo, hi) = pad((1.0, 3.0));
        assert!(lo < 1.0 && hi > 3.0);
        let (lo, hi) = pad((2.0, 2.0));
        assert!(lo < 2.0 && hi > 2.0);
    }
}
