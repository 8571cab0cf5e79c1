//! Every output finite and within the torque limits for every finite input, including
//! exactly singular postures, huge magnitudes and an indefinite estimated `M`, and on
//! ordinary inputs the law's own torque, not the safe one; faults and restarts reported as
//! documented; f64 and f32.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]
mod common;

use common::*;
use fpu_real::Real;
use nalgebra::SVector;
use proptest::prelude::*;
use rbd_dynamics::{rnea::gravity, robots::SARCOS_MASTER_ARM, Data, Model};
use spatial_algebra::{Inertia, Vec3};
use taskspace_control::{
    Config, ConfigError, ControllerKind, Desired, LoopTiming, MassCheck, Quat, Status,
    TaskController, TickInput,
};

/// Which estimated model the controller gets.
#[derive(Clone, Copy, Debug)]
enum Estimate {
    True,
    /// One link with negative mass and inertia: `M` indefinite at many postures.
    OneNegative(usize),
    /// Every link negated: `M` negative definite everywhere.
    AllNegative,
}

fn estimated<T: Real>(e: Estimate) -> Model<T, 7> {
    let m = Model::<T, 7>::new(&SARCOS_MASTER_ARM).unwrap();
    let neg =
        |i: &Inertia<T>| Inertia { m: -i.m * T::c(3.0), h: -i.h * T::c(3.0), I: -i.I * T::c(3.0) };
    let mut inertias = *m.inertias();
    match e {
        Estimate::True => {}
        Estimate::OneNegative(k) => inertias[k] = neg(&inertias[k]),
        Estimate::AllNegative => inertias = inertias.map(|i| neg(&i)),
    }
    m.with_inertias_unchecked(inertias)
}

fn magnitude() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![Just(1.0), Just(1e-300), Just(1e3), Just(1e30), Just(1e150), Just(1e300)]
}

fn vec7() -> impl Strategy<Value = V7> {
    (prop::array::uniform7(-3.0..3.0f64), magnitude()).prop_map(|(v, s)| V7::from(v) * s)
}

fn posture() -> impl Strategy<Value = V7> {
    let straight = prop::array::uniform7(-3.0..3.0f64).prop_map(|v| {
        let mut q = V7::from(v);
        // Elbow and wrist straight: the arm is stretched, J loses rank.
        q[3] = 0.0;
        q[5] = 0.0;
        q[6] = 0.0;
        q
    });
    prop_oneof![Just(V7::zeros()), straight, vec7()]
}

/// Desired states scaled by `magnitude`.
fn desired(magnitude: impl Strategy<Value = f64> + Clone) -> impl Strategy<Value = Desired<f64>> {
    (
        prop::array::uniform3(-1.0..1.0f64),
        magnitude.clone(),
        prop::array::uniform4(-1.0..1.0f64),
        magnitude,
    )
        .prop_map(|(p, s, a, sq)| {
            let v = Vec3::from(p) * s;
            let quat = Quat::new(a[0] + 1e-3, a[1], a[2], a[3]);
            let quat = Quat::new(quat.w * sq, quat.x * sq, quat.y * sq, quat.z * sq);
            Desired { p: v, p_dot: v * 0.5, p_ddot: -v, quat, w: v * 0.3, w_dot: v * 2.0 }
        })
}

fn estimate() -> impl Strategy<Value = Estimate> {
    prop_oneof![
        Just(Estimate::True),
        (0usize..7).prop_map(Estimate::OneNegative),
        Just(Estimate::AllNegative)
    ]
}

/// One case: the estimated model, `q`, `qd`, the desired state, the period, the mass check
/// (`WhenInverted` if set) and whether the inputs are ordinary (the true model, unit
/// magnitudes, a 1 ms period), on which the law itself must run.
type Case = (Estimate, V7, V7, Desired<f64>, f64, bool, bool);

/// Half the cases at every extreme of [`estimate`], [`posture`], [`vec7`], [`desired`] and
/// the period, half ordinary.
fn cases() -> impl Strategy<Value = Case> {
    let dt = prop_oneof![Just(1e-3), Just(1e-9), Just(1e9)];
    let extreme = (estimate(), posture(), vec7(), desired(magnitude()), dt, any::<bool>())
        .prop_map(|(e, q, qd, d, dt, w)| (e, q, qd, d, dt, w, false));
    let unit = || prop::array::uniform7(-3.0..3.0f64).prop_map(V7::from);
    let ordinary = (unit(), unit(), desired(Just(1.0)), any::<bool>())
        .prop_map(|(q, qd, d, w)| (Estimate::True, q, qd, d, 1e-3, w, true));
    prop_oneof![extreme, ordinary]
}

/// Ticks of [`all_finite`], and those on which the law ran (not the safe torque): the final
/// filter and saturation make every output finite and bounded, so only those test the law.
#[derive(Default)]
struct Ticks {
    all: u32,
    law: u32,
}

/// Three ticks (so integrators and differentiators run) of every controller; all outputs
/// finite and within limits; counted in `ticks`.
fn all_finite<T: Real, const M: usize>(
    (e, q, qd, d, dt, _, _): &Case,
    check: MassCheck,
    ticks: &mut Ticks,
) -> Result<(), TestCaseError> {
    let (e, dt) = (*e, *dt);
    let model = estimated::<T>(e);
    let conv = |v: &V7| SVector::<T, 7>::from_fn(|i, _| T::c(v[i]));
    let c3 = |v: &Vec3<f64>| Vec3::new(T::c(v.x), T::c(v.y), T::c(v.z));
    let dq = Quat::new(T::c(d.quat.w), T::c(d.quat.x), T::c(d.quat.y), T::c(d.quat.z));
    let desired = Desired {
        p: c3(&d.p),
        p_dot: c3(&d.p_dot),
        p_ddot: c3(&d.p_ddot),
        quat: dq,
        w: c3(&d.w),
        w_dot: c3(&d.w_dot),
    };
    let input = TickInput { q: conv(q), qd: conv(qd), reference: desired };
    let true_model = estimated::<T>(Estimate::True);
    let mut cfg = Config::high(&true_model, &conv(&q0()), &LoopTiming::builtin_hydraulic());
    cfg.mass_check = check;
    let mut data = Data::new();
    for kind in ControllerKind::ALL {
        for derivs in
            [taskspace_control::Derivatives::Analytic, taskspace_control::Derivatives::Numerical]
        {
            if derivs == taskspace_control::Derivatives::Numerical && kind != ControllerKind::C3 {
                continue;
            }
            cfg.hhs_derivatives = derivs;
            let mut c = TaskController::<T, 7, M>::new(kind, cfg).unwrap();
            c.engage(&input.q, &input.qd);
            for _ in 0..3 {
                let out = c.tick(&model, &mut data, &input, T::c(dt));
                ticks.all += 1;
                ticks.law += u32::from(!out.status.is_safe_torque());
                for i in 0..7 {
                    let t = out.tau[i];
                    prop_assert!(
                        t.finite() && t.abs() <= model.tau_max()[i],
                        "{kind:?} {e:?} {:?}",
                        out
                    );
                }
                if matches!(e, Estimate::AllNegative)
                    && (check == MassCheck::Always || kind.inverts_mass())
                {
                    prop_assert!(
                        out.status.contains(Status::MODEL_FAULT)
                            || out.status.contains(Status::INPUT_FAULT)
                    );
                }
            }
        }
    }
    Ok(())
}

/// Runs `case` on [`cases`]; the ticks of the extreme and of the ordinary cases.
fn run_cases(case: impl Fn(&Case, &mut Ticks) -> Result<(), TestCaseError>) -> [Ticks; 2] {
    let ticks = std::cell::RefCell::new([Ticks::default(), Ticks::default()]);
    proptest::test_runner::TestRunner::new(prop_cfg(192))
        .run(&cases(), |c| case(&c, &mut ticks.borrow_mut()[usize::from(c.6)]))
        .unwrap();
    ticks.into_inner()
}

/// The law ran on every tick of the ordinary cases (and there were some).
fn law_ran_on_ordinary_inputs([extreme, ordinary]: &[Ticks; 2]) {
    println!("the law ran on {} of {} ticks at the extremes", extreme.law, extreme.all);
    assert!(
        ordinary.all > 0 && ordinary.law == ordinary.all,
        "law ran on {} of {} ordinary ticks",
        ordinary.law,
        ordinary.all
    );
}

#[test]
fn finite_for_every_finite_input_f64() {
    law_ran_on_ordinary_inputs(&run_cases(|c, ticks| {
        let check = if c.5 { MassCheck::WhenInverted } else { MassCheck::Always };
        all_finite::<f64, 3>(c, check, ticks)?;
        all_finite::<f64, 6>(c, check, ticks)
    }));
}

#[test]
fn finite_for_every_finite_input_f32() {
    // Magnitudes beyond f32's range become infinities on conversion: the input checks see
    // them.
    law_ran_on_ordinary_inputs(&run_cases(|c, ticks| {
        all_finite::<f32, 3>(c, MassCheck::Always, ticks)?;
        all_finite::<f32, 6>(c, MassCheck::Always, ticks)
    }));
}

fn healthy_input() -> (Model<f64, 7>, TickInput<f64, 7>) {
    let model = sarcos_limited();
    let q = q0();
    let (p, a) = ee_pose(&model, &q);
    (model, TickInput { q, qd: V7::repeat(0.1), reference: Desired::hold(p, a) })
}

#[test]
fn not_engaged_gives_gravity_compensation_with_damping() {
    let (model, input) = healthy_input();
    let cfg = Config::high(&model, &input.q, &LoopTiming::builtin_hydraulic());
    let mut c = TaskController::<f64, 7, 6>::new(ControllerKind::C5, cfg).unwrap();
    let out = c.tick(&model, &mut Data::new(), &input, 1e-3);
    assert_eq!(out.status, Status::NOT_ENGAGED);
    let g = *gravity(&model, &mut Data::new(), &input.q);
    let expect = g - cfg.joint.ksafe.component_mul(&input.qd);
    assert!((out.tau - expect).norm() < 1e-12);
    assert!(!c.is_engaged());
}

#[test]
fn input_faults_then_restart() {
    let (model, input) = healthy_input();
    let cfg = Config::high(&model, &input.q, &LoopTiming::builtin_hydraulic());
    let mut data = Data::new();
    let mut c = TaskController::<f64, 7, 6>::new(ControllerKind::C1, cfg).unwrap();
    c.engage(&input.q, &input.qd);
    let ok = c.tick(&model, &mut data, &input, 1e-3);
    assert!(!ok.status.is_safe_torque() && !ok.status.contains(Status::RESTARTED));
    let mut bad = input;
    bad.q[2] = f64::NAN;
    let out = c.tick(&model, &mut data, &bad, 1e-3);
    assert!(out.status.contains(Status::INPUT_FAULT) && out.tau.iter().all(|x| x.is_finite()));
    // Gravity is dropped with a NaN posture; the damping stays.
    assert!((out.tau + cfg.joint.ksafe.component_mul(&input.qd)).norm() < 1e-12);
    let mut bad = input;
    bad.reference.quat = Quat::new(0.0, 0.0, 0.0, 0.0);
    assert!(c.tick(&model, &mut data, &bad, 1e-3).status.contains(Status::INPUT_FAULT));
    for dt in [0.0, -1e-3, f64::INFINITY, f64::NAN] {
        assert!(c.tick(&model, &mut data, &input, dt).status.contains(Status::INPUT_FAULT));
    }
    // Back to healthy input: the controller restarts bumplessly from the measured state.
    let mut moved = input;
    moved.q[0] += 0.1;
    let out = c.tick(&model, &mut data, &moved, 1e-3);
    assert!(out.status.contains(Status::RESTARTED) && !out.status.is_safe_torque());
    assert!((c.q_r() - moved.q).norm() < 1e-2, "q_r restarted near the measured q");
    assert!(!c.tick(&model, &mut data, &moved, 1e-3).status.contains(Status::RESTARTED));
}

#[test]
fn tick_fixed_to_its_own_kind_is_tick_and_to_another_an_input_fault() {
    let (model, input) = healthy_input();
    let cfg = Config::high(&model, &input.q, &LoopTiming::builtin_hydraulic());
    let mut a = TaskController::<f64, 7, 6>::new(ControllerKind::C5, cfg).unwrap();
    a.engage(&input.q, &input.qd);
    let mut b = a;
    let (mut da, mut db) = (Data::new(), Data::new());
    for _ in 0..3 {
        let x = a.tick(&model, &mut da, &input, 1e-3);
        let y = b.tick_fixed::<5>(&model, &mut db, &input, 1e-3);
        assert_eq!(x, y);
        assert!(!x.status.is_safe_torque());
    }
    let out = b.tick_fixed::<4>(&model, &mut db, &input, 1e-3);
    assert!(out.status.contains(Status::INPUT_FAULT) && out.tau.iter().all(|x| x.is_finite()));
}

#[test]
fn indefinite_mass_is_a_model_fault_unless_only_multiplied() {
    let (_, input) = healthy_input();
    let model = estimated::<f64>(Estimate::AllNegative);
    let cfg = Config::high(&sarcos(), &input.q, &LoopTiming::builtin_hydraulic());
    for kind in ControllerKind::ALL {
        for check in [MassCheck::Always, MassCheck::WhenInverted] {
            let mut cfg = cfg;
            cfg.mass_check = check;
            let mut c = TaskController::<f64, 7, 3>::new(kind, cfg).unwrap();
            c.engage(&input.q, &input.qd);
            let out = c.tick(&model, &mut Data::new(), &input, 1e-3);
            let fault = check == MassCheck::Always || kind.inverts_mass();
            assert_eq!(out.status.contains(Status::MODEL_FAULT), fault, "{kind:?} {check:?}");
            assert!(out.tau.iter().all(|x| x.is_finite()));
        }
    }
}

#[test]
fn exactly_singular_posture_is_damped() {
    let model = sarcos();
    let q = V7::zeros();
    let (p, a) = ee_pose(&model, &q);
    let d = Desired::hold(p + Vec3::new(0.0, 0.0, -0.1), a);
    let input = TickInput { q, qd: V7::zeros(), reference: d };
    let cfg = Config::high(&model, &q0(), &LoopTiming::builtin_hydraulic());
    for kind in ControllerKind::ALL {
        let mut c = TaskController::<f64, 7, 6>::new(kind, cfg).unwrap();
        c.engage(&q, &input.qd);
        let out = c.tick(&model, &mut Data::new(), &input, 1e-3);
        assert!(
            out.status.contains(Status::DAMPED) && !out.status.is_fault(),
            "{kind:?} {:?}",
            out.status
        );
        assert!(out.tau.iter().all(|x| x.is_finite()));
        // Without damping the singular posture cannot be inverted: a fault, not a NaN.
        let mut undamped = cfg;
        undamped.damping.lambda_max = 0.0;
        let mut c = TaskController::<f64, 7, 6>::new(kind, undamped).unwrap();
        c.engage(&q, &input.qd);
        let out = c.tick(&model, &mut Data::new(), &input, 1e-3);
        assert!(out.status.contains(Status::MODEL_FAULT), "{kind:?} {:?}", out.status);
    }
}

#[test]
fn saturation_is_reported() {
    let (model, mut input) = healthy_input();
    input.reference.p += Vec3::new(3.0, 3.0, 3.0);
    let cfg = Config::high(&model, &input.q, &LoopTiming::builtin_hydraulic());
    let mut c = TaskController::<f64, 7, 3>::new(ControllerKind::C6, cfg).unwrap();
    c.engage(&input.q, &input.qd);
    let out = c.tick(&model, &mut Data::new(), &input, 1e-3);
    assert!(out.status.contains(Status::SATURATED));
    assert!((0..7).all(|i| out.tau[i].abs() <= model.tau_max()[i]));
    assert!((0..7).any(|i| out.tau[i].abs() == model.tau_max()[i]));
}

#[test]
fn kinds_and_configs() {
    for (i, k) in ControllerKind::ALL.iter().enumerate() {
        assert_eq!(k.number() as usize, i + 1);
        assert_eq!(ControllerKind::from_number(k.number()), Some(*k));
    }
    assert_eq!(ControllerKind::from_number(0), None);
    assert_eq!(ControllerKind::from_number(9), None);
    let model = sarcos();
    let good = Config::high(&model, &q0(), &LoopTiming::builtin_hydraulic());
    assert!(
        good.validate().is_ok()
            && Config::low(&model, &q0(), &LoopTiming::builtin_hydraulic()).validate().is_ok()
    );
    let mut bad = good;
    bad.acc.kp = -1.0;
    assert_eq!(TaskController::<f64, 7, 3>::new(ControllerKind::C4, bad).err(), Some(ConfigError));
    let mut bad = good;
    bad.null.q_rest[3] = f64::NAN;
    assert!(bad.validate().is_err());
    let mut bad = good;
    bad.cutoff_hz = Some(0.0);
    assert!(bad.validate().is_err());
    // SPEC sec. 7 numbers.
    assert_eq!((good.vel.kp, good.vel.ko, good.acc.kp, good.acc.ko), (10.0, 50.0, 50.0, 1000.0));
    assert!(
        (good.acc.kd - 50f64.sqrt()).abs() < 1e-15 && (good.acc.kwo - 1000f64.sqrt()).abs() < 1e-12
    );
    assert_eq!((good.hhs.ko, good.hhs.kwo), (400.0, 20.0));
    let low = Config::low(&model, &q0(), &LoopTiming::builtin_hydraulic());
    assert_eq!(
        (low.vel.kp, low.vel.ko, low.acc.kp, low.acc.kd, low.acc.ko),
        (5.0, 25.0, 25.0, 5.0, 500.0)
    );
}

#[test]
fn position_task_ignores_orientation_inputs() {
    let (model, mut input) = healthy_input();
    input.reference.quat = Quat::new(0.0, 0.0, 0.0, 0.0);
    input.reference.w = Vec3::new(f64::NAN, 0.0, 0.0);
    let cfg = Config::high(&model, &input.q, &LoopTiming::builtin_hydraulic());
    let mut c3 = TaskController::<f64, 7, 3>::new(ControllerKind::C4, cfg).unwrap();
    c3.engage(&input.q, &input.qd);
    assert!(!c3.tick(&model, &mut Data::new(), &input, 1e-3).status.is_fault());
    let mut c6 = TaskController::<f64, 7, 6>::new(ControllerKind::C4, cfg).unwrap();
    c6.engage(&input.q, &input.qd);
    assert!(c6.tick(&model, &mut Data::new(), &input, 1e-3).status.contains(Status::INPUT_FAULT));
}
