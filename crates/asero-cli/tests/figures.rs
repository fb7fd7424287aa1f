//! Every figure the CLI writes, read back from the `<metadata>` block asero-plot puts in
//! each SVG (docs/plots.md, "For readers of the SVG"): its series counted against an
//! independent count (the command's own JSON or CSV, the options given), its axis ranges
//! checked to show the data of interest and not much more, and its axis labels checked to
//! carry units. docs/plots.md lists the figures.

use std::path::Path;
use std::process::{Command, Output};

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name).to_string_lossy().into()
}

fn asero(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_asero")).args(args).env_remove("ASERO_PROGRESS").output().unwrap();
    assert!(out.status.success(), "asero {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    out
}

fn json(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

/// A fresh directory for one test, removed with everything in it when the guard drops
/// (`tempfile`: a unique name, so tests of one run never share it).
fn temp_dir(tag: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("asero-figures-{tag}-")).tempdir().unwrap()
}

/// One panel of a figure as its SVG's metadata states it.
#[derive(Debug)]
struct PanelMeta {
    x_label: String,
    y_label: String,
    x: (f64, f64),
    y: (f64, f64),
    /// `(label, points, points outside the axes)` per series.
    series: Vec<(String, usize, usize)>,
    /// `(x, y, label)` per mark.
    marks: Vec<(f64, f64, String)>,
    notes: Vec<String>,
}

fn panels(path: &Path) -> Vec<PanelMeta> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{}: not XML: {e}", path.display()));
    let f = |n: roxmltree::Node, a: &str| -> f64 {
        n.attribute(a).unwrap_or_else(|| panic!("{}: no {a}", path.display())).parse().unwrap()
    };
    let s = |n: roxmltree::Node, a: &str| n.attribute(a).unwrap_or_default().to_string();
    let out: Vec<PanelMeta> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "panel" && n.tag_name().namespace() == Some("urn:asero-plot"))
        .map(|p| PanelMeta {
            x_label: s(p, "x-label"),
            y_label: s(p, "y-label"),
            x: (f(p, "x-min"), f(p, "x-max")),
            y: (f(p, "y-min"), f(p, "y-max")),
            series: p
                .children()
                .filter(|c| c.tag_name().name() == "series")
                .map(|c| (s(c, "label"), f(c, "points") as usize, f(c, "outside") as usize))
                .collect(),
            marks: p
                .children()
                .filter(|c| c.tag_name().name() == "mark")
                .map(|c| (f(c, "x"), f(c, "y"), s(c, "label")))
                .collect(),
            notes: p
                .children()
                .filter(|c| c.tag_name().name() == "note")
                .map(|c| c.text().unwrap_or("").into())
                .collect(),
        })
        .collect();
    assert!(!out.is_empty(), "{}: no panel metadata", path.display());
    out
}

/// The axis shows `lo..hi` and not much more: asero-plot pads the data range by 5 % on each
/// side (a width of 1.1 times the data's); 1.25 leaves room for a mark or a second series
/// slightly beyond the values checked, while an axis stretched by a far-off point (the
/// issue's −65,000 or 3e10) fails by orders of magnitude.
fn shows(axis: (f64, f64), lo: f64, hi: f64, what: &str) {
    assert!(axis.0 <= lo && axis.1 >= hi, "{what}: axis {axis:?} does not show {lo}..{hi}");
    let width = (hi - lo).max(1e-12 * hi.abs().max(lo.abs())).max(f64::MIN_POSITIVE);
    assert!(axis.1 - axis.0 <= 1.25 * width, "{what}: axis {axis:?} is far wider than the data {lo}..{hi}");
}

fn min_max(v: impl IntoIterator<Item = f64>) -> (f64, f64) {
    v.into_iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)))
}

/// A unit in parentheses: `V (m/s)`, `k = ωb/V (–)`, `q_f error (% of the full model)`.
fn has_unit(label: &str) -> bool {
    label.contains('(') && label.ends_with(')')
}

#[test]
fn fit_term_figures() {
    let tmp = temp_dir("fit");
    let dir = tmp.path().join("out");
    let v = json(&asero(&[
        "fit",
        &fixture("typical-section-ase.ron"),
        "--plot",
        dir.to_str().unwrap(),
        "--plot-format",
        "svg",
        "--json",
    ]));
    let ks: Vec<f64> = v["error_per_k"].as_array().unwrap().iter().map(|e| e["k"].as_f64().unwrap()).collect();
    let (k0, k_max) = min_max(ks.iter().copied());
    for stem in ["fit-0-0", "fit-1-1"] {
        let p = panels(&dir.join(format!("{stem}.svg")));
        assert_eq!(p.len(), 2, "{stem}: Re and Im");
        for panel in &p {
            // The fitted curve on its fine grid from k = 0, and one marker per tabulated k.
            let labels: Vec<_> = panel.series.iter().map(|s| (s.0.as_str(), s.1)).collect();
            assert_eq!(labels, [("rational fit", 201), ("tabulated", ks.len())], "{stem}");
            shows(panel.x, 0.0_f64.min(k0), k_max, stem);
            assert!(has_unit(&panel.x_label) && has_unit(&panel.y_label), "{panel:?}");
        }
    }
}

#[test]
fn fit_lag_sweep_figures() {
    let tmp = temp_dir("fit-lags");
    let dir = tmp.path().join("out");
    let model = fixture("typical-section-2dof.ron");
    let args =
        ["fit", &model, "--lags", "1..4", "--density", "1", "--v-max", "4", "--plot", dir.to_str().unwrap(), "--json"];
    let v = json(&asero(&[&args[..], &["--plot-format", "svg"]].concat()));
    let fits = v["fits"].as_array().unwrap();
    let err = panels(&dir.join("fit-lags-error.svg"));
    assert_eq!(err.len(), 2);
    for (panel, field) in err.iter().zip(["normalized_error", "max_term_error"]) {
        // The optimized and the fixed roots, one point per n_L each.
        assert_eq!(panel.series.iter().map(|s| s.1).collect::<Vec<_>>(), [4, 4], "{field}");
        shows(panel.x, 1.0, 4.0, field);
        // The report is the optimized roots' sweep: its log10 errors are on the axis
        // (the fixed roots' line may widen it, hence only containment).
        let (lo, hi) = min_max(fits.iter().map(|f| f[field].as_f64().unwrap().log10()));
        assert!(panel.y.0 <= lo && panel.y.1 >= hi, "{field}: {:?} against {lo}..{hi}", panel.y);
    }
    let fl = panels(&dir.join("fit-lags-flutter.svg"));
    assert_eq!(fl.len(), 2);
    let (lo, hi) = min_max(fits.iter().map(|f| f["flutter"]["pk_omega_diff_pct"].as_f64().unwrap()));
    assert!(fl[1].y.0 <= lo && fl[1].y.1 >= hi, "ω_f differences {lo}..{hi} on {:?}", fl[1].y);
    for panel in &fl {
        assert_eq!(panel.series.len(), 2);
        shows(panel.x, 1.0, 4.0, "fit-lags-flutter");
    }
}

#[test]
fn study_figures() {
    let tmp = temp_dir("study");
    let dir = tmp.path().join("out");
    let v = json(&asero(&[
        "study",
        &fixture("typical-section-3dof.ron"),
        "--density",
        "1.225",
        "--v-min",
        "30",
        "--v-max",
        "600",
        "--eliminate-up-to",
        "2",
        "--repetitions",
        "1",
        "--json",
        "--plot",
        dir.to_str().unwrap(),
        "--plot-format",
        "svg",
    ]));
    let bars = panels(&dir.join("study-open-loop.svg"));
    let reductions = v["reductions"].as_array().unwrap();
    for (panel, field) in bars.iter().zip(["q_error_pct", "omega_error_pct"]) {
        assert_eq!(panel.series.len(), 3, "truncation, static, dynamic");
        assert!(has_unit(&panel.y_label), "{}", panel.y_label);
        // The bars run from 0 to each error: the y axis holds 0 and every error.
        let (lo, hi) = min_max(reductions.iter().filter_map(|r| r["open_loop"][field].as_f64()).chain([0.0]));
        shows(panel.y, lo, hi, field);
    }
    // Table 4's figure: one series per method, x over the eliminated counts 1..2.
    let gust = panels(&dir.join("study-gust-open-loop.svg"));
    for panel in &gust {
        assert_eq!(panel.series.len(), 3, "{panel:?}");
        let n: Vec<f64> =
            v["table4"]["cases"].as_array().unwrap().iter().filter_map(|c| c["eliminated"].as_f64()).collect();
        assert!(!n.is_empty(), "the study's Table 4 cases");
        let (lo, hi) = min_max(n);
        assert!(panel.x.0 <= lo && panel.x.1 >= hi, "{panel:?}");
    }
}

#[test]
fn special_constraint_study_figures() {
    // Figs. 5-8 (special block) and regular vs special side by side, against the JSON.
    let tmp = temp_dir("study-special");
    let dir = tmp.path().join("out");
    let v = json(&asero(&[
        "study",
        &fixture("typical-section-3dof.ron"),
        "--density",
        "1.225",
        "--v-min",
        "30",
        "--v-max",
        "600",
        "--eliminate-up-to",
        "2",
        "--constraints",
        "special",
        "--lags",
        "4",
        "--repetitions",
        "1",
        "--json",
        "--plot",
        dir.to_str().unwrap(),
        "--plot-format",
        "svg",
    ]));
    let rows = v["special_reductions"]["per_eliminated"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    let special: Vec<&serde_json::Value> =
        rows.iter().flat_map(|r| r["reductions"].as_array().unwrap().iter()).collect();
    let bars = panels(&dir.join("study-special-open-loop.svg"));
    assert_eq!(bars.len(), 2, "q_f and omega_f");
    for (panel, field) in bars.iter().zip(["q_error_pct", "omega_error_pct"]) {
        assert_eq!(panel.series.len(), 3, "truncation, static, dynamic");
        assert!(has_unit(&panel.y_label) && panel.y_label.contains("same fit"), "{}", panel.y_label);
        let (lo, hi) = min_max(special.iter().filter_map(|r| r["open_loop"][field].as_f64()).chain([0.0]));
        shows(panel.y, lo, hi, field);
    }
    // Side by side: one panel per method, regular and special q_f errors.
    let regular = v["reductions"].as_array().unwrap();
    let both = panels(&dir.join("study-regular-vs-special-open-loop.svg"));
    assert_eq!(both.len(), 3, "one panel per method");
    for (panel, method) in both.iter().zip(["truncation", "static", "dynamic"]) {
        let labels: Vec<&str> = panel.series.iter().map(|s| s.0.as_str()).collect();
        assert_eq!(labels, ["regular constraints", "special constraints"]);
        let errors = regular.iter().chain(special.iter().copied()).filter(|r| r["method"] == method);
        let (lo, hi) = min_max(errors.filter_map(|r| r["open_loop"]["q_error_pct"].as_f64()).chain([0.0]));
        shows(panel.y, lo, hi, method);
    }
    assert!(!dir.join("study-special-closed-loop.svg").exists(), "no --gains, no closed loop");
}

#[test]
fn response_figures() {
    let tmp = temp_dir("response");
    let dir = tmp.path().join("out");
    let v = json(&asero(&[
        "response",
        &fixture("typical-section-ase.ron"),
        "--density",
        "1.225",
        "--velocity",
        "60",
        "--gust-gradients",
        "3,5",
        "--json",
        "--plot",
        dir.to_str().unwrap(),
        "--plot-format",
        "svg",
    ]));
    let fr = &v["frequency_response"];
    let outputs = fr["outputs"].as_array().unwrap().len();
    let (w0, w1) = min_max(fr["omega"].as_array().unwrap().iter().map(|w| w.as_f64().unwrap()));
    let hz = |w: f64| (w / (2.0 * std::f64::consts::PI)).log10();
    for input in fr["inputs"].as_array().unwrap() {
        let stem = format!("bode-{}", input.as_str().unwrap());
        let p = panels(&dir.join(format!("{stem}.svg")));
        assert_eq!(p.len(), 2, "{stem}: magnitude and phase");
        for panel in &p {
            // One line per output with a finite, non-zero response; x is log10 of f in Hz.
            assert!(!panel.series.is_empty() && panel.series.len() <= outputs, "{stem}");
            shows(panel.x, hz(w0), hz(w1), &stem);
            assert!(has_unit(&panel.x_label) && has_unit(&panel.y_label), "{panel:?}");
        }
    }
    let one = &v["one_minus_cosine"].as_array().unwrap()[0];
    let t_end = one["time"].as_array().unwrap().last().unwrap().as_f64().unwrap();
    let names: Vec<&str> = one["outputs"].as_array().unwrap().iter().map(|o| o.as_str().unwrap()).collect();
    let files: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into()).collect();
    let time_figures: Vec<&String> = files.iter().filter(|f| f.starts_with("one-minus-cosine-")).collect();
    assert_eq!(time_figures.len(), names.len(), "one figure per output: {files:?}");
    for f in time_figures {
        let p = panels(&dir.join(f));
        // One line per gust gradient given (3 and 5).
        assert_eq!(p[0].series.len(), 2, "{f}");
        shows(p[0].x, 0.0, t_end, f);
        assert!(has_unit(&p[0].x_label) && has_unit(&p[0].y_label), "{f}: {} / {}", p[0].x_label, p[0].y_label);
    }
}

#[test]
fn root_locus_figure() {
    let tmp = temp_dir("locus");
    let dir = tmp.path().join("out");
    let csv = dir.with_extension("csv");
    let v = json(&asero(&[
        "flutter",
        &fixture("fighter-wing.ron"),
        "--density",
        "1.225",
        "--v-max",
        "400",
        "--no-pk-check",
        "--json",
        "--loci",
        csv.to_str().unwrap(),
        "--plot",
        dir.to_str().unwrap(),
        "--plot-format",
        "svg",
    ]));
    // The V-g-f CSV, independent of the figure: per row the branch, Re p and Im p.
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no {name} in {header:?}"));
    let (b, re, im) = (col("branch"), col("re_p_per_s"), col("im_p_rad_s"));
    let rows: Vec<(String, f64, f64)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[b].to_string(), c[re].parse().unwrap(), c[im].parse().unwrap())
        })
        .collect();
    let mut branches: Vec<&str> = rows.iter().map(|r| r.0.as_str()).collect();
    branches.dedup();
    let p = panels(&dir.join("root-locus.svg"));
    assert_eq!(p.len(), 1);
    let panel = &p[0];
    assert_eq!(panel.series.len(), branches.len(), "one line per branch: {branches:?}");
    // The axes are the structural branches' (and the imaginary axis, where flutter and
    // divergence points are marked); the lag roots far out on the real axis do not set them,
    // and the note counts those outside.
    // Branch names as docs/flutter-format.md gives them: `lag 2`, `actuator te_inboard`, `gust gust`.
    let lag = |name: &str| ["lag ", "actuator ", "gust "].iter().any(|p| name.starts_with(p));
    let structural = rows.iter().filter(|r| !lag(&r.0));
    let (re0, re1) = min_max(structural.clone().map(|r| r.1).chain([0.0]));
    let (im0, im1) = min_max(structural.map(|r| r.2).chain([0.0]));
    shows(panel.x, re0, re1, "Re λ");
    shows(panel.y, im0, im1, "Im λ");
    let lag_re = min_max(rows.iter().filter(|r| lag(&r.0)).map(|r| r.1)).0;
    assert!(lag_re < panel.x.0, "the sample has lag and actuator roots beyond the axes ({lag_re})");
    assert!(panel.notes.iter().any(|n| n.starts_with("lag, actuator and gust roots outside the axes")), "{panel:?}");
    // One mark per flutter and divergence point of the report, flutter at λ = iω.
    let flutter = v["flutter"].as_array().unwrap();
    assert_eq!(panel.marks.len(), flutter.len() + v["divergence"].as_array().unwrap().len());
    assert!(!flutter.is_empty(), "the fighter wing flutters below 400 m/s");
    for (m, f) in panel.marks.iter().zip(flutter) {
        assert_eq!((m.0, m.1), (0.0, f["omega"].as_f64().unwrap()), "{}", m.2);
        assert!(m.2.contains("m/s") && m.2.contains("Hz"), "{}", m.2);
    }
    assert!(has_unit(&panel.x_label) && has_unit(&panel.y_label), "{panel:?}");
}
