//! Parallel work (issue #17 item 3): the study's cases, several flight conditions and
//! several model files run on rayon's threads, and the output is byte for byte that of a
//! serial run (`--jobs 1` against `--jobs 2`); several models in one call print what each
//! prints alone, in the order given; `--batch FILE` is the same as the paths on the
//! command line; bad `--jobs` values and bad batch entries are refused naming the value or
//! the file.

use std::path::Path;
use std::process::{Command, Output};

fn asero(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_asero")).args(args).output().expect("asero runs")
}

/// Runs `args` and asserts that it succeeded.
fn ok(args: &[&str]) -> Output {
    let out = asero(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    out
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).unwrap()
}

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name).to_string_lossy().into_owned()
}

/// A fresh directory for one test, removed with everything in it when the guard drops
/// (`tempfile`: a unique name, so tests of one run never share it).
fn temp_dir(tag: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("asero-cli-parallel-{tag}-")).tempdir().unwrap()
}

/// `args` with `--jobs 1` and with `--jobs 2`: stdout and stderr byte for byte the same.
fn serial_equals_parallel(args: &[&str]) -> Output {
    let one = ok(&[args, &["--jobs", "1"]].concat());
    let two = ok(&[args, &["--jobs", "2"]].concat());
    assert_eq!(text(&one.stdout), text(&two.stdout), "stdout of {args:?}");
    assert_eq!(text(&one.stderr), text(&two.stderr), "stderr of {args:?}");
    one
}

/// Mass cases of the 2-DOF section: its mass matrix times each factor, in `dir`.
fn mass_cases(dir: &Path, factors: &[f64]) -> Vec<String> {
    let base = std::fs::read_to_string(fixture("typical-section-2dof.ron")).unwrap();
    factors
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let mut m = asero_model::Model::from_ron_str(&base).unwrap();
            for x in m.mass.iter_mut().flatten() {
                *x *= f;
            }
            let p = dir.join(format!("mass-{}.ron", i + 1));
            std::fs::write(&p, m.to_string_as(asero_model::Format::Ron)).unwrap();
            p.to_string_lossy().into_owned()
        })
        .collect()
}

/// The 2-DOF section's sweep, over its flutter speed.
const SWEEP: [&str; 6] = ["--density", "1", "--v-max", "4", "--lags", "4"];

#[test]
fn several_flight_conditions_are_the_same_on_one_thread_and_two() {
    let model = fixture("typical-section-ase.ron");
    let base = ["flutter", &model, "--density", "1.225,1.0,0.8,0.6", "--v-min", "30", "--v-max", "600", "--lags", "4"];
    let out = serial_equals_parallel(&base);
    // Each condition's report, in the order listed, then the summary.
    let s = text(&out.stdout);
    let headers: Vec<&str> = s.lines().filter(|l| l.starts_with("== ")).collect();
    let expected: Vec<String> =
        ["1.225", "1", "0.8", "0.6"].iter().map(|d| format!("== Mach 0, density {d} kg/m^3 ==")).collect();
    assert_eq!(headers, expected, "{s}");
    assert!(s.contains("summary: the lowest flutter onset of each condition"), "{s}");
    // Each condition's warnings under its header, as its report is (helper-46: the same
    // warning per condition, none saying which); text and --json alike. The 3-DOF section
    // from 0.5 has roots unstable at the start beyond its tabulated k at both densities.
    let section = fixture("typical-section-3dof.ron");
    for json in [false, true] {
        let mut args =
            vec!["flutter", &section, "--density", "1,0.5", "--v-min", "0.5", "--v-max", "10", "--lags", "4"];
        if json {
            args.push("--json");
        }
        let err = text(&ok(&args).stderr);
        let per_condition: Vec<&str> = err.lines().filter(|l| l.contains("unstable at the start")).collect();
        assert_eq!(per_condition.len(), 2, "{err}");
        assert!(
            per_condition[0].starts_with("Mach 0, density 1 kg/m^3")
                && per_condition[1].starts_with("Mach 0, density 0.5 kg/m^3"),
            "{err}"
        );
    }
    serial_equals_parallel(&[&base[..], &["--json"]].concat());
    // The p-k method too.
    serial_equals_parallel(&[&base[..8], &["--method", "pk", "--json"]].concat());
}

#[test]
fn several_models_print_what_each_prints_alone_in_the_order_given() {
    let tmp = temp_dir("models");
    let dir = tmp.path();
    let models = mass_cases(dir, &[1.0, 1.2, 0.8]);
    let refs: Vec<&str> = models.iter().map(String::as_str).collect();
    let args = [&["flutter"][..], &refs, &SWEEP].concat();
    let out = serial_equals_parallel(&args);
    let s = text(&out.stdout);
    let mut rest = s.as_str();
    for m in &models {
        let alone = text(&ok(&[&["flutter", m.as_str()][..], &SWEEP].concat()).stdout);
        let section = format!("=== model {m} ===\n{alone}\n");
        assert!(rest.starts_with(&section), "the report of {m}:\n{section}\nin\n{rest}");
        rest = &rest[section.len()..];
    }
    assert!(rest.starts_with("summary: the lowest flutter onset of each model\n"), "{rest}");
    assert_eq!(rest.lines().count(), 1 + models.len(), "{rest}");
    // A heavier section flutters lower (the same stiffness, lower frequencies): the rows
    // are the models' own.
    let speeds: Vec<f64> = rest
        .lines()
        .skip(1)
        .map(|l| l.split("V = ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap())
        .collect();
    assert!(speeds[1] < speeds[0] && speeds[0] < speeds[2], "{speeds:?}");

    // JSON: one array in the order given, each entry what the model alone writes.
    let json_args = [&args[..], &["--json"]].concat();
    let out = serial_equals_parallel(&json_args);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let entries = v.as_array().unwrap();
    assert_eq!(entries.len(), models.len());
    for (e, m) in entries.iter().zip(&models) {
        assert_eq!(e["model"], m.as_str());
        let alone: serde_json::Value =
            serde_json::from_slice(&ok(&[&["flutter", m.as_str(), "--json"][..], &SWEEP].concat()).stdout).unwrap();
        assert_eq!(e["report"], alone, "{m}");
    }

    // --batch: the same models from a list (comments, blank lines, a relative path).
    let list = dir.join("cases.txt");
    std::fs::write(&list, format!("# mass cases\n{}\n\nmass-2.ron   # heavy\n{}\n", models[0], models[2])).unwrap();
    let list = list.to_string_lossy().into_owned();
    let batch = ok(&[&["flutter", "--batch", list.as_str()][..], &SWEEP, &["--json"]].concat());
    let b: serde_json::Value = serde_json::from_slice(&batch.stdout).unwrap();
    let named: Vec<String> = b.as_array().unwrap().iter().map(|e| e["model"].as_str().unwrap().to_string()).collect();
    assert_eq!(
        named,
        vec![models[0].clone(), dir.join("mass-2.ron").to_string_lossy().into_owned(), models[2].clone()]
    );
    for (x, y) in b.as_array().unwrap().iter().zip(entries) {
        assert_eq!(x["report"], y["report"]);
    }
}

#[test]
fn the_summary_names_divergence_unstable_roots_and_status_beside_flutter() {
    // Three sample models on one sweep: the 2-DOF section diverges (V = sqrt 8), the 3-DOF
    // section has roots unstable at the start beyond its tabulated k, the two-mode example
    // one within it, and its run is flagged. Each summary row must say what that model's own JSON says:
    // a row reading "no flutter onset" alone for a model that diverges is the miss this
    // guards against.
    let names = ["typical-section-2dof.ron", "typical-section-3dof.ron", "two-mode-example.ron"];
    let models: Vec<String> = names.iter().map(|n| fixture(n)).collect();
    let sweep = ["--density", "1", "--v-max", "10", "--lags", "4"];
    let refs: Vec<&str> = models.iter().map(String::as_str).collect();
    let out = ok(&[&["flutter"][..], &refs, &sweep].concat());
    let s = text(&out.stdout);
    let rows: Vec<&str> = s.lines().skip_while(|l| !l.starts_with("summary: ")).skip(1).collect();
    assert_eq!(rows.len(), models.len(), "{s}");
    // Each stderr line names its model's file (helper-45: two models' warnings could not be
    // told apart).
    let err = text(&out.stderr);
    assert!(err.lines().any(|l| l.contains("warning:")), "{err}");
    // (The one command-level line: the 2-DOF and two-mode samples state no units, the 3-DOF SI.)
    let command_level = |l: &str| l.starts_with("warning: the models' unit systems differ");
    assert!(err.lines().all(|l| command_level(l) || models.iter().any(|m| l.starts_with(&format!("{m}: ")))), "{err}");
    for (row, m) in rows.iter().zip(&models) {
        assert!(row.trim_start().starts_with(m.as_str()), "{row}");
        let v: serde_json::Value =
            serde_json::from_slice(&ok(&[&["flutter", m.as_str(), "--json"][..], &sweep].concat()).stdout).unwrap();
        let lowest = v["divergence"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|d| d["direction"] == "destabilizing")
            .map(|d| d["velocity"].as_f64().unwrap())
            .min_by(f64::total_cmp);
        match lowest {
            Some(vd) => {
                let printed: f64 =
                    row.split("; divergence at V = ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
                // The summary prints six significant digits.
                assert!((printed - vd).abs() <= 1e-5 * vd, "{row}: {vd}");
            }
            None => assert!(!row.contains("divergence"), "{row}"),
        }
        let roots = v["unstable_at_start"].as_array().unwrap();
        let beyond = roots.iter().filter(|u| u["beyond_table"] == true).count();
        let inside = roots.len() - beyond;
        let plural = |n: usize| if n == 1 { "root" } else { "roots" };
        assert_eq!(row.contains("unstable at the start of the range"), inside > 0, "{row}");
        assert_eq!(row.contains("unstable at the start beyond the tabulated k"), beyond > 0, "{row}");
        if inside > 0 {
            assert!(
                row.contains(&format!("; {inside} {} unstable at the start of the range", plural(inside))),
                "{row}"
            );
        }
        if beyond > 0 {
            assert!(row.contains(&format!("; {beyond} {} unstable at the start beyond", plural(beyond))), "{row}");
        }
        let status = v["status"].as_str().unwrap();
        assert_eq!(row.contains(&format!("; status {status}")), status != "converged", "{row}");
        let pk_only = v["pk_sweep_check"]["unmatched"].as_array().map_or(0, Vec::len);
        assert_eq!(row.contains("the p-k sweep has"), pk_only > 0, "{row}");
    }
    // The sample models show each kind of note at least once, so none of the checks above
    // is vacuous.
    for note in ["; divergence at V = ", "start of the range", "beyond the tabulated k", "; status flagged"] {
        assert!(rows.iter().any(|r| r.contains(note)), "{note}: {s}");
    }
}

#[test]
fn each_model_writes_its_own_files() {
    let tmp = temp_dir("files");
    let dir = tmp.path();
    let models = mass_cases(dir, &[1.0, 1.2]);
    let loci = dir.join("vgf.csv").to_string_lossy().into_owned();
    let out =
        ok(&["flutter", &models[0], &models[1], "--loci", &loci, "--density", "1", "--v-max", "4", "--lags", "4"]);
    let s = text(&out.stdout);
    for stem in ["mass-1", "mass-2"] {
        let p = dir.join(format!("vgf-{stem}.csv"));
        assert!(p.is_file(), "{}", p.display());
        assert!(s.contains(&format!("V-g-f table written to {}", p.display())), "{s}");
    }
    // The same file name twice cannot name two models' files.
    std::fs::create_dir_all(dir.join("other")).unwrap();
    let twin = dir.join("other/mass-1.ron").to_string_lossy().into_owned();
    std::fs::copy(&models[0], &twin).unwrap();
    let out = asero(&["flutter", &models[0], &twin, "--loci", &loci, "--density", "1", "--v-max", "4", "--lags", "4"]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains(&models[0]) && err.contains(&twin) && err.contains("'mass-1'"), "{err}");
}

#[test]
fn bad_models_in_a_batch_are_named_before_any_work() {
    let tmp = temp_dir("bad");
    let dir = tmp.path();
    let models = mass_cases(dir, &[1.0]);
    let list = dir.join("cases.txt");
    std::fs::write(&list, format!("{}\n# next one is missing\nnot-there.ron\n", models[0])).unwrap();
    let list = list.to_string_lossy().into_owned();
    let out = asero(&[&["flutter", "--batch", list.as_str()][..], &SWEEP].concat());
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(out.stdout.is_empty(), "nothing runs: {}", text(&out.stdout));
    assert!(err.contains(&format!("{list}:3")), "the list's line: {err}");
    assert!(err.contains(&dir.join("not-there.ron").display().to_string()), "the file: {err}");
    // An empty list.
    std::fs::write(&list, "# nothing yet\n\n").unwrap();
    let out = asero(&["flutter", "--batch", &list, "--density", "1", "--v-max", "4"]);
    let err = text(&out.stderr);
    assert!(err.contains(&list) && err.contains("no model paths"), "{err}");
    // Neither a model nor --batch.
    let out = asero(&["flutter", "--density", "1", "--v-max", "4"]);
    assert_eq!(out.status.code(), Some(2));
    let two = mass_cases(dir, &[1.0, 1.2]);
    // Models in different unit systems under one range are warned about once (the 2-DOF
    // sample states none, Goland ft_slug); the same models' mass cases are not.
    let (goland, section) = (fixture("goland.ron"), fixture("typical-section-2dof.ron"));
    let out = asero(&["flutter", &goland, &section, "--density", "1", "--v-max", "4", "--no-pk-check"]);
    let err = text(&out.stderr);
    let warned: Vec<&str> = err.lines().filter(|l| l.contains("unit systems differ")).collect();
    assert_eq!(
        warned,
        [
            "warning: the models' unit systems differ (1 ft_slug, 1 none stated): the range's numbers (speeds, densities, dynamic pressures) are read in each model's own units, so they are not the same flight conditions"
        ],
        "{err}"
    );
    let out = asero(&[&["flutter", two[0].as_str(), two[1].as_str()][..], &SWEEP].concat());
    assert!(!text(&out.stderr).contains("unit systems"), "{}", text(&out.stderr));
    // A reversed range is the command's error, not the first model's (helper-45: `error:
    // a.ron: sweep range: ...`), and it stops the run before any work.
    for range in
        [["--density", "1", "--v-min", "5", "--v-max", "4"], ["--velocity", "1", "--q-min", "5", "--q-max", "4"]]
    {
        let out = asero(&[&["flutter", two[0].as_str(), two[1].as_str()][..], &range].concat());
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(err.starts_with("error: sweep range: empty or reversed range 5 .. 4"), "{range:?}: {err}");
        assert!(out.stdout.is_empty(), "{}", text(&out.stdout));
    }
}

#[test]
fn jobs_must_be_a_positive_whole_number() {
    let model = fixture("typical-section-2dof.ron");
    for (bad, says) in [
        ("0", "0 threads: at least 1"),
        ("two", "'two' is not a whole number of threads"),
        ("-3", "'-3' is not a whole number of threads"),
    ] {
        let out = asero(&["check", &model, "--jobs", bad]);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "--jobs {bad}: {err}");
        assert!(err.contains("--jobs") && err.contains(says), "--jobs {bad}: {err}");
    }
    ok(&["--jobs", "3", "check", &model]);
}

/// The study's text without Table 3 (its times are measured, so they differ from run to
/// run).
fn without_times(study: &str) -> String {
    let mut keep = true;
    let mut s = String::new();
    for line in study.lines() {
        if line.starts_with("Table 3:") {
            keep = false;
        } else if line.is_empty() {
            keep = true;
        }
        if keep {
            s.push_str(line);
            s.push('\n');
        }
    }
    s
}

#[test]
fn the_study_is_the_same_on_one_thread_and_two() {
    let model = fixture("typical-section-3dof.ron");
    let base = [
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
        "--repetitions",
        "1",
        "--constraints",
        "special",
        "--lags",
        "4",
    ];
    let one = ok(&[&base[..], &["--jobs", "1"]].concat());
    let two = ok(&[&base[..], &["--jobs", "2"]].concat());
    let (a, b) = (text(&one.stdout), text(&two.stdout));
    assert!(a.contains("Table 3:") && a.contains("Table 4"), "{a}");
    assert_eq!(without_times(&a), without_times(&b));
    assert_eq!(text(&one.stderr), text(&two.stderr));
    // JSON: everything but the measured times, exactly.
    let json = |o: &Output| {
        let mut v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        for m in v["timing"]["models"].as_array_mut().unwrap() {
            m["seconds_per_root_extraction"] = serde_json::Value::Null;
        }
        v
    };
    let one = ok(&[&base[..], &["--jobs", "1", "--json"]].concat());
    let two = ok(&[&base[..], &["--jobs", "2", "--json"]].concat());
    let (a, b) = (json(&one), json(&two));
    assert_eq!(a, b);
    assert_eq!(a["reductions"].as_array().unwrap().len(), 6, "{a}");
}

#[test]
fn with_eas_the_summary_picks_the_lowest_equivalent_airspeed() {
    // Sea level and 11 km: the 3-DOF section's onset is lower in true airspeed at sea level
    // but 10 % lower in EAS at 11 km (helper-45: the row gave sea level). In an EAS
    // clearance the critical case is the lowest EAS.
    let models: Vec<String> =
        ["typical-section-3dof.ron", "typical-section-ase.ron"].iter().map(|n| fixture(n)).collect();
    let sweep = ["--altitude", "0,11km", "--v-min", "30", "--v-max", "800", "--eas", "--lags", "4", "--no-pk-check"];
    let s = text(&ok(&[&["flutter", &models[0], &models[1]][..], &sweep].concat()).stdout);
    let rows: Vec<&str> =
        s.lines().skip_while(|l| !l.starts_with("summary: the lowest flutter onset of each model")).skip(1).collect();
    assert_eq!(rows.len(), models.len(), "{s}");
    for (row, m) in rows.iter().zip(&models) {
        let v: serde_json::Value =
            serde_json::from_slice(&ok(&[&["flutter", m.as_str(), "--json"][..], &sweep].concat()).stdout).unwrap();
        let lowest = v["conditions"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|c| c["flutter"].as_array().unwrap().iter())
            .filter(|f| f["direction"] == "destabilizing")
            .map(|f| f["velocity"].as_f64().unwrap() * (f["density"].as_f64().unwrap() / 1.225).sqrt())
            .fold(f64::INFINITY, f64::min);
        let printed: f64 = row.split("(EAS ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
        // Six significant digits printed.
        assert!((printed / lowest - 1.0).abs() < 1e-5, "{row}: the lowest EAS is {lowest}");
        assert!(row.contains("altitude 11 km"), "{row}");
    }
}
