//! The `taskspace-sim` binary: bad flags give one clear error line and a non-zero exit, never a
//! panic; `--help` succeeds; a short `sim` writes its CSV log and plot.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use std::process::Command;

fn taskspace_sim(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_taskspace-sim")).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn bad_flags_are_clear_errors() {
    let cases: &[(&[&str], &str)] = &[
        (&[], "missing command"),
        (&["frobnicate"], "unknown command `frobnicate`"),
        (&["paper", "--frob"], "unknown flag `--frob` for `paper`"),
        (&["paper", "--controllers", "0-3"], "--controllers: `0` is not a number from 1 to 8"),
        (&["paper", "--tasks", "9"], "--tasks: `9` is not a number from 1 to 8"),
        (&["paper", "--seeds", "1,1"], "--seeds: `1,1` repeats a seed"),
        (&["paper", "--seeds", "x"], "--seeds: `x` is not an unsigned integer seed"),
        (&["paper", "--model", "perturbed:1.5"], "must lie in [0, 1)"),
        (&["paper", "--model", "wrong"], "unknown model `wrong`"),
        (&["paper", "--jobs", "0"], "--jobs: `0` is not a positive integer"),
        (&["paper", "--tasks"], "--tasks: missing value"),
        (&["sim", "--task", "1"], "--controller N is required"),
        (
            &["sim", "--controller", "9", "--task", "1"],
            "--controller: `9` is not a number from 1 to 8",
        ),
        (&["sim", "--controller", "1", "--task", "1", "--push", "30"], "is not NEWTONS@SECONDS"),
        (
            &["sim", "--controller", "1", "--task", "1", "--payload", "-1"],
            "--payload: `-1` must be a non-negative number",
        ),
        (
            &["sim", "--controller", "1", "--task", "1", "--null-space", "joints"],
            "--null-space: `joints` is not one of posture, limits, both",
        ),
        (&["limits", "--cycles", "0"], "--cycles: `0` is not a positive integer"),
        (&["limits", "--task", "1"], "unknown flag `--task` for `limits`"),
        (&["compliance", "--force", "abc"], "--force: `abc` is not a valid number"),
        (&["compliance", "--tasks", "1"], "unknown flag `--tasks` for `compliance`"),
        (&["actuator", "--joint", "0"], "--joint 0: joints are numbered from 1"),
        (&["actuator", "--joint", "x"], "--joint: `x` is not a valid number"),
        (&["actuator", "--joint"], "--joint needs a value"),
        (&["actuator", "--frob", "1"], "unknown flag `--frob`"),
    ];
    for (args, msg) in cases {
        let (code, out, err) = taskspace_sim(args);
        assert_eq!(code, 2, "{args:?}: exit code {code}, stderr {err}");
        assert!(out.is_empty(), "{args:?}: nothing on stdout");
        assert_eq!(err.lines().count(), 1, "{args:?}: one line: {err}");
        assert!(err.starts_with("error: ") && err.contains(msg), "{args:?}: {err}");
        assert!(!err.contains("panicked"));
    }
}

#[test]
fn help_succeeds() {
    let (code, out, _) = taskspace_sim(&["--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("usage: taskspace-sim") && out.contains("--controllers LIST"));
    let (code, out, _) = taskspace_sim(&["paper", "--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("paper"));
}

#[test]
fn short_sim_writes_log_and_plot() {
    let dir = std::env::temp_dir().join(format!("taskspace-sim-test-{}", std::process::id()));
    let d = dir.to_str().unwrap();
    let (code, out, err) = taskspace_sim(&[
        "sim",
        "--controller",
        "6",
        "--task",
        "1",
        "--seed",
        "3",
        "--max-time",
        "0.1",
        // Not the default identified model: identifying first would dominate this test's
        // time in a debug build (tests/identify.rs covers the identified models).
        "--model",
        "perturbed:0.2",
        "--out",
        d,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("rms position error"));
    let csv = std::fs::read_to_string(dir.join("sim_c6_t1_s3.csv")).unwrap();
    assert!(csv.starts_with("t,p_d_x,"));
    let png = std::fs::read(dir.join("sim_c6_t1_s3.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let _ = std::fs::remove_dir_all(&dir);
}
