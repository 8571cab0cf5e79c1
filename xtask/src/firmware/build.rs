//! `cargo` in the firmware workspace (`firmware/`, its own workspace): the images' builds and
//! its lint.
use crate::cargo::root;
use std::path::Path;
use std::process::Command;

/// The switch of `firmware/build.rs` to another arm's test vector.
pub const ROBOT_ENV: &str = "TASKSPACE_FIRMWARE_ROBOT";

/// `cargo ARGS` in the firmware workspace, its target directory pinned to `firmware/target`,
/// with the built-in arm's test vector.
pub fn firmware_cargo(dir: &Path, args: &[&str]) -> Result<(), String> {
    firmware_cargo_with(dir, args, false)
}

/// [`firmware_cargo`]; `robot`: with the test vector of `firmware/target/robot/frames.rs`
/// (`firmware/build.rs`), whatever the caller's environment says.
pub fn firmware_cargo_with(dir: &Path, args: &[&str], robot: bool) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(&cargo);
    cmd.args(args).current_dir(dir).env("CARGO_TARGET_DIR", dir.join("target"));
    if robot {
        cmd.env(ROBOT_ENV, "1");
    } else {
        cmd.env_remove(ROBOT_ENV);
    }
    let status = cmd.status().map_err(|e| format!("could not start `{cargo}`: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`cargo {}` in firmware/ failed ({status})", args.join(" ")))
    }
}

/// `cargo fmt --check` and `cargo clippy -D warnings` (all targets, `panic-never` on) of
/// the firmware workspace, which the workspace-wide checks do not reach. Needs no QEMU.
pub fn lint() -> Result<(), String> {
    let dir = root().join("firmware");
    firmware_cargo(&dir, &["fmt", "--check"])?;
    // With and without `panic-never`: the panic handler exists only without it.
    for features in [&["--features", "panic-never"][..], &[]] {
        let mut args = vec!["clippy", "--release", "--all-targets"];
        args.extend(features);
        args.extend(["--", "-D", "warnings"]);
        firmware_cargo(&dir, &args)?;
    }
    Ok(())
}

/// Builds every image of the firmware workspace `dir` (release, `panic-never`).
pub fn build_images(dir: &Path) -> Result<(), String> {
    firmware_cargo(dir, &["build", "--release", "--features", "panic-never"])
}
