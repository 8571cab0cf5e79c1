//! `cargo xtask firmware --robot PATH [--ee FRAME] [--strict]`: the firmware check on an arm
//! of one's own (a 6- or 7-DOF URDF, `--ee` required; PATH relative to the workspace root).
//!
//! Steps: (1) `codegen-model --urdf PATH --ee FRAME --dynamics --name ROBOT_ARM --out
//! firmware/target/robot/arm.rs` (package `taskspace-codegen`, built without the arm's code,
//! which it is about to write): the arm's kinematics and dynamics unrolled with its numbers,
//! as the built-in arm's `generated/sarcos.rs`; (2) `gen-firmware-frames --robot PATH --ee
//! FRAME --out firmware/target/robot/frames.rs` (the same package, built with that code,
//! `TASKSPACE_FIRMWARE_ROBOT=1`): first
//! the generated code against the generic algorithms on seeded random states (an error if
//! any quantity differs by more than 1e-9 relative), then that arm's `f32` model, sensor
//! frames of a `taskspace-sim --robot` run (task 7, electric drives, the automatic start
//! posture) and the host's torques for every controller through the generated code and
//! through the generic algorithms; both files are generated under `target/`, never
//! committed; (3) the two replay images (`taskspace-firmware-m3`, `-m6`) built with them
//! (`TASKSPACE_FIRMWARE_ROBOT=1`, read by `firmware/build.rs`), first with the generic
//! algorithms for comparison (`generic-model`), then with the generated code; (4) run in
//! QEMU and measured as for the built-in arm; the report goes to
//! `results/arms/TAG/firmware.{md,csv}` (TAG as `taskspace-sim --robot` names the arm's
//! results). Errors: a bad arm or flag (one line, from the generators), generated code that
//! disagrees with the generic algorithms, a build failure, a torque mismatch; with `--strict`
//! also the enforced budgets, which are the built-in arm's. The next build without `--robot`
//! rebuilds the images with the built-in arm.
use super::build::{firmware_cargo_with, ROBOT_ENV};
use super::image::measure;
use super::report::report;
use crate::cargo::root;
use std::process::Command;

/// Where the generated test vector goes, relative to `firmware/` (as `firmware/build.rs`
/// expects it).
const FRAMES: &str = "target/robot/frames.rs";
/// Where the arm's generated code goes, relative to the workspace root (as `firmware/build.rs`
/// and `tools/codegen/build.rs` expect it).
const CODE: &str = "firmware/target/robot/arm.rs";

/// The images built for another arm: binary and task dimension.
const IMAGES: [(&str, u64); 2] = [("taskspace-firmware-m3", 3), ("taskspace-firmware-m6", 6)];

/// `cargo ARGS` in the workspace root, `TASKSPACE_FIRMWARE_ROBOT=1` if `robot` (else unset);
/// its stdout. A failure comes back as the tool's own `error: ...` line, else whatever cargo
/// said.
fn cargo_run(args: &[&str], robot: bool) -> Result<String, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut command = Command::new(&cargo);
    command.args(args).current_dir(root());
    if robot {
        command.env(ROBOT_ENV, "1");
    } else {
        command.env_remove(ROBOT_ENV);
    }
    let done = command.output().map_err(|e| format!("could not start `{cargo}`: {e}"))?;
    let (stdout, stderr) =
        (String::from_utf8_lossy(&done.stdout), String::from_utf8_lossy(&done.stderr));
    if !done.status.success() {
        let line = stderr.lines().rev().find_map(|l| l.strip_prefix("error: "));
        return Err(line.map_or_else(|| stderr.trim().to_string(), String::from));
    }
    print!("{stdout}");
    Ok(stdout.into_owned())
}

/// Writes the arm's generated kinematics and dynamics to [`CODE`].
fn codegen(robot: &str, ee: Option<&str>) -> Result<(), String> {
    let ee = ee.ok_or("the arm's generated code needs a URDF and its end-effector `--ee FRAME`")?;
    let dir = root().join(CODE);
    if let Some(dir) = dir.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let mut args = vec!["run", "--quiet", "--release", "-p", "taskspace-codegen"];
    args.extend(["--bin", "codegen-model", "--", "--urdf", robot, "--ee", ee]);
    args.extend(["--dynamics", "--name", "ROBOT_ARM", "--out", CODE]);
    // Without the arm's code compiled in: this writes it (the build script would read a
    // missing or previous arm's file).
    cargo_run(&args, false)
        .map(drop)
        .map_err(|e| format!("the arm's generated code (URDF only): {e}"))
}

/// What the frame generator reported: the arm's tag and the generated code's worst relative
/// error against the generic algorithms.
fn generate(robot: &str, ee: Option<&str>) -> Result<(String, String), String> {
    let out = root().join("firmware").join(FRAMES);
    let out_arg = out.display().to_string();
    let mut args = vec!["run", "--quiet", "--release", "-p", "taskspace-codegen"];
    args.extend(["--bin", "gen-firmware-frames", "--", "--robot", robot, "--out", &out_arg]);
    if let Some(ee) = ee {
        args.extend(["--ee", ee]);
    }
    let stdout = cargo_run(&args, true)?;
    let line = |prefix: &str| {
        stdout
            .lines()
            .find_map(|l| l.strip_prefix(prefix))
            .map(String::from)
            .ok_or_else(|| format!("gen-firmware-frames did not print `{prefix}...`"))
    };
    let tag = line("arm ")?;
    let worst = line("generated code: worst relative error ")?;
    let worst = worst.split_whitespace().next().unwrap_or_default().to_string();
    Ok((tag, worst))
}

/// The first paragraphs of the arm's report.
fn intro(robot: &str, ee: Option<&str>, tag: &str, worst: &str, strict: bool) -> String {
    let ee_flag = ee.map_or(String::new(), |ee| format!(" --ee {ee}"));
    let flags = format!("--robot {robot}{ee_flag}");
    let gate = if strict {
        "this report was written with it"
    } else {
        "this report was written without it, so a FAIL below is reported only"
    };
    format!(
        "# Firmware on a Cortex-M4F (QEMU mps2-an386): arm `{tag}`\n\n\
         Written by `cargo xtask firmware {flags}`. The two images of the built-in arm's \
         report (`results/firmware.md`, which describes the method), one per task dimension \
         m = 3 and 6 with all eight controllers, built with this arm's generated kinematics \
         and dynamics (`cargo xtask codegen-model --urdf {robot}{ee_flag} --dynamics --name \
         ROBOT_ARM --out {CODE}`; against the generic algorithms on 1,000 seeded random states, \
         `f64`, worst relative error {worst}, at most 1e-9 allowed) and its test vector: its \
         `f32` model, sensor frames recorded by `taskspace-sim {flags}` on task 7 (electric \
         drives, the automatic start posture) and the host's `f32` torques for them through \
         either code, generated by `gen-firmware-frames {flags}`. The budgets are the built-in arm's; \
         `--strict` turns a missed enforced one into an error, and {gate}.\n\n"
    )
}

/// Runs the check on the arm of `robot` (see the module docs).
pub fn run(robot: &str, ee: Option<&str>, strict: bool) -> Result<(), String> {
    codegen(robot, ee)?;
    let (tag, worst) = generate(robot, ee)?;
    let dir = root().join("firmware");
    let bin = dir.join("target/thumbv7em-none-eabihf/release");
    let mut images = Vec::new();
    let mut failed_runs = Vec::new();
    for generic in [true, false] {
        let features = if generic { "panic-never,generic-model" } else { "panic-never" };
        let mut build = vec!["build", "--release", "--features", features];
        for (name, _) in IMAGES {
            build.extend(["--bin", name]);
        }
        firmware_cargo_with(&dir, &build, true)?;
        for (name, m) in IMAGES {
            let (mut image, ok) = measure(&dir, &bin.join(name))?;
            image.generic = generic;
            if !ok || image.m() != m {
                let what = if generic { " (generic model)" } else { "" };
                failed_runs.push(format!("{name}{what}"));
            }
            images.push(image);
        }
    }
    let out = root().join("results").join("arms").join(&tag);
    let intro = intro(robot, ee, &tag, &worst, strict);
    report(&intro, "this arm's", &images, None, &failed_runs, &out, strict)
}
