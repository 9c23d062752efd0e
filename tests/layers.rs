//! The crate's modules form layers: no module imports, directly or through others, a module
//! that imports it back. Read from the source (`crate::name` paths of every library file in
//! `src/`, folders counting as one module; `src/bin/` is the command line), so a change that closes a circle fails here.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Top-level module of a file in `src/` (`tail/tensor.rs` is `tail`).
fn module_of(path: &Path, src: &Path) -> String {
    let rel = path.strip_prefix(src).unwrap();
    let first = rel
        .components()
        .next()
        .unwrap()
        .as_os_str()
        .to_string_lossy();
    first.trim_end_matches(".rs").to_string()
}

fn files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// `module -> modules it names as crate::...`.
fn imports() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    files(&src, &mut all);
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for path in all {
        let module = module_of(&path, &src);
        // the library's modules only: `lib.rs` re-exports, `bin/` is the command line (its
        // `crate::` is the binary's own root)
        if module == "bin" || module == "lib" {
            continue;
        }
        // code only: doc links (`[`crate::x`]`) are not imports
        let text: String = std::fs::read_to_string(&path)
            .unwrap()
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        let edges = graph.entry(module.clone()).or_default();
        let mut rest = text.as_str();
        while let Some(at) = rest.find("crate::") {
            rest = &rest[at + "crate::".len()..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if rest[name.len()..].starts_with("::") || rest[name.len()..].starts_with(';') {
                if name != module && !name.is_empty() && name != "Result" {
                    edges.insert(name);
                }
            }
        }
        // `use crate::{a, b::c}`
        for group in text.split("use crate::{").skip(1) {
            let inner = &group[..group.find("};").unwrap_or(group.len())];
            for item in inner.split(',') {
                let name: String = item
                    .trim()
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if !name.is_empty() && name != module && name.chars().next().unwrap().is_lowercase()
                {
                    edges.insert(name);
                }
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

#[test]
fn the_modules_have_no_import_cycle() {
    let graph = imports();
    assert!(graph.len() > 20, "read the modules: {:?}", graph.keys());
    assert!(graph["report"].contains("solve"), "the reader sees imports");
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

/// The bottom layer imports nothing of the layers above it.
#[test]
fn the_bottom_layer_stays_at_the_bottom() {
    let graph = imports();
    let bottom = ["error", "real", "scaled", "format", "poly", "params"];
    let allowed: BTreeSet<&str> = bottom.into_iter().collect();
    for m in bottom {
        for dep in &graph[m] {
            assert!(allowed.contains(dep.as_str()), "{m} imports {dep}");
        }
    }
}
