//! The measurements of the actuator report on one joint of the built-in arm: the closed
//! torque loop's frequency response blocked and moving, a torque step, and the torque error
//! under imposed joint velocity with and without velocity compensation.
//!
//! Per joint `j`: the actuator of `hydraulic::defaults::for_model`, the loop of
//! `taskspace-torque` at 5 kHz with the derived gains, 8 RK4 sub-steps per tick, the joint at
//! its start-posture angle `q0`. Blocked: the joint held there. Moving: the joint free,
//! carrying the arm's inertia `M_jj(q0)` (no gravity). Sweep 5-500 Hz, reference amplitude
//! 5 % of `tau_max` (moving: at most what moves the joint at `qd_max / 4` at that frequency:
//! a faster swing of a light wrist link asks more flow than the valve has). Step: 0 to 20 % `tau_max`, blocked. Imposed velocity: `q0 + a sin(2 pi t)`
//! with peak velocity `qd_max / 2`, reference 20 % `tau_max`, RMS torque error over the second
//! half-second to the 1.5 s end.
use crate::emulator::hydraulic::bench::{Bench, LinkLoad, Load};
use crate::emulator::hydraulic::closed_loop::{response, run};
use crate::emulator::hydraulic::linear::linearised;
use crate::emulator::hydraulic::load_cell::LoadCell;
use crate::emulator::hydraulic::HydraulicParams;
use taskspace_torque::{Gains, JointTorqueLoop, LoopConfig};

/// Loop rate (Hz).
pub const RATE_HZ: f64 = 5000.0;
/// Sub-step (s).
pub const SUBSTEP: f64 = 1.0 / (RATE_HZ * 8.0);

/// One joint's setting.
#[derive(Clone, Copy, Debug)]
pub struct JointSetup {
    /// Actuator.
    pub params: HydraulicParams,
    /// Angle (rad).
    pub q0: f64,
    /// Link inertia about the axis at `q0` (kg m^2).
    pub inertia: f64,
    /// Torque limit (N m).
    pub tau_max: f64,
    /// Velocity limit (rad/s).
    pub qd_max: f64,
}

/// The measured figures of one joint.
#[derive(Clone, Debug, Default)]
pub struct JointReport {
    /// `(f Hz, gain, phase deg)` blocked.
    pub blocked: Vec<(f64, f64, f64)>,
    /// `(f Hz, gain, phase deg)` moving.
    pub moving: Vec<(f64, f64, f64)>,
    /// Step: 10-90 % rise time (s) and overshoot (%).
    pub step: (f64, f64),
    /// RMS torque error under imposed velocity (N m): with, without compensation.
    pub velocity_error: (f64, f64),
    /// Crossover of the gain rule (Hz) and hydraulic natural frequency on `M_jj` (Hz).
    pub crossover_hz: f64,
    /// Hydraulic natural frequency on the link inertia (Hz).
    pub w_h_hz: f64,
}

fn torque_loop(
    s: &JointSetup,
    velocity_compensation: bool,
) -> Result<JointTorqueLoop<f64>, String> {
    let m = linearised(&s.params, s.q0, s.tau_max);
    let g = Gains::derive(&m, RATE_HZ).map_err(|e| e.to_string())?;
    let mut cfg = LoopConfig::default_config();
    cfg.rate_hz = RATE_HZ;
    cfg.velocity_compensation = velocity_compensation;
    Ok(JointTorqueLoop::new(m, g, cfg))
}

/// Log-spaced sweep frequencies (Hz).
pub fn sweep() -> Vec<f64> {
    (0..31).map(|i| 5.0 * 100f64.powf(i as f64 / 30.0)).collect()
}

/// Measures one joint.
pub fn measure(s: &JointSetup) -> Result<JointReport, String> {
    let e = |e: crate::emulator::hydraulic::ParamError| e.to_string();
    let cell = LoadCell::new(0.0, 0.0, 1, 0);
    let lp = torque_loop(s, true)?;
    let blocked = Bench::new(s.params, Load::Blocked { q: s.q0 }, SUBSTEP, s.q0, 0.0).map_err(e)?;
    let link = LinkLoad { inertia: s.inertia, mass_moment: 0.0, gravity: 0.0, damping: 0.0 };
    let moving = Bench::new(s.params, Load::Link(link), SUBSTEP, s.q0, 0.0).map_err(e)?;
    let a_blocked = 0.05 * s.tau_max;
    // Moving: at most the amplitude that moves the joint at a quarter of `qd_max` at that
    // frequency, well within the valve's flow.
    let a_moving =
        |f: f64| a_blocked.min(0.25 * s.qd_max * s.inertia * 2.0 * core::f64::consts::PI * f);
    let sweep_of = |b: &Bench, a: &dyn Fn(f64) -> f64| {
        sweep()
            .into_iter()
            .map(|f| {
                let (g, ph) = response(b, &lp, &cell, f, 0.0, a(f));
                (f, g, ph)
            })
            .collect::<Vec<_>>()
    };
    let (blocked_fr, moving_fr) =
        (sweep_of(&blocked, &|_| a_blocked), sweep_of(&moving, &a_moving));
    // Step.
    let target = 0.2 * s.tau_max;
    let (mut b, mut l, mut c) = (blocked, lp, cell.clone());
    let mut trace = Vec::new();
    run(
        &mut b,
        &mut l,
        &mut c,
        (0.05 * RATE_HZ) as usize,
        |_| target,
        |x| trace.push((x.t, x.tau)),
    );
    let first =
        |level: f64| trace.iter().find(|(_, tau)| *tau >= level).map_or(f64::NAN, |(t, _)| *t);
    let rise = first(0.9 * target) - first(0.1 * target);
    let peak = trace.iter().map(|(_, tau)| *tau).fold(f64::MIN, f64::max);
    let overshoot = (100.0 * (peak - target) / target).max(0.0);
    // Imposed velocity.
    let amp = 0.5 * s.qd_max / (2.0 * core::f64::consts::PI);
    let sine = Load::Sine { q0: s.q0, amplitude: amp, frequency_hz: 1.0 };
    let mut rms = [0.0; 2];
    for (k, vel) in [true, false].into_iter().enumerate() {
        let mut b = Bench::new(s.params, sine, SUBSTEP, s.q0, target).map_err(e)?;
        let mut l = torque_loop(s, vel)?;
        let mut c = LoadCell::new(0.0, 0.0, 1, 0);
        let (mut s2, mut n) = (0.0, 0usize);
        run(
            &mut b,
            &mut l,
            &mut c,
            (1.5 * RATE_HZ) as usize,
            |_| target,
            |x| {
                if x.t >= 0.5 {
                    s2 += (x.tau - x.tau_ref).powi(2);
                    n += 1;
                }
            },
        );
        rms[k] = (s2 / n.max(1) as f64).sqrt();
    }
    let m = linearised(&s.params, s.q0, s.tau_max);
    Ok(JointReport {
        blocked: blocked_fr,
        moving: moving_fr,
        step: (rise, overshoot),
        velocity_error: (rms[0], rms[1]),
        crossover_hz: lp.gains().crossover / (2.0 * core::f64::consts::PI),
        w_h_hz: m.hydraulic_natural_frequency(s.inertia) / (2.0 * core::f64::consts::PI),
    })
}

/// -3 dB bandwidth (Hz) of a response (log interpolation), phase at 30 Hz (deg, linear
/// interpolation) and peak gain (dB).
pub fn summary(fr: &[(f64, f64, f64)]) -> (Option<f64>, f64, f64) {
    let level = core::f64::consts::FRAC_1_SQRT_2;
    let bw = fr.windows(2).find(|w| w[0].1 >= level && w[1].1 < level).map(|w| {
        let x = (w[0].1 - level) / (w[0].1 - w[1].1);
        (w[0].0.ln() + x * (w[1].0.ln() - w[0].0.ln())).exp()
    });
    let phase30 = fr
        .windows(2)
        .find(|w| w[0].0 <= 30.0 && w[1].0 > 30.0)
        .map_or(f64::NAN, |w| w[0].2 + (30.0 - w[0].0) / (w[1].0 - w[0].0) * (w[1].2 - w[0].2));
    let peak = fr.iter().map(|x| 20.0 * x.1.log10()).fold(f64::MIN, f64::max);
    (bw, phase30, peak)
}
