//! The torque loop closed around a bench joint: the load cell sampled and the valve current
//! set at the loop's rate, and the loop's frequency response from the reference to the
//! actuator torque.
//!
//! Response at frequency `f` (Hz): reference `tau_0 + a sin(2 pi f t)`, `settle` periods
//! dropped, then the torque's complex amplitude over `periods` whole periods by
//! correlation (a discrete Fourier coefficient); gain `|T|` and phase (deg) against the
//! reference. The -3 dB bandwidth is the lowest frequency of a log-spaced sweep at which the
//! gain falls below `1/sqrt 2`, interpolated in log frequency.
use super::bench::Bench;
use super::load_cell::LoadCell;
use taskspace_torque::{JointTorqueLoop, TorqueInput};

/// One sample of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Torque reference (N m).
    pub tau_ref: f64,
    /// Actuator torque (N m).
    pub tau: f64,
    /// Valve current (A).
    pub current: f64,
}

/// Runs the loop for `ticks` ticks under `tau_ref(t)`; `record` sees every tick.
pub fn run(
    bench: &mut Bench,
    lp: &mut JointTorqueLoop<f64>,
    cell: &mut LoadCell,
    ticks: usize,
    tau_ref: impl Fn(f64) -> f64,
    mut record: impl FnMut(Sample),
) {
    let dt = lp.period();
    for _ in 0..ticks {
        let (t, tau) = (bench.t, bench.torque());
        let k = super::geometry::kinematics(&bench.params().geometry, bench.y[0]);
        let input = TorqueInput {
            tau_ref: tau_ref(t),
            tau_measured: cell.measure(tau),
            velocity: bench.y[1],
            displacement: k.arm * k.area_a,
            pressures: Some((bench.y[4], bench.y[5])),
        };
        let (current, _) = lp.update(&input);
        record(Sample { t, tau_ref: input.tau_ref, tau, current });
        bench.step(current, dt);
    }
}

/// Gain and phase (deg) of the closed loop at `f_hz` with reference `tau0 + a sin`, from a
/// fresh copy of `bench` and `lp`.
pub fn response(
    bench: &Bench,
    lp: &JointTorqueLoop<f64>,
    cell: &LoadCell,
    f_hz: f64,
    tau0: f64,
    a: f64,
) -> (f64, f64) {
    let (mut b, mut l, mut c) = (*bench, *lp, cell.clone());
    let w = 2.0 * core::f64::consts::PI * f_hz;
    let dt = l.period();
    let per_period = libm::ceil(1.0 / (f_hz * dt)).max(1.0);
    let (settle, periods) = (4.0_f64.max(libm::ceil(0.1 * f_hz)), 4.0);
    let ticks = ((settle + periods) * per_period) as usize;
    let start = settle / f_hz;
    let (mut re, mut im, mut n) = (0.0, 0.0, 0usize);
    let end = (settle + periods) / f_hz;
    run(
        &mut b,
        &mut l,
        &mut c,
        ticks,
        |t| tau0 + a * libm::sin(w * t),
        |s| {
            if s.t >= start && s.t < end {
                re += (s.tau - tau0) * libm::sin(w * s.t);
                im += (s.tau - tau0) * libm::cos(w * s.t);
                n += 1;
            }
        },
    );
    let scale = 2.0 / n.max(1) as f64 / a;
    let (re, im) = (re * scale, im * scale);
    (libm::hypot(re, im), libm::atan2(im, re).to_degrees())
}

/// -3 dB bandwidth (Hz) over the sweep `f_lo..f_hi` (`steps` log-spaced points), or `None`
/// if the gain stays above `1/sqrt 2`.
pub fn bandwidth(
    bench: &Bench,
    lp: &JointTorqueLoop<f64>,
    cell: &LoadCell,
    (f_lo, f_hi, steps): (f64, f64, usize),
    tau0: f64,
    a: f64,
) -> Option<f64> {
    let level = core::f64::consts::FRAC_1_SQRT_2;
    let mut prev: Option<(f64, f64)> = None;
    for i in 0..steps {
        let f = f_lo * libm::pow(f_hi / f_lo, i as f64 / (steps.max(2) - 1) as f64);
        let (g, _) = response(bench, lp, cell, f, tau0, a);
        if g < level {
            return Some(match prev {
                Some((f0, g0)) => {
                    let x = (g0 - level) / (g0 - g);
                    libm::exp(libm::log(f0) + x * (libm::log(f) - libm::log(f0)))
                }
                None => f,
            });
        }
        prev = Some((f, g));
    }
    None
}
