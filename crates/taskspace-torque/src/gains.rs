//! The gain rule of the torque loop, from the linearised actuator ([`ActuatorModel`]).
//!
//! The blocked-joint plant is close to an integrator `G / s` behind the valve. A
//! proportional gain `K_p = w_c / G` (per unit opening) makes the loop's crossover `w_c`;
//! `w_c` is a quarter of the valve bandwidth (so the valve's lag costs about 15 deg of
//! phase margin) and at most a twentieth of the loop rate (the sampling delay costs at most
//! 9 deg). The integral term's corner is a fifth of the crossover (`K_i = K_p w_c / 5`), to
//! remove the steady error of leakage and friction without eating the margin. Velocity
//! compensation: the opening that supplies the piston flow `D q'` at zero load,
//! `K_v = D / K_q` (Boaventura et al., ICRA 2012). Currents are openings times the rated
//! current. Outputs in A per N m, A per N m s, A per rad/s.
use crate::model::ActuatorModel;
use core::fmt;
use fpu_real::Real;

/// The gains of one joint's loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains<T> {
    /// Proportional gain (A / N m).
    pub kp: T,
    /// Integral gain (A / (N m s)).
    pub ki: T,
    /// Velocity compensation (A / (rad/s)).
    pub kv: T,
    /// Target crossover `w_c` (rad/s).
    pub crossover: T,
}

/// A model from which no gains follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GainError {
    /// A parameter of the model (named) or the rate is not positive and finite, or the
    /// supply is not above the tank.
    NotPositive(&'static str),
}

impl fmt::Display for GainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotPositive(n) => write!(f, "torque loop: {n} must be positive and finite"),
        }
    }
}

impl<T: Real> Gains<T> {
    /// The gains for `model` at loop rate `rate_hz`.
    pub fn derive(model: &ActuatorModel<T>, rate_hz: T) -> Result<Self, GainError> {
        let checks = [
            (model.displacement, "displacement"),
            (model.chamber_volume, "chamber_volume"),
            (model.bulk_modulus, "bulk_modulus"),
            (model.flow_coefficient, "flow_coefficient"),
            (model.supply_pressure - model.tank_pressure, "supply - tank pressure"),
            (model.valve_bandwidth_hz, "valve_bandwidth_hz"),
            (model.rated_current, "rated_current"),
            (model.tau_max, "tau_max"),
            (rate_hz, "rate_hz"),
        ];
        for (v, name) in checks {
            if !v.positive_finite() {
                return Err(GainError::NotPositive(name));
            }
        }
        let two_pi = T::two_pi();
        let crossover =
            (two_pi * model.valve_bandwidth_hz * T::c(0.25)).min(two_pi * rate_hz / T::c(20.0));
        let g = model.plant_gain();
        let kp = model.rated_current * crossover / g;
        let kv = model.rated_current * model.displacement / model.flow_gain();
        let gains = Self { kp, ki: kp * crossover * T::c(0.2), kv, crossover };
        if gains.kp.positive_finite() && gains.kv.positive_finite() {
            Ok(gains)
        } else {
            Err(GainError::NotPositive("plant gain"))
        }
    }
}
