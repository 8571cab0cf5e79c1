//! The host tools `cargo xtask firmware` needs, and which of them are missing.
use std::process::Command;

/// Host tools the command needs, each with the Debian package that provides it.
pub const TOOLS: [(&str, &str); 4] = [
    ("qemu-system-arm", "qemu-system-arm"),
    ("arm-none-eabi-nm", "binutils-arm-none-eabi"),
    ("arm-none-eabi-size", "binutils-arm-none-eabi"),
    ("gcc", "gcc"),
];

/// Whether `tool` runs (found on `PATH`).
pub fn have(tool: &str) -> bool {
    Command::new(tool).arg("--version").output().is_ok_and(|o| o.status.success())
}

/// The tools of [`TOOLS`] that are missing.
pub fn missing_tools() -> Vec<&'static str> {
    TOOLS.iter().map(|t| t.0).filter(|t| !have(t)).collect()
}

/// The packages that provide the missing tools, each once.
pub fn missing_packages() -> Vec<&'static str> {
    let mut out: Vec<&str> = Vec::new();
    for (_, package) in TOOLS.iter().filter(|t| !have(t.0)) {
        if !out.contains(package) {
            out.push(package);
        }
    }
    out
}

/// The output of `cmd`, one of the tools; `what` names it in the error.
pub fn output(cmd: &mut Command, what: &str) -> Result<std::process::Output, String> {
    cmd.output().map_err(|e| format!("could not start {what}: {e}"))
}
