//! Orientation along the geodesic: a scalar jerk-limited profile of the rotation angle.
//!
//! Inputs: the current orientation `q0` (unit quaternion `[w, x, y, z]`, body to world), its
//! world-frame angular velocity `w` (rad/s) and acceleration (rad/s^2), the target
//! orientation `q1`, and limits on the angular velocity, acceleration and jerk about the
//! rotation axis. The error rotation `r = log(q1 q0^*)` (world frame, `|r| <= pi`) gives the
//! axis `u = r / |r|` and the angle `|r|`; one axis of [`Motion`] takes the path parameter
//! `s` from 0 (with `s' = u . w`, `s'' = u . w_dot`) to `|r|` at rest. Output at time `t`:
//! `q(t) = exp(s(t) u) q0`, `w(t) = s'(t) u`, `w_dot(t) = s''(t) u`. The components of the
//! current angular velocity and acceleration across `u` are not followed (the path is the
//! geodesic; a start that turns across it changes its rate there at once): plan from rest
//! or from the previous plan's own sample. Below an angle of `sqrt(eps)` the axis is that of
//! `w` (the x axis at rest), so the plan stays defined.
//!
//! Reference: D. Berscheid, T. Kröger, RSS 2021 (the generator); J. Sola, "Quaternion
//! kinematics for the error-state Kalman filter", 2017, sec. 4 (exp and log).
use crate::error::MotionError;
use crate::generator::{Motion, Plan};
use crate::state::{Limits, State};
use fpu_real::Real;
use hamilton_quat::{Quat, Vec3};

/// A jerk-limited rotation along the geodesic from one orientation to another.
#[derive(Clone, Copy, Debug)]
pub struct OrientationMotion<T> {
    motion: Motion<T, 1>,
    start: Quat<T>,
    axis: Vec3<T>,
}

impl<T: Real> OrientationMotion<T> {
    /// The generator with angular limits (rad/s, rad/s^2, rad/s^3), or which one is bad.
    pub fn new(limits: Limits<T>) -> Result<Self, MotionError> {
        let z = T::zero();
        Ok(Self {
            motion: Motion::new([limits])?,
            start: Quat::identity(),
            axis: Vec3::new(T::one(), z, z),
        })
    }

    /// Plans from `q0` turning at `w` (accelerating at `w_dot`, world frame) to `q1` at rest.
    /// A non-finite input is [`MotionError::State`] (the previous plan is kept).
    pub fn plan(
        &mut self,
        q0: &Quat<T>,
        w: &Vec3<T>,
        w_dot: &Vec3<T>,
        q1: &Quat<T>,
    ) -> Result<Plan<T>, MotionError> {
        let finite =
            q0.is_finite() && q1.is_finite() && w.iter().chain(w_dot.iter()).all(|x| x.finite());
        if !finite || q0.norm() <= T::EPS {
            return Err(MotionError::State { axis: 0 });
        }
        let q0 = q0.normalize();
        let r = (*q1 * q0.conjugate()).log();
        let angle = r.norm();
        let axis = if angle > T::EPS.root() {
            r / angle
        } else if w.norm() > T::EPS.root() {
            w.normalize()
        } else {
            Vec3::new(T::one(), T::zero(), T::zero())
        };
        let start = State::new(T::zero(), axis.dot(w), axis.dot(w_dot));
        let plan = self.motion.plan(&[start], &[State::new(angle, T::zero(), T::zero())])?;
        (self.start, self.axis) = (q0, axis);
        Ok(plan)
    }

    /// Orientation, angular velocity and angular acceleration (world frame) at `t`.
    pub fn sample(&self, t: T) -> (Quat<T>, Vec3<T>, Vec3<T>) {
        let [s] = self.motion.sample(t);
        (Quat::exp(&(self.axis * s.p)) * self.start, self.axis * s.v, self.axis * s.a)
    }

    /// The underlying one-axis generator (its profile is the angle's).
    pub fn motion(&self) -> &Motion<T, 1> {
        &self.motion
    }
}
