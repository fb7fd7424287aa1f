//! `--plot DIR`: the figures of `asero flutter`, `asero fit` and `asero study`, made from
//! their results with `asero-plot` and written into `DIR` (created if missing) through the
//! atomic writes of [`crate::files`]. File names and contents: docs/plots.md.

use crate::args::PlotFormat;
use crate::lag_sweep::{LagFit, LagSweep};
use crate::vgf_plot::VgfFigure;
use anyhow::{Context, Result, bail};
use asero_flutter::vgf::VgfTable;
use asero_flutter::{FlutterSearch, Sweep};
use asero_model::Model;
use asero_plot::{BarSeries, Bars, Content, Figure, Panel, Series, Style, XTicks};
use asero_rfa::{AeroData, RationalApproximation};
use std::path::{Path, PathBuf};

/// Writes `figure` as `DIR/STEM.svg` and/or `DIR/STEM.png`; returns the files written.
pub fn write(dir: &Path, format: PlotFormat, stem: &str, figure: &Figure) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create the plot folder", dir.display()))?;
    let mut out = Vec::new();
    if matches!(format, PlotFormat::Svg | PlotFormat::Both) {
        let path = dir.join(format!("{stem}.svg"));
        let svg = asero_plot::to_svg(figure).with_context(|| format!("{}", path.display()))?;
        crate::files::write_atomic(&path, svg.as_bytes())?;
        out.push(path);
    }
    if matches!(format, PlotFormat::Png | PlotFormat::Both) {
        let path = dir.join(format!("{stem}.png"));
        let png = asero_plot::to_png(figure).with_context(|| format!("{}", path.display()))?;
        crate::files::write_atomic(&path, &png)?;
        out.push(path);
    }
    Ok(out)
}

/// The line the commands print after writing plots (text mode).
pub fn written(files: &[PathBuf]) -> String {
    let names: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
    format!("plots written: {}", names.join(", "))
}

/// The most legend entries a 600-pixel-high panel holds (one constant for the root locus
/// here and the V-g-f figures).
use crate::vgf_plot::LEGEND_MAX;

/// The suffix of a figure title when roots are unstable at the start of the sweep (the
/// figure then shows no crossing for them: the title says so).
pub fn unstable_note(roots: &[asero_flutter::UnstableRoot]) -> String {
    let names: Vec<&str> = roots.iter().filter(|u| !u.beyond_table).map(|u| u.branch.as_str()).collect();
    if names.is_empty() {
        return String::new();
    }
    format!(" — UNSTABLE AT THE START: {}", names.join(", "))
}

/// `root-locus` (Im λ against Re λ, one series per branch, conjugate twins left out) and
/// `damping-frequency` (the V-g-f figure of every method, [`crate::vgf_plot`]) of a
/// state-space search.
pub fn flutter_statespace(
    model: &str,
    r: &FlutterSearch,
    vgf: &VgfTable,
    figure: &VgfFigure,
) -> Result<Vec<(&'static str, Figure)>> {
    let mut locus = Vec::new();
    // The `(conjugate)` twin of a complex branch mirrors it (the locus in the lower half
    // plane): left out, as in the seed's Fig. 2.
    let drawn: Vec<_> = r.locus.branches.iter().filter(|b| !b.label.ends_with("(conjugate)")).collect();
    // A legend of more than LEGEND_MAX entries runs off the chart: then it names the
    // structural modes only (the lag, actuator and gust branches are drawn unlabelled).
    let structural_only = drawn.len() > LEGEND_MAX;
    for b in drawn {
        let structural = matches!(b.origin, asero_flutter::Origin::Mode(_));
        let label = if structural_only && !structural { "" } else { b.label.as_str() };
        let line = Series::new(label, b.roots.iter().map(|l| (l.re, l.im)).collect(), Style::Line);
        // Lag, actuator and gust-filter roots lie far out on the real axis (−200…−450 1/s
        // on the fighter wing) and would squash the structural loci into slivers: they do
        // not set the axes, they are drawn where they fall inside, and the note under the
        // chart counts the rest.
        locus.push(if structural { line } else { line.clipped("lag, actuator and gust roots") });
    }
    if r.locus.points.is_empty() {
        bail!("--plot: the sweep has no points to plot");
    }
    let what = crate::labels::swept_symbol(&r.locus.sweep);
    let mut panel =
        Panel::new(crate::labels::sweep_text(&r.locus.sweep), "Re λ (1/s)", "Im λ (rad/s)", Content::Lines(locus));
    panel.direction = asero_plot::Direction::Arrows(format!("start; direction of increasing {what}"));
    // Flutter roots cross the imaginary axis at λ = iω, divergence roots at the origin.
    panel.marks = figure.points.iter().map(|p| p.mark(0.0, p.omega, p.label(&figure.sweep, figure.units))).collect();
    let locus = Figure::new(format!("{model}: root locus{}", unstable_note(&r.unstable_at_start)), vec![panel]);
    Ok(vec![("root-locus", locus), ("damping-frequency", crate::vgf_plot::figure(vgf, figure)?)])
}

/// `damping-frequency` of a p-k or k solution: the V-g-f figure of every method
/// ([`crate::vgf_plot`]).
pub fn flutter_frequency_domain(vgf: &VgfTable, figure: &VgfFigure) -> Result<Figure> {
    crate::vgf_plot::figure(vgf, figure)
}

/// Parses `--plot-terms "i,j;k,l"`: 0-based (row, column) of `Q`, row a mode, column a
/// mode, control or gust; a row or column may also be a name.
pub fn parse_terms(text: &str, model: &Model) -> Result<Vec<(usize, usize)>> {
    let columns = crate::labels::column_names(model);
    let index = |tok: &str, names: &[String], what: &str| -> Result<usize> {
        let tok = tok.trim();
        crate::labels::name_or_index(tok, names).map_err(|e| match e {
            crate::labels::Unresolved::Neither => {
                anyhow::anyhow!("--plot-terms {text}: '{tok}' is neither a {what} name nor a 0-based index")
            }
            crate::labels::Unresolved::OutOfRange(i) => {
                anyhow::anyhow!("--plot-terms {text}: {what} index {i} is out of range: there are {}", names.len())
            }
        })
    };
    let mut out = Vec::new();
    for (n, pair) in text.split(';').enumerate() {
        let Some((r, c)) = pair.split_once(',') else {
            bail!("--plot-terms {text}: term {n} ('{pair}') is not 'row,column'");
        };
        out.push((index(r, &model.modes, "row (mode)")?, index(c, &columns, "column")?));
    }
    Ok(out)
}

/// Points of the fine `k` grid of the fitted curves.
pub const FINE_K: usize = 201;

/// `fit-<i>-<j>`: Re and Im of `Q_ij` (tabulated, markers) and `Q̃_ij` (on a fine grid from
/// 0 to `k_max`, a line) against `k`, for each term.
pub fn fit_terms(model: &Model, a: &RationalApproximation, terms: &[(usize, usize)]) -> Result<Vec<(String, Figure)>> {
    let data = AeroData::from_model(model).with_context(|| format!("model '{}'", model.name))?;
    let columns = crate::labels::column_names(model);
    let k_max = data.k_max();
    let fine: Vec<f64> = (0..FINE_K).map(|i| k_max * i as f64 / (FINE_K - 1) as f64).collect();
    let curves: Vec<_> = fine.iter().map(|&k| a.evaluate_at_k(k)).collect();
    let mut out = Vec::new();
    for &(i, j) in terms {
        let tab = |f: fn(num_complex::Complex64) -> f64| -> Vec<(f64, f64)> {
            data.k().iter().enumerate().map(|(l, &k)| (k, f(data.value(l, i, j)))).collect()
        };
        let fit = |f: fn(num_complex::Complex64) -> f64| -> Vec<(f64, f64)> {
            fine.iter().zip(&curves).map(|(&k, q)| (k, f(q[i][j]))).collect()
        };
        let part = |name: &str, f: fn(num_complex::Complex64) -> f64| {
            Panel::new(
                format!("{name} Q[{}, {}]", model.modes[i], columns[j]),
                "reduced frequency k = ωb/V (–)",
                // Q is the generalized force per unit dynamic pressure and unit modal
                // displacement (Eq. 1): its unit is the model's, not a fixed one.
                format!("{name} Q (per unit q)"),
                // The curve first, so the tabulated markers are drawn on top of it.
                Content::Lines(vec![
                    Series::new("rational fit", fit(f), Style::Line),
                    Series::new("tabulated", tab(f), Style::Markers),
                ]),
            )
        };
        let figure = Figure::new(
            format!("{}: Q[{i}, {j}] = Q[{}, {}]", model.name, model.modes[i], columns[j]),
            vec![part("Re", |z| z.re), part("Im", |z| z.im)],
        );
        out.push((format!("fit-{i}-{j}"), figure));
    }
    Ok(out)
}

/// One loop's percentage errors of the study: per eliminated count, per method (truncation,
/// static, dynamic), `(q_f error, ω_f error)`, `None` where a point is missing.
pub type StudyErrors = Vec<[Option<(f64, f64)>; 3]>;

/// `study-<loop>` (`study-special-<loop>`): the q_f and ω_f errors (%) of the three
/// reductions against the number of eliminated modes, as grouped bars (the seed's Figs.
/// 3-4, and 5-8 for the special block). `what` completes the title (`open loop`, `open loop, special constraints`) and
/// `reference` names the model the errors are relative to (`the full model`). `None` if
/// no error exists (the full model has no flutter in the range).
pub fn study(model: &str, what: &str, reference: &str, errors: &StudyErrors, unstable_cases: usize) -> Option<Figure> {
    let categories: Vec<String> = (1..=errors.len()).map(|n| n.to_string()).collect();
    let names = ["truncation", "static residualization", "dynamic residualization"];
    let bars = |pick: fn((f64, f64)) -> f64| Bars {
        categories: categories.clone(),
        series: (0..3)
            .map(|m| BarSeries { label: names[m].into(), values: errors.iter().map(|row| row[m].map(pick)).collect() })
            .collect(),
    };
    if errors.iter().all(|row| row.iter().all(Option::is_none)) {
        return None;
    }
    Some(Figure::new(
        format!("{model}: flutter errors of the reduced models, {what}{}", unstable_suffix(unstable_cases)),
        vec![
            Panel::new(
                "flutter dynamic pressure",
                "eliminated modes",
                format!("q_f error (% of {reference})"),
                Content::Bars(bars(|e| e.0)),
            ),
            Panel::new(
                "flutter frequency",
                "eliminated modes",
                format!("ω_f error (% of {reference})"),
                Content::Bars(bars(|e| e.1)),
            ),
        ],
    ))
}

/// The title's note on cases unstable at the start of the sweep.
fn unstable_suffix(unstable_cases: usize) -> String {
    if unstable_cases > 0 {
        format!(" — {unstable_cases} case(s) UNSTABLE AT THE START of the sweep")
    } else {
        String::new()
    }
}

/// `study-regular-vs-special-<loop>`: per method, the q_f errors (%) with regular and with
/// special constraints against the number of eliminated modes, each against its own full
/// model (the regular fit's, and that `N`'s special fit's): the seed's Fig. 3 beside its
/// Fig. 5 (open loop), or the closed-loop regular errors (which the seed only tabulates,
/// Table 1) beside its Fig. 7. `None` if no error exists.
pub fn study_regular_vs_special(
    model: &str,
    loop_name: &str,
    regular: &StudyErrors,
    special: &StudyErrors,
    unstable_cases: usize,
) -> Option<Figure> {
    if regular.iter().chain(special).all(|row| row.iter().all(Option::is_none)) {
        return None;
    }
    let categories: Vec<String> = (1..=regular.len().max(special.len())).map(|n| n.to_string()).collect();
    let names = ["truncation", "static residualization", "dynamic residualization"];
    let panels = (0..3)
        .map(|m| {
            let series = |label: &str, errors: &StudyErrors| BarSeries {
                label: label.into(),
                values: errors.iter().map(|row| row[m].map(|e| e.0)).collect(),
            };
            Panel::new(
                names[m],
                "eliminated modes",
                "q_f error (% of the full model with the same fit)",
                Content::Bars(Bars {
                    categories: categories.clone(),
                    series: vec![series("regular constraints", regular), series("special constraints", special)],
                }),
            )
        })
        .collect();
    Some(Figure::new(
        format!(
            "{model}: flutter dynamic pressure errors, regular vs special constraints, {loop_name}{}",
            unstable_suffix(unstable_cases)
        ),
        panels,
    ))
}

/// `fit-lags-error` (log10 of the normalized and of the largest term error against `n_L`)
/// and, when the sweeps searched for flutter and found an onset with a p-k point,
/// `fit-lags-flutter` (the p-k differences of the flutter parameter and frequency against
/// `n_L`), each with one series per root mode: the optimized roots and the fixed ones (the
/// same `n_L` range, model and options otherwise).
pub fn fit_lags(optimized: &LagSweep, fixed: &LagSweep) -> Result<(Figure, Option<Figure>)> {
    let names = [format!("optimized roots ({})", optimized.roots.replace('_', "-")), "fixed roots".to_string()];
    let sweeps = [optimized, fixed];
    let lines = |value: &dyn Fn(&LagFit) -> Option<f64>| -> Vec<Series> {
        sweeps
            .iter()
            .zip(&names)
            .map(|(s, name)| {
                let points = s.fits.iter().filter_map(|f| Some((f.lags as f64, value(f)?))).collect();
                Series::new(name.as_str(), points, Style::LineAndMarkers)
            })
            .filter(|s| !s.points.is_empty())
            .collect()
    };
    let log10 = |v: f64| (v > 0.0).then(|| v.log10());
    let x_title = "number of lags n_L";
    let error = Figure::new(
        format!("{}: fit error against the number of lags", optimized.model),
        vec![
            panel_aside(
                "normalized error",
                x_title,
                "log10 of the normalized error (−2 = 1 %)",
                lines(&|f| log10(f.normalized_error)),
            ),
            panel_aside(
                "largest term error",
                x_title,
                "log10 of the max term error (−2 = 1 %)",
                lines(&|f| log10(f.max_term_error)),
            ),
        ],
    );
    let Some(sweep) = optimized.sweep else { return Ok((error, None)) };
    let (p, unit) = match sweep {
        Sweep::Velocity { .. } => ("V_f", "flutter speed"),
        Sweep::DynamicPressure { .. } => ("q_f", "flutter dynamic pressure"),
    };
    let parameter = lines(&|f| f.flutter.as_ref()?.parameter_diff_pct(&sweep));
    let frequency = lines(&|f| f.flutter.as_ref()?.pk_omega_diff_pct);
    if parameter.is_empty() || frequency.is_empty() {
        return Ok((error, None));
    }
    let flutter = Figure::new(
        format!(
            "{}: state-space flutter against p-k on the tables, {}",
            optimized.model,
            crate::labels::sweep_text(&sweep)
        ),
        vec![
            panel_aside(unit, x_title, format!("{p}: p-k − state space, % of state space"), parameter),
            panel_aside("flutter frequency", x_title, "ω_f: p-k − state space, % of state space", frequency),
        ],
    );
    Ok((error, Some(flutter)))
}

/// A line panel against a count (ticks at whole numbers), its legend where asero-plot's
/// [`Legend::Auto`] finds room (a corner of the axes that nothing drawn enters, else beside
/// the axes).
fn panel_aside(title: &str, x_label: &str, y_label: impl Into<String>, series: Vec<Series>) -> Panel {
    Panel { x_ticks: XTicks::Integers, ..Panel::new(title, x_label, y_label, Content::Lines(series)) }
}
