//! The Python package's step of `cargo xtask test`: a virtual environment under
//! `target/python-venv`, the pinned test dependencies (`python/requirements-test.txt`), the
//! package itself built from source by `pip install ./python` (maturin, PyO3), then pytest
//! on `python/tests` (which also runs every script in `python/examples`).
//!
//! Any failure is an error, and so is a pytest run that collected no test (exit code 5).
//! Needs `python3` with the `venv` module (Debian: `python3-venv`, which `.ci/run`
//! installs) and the package registries.
use crate::cargo::{root, TestCounts};
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};

fn run(program: &Path, args: &[&str], what: &str) -> Result<(), String> {
    let status = Command::new(program)
        .args(args)
        .current_dir(root())
        .status()
        .map_err(|e| format!("{what}: could not start `{}`: {e}", program.display()))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{what} failed ({status})"))
    }
}

/// `N passed` and `N failed` of pytest's closing line (`== 3 failed, 40 passed in 9.1s ==`).
fn add_pytest_line(counts: &mut TestCounts, line: &str) {
    let line = line.trim().trim_matches('=').trim();
    let parts: Vec<&str> = line.split(", ").collect();
    let mut found = TestCounts::default();
    for p in &parts {
        let mut words = p.split_whitespace();
        let (Some(n), Some(word)) = (words.next(), words.next()) else { return };
        let Ok(n) = n.parse::<u64>() else { return };
        match word {
            "passed" => found.passed += n,
            "failed" | "error" | "errors" => found.failed += n,
            _ => {}
        }
    }
    counts.passed += found.passed;
    counts.failed += found.failed;
}

/// Creates the environment, installs the package and runs its tests; returns pytest's counts.
pub fn test() -> Result<TestCounts, String> {
    let venv = root().join("target").join("python-venv");
    let python = venv.join("bin").join("python");
    if !python.is_file() {
        let venv_arg = venv.to_string_lossy().to_string();
        run(Path::new("python3"), &["-m", "venv", &venv_arg], "python3 -m venv (python3-venv)")?;
    }
    let pip = ["-m", "pip", "install", "--quiet", "--disable-pip-version-check"];
    run(
        &python,
        &[&pip[..], &["-r", "python/requirements-test.txt"]].concat(),
        "pip install of the test dependencies",
    )?;
    run(
        &python,
        &[&pip[..], &["--force-reinstall", "--no-deps", "./python"]].concat(),
        "pip install ./python",
    )?;
    let mut child = Command::new(&python)
        .args(["-m", "pytest", "python/tests", "-q", "-s", "-p", "no:cacheprovider"])
        .current_dir(root())
        .stdout(Stdio::piped())
        .spawn()
        .map_err(|e| format!("could not start pytest: {e}"))?;
    let mut counts = TestCounts::default();
    let mut last = String::new();
    if let Some(out) = child.stdout.take() {
        for line in BufReader::new(out).lines().map_while(Result::ok) {
            println!("{line}");
            if !line.trim().is_empty() {
                last = line;
            }
        }
    }
    add_pytest_line(&mut counts, &last);
    let status = child.wait().map_err(|e| format!("pytest: {e}"))?;
    match status.code() {
        Some(0) if counts.passed > 0 => Ok(counts),
        Some(0) | Some(5) => Err("pytest ran no test".into()),
        _ => Err(format!("pytest failed ({status}; {} failed)", counts.failed)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_pytest_closing_lines() {
        let mut c = TestCounts::default();
        add_pytest_line(&mut c, "==== 2 failed, 40 passed, 1 skipped in 9.10s ====");
        add_pytest_line(&mut c, "31 passed in 80.07s (0:01:20)");
        add_pytest_line(&mut c, "no tests ran in 0.01s");
        assert_eq!((c.passed, c.failed), (71, 2));
    }
}
