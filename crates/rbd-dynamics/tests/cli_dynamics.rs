//! `rbd-model dynamics` (what `cargo xtask dynamics` runs), through the built binary:
//! - on the Panda URDF (`panda_hand_tcp`) and the iiwa model JSON (and the other file of each
//!   arm) it reproduces every field of the Pinocchio fixtures within 1e-10, per entry
//!   `|x - ref| <= 1e-10 max(1, |ref|)`;
//! - for chains of 1 to 6 joints (the iiwa's first joints, and `testarm6.urdf`) its output is self-consistent:
//!   `M a + nle = tau`, `M qdd + nle = tau_rand`, `J v = ee_vel_lwa`;
//! - bad flags, files and states, or a missing subcommand, give exit status 2 and one line
//!   `error: ...` naming the problem.
#![cfg(feature = "std")]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures").join(name)
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rbd-model-dynamics-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rbd-model"))
        .arg("dynamics")
        .args(args)
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap()
}

/// Runs the command on `model` and `states`; returns the output's states.
fn dynamics(model: &Path, ee: Option<&str>, states: &Path, tag: &str) -> Vec<Value> {
    let out = temp(&format!("{tag}.json"));
    let (m, s, o) = (model.to_str().unwrap(), states.to_str().unwrap(), out.to_str().unwrap());
    let mut args = vec!["--model", m, "--states", s, "--out", o];
    if let Some(ee) = ee {
        args.extend(["--ee", ee]);
    }
    let r = run(&args);
    assert!(r.status.success(), "{args:?}: {}", String::from_utf8_lossy(&r.stderr));
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    v["states"].as_array().unwrap().clone()
}

/// All numbers of a JSON value (nested lists flattened, row-major).
fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Number(n) => vec![n.as_f64().unwrap()],
        Value::Array(xs) => xs.iter().flat_map(numbers).collect(),
        other => panic!("not a number or list: {other}"),
    }
}

const FIELDS: [&str; 12] = [
    "tau",
    "nle",
    "g",
    "M",
    "qdd",
    "ee_translation",
    "ee_rotation",
    "ee_quat_wxyz",
    "J_ee_lwa",
    "ee_vel_lwa",
    "ee_acc_bias_lwa",
    "ee_acc_bias_spatial_lwa",
];

fn matches_fixture(model: &str, ee: Option<&str>, fixture_name: &str) {
    let reference: Value =
        serde_json::from_str(&std::fs::read_to_string(fixture(fixture_name)).unwrap()).unwrap();
    let reference = reference["states"].as_array().unwrap();
    let ours = dynamics(&fixture(model), ee, &fixture(fixture_name), model);
    assert_eq!(ours.len(), reference.len());
    assert_eq!(ours.len(), 10);
    let mut worst = 0.0_f64;
    for (k, (o, r)) in ours.iter().zip(reference).enumerate() {
        for field in FIELDS {
            let (x, want) = (numbers(&o[field]), numbers(&r[field]));
            assert_eq!(x.len(), want.len(), "{model} state {k} {field}");
            for (i, (a, b)) in x.iter().zip(&want).enumerate() {
                let e = (a - b).abs() / b.abs().max(1.0);
                worst = worst.max(e);
                assert!(e <= 1e-10, "{model} state {k} {field}[{i}]: {a} vs {b} ({e:e})");
            }
        }
    }
    println!("{model}: worst relative error {worst:.2e}");
}

#[test]
fn panda_urdf_and_json_match_pinocchio() {
    matches_fixture("panda.urdf", Some("panda_hand_tcp"), "panda_public.json");
    matches_fixture("panda_public.json", None, "panda_public.json");
}

#[test]
fn iiwa_json_and_urdf_match_pinocchio() {
    matches_fixture("iiwa_public.json", None, "iiwa_public.json");
    matches_fixture("iiwa_public.json", Some("lbr_iiwa_link_7"), "iiwa_public.json");
    matches_fixture("iiwa_pybullet.urdf", Some("lbr_iiwa_link_7"), "iiwa_public.json");
}

/// The iiwa fixture cut to its first `n` joints (end effector on joint `n - 1`) and its
/// states cut to `n` entries.
fn truncated_iiwa(n: usize) -> (PathBuf, PathBuf) {
    let mut v: Value =
        serde_json::from_str(&std::fs::read_to_string(fixture("iiwa_public.json")).unwrap())
            .unwrap();
    let model = &mut v["model"];
    model["nq"] = n.into();
    model["nv"] = n.into();
    model["joints"].as_array_mut().unwrap().truncate(n);
    model["ee_frame"]["parent_joint"] = (n - 1).into();
    let cut = |x: &mut Value| x.as_array_mut().unwrap().truncate(n);
    for s in v["states"].as_array_mut().unwrap() {
        for f in ["q", "v", "a", "tau_rand"] {
            cut(&mut s[f]);
        }
    }
    let path = temp(&format!("iiwa{n}.json"));
    std::fs::write(&path, v.to_string()).unwrap();
    (path.clone(), path)
}

fn matvec(m: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..m.len() / n).map(|r| (0..n).map(|c| m[r * n + c] * x[c]).sum()).collect()
}

/// `M a + nle = tau`, `M qdd + nle = tau_rand` and `J v = ee_vel_lwa` for every state.
fn self_consistent(out: &[Value], n: usize) {
    assert_eq!(out.len(), 10);
    for s in out {
        let get = |f: &str| numbers(&s[f]);
        let (m, nle) = (get("M"), get("nle"));
        assert_eq!((m.len(), get("J_ee_lwa").len()), (n * n, 6 * n));
        for (lhs, rhs) in [("a", "tau"), ("qdd", "tau_rand")] {
            let ma = matvec(&m, &get(lhs));
            for i in 0..n {
                let e = (ma[i] + nle[i] - get(rhs)[i]).abs();
                assert!(e < 1e-9 * get(rhs)[i].abs().max(1.0), "n={n} {lhs}: {e}");
            }
        }
        let jv = matvec(&get("J_ee_lwa"), &get("v"));
        for (a, b) in jv.iter().zip(get("ee_vel_lwa")) {
            assert!((a - b).abs() < 1e-12);
        }
    }
}

#[test]
fn every_dof_from_1_to_6_is_self_consistent() {
    for n in 1..=6 {
        let (model, states) = truncated_iiwa(n);
        self_consistent(&dynamics(&model, None, &states, &format!("out{n}")), n);
    }
    // The project's 6-DOF test arm, from its URDF.
    let (_, states) = truncated_iiwa(6);
    let arm = fixture("testarm6.urdf");
    self_consistent(&dynamics(&arm, Some("tool"), &states, "testarm6"), 6);
}

/// Asserts the failure shape (status 2, one `error:` line, nothing on stdout, no panic) and
/// returns the line.
fn fails(args: &[&str]) -> String {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked") && !err.contains("backtrace"), "{args:?}: {err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{args:?}: one error line, got {err:?}");
    assert!(lines[0].starts_with("error: "), "{err}");
    assert!(out.stdout.is_empty(), "nothing on stdout");
    lines[0].to_string()
}

#[test]
fn bad_flags_files_and_states() {
    let urdf = fixture("panda.urdf");
    let json = fixture("panda_public.json");
    let (urdf, json) = (urdf.to_str().unwrap(), json.to_str().unwrap());
    let out = temp("bad.json");
    let out = out.to_str().unwrap();
    assert!(fails(&["--bogus"]).contains("unknown flag `--bogus`"));
    assert!(fails(&["--model"]).contains("`--model` needs a value"));
    assert!(fails(&["--model", json]).contains("required"));
    let e = fails(&["--model", urdf, "--states", json, "--out", out]);
    assert!(e.contains("--ee FRAME"), "{e}");
    let e = fails(&["--model", json, "--ee", "hand", "--states", json, "--out", out]);
    assert!(e.contains("`hand`") && e.contains("`panda_hand_tcp`"), "{e}");
    let e = fails(&["--model", urdf, "--ee", "nope", "--states", json, "--out", out]);
    assert!(e.contains("`nope` not found"), "{e}");
    let e =
        fails(&["--model", "/nonexistent/arm.urdf", "--ee", "x", "--states", json, "--out", out]);
    assert!(e.contains("file not found") && e.contains("/nonexistent/arm.urdf"), "{e}");
    let e = fails(&["--model", json, "--states", "/nonexistent/s.json", "--out", out]);
    assert!(e.contains("file not found"), "{e}");
    let e = fails(&["--model", json, "--states", json, "--out", "/nonexistent/dir/o.json"]);
    assert!(e.contains("/nonexistent/dir/o.json"), "{e}");

    let write = |name: &str, text: &str| {
        let p = temp(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let z7 = "[0, 0, 0, 0, 0, 0, 0]";
    let state = |q: &str| format!(r#"{{"q": {q}, "v": {z7}, "a": {z7}, "tau_rand": {z7}}}"#);
    let short = write("short.json", &format!(r#"{{"states": [{}, {}]}}"#, state(z7), state("[0]")));
    let e = fails(&["--model", json, "--states", &short, "--out", out]);
    assert!(e.contains("state 1") && e.contains("`q` has 1 entries, expected 7"), "{e}");
    let missing = write("missing.json", &format!(r#"{{"states": [{{"q": {z7}}}]}}"#));
    let e = fails(&["--model", json, "--states", &missing, "--out", out]);
    assert!(e.contains("missing field"), "{e}");
    let nan =
        write("nan.json", &format!(r#"{{"states": [{}]}}"#, state("[NaN, 0, 0, 0, 0, 0, 0]")));
    assert!(fails(&["--model", json, "--states", &nan, "--out", out]).contains("nan.json"));
    let fast = format!(
        r#"{{"q": {z7}, "v": [1e200, 1e200, 0, 0, 0, 0, 0], "a": {z7}, "tau_rand": {z7}}}"#
    );
    let huge = write("huge.json", &format!(r#"{{"states": [{fast}]}}"#));
    let e = fails(&["--model", json, "--states", &huge, "--out", out]);
    assert!(e.contains("state 0: a result is not finite"), "{e}");
    let garbage = write("garbage.txt", "hello");
    let e = fails(&["--model", &garbage, "--states", json, "--out", out]);
    assert!(e.contains("neither a URDF"), "{e}");
    let truncated = write("truncated.json", r#"{"states": [{"q": [0,"#);
    assert!(fails(&["--model", json, "--states", &truncated, "--out", out]).contains("EOF"));

    // Eight joints: the iiwa with its last joint repeated.
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
    let joints = v["model"]["joints"].as_array_mut().unwrap();
    let mut extra = joints[6].clone();
    extra["parent"] = 6.into();
    extra["name"] = "extra".into();
    joints.push(extra);
    v["model"]["nq"] = 8.into();
    v["model"]["nv"] = 8.into();
    let eight = write("eight.json", &v.to_string());
    let e = fails(&["--model", &eight, "--states", json, "--out", out]);
    assert!(e.contains("8 moving joints") && e.contains("1 to 7"), "{e}");
}

#[test]
fn a_missing_or_unknown_subcommand_names_the_one_there_is() {
    // The code generator is `taskspace-codegen`'s `codegen-model`, not a subcommand here.
    for args in [&[][..], &["codegen"][..]] {
        let out = Command::new(env!("CARGO_BIN_EXE_rbd-model")).args(args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr).to_string();
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim(), "error: expected the subcommand `dynamics` (see --help)");
    }
}
