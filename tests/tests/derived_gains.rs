//! The gains derived from the arm ([`taskspace_control::derive()`]) and the setup check
//! ([`taskspace_control::check()`]) on the built-in arm and the Panda, with the fastest modes
//! checked against nalgebra's eigenvalues.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]

use nalgebra::{SMatrix, SVector};
use rbd_dynamics::io::urdf;
use rbd_dynamics::{crba, robots::SARCOS_MASTER_ARM, Data, Dynamics, Model};
use std::path::PathBuf;
use taskspace_control::margin::{phase_margin, required_margin};
use taskspace_control::{
    check, derive, joint_inertia, modes, Config, LoopTiming, MarginError, ALPHA,
    JOINT_COUPLING_MAX, JOINT_KD, JOINT_KP, NULL_KD, SAFE_KD,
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
        let exact = lambda_max(&(P * Minv * P)).max(lambda_max(&dynamic));
        let mu = modes::null(&M, &Jp).unwrap().mu;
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
fn the_null_space_inertia_is_the_stiffest_within_the_margin() {
    let timing = LoopTiming::builtin_hydraulic();
    let req = required_margin::<f64>();
    for (model, q) in [sarcos(), panda()] {
        let g = derive(&model, &q, &timing);
        let M = mass(&model, &q);
        let Jp = model.jacobian(&mut Data::new(), &q).fixed_rows::<3>(0).into_owned();
        let mu = modes::null(&M, &Jp).unwrap().mu;
        let at = |d: f64| phase_margin(d * mu, ALPHA, NULL_KD, &timing).unwrap();
        assert!(at(g.null_inertia) >= req - 1e-12, "{}", at(g.null_inertia));
        assert!(at(1.001 * g.null_inertia) < req);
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
        soft.null_inertia < 0.5 * heavy.null_inertia,
        "{} {}",
        soft.null_inertia,
        heavy.null_inertia
    );
    let cfg = Config::high(&light, &q, &timing);
    assert!(check(&cfg, &light, &q, &timing).is_ok());
}

#[test]
fn setup_refuses_a_loop_outside_the_margin_and_names_it() {
    let timing = LoopTiming::builtin_hydraulic();
    let (model, q) = sarcos();
    for cfg in [Config::high(&model, &q, &timing), Config::low(&model, &q, &timing)] {
        let m = check(&cfg, &model, &q, &timing).unwrap();
        assert!(m.least().unwrap().margin >= 25f64.to_radians());
    }
    let mut stiff = Config::high(&model, &q, &timing);
    stiff.joint.kqd *= 4.0;
    stiff.joint.kqp *= 4.0;
    let err = check(&stiff, &model, &q, &timing).unwrap_err();
    let text = err.to_string();
    assert!(
        text.starts_with("joint loop (controllers 1, 2) is outside the stability margin"),
        "{text}"
    );
    assert!(text.contains("mostly joint 6") && text.contains("25 deg are required"), "{text}");
    let mut fast = Config::high(&model, &q, &timing);
    fast.null.inertia *= 3.0;
    let err = check(&fast, &model, &q, &timing).unwrap_err().to_string();
    assert!(err.starts_with("null space (controllers 5-7)"), "{err}");
    let bad = LoopTiming { actuator_hz: f64::NAN, ..timing };
    assert_eq!(
        check(&Config::high(&model, &q, &timing), &model, &q, &bad),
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
    let m = check(&cfg, &bad, &q, &timing).unwrap();
    assert!(m.loops[0].is_none() && m.loops[2].is_none() && m.loops[5].is_some());
}
