//! With `TASKSPACE_FIRMWARE_ROBOT=1` in the environment (set by `cargo xtask firmware
//! --robot` for `gen-firmware-frames`, not for `codegen-model`, which writes that code), the
//! firmware frame generator (`src/frames/`) compiles in the arm's generated kinematics and
//! dynamics, `firmware/target/robot/arm.rs` (cfg `robot_code`, its joint count in cfg
//! `robot_joints`): the host's torques must come from the code the images run, and the code
//! is checked against the generic algorithms before they do.

/// The arm's generated code, relative to the package (as `cargo xtask firmware --robot`
/// writes it).
const ARM: &str = "../../firmware/target/robot/arm.rs";

fn main() {
    println!("cargo::rustc-check-cfg=cfg(robot_code)");
    println!("cargo::rustc-check-cfg=cfg(robot_joints, values(\"6\", \"7\"))");
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-env-changed=TASKSPACE_FIRMWARE_ROBOT");
    if std::env::var_os("TASKSPACE_FIRMWARE_ROBOT").is_none_or(|v| v != "1") {
        return;
    }
    println!("cargo::rerun-if-changed={ARM}");
    let Ok(text) = std::fs::read_to_string(ARM) else {
        println!("cargo::error=TASKSPACE_FIRMWARE_ROBOT=1 but {ARM} cannot be read");
        return;
    };
    // The generator writes one `impl<T: Real> Dynamics<T, N> for ...`; the binary needs `N`
    // as a constant to instantiate its generic recording at.
    let Some(n) = ["6", "7"].into_iter().find(|n| text.contains(&format!("Dynamics<T, {n}> for")))
    else {
        println!("cargo::error={ARM} implements `Dynamics` for neither 6 nor 7 joints");
        return;
    };
    println!("cargo::rustc-cfg=robot_code");
    println!("cargo::rustc-cfg=robot_joints=\"{n}\"");
}
