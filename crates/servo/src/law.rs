//! The interface between the servo loop and a control law.
//!
//! The servo loop does not care which controller runs: it hands the law the controller's
//! model and workspace, the measured `q`, the estimated `qd`, the reference and the period,
//! and gets back joint torques and a status. Keeping this a trait (rather than one concrete
//! controller type) lets firmware run the task-space controllers of `taskspace-control` and tests
//! run a simple joint-space law through the same loop.
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::{Data, Dynamics, Model};
use taskspace_control::{Desired, Status, TaskController, TickInput};

/// A control law run once per servo tick; `D` gives it the kinematics and dynamics (the
/// generic algorithms on a [`Model`] by default, or a robot's generated code).
pub trait ControlLaw<T: Real, const N: usize, D: Dynamics<T, N> = Model<T, N>> {
    /// What the law tracks (e.g. a task-space pose with its derivatives).
    type Reference;
    /// What the law reports per tick (e.g. singularity damping active).
    type Status: Copy + core::fmt::Debug;

    /// Called when the loop starts controlling, with the first measured state; laws with
    /// internal state (integrators, differentiators) initialise it here.
    fn engage(&mut self, model: &D, data: &mut Data<T, N>, q: &SVector<T, N>);

    /// One tick: joint torques (N m) for the measured state, and the status.
    fn tick(
        &mut self,
        model: &D,
        data: &mut Data<T, N>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        reference: &Self::Reference,
        dt: T,
    ) -> (SVector<T, N>, Self::Status);

    /// Whether a status allows its torques to be applied (false: the loop faults).
    fn healthy(status: &Self::Status) -> bool;

    /// Whether an unhealthy status blames the law's model (the loop then holds without
    /// gravity compensation). Default: no.
    fn model_fault(_status: &Self::Status) -> bool {
        false
    }

    /// Whether the law damped its solution at a (near) singular posture. Default: no.
    fn damped(_status: &Self::Status) -> bool {
        false
    }

    /// Per-joint damping (N m s / rad) the loop may use for its safe behaviours: soft
    /// joint limits and the hold after a fault (see [`crate::fault`]). Default zero: those
    /// reduce to flags and zero torque.
    fn joint_damping(&self) -> SVector<T, N> {
        SVector::zeros()
    }
}

/// The task-space controllers of `taskspace-control` as servo-loop laws: the reference is the
/// desired task state, the status the controller's flag set; a tick whose torque is the
/// controller's own fallback (a model or input fault) is unhealthy, so the loop latches.
impl<T: Real, const N: usize, const M: usize, D: Dynamics<T, N>> ControlLaw<T, N, D>
    for TaskController<T, N, M>
{
    type Reference = Desired<T>;
    type Status = Status;

    fn engage(&mut self, _model: &D, _data: &mut Data<T, N>, q: &SVector<T, N>) {
        TaskController::engage(self, q, &SVector::zeros());
    }

    fn tick(
        &mut self,
        model: &D,
        data: &mut Data<T, N>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        reference: &Desired<T>,
        dt: T,
    ) -> (SVector<T, N>, Status) {
        let input = TickInput { q: *q, qd: *qd, desired: *reference };
        let out = TaskController::tick(self, model, data, &input, dt);
        (out.tau, out.status)
    }

    fn healthy(status: &Status) -> bool {
        !status.is_safe_torque()
    }

    fn model_fault(status: &Status) -> bool {
        status.contains(Status::MODEL_FAULT)
    }

    fn damped(status: &Status) -> bool {
        status.contains(Status::DAMPED)
    }

    /// The controller's safe-torque damping `K_safe`.
    fn joint_damping(&self) -> SVector<T, N> {
        self.config().joint.ksafe
    }
}
