//! Fits of typical-section aerodynamics: R. T. Jones' two-lag `C(k)` (exactly rational)
//! and Theodorsen's exact `C(k)` (not rational).

mod common;

use asero_rfa::{AeroData, FitSettings, Method, Roots, Status, fit};
use num_complex::Complex64;

/// R. T. Jones' approximation of Theodorsen's function (NACA Report 681, 1940):
/// `C(k) ≈ 1 − 0.165 ik/(ik + 0.0455) − 0.335 ik/(ik + 0.3)`.
fn jones(k: f64) -> Complex64 {
    let s = Complex64::new(0.0, k);
    1.0 - 0.165 * s / (s + 0.0455) - 0.335 * s / (s + 0.3)
}

/// The plunge–pitch block of Theodorsen's typical section (rows and columns `{h, α}`,
/// force in `+h`, moment nose up, the model file's sign) with `C` given: the formulas of
/// `asero_aero::section_q`'s documentation (Theodorsen 1935, NACA Report 496).
/// `Q = Q_nc(ik) + C(k) u wᵀ(ik)` with `Q_nc` quadratic in `ik`, `u = 4π [−1, b(a + ½)]`,
/// `w = [ik, b (1 + (½ − a) ik)]`: the circulatory part has rank 1.
fn section_2dof(k: f64, a: f64, b: f64, c: Complex64) -> [[Complex64; 2]; 2] {
    let pi = std::f64::consts::PI;
    let ik = Complex64::new(0.0, k);
    let k2 = k * k;
    let w_alpha = 1.0 + ik * (0.5 - a);
    [
        [2.0 * pi * k2 - 4.0 * pi * ik * c, 2.0 * b * (-pi * ik - pi * a * k2 - 2.0 * pi * c * w_alpha)],
        [
            2.0 * b * (-pi * a * k2 + 2.0 * pi * (a + 0.5) * ik * c),
            2.0 * b * b * (-pi * (0.5 - a) * ik + pi * (0.125 + a * a) * k2 + 2.0 * pi * (a + 0.5) * c * w_alpha),
        ],
    ]
}

const A: f64 = -0.2;
const B: f64 = 1.0;

fn k_grid() -> Vec<f64> {
    vec![0.0, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0]
}

fn jones_data() -> AeroData {
    let k = k_grid();
    let q = k.iter().map(|&k| section_2dof(k, A, B, jones(k)).iter().map(|r| r.to_vec()).collect()).collect();
    AeroData::from_complex(2, 0, 0, k, q).unwrap()
}

#[test]
fn the_2dof_formulas_here_agree_with_asero_aero() {
    // An independent check of the test's own formulas: with Theodorsen's C they are the
    // h-α block of asero-aero's section (flap of zero chord, c = 1). Both evaluate the same
    // closed forms with O(1) terms: 1e-12 is round-off.
    for k in k_grid() {
        let mine = section_2dof(k, A, B, asero_aero::theodorsen(k));
        let theirs = asero_aero::section_q(k, A, B, 1.0);
        for i in 0..2 {
            for j in 0..2 {
                assert!((mine[i][j] - theirs[i][j]).norm() < 1e-12 * (1.0 + theirs[i][j].norm()), "k {k} ({i},{j})");
            }
        }
    }
}

#[test]
fn jones_section_is_fitted_exactly_by_ms_with_jones_roots() {
    // With Jones' C the section is exactly Eq. (2) with two lags: ik·L_m = ik − γ_m L_m
    // makes C(k) w(ik) = polynomial + Σ_m L_m (−a_m)(w0 − γ_m w1), so lag matrix m is
    // −a_m u (w0 − γ_m w1)ᵀ, rank 1, which D[:,m] E[m,:] represents with n_L = 2.
    let data = jones_data();
    let settings = FitSettings { roots: Roots::Given(vec![0.0455, 0.3]), ..FitSettings::default() };
    let f = fit(&data, &settings).unwrap();
    assert_eq!(f.report.status, Status::Converged);
    assert_eq!(f.approximation.aero_states(), 2);
    // Round-off amplified by the lag basis over 12 k (roots 0.0455 and 0.3): 1e-10.
    assert!(f.report.errors.normalized_error < 1e-10, "{:e}", f.report.errors.normalized_error);
    // The rank requirement, checked on Roger's fit with the same roots (exact too): each
    // lag matrix has rank 1 (the second singular value of a 2x2 matrix is |det|/σ1).
    let roger = fit(&data, &FitSettings { method: Method::Roger, ..settings.clone() }).unwrap();
    assert!(roger.report.errors.normalized_error < 1e-10);
    let a = &roger.approximation;
    for m in 0..2 {
        let c = |i: usize, j: usize| a.D[i][m * 2 + j];
        let det = c(0, 0) * c(1, 1) - c(0, 1) * c(1, 0);
        let fro2 = (0..2).flat_map(|i| (0..2).map(move |j| (i, j))).map(|(i, j)| c(i, j).powi(2)).sum::<f64>();
        assert!(det.abs() < 1e-9 * fro2, "lag matrix {m}: det {det:e}, |C|^2 {fro2:e}");
    }
    // And one lag is not enough: the data need both.
    let one = fit(&data, &FitSettings { roots: Roots::Given(vec![0.1]), ..FitSettings::default() }).unwrap();
    assert!(one.report.errors.normalized_error > 1e-4, "{:e}", one.report.errors.normalized_error);
}

#[test]
fn ms_beats_roger_with_as_many_states_on_the_3dof_section() {
    let model = asero_aero::Samples::typical_section_3dof();
    let data = AeroData::from_model(&model).unwrap();
    assert!(data.n_tables() >= 10 && data.k()[0] == 0.0 && data.k_max() == 1.0);
    let ms = fit(&data, &FitSettings { roots: Roots::Default { lags: 4 }, ..FitSettings::default() }).unwrap();
    // Roger with one lag per column has n_q = 4 states, as many as MS with 4 lags.
    let roger =
        fit(&data, &FitSettings { method: Method::Roger, roots: Roots::Default { lags: 1 }, ..FitSettings::default() })
            .unwrap();
    assert_eq!(ms.approximation.aero_states(), 4);
    assert!(roger.approximation.aero_states() >= ms.approximation.aero_states());
    let (e_ms, e_r) = (ms.report.errors.normalized_error, roger.report.errors.normalized_error);
    assert!(e_ms < e_r, "MS {e_ms:e} vs Roger {e_r:e}");
}

#[test]
fn ms_error_falls_as_the_number_of_lags_grows() {
    let data = AeroData::from_model(&asero_aero::Samples::typical_section_3dof()).unwrap();
    let errors: Vec<f64> = [2, 4, 6, 8]
        .iter()
        .map(|&lags| {
            let f = fit(
                &data,
                &FitSettings {
                    roots: Roots::Default { lags },
                    root_optimization: asero_rfa::RootOptimization::Off,
                    ..FitSettings::default()
                },
            )
            .unwrap();
            assert_eq!(f.report.status, Status::Converged);
            f.report.errors.normalized_error
        })
        .collect();
    for w in errors.windows(2) {
        assert!(w[1] < w[0], "errors by n_L = 2, 4, 6, 8: {errors:?}");
    }
}
