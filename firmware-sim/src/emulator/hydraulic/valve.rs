//! Servo-valve spool dynamics from the input current.
//!
//! Input: coil current `i` (A), saturated at the rated current `i_r` (the driver's limit),
//! normalised to the spool command `u = sat(i / i_r)` in `[-1, 1]`. State: normalised spool
//! position `x` (1 = fully open) and its rate `v` (1/s). Second order (the usual
//! catalogue fit of a two-stage flapper-nozzle valve, natural frequency `w = 2 pi f_v`,
//! damping `zeta`): `x'' = w^2 (u - x) - 2 zeta w x'`; first order (time constant `1 / w`):
//! `x' = w (u - x)`, `v = 0`; or none (`x = u`). Reference: Moog, "Electrohydraulic valves: a technical look"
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
}
