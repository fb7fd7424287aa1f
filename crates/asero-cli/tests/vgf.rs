//! `asero flutter`'s V-g-f table for every method (issue #16 item 1): the text of `--vgf`,
//! the CSV of `--loci` and the `vgf` of `--json` are one table; the k method's refusal of
//! a damped model names the flag to use; HA145B's divergence is named alike by every
//! method.

use std::path::Path;
use std::process::Command;

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name).to_string_lossy().into()
}

fn asero(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_asero")).args(args).output().expect("asero runs");
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

/// A fresh directory for one test, removed with everything in it when the guard drops.
fn temp_dir(tag: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("asero-cli-vgf-{tag}-")).tempdir().unwrap()
}

/// The 2-DOF section over its flutter speed (2.18 b ω_α).
const SWEEP: [&str; 4] = ["--density", "1", "--v-max", "4"];

/// A CSV cell: empty for a value that is not defined.
fn number(cell: &str) -> Option<f64> {
    (!cell.is_empty()).then(|| cell.parse().unwrap())
}

#[test]
fn text_csv_and_json_are_one_vgf_table_for_every_method() {
    let model = fixture("typical-section-2dof.ron");
    for method in ["statespace", "pk", "k"] {
        let tmp = temp_dir(method);
        let loci = tmp.path().join("loci.csv");
        let base =
            [&["flutter", model.as_str(), "--method", method, "--lags", "6", "--no-pk-check"][..], &SWEEP].concat();
        let (ok, text, err) = asero(&[&base[..], &["--vgf", "--loci", loci.to_str().unwrap()]].concat());
        assert!(ok, "{method}: {err}");
        let (ok, json, err) = asero(&[&base[..], &["--json"]].concat());
        assert!(ok, "{method}: {err}");
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let table = &v["vgf"];
        assert_eq!(table["method"], method);
        // The text: the legend names each damping definition once, the header Hz beside
        // rad/s, one block per branch of the JSON.
        assert!(text.contains(&format!("V-g-f table ({method} method)")), "{method}: {text}");
        assert!(text.contains("g > 0 unstable"), "{method}");
        let header =
            text[text.find("V-g-f table").unwrap()..].lines().find(|l| l.trim_start().starts_with("V ")).unwrap();
        for col in ["g", "f", "omega", "k"] {
            assert!(header.split_whitespace().any(|c| c == col), "{method}: {col} in {header}");
        }
        // zeta and the root are the state-space and p-k columns; the k method has neither.
        assert_eq!(header.contains("zeta"), method != "k", "{method}: {header}");
        let branches = table["branches"].as_array().unwrap();
        let vgf_text = &text[text.find("V-g-f table").unwrap()..];
        let blocks = vgf_text.lines().filter(|l| l.starts_with("branch ")).count();
        assert_eq!(blocks, branches.len(), "{method}");
        // The CSV: one row per point of the JSON table, the same numbers to the digits
        // printed (`{:e}` is the shortest representation that reads back exactly), and
        // f = omega / 2 pi, k = omega b / V (b = 1) in every row.
        let csv = std::fs::read_to_string(&loci).unwrap();
        std::fs::remove_file(&loci).unwrap();
        let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
        let points: Vec<(&str, &serde_json::Value)> = branches
            .iter()
            .flat_map(|b| b["points"].as_array().unwrap().iter().map(move |p| (b["branch"].as_str().unwrap(), p)))
            .collect();
        assert_eq!(rows.len(), points.len(), "{method}");
        assert!(!rows.is_empty());
        for (r, (branch, p)) in rows.iter().zip(&points) {
            assert_eq!(r[0], *branch);
            for (i, key) in [(1, "velocity"), (3, "density"), (4, "q"), (5, "re"), (6, "im"), (7, "g"), (8, "zeta")] {
                assert_eq!(number(r[i]), p[key].as_f64(), "{method} {branch}: {key}");
            }
            let (hz, omega, k, v) =
                (number(r[9]).unwrap(), number(r[10]).unwrap(), number(r[11]).unwrap(), number(r[1]).unwrap());
            // One rounding of ω / 2π, of ω b / V.
            assert!((hz - omega / std::f64::consts::TAU).abs() <= 1e-15 * omega, "{method}: {hz} Hz, {omega} rad/s");
            assert!((k - omega / v).abs() <= 1e-15 * k.abs().max(1e-300), "{method}: k {k}");
        }
    }
}

#[test]
fn the_k_method_on_a_damped_model_names_the_method_to_use() {
    // The fighter wing has viscous damping B, which the k method cannot take.
    let (ok, _, err) =
        asero(&["flutter", &fixture("fighter-wing.ron"), "--method", "k", "--density", "1.225", "--v-max", "400"]);
    assert!(!ok);
    assert!(err.contains("--method pk"), "{err}");
    assert!(!err.contains("pk_flutter"), "a library function's name: {err}");
    assert!(err.contains("fighter-wing.ron"), "{err}");
}

#[test]
fn ha145b_divergence_is_named_by_its_mode_in_every_method() {
    // HA145B at the deck's sea-level density (lbf s²/in⁴) to just above its divergence.
    let sweep = ["--density", "1.1468e-7", "--v-min", "1000", "--v-max", "20000", "--json", "--no-pk-check"];
    let model = fixture("ha145b.ron");
    let run = |extra: &[&str]| {
        let (ok, out, err) = asero(&[&["flutter", model.as_str()][..], extra, &sweep].concat());
        assert!(ok, "{err}");
        serde_json::from_str::<serde_json::Value>(&out).unwrap()
    };
    let pk = run(&["--method", "pk"]);
    let ss = run(&["--lags", "6"]);
    let name = |v: &serde_json::Value| v["divergence"][0]["branch"].as_str().unwrap().to_string();
    assert_eq!(name(&pk), "mode 1");
    assert_eq!(name(&ss), name(&pk));
    // The state space tracks another root to it (a lag root at q = 0, HA145B's `lag 1`
    // with six lags); the report keeps that name beside, and it is a branch of the table.
    if let Some(tracked) = ss["divergence"][0]["tracked_branch"].as_str() {
        let branches = ss["vgf"]["branches"].as_array().unwrap();
        assert!(branches.iter().any(|b| b["branch"] == tracked), "{tracked}");
    }
    assert!(pk["divergence"][0].get("tracked_branch").is_none());
}

/// A panel's x range, y range and `(label, points)` per series.
type PanelRanges = ((f64, f64), (f64, f64), Vec<(String, usize)>);

/// The `(x, y)` ranges and `(label, points)` of each panel of an SVG, from the metadata
/// block asero-plot writes (docs/plots.md, "For readers of the SVG").
fn panels(path: &Path) -> Vec<PanelRanges> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let f = |n: roxmltree::Node, a: &str| -> f64 { n.attribute(a).unwrap().parse().unwrap() };
    doc.descendants()
        .filter(|n| n.tag_name().name() == "panel" && n.tag_name().namespace() == Some("urn:asero-plot"))
        .map(|p| {
            let series = p
                .children()
                .filter(|c| c.tag_name().name() == "series")
                .map(|c| (c.attribute("label").unwrap_or_default().to_string(), f(c, "points") as usize))
                .collect();
            ((f(p, "x-min"), f(p, "x-max")), (f(p, "y-min"), f(p, "y-max")), series)
        })
        .collect()
}

#[test]
fn the_vgf_figure_of_every_method_draws_its_oscillatory_branches_in_the_range_of_interest() {
    // HA145B, where p-k's g ran to −65 000 (a root near the real axis) and the k method's V
    // axis to 3e10 (its branches at small k).
    let model = fixture("ha145b.ron");
    let (v_min, v_max) = (1000.0, 20000.0);
    for method in ["statespace", "pk", "k"] {
        let tmp = temp_dir(&format!("plot-{method}"));
        let dir = tmp.path().join("plots");
        let args = [
            "flutter",
            &model,
            "--method",
            method,
            "--lags",
            "4",
            "--no-pk-check",
            "--density",
            "1.1468e-7",
            "--v-min",
            "1000",
            "--v-max",
            "20000",
            "--json",
            "--plot",
            dir.to_str().unwrap(),
            "--plot-format",
            "svg",
        ];
        let (ok, out, err) = asero(&args);
        assert!(ok, "{method}: {err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        // The independent count: the table's branches with a defined g in the swept range.
        let drawn: Vec<&str> = v["vgf"]["branches"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|b| {
                b["points"].as_array().unwrap().iter().any(|p| {
                    let x = p["velocity"].as_f64().unwrap();
                    p["g"].is_f64() && (v_min..=v_max).contains(&x)
                })
            })
            .map(|b| b["branch"].as_str().unwrap())
            .collect();
        let figure = panels(&dir.join("damping-frequency.svg"));
        // Each flutter and divergence point of the report marked in both panels.
        let points = v["flutter"].as_array().unwrap().len() + v["divergence"].as_array().unwrap().len();
        let svg = std::fs::read_to_string(dir.join("damping-frequency.svg")).unwrap();
        assert!(points > 0, "{method}: HA145B flutters below 20000 in/s");
        assert_eq!(svg.matches("<asero:mark ").count(), 2 * points, "{method}");
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(figure.len(), 2, "{method}: damping and frequency panels");
        for (x, y, series) in &figure {
            let labels: Vec<&str> = series.iter().map(|s| s.0.as_str()).collect();
            assert_eq!(labels, drawn, "{method}: one series per oscillatory branch, in the table's order");
            // The swept range, with at most the plot's margin (5 % each side) around it.
            let width = v_max - v_min;
            assert!(x.0 >= v_min - 0.05 * width && x.0 <= v_min, "{method}: x axis {x:?}");
            assert!(x.1 <= v_max + 0.05 * width && x.1 >= v_max, "{method}: x axis {x:?}");
            assert!(y.0 < y.1, "{method}: {y:?}");
        }
        // The g axis: g = 0 on it, and no wider than the clip ±0.5 plus the margin.
        let g = figure[0].1;
        assert!(g.0 <= 0.0 && g.1 >= 0.0, "{method}: g axis {g:?} shows g = 0");
        assert!(g.0 >= -0.55 && g.1 <= 0.55, "{method}: g axis {g:?}");
        // The frequency axis in Hz: HA145B's ten modes lie below 50 Hz.
        let f = figure[1].1;
        assert!(f.0 >= -2.5 && f.1 <= 55.0, "{method}: f axis {f:?}");
    }
}
