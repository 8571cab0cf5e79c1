//! The torque loop against a simulated linear valve-chamber plant: gains, anti-windup, faults.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use taskspace_torque::{ActuatorModel, Gains, JointTorqueLoop, LoopConfig, Status, TorqueInput};

fn model() -> ActuatorModel<f64> {
    ActuatorModel {
        displacement: 1.1e-5,
        chamber_volume: 2.0e-5,
        bulk_modulus: 1.0e9,
        flow_coefficient: 1.0e-8,
        supply_pressure: 20e6,
        tank_pressure: 0.2e6,
        leakage: 0.0,
        valve_bandwidth_hz: 250.0,
        rated_current: 0.01,
        tau_max: 150.0,
    }
}

fn input(tau_ref: f64, tau: f64) -> TorqueInput<f64> {
    TorqueInput { tau_ref, tau_measured: tau, velocity: 0.0, displacement: 1.1e-5, pressures: None }
}

#[test]
fn gains_follow_the_rule_and_bad_models_are_refused() {
    let m = model();
    let g = Gains::derive(&m, 5000.0).unwrap();
    let wc = 2.0 * core::f64::consts::PI * 62.5;
    assert!((g.crossover - wc).abs() < 1e-9);
    assert!((g.kp * m.plant_gain() / m.rated_current - wc).abs() < 1e-6 * wc);
    // Slow loop: the rate bounds the crossover.
    let slow = Gains::derive(&m, 500.0).unwrap();
    assert!((slow.crossover - 2.0 * core::f64::consts::PI * 25.0).abs() < 1e-9);
    let mut bad = m;
    bad.chamber_volume = 0.0;
    assert!(Gains::derive(&bad, 5000.0).is_err());
    bad = m;
    bad.tank_pressure = 30e6;
    assert!(Gains::derive(&bad, 5000.0).is_err());
}

/// Closed loop on the integrator plant `tau' = G x` with an instant valve: first-order
/// response with time constant `1 / w_c` (within the sampling error).
#[test]
fn closed_loop_on_the_integrator_plant_has_the_crossover_as_bandwidth() {
    let m = model();
    let g = Gains::derive(&m, 5000.0).unwrap();
    let mut cfg = LoopConfig::default_config();
    cfg.velocity_compensation = false;
    let mut l = JointTorqueLoop::new(m, g, cfg);
    let (mut tau, dt) = (0.0, l.period());
    let t63 = 1.0 / g.crossover;
    let mut t = 0.0;
    while t < t63 {
        let (i, s) = l.update(&input(10.0, tau));
        assert_eq!(s, Status::OK);
        tau += dt * m.plant_gain() * i / m.rated_current;
        t += dt;
    }
    // PI: slightly above 1 - 1/e.
    assert!(tau > 6.0 && tau < 7.5, "{tau}");
}

#[test]
fn anti_windup_and_faults() {
    let m = model();
    let g = Gains::derive(&m, 5000.0).unwrap();
    let mut l = JointTorqueLoop::new(m, g, LoopConfig::default_config());
    // A blocked valve (plant does not respond): saturation, then the fault after 0.2 s.
    let mut last = Status::OK;
    for _ in 0..1100 {
        let (i, s) = l.update(&input(100.0, 0.0));
        assert!(i.abs() <= m.rated_current);
        last = s;
    }
    assert!(last.contains(Status::SATURATED) && last.contains(Status::SATURATED_TOO_LONG));
    // The integral stayed bounded: once the error reverses, the current leaves the limit within a few ticks.
    let (i, _) = l.update(&input(0.0, 20.0));
    assert!(i < 0.0, "{i}");
    let (i, s) = l.update(&input(0.0, f64::NAN));
    assert_eq!((i, s), (0.0, Status::LOAD_CELL_RANGE));
    let (_, s) = l.update(&input(0.0, 1000.0));
    assert!(s.contains(Status::LOAD_CELL_RANGE));
    let (i, s) = l.update(&input(f64::INFINITY, 0.0));
    assert!(s.contains(Status::BAD_INPUT) && i == 0.0);
    let mut cfg = LoopConfig::default_config();
    cfg.pressure_feedback = true;
    let mut l = JointTorqueLoop::new(m, g, cfg);
    let mut inp = input(0.0, 0.0);
    inp.velocity = 1.0;
    inp.pressures = Some((f64::NAN, 1e6));
    let (i_nan, s) = l.update(&inp);
    assert!(s.contains(Status::PRESSURE_RANGE));
    assert!((i_nan - g.kv).abs() < 1e-12 * g.kv);
    // Feedback at symmetric mid pressures equals the nominal compensation.
    let pm = 0.5 * (m.supply_pressure + m.tank_pressure);
    inp.pressures = Some((pm, pm));
    let (i_fb, s) = l.update(&inp);
    assert_eq!(s, Status::OK);
    assert!((i_fb - g.kv).abs() < 1e-9 * g.kv, "{i_fb} {}", g.kv);
}

#[test]
fn nan_gains_centre_the_valve() {
    let m = model();
    let mut g = Gains::derive(&m, 5000.0).unwrap();
    g.kp = f64::NAN;
    let mut l = JointTorqueLoop::new(m, g, LoopConfig::default_config());
    let (i, s) = l.update(&input(10.0, 0.0));
    assert_eq!(i, 0.0);
    assert!(s.contains(Status::BAD_INPUT));
}

#[test]
fn builds_for_f32() {
    let m = model();
    let m32 = m.to_f32();
    let g32 = Gains::derive(&m32, 5000.0).unwrap();
    let g64 = Gains::derive(&m, 5000.0).unwrap();
    assert!(((g32.kp as f64) - g64.kp).abs() < 1e-5 * g64.kp);
}
