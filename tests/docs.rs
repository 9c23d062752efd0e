//! The repository stands alone: every citation of the theory page (`theory.md` and `#` and an
//! anchor) has its anchor, no file
//! points outside the repository or to equation labels it does not define, and the README
//! keeps to its length.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

/// The text files of the repository that users and engineers read: sources, tests, docs,
/// examples, tables' README, Python (no generated tables, no build output).
fn text_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            if name.starts_with('.') || name == "target" || name == "__pycache__" {
                continue;
            }
            if path.is_dir() {
                walk(&path, out);
            } else if ["rs", "py", "pyi", "md", "toml", "cff", "sh"]
                .iter()
                .any(|ext| name.ends_with(&format!(".{ext}")))
            {
                out.push(path);
            }
        }
    }
    let mut files = Vec::new();
    for top in [
        "src", "tests", "cli", "python", "benches", "docs", "examples",
    ] {
        walk(&root().join(top), &mut files);
    }
    for file in [
        "README.md",
        "CHANGELOG.md",
        "CITATION.cff",
        "Cargo.toml",
        "tables/README.md",
        ".ci/run",
    ] {
        files.push(root().join(file));
    }
    files.retain(|f| f.exists());
    files
}

/// The anchors `<a id="…">` of the theory page.
fn anchors() -> Vec<String> {
    let theory = std::fs::read_to_string(root().join("docs/src/theory.md")).unwrap();
    theory
        .split("<a id=\"")
        .skip(1)
        .map(|rest| rest.split('"').next().unwrap().to_string())
        .collect()
}

#[test]
fn every_theory_citation_has_its_anchor() {
    let anchors = anchors();
    assert!(anchors.len() >= 20, "{anchors:?}");
    let mut cited = 0;
    let citation = ["theory.md", "#"].concat();
    for file in text_files() {
        let text = std::fs::read_to_string(&file).unwrap();
        for piece in text.split(&citation).skip(1) {
            let anchor: String = piece
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '-' || *c == '_')
                .collect();
            assert!(
                anchors.contains(&anchor),
                "{}: {citation}{anchor} has no anchor in docs/src/theory.md",
                file.display()
            );
            cited += 1;
        }
    }
    assert!(cited > 50, "{cited} citations");
}

#[test]
fn nothing_points_outside_the_repository() {
    // spelled in pieces, so that this file does not match itself
    let outside = ["../", "shared"].concat();
    let math = ["MATH", ".md"].concat();
    let label = ["eq", ":"].concat();
    for file in text_files() {
        let text = std::fs::read_to_string(&file).unwrap();
        for (n, line) in text.lines().enumerate() {
            let at = format!("{}:{}", file.display(), n + 1);
            assert!(!line.contains(&outside), "{at}: {line}");
            assert!(!line.contains(&math), "{at}: {line}");
            // an equation label `eq` + `:` + a letter (a citation is the anchor on the theory page)
            let labelled = line.match_indices(&label).any(|(i, _)| {
                line[i + label.len()..]
                    .chars()
                    .next()
                    .is_some_and(|c| c.is_ascii_alphabetic())
                    && !line[..i].ends_with(|c: char| c.is_ascii_alphanumeric())
            });
            assert!(!labelled, "{at}: {line}");
        }
    }
}

#[test]
fn the_readme_is_short() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let lines = readme.lines().count();
    assert!(lines <= 150, "README.md has {lines} lines");
}
