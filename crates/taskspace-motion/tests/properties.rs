//! Property tests of the generator: every sample inside the limits, the target reached at
//! the end, all axes ending together; bad setups refused; `f32` plans too.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use proptest::prelude::*;
use taskspace_motion::{LimitKind, Limits, Motion, MotionError, State};

/// Limits and a start/target pair of one axis, the start inside the limits.
fn axis() -> impl Strategy<Value = (Limits<f64>, State<f64>, State<f64>)> {
    (0.5..3.0f64, 0.5..5.0f64, 1.0..20.0f64, prop::array::uniform6(-1.0..1.0f64)).prop_map(
        |(vm, am, jm, u)| {
            let lim = Limits::new(vm, am, jm);
            let mut a0 = u[2] * am;
            let v0 = u[1] * vm;
            // Inside: the acceleration can be brought to zero without passing v_max.
            while (v0 + a0 * a0.abs() / (2.0 * jm)).abs() > vm {
                a0 *= 0.5;
            }
            let mut af = u[5] * 0.9 * am;
            let vf = u[4] * 0.9 * vm;
            while (vf - af * af.abs() / (2.0 * jm)).abs() > vm {
                af *= 0.5;
            }
            (lim, State::new(2.0 * u[0], v0, a0), State::new(2.0 * u[3], vf, af))
        },
    )
}

/// The end state of axis `k`'s phases integrated from its start.
fn end_of(m: &Motion<f64, 3>, k: usize, start: &State<f64>) -> State<f64> {
    let p = &m.profiles()[k];
    p.jerks().iter().zip(p.durations()).fold(*start, |s, (&j, d)| s.after(j, d))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, rng_seed: proptest::test_runner::RngSeed::Fixed(7), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn samples_inside_limits_and_target_reached(a in axis(), b in axis(), c in axis()) {
        let lim = [a.0, b.0, c.0];
        let start = [a.1, b.1, c.1];
        let target = [a.2, b.2, c.2];
        let mut m = Motion::new(lim).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let plan = m.plan(&start, &target).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(plan.synchronised);
        let tol = 1e-9;
        for i in 0..=500 {
            let t = plan.duration * f64::from(i) / 500.0;
            for (k, s) in m.sample(t).iter().enumerate() {
                prop_assert!(s.v.abs() <= lim[k].v_max * (1.0 + tol), "v {} axis {k}", s.v);
                prop_assert!(s.a.abs() <= lim[k].a_max * (1.0 + tol), "a {} axis {k}", s.a);
                prop_assert!(s.j.abs() <= lim[k].j_max * (1.0 + tol), "j {} axis {k}", s.j);
            }
        }
        for k in 0..3 {
            let d = m.profiles()[k].duration();
            prop_assert!((d - plan.duration).abs() <= 1e-8 * (1.0 + plan.duration), "axis {k} lasts {d}");
            let e = end_of(&m, k, &start[k]);
            prop_assert!((e.p - target[k].p).abs() <= 1e-8 * (1.0 + plan.duration * lim[k].v_max));
            prop_assert!((e.v - target[k].v).abs() <= 1e-8 * lim[k].v_max);
            prop_assert!((e.a - target[k].a).abs() <= 1e-8 * lim[k].a_max);
            let last = m.sample(plan.duration)[k];
            prop_assert_eq!((last.p, last.v, last.a, last.j), (target[k].p, target[k].v, target[k].a, 0.0));
        }
    }

    #[test]
    fn f32_plans_stay_inside(a in axis(), b in axis()) {
        let f = |l: Limits<f64>| Limits::new(l.v_max as f32, l.a_max as f32, l.j_max as f32);
        let s = |x: State<f64>| State::new(x.p as f32, x.v as f32, x.a as f32);
        let lim = [f(a.0), f(b.0)];
        let mut m = Motion::new(lim).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let plan = m.plan(&[s(a.1), s(b.1)], &[s(a.2), s(b.2)]).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(plan.duration.is_finite() && plan.duration >= 0.0);
        for i in 0..=200 {
            let t = plan.duration * i as f32 / 200.0;
            for (k, x) in m.sample(t).iter().enumerate() {
                prop_assert!(x.p.is_finite());
                prop_assert!(x.v.abs() <= lim[k].v_max * 1.001, "v {}", x.v);
                prop_assert!(x.a.abs() <= lim[k].a_max * 1.001, "a {}", x.a);
            }
        }
        let last = m.sample(plan.duration);
        prop_assert_eq!((last[0].p, last[1].v), (s(a.2).p, s(b.2).v));
    }
}

#[test]
fn bad_limits_are_refused_at_setup() {
    let ok = Limits::new(1.0, 1.0, 1.0);
    let cases = [
        (Limits::new(0.0, 1.0, 1.0), LimitKind::Velocity),
        (Limits::new(1.0, f64::NAN, 1.0), LimitKind::Acceleration),
        (Limits::new(1.0, 1.0, f64::INFINITY), LimitKind::Jerk),
        (Limits::new(1.0, 1.0, -2.0), LimitKind::Jerk),
    ];
    for (bad, kind) in cases {
        let e = Motion::new([ok, bad]).err();
        assert_eq!(e, Some(MotionError::Limit { axis: 1, kind }));
        assert!(e.is_some_and(|e| e.to_string().contains("limit must be positive")));
    }
}

#[test]
fn bad_states_are_refused_and_keep_the_profile() {
    let mut m = Motion::new([Limits::new(1.0, 1.0, 1.0)]).unwrap();
    let rest = State::new(0.0, 0.0, 0.0);
    let before = m.plan(&[rest], &[State::new(1.0, 0.0, 0.0)]);
    assert!(before.is_ok());
    let nan = State::new(f64::NAN, 0.0, 0.0);
    assert_eq!(m.plan(&[nan], &[rest]), Err(MotionError::State { axis: 0 }));
    assert_eq!(m.plan(&[rest], &[State::new(0.0, 2.0, 0.0)]), Err(MotionError::Target { axis: 0 }));
    assert_eq!(
        m.plan(&[rest], &[State::new(0.0, -0.9, 0.9)]),
        Err(MotionError::Target { axis: 0 })
    );
    assert_eq!(m.sample(1e9)[0].p, 1.0);
    assert_eq!(m.sample(f64::NAN)[0].p, 0.0);
}
