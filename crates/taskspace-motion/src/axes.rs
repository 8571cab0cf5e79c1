//! Thin wrappers of [`Motion`] for joint space (`N` joints) and Cartesian position (3 axes).
//!
//! Inputs and outputs are nalgebra vectors: joint positions (rad or m), velocities and
//! accelerations of `N` joints; or the position of a point in world coordinates (m), its
//! velocity (m/s) and acceleration (m/s^2). The Cartesian limits apply per world axis, so
//! the speed along a diagonal can reach `sqrt(3) v_max`; all axes arrive together (time
//! synchronisation, not phase synchronisation: each axis has its own profile shape, so the
//! path from rest to rest is not the straight line, though each axis moves monotonically).
//!
//! Reference: D. Berscheid, T. Kröger, RSS 2021 (the N-axis generator they wrap).
use crate::error::MotionError;
use crate::generator::{Motion, Plan};
use crate::state::{Limits, State};
use fpu_real::Real;
use nalgebra::SVector;

/// Positions, velocities and accelerations of `N` axes.
pub type Triple<T, const N: usize> = (SVector<T, N>, SVector<T, N>, SVector<T, N>);

/// A jerk-limited joint-space motion of `N` joints.
#[derive(Clone, Copy, Debug)]
pub struct JointMotion<T, const N: usize> {
    motion: Motion<T, N>,
}

/// A jerk-limited motion of a point in 3-D (world coordinates).
pub type CartesianMotion<T> = JointMotion<T, 3>;

impl<T: Real, const N: usize> JointMotion<T, N> {
    /// The generator with per-joint limits, or which one is bad ([`MotionError::Limit`]).
    pub fn new(limits: [Limits<T>; N]) -> Result<Self, MotionError> {
        Ok(Self { motion: Motion::new(limits)? })
    }

    /// The same limits on every axis (the Cartesian case).
    pub fn uniform(limits: Limits<T>) -> Result<Self, MotionError> {
        Self::new([limits; N])
    }

    /// Plans from the current positions, velocities and accelerations to the target ones;
    /// errors and fallbacks as [`Motion::plan`].
    pub fn plan(
        &mut self,
        current: &Triple<T, N>,
        target: &Triple<T, N>,
    ) -> Result<Plan<T>, MotionError> {
        let s = |x: &Triple<T, N>, i: usize| State::new(x.0[i], x.1[i], x.2[i]);
        let start: [State<T>; N] = core::array::from_fn(|i| s(current, i));
        let goal: [State<T>; N] = core::array::from_fn(|i| s(target, i));
        self.motion.plan(&start, &goal)
    }

    /// Positions, velocities and accelerations `t` seconds into the plan.
    pub fn sample(&self, t: T) -> Triple<T, N> {
        let s = self.motion.sample(t);
        (
            SVector::from_fn(|i, _| s[i].p),
            SVector::from_fn(|i, _| s[i].v),
            SVector::from_fn(|i, _| s[i].a),
        )
    }

    /// The underlying N-axis generator (profiles, limits, last plan).
    pub fn motion(&self) -> &Motion<T, N> {
        &self.motion
    }
}
