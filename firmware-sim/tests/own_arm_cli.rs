//! `taskspace-sim --robot` (what `cargo xtask sim | paper | compliance | faults --robot`
//! runs), through the binary:
//! - in the ideal case (`--model true --noiseless --no-friction`) every controller tracks
//!   tasks 1 and 7 on the Panda (URDF) and the iiwa (JSON model) without diverging, over the
//!   whole task, within the bounds of `ideal_bounds`;
//! - the 6-DOF test arm end to end: `sim` (the RMS lines), `paper --tasks 1,7 --seeds 1`
//!   (16 runs, the tables), `identify --quick` (66 parameters, both consistent models pass
//!   their checks, the files carry the arm's key) and `sim --model identified` on its cache;
//! - the Panda's identification (standard protocol): the virtual-parameter and log-Cholesky
//!   models consistent, `M(q)` positive definite at 10,000 random postures, held-out torques
//!   no worse than OLS's, no command clipped, no end stop hit;
//! - bad inputs: one `error:` line and a non-zero exit (a joint type outside the supported
//!   ones, fewer than 6 joints, a start posture outside the limits, a task out of reach, an
//!   arm flag without `--robot`, a model the arm cannot have).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::PathBuf;
use std::process::{Command, Output};

fn fixture(name: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures").join(name);
    p.to_str().unwrap().to_string()
}

fn temp(tag: &str) -> String {
    let d = std::env::temp_dir().join(format!("own-arm-cli-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.to_str().unwrap().to_string()
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_taskspace-sim")).args(args).output().unwrap()
}

fn ok(args: &[&str]) -> String {
    let out = run(args);
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(out.status.success(), "{args:?}: {}{text}", String::from_utf8_lossy(&out.stderr));
    text
}

fn value(text: &str, prefix: &str) -> Option<f64> {
    let line = text.lines().find(|l| l.starts_with(prefix))?;
    line[prefix.len()..].split_whitespace().next()?.parse().ok()
}

/// Bounds of the ideal case on the Panda and the iiwa: RMS position error (mm) on tasks 1
/// and 7, `|e_o|` on task 7. A hand standing still at the figure 8's centre scores 112.5 mm
/// (the pattern's RMS radius, half its 225 mm size: `u = s/2 sin 2 phi`, `v = s/2 sin phi`),
/// so a bound near that passes without tracking. Controller 6 tracks worst here (the
/// deterministic runs give up to 21 mm on task 1 and 77 mm on task 7; the others up to
/// 15 mm and 4 mm).
fn ideal_bounds(controller: u8, task: &str) -> (f64, f64) {
    match (controller, task) {
        (6, "1") => (30.0, 0.0),
        (6, _) => (85.0, 0.06),
        (_, "1") => (20.0, 0.0),
        _ => (6.0, 0.01),
    }
}

fn every_controller_tracks(robot: &str, ee: Option<&str>, tag: &str) {
    let out = temp(tag);
    for task in ["1", "7"] {
        for controller in 1..=8u8 {
            let c = controller.to_string();
            let mut args = vec!["sim", "--robot", robot, "--controller", &c, "--task", task];
            if let Some(ee) = ee {
                args.extend(["--ee", ee]);
            }
            args.extend(["--model", "true", "--noiseless", "--no-friction"]);
            args.extend(["--no-plots", "--out", &out]);
            let text = ok(&args);
            assert!(!text.contains("diverged"), "{tag} c{c} task {task}: {text}");
            let (bound, o_bound) = ideal_bounds(controller, task);
            let rms = value(&text, "rms position error: ").unwrap();
            assert!(rms > 0.0 && rms < bound, "{tag} c{c} task {task}: {rms} mm");
            if task == "7" {
                let o = value(&text, "rms orientation error |e_o|: ").unwrap();
                assert!(o < o_bound, "{tag} c{c} task 7: |e_o| {o}");
            }
        }
    }
}

#[test]
fn panda_and_iiwa_ideal_case() {
    every_controller_tracks(&fixture("panda.urdf"), Some("panda_hand_tcp"), "panda");
    every_controller_tracks(&fixture("iiwa_public.json"), None, "iiwa");
}

#[test]
fn six_dof_arm_sim_and_paper() {
    let arm = fixture("testarm6.urdf");
    let out = temp("t6");
    let text = ok(&[
        "sim",
        "--robot",
        &arm,
        "--ee",
        "tool",
        "--controller",
        "5",
        "--task",
        "7",
        "--no-plots",
        "--out",
        &out,
    ]);
    assert!(text.contains("arm testarm6 (6 joints, electric drives)"), "{text}");
    assert!(text.contains("pattern scale 1.000"), "{text}");
    // With noise and friction; the deterministic run gives 31 mm.
    let rms = value(&text, "rms position error: ").unwrap();
    assert!(rms > 0.0 && rms < 40.0, "{text}");
    assert!(value(&text, "rms orientation error |e_o|: ").is_some(), "{text}");
    let text = ok(&[
        "paper",
        "--robot",
        &arm,
        "--ee",
        "tool",
        "--tasks",
        "1,7",
        "--seeds",
        "1",
        "--no-plots",
        "--out",
        &out,
    ]);
    assert!(text.contains("| 7 figure 8 + orientation, slow |"), "{text}");
    let title = "# Task-space controllers on the emulated arm `testarm6` (electric drives)";
    assert!(text.contains(title), "{text}");
    let csv = std::fs::read_to_string(PathBuf::from(&out).join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 16, "{csv}");
}

#[test]
fn six_dof_arm_identify() {
    let arm = fixture("testarm6.urdf");
    let out = temp("t6-ident");
    let text = ok(&[
        "identify",
        "--robot",
        &arm,
        "--ee",
        "tool",
        "--quick",
        "--no-controllers",
        "--out",
        &out,
    ]);
    assert!(text.contains("Identifiable parameter combinations: ") && text.contains(" of 66 "));
    assert!(text.contains("| model | joint_1 |"), "{text}");
    let checks: Vec<&str> = text.lines().filter(|l| l.starts_with("- PASS ")).collect();
    assert_eq!(checks.len(), 6, "{text}");
    assert!(!text.contains("- FAIL "), "{text}");
    let md = std::fs::read_to_string(PathBuf::from(&out).join("identification.md")).unwrap();
    assert!(md.contains(&format!("`cargo xtask identify --robot {arm} --ee tool --seed 1`")));
    let virt = PathBuf::from(&out).join("identified/virtual.json");
    let name = std::fs::read_to_string(&virt).unwrap();
    assert!(name.contains("testarm6 identified: virtual, seed 1, key "), "{name}");
    // The quick protocol's key is not the standard one the experiments use: `--model
    // identified` identifies on the standard protocol first and replaces the files.
    let sim = [
        "sim",
        "--robot",
        &arm,
        "--ee",
        "tool",
        "--controller",
        "5",
        "--task",
        "3",
        "--model",
        "identified",
        "--max-time",
        "5",
        "--no-plots",
        "--out",
        &out,
    ];
    let text = ok(&sim);
    assert!(text.contains("no identified models with key "), "{text}");
    assert!(text.contains("model identified:virtual"), "{text}");
    // The star's window starts at once (the figure 8's only after its first period); the
    // deterministic run gives 5 mm.
    let rms = value(&text, "rms position error: ").unwrap();
    assert!(rms > 0.0 && rms < 10.0, "{text}");
    let again = ok(&sim);
    assert!(!again.contains("no identified models"), "the cache was not used: {again}");
}

#[test]
fn panda_identification_is_consistent() {
    let out = temp("panda-ident");
    let (urdf, ee) = (fixture("panda.urdf"), "panda_hand_tcp");
    let text = ok(&["identify", "--robot", &urdf, "--ee", ee, "--no-controllers", "--out", &out]);
    assert!(text.contains(" of 77 "), "{text}");
    assert!(text.contains("0 saturated ticks, 0 ticks in an end stop"), "{text}");
    for model in ["virtual", "log-Cholesky"] {
        let line = format!("- PASS {model}: M(q) positive definite at all 10000 postures");
        assert!(text.contains(&line), "{text}");
        let links = format!("- PASS {model}: every link ");
        assert!(text.contains(&links), "{text}");
        let held = format!("- PASS {model}: held-out relative RMS ");
        assert!(text.contains(&held), "{text}");
    }
}

fn fails(args: &[&str]) -> String {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!out.status.success(), "{args:?} succeeded");
    assert!(!err.contains("panicked"), "{err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{args:?}: {err}");
    assert!(lines[0].starts_with("error: "), "{err}");
    lines[0].to_string()
}

#[test]
fn bad_inputs() {
    let arm = fixture("testarm6.urdf");
    let sim = |extra: &[&str]| {
        let mut a = vec!["sim", "--controller", "5", "--task", "1", "--no-plots"];
        a.extend_from_slice(extra);
        fails(&a)
    };
    let text = std::fs::read_to_string(&arm).unwrap();
    let planar = PathBuf::from(temp("bad")).join("planar.urdf");
    std::fs::write(&planar, text.replacen("type=\"revolute\"", "type=\"planar\"", 1)).unwrap();
    let e = sim(&["--robot", planar.to_str().unwrap(), "--ee", "tool"]);
    assert!(e.contains("planar") && e.contains("joint_1"), "{e}");
    let e = sim(&["--robot", &fixture("panda.urdf"), "--ee", "panda_link5"]);
    assert!(e.contains("5 moving joints") && e.contains("6 or 7"), "{e}");
    let e = sim(&["--robot", &arm, "--ee", "tool", "--start", "0,0,200,0,0,0"]);
    assert!(e.contains("joint 3 (`joint_3`) at 200 deg is outside its limits"), "{e}");
    let e = sim(&["--robot", &arm, "--ee", "tool", "--start", "0,0,0,0,0,0"]);
    assert!(e.contains("task 1 (figure 8, slow) leaves what `testarm6` can reach"), "{e}");
    assert!(sim(&["--ee", "tool"]).contains("needs --robot"));
    let e = sim(&["--robot", &arm, "--ee", "tool", "--actuators", "steam"]);
    assert!(e.contains("reduced, hydraulic or electric"), "{e}");
    let e = fails(&["sweep", "--robot", &arm, "--ee", "tool"]);
    assert!(e.contains("--robot is taken by"), "{e}");
    let e = sim(&["--robot", &arm]);
    assert!(e.contains("--ee"), "{e}");
}
