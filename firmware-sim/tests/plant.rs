//! The plant: agreement with the dynamics crate, energy conservation without friction and
#![allow(non_snake_case)]
//! actuation, friction and stop laws, and the stability margin of the explicit friction term.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use nalgebra::{SMatrix, SVector, Vector3};
use rbd_dynamics::{crba, rnea, Cholesky, Data};
use taskspace_sim::emulator::actuator::ActuatorParams;
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::emulator::noise::Rng;
use taskspace_sim::emulator::plant::{FrictionParams, Plant, StopParams};

fn locked_actuators() -> [ActuatorParams; 7] {
    [ActuatorParams { bandwidth_hz: 60.0, damping: 0.7, tau_max: 0.0, rate_max: 0.0 }; 7]
}

#[test]
fn plant_acceleration_agrees_with_crba_and_rnea() {
    let cfg = SimConfig::builtin();
    let a = Arm::builtin(&cfg).unwrap();
    let mut rng = Rng::new(99);
    let mut data = Data::new();
    for _ in 0..20 {
        let q = SVector::<f64, 7>::from_fn(|i, _| {
            rng.uniform_in(a.truth.q_min()[i], a.truth.q_max()[i])
        });
        let qd = SVector::<f64, 7>::from_fn(|_, _| rng.uniform_in(-2.0, 2.0));
        let tau = SVector::<f64, 7>::from_fn(|_, _| rng.uniform_in(-10.0, 10.0));
        let f = Vector3::new(rng.uniform_in(-20.0, 20.0), 0.0, rng.uniform_in(-20.0, 20.0));
        let mut p = Plant::new(a.truth, cfg.friction, cfg.actuators, 1e-3, q);
        p.qd = qd;
        p.f_ext = f;
        let qdd = p.acceleration(&tau);
        let M = *crba::crba(&a.truth, &mut data, &q);
        let nle = *rnea::nle(&a.truth, &mut data, &q, &qd);
        rbd_dynamics::kinematics::forward_kinematics(&a.truth, &mut data, &q);
        rbd_dynamics::jacobian::ee_jacobian(&a.truth, &mut data);
        let Jv: SMatrix<f64, 3, 7> = data.J.fixed_rows::<3>(0).into_owned();
        let fr = SVector::<f64, 7>::from_fn(|i, _| cfg.friction[i].torque(qd[i]));
        let rhs = tau - nle - fr + Jv.transpose() * f;
        let expected = Cholesky::factor(&M).unwrap().solve(&rhs);
        assert!((qdd - expected).norm() < 1e-8 * (1.0 + expected.norm()), "{qdd} vs {expected}");
    }
}

/// Largest energy error and largest kinetic energy of a free swing of `seconds`.
fn energy_drift(dt: f64, seconds: f64) -> (f64, f64) {
    let cfg = SimConfig::builtin();
    let a = Arm::builtin(&cfg).unwrap();
    let mut p = Plant::new(a.truth, [FrictionParams::none(); 7], locked_actuators(), dt, a.q0);
    let e0 = p.energy();
    let (mut worst, mut kinetic): (f64, f64) = (0.0, 0.0);
    let mut data = Data::new();
    for _ in 0..(seconds / dt) as usize {
        p.step(&[0.0; 7]);
        worst = worst.max((p.energy() - e0).abs());
        let M = *crba::crba(&p.model, &mut data, &p.q);
        kinetic = kinetic.max(0.5 * (p.qd.transpose() * M * p.qd)[(0, 0)]);
    }
    (worst, kinetic)
}

#[test]
fn energy_is_conserved_without_friction_or_actuation() {
    // The arm swings freely under gravity from the start posture for 0.5 s; the energy
    // error of semi-implicit Euler stays below 1% of the kinetic energy reached and halves
    // with the step (first order).
    let (coarse, _) = energy_drift(5e-4, 0.5);
    let (fine, kinetic) = energy_drift(2.5e-4, 0.5);
    assert!(kinetic > 1.0, "a real swing: {kinetic} J");
    assert!(fine < 0.01 * kinetic, "energy error {fine} J of {kinetic} J at 4 kHz");
    assert!(coarse / fine > 1.6 && coarse / fine < 2.5, "first order: {coarse} / {fine}");
}

#[test]
fn friction_law_hand_values() {
    let f = FrictionParams {
        viscous: 0.2,
        coulomb: 0.15,
        breakaway: 0.195,
        stribeck_velocity: 0.1,
        smoothing_velocity: 0.01,
    };
    assert_eq!(f.torque(0.0), 0.0);
    // Far above v_s and v_eps: b qd + F_c.
    assert!((f.torque(2.0) - (0.4 + 0.15)).abs() < 1e-12);
    assert!((f.torque(-2.0) + (0.4 + 0.15)).abs() < 1e-12);
    // At qd = v_s: the Stribeck term has decayed to 1/e.
    let expected = 0.02 + (0.15 + 0.045 * (-1.0f64).exp()) * (10.0f64).tanh();
    assert!((f.torque(0.1) - expected).abs() < 1e-12);
    assert_eq!(FrictionParams::none().torque(3.0), 0.0);
}

#[test]
fn stops_push_back_and_never_pull() {
    let s = StopParams { q_min: -1.0, q_max: 1.0, stiffness: 100.0, damping: 2.0 };
    assert_eq!(s.torque(0.5, 3.0), 0.0);
    assert!((s.torque(1.1, 0.0) + 10.0).abs() < 1e-12);
    assert!((s.torque(-1.1, -1.0) - 12.0).abs() < 1e-12);
    // Leaving the stop fast: the damper would pull, so the torque is clipped at zero.
    assert_eq!(s.torque(1.01, -10.0), 0.0);
}

#[test]
fn explicit_friction_is_stable() {
    // Largest eigenvalue of dt D^1/2 M^-1 D^1/2 with D = diag(F_s / v_eps + b), the slope of
    // the regularised friction at rest, at the start posture: explicit Euler on
    // `M qdd = -D qd` is stable below 2; require 1.
    let cfg = SimConfig::builtin();
    let a = Arm::builtin(&cfg).unwrap();
    let mut data = Data::new();
    let M = *crba::crba(&a.truth, &mut data, &a.q0);
    let Minv = Cholesky::factor(&M).unwrap().solve_mat(&SMatrix::<f64, 7, 7>::identity());
    let d = SVector::<f64, 7>::from_fn(|i, _| {
        let f = &cfg.friction[i];
        (f.breakaway / f.smoothing_velocity + f.viscous).sqrt()
    });
    let S =
        SMatrix::<f64, 7, 7>::from_diagonal(&d) * Minv * SMatrix::<f64, 7, 7>::from_diagonal(&d);
    let lmax = S.symmetric_eigenvalues().max();
    assert!(cfg.plant_dt() * lmax < 1.0, "dt * lambda_max = {}", cfg.plant_dt() * lmax);
}

#[test]
fn plant_holds_still_when_the_actuators_hold_gravity() {
    let cfg = SimConfig::builtin();
    let a = Arm::builtin(&cfg).unwrap();
    let mut p = Plant::new(a.truth, cfg.friction, cfg.actuators, cfg.plant_dt(), a.q0);
    let hold = p.actuators.tau;
    for _ in 0..400 {
        p.step(&hold);
    }
    assert!((p.q - a.q0).norm() < 1e-9, "drift {}", (p.q - a.q0).norm());
}

/// The built-in arm's plant takes the generated ABA, and its accelerations are the generic
/// ones to rounding (1e-9 relative); a perturbed arm keeps the generic.
#[test]
fn the_builtin_plant_runs_the_generated_aba() {
    use taskspace_sim::emulator::generated::generated_aba;
    let cfg = SimConfig::builtin();
    let a = Arm::builtin(&cfg).unwrap();
    assert!(generated_aba(&a.truth).is_some());
    let perturbed = taskspace_sim::emulator::perturb::perturb(&a.truth, 0.1, 1);
    assert!(generated_aba(&perturbed).is_none());
    let mut rng = Rng::new(5);
    for _ in 0..20 {
        let q = SVector::<f64, 7>::from_fn(|i, _| {
            rng.uniform_in(a.truth.q_min()[i], a.truth.q_max()[i])
        });
        let mut p = Plant::new(a.truth, cfg.friction, cfg.actuators, 1e-3, q);
        p.qd = SVector::from_fn(|_, _| rng.uniform_in(-2.0, 2.0));
        let tau = SVector::<f64, 7>::from_fn(|_, _| rng.uniform_in(-10.0, 10.0));
        let generic = p.acceleration(&tau);
        p.generated_aba = generated_aba(&a.truth);
        let generated = p.acceleration(&tau);
        let err = (generated - generic).abs().max() / generic.abs().max().max(1.0);
        assert!(err < 1e-9, "{err}: {generated:?} vs {generic:?}");
    }
}
