//! The flags of an arm of one's own, taken out of a `paper | sim | compliance | faults |
//! identify` command line before the command's own parser sees it:
//! `--robot PATH [--ee FRAME] [--actuators hydraulic|electric] [--start q1,...,qN]`.
//!
//! Without `--robot` the command line is left as it is (the built-in arm). With it, and
//! without `--out`, the output goes to `results/arms/TAG/` (TAG from the robot's name), so
//! each arm keeps its own results and caches. `--ee`, `--actuators` and `--start` need
//! `--robot`; `sweep` does not take it.
use crate::arm::setup::Drives;
use std::path::PathBuf;

/// Commands that take `--robot`.
pub const COMMANDS: [&str; 5] = ["paper", "sim", "compliance", "faults", "identify"];

/// The arm flags of one command line.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmFlags {
    /// URDF or JSON model.
    pub robot: PathBuf,
    /// End-effector frame (required for a URDF).
    pub ee: Option<String>,
    /// Drive preset (default: electric).
    pub drives: Drives,
    /// Start posture in degrees, as given.
    pub start: Option<String>,
}

/// Splits the arm flags off `args` (the command first); `None` when `--robot` is absent.
pub fn split(args: &[String]) -> Result<(Option<ArmFlags>, Vec<String>), String> {
    let names = ["--robot", "--ee", "--actuators", "--start"];
    let mut found: Vec<(String, String)> = Vec::new();
    let mut rest = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let (name, inline) = match a.split_once('=') {
            Some((k, v)) => (k, Some(v.to_string())),
            None => (a.as_str(), None),
        };
        if names.contains(&name) {
            let v = match inline {
                Some(v) => v,
                None => it.next().cloned().ok_or(format!("{name}: missing value"))?,
            };
            found.push((name.to_string(), v));
        } else {
            rest.push(a.clone());
        }
    }
    let get = |n: &str| found.iter().rev().find(|(k, _)| k == n).map(|(_, v)| v.clone());
    let Some(robot) = get("--robot") else {
        if let Some((k, _)) = found.first() {
            return Err(format!("{k} needs --robot PATH (an arm of one's own)"));
        }
        return Ok((None, rest));
    };
    let cmd = rest.first().map_or("", String::as_str);
    if !COMMANDS.contains(&cmd) {
        return Err(format!("--robot is taken by {} (not by `{cmd}`)", COMMANDS.join(", ")));
    }
    let drives = match get("--actuators") {
        Some(s) => Drives::parse(&s)?,
        None => Drives::Electric,
    };
    Ok((
        Some(ArmFlags {
            robot: PathBuf::from(robot),
            ee: get("--ee"),
            drives,
            start: get("--start"),
        }),
        rest,
    ))
}

/// `rest` with `--out DIR` added when it has none.
pub fn with_out(mut rest: Vec<String>, dir: &std::path::Path) -> Vec<String> {
    if !rest.iter().any(|a| a == "--out" || a.starts_with("--out=")) {
        rest.push("--out".to_string());
        rest.push(dir.display().to_string());
    }
    rest
}
