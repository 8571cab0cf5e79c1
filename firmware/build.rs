//! Puts `memory.x` where cortex-m-rt's `link.x` finds it and links the binaries with
//! `link.x` (here rather than in `.cargo/config.toml`, so a `RUSTFLAGS` from the
//! environment cannot drop it).
//!
//! With `TASKSPACE_FIRMWARE_ROBOT=1` in the environment (set by `cargo xtask firmware
//! --robot`), the images embed the test vector `target/robot/frames.rs` of another arm
//! instead of `src/frames.rs` and run that arm's generated kinematics and dynamics
//! `target/robot/arm.rs` (cfg `robot_frames`).
use std::path::PathBuf;

/// The test vector and the generated code of another arm, relative to the package.
const ROBOT_FILES: [&str; 2] = ["target/robot/frames.rs", "target/robot/arm.rs"];

fn main() {
    let out = PathBuf::from(std::env::var_os("OUT_DIR").unwrap_or_default());
    if let Err(e) = std::fs::copy("memory.x", out.join("memory.x")) {
        println!("cargo::error=copying memory.x to OUT_DIR: {e}");
        return;
    }
    // cortex-m-rt's `device` feature includes `device.x`, a device crate's aliases of its
    // interrupt handlers; the images define none but the table of `src/vectors.rs`.
    if let Err(e) = std::fs::write(out.join("device.x"), "") {
        println!("cargo::error=writing device.x to OUT_DIR: {e}");
        return;
    }
    println!("cargo::rustc-link-search={}", out.display());
    println!("cargo::rustc-link-arg-bins=-Tlink.x");
    println!("cargo::rerun-if-changed=memory.x");
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rustc-check-cfg=cfg(robot_frames)");
    println!("cargo::rerun-if-env-changed=TASKSPACE_FIRMWARE_ROBOT");
    if std::env::var_os("TASKSPACE_FIRMWARE_ROBOT").is_some_and(|v| v == "1") {
        for file in ROBOT_FILES {
            if !std::path::Path::new(file).is_file() {
                println!("cargo::error=TASKSPACE_FIRMWARE_ROBOT=1 but {file} does not exist");
                return;
            }
            println!("cargo::rerun-if-changed={file}");
        }
        println!("cargo::rustc-cfg=robot_frames");
    }
}
