//! The SVG and PNG of figures: well-formed, one element per series / marker / bar as the
//! crate documents, PNGs of the requested size; bad data are typed errors.

use asero_plot::{
    BarSeries, Bars, Content, Figure, Legend, Panel, PlotError, Series, Style, series_color, to_png, to_svg,
};

fn circle(n: usize, r: f64) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64 * std::f64::consts::TAU;
            (r * t.cos(), r * t.sin())
        })
        .collect()
}

/// Counts elements named `tag` in an SVG document (parsed as XML, so a malformed document
/// fails here), optionally only those with `attr = value`.
fn count(svg: &str, tag: &str, attr: Option<(&str, &str)>) -> usize {
    let doc = roxmltree::Document::parse(svg).expect("the SVG is well-formed XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.tag_name().name() == tag)
        .filter(|n| attr.is_none_or(|(a, v)| n.attribute(a) == Some(v)))
        .count()
}

/// Polylines stroked in a series colour: the series' lines (the grid and axes are grey and
/// black).
fn series_lines(svg: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).expect("the SVG is well-formed XML");
    let palette: Vec<String> = (0..asero_plot::PALETTE.len()).map(hex).collect();
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter(|n| n.attribute("stroke").is_some_and(|c| palette.iter().any(|p| p == c)))
        .count()
}

fn hex(i: usize) -> String {
    let (r, g, b) = series_color(i);
    format!("#{r:02X}{g:02X}{b:02X}")
}

fn lines(n_series: usize) -> Figure {
    let series =
        (0..n_series).map(|i| Series::new(format!("branch {i}"), circle(50, 1.0 + i as f64), Style::Line)).collect();
    Figure::new("loci", vec![Panel::new("root locus", "Re", "Im", Content::Lines(series))])
}

#[test]
fn one_polyline_per_line_series() {
    // 12 series: more than the palette, so colours repeat; the count must not care.
    for n in [1, 3, 12] {
        let svg = to_svg(&lines(n)).unwrap();
        assert_eq!(series_lines(&svg), n, "{n} series");
        assert_eq!(count(&svg, "circle", None), 0);
        // Each series' legend sample is a filled rect of its colour.
        assert_eq!(count(&svg, "rect", Some(("fill", &hex(0)))), n.div_ceil(10));
    }
}

#[test]
fn an_unlabelled_series_is_drawn_without_a_legend_entry() {
    let mut fig = lines(3);
    let Content::Lines(series) = &mut fig.panels[0].content else { unreachable!() };
    series[1].label.clear();
    let svg = to_svg(&fig).unwrap();
    assert_eq!(series_lines(&svg), 3);
    assert_eq!(count(&svg, "rect", Some(("fill", &hex(0)))), 1);
    assert_eq!(count(&svg, "rect", Some(("fill", &hex(1)))), 0, "no legend sample for the unlabelled series");
    assert_eq!(count(&svg, "rect", Some(("fill", &hex(2)))), 1);
}

#[test]
fn markers_are_circles_and_labels_are_text() {
    let pts = vec![(0.0, 1.0), (0.5, 2.0), (1.0, 0.5)];
    let fig = Figure::new(
        "",
        vec![Panel::new(
            "Re Q",
            "k",
            "Re",
            Content::Lines(vec![
                Series::new("tabulated", pts.clone(), Style::Markers),
                Series::new("fit", pts.clone(), Style::Line),
                Series::new("both", pts.clone(), Style::LineAndMarkers),
            ]),
        )],
    );
    let svg = to_svg(&fig).unwrap();
    assert_eq!(series_lines(&svg), 2);
    assert_eq!(count(&svg, "circle", None), 2 * pts.len());
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect();
    for want in ["tabulated", "fit", "both", "Re Q", "k"] {
        assert!(texts.iter().any(|t| t == want), "no text '{want}' in {texts:?}");
    }
}

#[test]
fn one_rect_per_bar_and_missing_bars_are_left_out() {
    let bars = Bars {
        categories: vec!["1".into(), "2".into(), "3".into()],
        series: vec![
            BarSeries { label: "truncation".into(), values: vec![Some(-0.03), Some(1.15), Some(0.91)] },
            BarSeries { label: "static".into(), values: vec![Some(0.01), None, Some(-0.54)] },
            BarSeries { label: "dynamic".into(), values: vec![None, None, Some(-0.006)] },
        ],
    };
    let fig =
        Figure::new("errors", vec![Panel::new("q_f", "eliminated modes", "error %", Content::Bars(bars.clone()))]);
    let svg = to_svg(&fig).unwrap();
    for (j, s) in bars.series.iter().enumerate() {
        let present = s.values.iter().filter(|v| v.is_some()).count();
        // The bars plus the legend sample.
        assert_eq!(count(&svg, "rect", Some(("fill", &hex(j)))), present + 1, "series {}", s.label);
    }
    // No series lines in a bar chart.
    assert_eq!(series_lines(&svg), 0);
}

#[test]
fn panels_side_by_side_and_png_of_the_requested_size() {
    let mut fig = lines(2);
    let p = fig.panels[0].clone();
    fig.panels.push(Panel { legend: Legend::Hidden, ..p });
    fig.width = 1000;
    fig.height = 420;
    let svg = to_svg(&fig).unwrap();
    assert_eq!(series_lines(&svg), 4);
    let doc = roxmltree::Document::parse(&svg).unwrap();
    assert_eq!(doc.root_element().attribute("width"), Some("1000"));
    assert_eq!(doc.root_element().attribute("height"), Some("420"));

    let png = to_png(&fig).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let decoder = png::Decoder::new(std::io::Cursor::new(&png));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (1000, 420));
    // Not a blank image: the series colours appear among the pixels.
    let rgb = &buf[..info.buffer_size()];
    let (r, g, b) = series_color(1);
    assert!(rgb.chunks(3).any(|p| p == [r, g, b]), "no pixel of series 1's colour");
}

#[test]
fn png_text_uses_the_embedded_font() {
    // The same figure with and without a title: the title's glyphs change dark pixels in
    // the top band (the embedded font rasterizes; with no font nothing would be drawn).
    let dark = |fig: &Figure| {
        let png = to_png(fig).unwrap();
        let mut reader = png::Decoder::new(std::io::Cursor::new(&png)).read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        let w = info.width as usize;
        buf[..w * 3 * 30].chunks(3).filter(|p| p.iter().all(|&c| c < 100)).count()
    };
    let mut fig = lines(1);
    fig.title = String::new();
    let without = dark(&fig);
    fig.title = "Title with glyphs".into();
    let with = dark(&fig);
    assert!(with > without + 50, "title pixels: {with} vs {without}");
}

#[test]
fn bad_data_are_typed_errors() {
    let mut fig = lines(2);
    if let Content::Lines(s) = &mut fig.panels[0].content {
        s[1].points[7].1 = f64::NAN;
    }
    assert!(
        matches!(to_svg(&fig), Err(PlotError::NonFinite { panel: 0, point: 7, ref series, .. }) if series == "branch 1")
    );
    let empty = Figure::new("e", vec![Panel::new("", "", "", Content::Lines(vec![]))]);
    assert!(matches!(to_png(&empty), Err(PlotError::Empty { panel: 0, .. })));
    assert!(matches!(to_svg(&Figure::new("none", vec![])), Err(PlotError::NoPanels { .. })));
    let bars = Bars {
        categories: vec!["1".into()],
        series: vec![BarSeries { label: "b".into(), values: vec![Some(1.0), Some(2.0)] }],
    };
    let fig = Figure::new("", vec![Panel::new("", "", "", Content::Bars(bars))]);
    assert!(matches!(to_svg(&fig), Err(PlotError::BarCount { expected: 1, found: 2, .. })));
    let mut small = lines(1);
    small.width = 100;
    assert!(matches!(to_svg(&small), Err(PlotError::TooSmall { .. })));
}
