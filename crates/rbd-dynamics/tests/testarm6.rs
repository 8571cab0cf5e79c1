//! The 6-DOF test arm `tests/fixtures/testarm6.urdf` is what its header says: 6 moving
//! joints, 11.8 kg moving, 1.38 m from the floor to the tool point at q = 0 (0.98 m from the
//! shoulder pitch axis), static torques of 37.1 N m and 10.4 N m at joints 2 and 3 with the
//! arm stretched horizontally, effort limits of those joints about three times those
//! torques.
#![cfg(feature = "std")]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::SVector;
use rbd_dynamics::io::urdf;
use rbd_dynamics::{kinematics, rnea, Data, Model};
use std::path::PathBuf;

#[test]
fn testarm6_matches_its_header() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/testarm6.urdf");
    let robot = urdf::load::<6>(path, "tool").unwrap();
    assert_eq!(robot.name, "testarm6");
    let mass: f64 = robot.spec.joints.iter().map(|j| j.mass).sum();
    assert!((mass - 11.8).abs() < 1e-12, "{mass}");
    let model = Model::<f64, 6>::new(&robot.spec).unwrap();
    let mut d = Data::<f64, 6>::new();
    kinematics::forward_kinematics(&model, &mut d, &SVector::zeros());
    let p = d.oX_ee.trans;
    assert!(p.x.abs() < 1e-12 && p.y.abs() < 1e-12 && (p.z - 1.38).abs() < 1e-12, "{p}");
    let horizontal = SVector::<f64, 6>::from_column_slice(&[
        0.0,
        std::f64::consts::FRAC_PI_2,
        0.0,
        0.0,
        0.0,
        0.0,
    ]);
    let g = rnea::gravity(&model, &mut d, &horizontal);
    assert!((g[1].abs() - 37.1).abs() < 0.05, "joint 2: {}", g[1]);
    assert!((g[2].abs() - 10.4).abs() < 0.05, "joint 3: {}", g[2]);
    for (i, ratio) in [
        (1, robot.spec.joints[1].tau_max / g[1].abs()),
        (2, robot.spec.joints[2].tau_max / g[2].abs()),
    ] {
        assert!((3.0..=3.5).contains(&ratio), "joint {}: effort / static torque {ratio}", i + 1);
    }
}
