//! Servo-valve spool dynamics from the input current.
//!
//! Input: coil current `i` (A), saturated at the rated current `i_r` (the driver's limit),
//! normalised to the spool command `u = sat(i / i_r)` in `[-1, 1]`. State: normalised spool
//! position `x` (1 = fully open) and its rate `v` (1/s). Second order (the usual
//! catalogue fit of a two-stage flapper-nozzle valve, natural frequency `w = 2 pi f_v`,
//! damping `zeta`): `x'' = w^2 (u - x) - 2 zeta w x'`; first order (time constant `1 / w`):
//! `x' = w (u - x)`, `v = 0`; or none (`x = u`). Under a command held over a step `h` the
//! spool is linear with constant input, so [`spool_transition`] gives its exact state after
//! `h` (the matrix exponential, `e^(-zeta w h)` times `cos`/`sin` of the damped frequency,
//! or `cosh`/`sinh` when overdamped). Reference: Moog, "Electrohydraulic valves: a technical look"
//! (technical note), and Merritt 1967, sec. 5.
use super::params::SpoolModel;

/// The spool command `u` in `[-1, 1]` for current `i` (A) and rated current `i_r` (A); a
/// non-finite current is a closed valve.
pub fn spool_command(i: f64, i_r: f64) -> f64 {
    if i.is_finite() {
        (i / i_r).clamp(-1.0, 1.0)
    } else {
        0.0
    }
}

/// `(x', v')` of the spool at `(x, v)` under command `u`, natural frequency `w` (rad/s).
pub fn spool_rates(model: SpoolModel, w: f64, x: f64, v: f64, u: f64) -> (f64, f64) {
    match model {
        SpoolModel::FirstOrder => (w * (u - x), 0.0),
        SpoolModel::SecondOrder { damping } => (v, w * w * (u - x) - 2.0 * damping * w * v),
        // The caller sets `x = u` (see `actuator`).
        SpoolModel::Instant => (0.0, 0.0),
    }
}

/// The exact spool state `(x, v)` after `h` (s) from `(x, v)` under the held command `u`,
/// natural frequency `w` (rad/s).
pub fn spool_transition(model: SpoolModel, w: f64, x: f64, v: f64, u: f64, h: f64) -> (f64, f64) {
    match model {
        SpoolModel::FirstOrder => (u + (x - u) * libm::exp(-w * h), 0.0),
        SpoolModel::SecondOrder { damping } => {
            // e = x - u: e'' = -w^2 e - 2 zeta w e'; exp(A h) = e^(-sigma h) (c I + s (A + sigma I))
            // with c = cos(wd h), s = sin(wd h) / wd, wd^2 = w^2 (1 - zeta^2).
            let (sigma, wd2) = (damping * w, w * w * (1.0 - damping * damping));
            let wd = libm::sqrt(wd2.abs());
            let (c, s) = if wd * h < 1e-6 {
                (1.0, h)
            } else if wd2 > 0.0 {
                (libm::cos(wd * h), libm::sin(wd * h) / wd)
            } else {
                (libm::cosh(wd * h), libm::sinh(wd * h) / wd)
            };
            let (e, decay) = (x - u, libm::exp(-sigma * h));
            let xe = decay * (c * e + s * (v + sigma * e));
            let ve = decay * (c * v - s * (sigma * v + w * w * e));
            (u + xe, ve)
        }
        SpoolModel::Instant => (u, 0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn current_saturates() {
        assert_eq!(spool_command(0.02, 0.01), 1.0);
        assert_eq!(spool_command(-0.02, 0.01), -1.0);
        assert_eq!(spool_command(0.005, 0.01), 0.5);
        assert_eq!(spool_command(f64::NAN, 0.01), 0.0);
    }

    #[test]
    fn rest_at_the_command() {
        let m = SpoolModel::SecondOrder { damping: 0.7 };
        assert_eq!(spool_rates(m, 1000.0, 0.3, 0.0, 0.3), (0.0, 0.0));
        assert_eq!(spool_rates(SpoolModel::FirstOrder, 1000.0, 0.3, 0.0, 0.3), (0.0, 0.0));
        let (dx, _) = spool_rates(SpoolModel::FirstOrder, 1000.0, 0.0, 0.0, 1.0);
        assert_eq!(dx, 1000.0);
    }

    /// The transition against many small RK4 steps of the rates, under-, critically and
    /// over-damped and first order.
    #[test]
    fn transition_is_the_exact_solution() {
        let w = 2.0 * core::f64::consts::PI * 250.0;
        for m in [0.3, 0.7, 1.0, 1.8]
            .map(|d| SpoolModel::SecondOrder { damping: d })
            .into_iter()
            .chain([SpoolModel::FirstOrder])
        {
            let v0 = if m == SpoolModel::FirstOrder { 0.0 } else { -50.0 };
            let (mut y, h, n) = ([0.2, v0], 2e-4, 2000);
            let f = |y: &[f64; 2]| {
                let (a, b) = spool_rates(m, w, y[0], y[1], 0.8);
                [a, b]
            };
            for _ in 0..n {
                let dt = h / n as f64;
                let k1 = f(&y);
                let k2 = f(&[y[0] + 0.5 * dt * k1[0], y[1] + 0.5 * dt * k1[1]]);
                let k3 = f(&[y[0] + 0.5 * dt * k2[0], y[1] + 0.5 * dt * k2[1]]);
                let k4 = f(&[y[0] + dt * k3[0], y[1] + dt * k3[1]]);
                y = core::array::from_fn(|i| {
                    y[i] + dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])
                });
            }
            let (x, v) = spool_transition(m, w, 0.2, v0, 0.8, h);
            assert!((x - y[0]).abs() < 1e-10 && (v - y[1]).abs() < 1e-7, "{m:?}: {x} {v} vs {y:?}");
        }
    }
}
