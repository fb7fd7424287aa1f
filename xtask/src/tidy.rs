//! Structural rules of ARCHITECTURE.md that ordinary `cargo test` checks:
//! every crate root opens with a `//!` doc; only the CLI, `asero-io` and xtask touch
//! files; only the CLI and xtask use `anyhow`; no two files of a crate import each other,
//! directly or round a longer circle (a module and its own submodules aside); no function
//! of the CLI is longer than [`CLI_MAX_FN_LINES`].

use std::path::{Path, PathBuf};

/// Crates allowed to do file I/O.
pub const FILE_IO_CRATES: &[&str] = &["asero-cli", "asero-io", "xtask"];
/// Crates allowed to depend on `anyhow`.
pub const ANYHOW_CRATES: &[&str] = &["asero-cli", "xtask"];
/// The longest function the CLI may have, in lines: a command is parsing, calling the
/// libraries and printing a report; anything longer hides a step that wants a name.
pub const CLI_MAX_FN_LINES: usize = 120;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask sits in the workspace root").to_path_buf()
}

fn crate_dirs() -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(workspace_root().join("crates"))
        .expect("crates/ exists")
        .map(|e| e.expect("readable crates/ entry").path())
        .filter(|p| p.join("Cargo.toml").exists())
        .collect();
    dirs.push(workspace_root().join("xtask"));
    dirs.sort();
    dirs
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Every violation of the rules above, as messages.
pub fn check() -> Vec<String> {
    let mut problems = Vec::new();
    for dir in crate_dirs() {
        let name = dir.file_name().unwrap().to_string_lossy().to_string();
        for root in ["src/lib.rs", "src/main.rs"] {
            let p = dir.join(root);
            if let Ok(text) = std::fs::read_to_string(&p)
                && !text.starts_with("//!")
            {
                problems.push(format!("{}: does not open with a //! doc", p.display()));
            }
        }
        let manifest = std::fs::read_to_string(dir.join("Cargo.toml")).unwrap_or_default();
        if manifest.lines().any(|l| l.trim_start().starts_with("anyhow")) && !ANYHOW_CRATES.contains(&name.as_str()) {
            problems.push(format!("{name}: depends on anyhow; libraries use thiserror"));
        }
        if !FILE_IO_CRATES.contains(&name.as_str()) {
            let mut files = Vec::new();
            rust_files(&dir.join("src"), &mut files);
            for f in files {
                let text = std::fs::read_to_string(&f).unwrap_or_default();
                for (i, line) in text.lines().enumerate() {
                    let code = line.split("//").next().unwrap_or("");
                    if code.contains("std::fs") || code.contains("File::open") || code.contains("File::create") {
                        problems.push(format!("{}:{}: file I/O in a numerical crate", f.display(), i + 1));
                    }
                }
            }
        }
    }
    for dir in crate_dirs() {
        problems.extend(import_circles(&dir.join("src")));
    }
    problems.extend(long_functions(&workspace_root().join("crates/asero-cli/src"), CLI_MAX_FN_LINES));
    problems
}

/// The code of a file without comments and without its `#[cfg(test)] mod tests` (which
/// asero keeps at the end of a file).
fn code_of(text: &str) -> String {
    let body = match text.find("#[cfg(test)]\nmod tests") {
        Some(i) => &text[..i],
        None => text,
    };
    body.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n")
}

/// The module path of a file under `src` (`""` for the crate root).
fn module_path(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).expect("a file under src").with_extension("");
    let mut parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().to_string()).collect();
    if matches!(parts.last().map(String::as_str), Some("lib" | "main" | "mod")) {
        parts.pop();
    }
    parts.join("::")
}

/// Whether `a` is `b` or a module inside it.
fn within(a: &str, b: &str) -> bool {
    b.is_empty() || a == b || a.starts_with(&format!("{b}::"))
}

/// The modules a file's code names through `crate::…` and `super::…` paths.
fn modules_used(code: &str, this: &str, modules: &[String]) -> Vec<String> {
    let ident = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == ':';
    let mut used = Vec::new();
    for (prefix, base) in
        [("crate::", String::new()), ("super::", this.rsplit_once("::").map_or(String::new(), |p| p.0.to_string()))]
    {
        for (i, _) in code.match_indices(prefix) {
            if code[..i].ends_with(|c: char| c.is_ascii_alphanumeric() || c == '_' || c == ':') {
                continue;
            }
            let path: String = code[i + prefix.len()..].chars().take_while(|&c| ident(c)).collect();
            let parts: Vec<&str> = path.split("::").filter(|p| !p.is_empty()).collect();
            // The longest prefix of the path that is a module of the crate.
            for k in (1..=parts.len()).rev() {
                let joined = parts[..k].join("::");
                let candidate = if base.is_empty() { joined } else { format!("{base}::{joined}") };
                if modules.contains(&candidate) {
                    used.push(candidate);
                    break;
                }
            }
        }
    }
    used.sort();
    used.dedup();
    used
}

/// Circles of imports between the files of one crate (`src`), each as a message naming
/// the files round it. A module using its own parent or child does not count.
pub fn import_circles(src: &Path) -> Vec<String> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    files.sort();
    let modules: Vec<String> = files.iter().map(|f| module_path(src, f)).collect();
    let edges: Vec<Vec<usize>> = files
        .iter()
        .zip(&modules)
        .map(|(f, m)| {
            let code = code_of(&std::fs::read_to_string(f).unwrap_or_default());
            modules_used(&code, m, &modules)
                .iter()
                .filter(|u| !within(m, u) && !within(u, m))
                .filter_map(|u| modules.iter().position(|x| x == u))
                .collect()
        })
        .collect();
    // Depth-first search; a back edge closes a circle.
    let mut problems = Vec::new();
    let mut state = vec![0u8; files.len()]; // 0 new, 1 on the stack, 2 done
    fn visit(n: usize, edges: &[Vec<usize>], state: &mut [u8], stack: &mut Vec<usize>, found: &mut Vec<Vec<usize>>) {
        state[n] = 1;
        stack.push(n);
        for &m in &edges[n] {
            if state[m] == 1 {
                let start = stack.iter().position(|&x| x == m).expect("on the stack");
                found.push(stack[start..].to_vec());
            } else if state[m] == 0 {
                visit(m, edges, state, stack, found);
            }
        }
        stack.pop();
        state[n] = 2;
    }
    let mut found = Vec::new();
    for n in 0..files.len() {
        if state[n] == 0 {
            visit(n, &edges, &mut state, &mut Vec::new(), &mut found);
        }
    }
    for circle in found {
        let names: Vec<String> = circle.iter().chain(circle.first()).map(|&i| files[i].display().to_string()).collect();
        problems.push(format!("import circle: {}", names.join(" -> ")));
    }
    problems
}

/// Functions under `dir` longer than `max` lines (from the `fn` line to its closing brace
/// at the same indentation).
pub fn long_functions(dir: &Path, max: usize) -> Vec<String> {
    let mut files = Vec::new();
    rust_files(dir, &mut files);
    files.sort();
    let mut problems = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        let lines: Vec<&str> = text.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            let trimmed = line.trim_start();
            let indent = &line[..line.len() - trimmed.len()];
            let is_fn = ["fn ", "pub fn ", "pub(crate) fn "].iter().any(|p| trimmed.starts_with(p));
            if !is_fn || trimmed.ends_with(';') {
                continue;
            }
            let close = format!("{indent}}}");
            if let Some(end) = lines[i + 1..].iter().position(|l| *l == close) {
                let length = end + 2;
                if length > max {
                    let name = trimmed.split('(').next().unwrap_or(trimmed);
                    problems.push(format!("{}:{}: {name} is {length} lines (at most {max})", f.display(), i + 1));
                }
            }
        }
    }
    problems
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_tree_is_tidy() {
        let problems = super::check();
        assert!(problems.is_empty(), "{problems:#?}");
    }

    /// The circle check finds a circle of three files and ignores parent/child use (so
    /// that the clean result above means something).
    #[test]
    fn the_circle_check_finds_circles() {
        let dir = std::env::temp_dir().join(format!("asero-tidy-{}", std::process::id()));
        let src = dir.join("src");
        std::fs::create_dir_all(src.join("d")).unwrap();
        std::fs::write(src.join("lib.rs"), "//! x\nmod a;\nmod b;\nmod c;\nmod d;\n").unwrap();
        std::fs::write(src.join("a.rs"), "use crate::b::B;\n").unwrap();
        std::fs::write(src.join("b.rs"), "use crate::c::{C};\n// crate::a::A in a comment is no import\n").unwrap();
        std::fs::write(src.join("c.rs"), "pub fn f() { crate::a::g() }\n").unwrap();
        std::fs::write(src.join("d/mod.rs"), "mod e;\nuse e::E;\n").unwrap();
        std::fs::write(src.join("d/e.rs"), "use super::D;\n").unwrap();
        let found = super::import_circles(&src);
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(found.len(), 1, "{found:#?}");
        assert!(found[0].contains("a.rs") && found[0].contains("b.rs") && found[0].contains("c.rs"), "{found:#?}");
    }

    /// The length check counts a function from its `fn` line to its closing brace.
    #[test]
    fn the_length_check_counts_lines() {
        let dir = std::env::temp_dir().join(format!("asero-tidy-len-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let body: String = (0..5).map(|_| "    let _ = 1;\n").collect();
        std::fs::write(dir.join("f.rs"), format!("fn short() {{\n}}\n\npub fn long() {{\n{body}}}\n")).unwrap();
        let found = super::long_functions(&dir, 6);
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(found.len(), 1, "{found:#?}");
        assert!(found[0].contains("pub fn long is 7 lines"), "{found:#?}");
    }
}
