//! The dependency direction of `ARCHITECTURE.md`, as data, and its check.
//!
//! Every workspace crate is listed with the workspace crates it may depend on. A crate not
//! in the table, or an edge not allowed, is a violation: adding a crate or an edge means
//! editing this table and `ARCHITECTURE.md` together.

use anyhow::{Context, Result};
use cargo_metadata::{DependencyKind, MetadataCommand};

/// `(crate, allowed normal dependencies, additionally allowed dev-dependencies)`.
/// Dev-dependencies may reach sideways to the sample problems of `asero-aero` (tests share
/// `Samples::…`), never upwards to the CLI or xtask.
pub const LAYERS: &[(&str, &[&str], &[&str])] = &[
    ("asero-model", &[], &[]),
    ("asero-dlm", &[], &["asero-aero"]),
    ("asero-aero", &["asero-model"], &[]),
    ("asero-rfa", &["asero-model"], &["asero-aero"]),
    ("asero-statespace", &["asero-model", "asero-rfa"], &["asero-aero"]),
    ("asero-reduce", &["asero-model", "asero-rfa", "asero-statespace"], &["asero-aero", "asero-flutter"]),
    ("asero-flutter", &["asero-model", "asero-rfa", "asero-statespace"], &["asero-aero"]),
    ("asero-io", &["asero-model", "asero-rfa", "asero-statespace", "asero-flutter", "asero-reduce"], &["asero-aero"]),
    (
        "asero-response",
        &["asero-model", "asero-rfa", "asero-statespace"],
        &["asero-aero", "asero-wing", "asero-reduce"],
    ),
    ("asero-plot", &[], &[]),
    ("asero-atmosphere", &[], &[]),
    ("asero-beam", &[], &["asero-aero"]),
    ("asero-wing", &["asero-model", "asero-beam", "asero-dlm"], &["asero-aero"]),
    (
        "asero-cli",
        &[
            "asero-model",
            "asero-aero",
            "asero-rfa",
            "asero-statespace",
            "asero-reduce",
            "asero-flutter",
            "asero-io",
            "asero-plot",
            "asero-wing",
            "asero-response",
            "asero-atmosphere",
        ],
        &[],
    ),
    (
        "asero-py",
        &[
            "asero-model",
            "asero-aero",
            "asero-rfa",
            "asero-statespace",
            "asero-reduce",
            "asero-flutter",
            "asero-io",
            "asero-wing",
            "asero-cli",
        ],
        &[],
    ),
    (
        "xtask",
        &[
            "asero-model",
            "asero-aero",
            "asero-rfa",
            "asero-statespace",
            "asero-reduce",
            "asero-flutter",
            "asero-io",
            "asero-response",
        ],
        &[],
    ),
];

/// Edges that a given table forbids, as messages.
pub fn violations(edges: &[(String, String, bool)], table: &[(&str, &[&str], &[&str])]) -> Vec<String> {
    let mut problems = Vec::new();
    for (from, to, dev) in edges {
        if to.is_empty() {
            continue;
        }
        let Some((_, normal, dev_extra)) = table.iter().find(|(name, _, _)| name == from) else {
            problems.push(format!("crate {from} is not in the layer table (xtask/src/layers.rs, ARCHITECTURE.md)"));
            continue;
        };
        let allowed = normal.contains(&to.as_str()) || (*dev && dev_extra.contains(&to.as_str()));
        if !allowed {
            let kind = if *dev { "dev-dependency" } else { "dependency" };
            problems.push(format!("{from} has a {kind} on {to}, which the layers forbid"));
        }
    }
    problems.sort();
    problems.dedup();
    problems
}

/// The workspace's crate-to-crate edges `(from, to, is_dev)`, from `cargo metadata`;
/// every member appears at least once as `(name, "", false)`.
pub fn workspace_edges() -> Result<Vec<(String, String, bool)>> {
    let meta = MetadataCommand::new().no_deps().exec().context("cargo metadata failed")?;
    let names: Vec<String> = meta.workspace_packages().iter().map(|p| p.name.to_string()).collect();
    let mut edges = Vec::new();
    for p in meta.workspace_packages() {
        edges.push((p.name.to_string(), String::new(), false));
        for d in &p.dependencies {
            if names.contains(&d.name) {
                edges.push((p.name.to_string(), d.name.clone(), d.kind == DependencyKind::Development));
            }
        }
    }
    Ok(edges)
}

/// Checks the workspace against [`LAYERS`], and that every crate in the table that exists
/// is a member (the table is not allowed to go stale silently).
pub fn check() -> Result<Vec<String>> {
    let edges = workspace_edges()?;
    let mut problems = violations(&edges, LAYERS);
    for (from, _, _) in &edges {
        if !LAYERS.iter().any(|(n, _, _)| n == from) {
            problems.push(format!("crate {from} is not in the layer table (xtask/src/layers.rs, ARCHITECTURE.md)"));
        }
    }
    problems.sort();
    problems.dedup();
    Ok(problems)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn e(from: &str, to: &str, dev: bool) -> (String, String, bool) {
        (from.into(), to.into(), dev)
    }

    #[test]
    fn the_workspace_follows_the_layers() {
        let problems = check().unwrap();
        assert!(problems.is_empty(), "{problems:#?}");
    }

    #[test]
    fn a_forbidden_edge_is_caught() {
        // The checker itself must fail on the edges ARCHITECTURE.md forbids.
        let bad = [e("asero-rfa", "asero-flutter", false)];
        assert_eq!(
            violations(&bad, LAYERS),
            vec!["asero-rfa has a dependency on asero-flutter, which the layers forbid"]
        );
        let upward = [e("asero-model", "asero-aero", true)];
        assert_eq!(violations(&upward, LAYERS).len(), 1);
        let dev_sideways_to_samples = [e("asero-rfa", "asero-aero", true)];
        assert!(violations(&dev_sideways_to_samples, LAYERS).is_empty());
        let normal_sideways = [e("asero-rfa", "asero-aero", false)];
        assert_eq!(violations(&normal_sideways, LAYERS).len(), 1);
        let unknown = [e("asero-new", "asero-model", false)];
        assert!(violations(&unknown, LAYERS)[0].contains("not in the layer table"));
    }
}
