//! The interface between a servo loop and a control law.
//!
//! The loop does not care which law runs: it engages the law at the measured state, then
//! per tick hands it the model's kinematics and dynamics with their workspace, a
//! [`TickInput`] (measured `q`, estimated `qd`, the reference) and the period, and gets
//! back a [`TickOutput`] (joint torques, a status, the law's detail). A trait rather than
//! one concrete controller type lets firmware run the task-space controllers of
//! `taskspace-control` and tests run a simple joint-space law through the same loop.
use crate::tick::{TickInput, TickOutput};
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::{Data, Dynamics, Model};

/// A control law run once per servo tick; `D` gives it the kinematics and dynamics (the
/// generic algorithms on a [`Model`] by default, or a robot's generated code).
pub trait ControlLaw<T: Real, const N: usize, D: Dynamics<T, N> = Model<T, N>> {
    /// What the law tracks (e.g. a task-space pose with its derivatives).
    type Reference: Copy;
    /// What the law reports per tick (e.g. singularity damping active).
    type Status: Copy + core::fmt::Debug;
    /// What else a tick returns (e.g. the task error); `()` for nothing.
    type Detail;

    /// Called when the loop starts controlling, with the measured state; laws with internal
    /// state (integrators, differentiators) initialise it here.
    fn engage(&mut self, q: &SVector<T, N>, qd: &SVector<T, N>);

    /// One tick of period `dt` (s): joint torques (N m) for the measured state, with the
    /// status. `data` is the model's workspace, overwritten.
    fn tick(
        &mut self,
        model: &D,
        data: &mut Data<T, N>,
        input: &TickInput<T, N, Self::Reference>,
        dt: T,
    ) -> TickOutput<T, N, Self::Status, Self::Detail>;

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
    /// joint limits and the hold after a fault (`taskspace_servo::fault`). Default zero:
    /// those reduce to flags and zero torque.
    fn joint_damping(&self) -> SVector<T, N> {
        SVector::zeros()
    }

    /// The soft joint limits' spring and damper, derived by the law for the loop it runs
    /// behind. Default `None`: the loop's own (`taskspace_servo::FaultConfig::new`).
    fn soft_limit(&self) -> Option<SoftLimit<T, N>> {
        None
    }
}

/// A soft joint limit's gains per joint: the torque inside the zone is
/// `stiffness * depth - damping * qd` (towards the limit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoftLimit<T: Real, const N: usize> {
    /// Stiffness (N m / rad).
    pub stiffness: SVector<T, N>,
    /// Damping (N m s / rad).
    pub damping: SVector<T, N>,
}
