//! `cargo xtask test`: every check CI runs, in the order that fails fastest.
//!
//! 1. `cargo fmt --check`; 2. clippy with `-D warnings` on all targets and features;
//! 3. all tests of the workspace, doctests included (std features on, so loaders and
//!    fixtures are covered; `taskspace-tests` also checks the README's copies of `results/`);
//!    then the Python package: built by `pip install ./python` in a virtual environment under
//!    `target/`, its pytest suite (against Pinocchio and MuJoCo) and examples (`python.rs`);
//! 4. `cargo doc --no-deps` of the workspace with `RUSTDOCFLAGS=-D warnings` (broken
//!    intra-doc links, bad code blocks);
//! 5. `cargo package --no-verify` of every crate under `crates/`: each is packaged as it
//!    would be published (manifest, file list, versions of the path dependencies, resolution
//!    against the registry and the packages just made), so a missing version or field fails
//!    here and not on upload. Not rebuilt from the package: cargo keeps the sources it
//!    unpacked for a version and would verify a later change against the stale ones;
//! 6. a release build of every crate under `crates/` for `thumbv7em-none-eabihf` with its
//!    default features (and `taskspace-control` with `numerical-derivatives`), proving they need
//!    neither `std` nor `alloc`;
//! 7. fmt and clippy of the firmware workspace (`firmware/`, not a member), then
//!    `cargo xtask firmware --strict` (the images in QEMU, torques checked against the host,
//!    the instruction, stack and flash budgets enforced), a short processor-in-the-loop
//!    run (`cargo xtask pil`, [`CI_PIL`]: its checks are errors) and `cargo xtask firmware
//!    --robot` on the arms of [`CI_ROBOTS`] (their torques checked bit for bit) when
//!    `qemu-system-arm`, `binutils-arm-none-eabi` and `gcc` are installed; their absence is an
//!    error when `CI` is set and a skip otherwise.
//!
//! Before step 1 it adds the rustup components and targets of `rust-toolchain.toml` that
//! the toolchain lacks, and prints one line with the command that installs the missing
//! system packages ([`crate::prereq`]). A step whose packages are missing is skipped (an
//! error when `CI` is set), and the summary before the closing line says which were.
//!
//! `--no-thumb` skips steps 6 and 7 (a quicker local loop without the embedded target),
//! `--no-python` the Python package.
use crate::cargo::{cargo, cargo_env, cargo_test, root};
use crate::prereq::{ensure_rust, is_root, Missing, Toolchain};

/// The short processor-in-the-loop case: 6 s of task 1 (the RMS window opens after the
/// 4 s ramp cycle) under controller 5, 10 % of the frames dropped and 10 % corrupted each
/// way and a 0.3 s outage at 3 s (the watchdog and the link-quality hold engage); its
/// report goes to `target/pil-ci/`, not to `results/`.
const CI_PIL: [&str; 14] = [
    "--controller",
    "5",
    "--task",
    "1",
    "--max-time",
    "6",
    "--drop",
    "0.1",
    "--corrupt",
    "0.1",
    "--burst",
    "3,0.3",
    "--out",
    "target/pil-ci/pil",
];

/// The arms of one's own whose images are built and replayed: the 7-DOF Panda and the 6-DOF
/// test arm (URDF, end-effector link), each reported in `results/arms/TAG/firmware.md`.
const CI_ROBOTS: [(&str, &str); 2] =
    [("tests/fixtures/panda.urdf", "panda_hand_tcp"), ("tests/fixtures/testarm6.urdf", "tool")];

/// The embedded target every library crate must build for.
const THUMB: &str = "thumbv7em-none-eabihf";

/// Package names of the crates under `crates/`, read from their manifests.
fn library_crates() -> Result<Vec<String>, String> {
    let dir = root().join("crates");
    let entries = std::fs::read_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut names = Vec::new();
    for entry in entries.flatten() {
        let manifest = entry.path().join("Cargo.toml");
        let Ok(text) = std::fs::read_to_string(&manifest) else { continue };
        let name = text
            .lines()
            .find_map(|l| l.trim().strip_prefix("name = \"")?.strip_suffix('"').map(String::from))
            .ok_or_else(|| format!("{}: no package name", manifest.display()))?;
        names.push(name);
    }
    names.sort();
    Ok(names)
}

/// The steps skipped for missing system packages or by flag, as the summary lists them.
#[derive(Default)]
struct Skipped(Vec<String>);

impl Skipped {
    /// Whether the step `what`, needing `packages`, can run: if not, it is recorded, and
    /// under CI that is an error.
    fn check(&mut self, what: &str, packages: &[&str], in_ci: bool) -> Result<bool, String> {
        if packages.is_empty() {
            return Ok(true);
        }
        if in_ci {
            return Err(format!("CI needs {} for {what}", packages.join(", ")));
        }
        self.0.push(format!("{what} (needs {})", packages.join(", ")));
        Ok(false)
    }

    fn summary(&self) -> String {
        if self.0.is_empty() {
            "skipped: nothing".into()
        } else {
            format!("skipped: {}", self.0.join("; "))
        }
    }
}

/// Runs the whole suite; `--no-thumb` skips steps 6 and 7, `--no-python` the Python package.
pub fn run(args: &[String]) -> Result<(), String> {
    let (mut thumb, mut python) = (true, true);
    for a in args {
        match a.as_str() {
            "--no-thumb" => thumb = false,
            "--no-python" => python = false,
            other => {
                return Err(format!(
                    "unknown flag `{other}` for `test` (known: --no-thumb, --no-python)"
                ))
            }
        }
    }
    let in_ci = std::env::var_os("CI").is_some();
    let mut skipped = Skipped::default();
    if !thumb {
        skipped.0.push("thumbv7em builds and the firmware (--no-thumb)".into());
    }
    if !python {
        skipped.0.push("the Python package (--no-python)".into());
    }
    let missing = Missing::probe();
    if let Some(line) = missing.install_line(is_root()) {
        println!("{line}");
    }
    let toolchain = Toolchain::workspace()?;
    match ensure_rust(&toolchain) {
        Ok(added) if !added.is_empty() => println!("rustup added: {}", added.join(", ")),
        Ok(_) => {}
        Err(e) if in_ci => return Err(e),
        // Without rustup only the embedded target is certainly missing; fmt and clippy
        // fail on their own if they are too.
        Err(e) => {
            println!("{e}: `rustup target add {}` was not run", toolchain.targets.join(" "));
            if thumb {
                skipped.0.push(format!("thumbv7em builds and the firmware ({e})"));
                thumb = false;
            }
        }
    }
    python = python && skipped.check("the Python package", &missing.python, in_ci)?;
    let firmware = thumb && skipped.check("the firmware in QEMU", &missing.firmware, in_ci)?;
    cargo(&["fmt", "--all", "--check"])?;
    cargo(&["clippy", "--workspace", "--all-targets", "--all-features", "--", "-D", "warnings"])?;
    let mut counts = cargo_test(&["test", "--workspace", "--all-features"])?;
    if python {
        let py = crate::python::test()?;
        counts.passed += py.passed;
        counts.failed += py.failed;
    }
    cargo_env(
        &["doc", "--no-deps", "--workspace", "--all-features"],
        &[("RUSTDOCFLAGS", "-D warnings")],
    )?;
    let crates = library_crates()?;
    // `--allow-dirty`: the check is that the crates package and build, not that the work
    // tree is committed.
    let mut package = vec!["package", "--allow-dirty", "--no-verify"];
    for c in &crates {
        package.extend(["-p", c.as_str()]);
    }
    cargo(&package)?;
    println!("cargo package ok: {}", crates.join(", "));
    if thumb {
        let mut args = vec!["build", "--release", "--target", THUMB];
        for c in &crates {
            args.extend(["-p", c.as_str()]);
        }
        cargo(&args)?;
        // The one no_std feature that adds code to a library crate.
        let feature = ["--features", "taskspace-control/numerical-derivatives"];
        cargo(
            &[&["build", "--release", "--target", THUMB, "-p", "taskspace-control"][..], &feature]
                .concat(),
        )?;
        println!("thumbv7em-none-eabihf release build ok: {}", crates.join(", "));
        crate::firmware::lint()?;
    }
    if firmware {
        crate::firmware::run(&["--strict".to_string()])?;
        crate::pil::run(&CI_PIL.map(String::from))?;
        for (robot, ee) in CI_ROBOTS {
            crate::firmware::run(&["--robot", robot, "--ee", ee, "--strict"].map(String::from))?;
        }
    }
    println!("{}", skipped.summary());
    // One closing line that any CI log reader can count.
    println!("tests: {} passed, {} failed", counts.passed, counts.failed);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_every_library_crate() {
        let crates = library_crates().unwrap_or_default();
        for c in
            ["fpu-real", "spatial-algebra", "hamilton-quat", "rbd-dynamics", "taskspace-control"]
        {
            assert!(crates.iter().any(|n| n == c), "{c} missing from {crates:?}");
        }
    }

    #[test]
    fn counts_libtest_summaries() {
        let mut c = crate::cargo::TestCounts::default();
        c.add_line("test result: ok. 13 passed; 0 failed; 1 ignored; 0 measured; 0 filtered out");
        c.add_line("test result: FAILED. 7 passed; 1 failed; 0 ignored; 0 measured");
        c.add_line("running 3 tests");
        assert_eq!((c.passed, c.failed), (20, 1));
    }

    #[test]
    fn a_missing_package_is_skipped_and_listed_outside_ci_and_fails_in_ci() {
        let mut s = Skipped::default();
        assert_eq!(s.check("the firmware in QEMU", &[], false), Ok(true));
        assert_eq!(s.summary(), "skipped: nothing");
        assert_eq!(s.check("the firmware in QEMU", &["qemu-system-arm"], false), Ok(false));
        assert_eq!(s.summary(), "skipped: the firmware in QEMU (needs qemu-system-arm)");
        assert!(s.check("the Python package", &["python3-venv"], true).is_err());
    }

    #[test]
    fn unknown_flag_is_an_error() {
        assert!(run(&["--frobnicate".to_string()]).is_err());
    }
}
