//! `cargo xtask firmware`: builds the Cortex-M4F images (`firmware/`, its own workspace),
//! runs them under `qemu-system-arm` (`mps2-an386`) with the instruction-count plugin, and
//! reports instructions per tick, stack, flash and RAM in `results/firmware.{md,csv}`.
//!
//! Steps: (1) `cargo build --release --features panic-never`: the two images, one per task
//! dimension (`taskspace-firmware-m3`, `taskspace-firmware-m6`, each with all eight controllers),
//! the single-controller image `taskspace-firmware-c5-m6` (controller 5 at `M = 6`), the
//! contact image `taskspace-firmware-c5-m6-contact` (the same with the momentum observer and
//! collision detection on, its thresholds derived on the target) and the
//! torque-loop image `taskspace-firmware-torque` (the seven joint torque loops of
//! `taskspace-torque` over recorded inputs, checked against the host's currents),
//! linked against a panic handler that does not exist, so the build fails if any panic
//! path is reachable in any; (2) `tools/qemu-insn/count.sh` runs each image: its
//! semihosting output says per case (controller) whether the torques matched the host's
//! and how much stack a tick took, the plugin prints one count per tick between
//! `probe_start` and `probe_stop`; (3) `arm-none-eabi-size -A` gives each image's sections;
//! (4) the motion generator's probe image (`taskspace-firmware-motion`, [`motion`]) runs
//! under the plugin too: instructions of a plan, a sample and a re-plan of six axes.
//! Errors: a build or link failure, a torque mismatch (an image exits non-zero), a failed
//! run. With `--strict` also the enforced budgets of [`budgets`] (where the limits and targets
//! are, as data); without, they are reported as PASS/FAIL.
//!
//! | module | job |
//! |---|---|
//! | [`tools`] | the host tools: which are missing, running one |
//! | [`build`] | `cargo` in the firmware workspace: the images' builds, its lint |
//! | [`qemu`] | an image's run under the plugin, the parsing of its output |
//! | [`size`] | an image's sections and symbols |
//! | [`image`] | one measured image: its run and sections |
//! | [`motion`] | the motion generator's probe image: its run, its section |
//! | [`report`] | `firmware.{md,csv}` of the measured images |
//! | [`budgets`] | the budgets, as data |
//! | [`robot`] | `--robot`: the check on an arm of one's own |
//!
//! This file parses the flags and runs the built-in arm's images; [`robot`] uses the others
//! as this file does, and none of them uses it.
mod budgets;
mod build;
mod image;
mod motion;
mod qemu;
mod report;
mod robot;
mod size;
mod tools;

use crate::cargo::root;
use build::firmware_cargo;
use image::measure;
use report::INTRO;

pub use build::{build_images, lint};
pub use tools::{missing_packages, missing_tools};

/// The images: binary suffix, task dimension (0: the torque-loop image, no task), whether it
/// holds one controller only, whether collision detection is on.
const IMAGES: [(&str, u64, bool, bool); 5] = [
    ("m3", 3, false, false),
    ("m6", 6, false, false),
    ("c5-m6", 6, true, false),
    ("c5-m6-contact", 6, true, true),
    ("torque", 0, false, false),
];

/// Runs the whole firmware check; `--strict` makes the budgets errors, `--robot PATH [--ee
/// FRAME]` runs it on another arm ([`robot`]).
pub fn run(args: &[String]) -> Result<(), String> {
    let (mut strict, mut robot, mut ee) = (false, None, None);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = || it.next().cloned().ok_or(format!("`{a}` needs a value"));
        match a.as_str() {
            "--strict" => strict = true,
            "--robot" => robot = Some(value()?),
            "--ee" => ee = Some(value()?),
            other => {
                return Err(format!(
                    "unknown flag `{other}` for `firmware` (known: --strict, --robot, --ee)"
                ))
            }
        }
    }
    let missing = missing_tools();
    if !missing.is_empty() {
        return Err(format!(
            "missing {} (Debian: apt-get install -y qemu-system-arm binutils-arm-none-eabi gcc)",
            missing.join(", ")
        ));
    }
    match (robot, ee) {
        (Some(robot), ee) => robot::run(&robot, ee.as_deref(), strict),
        (None, Some(_)) => Err("`--ee` needs `--robot PATH`".into()),
        (None, None) => builtin(strict),
    }
}

/// The built-in arm's images: first the comparison images with the generic algorithms, then
/// those with the generated code.
fn builtin(strict: bool) -> Result<(), String> {
    let dir = root().join("firmware");
    let bin = dir.join("target/thumbv7em-none-eabihf/release");
    let mut images = Vec::new();
    let mut failed_runs = Vec::new();
    firmware_cargo(&dir, &["build", "--release", "--features", "panic-never,generic-model"])?;
    for (name, m, ..) in IMAGES.iter().filter(|i| !i.2 && i.1 > 0) {
        let elf = bin.join(format!("taskspace-firmware-{name}"));
        let (mut image, ok) = measure(&dir, &elf)?;
        image.generic = true;
        if !ok || image.run.m != *m {
            failed_runs.push(format!("{name} (generic model)"));
        }
        images.push(image);
    }
    build_images(&dir)?;
    for (name, m, single, contact) in IMAGES {
        let elf = bin.join(format!("taskspace-firmware-{name}"));
        let (mut image, ok) = measure(&dir, &elf)?;
        (image.single, image.contact) = (single, contact);
        if !ok || image.run.m != m {
            failed_runs.push(name.to_string());
        }
        images.push(image);
    }
    let (probe, ok) = motion::count(&dir, &bin.join(motion::BIN))?;
    if !ok {
        failed_runs.push(motion::BIN.to_string());
    }

    report::report(
        INTRO,
        "the built-in arm's",
        &images,
        Some(&probe),
        &failed_runs,
        &root().join("results"),
        strict,
    )
}
