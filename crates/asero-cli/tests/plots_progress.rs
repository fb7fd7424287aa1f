//! `--plot DIR` of `flutter` (every method), `fit` and `study`: the files named in
//! docs/plots.md exist, SVGs parse as XML with one series line per branch / term / bar
//! series as asero-plot documents, PNGs decode to the figure's size. And progress:
//! none on a piped stderr or with `--quiet`, plain lines with `ASERO_PROGRESS=plain`.
//! Small fixtures and short ranges keep each run well under a second.

use std::path::Path;
use std::process::{Command, Output};

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name).to_string_lossy().into()
}

fn asero(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_asero"));
    c.args(args).env_remove("ASERO_PROGRESS");
    for (k, v) in env {
        c.env(k, v);
    }
    let out = c.output().expect("asero runs");
    assert!(out.status.success(), "asero {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    out
}

/// A fresh directory for one test, removed with everything in it when the guard drops
/// (`tempfile`: a unique name, so tests of one run never share it).
fn temp_dir(tag: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("asero-plots-{tag}-")).tempdir().unwrap()
}

/// asero-plot's palette as SVG colours: a polyline stroked in one of them is a series.
fn palette() -> Vec<String> {
    asero_plot_palette().iter().map(|(r, g, b)| format!("#{r:02X}{g:02X}{b:02X}")).collect()
}

/// The palette asero-plot documents (Matplotlib's tab10), restated here so that the test
/// does not take it from the code under test.
fn asero_plot_palette() -> [(u8, u8, u8); 10] {
    [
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
    ]
}

/// Series lines, markers and bar rects (by colour index) of an SVG file.
struct Svg {
    lines: usize,
    /// Series as the figure's metadata lists them (a line cut at the axes may be drawn as
    /// several polylines, a clipped one entirely outside as none).
    series: usize,
    circles: usize,
    rects_of: Vec<usize>,
    width: u32,
    height: u32,
}

fn read_svg(path: &Path) -> Svg {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(!text.is_empty());
    let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{}: not XML: {e}", path.display()));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    let pal = palette();
    let lines = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke").is_some_and(|c| pal.contains(&c.to_string())))
        .count();
    let circles = doc.descendants().filter(|n| n.has_tag_name("circle")).count();
    let rects_of = pal
        .iter()
        .map(|c| doc.descendants().filter(|n| n.has_tag_name("rect") && n.attribute("fill") == Some(c)).count())
        .collect();
    let series = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "series" && n.tag_name().namespace() == Some("urn:asero-plot"))
        .count();
    Svg {
        lines,
        series,
        circles,
        rects_of,
        width: root.attribute("width").unwrap().parse().unwrap(),
        height: root.attribute("height").unwrap().parse().unwrap(),
    }
}

fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    (info.width, info.height)
}

fn json(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

#[test]
fn flutter_statespace_plots_one_line_per_branch() {
    let tmp = temp_dir("flutter");
    let dir = tmp.path().join("out");
    let d = dir.to_str().unwrap();
    let model = fixture("typical-section-2dof.ron");
    // The CSV of --loci lists every branch: the independent count of series.
    let loci = dir.with_extension("csv");
    let args = [
        "flutter",
        &model,
        "--lags",
        "6",
        "--density",
        "1",
        "--v-max",
        "4",
        "--plot",
        d,
        "--loci",
        loci.to_str().unwrap(),
    ];
    let out = asero(&args, &[]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("plots written"));
    let csv = std::fs::read_to_string(&loci).unwrap();
    // Columns 0 (branch) and 7 (g, empty for a real root).
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let mut branches: Vec<&str> = rows.iter().map(|r| r[0]).collect();
    branches.dedup();
    // Conjugate twins mirror their branch and are not drawn (docs/plots.md).
    branches.retain(|b| !b.ends_with("(conjugate)"));
    let locus = read_svg(&dir.join("root-locus.svg"));
    assert_eq!(locus.series, branches.len());
    // Two panels (damping g, frequency in Hz), each with every branch that has an
    // oscillatory root (a branch of real roots, such as a lag, has no g to draw).
    let mut oscillatory: Vec<&str> = rows.iter().filter(|r| !r[7].is_empty()).map(|r| r[0]).collect();
    oscillatory.dedup();
    assert!(!oscillatory.is_empty() && oscillatory.len() < branches.len(), "{oscillatory:?} of {branches:?}");
    let vg = read_svg(&dir.join("damping-frequency.svg"));
    assert_eq!(vg.series, 2 * oscillatory.len());
    for stem in ["root-locus", "damping-frequency"] {
        let svg = read_svg(&dir.join(format!("{stem}.svg")));
        assert_eq!(png_size(&dir.join(format!("{stem}.png"))), (svg.width, svg.height), "{stem}");
    }
}

#[test]
fn flutter_pk_and_k_plot_damping_and_frequency() {
    let model = fixture("typical-section-2dof.ron");
    for method in ["pk", "k"] {
        let tmp = temp_dir(method);
        let dir = tmp.path().join("out");
        let out = asero(
            &[
                "flutter",
                &model,
                "--method",
                method,
                "--density",
                "1",
                "--v-max",
                "4",
                "--plot",
                dir.to_str().unwrap(),
                "--plot-format",
                "svg",
            ],
            &[],
        );
        assert!(out.status.success());
        let svg = read_svg(&dir.join("damping-frequency.svg"));
        // One branch per structural mode (2), in each of the two panels, drawn as line
        // and markers.
        assert_eq!(svg.series, 4, "{method}");
        assert!(svg.circles > 4, "{method}");
        assert!(!dir.join("damping-frequency.png").exists(), "--plot-format svg writes no PNG");
    }
}

#[test]
fn fit_plots_the_chosen_terms_with_points_and_curve() {
    let model = fixture("typical-section-ase.ron");
    let tmp = temp_dir("fit");
    let dir = tmp.path().join("out");
    let d = dir.to_str().unwrap();
    // Default: the diagonal terms of the structural block (2 modes).
    let out = asero(&["fit", &model, "--plot", d, "--json"], &[]);
    let v = json(&out);
    assert_eq!(v["format"], "asero-fit-report", "--json stdout stays JSON");
    let n_k = v["error_per_k"].as_array().unwrap().len();
    let mut files: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into()).collect();
    files.sort();
    assert_eq!(files, ["fit-0-0.png", "fit-0-0.svg", "fit-1-1.png", "fit-1-1.svg"]);
    for f in ["fit-0-0.svg", "fit-1-1.svg"] {
        let svg = read_svg(&dir.join(f));
        // Re and Im panels: one fitted curve each, one marker per tabulated k each.
        assert_eq!((svg.lines, svg.circles), (2, 2 * n_k), "{f}");
    }
    assert_eq!(png_size(&dir.join("fit-1-1.png")), (1600, 600));
    std::fs::remove_dir_all(&dir).unwrap();
    // --plot-terms by index and by name (the control column 'flap').
    let out = asero(&["fit", &model, "--plot", d, "--plot-terms", "0,1;alpha,flap", "--plot-format", "png"], &[]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("plots written"));
    let mut files: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into()).collect();
    files.sort();
    assert_eq!(files, ["fit-0-1.png", "fit-1-2.png"]);
}

#[test]
fn fit_lag_sweep_plots_errors_and_flutter_for_both_root_modes() {
    let model = fixture("typical-section-2dof.ron");
    let tmp = temp_dir("fit-lags");
    let dir = tmp.path().join("out");
    let d = dir.to_str().unwrap();
    let files = |dir: &Path| -> Vec<String> {
        let mut f: Vec<String> =
            std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into()).collect();
        f.sort();
        f
    };
    // Without a swept range: the error figure only.
    let out = asero(&["fit", &model, "--lags", "1..4", "--plot", d, "--plot-format", "svg"], &[]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("plots written"));
    assert_eq!(files(&dir), ["fit-lags-error.svg"]);
    std::fs::remove_dir_all(&dir).unwrap();
    // With one, and --fixed-roots: the report is the fixed roots', the figures show both.
    for roots in [&[][..], &["--fixed-roots"][..]] {
        let mut args = vec!["fit", model.as_str(), "--lags", "1..4", "--density", "1", "--v-max", "4", "--plot", d];
        args.extend_from_slice(roots);
        args.push("--json");
        let v = json(&asero(&args, &[]));
        assert_eq!(v["format"], "asero-fit-lag-sweep", "--json stdout stays JSON");
        assert_eq!(v["roots"], if roots.is_empty() { "gradient" } else { "fixed" });
        // Every fit of this section has a flutter onset with a p-k point in the range (the
        // figures' marker count below depends on it).
        assert!(v["fits"].as_array().unwrap().iter().all(|f| f["flutter"]["pk_omega_diff_pct"].is_f64()), "{v}");
        assert_eq!(
            files(&dir),
            ["fit-lags-error.png", "fit-lags-error.svg", "fit-lags-flutter.png", "fit-lags-flutter.svg"]
        );
        for f in ["fit-lags-error.svg", "fit-lags-flutter.svg"] {
            let svg = read_svg(&dir.join(f));
            // Two panels, each a line with a marker per n_L for optimized and fixed roots,
            // and their two legend entries.
            assert_eq!((svg.lines, svg.circles), (4, 2 * 2 * 4), "{f}");
            assert_eq!((svg.rects_of[0], svg.rects_of[1]), (2, 2), "{f}");
            assert_eq!((svg.width, svg.height), (1600, 600), "{f}");
            let text = std::fs::read_to_string(dir.join(f)).unwrap();
            assert!(text.contains("optimized roots (gradient)") && text.contains("fixed roots"), "{f}");
        }
        assert_eq!(png_size(&dir.join("fit-lags-flutter.png")), (1600, 600));
    }
}

#[test]
fn fit_plot_terms_errors_name_the_term() {
    let model = fixture("typical-section-ase.ron");
    let out = Command::new(env!("CARGO_BIN_EXE_asero"))
        .args(["fit", &model, "--plot", "/tmp/unused-asero-plot", "--plot-terms", "0,9"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--plot-terms 0,9") && err.contains("out of range"), "{err}");
    assert!(!Path::new("/tmp/unused-asero-plot").exists(), "nothing written on bad input");
}

#[test]
fn study_plots_bars_per_method_and_reports_fit_errors() {
    let model = fixture("typical-section-3dof.ron");
    let tmp = temp_dir("study");
    let dir = tmp.path().join("out");
    let args = [
        "study",
        &model,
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
        "--repetitions",
        "1",
        "--json",
        "--plot",
        dir.to_str().unwrap(),
    ];
    let v = json(&asero(&args, &[]));
    let svg = read_svg(&dir.join("study-open-loop.svg"));
    assert_eq!(svg.lines, 0, "bars only");
    // Per method (colour 0, 1, 2): one bar per eliminated count with an error, in each of
    // the two panels (q_f and omega_f), plus one legend sample per panel.
    let reductions = v["reductions"].as_array().unwrap();
    for (j, method) in ["truncation", "static", "dynamic"].iter().enumerate() {
        let with_error =
            reductions.iter().filter(|r| r["method"] == *method && r["open_loop"].get("q_error_pct").is_some()).count();
        assert_eq!(svg.rects_of[j], 2 * with_error + 2, "{method}");
    }
    assert_eq!(png_size(&dir.join("study-open-loop.png")), (svg.width, svg.height));
    assert!(!dir.join("study-closed-loop.svg").exists(), "no --gains, no closed loop");
    // Table 4's figure: the section's gust has no filter, so one panel (the 1-cos peaks)
    // with a marker per case that has a finite, non-zero worst error.
    let points = v["table4"]["cases"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["one_minus_cosine"]["worst_error"].as_f64().is_some_and(|e| e > 0.0))
        .count();
    assert!(points > 0);
    let gust = read_svg(&dir.join("study-gust-open-loop.svg"));
    assert_eq!((gust.circles, gust.width), (points, 800), "one panel, one marker per point");
    assert_eq!(png_size(&dir.join("study-gust-open-loop.png")), (gust.width, gust.height));
    assert!(!dir.join("study-gust-closed-loop.svg").exists(), "no --gains, no closed loop");
    // The fit errors of Table 2: both fits' measures, the special one fixing more
    // coefficients (Eqs. 26-28) and so fitting no better than the regular one.
    let c = &v["constraints"];
    let (reg, sp) = (
        c["regular"]["fit"]["normalized_error"].as_f64().unwrap(),
        c["special"]["fit"]["normalized_error"].as_f64().unwrap(),
    );
    assert!(reg > 0.0 && sp >= reg, "regular {reg}, special {sp}");
    assert_eq!(v["fit"]["normalized_error"].as_f64().unwrap(), reg, "the reductions use the regular fit");
    for f in [&c["regular"]["fit"], &c["special"]["fit"]] {
        // The default root search may end with roots at its bounds (docs/fit-format.md).
        assert!(f["status"] == "converged" || f["status"] == "at_bound", "{}", f["status"]);
        // The default number of lags, min(6, n_k - 1), on the section's 8 tables.
        assert_eq!(f["aero_states"], 6);
    }
}

#[test]
fn study_text_prints_the_fit_errors_next_to_table_2() {
    let model = fixture("typical-section-3dof.ron");
    let args = [
        "study",
        &model,
        "--density",
        "1.225",
        "--v-min",
        "30",
        "--v-max",
        "600",
        "--eliminate-up-to",
        "1",
        "--constraints",
        "special",
        "--repetitions",
        "1",
    ];
    let text = String::from_utf8_lossy(&asero(&args, &[]).stdout).to_string();
    let json_v = json(&asero(&[&args[..], &["--json"]].concat(), &[]));
    let table2 = text.split("Table 2").nth(1).expect("Table 2 printed");
    for name in ["regular", "special"] {
        let e = json_v["constraints"][name]["fit"]["normalized_error"].as_f64().unwrap();
        let line = table2
            .lines()
            .find(|l| l.trim_start().starts_with(name) && l.contains("e-"))
            .unwrap_or_else(|| panic!("no {name} fit line in {table2}"));
        // The printed value (4 decimals in exponent form) is the JSON one rounded.
        let printed: f64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
        assert!((printed - e).abs() <= 5e-5 * e, "{name}: {printed} vs {e}");
    }
}

#[test]
fn progress_only_where_asked() {
    let model = fixture("typical-section-2dof.ron");
    let fit = ["fit", &model, "--lags", "2", "--optimize-roots", "nelder-mead"];
    // A piped stderr is not a terminal: no progress.
    let out = asero(&fit, &[]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("progress"), "{}", String::from_utf8_lossy(&out.stderr));
    // Plain lines on request: the root search reports, ending with its evaluation count.
    let out = asero(&fit, &[("ASERO_PROGRESS", "plain")]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.lines().any(|l| l.starts_with("progress: ") && l.contains("root search")), "{err}");
    assert!(err.lines().last().unwrap().contains("done"), "{err}");
    // --quiet wins over the request, and does not change the result.
    let quiet = asero(&[&fit[..], &["--quiet"]].concat(), &[("ASERO_PROGRESS", "plain")]);
    assert!(!String::from_utf8_lossy(&quiet.stderr).contains("progress"), "{}", String::from_utf8_lossy(&quiet.stderr));
    assert_eq!(quiet.stdout, out.stdout);
    // The study reports per case: full, 3 reductions per eliminated count.
    let study = [
        "study",
        &fixture("typical-section-3dof.ron"),
        "--density",
        "1.225",
        "--v-min",
        "30",
        "--v-max",
        "600",
        "--eliminate-up-to",
        "1",
        "--repetitions",
        "1",
        "--json",
    ];
    let out = asero(&study, &[("ASERO_PROGRESS", "plain")]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("progress: study: 4/4"), "{err}");
    let out = asero(&[&study[..], &["--quiet"]].concat(), &[("ASERO_PROGRESS", "plain")]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("progress"));
    // The state-space flutter sweep reports in per-mille of its range, ending at the top.
    let flutter = ["flutter", &model, "--density", "1.0", "--v-min", "0.5", "--v-max", "4"];
    let out = asero(&flutter, &[("ASERO_PROGRESS", "plain")]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("progress: flutter sweep: 1000/1000"), "{err}");
    // Each line names the swept parameter at its value, the last one says `done` once.
    assert!(err.contains(" points, at V = 4.000000e0\n") && err.contains("progress: flutter sweep: done\n"), "{err}");
    let quiet = asero(&[&flutter[..], &["--quiet"]].concat(), &[("ASERO_PROGRESS", "plain")]);
    assert!(!String::from_utf8_lossy(&quiet.stderr).contains("progress"));
    assert_eq!(quiet.stdout, out.stdout);
    // So does the p-k sweep (HA145B far above its envelope runs for minutes: helper-45
    // saw no sign of life).
    let pk = [&flutter[..], &["--method", "pk"]].concat();
    let out = asero(&pk, &[("ASERO_PROGRESS", "plain")]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("progress: p-k sweep: 0/1000") && err.contains("progress: p-k sweep: 1000/1000"), "{err}");
    assert!(err.contains("1000/1000 at V = 4.000000e0\n") && err.contains("progress: p-k sweep: done\n"), "{err}");
    let quiet = asero(&[&pk[..], &["--quiet"]].concat(), &[("ASERO_PROGRESS", "plain")]);
    assert!(!String::from_utf8_lossy(&quiet.stderr).contains("progress"));
    assert_eq!(quiet.stdout, out.stdout);
}
