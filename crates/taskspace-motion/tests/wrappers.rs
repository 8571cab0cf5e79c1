//! The joint-space, Cartesian and orientation wrappers, re-planning mid-motion, and the stop
//! profile of the numerical fallback.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use hamilton_quat::{Quat, Vec3};
use nalgebra::SVector;
use proptest::prelude::*;
use taskspace_motion::stop::stop;
use taskspace_motion::{CartesianMotion, JointMotion, Limits, Motion, OrientationMotion, State};

#[test]
fn cartesian_rest_to_rest_arrives_together_monotonically() {
    let mut m = CartesianMotion::<f64>::uniform(Limits::new(0.5, 2.0, 20.0)).unwrap();
    let z = Vec3::zeros();
    let (p0, p1) = (Vec3::new(0.1, -0.2, 0.3), Vec3::new(0.6, 0.4, 0.1));
    let plan = m.plan(&(p0, z, z), &(p1, z, z)).unwrap();
    assert!(plan.synchronised && plan.duration > 0.0);
    let mut last = p0;
    for i in 0..=100 {
        let (p, v, a) = m.sample(plan.duration * f64::from(i) / 100.0);
        // Every axis moves straight from its start to its target (no overshoot).
        for k in 0..3 {
            assert!((p[k] - last[k]) * (p1[k] - p0[k]) >= -1e-12, "axis {k} turns back");
        }
        last = p;
        assert!(v.amax() <= 0.5 * (1.0 + 1e-9) && a.amax() <= 2.0 * (1.0 + 1e-9));
    }
    assert_eq!(m.sample(plan.duration).0, p1);
    for p in m.motion().profiles() {
        assert!((p.duration() - plan.duration).abs() <= 1e-9 * plan.duration);
    }
}

#[test]
fn joint_motion_with_per_joint_limits_arrives_together() {
    let lim =
        [Limits::new(1.0, 2.0, 10.0), Limits::new(2.0, 1.0, 5.0), Limits::new(0.5, 3.0, 30.0)];
    let mut m = JointMotion::<f32, 3>::new(lim).unwrap();
    let q0 = SVector::<f32, 3>::new(0.0, 1.0, -1.0);
    let q1 = SVector::<f32, 3>::new(1.0, -1.0, 0.5);
    let z = SVector::<f32, 3>::zeros();
    let plan = m.plan(&(q0, SVector::<f32, 3>::new(0.2, 0.0, -0.1), z), &(q1, z, z)).unwrap();
    assert!(plan.synchronised);
    for p in m.motion().profiles() {
        assert!((p.duration() - plan.duration).abs() <= 1e-3 * plan.duration);
    }
    assert_eq!(m.sample(plan.duration).0, q1);
}

#[test]
fn orientation_follows_the_geodesic_and_arrives() {
    let mut m = OrientationMotion::<f64>::new(Limits::new(1.0, 2.0, 8.0)).unwrap();
    let q0 = Quat::from_axis_angle(&Vec3::new(0.0, 0.0, 1.0), 0.3);
    let q1 = Quat::from_axis_angle(&Vec3::new(1.0, 1.0, 0.0).normalize(), 1.2);
    let z = Vec3::zeros();
    let plan = m.plan(&q0, &z, &z, &q1).unwrap();
    let axis = (q1 * q0.conjugate()).log().normalize();
    let mut last_angle = 0.0;
    for i in 0..=200 {
        let (q, w, _) = m.sample(plan.duration * f64::from(i) / 200.0);
        let r = (q * q0.conjugate()).log();
        // On the geodesic: the rotation from q0 is about the fixed axis, monotonically.
        assert!((r - axis * r.norm()).norm() < 1e-9);
        assert!(r.norm() >= last_angle - 1e-12);
        last_angle = r.norm();
        assert!(w.norm() <= 1.0 + 1e-9);
        assert!((w.normalize() - axis).norm() < 1e-9 || w.norm() < 1e-12);
    }
    let (q, w, a) = m.sample(plan.duration);
    assert!(q.angle_to(&q1) < 1e-12, "{}", q.angle_to(&q1));
    assert_eq!((w.norm(), a.norm()), (0.0, 0.0));
    assert!(m.plan(&q0, &Vec3::new(f64::NAN, 0.0, 0.0), &z, &q1).is_err());
}

#[test]
fn retarget_replans_only_on_a_new_target() {
    let lim = Limits::new(1.0, 2.0, 10.0);
    let mut m = Motion::new([lim, lim]).unwrap();
    let rest = State::new(0.0, 0.0, 0.0);
    let goal = [State::new(1.0, 0.0, 0.0), State::new(-1.0, 0.0, 0.0)];
    m.plan(&[rest, rest], &goal).unwrap();
    let before = m.last_plan();
    assert!(!m.retarget(0.5, &goal).unwrap());
    assert_eq!(m.last_plan(), before);
    let at = m.sample(0.5);
    let moved = [State::new(0.5, 0.0, 0.0), State::new(-1.0, 0.2, 0.0)];
    assert!(m.retarget(0.5, &moved).unwrap());
    let now = m.sample(0.0);
    for k in 0..2 {
        assert_eq!((now[k].p, now[k].v, now[k].a), (at[k].p, at[k].v, at[k].a));
    }
    let end = m.sample(m.last_plan().duration);
    assert_eq!((end[0].p, end[1].v), (0.5, 0.2));
}

/// A start and a target of one axis inside `lim`.
fn pair(lim: Limits<f64>, u: [f64; 6]) -> (State<f64>, State<f64>) {
    let mut a0 = u[2] * lim.a_max;
    while (u[1] * lim.v_max + a0 * a0.abs() / (2.0 * lim.j_max)).abs() > lim.v_max {
        a0 *= 0.5;
    }
    let mut af = 0.9 * u[5] * lim.a_max;
    while (0.9 * u[4] * lim.v_max - af * af.abs() / (2.0 * lim.j_max)).abs() > lim.v_max {
        af *= 0.5;
    }
    (State::new(u[0], u[1] * lim.v_max, a0), State::new(u[3], 0.9 * u[4] * lim.v_max, af))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, rng_seed: proptest::test_runner::RngSeed::Fixed(11), failure_persistence: None, ..ProptestConfig::default() })]

    /// Re-planning from a sample of the running plan to a new target (an online target
    /// change) continues the motion without a jump and stays inside the limits.
    #[test]
    fn replanning_mid_motion_is_continuous(u in prop::array::uniform6(-1.0..1.0f64), w in prop::array::uniform3(-1.0..1.0f64), frac in 0.0..1.0f64) {
        let lim = Limits::new(1.5, 3.0, 12.0);
        let (s, g) = pair(lim, u);
        let mut m = Motion::new([lim, lim]).unwrap();
        let g2 = State::new(w[0], 0.0, 0.0);
        m.plan(&[s, s], &[g, g2]).unwrap();
        let t = frac * m.last_plan().duration;
        let now = m.sample(t);
        let here = now.map(|x| State::new(x.p, x.v, x.a));
        let new_target = [State::new(w[1], 0.0, 0.0), State::new(w[2], 0.3 * w[0], 0.0)];
        let plan = m.plan(&here, &new_target).unwrap();
        let first = m.sample(0.0);
        for k in 0..2 {
            prop_assert_eq!((first[k].p, first[k].v, first[k].a), (here[k].p, here[k].v, here[k].a));
        }
        for i in 0..=300 {
            for x in m.sample(plan.duration * f64::from(i) / 300.0) {
                prop_assert!(x.v.abs() <= lim.v_max * (1.0 + 1e-9) && x.a.abs() <= lim.a_max * (1.0 + 1e-9));
            }
        }
    }

    /// The stop of the numerical fallback: from any finite start (inside the limits or not)
    /// a finite profile that ends at rest, inside the limits after its brake.
    #[test]
    fn stop_ends_at_rest(u in prop::array::uniform6(-1.0..1.0f64), scale in 0.5..2.0f64) {
        let lim = Limits::new(1.0, 2.0, 10.0);
        let start = State::new(u[0], scale * u[1] * lim.v_max, scale * u[2] * lim.a_max);
        let p = stop(&start, &lim);
        let d = p.durations();
        let braked = d[0] + d[1];
        let end = p.sample(p.duration());
        prop_assert_eq!((end.v, end.a, end.j), (0.0, 0.0, 0.0));
        prop_assert!(end.p.is_finite());
        for i in 0..=200 {
            let x = p.sample(braked + (p.duration() - braked) * f64::from(i) / 200.0);
            prop_assert!(x.a.abs() <= lim.a_max * (1.0 + 1e-9), "a {}", x.a);
            prop_assert!(x.p.is_finite() && x.v.is_finite());
        }
    }
}
