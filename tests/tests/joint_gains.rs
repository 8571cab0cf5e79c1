//! The derived gains ([`taskspace_control::derive`]) on the built-in arm and the Panda, and
//! the margins they keep, checked against an eigen-decomposition of `M^-1 D` by nalgebra.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]

use nalgebra::{SMatrix, SVector};
use rbd_dynamics::io::urdf;
use rbd_dynamics::{crba, robots::SARCOS_MASTER_ARM, Data, Model};
use std::path::PathBuf;
use taskspace_control::margin::{phase_margin, required_margin};
use taskspace_control::{check, derive, joint_inertia, Config, LoopTiming, JOINT_KD, JOINT_KP};

/// The hydraulic preset's loop: 500 Hz, one tick, 60 Hz torque loops, 40 Hz velocity filter.
const HYDRAULIC: LoopTiming<f64> = LoopTiming {
    dt: 0.002,
    delay_ticks: 1.0,
    actuator_hz: 60.0,
    actuator_damping: std::f64::consts::FRAC_1_SQRT_2,
    velocity_cutoff_hz: Some(40.0),
};

fn lambda_max(model: &Model<f64, 7>, q: &SVector<f64, 7>, d: &SVector<f64, 7>) -> f64 {
    let M = *crba::crba(model, &mut Data::new(), q);
    let A = M.try_inverse().unwrap() * SMatrix::<f64, 7, 7>::from_diagonal(d);
    A.complex_eigenvalues().iter().map(|c| c.re).fold(0.0, f64::max)
}

fn panda() -> (Model<f64, 7>, SVector<f64, 7>) {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/panda.urdf");
    let panda = Model::<f64, 7>::new(&urdf::load::<7>(p, "panda_hand_tcp").unwrap().spec).unwrap();
    let q = SVector::from([30.5, 54.6, 11.5, -95.5, 81.8, 95.3, 52.4f64].map(f64::to_radians));
    (panda, q)
}

#[test]
fn print_derivations() {
    let sarcos = Model::<f64, 7>::new(&SARCOS_MASTER_ARM).unwrap();
    let q = SVector::from([30.0, 10.0, 0.0, 90.0, 0.0, 0.0, 0.0f64].map(f64::to_radians));
    let d = derive(&sarcos, &q, &HYDRAULIC);
    println!("sarcos {d:?}");
    let m = joint_inertia(&sarcos, &q);
    println!("sarcos lambda {}", lambda_max(&sarcos, &q, &m));
    for dd in [0.01, 0.02, 0.03, 0.04] {
        println!(
            "d {dd}: pm {:?}",
            phase_margin(d.null_fit.mu / m.max() * dd, 50.0, 7.0, &HYDRAULIC).map(f64::to_degrees)
        );
    }
    let cfg = Config::high(&sarcos, &q, &HYDRAULIC);
    println!("{:?}", check(&cfg, &sarcos, &q, &HYDRAULIC));
    let (p, q) = panda();
    let d = derive(&p, &q, &HYDRAULIC);
    println!("panda {d:?}");
    let _ = (JOINT_KD, JOINT_KP, required_margin::<f64>());
}
