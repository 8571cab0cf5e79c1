//! The command line of `gen-firmware-frames` and what it makes: with no flags the built-in
//! arm's test vector for `firmware/src/frames.rs` (`--check`: compare instead of write),
//! with `--robot PATH [--ee FRAME] --out FILE` that of an arm of one's own.
use super::record::record;
#[cfg(robot_code)]
use super::robot::{own_generated, ROBOT_N};
use super::source::builtin;
#[cfg(not(robot_code))]
use super::source::own;
use super::text::generate;
use std::path::{Path, PathBuf};
use taskspace_sim::arm::file::{load_robot, tag};

/// The built-in arm's test vector in the firmware.
pub(super) fn target() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../firmware/src/frames.rs")
}

/// The command line: `--check`, or `--robot PATH --ee FRAME --out FILE`.
#[derive(Debug, Default, PartialEq)]
pub struct Args {
    /// Compare with the file instead of writing it.
    pub check: bool,
    /// The robot file of an arm of one's own.
    pub robot: Option<String>,
    /// Its end-effector frame (required for a URDF).
    pub ee: Option<String>,
    /// Where its test vector goes.
    pub out: Option<String>,
}

/// Parses the flags; an error names the bad one.
pub fn parse_args(args: &[String]) -> Result<Args, String> {
    let mut a = Args::default();
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let mut value = || it.next().cloned().ok_or(format!("`{flag}` needs a value"));
        match flag.as_str() {
            "--check" => a.check = true,
            "--robot" => a.robot = Some(value()?),
            "--ee" => a.ee = Some(value()?),
            "--out" => a.out = Some(value()?),
            other => {
                return Err(format!(
                    "unknown flag `{other}` (known: --check, --robot, --ee, --out)"
                ))
            }
        }
    }
    if a.robot.is_some() != a.out.is_some() || (a.ee.is_some() && a.robot.is_none()) {
        return Err(
            "an arm of one's own needs `--robot PATH --out FILE` (and `--ee FRAME` for a URDF)"
                .into(),
        );
    }
    Ok(a)
}

/// The file's text, where it goes and, for an arm of one's own, its tag (the name of its
/// results directory, as `taskspace-sim --robot` has it).
pub fn output(a: &Args) -> Result<(String, PathBuf, Option<String>), String> {
    let (Some(robot), Some(out)) = (&a.robot, &a.out) else {
        let src = builtin()?;
        return Ok((generate(&src, &record(&src)?)?, target(), None));
    };
    let desc = load_robot(Path::new(robot), a.ee.as_deref())?;
    let flags = match &a.ee {
        Some(ee) => format!("--robot {robot} --ee {ee}"),
        None => format!("--robot {robot}"),
    };
    let text = match desc.joints.len() {
        #[cfg(robot_code)]
        n if n == ROBOT_N => {
            own_generated(&desc, &flags).and_then(|src| generate(&src, &record(&src)?))?
        }
        #[cfg(robot_code)]
        n => return Err(format!("{n} joints, but the generated code has {ROBOT_N}")),
        #[cfg(not(robot_code))]
        6 => own::<6>(&desc, &flags).and_then(|src| generate(&src, &record(&src)?))?,
        #[cfg(not(robot_code))]
        7 => own::<7>(&desc, &flags).and_then(|src| generate(&src, &record(&src)?))?,
        #[cfg(not(robot_code))]
        n => return Err(format!("{n} joints: --robot needs 6 or 7")),
    };
    Ok((text, PathBuf::from(out), Some(tag(&desc, Path::new(robot)))))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
    use super::*;

    #[test]
    fn flags_are_checked() {
        let args = |s: &str| s.split_whitespace().map(String::from).collect::<Vec<_>>();
        assert_eq!(parse_args(&args("--check")).unwrap(), Args { check: true, ..Args::default() });
        let a = parse_args(&args("--robot a.urdf --ee hand --out f.rs")).unwrap();
        assert_eq!((a.robot.as_deref(), a.ee.as_deref()), (Some("a.urdf"), Some("hand")));
        for bad in ["--robot a.urdf", "--ee hand", "--out f.rs", "--robot", "--bogus"] {
            assert!(parse_args(&args(bad)).is_err(), "{bad}");
        }
        let missing = Args {
            robot: Some("no/such.urdf".into()),
            ee: Some("x".into()),
            out: Some("f".into()),
            check: false,
        };
        assert!(output(&missing).is_err());
    }
}
