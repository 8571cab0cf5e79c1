//! Running `cargo` from the task runner: the same toolchain, the workspace root as the
//! working directory, and a failure reported as the command that failed.
use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Stdio};

/// The workspace root (the parent of `xtask/`).
pub fn root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    here.parent().map(PathBuf::from).unwrap_or(here)
}

/// Runs `cargo ARGS` in the workspace root; an error names the failed command.
pub fn cargo(args: &[&str]) -> Result<(), String> {
    cargo_env(args, &[])
}

/// [`cargo`] with extra environment variables `(name, value)`.
pub fn cargo_env(args: &[&str], env: &[(&str, &str)]) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(&cargo)
        .args(args)
        .envs(env.iter().copied())
        .current_dir(root())
        .status()
        .map_err(|e| format!("could not start `{cargo}`: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`cargo {}` failed ({status})", args.join(" ")))
    }
}

/// Totals of the `test result:` lines of a `cargo test` run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TestCounts {
    /// Tests that passed.
    pub passed: u64,
    /// Tests that failed.
    pub failed: u64,
}

impl TestCounts {
    /// Adds the counts of one libtest summary line (`test result: ok. 3 passed; 0 failed; ...`).
    pub fn add_line(&mut self, line: &str) {
        let Some(rest) = line.trim().strip_prefix("test result: ") else { return };
        let count = |word: &str| {
            rest.split(';').find_map(|part| {
                let (n, w) = part.trim().rsplit_once(' ')?;
                let n = n.rsplit(' ').next()?;
                if w == word {
                    n.parse::<u64>().ok()
                } else {
                    None
                }
            })
        };
        self.passed += count("passed").unwrap_or(0);
        self.failed += count("failed").unwrap_or(0);
    }
}

/// Runs `cargo ARGS` like [`cargo`], echoing its output, and totals the test summaries.
pub fn cargo_test(args: &[&str]) -> Result<TestCounts, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut child = Command::new(&cargo)
        .args(args)
        .current_dir(root())
        .stdout(Stdio::piped())
        .spawn()
        .map_err(|e| format!("could not start `{cargo}`: {e}"))?;
    let mut counts = TestCounts::default();
    if let Some(out) = child.stdout.take() {
        for line in BufReader::new(out).lines().map_while(Result::ok) {
            println!("{line}");
            counts.add_line(&line);
        }
    }
    let status = child.wait().map_err(|e| format!("`cargo {}`: {e}", args.join(" ")))?;
    if status.success() {
        Ok(counts)
    } else {
        Err(format!("`cargo {}` failed ({status}; {} failed)", args.join(" "), counts.failed))
    }
}

/// Runs binary `bin` of package `pkg` in release with `features`, passing `sub` (its
/// subcommand, if it has them) and `rest`.
/// The binary reports its own errors (one `error: ...` line), so when it fails the task
/// runner exits with its status and adds nothing.
pub fn run_bin(
    pkg: &str,
    bin: &str,
    features: &[&str],
    sub: &[&str],
    rest: &[String],
) -> Result<(), String> {
    let feats = features.join(",");
    let mut args = vec!["run", "--quiet", "--release", "-p", pkg, "--bin", bin];
    if !feats.is_empty() {
        args.extend(["--features", feats.as_str()]);
    }
    args.push("--");
    args.extend(sub);
    args.extend(rest.iter().map(String::as_str));
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(&cargo)
        .args(&args)
        .current_dir(root())
        .status()
        .map_err(|e| format!("could not start `{cargo}`: {e}"))?;
    match status.code() {
        Some(0) => Ok(()),
        Some(code) => std::process::exit(code),
        None => Err(format!("`cargo {}` failed ({status})", args.join(" "))),
    }
}
