//! One joint's torque loop: valve current from the load-cell torque error.
//!
//! Per tick (period `1 / rate_hz`), with `e = tau_ref - tau_meas` (N m):
//!
//! ```text
//! i = sat( K_p e + K_i integral(e) + i_v ),   |i| <= i_rated
//! ```
//!
//! `i_v` the velocity compensation (A): the opening that supplies the piston flow `D q'`
//! (m^3/s; `D` the displacement at the current angle, `q'` the joint velocity), at the
//! nominal flow gain, or with pressure feedback at the measured drop across the metering
//! edges the flow passes (`p_s - p_A` and `p_B - p_t` for `D q' > 0`, floored at 1 % of
//! `p_s - p_t`). Anti-windup by conditional integration: the integral does not grow while
//! the current is saturated in the error's direction, and it is bounded by `i_rated / K_i`.
//! Faults (see [`Status`]): a load cell reading beyond `1.5 tau_max` (or non-finite)
//! centres the valve and resets the integral; a saturated current for longer than
//! `max_saturation_time` is flagged; a pressure outside `[-0.1 p_s, 1.5 p_s]` drops the
//! pressure feedback for that tick. Reference: T. Boaventura et al., "Dynamic torque control
//! of a hydraulic quadruped robot", ICRA 2012.
use crate::gains::Gains;
use crate::model::ActuatorModel;
use crate::status::Status;
use fpu_real::{clamp, Real};

/// Configuration of a joint's loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopConfig<T> {
    /// Loop rate (Hz).
    pub rate_hz: T,
    /// Velocity compensation on.
    pub velocity_compensation: bool,
    /// Use the chamber pressures in the velocity compensation.
    pub pressure_feedback: bool,
    /// Longest allowed time at the current limit (s).
    pub max_saturation_time: T,
}

impl<T: Real> LoopConfig<T> {
    /// 5 kHz, velocity compensation on, no pressure feedback, 0.2 s of saturation allowed.
    pub fn default_config() -> Self {
        Self {
            rate_hz: T::c(5000.0),
            velocity_compensation: true,
            pressure_feedback: false,
            max_saturation_time: T::c(0.2),
        }
    }
}

/// What one tick reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueInput<T> {
    /// Torque reference (N m).
    pub tau_ref: T,
    /// Load-cell reading (N m).
    pub tau_measured: T,
    /// Joint velocity (rad/s).
    pub velocity: T,
    /// Displacement at the current angle, `dV_A / dq` (m^3/rad).
    pub displacement: T,
    /// Chamber pressures `(p_A, p_B)` (Pa), if measured.
    pub pressures: Option<(T, T)>,
}

/// One joint's loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointTorqueLoop<T> {
    model: ActuatorModel<T>,
    gains: Gains<T>,
    config: LoopConfig<T>,
    dt: T,
    /// `K_q` and `i_rated / K_i`, once: the tick then takes no square root or division for them.
    flow_gain: T,
    integral_bound: T,
    integral: T,
    saturated_for: T,
}

impl<T: Real> JointTorqueLoop<T> {
    /// A loop with `gains` (e.g. [`Gains::derive`]) for `model`; the rate must be positive
    /// (a non-positive or non-finite one is replaced by the default 5 kHz).
    pub fn new(model: ActuatorModel<T>, gains: Gains<T>, config: LoopConfig<T>) -> Self {
        let rate = if config.rate_hz.positive_finite() { config.rate_hz } else { T::c(5000.0) };
        Self {
            model,
            gains,
            config,
            dt: T::one() / rate,
            flow_gain: model.flow_gain(),
            integral_bound: model.rated_current / gains.ki,
            integral: T::zero(),
            saturated_for: T::zero(),
        }
    }

    /// The gains.
    pub fn gains(&self) -> &Gains<T> {
        &self.gains
    }

    /// The loop period (s).
    pub fn period(&self) -> T {
        self.dt
    }

    /// Forgets the integral and the saturation time.
    pub fn reset(&mut self) {
        self.integral = T::zero();
        self.saturated_for = T::zero();
    }

    /// One tick: the valve current (A) and the status.
    pub fn update(&mut self, input: &TorqueInput<T>) -> (T, Status) {
        let m = &self.model;
        let i_max = m.rated_current;
        let mut status = Status::OK;
        let meas = input.tau_measured;
        if !(meas.finite() && meas.abs() <= T::c(1.5) * m.tau_max) {
            self.reset();
            return (T::zero(), Status::LOAD_CELL_RANGE);
        }
        let finite_or_zero = |x: T, status: &mut Status| {
            if x.finite() {
                x
            } else {
                *status = status.with(Status::BAD_INPUT);
                T::zero()
            }
        };
        let tau_ref = finite_or_zero(input.tau_ref, &mut status);
        let qd = finite_or_zero(input.velocity, &mut status);
        let d = finite_or_zero(input.displacement, &mut status);
        let e = tau_ref - meas;
        let i_v = if self.config.velocity_compensation {
            self.velocity_current(d * qd, input.pressures, &mut status)
        } else {
            T::zero()
        };
        let raw = self.gains.kp * e + self.gains.ki * self.integral + i_v;
        if !(raw.finite() || raw > T::zero() || raw < T::zero()) {
            // NaN: only a model or gains outside `Gains::derive`'s checks get here;
            // centre the valve.
            self.reset();
            return (T::zero(), status.with(Status::BAD_INPUT));
        }
        let current = clamp(raw, -i_max, i_max);
        let saturated = raw > i_max || raw < -i_max;
        let winding_up = (raw > i_max && e > T::zero()) || (raw < -i_max && e < T::zero());
        if !winding_up {
            let bound = self.integral_bound;
            self.integral = clamp(self.integral + e * self.dt, -bound, bound);
        }
        if saturated {
            status = status.with(Status::SATURATED);
            self.saturated_for += self.dt;
            if self.saturated_for > self.config.max_saturation_time {
                status = status.with(Status::SATURATED_TOO_LONG);
            }
        } else {
            self.saturated_for = T::zero();
        }
        (current, status)
    }

    /// Current (A) whose opening supplies the piston flow `q_piston` (m^3/s).
    fn velocity_current(&self, q_piston: T, pressures: Option<(T, T)>, status: &mut Status) -> T {
        let m = &self.model;
        let (ps, pt) = (m.supply_pressure, m.tank_pressure);
        let nominal = m.rated_current * q_piston / self.flow_gain;
        if !self.config.pressure_feedback {
            return nominal;
        }
        let Some((pa, pb)) = pressures else { return nominal };
        let in_range = |p: T| p.finite() && p >= -T::c(0.1) * ps && p <= T::c(1.5) * ps;
        if !(in_range(pa) && in_range(pb)) {
            *status = status.with(Status::PRESSURE_RANGE);
            return nominal;
        }
        let floor = T::c(0.01) * (ps - pt);
        let (d1, d2) = if q_piston >= T::zero() { (ps - pa, pb - pt) } else { (pa - pt, ps - pb) };
        let root = (at_least(d1, floor).root() + at_least(d2, floor).root()) * T::c(0.5);
        m.rated_current * q_piston / (m.flow_coefficient * root)
    }
}

/// `x`, at least `floor` (NaN gives `floor`); by comparison, which a Cortex-M4F does in two
/// instructions where `max` is a call.
fn at_least<T: Real>(x: T, floor: T) -> T {
    if x > floor {
        x
    } else {
        floor
    }
}
