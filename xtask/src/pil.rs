//! `cargo xtask pil --controller N|all --task K [--seed S] [--drop P] [--corrupt P]
//! [--burst START,LENGTH] [--max-time S] [--out STEM]`: builds the firmware images
//! (`firmware/`, release, `panic-never`, the link images `taskspace-firmware-link-m3`/`-m6`
//! among them) and runs `taskspace-pil` (package `taskspace-pil`), which does the work:
//! the emulated arm on the host, the image in QEMU, lockstep over the serial link; see
//! `pil/src/cli.rs`. Needs the tools of `cargo xtask firmware`. (`--robot` is not offered:
//! the emulator has one built-in arm.) `--drop` and `--corrupt` apply to both directions,
//! `--drop-down`, `--drop-up`, `--corrupt-down`, `--corrupt-up` to one.
//!
//! `cargo xtask pil-faults [--max-time S] [--jobs J] [--out STEM]`: the same for every row
//! of the link-fault table (`pil/src/faults.rs`), `J` rows at once: `results/pil_faults.{md,csv}`.
use crate::cargo::{root, run_bin};
use crate::firmware::{build_images, missing_tools};

/// Builds the images, then runs the PIL command with `args`.
pub fn run(args: &[String]) -> Result<(), String> {
    run_sub("pil", args)
}

/// Builds the images, then runs the link-fault table with `args`.
pub fn faults(args: &[String]) -> Result<(), String> {
    run_sub("pil-faults", args)
}

fn run_sub(sub: &str, args: &[String]) -> Result<(), String> {
    let missing = missing_tools();
    if !missing.is_empty() {
        return Err(format!(
            "missing {} (Debian: apt-get install -y qemu-system-arm binutils-arm-none-eabi gcc)",
            missing.join(", ")
        ));
    }
    build_images(&root().join("firmware"))?;
    run_bin("taskspace-pil", "taskspace-pil", &[], &[sub], args)
}
