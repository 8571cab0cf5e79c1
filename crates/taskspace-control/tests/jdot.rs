//! `Jdot` of [`rbd_dynamics::jacobian_dot`]: `Jdot qd` equals the dynamics' analytic bias
//! `data.ee_bias`, and `Jdot` equals the central difference of `J` along the motion, on the
//! built-in arm and on a chain with a prismatic joint and general axes.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]
mod common;

use common::*;
use nalgebra::SVector;
use proptest::prelude::*;
use rbd_dynamics::jacobian_dot::ee_jacobian_dot;
use rbd_dynamics::{state::compute_all, Data, JointSpec, Model, ModelSpec};
use spatial_algebra::JointType;

fn check<const N: usize>(
    model: &Model<f64, N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let mut data = Data::new();
    compute_all(model, &mut data, q, qd);
    let Jdot = ee_jacobian_dot(model, &data);
    let bias = Jdot * qd;
    prop_assert!(
        (bias - data.ee_bias).norm() <= 1e-12 * data.ee_bias.norm().max(1.0),
        "{bias} vs {}",
        data.ee_bias
    );
    let h = 1e-6;
    let J_at = |t: f64| {
        let mut d = Data::new();
        compute_all(model, &mut d, &(q + qd * t), qd);
        d.J
    };
    let fd = (J_at(h) - J_at(-h)) / (2.0 * h);
    prop_assert!((Jdot - fd).norm() <= 1e-7 * fd.norm().max(1.0), "{Jdot} vs {fd}");
    Ok(())
}

const EYE: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn joint(kind: JointType, axis: [f64; 3], parent: Option<usize>, xyz: [f64; 3]) -> JointSpec {
    JointSpec {
        kind,
        axis,
        parent,
        xyz,
        rot: EYE,
        mass: 1.0,
        com: [0.05, 0.0, 0.1],
        inertia_com: [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.015]],
        q_min: -3.0,
        q_max: 3.0,
        qd_max: 5.0,
        tau_max: 100.0,
        viscous: 0.0,
    }
}

/// Revolute z, prismatic along a general axis, revolute about a general axis.
fn mixed() -> Model<f64, 3> {
    let spec = ModelSpec {
        joints: [
            joint(JointType::Revolute, [0.0, 0.0, 1.0], None, [0.0, 0.0, 0.3]),
            joint(JointType::Prismatic, [1.0, 0.5, 0.0], Some(0), [0.1, 0.0, 0.2]),
            joint(JointType::Revolute, [0.3, -0.4, 0.8], Some(1), [0.0, 0.2, 0.1]),
        ],
        gravity: [0.0, 0.0, -9.81],
        ee_parent: 2,
        ee_xyz: [0.1, 0.05, 0.15],
        ee_rot: EYE,
    };
    Model::new(&spec).unwrap()
}

proptest! {
    #![proptest_config(prop_cfg(128))]

    #[test]
    fn jdot_of_the_builtin_arm(q in prop::array::uniform7(-3.0..3.0f64), qd in prop::array::uniform7(-2.0..2.0f64)) {
        check(&sarcos(), &V7::from(q), &V7::from(qd))?;
    }

    #[test]
    fn jdot_with_prismatic_and_general_axes(q in prop::array::uniform3(-2.0..2.0f64), qd in prop::array::uniform3(-2.0..2.0f64)) {
        check(&mixed(), &SVector::from(q), &SVector::from(qd))?;
    }
}

/// A hand case: one revolute joint about z, end effector at (l, 0, 0) at q = 0, turning at
/// rate w: J = [-l sin q, l cos q, 0; 0, 0, 1] (linear; angular), so at q = 0
/// Jdot = [-l w, 0, 0; 0, 0, 0].
#[test]
fn single_joint_by_hand() {
    let mut j = joint(JointType::Revolute, [0.0, 0.0, 1.0], None, [0.0, 0.0, 0.0]);
    j.com = [0.0; 3];
    let spec = ModelSpec {
        joints: [j],
        gravity: [0.0, 0.0, -9.81],
        ee_parent: 0,
        ee_xyz: [0.7, 0.0, 0.0],
        ee_rot: EYE,
    };
    let model = Model::<f64, 1>::new(&spec).unwrap();
    let mut data = Data::new();
    compute_all(&model, &mut data, &SVector::from([0.0]), &SVector::from([2.0]));
    let Jdot = ee_jacobian_dot(&model, &data);
    let expect = nalgebra::Vector6::new(-0.7 * 2.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    assert!((Jdot.column(0) - expect).norm() < 1e-15, "{Jdot}");
}
