//! One axis's kinematic state, its limits, and one phase of constant jerk.
//!
//! Units are the axis's own (m or rad): position `p`, velocity `v` (/s), acceleration `a`
//! (/s^2), jerk `j` (/s^3). Limits are symmetric: `|v| <= v_max`, `|a| <= a_max`,
//! `|j| <= j_max`.
use crate::error::{LimitKind, MotionError};
use fpu_real::Real;

/// Position, velocity and acceleration of one axis.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct State<T> {
    /// Position.
    pub p: T,
    /// Velocity.
    pub v: T,
    /// Acceleration.
    pub a: T,
}

/// A sample of a profile: the state and the jerk applied at that instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample<T> {
    /// Position.
    pub p: T,
    /// Velocity.
    pub v: T,
    /// Acceleration.
    pub a: T,
    /// Jerk.
    pub j: T,
}

/// Symmetric velocity, acceleration and jerk limits of one axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits<T> {
    /// Velocity limit, > 0.
    pub v_max: T,
    /// Acceleration limit, > 0.
    pub a_max: T,
    /// Jerk limit, > 0.
    pub j_max: T,
}

impl<T: Real> State<T> {
    /// A state from its three components.
    pub fn new(p: T, v: T, a: T) -> Self {
        Self { p, v, a }
    }

    /// The state after `t` seconds of constant jerk `j`.
    #[inline]
    pub fn after(&self, j: T, t: T) -> Self {
        let half = T::c(0.5);
        let sixth = T::c(1.0 / 6.0);
        Self {
            p: self.p + t * (self.v + t * (half * self.a + sixth * j * t)),
            v: self.v + t * (self.a + half * j * t),
            a: self.a + j * t,
        }
    }

    /// The state with every component negated (the mirror image used for the other direction).
    pub fn neg(&self) -> Self {
        Self { p: -self.p, v: -self.v, a: -self.a }
    }

    /// Whether every component is finite.
    pub fn finite(&self) -> bool {
        self.p.finite() && self.v.finite() && self.a.finite()
    }
}

impl<T: Real> Limits<T> {
    /// Limits from their three values (checked by [`Limits::check`]).
    pub fn new(v_max: T, a_max: T, j_max: T) -> Self {
        Self { v_max, a_max, j_max }
    }

    /// `Ok` when every limit is positive and finite, else which one of `axis` is not.
    pub fn check(&self, axis: usize) -> Result<(), MotionError> {
        let bad = |kind| Err(MotionError::Limit { axis, kind });
        if !self.v_max.positive_finite() {
            return bad(LimitKind::Velocity);
        }
        if !self.a_max.positive_finite() {
            return bad(LimitKind::Acceleration);
        }
        if !self.j_max.positive_finite() {
            return bad(LimitKind::Jerk);
        }
        Ok(())
    }

    /// `Ok` when `target` is finite and can be reached inside the limits: `|a| <= a_max`,
    /// `|v| <= v_max`, and the velocity just before arrival, where the acceleration was still
    /// zero (`v - a |a| / (2 j_max)`), within `v_max`.
    pub fn check_target(&self, target: &State<T>, axis: usize) -> Result<(), MotionError> {
        let slack = T::one() + T::c(64.0) * T::EPS;
        let drift = target.a * target.a.abs() / (T::c(2.0) * self.j_max);
        let ok = target.finite()
            && target.a.abs() <= self.a_max * slack
            && target.v.abs() <= self.v_max * slack
            && (target.v - drift).abs() <= self.v_max * slack;
        if ok {
            Ok(())
        } else {
            Err(MotionError::Target { axis })
        }
    }
}
