//! One joint's actuator on a test bench: the joint blocked, moved sinusoidally, or carrying
//! a link under gravity; stepped by RK4 sub-steps of actuator and joint together.
//!
//! Link load (a one-link arm, `q = 0` horizontal): `J q'' = tau - m l_c g cos q - b q'`
//! (`J` kg m^2 about the axis, `m l_c` kg m, `g` m/s^2, `b` N m s/rad). Blocked and imposed
//! loads give `q(t)` exactly and integrate the actuator states alone. Inputs are held over
//! a step (zero-order hold, as a controller's output); the pressures are clamped at the
//! vapour pressure after each sub-step, as in [`super::actuator`].
use super::actuator::{clamp_pressures, pressures_for_torque, rates, rk4, substeps};
use super::geometry::{joint_torque, kinematics};
use super::params::{HydraulicParams, ParamError, SpoolModel};
use super::valve::spool_command;

/// A link carried by the joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkLoad {
    /// Inertia about the joint axis (kg m^2).
    pub inertia: f64,
    /// Mass times centre-of-mass distance (kg m).
    pub mass_moment: f64,
    /// Gravity (m/s^2).
    pub gravity: f64,
    /// Joint viscous damping (N m s/rad).
    pub damping: f64,
}

/// What the joint does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Load {
    /// Held at angle `q` (rad).
    Blocked {
        /// Angle (rad).
        q: f64,
    },
    /// Moved as `q0 + amplitude sin(2 pi f t)` (rad, Hz).
    Sine {
        /// Mean angle (rad).
        q0: f64,
        /// Amplitude (rad).
        amplitude: f64,
        /// Frequency (Hz).
        frequency_hz: f64,
    },
    /// Carrying a link.
    Link(LinkLoad),
}

/// The bench: actuator state and joint state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bench {
    params: HydraulicParams,
    load: Load,
    substep: f64,
    /// Time (s).
    pub t: f64,
    /// `[q, q', x, x', p_A, p_B]`.
    pub y: [f64; 6],
}

impl Bench {
    /// A bench at angle `q0` (at rest; for a sine load its start), the chambers holding
    /// `tau0` (N m) with the valve centred; sub-step `substep` (s).
    pub fn new(
        params: HydraulicParams,
        load: Load,
        substep: f64,
        q0: f64,
        tau0: f64,
    ) -> Result<Self, ParamError> {
        params.validate(substep)?;
        if let Load::Link(l) = load {
            if !(l.inertia > 0.0 && l.inertia.is_finite()) {
                return Err(ParamError::NotPositive("link inertia", l.inertia));
            }
        }
        let q0 = match load {
            Load::Blocked { q } => q,
            Load::Sine { q0, .. } => q0,
            Load::Link(_) => q0,
        };
        let (pa, pb) = pressures_for_torque(&params, q0, tau0);
        Ok(Self { params, load, substep, t: 0.0, y: [q0, 0.0, 0.0, 0.0, pa, pb] })
    }

    /// The parameters.
    pub fn params(&self) -> &HydraulicParams {
        &self.params
    }

    /// Joint angle and velocity at time `t` for an imposed load (`None` for a link).
    fn imposed(&self, t: f64) -> Option<(f64, f64)> {
        match self.load {
            Load::Blocked { q } => Some((q, 0.0)),
            Load::Sine { q0, amplitude, frequency_hz } => {
                let w = 2.0 * core::f64::consts::PI * frequency_hz;
                Some((q0 + amplitude * libm::sin(w * t), amplitude * w * libm::cos(w * t)))
            }
            Load::Link(_) => None,
        }
    }

    /// Actuator output torque now (N m).
    pub fn torque(&self) -> f64 {
        let k = kinematics(&self.params.geometry, self.y[0]);
        joint_torque(&self.params, &k, self.y[4], self.y[5], k.arm * self.y[1])
    }

    /// Advances by `dt` (s) under valve current `current` (A, held).
    pub fn step(&mut self, current: f64, dt: f64) {
        self.step_command(spool_command(current, self.params.rated_current), dt);
    }

    /// Advances by `dt` (s) under the normalised spool command `u` in `[-1, 1]` (held).
    pub fn step_command(&mut self, u: f64, dt: f64) {
        let p = self.params;
        let u = if u.is_finite() { u.clamp(-1.0, 1.0) } else { 0.0 };
        if p.spool == SpoolModel::Instant {
            self.y[2] = u;
        }
        let n = substeps(dt, self.substep);
        let h = dt / n as f64;
        for j in 0..n {
            let t0 = self.t + j as f64 * h;
            self.y = match self.load {
                Load::Link(l) => rk4(&self.y, t0, h, |_, y| {
                    let hy = rates(&p, &[y[2], y[3], y[4], y[5]], y[0], y[1], u);
                    let k = kinematics(&p.geometry, y[0]);
                    let tau = joint_torque(&p, &k, y[4], y[5], k.arm * y[1]);
                    let qdd =
                        (tau - l.mass_moment * l.gravity * libm::cos(y[0]) - l.damping * y[1])
                            / l.inertia;
                    [y[1], qdd, hy[0], hy[1], hy[2], hy[3]]
                }),
                _ => {
                    let hy = rk4(&[self.y[2], self.y[3], self.y[4], self.y[5]], t0, h, |t, y| {
                        let (q, qd) = self.imposed(t).unwrap_or((0.0, 0.0));
                        rates(&p, y, q, qd, u)
                    });
                    let (q, qd) = self.imposed(t0 + h).unwrap_or((0.0, 0.0));
                    [q, qd, hy[0], hy[1], hy[2], hy[3]]
                }
            };
            let mut hyd = [self.y[2], self.y[3], self.y[4], self.y[5]];
            clamp_pressures(&p, &mut hyd);
            (self.y[4], self.y[5]) = (hyd[2], hyd[3]);
        }
        self.t += dt;
    }
}
