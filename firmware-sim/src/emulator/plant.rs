//! The true plant: rigid-body dynamics by the articulated-body algorithm of `rbd-dynamics`,
//! joint friction, hydraulic actuators, an optional external force at the end effector,
//! integrated with a fixed step.
//!
//! State `q, qd` (N). Per step of length `dt`:
//!
//! ```text
//! tau_act = actuators.step(tau_cmd)                    (torque loop, see actuator.rs, or
//!                                                        the physical drives, hydraulic/drives.rs)
//! tau_f   = b qd + (F_c + (F_s - F_c) exp(-(qd/v_s)^2)) tanh(qd / v_eps)
//! tau_ext = J(q)^T [f_ext; 0]                           (push at the end effector)
//! tau_s   = stop torques beyond the joint limits
//! qdd     = ABA(q, qd, tau_act - tau_f + tau_ext + tau_s)
//! qd     += dt qdd;   q += dt qd                        (semi-implicit Euler)
//! ```
//!
//! Friction: viscous `b`, Coulomb `F_c` and a Stribeck breakaway `F_s >= F_c` decaying over
//! `v_s` (C. Canudas de Wit et al., "A new model for control of systems with friction",
//! IEEE TAC 40(3), 1995, static part), with the sign function regularised by `tanh(qd/v_eps)`
//! so that the right-hand side stays Lipschitz for a fixed-step integrator. The regularised
//! friction has slope `F_s / v_eps` at rest; the explicit friction term is stable while
//! `dt F_s / v_eps` stays well below the smallest effective joint inertia, which a test
//! checks at the start posture.
//!
//! Joint stops: beyond a limit the joint meets a one-sided spring-damper,
//! `tau_s = -k (q - q_lim) - d qd` while it pushes into the stop and never pulling, so a
//! controller that drives a joint past its range meets the mechanics a real arm has
//! (parameters in [`crate::emulator::config`]).
//!
//! Semi-implicit (symplectic) Euler keeps the energy of the unactuated, frictionless arm
//! bounded instead of drifting (E. Hairer et al., *Geometric Numerical Integration*, 2006,
//! sec. VI.3); its cost is one ABA per step.
use crate::emulator::actuator::{ActuatorParams, Actuators};
use crate::emulator::generated::AbaFn;
use crate::emulator::hydraulic::drives::PhysicalDrives;
use nalgebra::{Matrix3, SVector, Vector3};
use rbd_dynamics::{Data, Dynamics, Model};

/// Friction parameters of one joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionParams {
    /// Viscous coefficient `b` (N m s / rad).
    pub viscous: f64,
    /// Coulomb level `F_c` (N m).
    pub coulomb: f64,
    /// Breakaway (static) level `F_s >= F_c` (N m).
    pub breakaway: f64,
    /// Stribeck velocity `v_s` (rad/s).
    pub stribeck_velocity: f64,
    /// Regularisation velocity `v_eps` of the sign function (rad/s).
    pub smoothing_velocity: f64,
}

impl FrictionParams {
    /// The friction torque at joint velocity `qd` (opposes motion when subtracted).
    pub fn torque(&self, qd: f64) -> f64 {
        let r = qd / self.stribeck_velocity;
        let level = self.coulomb + (self.breakaway - self.coulomb) * libm::exp(-r * r);
        self.viscous * qd + level * libm::tanh(qd / self.smoothing_velocity)
    }

    /// No friction at all.
    pub fn none() -> Self {
        Self {
            viscous: 0.0,
            coulomb: 0.0,
            breakaway: 0.0,
            stribeck_velocity: 1.0,
            smoothing_velocity: 1.0,
        }
    }
}

/// A mechanical end stop pair of one joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StopParams {
    /// Lower limit (rad).
    pub q_min: f64,
    /// Upper limit (rad).
    pub q_max: f64,
    /// Stiffness (N m / rad).
    pub stiffness: f64,
    /// Damping while in contact (N m s / rad).
    pub damping: f64,
}

impl StopParams {
    /// The stop torque at `(q, qd)`: zero inside the range, pushing back outside.
    pub fn torque(&self, q: f64, qd: f64) -> f64 {
        if q < self.q_min {
            (self.stiffness * (self.q_min - q) - self.damping * qd).max(0.0)
        } else if q > self.q_max {
            (-self.stiffness * (q - self.q_max) - self.damping * qd).min(0.0)
        } else {
            0.0
        }
    }
}

/// The emulated arm; its rigid-body dynamics come from `D`: the generic algorithms on a
/// [`Model`] (the default), or a robot's generated code (see [`Dynamics`]).
#[derive(Clone, Debug)]
pub struct Plant<const N: usize, D: Dynamics<f64, N> = Model<f64, N>> {
    /// The true rigid-body model (with any payload merged in).
    pub model: D,
    data: Data<f64, N>,
    /// Joint positions (rad).
    pub q: SVector<f64, N>,
    /// Joint velocities (rad/s).
    pub qd: SVector<f64, N>,
    /// Last joint accelerations (rad/s^2).
    pub qdd: SVector<f64, N>,
    /// The actuators (reduced model); with physical drives their `tau` is the drives' output.
    pub actuators: Actuators<N>,
    /// Physical hydraulic drives in place of the reduced model (`None`: the reduced model).
    pub hydraulic: Option<PhysicalDrives<N>>,
    /// Friction per joint.
    pub friction: [FrictionParams; N],
    /// End stops per joint (`None`: no stops).
    pub stops: Option<[StopParams; N]>,
    /// External force at the end-effector origin, world frame (N); zero when absent.
    pub f_ext: Vector3<f64>,
    /// Integration step (s).
    pub dt: f64,
    /// Plant time (s).
    pub t: f64,
    /// The robot's generated ABA in place of `model`'s, for a true model that is a built-in
    /// robot's rigid body ([`crate::emulator::generated`]; `None`: `model`'s).
    pub generated_aba: Option<AbaFn<N>>,
}

impl<const N: usize, D: Dynamics<f64, N>> Plant<N, D> {
    /// The arm at rest at `q0`, its actuators already holding it against gravity.
    pub fn new(
        model: D,
        friction: [FrictionParams; N],
        actuators: [ActuatorParams; N],
        dt: f64,
        q0: SVector<f64, N>,
    ) -> Self {
        let mut data = Data::new();
        let g = *model.gravity(&mut data, &q0);
        let tau0: [f64; N] = g.into();
        Self {
            model,
            data,
            q: q0,
            qd: SVector::zeros(),
            qdd: SVector::zeros(),
            actuators: Actuators::new(actuators, tau0),
            hydraulic: None,
            friction,
            stops: None,
            f_ext: Vector3::zeros(),
            dt,
            t: 0.0,
            generated_aba: None,
        }
    }

    /// Friction torques at the current velocity.
    pub fn friction_torque(&self) -> SVector<f64, N> {
        SVector::from_fn(|i, _| self.friction[i].torque(self.qd[i]))
    }

    /// The rigid-body acceleration under actuator torques `tau_act` (friction and external
    /// force included), without advancing.
    pub fn acceleration(&mut self, tau_act: &SVector<f64, N>) -> SVector<f64, N> {
        let mut tau = tau_act - self.friction_torque();
        if let Some(stops) = &self.stops {
            for i in 0..N {
                tau[i] += stops[i].torque(self.q[i], self.qd[i]);
            }
        }
        if self.f_ext != Vector3::zeros() {
            let Jv = self.model.jacobian(&mut self.data, &self.q).fixed_rows::<3>(0);
            tau += Jv.transpose() * self.f_ext;
        }
        match self.generated_aba {
            Some(aba) => {
                aba(&mut self.data, &self.q, &self.qd, &tau);
                self.data.qdd
            }
            None => *self.model.aba(&mut self.data, &self.q, &self.qd, &tau),
        }
    }

    /// Advances one step under the torque command `cmd`.
    pub fn step(&mut self, cmd: &[f64; N]) {
        let tau_act = match &mut self.hydraulic {
            Some(h) => {
                let (q, qd): ([f64; N], [f64; N]) = (self.q.into(), self.qd.into());
                self.actuators.tau = h.step(cmd, &q, &qd, self.dt);
                SVector::<f64, N>::from(self.actuators.tau)
            }
            None => SVector::<f64, N>::from(*self.actuators.step(cmd, self.dt)),
        };
        self.step_applied(&tau_act);
    }

    /// Advances one step with `tau_act` applied at the joints as it is (the actuators
    /// bypassed): the rigid body, friction, stops and external force only.
    pub fn step_applied(&mut self, tau_act: &SVector<f64, N>) {
        self.qdd = self.acceleration(tau_act);
        self.qd += self.qdd * self.dt;
        self.q += self.qd * self.dt;
        self.t += self.dt;
    }

    /// End-effector position and rotation `o_R_ee` of the true model at the current `q`.
    pub fn ee_pose(&mut self) -> (Vector3<f64>, Matrix3<f64>) {
        self.model.forward_kinematics(&mut self.data, &self.q);
        (self.data.oX_ee.trans, self.data.oX_ee.rot)
    }

    /// Mechanical energy `1/2 qd^T M qd - sum m_i g . c_i` (J) of the rigid body.
    pub fn energy(&mut self) -> f64 {
        let M = *self.model.crba(&mut self.data, &self.q);
        self.model.forward_kinematics(&mut self.data, &self.q);
        let kinetic = 0.5 * (self.qd.transpose() * M * self.qd)[(0, 0)];
        let mut potential = 0.0;
        let model = self.model.model();
        for i in 0..N {
            let I = &model.inertias()[i];
            let c_world = self.data.oX_i[i].point(&I.com().unwrap_or_default());
            potential -= I.m * model.gravity().dot(&c_world);
        }
        kinetic + potential
    }

    /// The same plant, state and all, with its rigid-body dynamics from `dynamics` (e.g. the
    /// robot's generated code wrapping [`Self::model`]'s model).
    pub fn with_dynamics<E: Dynamics<f64, N>>(self, dynamics: E) -> Plant<N, E> {
        Plant {
            model: dynamics,
            data: self.data,
            q: self.q,
            qd: self.qd,
            qdd: self.qdd,
            actuators: self.actuators,
            hydraulic: self.hydraulic,
            friction: self.friction,
            stops: self.stops,
            f_ext: self.f_ext,
            dt: self.dt,
            t: self.t,
            generated_aba: None,
        }
    }
}
