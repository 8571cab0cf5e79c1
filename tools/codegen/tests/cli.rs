//! `codegen-model` (what `cargo xtask codegen-model` runs) on bad input: bad flags, missing
//! files and malformed, truncated or inconsistent URDFs each give exit status 2 and exactly one
//! error line on standard error naming the problem, never a panic or a backtrace.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::PathBuf;
use std::process::Command;

fn panda() -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/panda.urdf");
    std::fs::read_to_string(p).unwrap()
}

/// Writes `text` to a fresh temporary file named after `tag`.
fn temp(tag: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("codegen-model-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(format!("{tag}.urdf"));
    std::fs::write(&p, text).unwrap();
    p
}

/// Runs `codegen-model` with `args`; asserts the failure shape and returns the error line.
fn fails(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_codegen-model"))
        .args(args)
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked") && !err.contains("backtrace"), "{args:?}: {err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{args:?}: one error line, got {err:?}");
    assert!(lines[0].starts_with("error: "), "{err}");
    assert!(out.stdout.is_empty(), "nothing on stdout");
    lines[0].to_string()
}

fn codegen(urdf: &std::path::Path, ee: &str) -> String {
    fails(&["--urdf", urdf.to_str().unwrap(), "--ee", ee])
}

#[test]
fn bad_flags_and_missing_files() {
    assert!(fails(&[]).contains("required"));
    assert!(fails(&["codegen"]).contains("unknown flag `codegen`"));
    assert!(fails(&["--bogus"]).contains("unknown flag `--bogus`"));
    assert!(fails(&["--urdf"]).contains("`--urdf` needs a value"));
    assert!(fails(&["--urdf", "x.urdf"]).contains("required"));
    let e = fails(&["--urdf", "/nonexistent/arm.urdf", "--ee", "hand"]);
    assert!(e.contains("file not found") && e.contains("/nonexistent/arm.urdf"), "{e}");
    let p = temp("good", &panda());
    let e = fails(&["--urdf", p.to_str().unwrap(), "--ee", "x", "--name", "lower"]);
    assert!(e.contains("--name lower"), "{e}");
    let e = fails(&["--urdf", p.to_str().unwrap(), "--ee", "x", "--lock", "j=abc"]);
    assert!(e.contains("not a number"), "{e}");
}

#[test]
fn malformed_and_inconsistent_urdfs() {
    let text = panda();
    let ee = "panda_hand_tcp";
    // Truncated in the middle of the document.
    let e = codegen(&temp("truncated", &text[..text.len() / 2]), ee);
    assert!(e.contains("URDF"), "{e}");
    // Not XML at all.
    assert!(codegen(&temp("garbage", "{ not xml"), ee).contains("URDF"));
    // The end-effector frame does not exist.
    let e = codegen(&temp("good2", &text), "no_such_link");
    assert!(e.contains("end-effector frame `no_such_link` not found"), "{e}");
    // Zero and negative masses of the first moving body.
    let zero = text.replacen("<mass value=\"4.970684\"/>", "<mass value=\"0\"/>", 1);
    assert_ne!(zero, text);
    let e = codegen(&temp("zero_mass", &zero), ee);
    assert!(e.contains("mass"), "{e}");
    let neg = text.replacen("<mass value=\"4.970684\"/>", "<mass value=\"-1\"/>", 1);
    assert!(codegen(&temp("neg_mass", &neg), ee).contains("mass -1"));
    // A NaN number.
    let nan = text.replacen("<mass value=\"4.970684\"/>", "<mass value=\"NaN\"/>", 1);
    let e = codegen(&temp("nan", &nan), ee);
    assert!(e.contains("non-finite") || e.contains("NaN"), "{e}");
    // An unknown joint type.
    let kind = text.replacen("type=\"revolute\"", "type=\"helical\"", 1);
    let e = codegen(&temp("kind", &kind), ee);
    assert!(e.contains("helical") || e.contains("type"), "{e}");
    // A non-physical inertia (negative principal moment) of the first moving body.
    let body = text.find("<mass value=\"4.970684\"/>").unwrap();
    let i = body + text[body..].find("ixx=\"").unwrap() + 5;
    let bad = format!("{}-{}", &text[..i], &text[i..]);
    let e = codegen(&temp("inertia", &bad), ee);
    assert!(e.contains("inertia"), "{e}");
}
