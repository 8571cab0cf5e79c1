//! Controller 3's null-space term exactly as SPEC sec. 3 writes it, and why.
//!
//! `phi_N = (I - J+ J)(hdot + K_N e_N) - (J+ Jdot J+ + d/dt(J+)) J (h - qd)`.
//! The law must give both `J qdd + Jdot qd = xdd_r` and `(I - J+ J) d/dt(e_N) = -K_N e_N`.
//! `d/dt(e_N)` is measured here by central differences of `e_N(t) = P(q(t)) (h(q(t)) - qd(t))`
//! along `q(t) = q + qd t + qdd t^2 / 2` with the closed-loop `qdd`; `Jdot` and `d/dt(J+)`
//! of the "why" variants by central differences of dense `J`, `J+` along the same path, so
//! nothing is borrowed from the controller. Dropping `J+ Jdot J+` breaks the task identity
//! (by `Jdot J+ J (h - qd)`) but not the null-space one; dropping `d/dt(J+)` breaks the
//! null-space one.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]
mod common;

use common::*;
use nalgebra::{SMatrix, SVector};
use proptest::prelude::*;
use rbd_dynamics::{Data, Model};
use spatial_algebra::Vec3;
use taskspace_control::{
    Config, ControllerKind, Derivatives, Desired, JointLimits, LoopTiming, NullObjective, Quat,
    Status, TaskController, TickInput,
};

const DELTA: f64 = 1e-4;

struct Setup {
    model: Model<f64, 7>,
    cfg: Config<f64, 7>,
    q: V7,
    qd: V7,
    d: Desired<f64>,
    objective: NullObjective,
    limits: JointLimits<f64, 7>,
}

/// `h = -alpha grad G` of the setup's objective (the limit criterion's gradient from the
/// library: the null-space residual then checks its `hdot`, the Hessian product, against
/// the numerical derivative of this).
fn h(s: &Setup, q: &V7) -> V7 {
    let posture = s.cfg.null.kw.component_mul(&(q - s.cfg.null.q_rest));
    let grad = match s.objective {
        NullObjective::Posture => posture,
        NullObjective::Limits => s.limits.gradient(q),
        NullObjective::Both => posture + s.limits.gradient(q),
    };
    -grad * s.cfg.null.alpha
}

/// `e_N` at time `t` along the path with acceleration `qdd`.
fn e_N<const M: usize>(s: &Setup, qdd: &V7, t: f64) -> V7 {
    let q = s.q + s.qd * t + qdd * (t * t / 2.0);
    let qd = s.qd + qdd * t;
    Dense::<M>::at(&s.model, &q, &qd).P() * (h(s, &q) - qd)
}

/// `(I - J+ J) d/dt(e_N) + K_N e_N` and the scale it is measured against; `d/dt(e_N)` by
/// the fourth-order central difference.
fn null_residual<const M: usize>(s: &Setup, qdd: &V7) -> (V7, f64) {
    let e = |k: f64| e_N::<M>(s, qdd, k * DELTA);
    let de = (e(-2.0) - e(2.0) + (e(1.0) - e(-1.0)) * 8.0) / (12.0 * DELTA);
    let e = e_N::<M>(s, qdd, 0.0);
    let P = Dense::<M>::at(&s.model, &s.q, &s.qd).P();
    (P * de + e * s.cfg.null.kn, 1.0 + de.norm() + e.norm() * s.cfg.null.kn)
}

/// `J qdd + Jdot qd - xdd_r` and its scale.
fn task_residual<const M: usize>(s: &Setup, qdd: &V7) -> (SVector<f64, M>, f64) {
    let D = Dense::<M>::at(&s.model, &s.q, &s.qd);
    let g = s.cfg.hhs;
    let xdd_r = D.xdd_r(&s.d, g.kp, g.kd, g.ko, g.kwo);
    (D.J * qdd + D.Jdot_qd - xdd_r, xdd_r.norm().max(1.0))
}

/// Controller 3's torque and the two parts of its second null-space term, from dense
/// matrices differentiated numerically along the path: `J+ Jdot J+ u` and `d/dt(J+) u`.
fn law_and_parts<const M: usize>(s: &Setup) -> (V7, V7, V7, Status) {
    let mut c = TaskController::<f64, 7, M>::new(ControllerKind::C3, s.cfg).unwrap();
    c.set_null_objective(s.objective, &s.limits).unwrap();
    c.engage(&s.q, &s.qd);
    let out =
        c.tick(&s.model, &mut Data::new(), &TickInput { q: s.q, qd: s.qd, reference: s.d }, 1e-3);
    let qdd = qdd_of(&s.model, &s.q, &s.qd, &out.tau);
    let at = |t: f64| Dense::<M>::at(&s.model, &(s.q + s.qd * t + qdd * (t * t / 2.0)), &s.qd);
    let (Dp, Dm, D) = (at(DELTA), at(-DELTA), at(0.0));
    let Jdot: SMatrix<f64, M, 7> = (Dp.J - Dm.J) / (2.0 * DELTA);
    let dJpinv: SMatrix<f64, 7, M> = (Dp.pinv() - Dm.pinv()) / (2.0 * DELTA);
    let u = D.J * (h(s, &s.q) - s.qd);
    (out.tau, D.pinv() * Jdot * D.pinv() * u, dJpinv * u, out.status)
}

fn setup(q: V7, qd: V7, dp: Vec3<f64>, rot: f64, q_rest: V7) -> Setup {
    let model = sarcos();
    let (p, a) = ee_pose(&model, &q);
    let mut cfg = Config::high(&model, &q0(), &LoopTiming::builtin_hydraulic());
    cfg.null.q_rest = q_rest;
    // The hand-picked case of `why` was chosen with alpha = 10 (the identities hold for any
    // alpha; at the default 50 the `h` part swamps the relative residual measured there).
    cfg.null.alpha = 10.0;
    let quat = Quat::from_axis_angle(&Vec3::new(0.3, -1.0, 0.5), rot) * a;
    let mut d = Desired::hold(p + dp, quat);
    d.p_ddot = Vec3::new(0.5, -1.0, 2.0);
    d.w = Vec3::new(0.2, 0.1, -0.3);
    Setup { model, cfg, q, qd, d, objective: NullObjective::Posture, limits: JointLimits::none() }
}

fn check_law<const M: usize>(s: &Setup) -> Result<(), TestCaseError> {
    let (tau, _, _, status) = law_and_parts::<M>(s);
    prop_assume!(!status.contains(Status::DAMPED));
    let qdd = qdd_of(&s.model, &s.q, &s.qd, &tau);
    let (r, scale) = null_residual::<M>(s, &qdd);
    prop_assert!(r.norm() <= 1e-6 * scale, "null-space residual {} (scale {scale})", r.norm());
    let (r, scale) = task_residual::<M>(s, &qdd);
    prop_assert!(r.norm() <= 1e-9 * scale, "task residual {}", r.norm());
    Ok(())
}

proptest! {
    #![proptest_config(prop_cfg(64))]

    /// `(I - J+ J) d/dt(e_N) = -K_N e_N` and `J qdd + Jdot qd = xdd_r` for random states.
    #[test]
    fn null_space_error_dynamics(
        q in prop::array::uniform7(-2.0..2.0f64), qd in prop::array::uniform7(-1.5..1.5f64),
        qr in prop::array::uniform7(-1.0..1.0f64), dp in prop::array::uniform3(-0.2..0.2f64),
        rot in 0.0..3.0f64,
    ) {
        let s = setup(V7::from(q), V7::from(qd), Vec3::from(dp), rot, V7::from(qr));
        check_law::<3>(&s)?;
        check_law::<6>(&s)?;
    }

    /// The same with the joint-limit objective, alone and with the posture: limits placed
    /// around `q` so that joints lie in their zones (the differences along the path stay
    /// clear of the zones' edges and the limits, where the Hessian has a corner).
    #[test]
    fn null_space_error_dynamics_with_limits(
        q in prop::array::uniform7(-2.0..2.0f64), qd in prop::array::uniform7(-1.5..1.5f64),
        qr in prop::array::uniform7(-1.0..1.0f64), dp in prop::array::uniform3(-0.2..0.2f64),
        rot in 0.0..3.0f64, centre in prop::array::uniform7(-1.0..1.0f64), half in 0.5..3.0f64,
        both in proptest::bool::ANY,
    ) {
        let mut s = setup(V7::from(q), V7::from(qd), Vec3::from(dp), rot, V7::from(qr));
        let c = s.q + V7::from(centre);
        let (lo, hi) = (c - V7::repeat(half), c + V7::repeat(half));
        s.limits = JointLimits::from_limits(&lo, &hi, &s.cfg.null.kw).unwrap();
        s.objective = if both { NullObjective::Both } else { NullObjective::Limits };
        let w = s.limits.zone[0];
        for i in 0..7 {
            for corner in [lo[i], lo[i] + w, hi[i] - w, hi[i]] {
                prop_assume!((s.q[i] - corner).abs() > 1e-2);
            }
        }
        prop_assume!(s.limits.gradient(&s.q).norm() > 0.0);
        check_law::<3>(&s)?;
        check_law::<6>(&s)?;
    }
}

fn why<const M: usize>() {
    let s = setup(
        q0(),
        V7::from([0.8, -0.5, 1.0, -0.7, 1.2, -0.9, 0.6]),
        Vec3::new(0.05, -0.03, 0.02),
        0.5,
        V7::from([0.2, 0.5, -0.4, 1.0, 0.3, -0.2, 0.1]),
    );
    let (tau, t1, t2, status) = law_and_parts::<M>(&s);
    assert!(!status.contains(Status::DAMPED));
    let M_q = Dense::<M>::at(&s.model, &s.q, &s.qd).M;
    let qdd_of_tau = |tau: &V7| qdd_of(&s.model, &s.q, &s.qd, tau);
    let rel = |(r, scale): (V7, f64)| r.norm() / scale;
    let rel_m = |(r, scale): (SVector<f64, M>, f64)| r.norm() / scale;

    // The law as written: both properties.
    let qdd = qdd_of_tau(&tau);
    assert!(rel(null_residual::<M>(&s, &qdd)) < 1e-6);
    assert!(rel_m(task_residual::<M>(&s, &qdd)) < 1e-9);
    assert!(
        t1.norm() > 0.1 && t2.norm() > 0.1,
        "the parts must matter here: {} {}",
        t1.norm(),
        t2.norm()
    );

    // Without J+ Jdot J+ (phi_N + t1): the null space still behaves, the task does not,
    // off by exactly J t1 = Jdot J+ J (h - qd).
    let qdd = qdd_of_tau(&(tau + M_q * t1));
    assert!(rel(null_residual::<M>(&s, &qdd)) < 1e-6);
    let (r, scale) = task_residual::<M>(&s, &qdd);
    assert!(r.norm() / scale > 1e-2, "task residual without J+ Jdot J+: {}", r.norm());
    let J = Dense::<M>::at(&s.model, &s.q, &s.qd).J;
    assert!((r - J * t1).norm() < 1e-6 * scale);

    // Without d/dt(J+) (phi_N + t2): the null-space error dynamics are lost.
    let qdd = qdd_of_tau(&(tau + M_q * t2));
    assert!(rel(null_residual::<M>(&s, &qdd)) > 1e-2, "{}", rel(null_residual::<M>(&s, &qdd)));

    assert!(rel_m(task_residual::<M>(&s, &qdd)) > 1e-2);

    // With the whole second term's sign flipped: the null space is lost, the task is not
    // (the term as a whole lies in the null space: J (J+ Jdot J+ + d/dt(J+)) = 0).
    let qdd = qdd_of_tau(&(tau + M_q * (t1 + t2) * 2.0));
    assert!(rel(null_residual::<M>(&s, &qdd)) > 1e-2);
    assert!(rel_m(task_residual::<M>(&s, &qdd)) < 1e-6);
}

#[test]
fn each_part_of_the_second_term_is_needed_m3() {
    why::<3>();
}

#[test]
fn each_part_of_the_second_term_is_needed_m6() {
    why::<6>();
}

/// Numerical `Jdot`, `d/dt(J+)` (the original experiments' method) agree with the analytic
/// ones to first order in the tick: along a smooth closed-loop motion the two torques
/// differ by O(dt).
#[test]
fn numerical_derivatives_approach_the_analytic_ones() {
    let model = sarcos();
    let q = q0();
    let (p0, a0) = ee_pose(&model, &q);
    let mut errs = Vec::new();
    for dt in [2e-3, 1e-3, 5e-4] {
        let mut cfg = Config::high(&model, &q, &LoopTiming::builtin_hydraulic());
        cfg.null.q_rest = q + V7::repeat(0.2);
        let mut num_cfg = cfg;
        num_cfg.hhs_derivatives = Derivatives::Numerical;
        let mut ana = TaskController::<f64, 7, 6>::new(ControllerKind::C3, cfg).unwrap();
        let mut num = TaskController::<f64, 7, 6>::new(ControllerKind::C3, num_cfg).unwrap();
        let (mut qs, mut qds) = (q, V7::zeros());
        ana.engage(&qs, &qds);
        num.engage(&qs, &qds);
        let (mut da, mut dn, mut pd) = (Data::new(), Data::new(), Data::new());
        let mut worst: f64 = 0.0;
        let steps = (0.3 / dt) as usize;
        for k in 0..steps {
            let d = figure8(k as f64 * dt, &p0, 0.225, 2.0, a0);
            let input = TickInput { q: qs, qd: qds, reference: d };
            let oa = ana.tick(&model, &mut da, &input, dt);
            let on = num.tick(&model, &mut dn, &input, dt);
            if k > 5 {
                worst = worst.max((oa.tau - on.tau).norm() / oa.tau.norm());
            }
            rk4(&model, &mut pd, &mut qs, &mut qds, &oa.tau, dt);
        }
        errs.push(worst);
    }
    // Halving the period roughly halves the difference.
    assert!(errs[0] > 1e-8, "{errs:?}");
    assert!(errs[1] < 0.7 * errs[0] && errs[2] < 0.7 * errs[1], "{errs:?}");
}
