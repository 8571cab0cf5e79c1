//! The host half of `cargo xtask firmware --robot PATH --ee FRAME`, without QEMU: the
//! `gen-firmware-frames` call that `xtask/src/firmware/robot.rs` makes (the same arguments,
//! in the workspace root), on every arm of [`ARMS`]. It must exit 0, name the arm on an
//! `arm TAG` line (xtask reads it) and write a test vector for that many joints whose
//! numbers are all finite, with the arm in motion over the frames. Building and running the
//! images needs the thumbv7em target and QEMU: `cargo xtask firmware --robot`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::PathBuf;
use std::process::Command;

/// The arms (robot file relative to the workspace root, end-effector frame); one line each,
/// as in `firmware-sim/tests/robot_commands.rs`.
const ARMS: &[(&str, &str)] =
    &[("tests/fixtures/panda.urdf", "panda_hand_tcp"), ("tests/fixtures/testarm6.urdf", "tool")];

#[test]
fn frames_for_every_arm() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = std::env::temp_dir().join(format!("firmware-robot-frames-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for &(robot, ee) in ARMS {
        let stem = PathBuf::from(robot).file_stem().unwrap().to_str().unwrap().to_string();
        let out = dir.join(format!("{stem}.rs"));
        let out_arg = out.to_str().unwrap();
        let done = Command::new(env!("CARGO_BIN_EXE_gen-firmware-frames"))
            .args(["--robot", robot, "--out", out_arg, "--ee", ee])
            .current_dir(&root)
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&done.stdout);
        let stderr = String::from_utf8_lossy(&done.stderr);
        assert!(done.status.success(), "{robot}: {}\n{stderr}\n{stdout}", done.status);
        // The name of the arm's results folder, `results/arms/TAG/`.
        let tag = stdout.lines().find_map(|l| l.strip_prefix("arm ")).unwrap_or("");
        let plain = tag.chars().all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c));
        assert!(!tag.is_empty() && plain, "{robot}: {stdout}");
        let text = std::fs::read_to_string(&out).unwrap();
        let n: usize = text
            .lines()
            .find_map(|l| l.strip_prefix("pub const N: usize = ")?.strip_suffix(';')?.parse().ok())
            .unwrap_or(0);
        assert!(n == 6 || n == 7, "{robot}: N = {n}");
        let bad = text
            .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .find(|w| ["NaN", "inf"].contains(w));
        assert_eq!(bad, None, "{robot}: a non-finite number in the test vector");
        let q: Vec<Vec<f32>> = block(&text, "pub static Q: ")
            .iter()
            .map(|l| numbers(l))
            .inspect(|row| assert_eq!(row.len(), n, "{robot}: {row:?}"))
            .collect();
        assert_eq!(q.len(), 8, "{robot}");
        assert!(q.first() != q.last(), "{robot}: the arm does not move over the frames");
        for m in [3, 6] {
            let head = format!("pub static TAU_M{m}_GENERIC_C5: ");
            let tau: Vec<f32> = block(&text, &head).iter().flat_map(|l| numbers(l)).collect();
            assert_eq!(tau.len(), 8 * n, "{robot}: {head}");
            assert!(tau.iter().any(|t| t.abs() > 1e-3), "{robot}: {head} all zero");
        }
    }
}

/// The lines between the line starting with `head` and the closing `];`.
fn block<'a>(text: &'a str, head: &str) -> Vec<&'a str> {
    let mut lines = text.lines().skip_while(|l| !l.starts_with(head));
    assert!(lines.next().is_some(), "no `{head}`");
    lines.take_while(|l| !l.starts_with("];")).collect()
}

/// The numbers of one `[a, b, ...],` line.
fn numbers(line: &str) -> Vec<f32> {
    line.trim()
        .trim_end_matches(',')
        .trim_matches(|c| c == '[' || c == ']')
        .split(',')
        .map(|x| x.trim().parse().unwrap_or_else(|_| panic!("`{x}` in `{line}`")))
        .collect()
}
