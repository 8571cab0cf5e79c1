//! The built-in robots: valid models in f32 and f64, and the Sarcos-like default plant has
//! the documented masses, joint axes, directions of motion and limits.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::{SVector, Vector3};
use rbd_dynamics::robots::{by_name, sarcos, BUILTIN, SARCOS_MASTER_ARM};
use rbd_dynamics::{kinematics, rnea, Data, Model};

#[test]
fn every_builtin_model_is_valid_in_f32_and_f64() {
    for b in &BUILTIN {
        Model::<f64, 7>::new(b.spec).unwrap();
        Model::<f32, 7>::new(b.spec).unwrap();
    }
    assert_eq!(BUILTIN[0].name, "sarcos");
    assert_eq!(*by_name("sarcos").unwrap().spec, SARCOS_MASTER_ARM);
    assert!(by_name("panda").is_some() && by_name("iiwa").is_some() && by_name("ur5").is_none());
}

#[test]
fn sarcos_masses_are_the_documented_ones() {
    let m: Vec<f64> = SARCOS_MASTER_ARM.joints.iter().map(|j| j.mass).collect();
    let want = [2.5, 2.5, 0.0271 * 75.0 + 2.0, 1.5, 0.0162 * 75.0 + 1.0, 1.0, 0.0061 * 75.0];
    for (a, b) in m.iter().zip(want) {
        assert!((a - b).abs() < 1e-12, "{m:?}");
    }
    let total: f64 = m.iter().sum();
    assert!((total - 14.205).abs() < 1e-12, "total {total}");
    // Upper arm: COM of segment (57.72 % of 0.2817 m) and actuator (2 kg at the elbow).
    let z = (2.0325 * -0.5772 * 0.2817 + 2.0 * -0.2817) / 4.0325;
    assert!((SARCOS_MASTER_ARM.joints[2].com[2] - z).abs() < 1e-12);
    // Hand: I_xx = m (0.628 L)^2 about its COM.
    let ixx = 0.4575 * (0.628f64 * 0.0862).powi(2);
    assert!((SARCOS_MASTER_ARM.joints[6].inertia_com[0][0] - ixx).abs() < 1e-15);
}

fn world_axes(q: &SVector<f64, 7>) -> (Vec<Vector3<f64>>, Vector3<f64>) {
    let model = Model::<f64, 7>::new(&SARCOS_MASTER_ARM).unwrap();
    let mut d = Data::new();
    kinematics::forward_kinematics(&model, &mut d, q);
    let axes = (0..7).map(|i| d.oX_i[i].rot * model.joints()[i].axis().vector()).collect();
    (axes, d.oX_ee.trans)
}

#[test]
fn sarcos_joint_axes_are_the_documented_ones() {
    let (axes, ee) = world_axes(&SVector::zeros());
    let want = [
        [0.0, -1.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.0],
        [0.0, -1.0, 0.0],
    ];
    for (i, (a, w)) in axes.iter().zip(want).enumerate() {
        assert!((a - Vector3::from(w)).norm() < 1e-15, "joint {}: {a:?}", i + 1);
    }
    // Hanging straight down, the end effector at the third metacarpal head.
    let reach = sarcos::L_UPPER_ARM + sarcos::L_FOREARM + sarcos::L_HAND;
    assert!((ee - Vector3::new(0.0, 0.0, -reach)).norm() < 1e-15);
}

#[test]
fn sarcos_positive_angles_are_the_anatomical_directions() {
    let ee = |i: usize, q: f64| {
        let mut x = SVector::zeros();
        x[3] = 1.0; // elbow bent, so that rotations about the long axes move the hand
        x[i] += q;
        world_axes(&x).1
    };
    let bent = ee(3, 0.0);
    assert!(bent.x > 0.2, "elbow flexion brings the forearm forward: {bent:?}");
    assert!(ee(0, 0.3).x > bent.x, "shoulder flexion: forward");
    assert!(ee(1, 0.3).y < bent.y, "abduction of the right arm: outwards (-y)");
    assert!(ee(2, 0.3).y > bent.y, "internal rotation: the forearm swings towards the body");
    assert!(ee(3, 0.3).z > bent.z, "elbow flexion raises the hand");
}

#[test]
fn sarcos_limits_and_gravity_load() {
    let s = &SARCOS_MASTER_ARM;
    for j in &s.joints {
        assert!(
            j.q_min < j.q_max
                && j.q_min >= -std::f64::consts::PI
                && j.q_max <= std::f64::consts::PI
        );
    }
    assert!(s.joints[3].q_min == 0.0 && (s.joints[3].q_max - 150f64.to_radians()).abs() < 1e-15);
    // Arm straight out in front (shoulder flexed 90 degrees): the largest static load.
    let model = Model::<f64, 7>::new(s).unwrap();
    let mut d = Data::new();
    let mut q = SVector::zeros();
    q[0] = std::f64::consts::FRAC_PI_2;
    let g = *rnea::gravity(&model, &mut d, &q);
    // Sum of mass x distance from the shoulder over the documented parts: 3.2933 kg m.
    assert!((g[0] - 32.307).abs() < 0.01, "shoulder gravity torque {}", g[0]);
    for i in 0..7 {
        assert!(
            g[i].abs() < 0.5 * s.joints[i].tau_max,
            "joint {i}: {} vs {}",
            g[i],
            s.joints[i].tau_max
        );
    }
}
