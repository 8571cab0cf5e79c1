//! The joint gains of controllers 1-2 on arms of different coupling: the built-in arm's
//! `lambda_max(M^-1 D)` (3.5) is below `JOINT_COUPLING_MAX`, so its gains are `100 D` and
//! `20 D` exactly; the Panda's (19 at its automatic start posture) is not, and its scaled `D`
//! brings the eigenvalue down to the limit.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]

use nalgebra::{SMatrix, SVector};
use rbd_dynamics::io::urdf;
use rbd_dynamics::{crba, robots::SARCOS_MASTER_ARM, Data, Model};
use std::path::PathBuf;
use taskspace_control::{joint_inertia, JointGains, JOINT_COUPLING_MAX, JOINT_KD, JOINT_KP};

fn lambda_max(model: &Model<f64, 7>, q: &SVector<f64, 7>, d: &SVector<f64, 7>) -> f64 {
    let M = *crba::crba(model, &mut Data::new(), q);
    let A = M.try_inverse().unwrap() * SMatrix::<f64, 7, 7>::from_diagonal(d);
    A.complex_eigenvalues().iter().map(|c| c.re).fold(0.0, f64::max)
}

#[test]
fn built_in_arm_unchanged_panda_scaled() {
    let sarcos = Model::<f64, 7>::new(&SARCOS_MASTER_ARM).unwrap();
    let q = SVector::from([30.0, 10.0, 0.0, 90.0, 0.0, 0.0, 0.0f64].map(f64::to_radians));
    let m = joint_inertia(&sarcos, &q);
    assert!(lambda_max(&sarcos, &q, &m) < JOINT_COUPLING_MAX);
    let g = JointGains::from_model(&sarcos, &q);
    assert_eq!(g.kqp, m * JOINT_KP);
    assert_eq!(g.kqd, m * JOINT_KD);

    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/panda.urdf");
    let panda = Model::<f64, 7>::new(&urdf::load::<7>(p, "panda_hand_tcp").unwrap().spec).unwrap();
    let q = SVector::from([30.5, 54.6, 11.5, -95.5, 81.8, 95.3, 52.4f64].map(f64::to_radians));
    let m = joint_inertia(&panda, &q);
    let before = lambda_max(&panda, &q, &m);
    assert!(before > 10.0, "{before}");
    let g = JointGains::from_model(&panda, &q);
    let after = lambda_max(&panda, &q, &(g.kqd / JOINT_KD));
    assert!((after - JOINT_COUPLING_MAX).abs() < 1e-6, "{after}");
}
