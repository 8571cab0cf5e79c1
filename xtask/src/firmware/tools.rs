//! The host tools `cargo xtask firmware` needs, and which of them are missing.
use std::process::Command;

/// Host tools the command needs (Debian: qemu-system-arm, binutils-arm-none-eabi, gcc).
pub const TOOLS: [&str; 4] = ["qemu-system-arm", "arm-none-eabi-nm", "arm-none-eabi-size", "gcc"];

/// Whether `tool` runs (found on `PATH`).
pub fn have(tool: &str) -> bool {
    Command::new(tool).arg("--version").output().is_ok_and(|o| o.status.success())
}

/// The tools of [`TOOLS`] that are missing.
pub fn missing_tools() -> Vec<&'static str> {
    TOOLS.iter().copied().filter(|t| !have(t)).collect()
}

/// The output of `cmd`, one of the tools; `what` names it in the error.
pub fn output(cmd: &mut Command, what: &str) -> Result<std::process::Output, String> {
    cmd.output().map_err(|e| format!("could not start {what}: {e}"))
}
