//! The gains derived from the arm ([`taskspace_control::derive()`]) and the setup check
//! ([`taskspace_control::check()`]) on the built-in arm and the Panda, with the fastest modes
//! checked against nalgebra's eigenvalues.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]

use nalgebra::{SMatrix, SVector};
use rbd_dynamics::io::urdf;
use rbd_dynamics::{crba, robots::SARCOS_MASTER_ARM, Data, Dynamics, Model};
use std::path::PathBuf;
use taskspace_control::margin::{phase_margin, reference_margin, required_margin};
use taskspace_control::sag::null_sag;
use taskspace_control::{
    check, derive, joint_inertia, margins, modes, Config, ControllerKind, LoopTiming, MarginError,
    ALPHA, JOINT_COUPLING_MAX, JOINT_KD, JOINT_KP, NULL_INERTIA_FRACTION, NULL_KD, SAFE_KD,
    SOFT_LIMIT_HZ,
};

type M7 = SMatrix<f64, 7, 7>;
type V7 = SVector<f64, 7>;

fn sarcos() -> (Model<f64, 7>, V7) {
    let q = V7::from([30.0, 10.0, 0.0, 90.0, 0.0, 0.0, 0.0f64].map(f64::to_radians));
    (Model::<f64, 7>::new(&SARCOS_MASTER_ARM).unwrap(), q)
}

fn panda() -> (Model<f64, 7>, V7) {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/panda.urdf");
    let panda = Model::<f64, 7>::new(&urdf::load::<7>(p, "panda_hand_tcp").unwrap().spec).unwrap();
    let q = V7::from([30.5, 54.6, 11.5, -95.5, 81.8, 95.3, 52.4f64].map(f64::to_radians));
    (panda, q)
}

fn lambda_max(A: &M7) -> f64 {
    A.complex_eigenvalues().iter().map(|c| c.re).fold(0.0, f64::max)
}

fn mass(model: &Model<f64, 7>, q: &V7) -> M7 {
    *crba::crba(model, &mut Data::new(), q)
}

#[test]
fn modes_match_the_eigenvalues() {
    for (model, q) in [sarcos(), panda()] {
        let M = mass(&model, &q);
        let d = joint_inertia(&model, &q);
        let mu = modes::joint(&M, &d).unwrap().mu;
        let exact = lambda_max(&(M.try_inverse().unwrap() * M7::from_diagonal(&d)));
        assert!((mu - exact).abs() < 1e-9 * exact, "{mu} {exact}");

        let J = *model.jacobian(&mut Data::new(), &q);
        let Jp = J.fixed_rows::<3>(0).into_owned();
        let Minv = M.try_inverse().unwrap();
        let P = M7::identity() - Jp.transpose() * (Jp * Jp.transpose()).try_inverse().unwrap() * Jp;
        let X = Minv * Jp.transpose();
        let dynamic = Minv - X * (Jp * X).try_inverse().unwrap() * X.transpose();
        let exact = lambda_max(&(P * Minv * P));
        let mu = modes::null_kinematic(&M, &Jp).unwrap().mu;
        assert!((mu - exact).abs() < 1e-7 * exact, "{mu} {exact}");
        let exact = lambda_max(&(dynamic * M7::from_diagonal(&d)));
        let mu = modes::null_consistent(&M, &Jp, &d).unwrap().mu;
        assert!((mu - exact).abs() < 1e-7 * exact, "{mu} {exact}");
    }
}

#[test]
fn the_built_in_arm_keeps_its_joint_gains_and_the_panda_is_scaled_to_the_margin() {
    let timing = LoopTiming::builtin_hydraulic();
    let req = required_margin::<f64>();
    let (model, q) = sarcos();
    let d = joint_inertia(&model, &q);
    let g = derive(&model, &q, &timing);
    assert_eq!(g.joint_fit.scale, Some(1.0));
    assert_eq!(
        (g.joint.kqp, g.joint.kqd, g.joint.ksafe),
        (d * JOINT_KP, d * JOINT_KD, d * SAFE_KD)
    );
    assert!(g.joint_fit.margin.unwrap() > req);

    let (model, q) = panda();
    let g = derive(&model, &q, &timing);
    let s = g.joint_fit.scale.unwrap();
    assert!(s < 0.5, "{s}");
    let D = g.joint.kqd / JOINT_KD;
    let M = mass(&model, &q);
    let mu = lambda_max(&(M.try_inverse().unwrap() * M7::from_diagonal(&D)));
    // The coupling bound holds it (the margin alone would allow more).
    assert!((mu - JOINT_COUPLING_MAX).abs() < 1e-6, "{mu}");
    assert!(phase_margin(mu, JOINT_KP, JOINT_KD, &timing).unwrap() > req);
    // With a slower loop the margin binds instead.
    let slow = LoopTiming { actuator_hz: 20.0, ..timing };
    let g = derive(&model, &q, &slow);
    let D = g.joint.kqd / JOINT_KD;
    let mu = lambda_max(&(M.try_inverse().unwrap() * M7::from_diagonal(&D)));
    assert!(mu < JOINT_COUPLING_MAX, "{mu}");
    let pm = phase_margin(mu, JOINT_KP, JOINT_KD, &slow).unwrap();
    assert!((pm - req).abs() < 1e-6, "{pm}");
}

#[test]
fn the_velocity_reference_gets_the_fastest_null_space_rate_within_the_margin() {
    let timing = LoopTiming::builtin_hydraulic();
    let req = required_margin::<f64>();
    for (model, q) in [sarcos(), panda()] {
        let g = derive(&model, &q, &timing);
        let (mu, alpha_v) = (g.velocity_fit.mu, g.velocity_alpha);
        // The joint loop's fastest mode after its own scaling, as the check measures it.
        let D = g.joint.kqd / JOINT_KD;
        let exact = lambda_max(&(mass(&model, &q).try_inverse().unwrap() * M7::from_diagonal(&D)));
        assert!((mu - exact).abs() < 1e-6 * exact, "{mu} {exact}");
        assert!(alpha_v > 0.0 && alpha_v < ALPHA, "{alpha_v}");
        let at = reference_margin(mu, JOINT_KP, JOINT_KD, alpha_v, &timing).unwrap();
        assert!(at >= req && at - req < 1e-9, "{at}");
        assert!(reference_margin(mu, JOINT_KP, JOINT_KD, ALPHA, &timing).unwrap() < req);
        let cfg = Config::high(&model, &q, &timing);
        assert_eq!((cfg.null.alpha_velocity, cfg.null.alpha), (alpha_v, ALPHA));
        // The setup check measures the same loop: controllers 1 and 2 keep the margin.
        let m = margins(&cfg, &model, &q, &timing).unwrap();
        let joint = m.loops[0].unwrap();
        assert!((joint.margin - at).abs() < 1e-6, "{} {at}", joint.margin);
    }
}

#[test]
fn the_soft_limits_are_the_stiffest_within_the_margin() {
    let timing = LoopTiming::builtin_hydraulic();
    let req = required_margin::<f64>();
    let wl = 2.0 * std::f64::consts::PI * SOFT_LIMIT_HZ;
    for (model, q) in [sarcos(), panda()] {
        let g = derive(&model, &q, &timing);
        let d = joint_inertia(&model, &q);
        let mu = g.limit_fit.mu;
        // As designed (5 Hz on each joint's own inertia) the coupled mode has no margin.
        assert!(phase_margin(mu, wl * wl, 2.0 * wl, &timing).unwrap() < 0.0);
        let s = g.limit_fit.scale.unwrap();
        assert!(s > 0.0 && s < 1.0, "{s}");
        let at = phase_margin(s * mu, wl * wl, 2.0 * wl, &timing).unwrap();
        assert!(at >= req && at - req < 1e-9, "{at}");
        assert_eq!((g.joint.klimit, g.joint.dlimit), (d * s * (wl * wl), d * s * (wl + wl)));
        let cfg = Config::high(&model, &q, &timing);
        let m = margins(&cfg, &model, &q, &timing).unwrap();
        let limits = m.loops[2].unwrap();
        assert_eq!(limits.name, "soft joint limits");
        assert!((limits.margin - at).abs() < 1e-6, "{} {at}", limits.margin);
    }
}

#[test]
fn the_null_space_inertias_are_the_stiffest_within_the_margin() {
    let timing = LoopTiming::builtin_hydraulic();
    let req = required_margin::<f64>();
    for (model, q) in [sarcos(), panda()] {
        let g = derive(&model, &q, &timing);
        let M = mass(&model, &q);
        let Jp = model.jacobian(&mut Data::new(), &q).fixed_rows::<3>(0).into_owned();
        // Controller 5: the scalar `d` exactly at the margin.
        let mu = modes::null_kinematic(&M, &Jp).unwrap().mu;
        let at = |d: f64| phase_margin(d * mu, ALPHA, NULL_KD, &timing).unwrap();
        let d5 = g.kinematic_inertia;
        assert!(at(d5) >= req - 1e-12, "{}", at(d5));
        assert!(at(1.001 * d5) < req);
        // Controller 7: its share of each joint's inertia (and at least `d`), scaled to the
        // margin only where that share would leave it.
        let d = joint_inertia(&model, &q);
        let share = d.map(|x| (x * NULL_INERTIA_FRACTION).max(d5));
        let s = g.decoupled_fit.scale.unwrap();
        assert!((g.decoupled_inertia - share * s).norm() <= 1e-12 * share.norm());
        let pm = |dn: &V7| {
            let mu = modes::null_consistent(&M, &Jp, dn).unwrap().mu;
            phase_margin(mu, ALPHA, NULL_KD, &timing).unwrap()
        };
        assert!(pm(&g.decoupled_inertia) >= req - 1e-9);
        assert!(s == 1.0 || pm(&(g.decoupled_inertia * 1.001)) < req, "{s}");
        // Controller 6: at least controller 7's before scaling, and within the margin.
        assert!(pm(&g.osc_inertia) >= req - 1e-9);
    }
}

#[test]
fn the_sag_solves_the_linearised_balance_of_controller_6() {
    // `P (alpha D_n t dq + g(q + t dq)) = (1 - t) P g(q) + O(t^2)`.
    for (model, q) in [sarcos(), panda()] {
        let g = derive(&model, &q, &LoopTiming::builtin_hydraulic());
        let Jp = model.jacobian(&mut Data::new(), &q).fixed_rows::<3>(0).into_owned();
        let kw = V7::repeat(1.0);
        let dq = null_sag(&model, &q, &Jp, ALPHA, &kw, &g.osc_inertia).unwrap();
        let P = M7::identity() - Jp.transpose() * (Jp * Jp.transpose()).try_inverse().unwrap() * Jp;
        assert!((Jp * dq).norm() < 1e-9 * dq.norm(), "the sag moves the hand");
        let grav = |x: &V7| *Dynamics::gravity(&model, &mut Data::new(), x);
        let base = (P * grav(&q)).norm();
        for t in [1e-3, 1e-2] {
            let x = q + dq * t;
            let r = P * (g.osc_inertia.component_mul(&(dq * t)) * ALPHA + grav(&x));
            let err = (r.norm() - (1.0 - t) * base).abs();
            assert!(err < 20.0 * t * t * base + 1e-9, "{t}: {err} of {base}");
        }
    }
}

#[test]
fn controller_6_is_refused_where_gravity_sinks_its_null_space_into_a_limit() {
    let timing = LoopTiming::builtin_hydraulic();
    let (model, q) = sarcos();
    let cfg = Config::high(&model, &q, &timing);
    assert!(check(&cfg, &model, &q, &timing, ControllerKind::C6).is_ok());
    // The same arm with every joint's range cut to 10 mrad around the start posture: the
    // sag (tens of mrad on some joint) reaches a limit.
    let mut spec = SARCOS_MASTER_ARM;
    for (j, qi) in spec.joints.iter_mut().zip(q.iter()) {
        (j.q_min, j.q_max) = (qi - 0.01, qi + 0.01);
    }
    let tight = Model::<f64, 7>::new(&spec).unwrap();
    let soft = Config::high(&tight, &q, &timing);
    let err = check(&soft, &tight, &q, &timing, ControllerKind::C6).unwrap_err();
    let text = err.to_string();
    assert!(text.starts_with("the null space of controller 6"), "{text}");
    assert!(text.contains("into the limit of joint"), "{text}");
    let model = tight;
    // The other controllers do not run that null space.
    for kind in ControllerKind::ALL.into_iter().filter(|k| *k != ControllerKind::C6) {
        assert!(check(&soft, &model, &q, &timing, kind).is_ok(), "{kind:?}");
    }
}

#[test]
fn a_lighter_wrist_gets_a_softer_null_space() {
    let timing = LoopTiming::builtin_hydraulic();
    let (model, q) = sarcos();
    let mut spec = SARCOS_MASTER_ARM;
    let last = spec.joints.len() - 1;
    spec.joints[last].mass *= 0.1;
    spec.joints[last].inertia_com = spec.joints[last].inertia_com.map(|r| r.map(|x| 0.01 * x));
    let light = Model::<f64, 7>::new(&spec).unwrap();
    let (heavy, soft) = (derive(&model, &q, &timing), derive(&light, &q, &timing));
    assert!(
        soft.kinematic_inertia < 0.5 * heavy.kinematic_inertia,
        "{} {}",
        soft.kinematic_inertia,
        heavy.kinematic_inertia
    );
    let cfg = Config::high(&light, &q, &timing);
    for kind in ControllerKind::ALL {
        assert!(check(&cfg, &light, &q, &timing, kind).is_ok(), "{kind:?}");
    }
}

#[test]
fn setup_refuses_a_loop_outside_the_margin_and_names_it() {
    let timing = LoopTiming::builtin_hydraulic();
    let (model, q) = sarcos();
    for cfg in [Config::high(&model, &q, &timing), Config::low(&model, &q, &timing)] {
        for kind in ControllerKind::ALL {
            let m = check(&cfg, &model, &q, &timing, kind).unwrap();
            assert!(m.least(kind).unwrap().margin >= 25f64.to_radians());
        }
    }
    let mut stiff = Config::high(&model, &q, &timing);
    stiff.joint.kqd *= 4.0;
    stiff.joint.kqp *= 4.0;
    let err = check(&stiff, &model, &q, &timing, ControllerKind::C1).unwrap_err();
    let text = err.to_string();
    assert!(
        text.starts_with("joint loop (controllers 1, 2) is outside the stability margin"),
        "{text}"
    );
    assert!(text.contains("mostly joint 6") && text.contains("25 deg are required"), "{text}");
    // Controllers 3-8 do not run the joint loop.
    assert!(check(&stiff, &model, &q, &timing, ControllerKind::C5).is_ok());
    let mut fast = Config::high(&model, &q, &timing);
    fast.null.inertia *= 30.0;
    let err = check(&fast, &model, &q, &timing, ControllerKind::C7).unwrap_err().to_string();
    assert!(err.starts_with("null space (controller 7)"), "{err}");
    let bad = LoopTiming { actuator_hz: f64::NAN, ..timing };
    assert_eq!(
        margins(&Config::high(&model, &q, &timing), &model, &q, &bad),
        Err(MarginError::Unusable)
    );
}

#[test]
fn an_indefinite_model_is_left_to_the_mass_check() {
    let timing = LoopTiming::builtin_hydraulic();
    let (model, q) = sarcos();
    let mut inertias = *model.inertias();
    inertias[6] = spatial_algebra::Inertia::from_com(
        0.2,
        spatial_algebra::Vec3::zeros(),
        spatial_algebra::Mat3::identity() * -0.01,
    );
    let bad = model.with_inertias_unchecked(inertias);
    let cfg = Config::high(&model, &q, &timing);
    let m = margins(&cfg, &bad, &q, &timing).unwrap();
    assert!(m.loops[..6].iter().all(Option::is_none) && m.loops[8].is_some());
}
