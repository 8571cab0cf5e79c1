//! One hydraulic actuator: its state, the right-hand side of valve and chambers, RK4, and
//! the actuator's step over a plant step by the linearly implicit step of
//! [`super::rosenbrock`].
//!
//! State: spool position `x` and rate `x'` (normalised, 1/s), chamber pressures `p_A`,
//! `p_B` (Pa, absolute). Input: valve current (A), joint angle `q` and velocity `q'`
//! (rad, rad/s). Output: joint torque (N m) of the pressures less the seal friction.
//!
//! Two integrators of the same right-hand side ([`rates`]). The bench
//! ([`super::bench`], the Exudyn comparison and `cargo xtask actuator`) takes classical RK4
//! sub-steps, fourth-order accurate but only stable while `lambda_p h <= 2` (the pressure
//! equations are stiff, `beta / V` times the flow slope up to `1e5` 1/s;
//! [`HydraulicParams::validate`]). The plant's [`HydraulicActuator`] takes the L-stable
//! second-order Rosenbrock step, whose step is limited by the valve's resolution alone
//! ([`HydraulicParams::validate_linearly_implicit`]): one step per torque-loop segment on
//! the built-in arm. Within one plant step the joint moves at constant velocity. After each
//! step the pressures are clamped at the vapour pressure: oil carries no tension, the
//! cavity fills with vapour (the simplest physical floor; air release and the bulk
//! modulus's pressure dependence are not modelled). Reference: E. Hairer, S. P. Norsett, G.
//! Wanner, *Solving Ordinary Differential Equations I*, Springer 1993, sec. II.1.
use super::chamber::pressure_rates;
use super::geometry::{joint_torque, kinematics};
use super::orifice::four_way_flows;
use super::params::{HydraulicParams, ParamError, SpoolModel};
use super::rosenbrock;
use super::valve::{spool_command, spool_rates};

/// State of one actuator.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HydraulicState {
    /// Spool position (normalised, 1 = fully open towards A).
    pub spool: f64,
    /// Spool rate (1/s).
    pub spool_rate: f64,
    /// Chamber A pressure (Pa).
    pub pa: f64,
    /// Chamber B pressure (Pa).
    pub pb: f64,
}

impl HydraulicState {
    /// As an array `[x, x', p_A, p_B]`.
    pub fn to_array(self) -> [f64; 4] {
        [self.spool, self.spool_rate, self.pa, self.pb]
    }

    /// From an array `[x, x', p_A, p_B]`.
    pub fn from_array(a: [f64; 4]) -> Self {
        Self { spool: a[0], spool_rate: a[1], pa: a[2], pb: a[3] }
    }
}

/// Time derivative `[x', x'', p_A', p_B']` at state `y`, joint angle `q`, velocity `qd`, spool
/// command `u` (normalised).
pub fn rates(p: &HydraulicParams, y: &[f64; 4], q: f64, qd: f64, u: f64) -> [f64; 4] {
    let w = 2.0 * core::f64::consts::PI * p.valve_bandwidth_hz;
    let (dx, dv) = spool_rates(p.spool, w, y[0], y[1], u);
    let k = kinematics(&p.geometry, q);
    let (qa, qb) = four_way_flows(
        y[0],
        p.flow_coefficient,
        y[2],
        y[3],
        p.supply_pressure,
        p.tank_pressure,
        p.transition_pressure,
    );
    let s_dot = k.arm * qd;
    let (dpa, dpb) =
        pressure_rates(p, y[2], y[3], qa, qb, k.stroke, s_dot, k.area_a, k.area_b, k.stroke_length);
    [dx, dv, dpa, dpb]
}

/// One classical RK4 step of `y' = f(t, y)` from `t` over `h`.
pub fn rk4<const K: usize>(
    y: &[f64; K],
    t: f64,
    h: f64,
    f: impl Fn(f64, &[f64; K]) -> [f64; K],
) -> [f64; K] {
    let add = |a: &[f64; K], b: &[f64; K], c: f64| -> [f64; K] {
        core::array::from_fn(|i| a[i] + c * b[i])
    };
    let k1 = f(t, y);
    let k2 = f(t + 0.5 * h, &add(y, &k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, &add(y, &k2, 0.5 * h));
    let k4 = f(t + h, &add(y, &k3, h));
    core::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Chamber pressures `(p_A, p_B)` symmetric about the mean of supply and tank that hold
/// `tau` (N m) at angle `q`, clamped to `[p_vapour, p_supply]`.
pub fn pressures_for_torque(p: &HydraulicParams, q: f64, tau: f64) -> (f64, f64) {
    let k = kinematics(&p.geometry, q);
    let pm = 0.5 * (p.supply_pressure + p.tank_pressure);
    let force = if k.arm != 0.0 { tau / k.arm } else { 0.0 };
    let d = (force - pm * (k.area_a - k.area_b)) / (k.area_a + k.area_b);
    let clamp = |x: f64| x.clamp(p.vapour_pressure, p.supply_pressure);
    (clamp(pm + d), clamp(pm - d))
}

/// A validated actuator with its state and longest step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydraulicActuator {
    params: HydraulicParams,
    substep: f64,
    /// The state.
    pub state: HydraulicState,
}

impl HydraulicActuator {
    /// An actuator with longest step `substep` (s), holding `tau0` at angle `q0` with the
    /// valve centred; refused with the first parameter violation
    /// ([`HydraulicParams::validate_linearly_implicit`]).
    pub fn new(
        params: HydraulicParams,
        substep: f64,
        q0: f64,
        tau0: f64,
    ) -> Result<Self, ParamError> {
        params.validate_linearly_implicit(substep)?;
        let (pa, pb) = pressures_for_torque(&params, q0, tau0);
        Ok(Self { params, substep, state: HydraulicState { spool: 0.0, spool_rate: 0.0, pa, pb } })
    }

    /// The parameters.
    pub fn params(&self) -> &HydraulicParams {
        &self.params
    }

    /// The longest step (s).
    pub fn substep(&self) -> f64 {
        self.substep
    }

    /// Output torque (N m) at angle `q` and velocity `qd`.
    pub fn torque(&self, q: f64, qd: f64) -> f64 {
        let k = kinematics(&self.params.geometry, q);
        joint_torque(&self.params, &k, self.state.pa, self.state.pb, k.arm * qd)
    }

    /// Advances by `dt` (s) under valve current `current` (A, held), the joint moving from
    /// `q` at constant `qd`, in the fewest equal linearly implicit steps of at most the
    /// longest step; returns the output torque at the end.
    pub fn step(&mut self, current: f64, q: f64, qd: f64, dt: f64) -> f64 {
        let p = self.params;
        let u = spool_command(current, p.rated_current);
        let n = substeps(dt, self.substep);
        let h = dt.max(0.0) / n as f64;
        let mut y = self.state.to_array();
        if p.spool == SpoolModel::Instant {
            y[0] = u;
        }
        for j in 0..n {
            y = rosenbrock::step(&p, &y, q + qd * (j as f64 * h), qd, u, h);
        }
        self.state = HydraulicState::from_array(y);
        self.torque(q + qd * dt, qd)
    }
}

/// Number of sub-steps of at most `h` in `dt` (at least 1; 1 for a non-positive `dt`).
pub fn substeps(dt: f64, h: f64) -> usize {
    let n = libm::ceil(dt / h * (1.0 - 1e-12));
    if n.is_finite() && n >= 1.0 {
        n as usize
    } else {
        1
    }
}

/// Clamps the pressures of `[x, x', p_A, p_B]` at the vapour pressure (and a non-finite
/// pressure to it).
pub fn clamp_pressures(p: &HydraulicParams, y: &mut [f64; 4]) {
    for pi in &mut y[2..4] {
        if !(*pi >= p.vapour_pressure) {
            *pi = p.vapour_pressure;
        }
    }
}
