//! Outputs that never destroy: a FIFO is written in place (not replaced by a regular file), a
//! replaced file keeps its mode, a symlink is followed, a read-only file is refused, an
//! interrupted run leaves no temporary file, paths are compared after `..` is resolved, and a
//! closed standard output or a full standard error is a failure (exit 1), never a silent
//! success or a panic. Devices are not written here: the tests run as root in CI, and a
//! regression would replace `/dev/null` on the machine; a FIFO takes the same path of the code.

#![cfg(unix)]

use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn sonine(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sonine"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// A fresh directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sonine-outputs-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A small study that writes `--out` (the truncation orders 2..3 at one alpha).
fn study(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "convergence",
        "--dim",
        "3",
        "--state",
        "hcs",
        "--order",
        "3",
        "--alpha",
        "0.5",
        "--over",
        "order",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    sonine(&args)
}

fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_fifo_is_written_in_place() {
    let dir = scratch("fifo");
    let fifo = dir.join("pipe");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let out = study(&fifo, &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = reader.join().unwrap();
    assert!(text.starts_with("dim,state,scheme,alpha,order"), "{text}");
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    assert_eq!(names(&dir), ["pipe"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_replaced_file_keeps_its_mode_and_a_link_is_followed() {
    let dir = scratch("mode");
    let real = dir.join("real.csv");
    std::fs::write(&real, "old").unwrap();
    std::fs::set_permissions(&real, std::fs::Permissions::from_mode(0o640)).unwrap();
    let link = dir.join("link.csv");
    std::os::unix::fs::symlink("real.csv", &link).unwrap();
    let out = study(&link, &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let text = std::fs::read_to_string(&real).unwrap();
    assert!(text.starts_with("dim,state,scheme,alpha,order"), "{text}");
    let mode = std::fs::metadata(&real).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o640);
    assert_eq!(names(&dir), ["link.csv", "real.csv"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_read_only_file_is_refused_before_the_work() {
    let dir = scratch("readonly");
    let file = dir.join("kept.csv");
    std::fs::write(&file, "old").unwrap();
    std::fs::set_permissions(&file, std::fs::Permissions::from_mode(0o444)).unwrap();
    let out = study(&file, &[]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("kept.csv") && err.contains("read-only"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "old");
    assert_eq!(names(&dir), ["kept.csv"]);
    std::fs::set_permissions(&file, std::fs::Permissions::from_mode(0o644)).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn paths_are_compared_after_dot_dot_is_resolved() {
    let dir = scratch("dotdot");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let through = dir.join("sub").join("..").join("a.svg");
    let direct = dir.join("a.svg");
    let out = study(&through, &["--plot", direct.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.starts_with("sonine: --plot:"), "{err}");
    assert_eq!(names(&dir), ["sub"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_interrupted_run_leaves_no_temporary_file() {
    let dir = scratch("signal");
    let histogram = dir.join("h.csv");
    for signal in ["TERM", "INT", "HUP"] {
        // a DSMC run of minutes: its histogram's temporary file exists from the start
        let mut child = Command::new(env!("CARGO_BIN_EXE_sonine"))
            .args([
                "dsmc",
                "--dim",
                "3",
                "--state",
                "hcs",
                "--alpha",
                "0.5",
                "--particles",
                "100000",
                "--collisions-per-particle",
                "100000",
                "--replicas",
                "2",
                "--histogram",
                histogram.to_str().unwrap(),
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(30);
        while names(&dir).is_empty() && std::time::Instant::now() < deadline {
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        assert_eq!(names(&dir).len(), 1, "the temporary file of {signal}");
        assert!(
            Command::new("kill")
                .args([&format!("-{signal}"), &child.id().to_string()])
                .status()
                .unwrap()
                .success()
        );
        let status = child.wait().unwrap();
        let number = match signal {
            "TERM" => 15,
            "INT" => 2,
            _ => 1,
        };
        assert_eq!(status.code(), Some(128 + number), "{signal}: {status:?}");
        assert!(names(&dir).is_empty(), "{signal}: {:?}", names(&dir));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `sh -c 'exec sonine ARGS REDIRECTION'`.
fn redirected(args: &str, redirection: &str) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg(format!(
            "exec {} {args} {redirection}",
            env!("CARGO_BIN_EXE_sonine")
        ))
        .output()
        .unwrap()
}

#[test]
fn a_closed_stdout_and_a_full_stderr_fail_without_a_panic() {
    let solve = "solve --dim 3 --state hcs --scheme linear --order 2 --alpha 0.5";
    let closed = redirected(solve, ">&-");
    assert_eq!(closed.status.code(), Some(1));
    let err = String::from_utf8_lossy(&closed.stderr);
    assert!(err.contains("standard output"), "{err}");
    // the error of a bad flag cannot be printed: exit 1, not a panic (101) or success
    if Path::new("/dev/full").exists() {
        let full = redirected(
            "solve --dim 3 --state hcs --scheme linear --order 2 --alpha 7",
            "2>/dev/full",
        );
        assert_eq!(full.status.code(), Some(1));
        // stdout full: the table cannot be written
        let full = redirected(solve, ">/dev/full");
        assert_eq!(full.status.code(), Some(1));
        assert!(String::from_utf8_lossy(&full.stderr).starts_with("sonine: I/O error"));
    }
}

#[test]
fn a_dash_is_the_standard_output() {
    let dir = scratch("dash");
    let out = study(Path::new("-"), &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("dim,state,scheme,alpha,order"));
    std::fs::remove_dir_all(&dir).unwrap();
}
