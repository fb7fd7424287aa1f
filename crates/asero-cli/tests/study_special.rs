//! `asero study --constraints special`: the special-constraint half of the study (the
//! seed's Figs. 5-8, issue #19) in the JSON and the text, checked against the identities
//! that define its figures (errors against the right reference, the ratios from the
//! errors, Table 2 as the last row). That the special reductions are built from each
//! `N`'s special fit, and that the fits zero exactly the seed's partitions, is tested in
//! the study module itself (`study::tests`).

use std::process::{Command, Output};

fn fixture(name: &str) -> String {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name).to_string_lossy().into()
}

fn run(extra: &[&str]) -> Output {
    // The Goland wing (the validate case's sweep): six modes, so that N = 1, 2 leave
    // models that flutter; open loop only (the closed loop's figures are the same code,
    // compared on the fighter wing with its gains by `cargo xtask validate`). 4 lags to
    // keep the fits quick.
    let model = fixture("goland.ron");
    let args = [
        "study",
        &model,
        "--density",
        "0.002378",
        "--v-min",
        "100",
        "--v-max",
        "700",
        "--eliminate-up-to",
        "2",
        "--constraints",
        "special",
        "--lags",
        "4",
        "--repetitions",
        "1",
    ];
    let out =
        Command::new(env!("CARGO_BIN_EXE_asero")).args(args).args(extra).env_remove("ASERO_PROGRESS").output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    out
}

fn pct(x: f64, r: f64) -> f64 {
    100.0 * (x - r) / r
}

fn close(a: f64, b: f64, what: &str) {
    // The same arithmetic on the same doubles, once in the CLI and once here, up to the
    // order of operations: a few ulps.
    assert!((a - b).abs() <= 1e-12 * b.abs().max(1e-300), "{what}: {a} vs {b}");
}

#[test]
fn special_reductions_report_errors_against_their_own_full_model_and_the_ratios_from_them() {
    let v: serde_json::Value = serde_json::from_slice(&run(&["--json"]).stdout).unwrap();
    let sp = &v["special_reductions"];
    let rows = sp["per_eliminated"].as_array().unwrap();
    let regular = v["reductions"].as_array().unwrap();
    assert_eq!(rows.len(), v["eliminate_up_to"].as_u64().unwrap() as usize, "one row per N");
    assert!(v["full"].get("closed_loop").is_none(), "no gains, no closed loop");
    assert_eq!(sp["special_over_regular"].as_array().unwrap().len(), 1, "open loop only");
    {
        let loop_ = "open_loop";
        let full_regular = &v["full"][loop_];
        for (i, row) in rows.iter().enumerate() {
            let n = i + 1;
            assert_eq!(row["eliminated"], n);
            let methods: Vec<&str> =
                row["reductions"].as_array().unwrap().iter().map(|r| r["method"].as_str().unwrap()).collect();
            assert_eq!(methods, ["truncation", "static", "dynamic"]);
            // The same modes as the regular row of this N.
            assert_eq!(row["eliminated_modes"], regular[3 * i]["eliminated_modes"]);
            // The full model with this fit, against the regular fit's full model.
            let full = &row["full"][loop_];
            let q = full["q"].as_f64().expect("the section flutters in the range");
            close(full["q_error_pct"].as_f64().unwrap(), pct(q, full_regular["q"].as_f64().unwrap()), "full q");
            // Each reduction against that full model (not the regular one).
            for r in row["reductions"].as_array().unwrap() {
                let p = &r[loop_];
                close(p["q_error_pct"].as_f64().unwrap(), pct(p["q"].as_f64().unwrap(), q), "reduced q");
                close(
                    p["omega_error_pct"].as_f64().unwrap(),
                    pct(p["omega"].as_f64().unwrap(), full["omega"].as_f64().unwrap()),
                    "reduced omega",
                );
            }
        }
        // Special over regular, per N and method, from the errors above.
        let lc = sp["special_over_regular"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["loop"] == loop_.trim_end_matches("_loop"))
            .expect("the loop's ratios");
        for (j, method) in ["truncation", "static", "dynamic"].iter().enumerate() {
            let mut ratios = Vec::new();
            for (i, row) in rows.iter().enumerate() {
                let s = row["reductions"][j][loop_]["q_error_pct"].as_f64().unwrap().abs();
                let r = regular[3 * i + j][loop_]["q_error_pct"].as_f64().unwrap().abs();
                let got = lc["per_eliminated"][i][method].as_f64().unwrap();
                close(got, s / r, method);
                ratios.push(got);
            }
            let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
            close(lc[format!("mean_{method}")].as_f64().unwrap(), mean, "mean");
        }
    }
    // Table 2 is the last row's full model.
    let last = rows.last().unwrap();
    assert_eq!(v["constraints"]["special"]["open_loop"], last["full"]["open_loop"]);
    assert_eq!(v["constraints"]["special"]["fit"], last["fit"]);
    assert_eq!(v["constraints"]["special_modes"], last["eliminated_modes"]);
}

#[test]
fn the_text_prints_the_special_block_and_the_ratios() {
    let text = String::from_utf8(run(&[]).stdout).unwrap();
    let v: serde_json::Value = serde_json::from_slice(&run(&["--json"]).stdout).unwrap();
    for title in [
        "Table 1 (open loop, regular constraints)",
        "Table 1 (open loop, special constraints, one fit per N",
        "special fits (the full model with each",
        "Table 2:",
    ] {
        assert!(text.contains(title), "no {title:?} in\n{text}");
    }
    // The special block's dynamic q error as printed (4 decimals) is the JSON's.
    let block = text.split("Table 1 (open loop, special constraints").nth(1).unwrap();
    let row = block.lines().find(|l| l.trim_start().starts_with("1 ")).unwrap();
    let printed: f64 = row.split_whitespace().nth(3).unwrap().parse().unwrap();
    let e = v["special_reductions"]["per_eliminated"][0]["reductions"][2]["open_loop"]["q_error_pct"].as_f64().unwrap();
    assert!((printed - e).abs() <= 5e-5, "{printed} vs {e}");
    assert!(!text.contains("Table 1 (closed loop"), "no gains, no closed loop");
    {
        let loop_ = "open";
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("{loop_}-loop q_f error, special / regular constraints")))
            .unwrap_or_else(|| panic!("no {loop_}-loop ratio line in\n{text}"));
        let c = v["special_reductions"]["special_over_regular"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["loop"] == loop_)
            .unwrap()
            .clone();
        let dynamic = c["mean_dynamic"].as_f64().unwrap();
        let printed: f64 = line.split("dynamic ").nth(1).unwrap().split_whitespace().next().unwrap().parse().unwrap();
        // Three significant digits.
        assert!((printed - dynamic).abs() <= 5e-3 * dynamic.abs(), "{line}: {dynamic}");
    }
}
