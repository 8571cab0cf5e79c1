//! What one tick of a control law reads and returns, the same types for every law.
//!
//! In ([`TickInput`]): the measured joint positions `q` and the (estimated) velocities `qd`
//! (N, rad or m and per second), and the law's reference `R` (a task-space pose with its
//! derivatives for the task-space controllers, a posture for a joint-space law). Out
//! ([`TickOutput`]): joint torques (N, N m or N), the law's status `S`, and its detail `X`
//! (what else the law reports, e.g. the task error; `()` for nothing).
use fpu_real::Real;
use nalgebra::SVector;

/// What a tick reads besides the model: the measured joint state and the reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickInput<T: Real, const N: usize, R> {
    /// Measured joint positions.
    pub q: SVector<T, N>,
    /// Measured (filtered) joint velocities.
    pub qd: SVector<T, N>,
    /// What the law tracks.
    pub reference: R,
}

/// What a tick returns: joint torques, the status that tells how they were obtained, and
/// the law's detail.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickOutput<T: Real, const N: usize, S, X = ()> {
    /// Joint torques.
    pub tau: SVector<T, N>,
    /// How `tau` was obtained (e.g. singularity damping active, a model fault).
    pub status: S,
    /// What else the law reports (e.g. the task error and reference).
    pub detail: X,
}
