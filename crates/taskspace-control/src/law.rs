//! What a control law reads in one tick and what it returns: the one signature of the eight
//! laws of SPEC sec. 3.
//!
//! [`LawInput`] is built once per tick by [`crate::TaskController::tick`] after the model
//! output has been checked: the configuration, the model's kinematics and dynamics (for
//! `RNEA` at `q_r`, controller 1, and `Jdot`, controller 3) with its workspace (`M`,
//! `C + g`, poses, `J`, `Jdot qd` at the measured state), the task rows of `J` (M x N), the
//! damped factor of `J J^T`, the factor of `M` and, for controllers 6-8, `M^-1 J^T` with the
//! factor of `J M^-1 J^T`, the measured `q, qd` (N), the period `dt`, and the laws' state
//! (controllers 1-2 and 3). Every law is
//! `fn cK(x: &mut LawInput, r: &SVector<T, M>) -> SVector<T, N>`: it reads the input with
//! the task reference `r` (`xd_r` for 1-2, `y = xdd_r - Jdot qd` for 3-8, M rows, world
//! frame), advances its own state, and returns joint torques (N); the tick wraps them into
//! a [`LawOutput`].
use crate::config::Config;
use crate::hhs::HhsState;
use crate::nullspace::Objective;
use crate::pinv::{DampedCholesky, WeightedInverse};
use crate::task::TaskError;
use crate::velocity::VelocityState;
use fpu_real::Real;
use nalgebra::{SMatrix, SVector};
use rbd_dynamics::{Cholesky, Data};

/// The per-tick inputs every law reads, and the laws' state (module docs).
pub(crate) struct LawInput<'a, T: Real, const N: usize, const M: usize, D> {
    /// Gains and options.
    pub cfg: &'a Config<T, N>,
    /// The null-space objective (`cfg.null` with the criterion and the limits).
    pub objective: Objective<'a, T, N>,
    /// The model's kinematics and dynamics.
    pub dynamics: &'a D,
    /// Their workspace at the measured state; controller 1 overwrites it with the dynamics
    /// at `q_r`.
    pub data: &'a mut Data<T, N>,
    /// The task rows of the end-effector Jacobian.
    pub J: &'a SMatrix<T, M, N>,
    /// Damped factor of `J J^T`.
    pub A: &'a DampedCholesky<T, M>,
    /// Factor of `M` (controllers 6-8, and every controller with `MassCheck::Always`).
    pub mass: &'a Cholesky<T, N>,
    /// `M^-1 J^T` and the factor of `J M^-1 J^T` (controllers 6-8).
    pub W: &'a WeightedInverse<T, N, M>,
    /// Measured joint positions.
    pub q: &'a SVector<T, N>,
    /// Measured (filtered) joint velocities.
    pub qd: &'a SVector<T, N>,
    /// Tick period (s).
    pub dt: T,
    /// The state of controllers 1 and 2 (`q_r`, `qd_r`, the differentiator of `qd_r`).
    pub vel: &'a mut VelocityState<T, N>,
    /// The state of controller 3 (its differentiators, with numerical derivatives).
    pub hhs: &'a mut HhsState<T, N, M>,
}

/// What the control law of one tick produced.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LawOutput<T: Real, const N: usize, const M: usize> {
    /// Joint torques, not yet checked or saturated.
    pub tau: SVector<T, N>,
    /// The task error.
    pub error: TaskError<T>,
    /// `xd_r` (controllers 1-2) or `xdd_r` (3-8).
    pub reference: SVector<T, M>,
    /// Whether a damped factor was in use.
    pub damped: bool,
}
