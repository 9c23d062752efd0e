//! The crate's modules form layers, as `src/lib.rs` states them: no module imports a module of a
//! higher layer, and no module imports, directly or through others, a module that imports it
//! back. Read from the source (the `crate::` paths of every library file in `src/`; `src/bin/`
//! is the command line, whose `crate::` is its own root), so a change that breaks either fails
//! here.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Folders that group modules of one layer: each of their children is a module of its own.
const GROUPS: [&str; 4] = ["numeric", "expansion", "method", "analysis"];

/// Modules inside `solve/` that are ideas of their own, as paths below `solve` (the rest of
/// `solve/` is the expansion's solve and its private steps, one module).
const SOLVE_MODULES: [&str; 3] = ["roots", "continuation::fold", "assessment::verdict"];

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// The module a path of the library names: `["expansion", "collision", "X"]` is
/// `expansion::collision`, `["method", "Method"]` is `method` (an item of `method/mod.rs`),
/// `["solve", "Expansion"]` is `solve`, `["solve", "roots", ..]` is `solve::roots`.
fn module_named(segments: &[&str]) -> Option<String> {
    let first = *segments.first()?;
    if GROUPS.contains(&first) {
        // a child module of the folder, or an item of its `mod.rs` (the folder itself)
        return Some(match segments.get(1) {
            Some(child)
                if src().join(first).join(format!("{child}.rs")).exists()
                    || src().join(first).join(child).is_dir() =>
            {
                format!("{first}::{child}")
            }
            _ => first.to_string(),
        });
    }
    if first == "solve" {
        let below = segments[1..].join("::");
        if let Some(module) = SOLVE_MODULES
            .iter()
            .find(|m| below == **m || below.starts_with(&format!("{m}::")))
        {
            return Some(format!("solve::{module}"));
        }
    }
    Some(first.to_string())
}

/// The module a file of `src/` belongs to (`tail/tensor.rs` is `tail`,
/// `analysis/convergence/order_study.rs` is `analysis::convergence`).
fn module_of(path: &Path) -> Option<String> {
    let rel = path.strip_prefix(src()).unwrap().with_extension("");
    let parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .filter(|c| c != "mod")
        .collect();
    let parts: Vec<&str> = parts.iter().map(String::as_str).collect();
    match parts.first() {
        Some(&"bin") | Some(&"lib") => None,
        _ => module_named(&parts),
    }
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The `a::b::c` path at the start of `text` (identifiers joined by `::`).
fn path_at(text: &str) -> Vec<&str> {
    let mut segments = Vec::new();
    let mut rest = text;
    loop {
        let len = rest
            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        if len == 0 {
            break;
        }
        segments.push(&rest[..len]);
        match rest[len..].strip_prefix("::") {
            Some(next) => rest = next,
            None => break,
        }
    }
    segments
}

/// `module -> modules it names as crate::...`.
fn imports() -> BTreeMap<String, BTreeSet<String>> {
    let mut all = Vec::new();
    files(&src(), &mut all);
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for path in all {
        let Some(module) = module_of(&path) else {
            continue;
        };
        // code only: doc links (`[`crate::x`]`) are not imports
        let text: String = std::fs::read_to_string(&path)
            .unwrap()
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        let edges = graph.entry(module.clone()).or_default();
        let mut named = |segments: Vec<&str>| {
            if let Some(target) = module_named(&segments)
                && target != module
                && target.chars().next().unwrap().is_lowercase()
            {
                edges.insert(target);
            }
        };
        for (at, _) in text.match_indices("crate::") {
            let rest = &text[at + "crate::".len()..];
            if let Some(group) = rest.strip_prefix('{') {
                // `use crate::{a::b, c::{d, e}}`: the first path of each top-level item
                let mut depth = 0;
                let mut start = 0;
                for (i, c) in group.char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' if depth == 0 => {
                            named(path_at(group[start..i].trim_start()));
                            break;
                        }
                        '}' => depth -= 1,
                        ',' if depth == 0 => {
                            named(path_at(group[start..i].trim_start()));
                            start = i + 1;
                        }
                        _ => {}
                    }
                }
            } else {
                named(path_at(rest));
            }
        }
    }
    // only edges to modules of this crate
    let modules: BTreeSet<String> = graph.keys().cloned().collect();
    for edges in graph.values_mut() {
        edges.retain(|m| modules.contains(m));
    }
    graph
}

/// The layers `src/lib.rs` states: its numbered list, each item naming its top-level modules
/// in backquotes.
fn stated_layers(top_level: &BTreeSet<String>) -> BTreeMap<String, usize> {
    let lib = std::fs::read_to_string(src().join("lib.rs")).unwrap();
    let mut layer = BTreeMap::new();
    let mut current = None;
    for line in lib.lines() {
        let Some(doc) = line.strip_prefix("//!") else {
            continue;
        };
        let doc = doc.trim_start();
        let number: String = doc.chars().take_while(char::is_ascii_digit).collect();
        if !number.is_empty() && doc[number.len()..].starts_with(". ") {
            current = Some(number.parse::<usize>().unwrap());
        } else if doc.is_empty() {
            current = None;
        }
        let Some(rank) = current else { continue };
        for quoted in doc.split('`').skip(1).step_by(2) {
            if top_level.contains(quoted) {
                let previous = layer.insert(quoted.to_string(), rank);
                assert!(
                    previous.is_none_or(|p| p == rank),
                    "{quoted} is stated in two layers"
                );
            }
        }
    }
    layer
}

fn top_level(module: &str) -> String {
    module.split("::").next().unwrap().to_string()
}

#[test]
fn no_module_imports_from_a_higher_layer() {
    let graph = imports();
    assert!(graph.len() > 30, "read the modules: {:?}", graph.keys());
    assert!(
        graph["report"].contains("solve")
            && graph["solve"].contains("expansion::collision")
            && graph["solve"].contains("method"),
        "the reader sees imports: {:?}",
        graph["solve"]
    );
    let top: BTreeSet<String> = graph.keys().map(|m| top_level(m)).collect();
    let layer = stated_layers(&top);
    for m in &top {
        assert!(layer.contains_key(m), "src/lib.rs states no layer for {m}");
    }
    for (from, edges) in &graph {
        for to in edges {
            let (a, b) = (layer[&top_level(from)], layer[&top_level(to)]);
            assert!(
                b <= a,
                "{from} (layer {a}) imports {to} (layer {b}, above it)"
            );
        }
    }
}

#[test]
fn the_modules_have_no_import_cycle() {
    let graph = imports();
    // depth-first search for a back edge
    fn visit(
        m: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) {
        state.insert(m.to_string(), 1);
        stack.push(m.to_string());
        for next in &graph[m] {
            match state.get(next.as_str()) {
                Some(1) => {
                    let from = stack.iter().position(|s| s == next).unwrap();
                    panic!("import cycle: {} -> {next}", stack[from..].join(" -> "));
                }
                Some(_) => {}
                None => visit(next, graph, state, stack),
            }
        }
        stack.pop();
        state.insert(m.to_string(), 2);
    }
    let mut state = BTreeMap::new();
    for m in graph.keys() {
        if !state.contains_key(m.as_str()) {
            visit(m, &graph, &mut state, &mut Vec::new());
        }
    }
}
