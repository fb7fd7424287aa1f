//! `docs/scaling/batch.sh` (issue #17 item 5), run on two sample models so that the script
//! docs/scaling.md shows cannot rot: each case's JSON is byte for byte what `asero` alone
//! writes for it (every command is a pure function of its files), the summary has one row
//! per case in the list's order with the case's lowest flutter onset, and a case that fails
//! is reported without stopping the others. Skipped, with the reason printed, where bash
//! is not installed (the script falls back from GNU parallel to `xargs -P` by itself).

use std::path::{Path, PathBuf};
use std::process::Command;

const ASERO: &str = env!("CARGO_BIN_EXE_asero");

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scaling/batch.sh")
}

fn have(program: &str) -> bool {
    Command::new(program).arg("--version").output().is_ok_and(|o| o.status.success())
}

/// The options of every case: the Edwards sections (SI) over their flutter speed and their
/// divergence (635 and 707 m/s), so the summary's divergence column is checked too.
const CASE: [&str; 12] = [
    "flutter",
    "{}",
    "--density",
    "1.225",
    "--v-min",
    "30",
    "--v-max",
    "800",
    "--lags",
    "4",
    "--no-pk-check",
    "--json",
];

fn batch(dir: &Path, list: &Path) -> std::process::Output {
    Command::new("bash")
        .arg(script())
        .args(["-j", "2", "-o"])
        .arg(dir.join("results"))
        .arg(list)
        .arg("--")
        .args(CASE)
        .env("ASERO", ASERO)
        .output()
        .expect("bash runs")
}

#[test]
fn batch_sh_runs_every_case_and_gathers_one_table() {
    if !have("bash") {
        println!("skipped: bash is not installed (docs/scaling/batch.sh is a bash script)");
        return;
    }
    let tmp = tempfile::Builder::new().prefix("asero-cli-batch-script-").tempdir().unwrap();
    let dir = tmp.path();
    std::fs::create_dir_all(dir.join("models")).unwrap();
    let samples = ["typical-section-3dof", "typical-section-ase"];
    for s in samples {
        let out = Command::new(ASERO).args(["sample", s, "--out"]).arg(dir.join(format!("models/{s}.ron"))).output();
        assert!(out.unwrap().status.success());
    }
    // Relative paths, a comment and a blank line, as `asero flutter --batch` reads them.
    let list = dir.join("cases.txt");
    std::fs::write(&list, "# the two SI sections\nmodels/typical-section-3dof.ron\n\nmodels/typical-section-ase.ron\n")
        .unwrap();
    let out = batch(dir, &list);
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    let gathered = have("jq") || have("python3");
    assert_eq!(out.status.success(), gathered, "{stdout}\n{stderr}");
    assert!(stderr.contains("cases at once"), "{stderr}");
    let results = dir.join("results");
    let mut onsets = Vec::new();
    for (i, s) in samples.iter().enumerate() {
        let json = std::fs::read(results.join(format!("{:04}-{s}.json", i + 1))).unwrap();
        let model = dir.join(format!("models/{s}.ron")).to_string_lossy().into_owned();
        let args: Vec<&str> = CASE.iter().map(|a| if *a == "{}" { model.as_str() } else { a }).collect();
        let alone = Command::new(ASERO).args(["--jobs", "1"]).args(&args).output().unwrap();
        assert_eq!(json, alone.stdout, "{s}: the batch's JSON is the command's own");
        let v: serde_json::Value = serde_json::from_slice(&json).unwrap();
        let lowest = v["flutter"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|f| f["direction"] == "destabilizing")
            .map(|f| f["velocity"].as_f64().unwrap())
            .fold(f64::INFINITY, f64::min);
        assert!(lowest.is_finite(), "{s} flutters in the range");
        let divergence = v["divergence"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|d| d["direction"] == "destabilizing")
            .map(|d| d["velocity"].as_f64().unwrap())
            .fold(f64::INFINITY, f64::min);
        let inside = v["unstable_at_start"].as_array().unwrap().iter().filter(|u| u["beyond_table"] == false).count();
        onsets.push((lowest, divergence, inside));
    }
    if !gathered {
        println!("summary not checked: neither jq nor python3 is installed");
    } else {
        let tsv = std::fs::read_to_string(results.join("summary.tsv")).unwrap();
        let rows: Vec<Vec<&str>> = tsv.lines().map(|l| l.split('\t').collect()).collect();
        let header = ["case", "status", "V_f", "q_f", "f_Hz", "branch", "at", "V_d", "q_d", "unstable_at_start"];
        assert_eq!(rows[0], header, "{tsv}");
        assert_eq!(rows.len(), 3, "{tsv}");
        for ((row, s), (v, vd, unstable)) in rows[1..].iter().zip(samples).zip(&onsets) {
            assert!(row[0].ends_with(s), "{tsv}");
            // Written from the JSON's own doubles (jq's and Python's shortest round-trip
            // forms): equal to round-off.
            let read: f64 = row[2].parse().unwrap();
            assert!((read / v - 1.0).abs() < 1e-12, "{s}: {read} against the JSON's {v}");
            // q_f = rho V_f^2 / 2 at the case's density, 1.225.
            let q: f64 = row[3].parse().unwrap();
            assert!((q / (0.5 * 1.225 * v * v) - 1.0).abs() < 1e-12, "{s}: q_f {q} against V_f {v}");
            if vd.is_finite() {
                let read: f64 = row[7].parse().unwrap();
                assert!((read / vd - 1.0).abs() < 1e-12, "{s}: V_d {read} against the JSON's {vd}");
            } else {
                assert_eq!(row[7], "none", "{tsv}");
            }
            assert_eq!(row[9], unstable.to_string(), "{tsv}");
        }
        assert!(stderr.contains("summary written to"), "{stderr}");
    }

    // A missing model fails its case only: the others still run, and the status says so.
    std::fs::write(&list, "models/typical-section-3dof.ron\nmodels/missing.ron\n").unwrap();
    let out = batch(dir, &list);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("FAILED 0002-missing") && stderr.contains("missing.ron"), "{stderr}");
    assert!(results.join("0001-typical-section-3dof.json").is_file());
    assert!(!results.join("0002-missing.json").exists());

    // A list with no model paths is refused before any work, as `asero flutter --batch` does.
    std::fs::write(&list, "# nothing yet\n\n").unwrap();
    let out = batch(dir, &list);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("no model paths"), "{stderr}");

    // A result that is not a flutter report (a case run without --json, a truncated file) is
    // named and left out; the other rows stay, and the exit status says so.
    if gathered {
        std::fs::write(&list, "models/typical-section-3dof.ron\nmodels/typical-section-ase.ron\n").unwrap();
        assert!(batch(dir, &list).status.success());
        std::fs::write(results.join("0001-typical-section-3dof.json"), "{\"flutter\": [").unwrap();
        let out = Command::new("bash").arg(script()).arg("--gather").arg(&results).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{stderr}");
        assert!(stderr.contains("0001-typical-section-3dof.json: not an asero flutter --json report"), "{stderr}");
        let tsv = std::fs::read_to_string(results.join("summary.tsv")).unwrap();
        let cases: Vec<&str> = tsv.lines().skip(1).map(|l| l.split('\t').next().unwrap()).collect();
        assert_eq!(cases, ["0002-typical-section-ase"], "{tsv}");
    }
}
