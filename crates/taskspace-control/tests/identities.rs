//! SPEC sec. 3 identities with a perfect model, for random states, desired states and gains
//! (f64, both task dimensions; with each null-space objective, posture, joint limits or
//! both): what each control law does to the task and null-space
//! accelerations, checked against dense explicit-inverse formulas written from scratch.
//!
//! `qdd = M^-1 (tau - C - g)` comes from ABA, independent of the controllers' CRBA and
//! Cholesky solves. Postures where damping is active are skipped (the identities hold for
//! the undamped inverse only); "relative" means `|a - b| <= tol max(1, |b|)`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]
mod common;

use common::*;
use nalgebra::{SMatrix, SVector};
use proptest::prelude::*;
use rbd_dynamics::{Data, Model};
use spatial_algebra::Vec3;
use taskspace_control::{
    Config, ControllerKind, Desired, JointLimits, LoopTiming, NullObjective, Quat, Status,
    TaskController, TickInput, TickOutput,
};

/// A random scenario: state, desired state and gains.
#[derive(Clone, Debug)]
struct Case {
    q: V7,
    qd: V7,
    d: Desired<f64>,
    cfg: Config<f64, 7>,
    /// The null-space criterion, and limits placed so that some joints lie in their zones.
    objective: NullObjective,
    limits: JointLimits<f64, 7>,
}

fn v3(r: f64) -> impl Strategy<Value = Vec3<f64>> {
    prop::array::uniform3(-r..r).prop_map(Vec3::from)
}

fn v7(r: f64) -> impl Strategy<Value = V7> {
    prop::array::uniform7(-r..r).prop_map(V7::from)
}

fn case() -> impl Strategy<Value = Case> {
    let state = (v7(2.0), v7(1.5));
    let desired = (v3(0.2), v3(1.0), v3(3.0), v3(1.0), 0.0..3.1f64, v3(1.0), v3(3.0));
    let gains = (
        1.0..100.0f64,
        1.0..20.0f64,
        1.0..1000.0f64,
        1.0..40.0f64,
        0.0..20.0f64,
        0.0..2.0f64,
        0.1..20.0f64,
        v7(1.0),
    );
    let objective = (0..3usize, v7(1.0), 0.5..3.0f64);
    (state, desired, gains, objective).prop_map(
        |(
            (q, qd),
            (dp, pd, pdd, axis, angle, w, wd),
            (kp, kd, ko, kwo, alpha, ks, kn, qr),
            (which, centre, half),
        )| {
            let model = sarcos();
            let (p, a) = ee_pose(&model, &q);
            let quat = Quat::from_axis_angle(&(axis + Vec3::new(0.0, 0.0, 1e-3)), angle) * a;
            let d = Desired { p: p + dp, p_dot: pd, p_ddot: pdd, quat, w, w_dot: wd };
            let mut cfg = Config::high(&model, &q0(), &LoopTiming::builtin_hydraulic());
            cfg.vel.kp = kp;
            cfg.vel.ko = ko / 20.0;
            cfg.acc = taskspace_control::AccelGains { kp, kd, ko, kwo };
            cfg.hhs = taskspace_control::AccelGains { kp: kp * 0.5, kd, ko: ko * 0.4, kwo };
            cfg.null.alpha = alpha;
            // Controllers 1 and 2's own rate, different so that a mix-up shows.
            cfg.null.alpha_velocity = alpha * 0.3;
            cfg.null.kn = kn;
            cfg.null.q_rest = qr;
            cfg.joint.kqd *= ks;
            cfg.null.kqd *= ks;
            let objective =
                [NullObjective::Posture, NullObjective::Limits, NullObjective::Both][which];
            // Limits centred up to 1 rad from q, half-range 0.5-3 rad: a joint can be inside
            // a zone, in both, or past a limit.
            let q_min = q + centre - V7::repeat(half);
            let q_max = q + centre + V7::repeat(half);
            let limits = JointLimits::from_limits(&q_min, &q_max, &cfg.null.kw).unwrap();
            Case { q, qd, d, cfg, objective, limits }
        },
    )
}

fn tick<const M: usize>(
    kind: ControllerKind,
    c: &Case,
    model: &Model<f64, 7>,
) -> (TickOutput<f64, 7, M>, TaskController<f64, 7, M>) {
    let mut ctrl = TaskController::<f64, 7, M>::new(kind, c.cfg).unwrap();
    ctrl.set_null_objective(c.objective, &c.limits).unwrap();
    ctrl.engage(&c.q, &c.qd);
    let out =
        ctrl.tick(model, &mut Data::new(), &TickInput { q: c.q, qd: c.qd, reference: c.d }, 1e-3);
    assert!(!out.status.is_safe_torque(), "{:?}", out.status);
    (out, ctrl)
}

fn close<const R: usize>(a: &SVector<f64, R>, b: &SVector<f64, R>, tol: f64) -> bool {
    (a - b).norm() <= tol * b.norm().max(1.0)
}

/// The task acceleration `J qdd + Jdot qd` the plant gets from `tau`.
fn task_acc<const M: usize>(
    model: &Model<f64, 7>,
    c: &Case,
    D: &Dense<M>,
    tau: &V7,
) -> SVector<f64, M> {
    D.J * qdd_of(model, &c.q, &c.qd, tau) + D.Jdot_qd
}

/// `grad G` of the case's objective, the limit criterion written out from its definition.
fn grad(c: &Case) -> V7 {
    let posture = c.cfg.null.kw.component_mul(&(c.q - c.cfg.null.q_rest));
    let limits = V7::from_fn(|i, _| {
        let (lo, hi, w, k) = (c.limits.q_min[i], c.limits.q_max[i], c.limits.zone[i], 1.0);
        let g = |p: f64| match p {
            p if p <= 0.0 => 0.0,
            p if p <= w => p * p / (2.0 * w),
            p => p - w / 2.0,
        };
        k * c.cfg.null.kw[i] * (g(c.q[i] - hi + w) - g(lo + w - c.q[i]))
    });
    match c.objective {
        NullObjective::Posture => posture,
        NullObjective::Limits => limits,
        NullObjective::Both => posture + limits,
    }
}

/// `grad G` at the velocity level (controllers 1, 2): both objectives' sum scaled on each
/// joint by `max(K_w, k) / (K_w + k)`, never stiffer than either alone.
fn grad_velocity(c: &Case) -> V7 {
    let g = grad(c);
    if c.objective != NullObjective::Both {
        return g;
    }
    V7::from_fn(|i, _| {
        let (kw, k) = (c.cfg.null.kw[i], c.limits.weight[i]);
        if kw + k > 0.0 {
            g[i] * kw.max(k) / (kw + k)
        } else {
            g[i]
        }
    })
}

/// The acceleration `xi_2 = qdd_0` of controllers 4 and 8.
fn xi2(c: &Case) -> V7 {
    -c.cfg.null.kqd.component_mul(&c.qd) - grad(c) * c.cfg.null.alpha
}

/// The torque `tau_null = d xi_2` of controller 5.
fn tau_null_5(c: &Case) -> V7 {
    xi2(c) * c.cfg.null.kinematic_inertia
}

/// Controllers 3, 4, 6, 7, 8: `J qdd + Jdot qd = xdd_r`; the reported reference is `xdd_r`.
fn exact_task<const M: usize>(c: &Case) -> Result<(), TestCaseError> {
    let model = sarcos();
    let D = Dense::<M>::at(&model, &c.q, &c.qd);
    for kind in [
        ControllerKind::C3,
        ControllerKind::C4,
        ControllerKind::C6,
        ControllerKind::C7,
        ControllerKind::C8,
    ] {
        let (out, _) = tick::<M>(kind, c, &model);
        if out.status.contains(Status::DAMPED) {
            continue;
        }
        let g = if kind == ControllerKind::C3 { c.cfg.hhs } else { c.cfg.acc };
        let xdd_r = D.xdd_r(&c.d, g.kp, g.kd, g.ko, g.kwo);
        prop_assert!(close(&out.detail.reference, &xdd_r, 1e-12), "{kind:?} reference");
        let acc = task_acc(&model, c, &D, &out.tau);
        prop_assert!(close(&acc, &xdd_r, 1e-9), "{kind:?} m{M}: {} vs {}", acc, xdd_r);
    }
    Ok(())
}

/// Controller 5: the task-acceleration error is exactly `J M^-1 (I - J+ J) tau_null`.
fn c5_leak<const M: usize>(c: &Case) -> Result<(), TestCaseError> {
    let model = sarcos();
    let D = Dense::<M>::at(&model, &c.q, &c.qd);
    let (out, _) = tick::<M>(ControllerKind::C5, c, &model);
    prop_assume!(!out.status.contains(Status::DAMPED));
    let xdd_r = D.xdd_r(&c.d, c.cfg.acc.kp, c.cfg.acc.kd, c.cfg.acc.ko, c.cfg.acc.kwo);
    let err = task_acc(&model, c, &D, &out.tau) - xdd_r;
    let leak = D.J * D.Minv * D.P() * tau_null_5(c);
    prop_assert!((err - leak).norm() <= 1e-9 * xdd_r.norm().max(1.0), "{err} vs {leak}");
    Ok(())
}

/// Controllers 6-8: changing the null-space torque (gains, rest posture) leaves the task
/// acceleration unchanged.
fn null_torque_invisible<const M: usize>(c: &Case) -> Result<(), TestCaseError> {
    let model = sarcos();
    let D = Dense::<M>::at(&model, &c.q, &c.qd);
    let mut other = c.clone();
    other.cfg.null.kqd = c.cfg.null.kqd * 3.0 + V7::repeat(0.5);
    other.cfg.null.alpha = c.cfg.null.alpha + 7.0;
    other.cfg.null.q_rest = -c.cfg.null.q_rest;
    for kind in [ControllerKind::C6, ControllerKind::C7, ControllerKind::C8] {
        let (a, _) = tick::<M>(kind, c, &model);
        let (b, _) = tick::<M>(kind, &other, &model);
        if a.status.contains(Status::DAMPED) {
            continue;
        }
        let dqdd = D.Minv * (a.tau - b.tau);
        prop_assert!(dqdd.norm() > 1e-6, "the two null-space torques should differ");
        prop_assert!(
            (D.J * dqdd).norm() <= 1e-9 * dqdd.norm().max(1.0),
            "{kind:?}: {}",
            D.J * dqdd
        );
    }
    Ok(())
}

/// Controllers 4 and 8: the null-space acceleration is exactly the projected `xi_2` / `qdd_0`:
/// `qdd - J+ y = (I - J+ J) xi_2` and `qdd - Jbar y = (I - Jbar J) qdd_0`.
fn null_acceleration<const M: usize>(c: &Case) -> Result<(), TestCaseError> {
    let model = sarcos();
    let D = Dense::<M>::at(&model, &c.q, &c.qd);
    let y = D.xdd_r(&c.d, c.cfg.acc.kp, c.cfg.acc.kd, c.cfg.acc.ko, c.cfg.acc.kwo) - D.Jdot_qd;
    let (o4, _) = tick::<M>(ControllerKind::C4, c, &model);
    if !o4.status.contains(Status::DAMPED) {
        let qdd = qdd_of(&model, &c.q, &c.qd, &o4.tau);
        let expect = D.P() * xi2(c);
        prop_assert!(close(&(qdd - D.pinv() * y), &expect, 1e-9), "c4");
    }
    let (o8, _) = tick::<M>(ControllerKind::C8, c, &model);
    if !o8.status.contains(Status::DAMPED) {
        let qdd = qdd_of(&model, &c.q, &c.qd, &o8.tau);
        let Jbar = D.jbar();
        let expect = (SMatrix::<f64, 7, 7>::identity() - Jbar * D.J) * xi2(c);
        prop_assert!(close(&(qdd - Jbar * y), &expect, 1e-9), "c8");
    }
    Ok(())
}

/// Controllers 1 and 2: `J qd_r = xd_r`, and the rest of `qd_r` is
/// `-alpha_v (I - J+ J) grad G` (`grad G` of the velocity level).
fn velocity_reference<const M: usize>(c: &Case) -> Result<(), TestCaseError> {
    let model = sarcos();
    let D = Dense::<M>::at(&model, &c.q, &c.qd);
    let xd_r = D.xd_r(&c.d, c.cfg.vel.kp, c.cfg.vel.ko);
    for kind in [ControllerKind::C1, ControllerKind::C2] {
        let (out, ctrl) = tick::<M>(kind, c, &model);
        if out.status.contains(Status::DAMPED) {
            continue;
        }
        prop_assert!(close(&out.detail.reference, &xd_r, 1e-12));
        prop_assert!(close(&(D.J * ctrl.qd_r()), &xd_r, 1e-9), "{kind:?}");
        let null = -(D.P() * grad_velocity(c)) * c.cfg.null.alpha_velocity;
        prop_assert!(close(&(ctrl.qd_r() - D.pinv() * xd_r), &null, 1e-9), "{kind:?} null");
    }
    Ok(())
}

proptest! {
    #![proptest_config(prop_cfg(128))]

    #[test]
    fn exact_task_acceleration_m3(c in case()) { exact_task::<3>(&c)?; }
    #[test]
    fn exact_task_acceleration_m6(c in case()) { exact_task::<6>(&c)?; }
    #[test]
    fn c5_leaks_its_null_space_torque_m3(c in case()) { c5_leak::<3>(&c)?; }
    #[test]
    fn c5_leaks_its_null_space_torque_m6(c in case()) { c5_leak::<6>(&c)?; }
    #[test]
    fn null_space_torque_does_not_reach_the_task_m3(c in case()) { null_torque_invisible::<3>(&c)?; }
    #[test]
    fn null_space_torque_does_not_reach_the_task_m6(c in case()) { null_torque_invisible::<6>(&c)?; }
    #[test]
    fn projected_null_space_accelerations_m3(c in case()) { null_acceleration::<3>(&c)?; }
    #[test]
    fn projected_null_space_accelerations_m6(c in case()) { null_acceleration::<6>(&c)?; }
    #[test]
    fn velocity_references_m3(c in case()) { velocity_reference::<3>(&c)?; }
    #[test]
    fn velocity_references_m6(c in case()) { velocity_reference::<6>(&c)?; }
}
