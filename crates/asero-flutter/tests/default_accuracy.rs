//! Accurate by default (issue #13): random 2- and 3-DOF typical sections with exact
//! Theodorsen aerodynamics, tabulated at the default reduced frequencies and fitted with
//! no options, flutter in the state space within 0.2 % of the exact solution.

use asero_aero::{Flap, GustColumn, TypicalSection};
use asero_flutter::kmethod::{KSettings, k_method};
use asero_flutter::{Direction, LocusSettings, Sweep, flutter_search};
use asero_rfa::{FitSettings, fit_model};
use asero_statespace::Assembler;

/// A small seeded generator (SplitMix64): the same cases every run.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A random section over ranges at least as wide as the samples': μ 5–80, a −0.5…0.2,
/// ω_h/ω_α 0.2–0.9, x_α 0–0.3, r_α² from x_α² + 0.05 to 0.5; with a flap, ω_β/ω_α 1.5–4
/// (above pitch), hinge c 0.4–0.8. b = 1, ω_α = 1, ρ = 1.
fn random_section(rng: &mut Rng, flap: bool, n: usize) -> TypicalSection {
    let x_alpha = rng.uniform(0.0, 0.3);
    TypicalSection {
        name: format!("random section {n}"),
        a: rng.uniform(-0.5, 0.2),
        x_alpha,
        r_alpha2: rng.uniform(x_alpha * x_alpha + 0.05, 0.5),
        omega_h: rng.uniform(0.2, 0.9),
        omega_alpha: 1.0,
        mu: rng.uniform(5.0, 80.0),
        flap: if flap {
            Flap::Structural {
                c: rng.uniform(0.4, 0.8),
                x_beta: rng.uniform(0.0, 0.02),
                r_beta2: rng.uniform(0.004, 0.01),
                omega_beta: rng.uniform(1.5, 4.0),
            }
        } else {
            Flap::None
        },
        gust: GustColumn::None,
        ..TypicalSection::default()
    }
}

#[test]
fn default_fits_flutter_within_two_tenths_of_a_percent_of_the_exact_solution() {
    let mut rng = Rng(13);
    let mut checked = 0;
    let mut worst: f64 = 0.0;
    let mut drawn = 0;
    while checked < 24 && drawn < 200 {
        drawn += 1;
        let section = random_section(&mut rng, drawn % 2 == 0, drawn);
        // The reference: the k-method on 801 tables of the exact aerodynamics to k = 4
        // (a natural spline of them reproduces Theodorsen's function to ~1e-8; the
        // k-method and p-k agree to 1e-8 there, tests/pk_typical_section.rs).
        let dense = TypicalSection {
            reduced_frequencies: (0..=800).map(|i| 4.0 * i as f64 / 800.0).collect(),
            ..section.clone()
        }
        .model()
        .unwrap();
        let sweep = Sweep::Velocity { density: 1.0, v_min: 0.5, v_max: 20.0 };
        let reference = k_method(&dense, sweep, &KSettings::default()).unwrap();
        let Some(exact) = reference.flutter.iter().find(|f| f.direction == Direction::Destabilizing) else { continue };
        // Inside the default table (k ≤ 1) and clear of the sweep's ends.
        if exact.k > 1.0 || exact.velocity > 15.0 {
            continue;
        }
        let model = section.model().unwrap();
        // No fit options: the library's defaults are the CLI's.
        let fit = fit_model(&model, &FitSettings::default()).unwrap();
        assert_ne!(fit.report.status, asero_rfa::Status::NotConverged, "{}: {:?}", section.name, fit.report);
        let asm = Assembler::new(&model, &fit.approximation).unwrap();
        let ss = flutter_search(&asm, sweep, &LocusSettings::default()).unwrap();
        let f = ss.flutter.iter().find(|f| f.direction == Direction::Destabilizing).expect("state-space flutter");
        let (dv, dw) = (f.velocity / exact.velocity - 1.0, f.omega / exact.omega - 1.0);
        eprintln!(
            "{}: mu {:.1} a {:.2} wh {:.2} flap {}: V {:.5} vs {:.5} ({:+.3} %), w {:+.3} %, k {:.3}, fit {:.2e} {:?}",
            section.name,
            section.mu,
            section.a,
            section.omega_h,
            drawn % 2 == 0,
            f.velocity,
            exact.velocity,
            100.0 * dv,
            100.0 * dw,
            exact.k,
            fit.report.errors.normalized_error,
            fit.report.status
        );
        worst = worst.max(dv.abs()).max(dw.abs());
        checked += 1;
    }
    eprintln!("worst {:.4} % over {checked} of {drawn}", 100.0 * worst);
    // The acceptance: at least 20 cases, each within 0.2 % in speed and frequency.
    assert!(checked >= 20, "only {checked} of {drawn} sections flutter inside the table");
    assert!(worst < 2e-3, "worst difference {:.4} %", 100.0 * worst);
}
