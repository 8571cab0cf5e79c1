//! The committed generated files of `rbd-dynamics` (the `const` models `robots/{panda,iiwa}.rs`
//! and the specialised code `generated/*.rs`) are up to date with their generator, byte for
//! byte, and the `codegen-model` command line round-trips.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::PathBuf;
use taskspace_codegen::model::{const_name_for, is_const_name};
use taskspace_codegen::request::Request;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn args(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

const PANDA_ARGS: &str = "--urdf tests/fixtures/panda.urdf --ee panda_hand_tcp --name PANDA \
    --crate crate --out crates/rbd-dynamics/src/robots/panda.rs";
const IIWA_ARGS: &str =
    "--urdf tests/fixtures/iiwa_pybullet.urdf --ee lbr_iiwa_link_7 --name IIWA \
    --crate crate --out crates/rbd-dynamics/src/robots/iiwa.rs";

fn assert_fresh(flags: &str) {
    let request = Request::from_args(&args(flags)).unwrap();
    let generated = request.generate(&root()).unwrap();
    let out = request.out.as_ref().unwrap();
    let in_tree = std::fs::read_to_string(root().join(out)).unwrap();
    assert!(generated == in_tree, "{out} is stale: regenerate it with\n    {}", request.command());
    assert!(in_tree.contains(&request.command()), "the header quotes the command");
}

#[test]
fn generated_panda_is_up_to_date() {
    assert_fresh(PANDA_ARGS);
}

#[test]
fn generated_iiwa_is_up_to_date() {
    assert_fresh(IIWA_ARGS);
}

#[test]
fn command_line_round_trips() {
    let r = Request::from_args(&args(
        "--out x.rs --lock panda_finger_joint1=0.02 --ee panda_hand_tcp --urdf a.urdf",
    ))
    .unwrap();
    assert_eq!(r.locked, vec![("panda_finger_joint1".to_string(), 0.02)]);
    assert_eq!(
        r.command(),
        "cargo xtask codegen-model --urdf a.urdf --ee panda_hand_tcp \
         --lock panda_finger_joint1=0.02 --out x.rs"
    );
    let flags: Vec<String> = r.command().split_whitespace().skip(3).map(String::from).collect();
    assert_eq!(Request::from_args(&flags).unwrap(), r);
}

#[test]
fn bad_command_lines_are_refused() {
    for bad in
        ["--urdf a.urdf", "--ee x", "--urdf a --ee b --name panda", "--urdf a --ee b --bogus 1"]
    {
        assert!(Request::from_args(&args(bad)).is_err(), "{bad}");
    }
    assert!(Request::from_args(&args("--urdf a --ee b --lock j=abc")).is_err());
    assert!(Request::from_args(&args("--urdf a --ee")).is_err());
}

#[test]
fn const_names() {
    assert!(is_const_name("PANDA") && is_const_name("LBR_IIWA_7"));
    assert!(!is_const_name("Panda") && !is_const_name("7DOF") && !is_const_name(""));
    assert_eq!(const_name_for("lbr_iiwa"), "LBR_IIWA");
    assert_eq!(const_name_for("7-dof arm"), "_7_DOF_ARM");
    assert!(is_const_name(&const_name_for("")));
}

#[test]
fn default_name_and_external_crate_path() {
    let flags = "--urdf tests/fixtures/iiwa_pybullet.urdf --ee lbr_iiwa_link_3";
    let src = Request::from_args(&args(flags)).unwrap().generate(&root()).unwrap();
    assert!(src.contains("pub const LBR_IIWA: ModelSpec<3> = ModelSpec {"));
    assert!(src.contains("pub const LBR_IIWA_JOINT_NAMES: [&str; 3] = ["));
    assert!(src.contains("use rbd_dynamics::{JointSpec, ModelSpec};"));
}

const GENERATED: [&str; 3] = [
    "--builtin sarcos --dynamics --name SARCOS_MASTER_ARM --crate crate \
     --out crates/rbd-dynamics/src/generated/sarcos.rs",
    "--builtin panda --dynamics --name PANDA --crate crate \
     --out crates/rbd-dynamics/src/generated/panda.rs",
    "--builtin iiwa --dynamics --name IIWA --crate crate \
     --out crates/rbd-dynamics/src/generated/iiwa.rs",
];

#[test]
fn generated_dynamics_are_up_to_date() {
    for flags in GENERATED {
        assert_fresh(flags);
    }
}

#[test]
fn builtin_needs_dynamics_and_excludes_urdf() {
    assert!(Request::from_args(&args("--builtin sarcos")).is_err());
    assert!(Request::from_args(&args("--builtin nope --dynamics")).is_err());
    assert!(Request::from_args(&args("--builtin sarcos --dynamics --urdf a.urdf")).is_err());
    let r = Request::from_args(&args("--dynamics --builtin panda --name PANDA")).unwrap();
    assert_eq!(r.command(), "cargo xtask codegen-model --builtin panda --dynamics --name PANDA");
}
