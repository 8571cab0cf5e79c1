//! The physical hydraulic actuator: parameter validation, convergence of the sub-stepped
//! integration in the step size, and the torque loop of `taskspace-torque` closed around it
//! (blocked-joint bandwidth against the linearised valve-chamber model; torque error under
//! imposed motion with and without velocity compensation).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use taskspace_sim::emulator::hydraulic::bench::{Bench, LinkLoad, Load};
use taskspace_sim::emulator::hydraulic::closed_loop::{bandwidth, run};
use taskspace_sim::emulator::hydraulic::defaults;
use taskspace_sim::emulator::hydraulic::linear::linearised;
use taskspace_sim::emulator::hydraulic::load_cell::LoadCell;
use taskspace_sim::emulator::hydraulic::{
    Geometry, HydraulicActuator, HydraulicParams, ParamError, SpoolModel,
};
use taskspace_torque::{Gains, JointTorqueLoop, LoopConfig};

const RATE: f64 = 5000.0;
const SUBSTEP: f64 = 1.0 / (RATE * 8.0);

fn shoulder() -> HydraulicParams {
    defaults::joint(150.0, 3.0, -1.0, 2.5)
}

fn torque_loop(p: &HydraulicParams, q: f64, vel: bool) -> JointTorqueLoop<f64> {
    torque_loop_for(p, q, 150.0, vel)
}

fn torque_loop_for(p: &HydraulicParams, q: f64, tau_max: f64, vel: bool) -> JointTorqueLoop<f64> {
    let m = linearised(p, q, tau_max);
    let g = Gains::derive(&m, RATE).unwrap();
    let mut cfg = LoopConfig::default_config();
    cfg.velocity_compensation = vel;
    JointTorqueLoop::new(m, g, cfg)
}

#[test]
fn invalid_parameters_are_refused_with_one_clear_error() {
    let p = shoulder();
    assert_eq!(p.validate(SUBSTEP), Ok(()));
    let mut bad = p;
    bad.hose_volume_a = 0.0;
    assert_eq!(bad.validate(SUBSTEP), Err(ParamError::NotPositive("hose_volume_a", 0.0)));
    bad = p;
    bad.oil_bulk_modulus = -1.0;
    assert!(matches!(bad.validate(SUBSTEP), Err(ParamError::NotPositive("oil_bulk_modulus", _))));
    bad = p;
    bad.geometry = Geometry::Lever {
        area_a: 0.0,
        area_b: 1e-4,
        base: [0.0, -0.3],
        link: [0.3, 0.0],
        offset_length: 0.3,
        stroke_length: 0.2,
    };
    assert!(matches!(bad.validate(SUBSTEP), Err(ParamError::NotPositive("area_a", _))));
    bad = p;
    bad.supply_pressure = 0.1e6;
    let e = bad.validate(SUBSTEP).unwrap_err();
    assert!(matches!(e, ParamError::Pressures { .. }));
    assert!(e.to_string().contains("supply"), "{e}");
    bad = p;
    bad.valve_bandwidth_hz = 5000.0;
    let e = bad.validate(SUBSTEP).unwrap_err();
    assert!(matches!(e, ParamError::ValveUnresolved { .. }), "{e}");
    assert!(e.to_string().contains("5000 Hz"), "{e}");
    // The same valve without dynamics needs no resolution.
    bad.spool = SpoolModel::Instant;
    assert_eq!(bad.validate(SUBSTEP), Ok(()));
    bad = p;
    bad.transition_pressure = 1e-3;
    assert!(matches!(bad.validate(SUBSTEP), Err(ParamError::PressureTooStiff { .. })));
    assert!(Bench::new(bad, Load::Blocked { q: 0.0 }, SUBSTEP, 0.0, 0.0).is_err());
    // The plant's linearly implicit step is L-stable: the same stiffness is no error there.
    assert_eq!(bad.validate_linearly_implicit(SUBSTEP), Ok(()));
    bad.valve_bandwidth_hz = 5000.0;
    assert!(matches!(
        HydraulicActuator::new(bad, SUBSTEP, 0.0, 0.0),
        Err(ParamError::ValveUnresolved { .. })
    ));
    bad = p;
    bad.hose_bulk_modulus = f64::INFINITY;
    assert_eq!(bad.validate(SUBSTEP), Ok(()));
}

/// A one-link arm driven through a smooth valve command: the end state's error against a
/// fine reference (a 64th of the finest step) shrinks by about 2^4 per halving of the sub-step (RK4), order >= 3.5.
#[test]
fn integration_converges_at_fourth_order() {
    let mut p = shoulder();
    p.seal_coulomb = 0.0;
    let link = LinkLoad { inertia: 0.4, mass_moment: 2.0, gravity: 9.81, damping: 0.1 };
    let end = |h: f64| {
        let mut b = Bench::new(p, Load::Link(link), h, 0.3, 2.0 * 9.81 * 0.3f64.cos()).unwrap();
        // Piecewise-constant command at 1 kHz, always positive (no edge switches).
        for k in 0..100 {
            let t = k as f64 * 1e-3;
            b.step_command(0.05 + 0.04 * (2.0 * core::f64::consts::PI * 10.0 * t).sin(), 1e-3);
        }
        b.y
    };
    let reference = end(SUBSTEP / 64.0);
    let err = |h: f64| {
        let y = end(h);
        ((y[0] - reference[0]) / 1e-3).abs().max(((y[4] - reference[4]) / 1e5).abs())
    };
    let (e1, e2, e3) = (err(4.0 * SUBSTEP), err(2.0 * SUBSTEP), err(SUBSTEP));
    let (o1, o2) = ((e1 / e2).log2(), (e2 / e3).log2());
    println!("convergence: errors {e1:.3e} {e2:.3e} {e3:.3e}, orders {o1:.2} {o2:.2}");
    assert!(e3 > 1e-11 && e1 < 1e-2, "{e1} {e3}");
    assert!(o1 > 3.5 && o2 > 3.5, "orders {o1} {o2}");
}

/// Closed valve, blocked joint, no leakage: the pressures hold; with leakage they equalise.
#[test]
fn closed_valve_holds_pressure() {
    let mut p = shoulder();
    p.internal_leakage = 0.0;
    let mut b = Bench::new(p, Load::Blocked { q: 0.5 }, SUBSTEP, 0.5, 100.0).unwrap();
    let tau0 = b.torque();
    for _ in 0..1000 {
        b.step(0.0, 1e-4);
    }
    assert!((b.torque() - tau0).abs() < 1e-9 * tau0.abs(), "{} {}", b.torque(), tau0);
    p.internal_leakage = 1e-11;
    let mut b = Bench::new(p, Load::Blocked { q: 0.5 }, SUBSTEP, 0.5, 100.0).unwrap();
    for _ in 0..1000 {
        b.step(0.0, 1e-3);
    }
    assert!(b.torque().abs() < 0.1 * tau0, "{}", b.torque());
}

/// `|T(jw)|` of the linearised blocked loop: PI, second-order valve, `G / (s + a)`, half a
/// sample of delay (zero-order hold).
fn predicted_gain(p: &HydraulicParams, lp: &JointTorqueLoop<f64>, q: f64, f: f64) -> f64 {
    let m = linearised(p, q, 1.0);
    let g = lp.gains();
    let w = 2.0 * core::f64::consts::PI * f;
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let div = |a: (f64, f64), b: (f64, f64)| {
        let d = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
    };
    let c = (g.kp / m.rated_current, -g.ki / m.rated_current / w);
    let wv = 2.0 * core::f64::consts::PI * m.valve_bandwidth_hz;
    let valve = div((wv * wv, 0.0), (wv * wv - w * w, 2.0 * 0.7 * wv * w));
    let plant = div((m.plant_gain(), 0.0), (m.leakage_pole(), w));
    let delay = ((-w * 0.5 / RATE).cos(), (-w * 0.5 / RATE).sin());
    let l = mul(mul(c, valve), mul(plant, delay));
    let t = div(l, (1.0 + l.0, l.1));
    t.0.hypot(t.1)
}

/// Measured and linearised -3 dB bandwidth (Hz) of the blocked loop at `q`.
fn bandwidths(p: &HydraulicParams, q: f64, tau_max: f64) -> (f64, f64, JointTorqueLoop<f64>) {
    let b = Bench::new(*p, Load::Blocked { q }, SUBSTEP, q, 0.0).unwrap();
    let lp = torque_loop_for(p, q, tau_max, true);
    let cell = LoadCell::new(0.0, 0.0, 1, 0);
    let measured = bandwidth(&b, &lp, &cell, (20.0, 400.0, 30), 0.0, 0.03 * tau_max).unwrap();
    let predicted = (0..4000)
        .map(|i| 1.0 + i as f64 * 0.1)
        .find(|&f| predicted_gain(p, &lp, q, f) < core::f64::consts::FRAC_1_SQRT_2)
        .unwrap_or(0.0);
    (measured, predicted, lp)
}

/// A cylinder on a lever (the geometry of the Exudyn comparison), blocked at `q = 0`.
#[test]
fn blocked_bandwidth_of_the_lever_form_matches_the_linearised_model() {
    let mut p = shoulder();
    let (base, link) = ([0.0, -0.3], [0.3, 0.0]);
    let length0 = f64::hypot(link[0] - base[0], link[1] - base[1]);
    p.geometry = Geometry::Lever {
        area_a: 1.0e-3,
        area_b: 0.6e-3,
        base,
        link,
        offset_length: length0 - 0.1,
        stroke_length: 0.2,
    };
    (p.hose_volume_a, p.hose_volume_b) = (5e-6, 5e-6);
    // Full opening moves the piston at 0.2 m/s unloaded.
    p.flow_coefficient = 0.2 * 1.0e-3 / (0.5 * (p.supply_pressure - p.tank_pressure)).sqrt();
    p.validate(SUBSTEP).unwrap();
    let (measured, predicted, _) = bandwidths(&p, 0.0, 2000.0);
    println!("lever, blocked -3 dB: measured {measured:.1} Hz, linearised {predicted:.1} Hz");
    assert!(predicted > 0.0);
    assert!(
        (measured - predicted).abs() < 0.1 * predicted,
        "measured {measured}, predicted {predicted}"
    );
}

/// Joints of random torque and velocity limits and ranges (seeded): the defaults' sizing
/// and the gain rule give each the bandwidth its linearised model predicts.
#[test]
fn random_joints_meet_their_predicted_bandwidth() {
    let mut rng = taskspace_sim::emulator::noise::Rng::new(11);
    for _ in 0..4 {
        let tau_max = rng.uniform_in(5.0, 300.0);
        let qd_max = rng.uniform_in(1.0, 8.0);
        let q_min = rng.uniform_in(-2.5, -0.3);
        let q_max = rng.uniform_in(0.3, 2.5);
        let p = defaults::joint(tau_max, qd_max, q_min, q_max);
        let q = rng.uniform_in(q_min, q_max);
        let (measured, predicted, _) = bandwidths(&p, q, tau_max);
        println!("tau_max {tau_max:.0} qd_max {qd_max:.1}: measured {measured:.1} Hz, predicted {predicted:.1} Hz");
        assert!(
            (measured - predicted).abs() < 0.1 * predicted,
            "measured {measured}, predicted {predicted}"
        );
    }
}

#[test]
fn blocked_bandwidth_matches_the_linearised_model() {
    let p = shoulder();
    let q = 0.75;
    let (measured, predicted, lp) = bandwidths(&p, q, 150.0);
    let m = linearised(&p, q, 150.0);
    let j = 0.4;
    println!(
        "blocked -3 dB: measured {measured:.1} Hz, linearised {predicted:.1} Hz; crossover {:.1} Hz; w_h(J = {j}) = {:.1} Hz",
        lp.gains().crossover / (2.0 * core::f64::consts::PI),
        m.hydraulic_natural_frequency(j) / (2.0 * core::f64::consts::PI)
    );
    assert!(predicted > 0.0);
    assert!(
        (measured - predicted).abs() < 0.1 * predicted,
        "measured {measured}, predicted {predicted}"
    );
}

/// Imposed joint motion (1 rad/s peak at 2 Hz) under a constant torque reference: the piston
/// flow the motion needs is what the velocity compensation supplies, so the torque error
/// drops by a large factor with it.
#[test]
fn velocity_compensation_cuts_the_torque_error_under_motion() {
    let p = shoulder();
    let load = Load::Sine {
        q0: 0.75,
        amplitude: 1.0 / (2.0 * core::f64::consts::PI * 2.0),
        frequency_hz: 2.0,
    };
    let rms = |vel: bool| {
        let mut b = Bench::new(p, load, SUBSTEP, 0.75, 30.0).unwrap();
        let mut lp = torque_loop(&p, 0.75, vel);
        let mut cell = LoadCell::new(0.05, 0.01, 7, 0);
        let (mut s2, mut n) = (0.0, 0);
        run(
            &mut b,
            &mut lp,
            &mut cell,
            (RATE * 1.5) as usize,
            |_| 30.0,
            |s| {
                if s.t > 0.5 {
                    s2 += (s.tau - s.tau_ref).powi(2);
                    n += 1;
                }
            },
        );
        (s2 / n as f64).sqrt()
    };
    let (with, without) = (rms(true), rms(false));
    println!("torque error under motion: RMS {with:.3} N m with, {without:.3} N m without velocity compensation");
    assert!(with < 0.2 * without, "{with} vs {without}");
    assert!(with < 1.0, "{with}");
}

/// Under a large load (60 % `tau_max`) the chamber pressures are far from the mean, so the
/// nominal flow gain of the velocity compensation is off; with pressure feedback the
/// compensation uses the measured drops and the torque error under motion is smaller.
#[test]
fn pressure_feedback_helps_under_load() {
    let p = shoulder();
    let load = Load::Sine {
        q0: 0.75,
        amplitude: 1.0 / (2.0 * core::f64::consts::PI * 2.0),
        frequency_hz: 2.0,
    };
    let rms = |pressure_feedback: bool| {
        let mut b = Bench::new(p, load, SUBSTEP, 0.75, 90.0).unwrap();
        let m = linearised(&p, 0.75, 150.0);
        let mut cfg = LoopConfig::default_config();
        cfg.pressure_feedback = pressure_feedback;
        let mut lp = JointTorqueLoop::new(m, Gains::derive(&m, RATE).unwrap(), cfg);
        let mut cell = LoadCell::new(0.0, 0.0, 7, 0);
        let (mut s2, mut n) = (0.0, 0);
        run(
            &mut b,
            &mut lp,
            &mut cell,
            (RATE * 1.5) as usize,
            |_| 90.0,
            |s| {
                if s.t > 0.5 {
                    s2 += (s.tau - s.tau_ref).powi(2);
                    n += 1;
                }
            },
        );
        (s2 / n as f64).sqrt()
    };
    let (with, without) = (rms(true), rms(false));
    println!("torque error under motion at 90 N m: RMS {with:.3} N m with, {without:.3} N m without pressure feedback");
    assert!(with < 0.8 * without, "{with} vs {without}");
}

/// The plant's actuator (linearly implicit steps of at most the loop period) and the bench
/// (RK4 at an eighth of it) under the same torque loop on a blocked joint: the torques agree
/// within 1e-4 of the torque limit at the plant's step (measured: 3.7e-5), and the
/// difference shrinks at second order (by at least 2^1.5 per halving).
#[test]
fn plant_step_converges_to_the_bench_at_second_order() {
    let p = shoulder();
    let worst = |h: f64| {
        let (mut la, mut lb) = (torque_loop(&p, 0.5, true), torque_loop(&p, 0.5, true));
        let mut a = HydraulicActuator::new(p, h, 0.5, 40.0).unwrap();
        let mut b = Bench::new(p, Load::Blocked { q: 0.5 }, SUBSTEP, 0.5, 40.0).unwrap();
        let (d, mut worst) = (linearised(&p, 0.5, 150.0).displacement, 0.0f64);
        for k in 0..2500 {
            let t = k as f64 / RATE;
            let tau_ref = 40.0 + 45.0 * (2.0 * core::f64::consts::PI * 20.0 * t).sin();
            let (ta, tb) = (a.torque(0.5, 0.0), b.torque());
            worst = worst.max((ta - tb).abs());
            let input = |tau: f64, pa: f64, pb: f64| taskspace_torque::TorqueInput {
                tau_ref,
                tau_measured: tau,
                velocity: 0.0,
                displacement: d,
                pressures: Some((pa, pb)),
            };
            let ia = la.update(&input(ta, a.state.pa, a.state.pb)).0;
            let ib = lb.update(&input(tb, b.y[4], b.y[5])).0;
            a.step(ia, 0.5, 0.0, 1.0 / RATE);
            b.step(ib, 1.0 / RATE);
        }
        worst
    };
    let (e1, e2, e3) = (worst(1.0 / RATE), worst(0.5 / RATE), worst(0.25 / RATE));
    println!(
        "plant step vs bench: worst |dtau| {e1:.3e} {e2:.3e} {e3:.3e} N m at h = 200, 100, 50 us"
    );
    assert!(e1 < 1e-4 * 150.0 && e3 > 0.0, "{e1} {e3}");
    assert!((e1 / e2).log2() > 1.5 && (e2 / e3).log2() > 1.5, "{e1} {e2} {e3}");
}

/// `taskspace-sim actuator --joint 7`: the report's row and the Bode plot are written, and
/// the row's figures are those of a working loop.
#[test]
fn actuator_report_for_one_joint() {
    let dir = std::env::temp_dir().join(format!("hydraulic-report-{}", std::process::id()));
    let md = taskspace_sim::experiments::actuator::main(Some(6), &dir).unwrap();
    let row = md.lines().find(|l| l.starts_with("| WAA |")).unwrap();
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    let blocked_bw: f64 = cells[4].parse().unwrap();
    assert!(blocked_bw > 60.0 && blocked_bw < 250.0, "{row}");
    assert!(dir.join("actuator.md").is_file() && dir.join("actuator_bode.png").is_file());
    assert!(taskspace_sim::experiments::actuator::main(Some(7), &dir).is_err());
    let _ = std::fs::remove_dir_all(&dir);
}
