//! The flags of an arm of one's own, taken out of a `paper | sim | compliance | faults |
//! identify` command line before the command's own parser sees it:
//! `--robot PATH [--ee FRAME] [--actuators reduced|hydraulic|electric] [--start q1,...,qN]`;
//! and `--actuators reduced|hydraulic` of the built-in arm ([`builtin_drives`]).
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
        if let Some((k, _)) = found.iter().find(|(k, _)| k != "--actuators") {
            return Err(format!("{k} needs --robot PATH (an arm of one's own)"));
        }
        // The built-in arm takes `--actuators` too ([`builtin_drives`]).
        for (k, v) in found {
            rest.extend([k, v]);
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

/// Commands that take `--actuators` on the built-in arm.
pub const BUILTIN_ACTUATORS: [&str; 3] = ["paper", "sim", "compliance"];

/// `--actuators reduced|hydraulic` of the built-in arm taken out of `args` (the command
/// first): the drives (default reduced) and the rest. `hydraulic` is taken by
/// [`BUILTIN_ACTUATORS`] only; `electric` is not a preset of the built-in arm.
pub fn builtin_drives(args: Vec<String>) -> Result<(Drives, Vec<String>), String> {
    let mut drives = Drives::Reduced;
    let mut rest = Vec::new();
    let mut it = args.into_iter();
    while let Some(a) = it.next() {
        let value = match a.split_once('=') {
            Some(("--actuators", v)) => v.to_string(),
            _ if a == "--actuators" => it.next().ok_or("--actuators: missing value")?,
            _ => {
                rest.push(a);
                continue;
            }
        };
        drives = match Drives::parse(&value)? {
            Drives::Electric => {
                return Err("--actuators electric: the built-in arm's drives are hydraulic \
                            (reduced, the default, or hydraulic); electric needs --robot PATH"
                    .into())
            }
            d => d,
        };
    }
    let cmd = rest.first().map_or("", String::as_str);
    if drives == Drives::Hydraulic && !BUILTIN_ACTUATORS.contains(&cmd) {
        return Err(format!(
            "--actuators hydraulic is taken by {} on the built-in arm (not by `{cmd}`)",
            BUILTIN_ACTUATORS.join(", ")
        ));
    }
    Ok((drives, rest))
}

/// `rest` with `--out DIR` added when it has none.
pub fn with_out(mut rest: Vec<String>, dir: &std::path::Path) -> Vec<String> {
    if !rest.iter().any(|a| a == "--out" || a.starts_with("--out=")) {
        rest.push("--out".to_string());
        rest.push(dir.display().to_string());
    }
    rest
}
