//! The random-arm generator (`taskspace_sim::arm::random`): the same seed gives the same
//! URDF bytes, different seeds differ; every arm of the property test (`random_arms.rs`)
//! loads through `--robot`'s loader, gets an automatic start posture from which tasks 1
//! and 7 fit, has a positive-definite `M` there, and torque limits above its static gravity
//! torques there; the distal inertias reach down to the 1e-4 kg m^2 class; `write_random_arm`
//! gives the binary (`--robot PATH --ee EE`) an arm in one line.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]

use rbd_dynamics::io::DynDescription;
use rbd_dynamics::{crba, rnea, Data};
use taskspace_sim::arm::ready::ready;
use taskspace_sim::arm::setup::Drives;
use taskspace_sim::arm::{file, random};

/// The arms of the property test: seeds 1-32, odd ones 7 DOF, even ones 6.
fn arms() -> Vec<(u64, usize)> {
    (1..=32).map(|s| (s, if s % 2 == 1 { 7 } else { 6 })).collect()
}

#[test]
fn same_seed_same_bytes_different_seeds_differ() {
    let a = random::random_arm_urdf(5, 7).unwrap();
    assert_eq!(a, random::random_arm_urdf(5, 7).unwrap());
    assert_ne!(a, random::random_arm_urdf(6, 7).unwrap());
    assert_ne!(a, random::random_arm_urdf(5, 6).unwrap());
    assert!(random::random_arm_urdf(5, 5).unwrap_err().contains("6 or 7"));
    let dir = std::env::temp_dir().join(format!("random-arm-gen-{}", std::process::id()));
    let (path, ee) = random::write_random_arm(&dir, 5, 7).unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), a);
    assert_eq!(ee, random::EE_LINK);
}

fn check<const N: usize>(desc: &DynDescription, label: &str) -> f64 {
    let robot = desc.to_fixed::<N>().unwrap();
    let r = ready(robot, None, Drives::Reduced, &[1, 7], true, true)
        .unwrap_or_else(|e| panic!("{label}: {e}"));
    let (model, q0) = (&r.own.model, &r.own.q0);
    let mut d = Data::new();
    let M = *crba::crba(model, &mut d, q0);
    assert!(M.cholesky().is_some(), "{label}: M not positive definite at the start posture");
    let g = *rnea::gravity(model, &mut d, q0);
    for i in 0..N {
        assert!(
            model.tau_max()[i] > g[i].abs(),
            "{label} joint {}: {} <= {}",
            i + 1,
            model.tau_max()[i],
            g[i]
        );
    }
    // The smallest principal moment of inertia of any body.
    desc.joints
        .iter()
        .map(|j| {
            let I = nalgebra::Matrix3::from_fn(|a, b| j.inertia_com[a][b]);
            I.symmetric_eigenvalues().min()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn every_arm_loads_starts_and_holds_itself() {
    let dir = std::env::temp_dir().join(format!("random-arm-gen-all-{}", std::process::id()));
    let mut smallest = f64::INFINITY;
    for (seed, dof) in arms() {
        let (path, ee) = random::write_random_arm(&dir, seed, dof).unwrap();
        let desc = file::load_robot(&path, Some(ee)).unwrap();
        assert_eq!(desc.joints.len(), dof);
        let label = format!("seed {seed} ({dof} DOF)");
        let least = match dof {
            6 => check::<6>(&desc, &label),
            _ => check::<7>(&desc, &label),
        };
        smallest = smallest.min(least);
    }
    println!("smallest principal moment of inertia: {smallest:.2e} kg m^2");
    assert!(smallest < 2e-4, "{smallest}");
}

#[test]
fn the_cli_runs_a_random_arm() {
    let dir = std::env::temp_dir().join(format!("random-arm-gen-cli-{}", std::process::id()));
    let (path, ee) = random::write_random_arm(&dir, 3, 7).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_taskspace-sim"))
        .args(["sim", "--robot", path.to_str().unwrap(), "--ee", ee, "--controller", "3"])
        .args(["--task", "1", "--model", "true", "--noiseless", "--no-friction", "--no-plots"])
        .args(["--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}{text}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("arm random7_3 (7 joints, electric drives)"), "{text}");
    assert!(text.contains("rms position error: ") && !text.contains("diverged"), "{text}");
}
