//! Every `--robot` command of `taskspace-sim` (`sim`, `paper`, `compliance`, `faults`,
//! `identify`: what `cargo xtask CMD --robot ...` runs) through the built binary, on every
//! arm of [`ARMS`], with the README's flags plus short-run ones, so that a flag the binary
//! adds or refuses cannot break a command unnoticed. Each run must exit 0 and write its
//! files with finite numbers that show the arm tracked: the RMS error well below that of a
//! hand standing still, every fault scenario passed, every identification check passed.
//!
//! The binary runs in the workspace root, as under `cargo xtask`, with relative paths as in
//! the README; the output goes to a temporary directory (`--out`), never to `results/`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The arms (robot file relative to the workspace root, end-effector frame); one line each.
const ARMS: &[(&str, &str)] =
    &[("tests/fixtures/panda.urdf", "panda_hand_tcp"), ("tests/fixtures/testarm6.urdf", "tool")];

/// Largest tracking RMS accepted, as a fraction of a still hand's.
const TRACKING: f64 = 0.2;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A fresh output directory for `cmd` on `robot`.
fn out_dir(cmd: &str, robot: &str) -> PathBuf {
    let stem = Path::new(robot).file_stem().unwrap().to_str().unwrap();
    let d = std::env::temp_dir()
        .join(format!("robot-commands-{}", std::process::id()))
        .join(format!("{cmd}-{stem}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `taskspace-sim CMD --robot ROBOT --ee EE ARGS --out OUT`; its stdout.
fn run(cmd: &str, (robot, ee): (&str, &str), args: &[&str], out: &Path) -> String {
    let mut all = vec![cmd, "--robot", robot, "--ee", ee];
    all.extend_from_slice(args);
    all.extend(["--out", out.to_str().unwrap()]);
    let done = Command::new(env!("CARGO_BIN_EXE_taskspace-sim"))
        .args(&all)
        .current_dir(root())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&done.stdout).to_string();
    let stderr = String::from_utf8_lossy(&done.stderr);
    assert!(done.status.success(), "{all:?}: {}\n{stderr}\n{stdout}", done.status);
    stdout
}

fn read(path: PathBuf) -> String {
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The RMS distance of a hand standing still at the figure 8's centre from the pattern
/// (its half size, `0.5 * 0.225 m * scale`), from the summary line's pattern scale.
fn still_hand(stdout: &str) -> f64 {
    let scale = stdout
        .lines()
        .find_map(|l| l.split_once("pattern scale ").map(|(_, s)| s.trim()))
        .and_then(|s| s.parse::<f64>().ok())
        .unwrap_or_else(|| panic!("no pattern scale: {stdout}"));
    assert!(scale.is_finite() && scale > 0.1, "{scale}");
    0.5 * 0.225 * scale
}

/// The cells of the table row of `md` that starts with `| first |`.
fn row<'a>(md: &'a str, first: &str) -> Vec<&'a str> {
    let line = md
        .lines()
        .find(|l| l.starts_with(&format!("| {first} |")))
        .unwrap_or_else(|| panic!("no row `{first}`: {md}"));
    line.trim_matches('|').split('|').map(str::trim).collect()
}

fn number(s: &str) -> f64 {
    let x: f64 = s.parse().unwrap_or_else(|_| panic!("`{s}` is not a number"));
    assert!(x.is_finite(), "{s}");
    x
}

#[test]
fn sim() {
    for &arm in ARMS {
        let out = out_dir("sim", arm.0);
        let args = ["--controller", "5", "--task", "1", "--max-time", "4", "--no-plots"];
        let stdout = run("sim", arm, &args, &out);
        // 4 s is the ramp cycle alone: the measured window has not begun, no RMS (not 0 mm).
        assert!(stdout.contains("rms position error: none (--max-time 4 s"), "{stdout}");
        let csv = read(out.join("sim_c5_t1_s1.csv"));
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(
            header[..9],
            ["t", "p_d_x", "p_d_y", "p_d_z", "p_x", "p_y", "p_z", "e_p", "e_o"]
        );
        let rows: Vec<Vec<f64>> = lines
            .map(|l| {
                let cells: Vec<&str> = l.split(',').collect();
                assert_eq!(cells.len(), header.len(), "{l}");
                cells.iter().map(|c| number(c)).collect()
            })
            .collect();
        // 1 s settling and 4 s of the pattern at 500 Hz.
        assert!((2490..=2510).contains(&rows.len()), "{} rows", rows.len());
        // Against a hand that stays where the run starts (the pattern's centre).
        let start = &rows[0];
        let (mut track, mut still) = (0.0, 0.0);
        for r in &rows {
            track += r[7] * r[7];
            still += (1..4).map(|i| (r[i] - start[i + 3]).powi(2)).sum::<f64>();
        }
        let (track, still) =
            ((track / rows.len() as f64).sqrt(), (still / rows.len() as f64).sqrt());
        assert!(still > 0.01, "{}: the reference barely moved ({still} m)", arm.0);
        assert!(track < TRACKING * still, "{}: RMS {track} m, still hand {still} m", arm.0);
    }
}

#[test]
fn paper() {
    for &arm in ARMS {
        let out = out_dir("paper", arm.0);
        let args = ["--controllers", "5", "--tasks", "1", "--seeds", "1", "--no-plots"];
        let stdout = run("paper", arm, &args, &out);
        let csv = read(out.join("runs.csv"));
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "controller,task,seed,rms_position_m,rms_orientation");
        assert_eq!(lines.len(), 2, "{csv}");
        let cells: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(cells[..3], ["5", "1", "1"], "{csv}");
        let rms = number(cells[3]);
        let still = still_hand(&stdout);
        assert!(rms > 0.0 && rms < TRACKING * still, "{}: RMS {rms} m, still hand {still}", arm.0);
        let tables = read(out.join("tables.md"));
        assert!(tables.contains("| 1 figure 8, slow |"), "{tables}");
    }
}

#[test]
fn compliance() {
    for &arm in ARMS {
        let out = out_dir("compliance", arm.0);
        let stdout = run("compliance", arm, &["--controllers", "5"], &out);
        let md = read(out.join("compliance.md"));
        let cells = row(&md, "5");
        let (pre, peak, stiffness) =
            (number(cells[1]) * 1e-3, number(cells[2]) * 1e-3, number(cells[3]));
        let still = still_hand(&stdout);
        assert!(pre < TRACKING * still, "{}: pre-push RMS {pre} m: {md}", arm.0);
        // A 30 N push moves the hand, by less than a metre.
        assert!(peak > 1e-3 && peak < 1.0 && stiffness > 0.0, "{}: {md}", arm.0);
        assert_ne!(cells[4], "none", "{}: not recovered: {md}", arm.0);
        number(cells[4]);
    }
}

#[test]
fn faults() {
    for &arm in ARMS {
        let out = out_dir("faults", arm.0);
        // The exit status is 0 only if every scenario met its requirements.
        let stdout = run("faults", arm, &["--duration", "3"], &out);
        let md = read(out.join("faults.md"));
        let how = format!("Generated by `cargo xtask faults --robot {} --ee {}`.", arm.0, arm.1);
        assert!(md.contains(&how), "{md}");
        // Controller 5 alone, unless told otherwise: its table follows the summary.
        assert!(md.contains("Controller 5, task 1") && !md.contains("## Controller 1 "), "{md}");
        let md = md.split("## Controller 5 ").nth(1).unwrap_or_else(|| panic!("{md}"));
        let rows: Vec<&str> =
            md.lines().filter(|l| l.starts_with("| ") && !l.starts_with("| scenario")).collect();
        assert_eq!(rows.len(), 18, "{md}");
        for r in &rows {
            let cells: Vec<&str> = r.trim_matches('|').split('|').map(str::trim).collect();
            assert_eq!(cells[11], "yes", "{}: {r}", arm.0);
            assert_eq!(cells[9], "no", "{}: non-finite: {r}", arm.0);
            let ratio = number(cells[6]);
            assert!(ratio > 0.0 && ratio <= 1.0, "{}: {r}", arm.0);
        }
        let none = row(md, "none");
        let error = number(none[7]) * 1e-3;
        let still = still_hand(&stdout);
        assert!(error < TRACKING * still, "{}: fault-free peak error {error} m", arm.0);
    }
}

#[test]
fn identify() {
    for &arm in ARMS {
        let out = out_dir("identify", arm.0);
        let stdout = run("identify", arm, &["--quick", "--no-controllers"], &out);
        let md = read(out.join("identification.md"));
        let checks = md.lines().filter(|l| l.starts_with("- PASS ")).count();
        assert_eq!(checks, 6, "{}: {md}", arm.0);
        assert!(!md.contains("- FAIL "), "{}: {md}", arm.0);
        assert!(md.contains(&format!("--robot {} --ee {}", arm.0, arm.1)), "{md}");
        for name in ["ols", "virtual", "log_cholesky"] {
            let json = read(out.join("identified").join(format!("{name}.json")));
            let v: serde_json::Value = serde_json::from_str(&json).unwrap();
            let mut masses = Vec::new();
            collect(&v, "mass", &mut masses);
            assert!(masses.len() >= 6, "{name}: {masses:?}");
            assert!(masses.iter().all(|m| m.is_finite()), "{name}: {masses:?}");
        }
        assert!(stdout.contains("wrote "), "{stdout}");
    }
}

/// Every number under key `key` anywhere in `v`.
fn collect(v: &serde_json::Value, key: &str, out: &mut Vec<f64>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                match x.as_f64() {
                    Some(n) if k == key => out.push(n),
                    _ => collect(x, key, out),
                }
            }
        }
        serde_json::Value::Array(a) => a.iter().for_each(|x| collect(x, key, out)),
        _ => {}
    }
}
