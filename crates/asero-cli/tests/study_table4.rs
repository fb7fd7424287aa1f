//! `asero study`'s Table 4 (the gust response errors of the reduced models) end to end:
//! its figures against `asero_response` run in the test on systems assembled here, and
//! the model without a gust column. The small typical section with a Dryden gust and
//! gains keeps the run short (the default model's Table 4 is checked in
//! `reduce_study.rs`, in the study that test runs anyway).

use asero_model::{Format, Model};
use asero_reduce::Method;
use asero_response::{OneMinusCosine, TimeSettings, TurbulenceSettings};
use asero_statespace::{Assembler, FlightCondition};
use serde_json::Value;
use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn study(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_asero"))
        .args(["study", "--json", "--quiet", "--repetitions", "1", "--no-pk-check"])
        .args(args)
        .current_dir(root())
        .output()
        .expect("asero runs");
    assert!(out.status.success(), "asero study failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Same within round-off: the study and the test run the same deterministic code on the
/// same system, so only the JSON's shortest round-trip printing (exact) could differ.
fn same(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-12 * b.abs(), "{what}: study {a} vs test {b}");
}

const SECTION: &str = "fixtures/typical-section-ase.ron";
const SECTION_ARGS: &[&str] =
    &["--density", "1.225", "--v-min", "20", "--v-max", "600", "--eliminate-up-to", "1", "--gains", "-0.002,0"];

/// The full model's σ and 1-cos peaks in Table 4 are `asero_response` on the full model
/// assembled here (the CLI's default fit is `FitSettings::default()`), open and closed
/// loop, and the truncated model's are those of `reduce_modes` on that same system: Table
/// 4 reduces the assembled full system, as the study's flutter cases do.
#[test]
fn table4_figures_are_asero_response_on_the_assembled_systems() {
    let v = study(&[&[SECTION][..], SECTION_ARGS].concat());
    let t = &v["table4"];
    let full_open = num(&v["full"]["open_loop"]["velocity"]);
    same(num(&t["flight"]["velocity"]), 0.8 * full_open, "0.8 V_f");
    let text = std::fs::read_to_string(root().join(SECTION)).unwrap();
    let model = Model::from_str_as(&text, Format::Ron).unwrap();
    let fit = asero_rfa::fit_model(&model, &asero_rfa::FitSettings::default()).unwrap();
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    let flight = FlightCondition::new(num(&t["flight"]["q"]), num(&t["flight"]["velocity"])).unwrap();
    let band = num(&t["band"]);
    same(band, asm.k_max() * flight.velocity / asm.semichord(), "band");
    let open = asm.assemble(flight).unwrap();
    let gains = open.gains_from_list(&[-0.002, 0.0]).unwrap();
    let settings = TurbulenceSettings { band: Some(band), ..Default::default() };
    let eliminated: Vec<usize> = v["reductions"][0]["eliminated_modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| model.mode_index(n.as_str().unwrap()).unwrap())
        .collect();
    let cases = t["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 2 * 3, "two loops, one N, three methods");
    for (loop_, g) in [("open", None), ("closed", Some(&gains))] {
        let close = |s: asero_statespace::StateSpace| match g {
            Some(g) => s.closed_loop(g).unwrap(),
            None => s,
        };
        let full = asero_response::continuous_turbulence(&close(open.clone()), &settings).unwrap();
        let truncated = asero_response::continuous_turbulence(
            &close(asero_reduce::reduce_modes(&open, &eliminated, Method::Truncation).unwrap()),
            &settings,
        )
        .unwrap();
        let case = cases.iter().find(|c| c["loop"] == loop_ && c["method"] == "truncation").unwrap();
        let outputs = case["turbulence"]["outputs"].as_array().unwrap();
        assert_eq!(outputs.len(), truncated.outputs.len(), "{loop_}: one entry per output of the reduced model");
        for (o, r) in outputs.iter().zip(&truncated.outputs) {
            assert_eq!(o["name"], r.name.as_str());
            let f = full.outputs.iter().find(|f| f.name == r.name).unwrap();
            match (f.rms.value(), r.rms.value()) {
                (Some(fv), Some(rv)) => {
                    same(num(&o["rms"]["full"]), fv, &format!("{loop_} {} full sigma", r.name));
                    same(num(&o["rms"]["reduced"]), rv, &format!("{loop_} {} truncated sigma", r.name));
                    same(num(&o["rms"]["error"]), (rv - fv) / fv, &format!("{loop_} {} error", r.name));
                }
                // The accelerometer: white noise reaches it (the Dryden filter's direct term).
                (None, None) => {
                    assert!(o["rms"]["full"].is_null() && o["rms"]["error"].is_null(), "{o}");
                    assert_eq!(o["rms"]["full_infinite"], "feedthrough", "{o}");
                }
                other => panic!("{loop_} {}: {other:?}", r.name),
            }
        }
        // The 1-cos gust of H = 10 semichords on the first gust column, U_ds = 1.
        let gust = OneMinusCosine::new(10.0 * asm.semichord(), 1.0).unwrap();
        let gsys = close(gust.assemble(&asm, flight, 0).unwrap());
        let r = asero_response::one_minus_cosine(&gsys, &gust, &TimeSettings::default()).unwrap();
        let h10 = &case["one_minus_cosine"]["gusts"][0];
        assert_eq!(num(&h10["gradient_semichords"]), 10.0);
        for (o, p) in h10["outputs"].as_array().unwrap().iter().zip(&r.peaks) {
            same(num(&o["full"]), p.abs(), &format!("{loop_} {} full 1-cos peak", o["name"]));
        }
    }
    // Dynamic residualization of the pitch mode makes the pitch rate's sigma infinite
    // (the filter's direct term reaches the residualized rate): reported, with the band.
    let dynamic = cases.iter().find(|c| c["loop"] == "open" && c["method"] == "dynamic").unwrap();
    assert!(dynamic["turbulence"]["worst_rms_error"].is_null(), "{dynamic}");
    assert_eq!(dynamic["turbulence"]["rms_infinite"], serde_json::json!(["pitch rate"]));
    assert!(num(&dynamic["turbulence"]["worst_band_rms_error"]) > 0.0);
}

/// HA145B has no gust column: `table4` is `null` and `table4_note` says why.
#[test]
fn a_model_without_gust_columns_has_no_table4() {
    let v = study(&[
        "fixtures/ha145b.ron",
        "--density",
        "1.1468e-7",
        "--v-min",
        "1000",
        "--v-max",
        "20000",
        "--eliminate-up-to",
        "1",
    ]);
    assert!(v["table4"].is_null(), "{}", v["table4"]);
    assert!(v["table4_note"].as_str().unwrap().contains("no gust column"), "{}", v["table4_note"]);
}
