//! `asero flutter` on several model files in one call: `asero flutter A.ron B.ron ...`
//! and `--batch FILE` (one model path per line), with the same options for every model, as
//! a mass-case or configuration sweep runs them.
//!
//! Every model is read and checked before any work starts, so a mistyped path or a bad
//! file is reported at once, naming the file (and the list's line). The models then run
//! in parallel ([`crate::parallel::map`]); each model's report is printed in the order
//! given, exactly as `asero flutter MODEL` alone prints it after a `=== model PATH ===`
//! line, then a summary of the lowest flutter onset of each model. With `--json`, stdout
//! is one array in the order given, each entry `{"model": PATH, "report": ...}`, the
//! report being what `asero flutter PATH --json` alone writes. Figures and `--loci` files
//! are each model's own: `--plot DIR` writes under `DIR/<model's file stem>/`, `--loci
//! V.csv` writes `V-<stem>.csv`. One model given as `MODEL` alone is the one-model command
//! as it always was.

use crate::flutter_cmd::FlutterArgs;
use crate::flutter_conditions::{Json, compute};
use anyhow::{Result, bail};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One model of the run: its path, and where it was listed (`--batch FILE`, line).
struct Listed {
    path: PathBuf,
    line: Option<(PathBuf, usize)>,
}

impl Listed {
    /// The error prefix of a model given in a batch list: `LIST:LINE`.
    fn origin(&self) -> Option<String> {
        self.line.as_ref().map(|(list, n)| format!("{}:{n}", list.display()))
    }
}

/// The model paths of a `--batch` list: one per line, `#` to the end of a line a comment,
/// blank lines skipped, relative paths relative to the list's folder.
fn batch_list(list: &Path) -> Result<Vec<Listed>> {
    let text = crate::files::read_text(list)?;
    let dir = list.parent().unwrap_or(Path::new(""));
    let models: Vec<Listed> = text
        .lines()
        .enumerate()
        .filter_map(|(i, line)| {
            let path = line.split('#').next().unwrap_or("").trim();
            (!path.is_empty()).then(|| Listed { path: dir.join(path), line: Some((list.to_path_buf(), i + 1)) })
        })
        .collect();
    if models.is_empty() {
        bail!(
            "{}: --batch: no model paths in the list (one model file per line; `#` starts a comment)",
            list.display()
        );
    }
    Ok(models)
}

/// The models of the command line, then those of `--batch`.
fn listed(args: &FlutterArgs) -> Result<Vec<Listed>> {
    let mut models: Vec<Listed> = args.models.iter().map(|p| Listed { path: p.clone(), line: None }).collect();
    if let Some(list) = &args.batch {
        models.extend(batch_list(list)?);
    }
    Ok(models)
}

/// Each model's file stem, which names its figures and `--loci` file; two models with
/// the same stem are refused when there are such files to write.
fn stems(models: &[Listed], args: &FlutterArgs) -> Result<Vec<String>> {
    let stems: Vec<String> = models
        .iter()
        .map(|m| m.path.file_stem().map_or_else(|| "model".into(), |s| s.to_string_lossy().into_owned()))
        .collect();
    if args.plots.plot.is_some() || args.loci.is_some() {
        for (i, s) in stems.iter().enumerate() {
            if let Some(j) = stems[..i].iter().position(|t| t == s) {
                bail!(
                    "{} and {}: both are named '{s}', which names each model's --plot folder and --loci file; \
                     rename one of the files",
                    models[j].path.display(),
                    models[i].path.display()
                );
            }
        }
    }
    Ok(stems)
}

/// The arguments of one model: its path, its own plot folder and `--loci` file.
fn model_args(args: &FlutterArgs, model: &Listed, stem: &str) -> FlutterArgs {
    let mut one = args.clone();
    one.model = model.path.clone();
    one.plots.plot = args.plots.plot.as_ref().map(|d| d.join(stem));
    one.loci = args.loci.as_ref().map(|p| {
        let base = p.file_stem().map_or("loci".into(), |s| s.to_string_lossy().into_owned());
        let ext = p.extension().map_or("csv".into(), |s| s.to_string_lossy().into_owned());
        p.with_file_name(format!("{base}-{stem}.{ext}"))
    });
    one
}

/// `f` with each line it writes to stderr (warnings, notes) prefixed by the model's file,
/// `a.ron: warning: …`, so that a model's warnings can be told from another's (the same
/// warning twice, or with `--json` no header on stdout to go by; helper-45).
fn named_stderr<R>(model: &Listed, f: impl FnOnce() -> Result<R>) -> Result<R> {
    crate::terminal::with_stderr_prefix(&format!("{}: ", model.path.display()), f)
}

/// An error of one model's run, naming the model's file where the error does not yet.
fn naming(e: anyhow::Error, model: &Listed) -> anyhow::Error {
    let path = model.path.display().to_string();
    if format!("{e:#}").contains(&path) { e } else { e.context(path) }
}

/// One entry of the `--json` array.
#[derive(Serialize)]
struct Entry<'a> {
    /// The model file, as given (a `--batch` entry joined to the list's folder).
    model: String,
    /// What `asero flutter MODEL --json` writes for it.
    report: Json<'a>,
}

/// Runs `asero flutter` on the models of the command line and `--batch`.
pub fn run(args: &FlutterArgs) -> Result<()> {
    let models = listed(args)?;
    if models.len() == 1 && args.batch.is_none() {
        let one = FlutterArgs { model: models[0].path.clone(), ..args.clone() };
        return crate::flutter_conditions::run(&one);
    }
    // The range checked once, before any model: a reversed `--v-min`/`--v-max` or
    // `--q-min`/`--q-max` is the command's error, not the first model's (helper-45 F15:
    // `error: a.ron: sweep range: ...`).
    args.sweep.check_order()?;
    // Every model read and checked first: a bad file or path ends the run before any work.
    let mut units: Vec<(&'static str, usize)> = Vec::new();
    for m in &models {
        match crate::files::read_model(&m.path) {
            Ok(model) => {
                let name = model.units.map_or("none stated", |u| u.name());
                match units.iter_mut().find(|(n, _)| *n == name) {
                    Some((_, count)) => *count += 1,
                    None => units.push((name, 1)),
                }
            }
            Err(e) => {
                return Err(match m.origin() {
                    Some(o) => e.context(o),
                    None => e,
                });
            }
        }
    }
    // One range for models in different unit systems means different flight conditions:
    // `--density 1.225` is sea level in kg/m^3 and 630 times it in slug/ft^3 (helper-45).
    if units.len() > 1 {
        let list: Vec<String> = units.iter().map(|(n, c)| format!("{c} {n}")).collect();
        crate::terminal::errln(&format!(
            "warning: the models' unit systems differ ({}): the range's numbers (speeds, densities, dynamic \
             pressures) are read in each model's own units, so they are not the same flight conditions",
            list.join(", ")
        ))?;
    }
    let stems = stems(&models, args)?;
    let items: Vec<(&Listed, FlutterArgs)> =
        models.iter().zip(&stems).map(|(m, s)| (m, model_args(args, m, s))).collect();
    let label = |(m, _): &(&Listed, FlutterArgs)| m.path.display().to_string();
    if args.json {
        let outcomes = crate::parallel::map("models", &items, label, |(m, a)| {
            named_stderr(m, || {
                let o = compute(a).map_err(|e| naming(e, m))?;
                o.json_warnings()?;
                Ok(o)
            })
        })?;
        let entries: Vec<Entry> = models
            .iter()
            .zip(&outcomes)
            .map(|(m, o)| Entry { model: m.path.display().to_string(), report: o.json() })
            .collect();
        let text = serde_json::to_string_pretty(&entries).expect("flutter reports serialize");
        return Ok(crate::terminal::outln(&text)?);
    }
    // Each model's report printed as it alone would be (held back and written in order).
    let onsets = crate::parallel::map("models", &items, label, |(m, a)| {
        named_stderr(m, || {
            let o = compute(a).map_err(|e| naming(e, m))?;
            crate::terminal::outln(&format!("=== model {} ===", m.path.display()))?;
            o.print(a)?;
            crate::terminal::outln("")?;
            Ok(o.summary_words())
        })
    })?;
    crate::terminal::out(&summary(&models, &onsets))?;
    Ok(())
}

/// The closing table: one row per model with its lowest flutter onset and what
/// [`crate::flutter_conditions::summary_words`] adds.
fn summary(models: &[Listed], onsets: &[String]) -> String {
    let mut s = String::from("summary: the lowest flutter onset of each model\n");
    let names: Vec<String> = models.iter().map(|m| m.path.display().to_string()).collect();
    let width = names.iter().map(|n| n.chars().count()).max().unwrap_or(0);
    for (n, o) in names.iter().zip(onsets) {
        writeln!(s, "  {n:<width$}  {o}").unwrap();
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batch_lists_skip_comments_and_blank_lines() {
        let dir = std::env::temp_dir().join(format!("asero-batch-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let list = dir.join("cases.txt");
        std::fs::write(&list, "# mass cases\n\na.ron\n  sub/b.json   # heavy\n/abs/c.ron\n").unwrap();
        let got = batch_list(&list).unwrap();
        let paths: Vec<PathBuf> = got.iter().map(|m| m.path.clone()).collect();
        assert_eq!(paths, vec![dir.join("a.ron"), dir.join("sub/b.json"), PathBuf::from("/abs/c.ron")]);
        assert_eq!(got[1].origin().unwrap(), format!("{}:4", list.display()));
        std::fs::write(&list, "# nothing\n\n").unwrap();
        let e = batch_list(&list).err().unwrap().to_string();
        assert!(e.contains("no model paths"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
