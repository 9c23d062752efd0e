//! The documentation's command-line examples are what the binary prints: every ```console
//! block of README.md and docs/src/*.md is run (`$ ` lines, through `sh`, with this build's
//! `sonine` first on the PATH) and its output compared with the block's, line for line.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// `(command, expected output)` of every ```console block of `text`.
fn examples(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for block in text.split("```console\n").skip(1) {
        let block = block.split("```").next().unwrap();
        let mut current: Option<(String, String)> = None;
        for line in block.lines() {
            if let Some(command) = line.strip_prefix("$ ") {
                out.extend(current.take());
                current = Some((command.to_string(), String::new()));
            } else if let Some((_, expected)) = current.as_mut() {
                expected.push_str(line);
                expected.push('\n');
            }
        }
        out.extend(current);
    }
    out
}

#[test]
fn console_examples_print_what_they_show() {
    let bin = Path::new(env!("CARGO_BIN_EXE_sonine"))
        .parent()
        .unwrap()
        .to_path_buf();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut files = vec![root().join("README.md")];
    for entry in std::fs::read_dir(root().join("docs/src"))
        .unwrap()
        .flatten()
    {
        if entry.path().extension().is_some_and(|e| e == "md") {
            files.push(entry.path());
        }
    }
    let mut run = 0;
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        for (command, expected) in examples(&text) {
            let out = Command::new("sh")
                .args(["-c", &command])
                .env("PATH", &path)
                .current_dir(root())
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{}: `{command}` failed",
                file.display()
            );
            assert_eq!(
                String::from_utf8_lossy(&out.stdout),
                expected,
                "{}: `{command}`",
                file.display()
            );
            run += 1;
        }
    }
    assert!(run >= 1, "no example found");
}

/// Every long option of every command (as `sonine COMMAND --help` lists it) appears on the
/// command page, so that the documentation cannot drift from the clap definitions.
#[test]
fn every_option_of_every_command_is_documented() {
    let help = |args: &[&str]| -> String {
        let out = Command::new(env!("CARGO_BIN_EXE_sonine"))
            .args(args)
            .output()
            .unwrap();
        String::from_utf8_lossy(&out.stdout).to_string()
    };
    let page = std::fs::read_to_string(root().join("docs/src/commands.md")).unwrap();
    let top = help(&["--help"]);
    let commands: Vec<String> = top
        .split("Commands:")
        .nth(1)
        .unwrap()
        .split("Options:")
        .next()
        .unwrap()
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(String::from))
        .filter(|c| c != "help")
        .collect();
    assert!(commands.len() >= 10, "{commands:?}");
    for command in &commands {
        assert!(
            page.contains(&format!("sonine {command}")),
            "{command} has no synopsis"
        );
        for word in help(&[command, "--help"]).split_whitespace() {
            let option = word.trim_end_matches(',');
            if option.starts_with("--") && option != "--help" && option.len() > 2 {
                let name: String = option
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '-')
                    .collect();
                assert!(page.contains(&name), "{command} {name} is not documented");
            }
        }
    }
}

/// Each command's page in docs/src/commands/ holds its `--help` exactly (regenerate with
/// `for c in …; do sonine $c --help; done` into the ```text block).
#[test]
fn each_command_page_holds_its_help() {
    let dir = root().join("docs/src/commands");
    let mut pages = 0;
    for entry in std::fs::read_dir(&dir).unwrap().flatten() {
        let path = entry.path();
        let command = path.file_stem().unwrap().to_string_lossy().to_string();
        let page = std::fs::read_to_string(&path).unwrap();
        let block = page
            .split("```text\n")
            .nth(1)
            .and_then(|rest| rest.split("```").next())
            .unwrap_or_else(|| panic!("{}: no help block", path.display()));
        let out = Command::new(env!("CARGO_BIN_EXE_sonine"))
            .args([&command, "--help"])
            .output()
            .unwrap();
        assert_eq!(
            block,
            String::from_utf8_lossy(&out.stdout),
            "{}: regenerate it from `sonine {command} --help`",
            path.display()
        );
        pages += 1;
    }
    assert!(pages >= 10, "{pages} command pages");
}
