//! m = 6 on a 6-DOF arm (`tests/fixtures/testarm6.urdf`): there is no null space. Every
//! controller runs (no fault, no damping at these postures), the null-space terms vanish (the
//! torque does not change when every null-space parameter does), and the controllers that
//! track the task acceleration do so exactly; controller 5's leak
//! `J M^-1 (I - J+ J) xi_2` vanishes with the projector, so it joins them.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]

use nalgebra::{SVector, Vector3, Vector6};
use rbd_dynamics::io::urdf;
use rbd_dynamics::{aba, jacobian, kinematics, Data, Model};
use std::path::PathBuf;
use taskspace_control::{
    Config, ControllerKind, Desired, LoopTiming, Quat, Status, TaskController, TickInput,
};

type V6 = SVector<f64, 6>;

fn arm() -> Model<f64, 6> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/testarm6.urdf");
    Model::new(&urdf::load::<6>(p, "tool").unwrap().spec).unwrap()
}

/// Deterministic postures away from the elbow and wrist singularities, and velocities.
fn states() -> Vec<(V6, V6)> {
    (0..12)
        .map(|k| {
            let s = k as f64;
            let q = V6::from_column_slice(&[
                0.3 * (1.3 * s).sin(),
                0.5 + 0.2 * (0.7 * s).cos(),
                1.1 + 0.3 * (0.9 * s).sin(),
                0.4 * (1.1 * s).cos(),
                0.9 + 0.3 * (0.5 * s).sin(),
                0.5 * (0.3 * s).cos(),
            ]);
            let qd = V6::from_fn(|i, _| 0.3 * ((i as f64 + 1.0) * 0.8 + s).sin());
            (q, qd)
        })
        .collect()
}

fn desired(model: &Model<f64, 6>, q: &V6) -> Desired<f64> {
    let mut d = Data::new();
    kinematics::forward_kinematics(model, &mut d, q);
    let quat = Quat::from_axis_angle(&Vector3::new(0.3, -0.5, 1.0), 0.05)
        * Quat::from_rotation_matrix(&d.oX_ee.rot);
    Desired {
        p: d.oX_ee.trans + Vector3::new(0.01, -0.02, 0.015),
        p_dot: Vector3::new(0.05, 0.02, -0.03),
        p_ddot: Vector3::new(0.1, -0.2, 0.05),
        quat,
        w: Vector3::new(0.02, 0.05, -0.01),
        w_dot: Vector3::new(0.1, 0.0, -0.1),
    }
}

/// One tick from a freshly engaged controller.
fn tick(
    kind: ControllerKind,
    cfg: Config<f64, 6>,
    model: &Model<f64, 6>,
    q: &V6,
    qd: &V6,
) -> (V6, Status, V6) {
    let mut c = TaskController::<f64, 6, 6>::new(kind, cfg).unwrap();
    c.engage(q, qd);
    let mut d = Data::new();
    let input = TickInput { q: *q, qd: *qd, reference: desired(model, q) };
    let out = c.tick(model, &mut d, &input, 0.002);
    (out.tau, out.status, out.detail.reference)
}

#[test]
fn every_controller_runs_and_null_space_terms_vanish() {
    let model = arm();
    for (q, qd) in states() {
        let base = Config::high(&model, &q, &LoopTiming::builtin_hydraulic());
        // Every null-space parameter changed: gains, rest posture, damping, the HHS gain.
        let mut other = base;
        other.null.alpha = 7.0 * base.null.alpha + 3.0;
        other.null.kw = V6::from_fn(|i, _| 0.5 + i as f64);
        other.null.q_rest = q + V6::repeat(0.4);
        other.null.kn = 40.0;
        other.null.kqd = V6::repeat(9.0);
        other.null.inertia = V6::repeat(3.0);
        for kind in ControllerKind::ALL {
            let (tau, status, reference) = tick(kind, base, &model, &q, &qd);
            assert_eq!(status, Status::OK, "controller {}: {status:?}", kind.number());
            let (tau2, status2, _) = tick(kind, other, &model, &q, &qd);
            assert_eq!(status2, Status::OK);
            let dt = (tau - tau2).norm();
            assert!(
                dt <= 1e-9 * tau.norm().max(1.0),
                "controller {}: null-space terms move tau by {dt:e}",
                kind.number()
            );
            if kind.is_velocity_based() {
                continue;
            }
            // Task acceleration J qdd + Jdot qd of the true model under tau equals xdd_r.
            let mut d = Data::new();
            let qdd = *aba::aba(&model, &mut d, &q, &qd, &tau);
            kinematics::forward_kinematics_vel(&model, &mut d, &q, &qd);
            jacobian::ee_jacobian(&model, &mut d);
            jacobian::ee_acc_bias(&model, &mut d, &qd);
            let xdd: Vector6<f64> = d.J * qdd + d.ee_bias;
            let e = (xdd - reference).norm();
            assert!(
                e <= 1e-8 * reference.norm().max(1.0),
                "controller {}: |J qdd + Jdot qd - xdd_r| = {e:e}",
                kind.number()
            );
        }
    }
}
