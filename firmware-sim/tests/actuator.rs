//! Hydraulic actuator model: step response against the analytic second-order response,
//! -3 dB bandwidth, torque and slew limits.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use taskspace_sim::emulator::actuator::{ActuatorParams, Actuators};

fn params(bw: f64) -> ActuatorParams {
    ActuatorParams {
        bandwidth_hz: bw,
        damping: std::f64::consts::FRAC_1_SQRT_2,
        tau_max: 100.0,
        rate_max: 1e6,
    }
}

#[test]
fn step_response_matches_the_second_order_loop() {
    let (bw, dt) = (60.0, 2.5e-4);
    let mut a = Actuators::<1>::new([params(bw)], [0.0]);
    let wn = 2.0 * std::f64::consts::PI * bw;
    let z = std::f64::consts::FRAC_1_SQRT_2;
    let wd = wn * (1.0 - z * z).sqrt();
    let (mut t10, mut t90, mut peak) = (None, None, 0.0f64);
    for k in 1..=400 {
        let y = a.step(&[1.0], dt)[0];
        let t = k as f64 * dt;
        let exact = 1.0
            - (-z * wn * t).exp() * ((wd * t).cos() + z / (1.0 - z * z).sqrt() * (wd * t).sin());
        assert!((y - exact).abs() < 1e-9, "t = {t}: {y} vs {exact}");
        peak = peak.max(y);
        if t10.is_none() && y >= 0.1 {
            t10 = Some(t);
        }
        if t90.is_none() && y >= 0.9 {
            t90 = Some(t);
        }
    }
    // 10-90 % rise time of a second-order loop with zeta = 1/sqrt 2: about 2.15 / w_n
    // (5.7 ms at 60 Hz); overshoot exp(-pi zeta / sqrt(1 - zeta^2)) = 4.3 %.
    let rise = t90.unwrap() - t10.unwrap();
    assert!((rise * wn - 2.15).abs() < 0.15, "rise time {rise} s");
    assert!((peak - 1.0432).abs() < 0.01, "peak {peak}");
}

#[test]
fn sine_at_the_bandwidth_is_attenuated_by_3_db() {
    let (bw, dt) = (40.0, 2.5e-4);
    let mut a = Actuators::<1>::new([params(bw)], [0.0]);
    let w = 2.0 * std::f64::consts::PI * bw;
    let mut amp: f64 = 0.0;
    let n = (0.5 / dt) as usize;
    for k in 0..n {
        let t = k as f64 * dt;
        let y = a.step(&[(w * t).sin()], dt)[0];
        if t > 0.3 {
            amp = amp.max(y.abs());
        }
    }
    assert!((amp - std::f64::consts::FRAC_1_SQRT_2).abs() < 0.01, "gain {amp}");
}

#[test]
fn torque_and_slew_limits_hold() {
    let p = ActuatorParams { rate_max: 500.0, tau_max: 25.0, ..params(60.0) };
    let mut a = Actuators::<1>::new([p], [100.0]);
    assert_eq!(a.tau[0], 25.0, "the initial torque is clamped too");
    let dt = 2.5e-4;
    let mut prev = a.tau[0];
    for _ in 0..2000 {
        let y = a.step(&[-1e3], dt)[0];
        assert!((-25.0..=25.0).contains(&y));
        assert!((y - prev).abs() <= 500.0 * dt + 1e-12, "slew limit");
        prev = y;
    }
    assert_eq!(prev, -25.0);
    // A non-finite command is treated as zero.
    for _ in 0..4000 {
        a.step(&[f64::NAN], dt);
    }
    assert!(a.tau[0].abs() < 1e-6);
}
