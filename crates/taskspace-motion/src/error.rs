//! The errors of the motion generator: bad limits or states at setup, no profile at run time.
//!
//! Setup errors ([`MotionError::Limit`], [`MotionError::State`], [`MotionError::Target`]) are
//! the caller's to fix; [`MotionError::NoProfile`] is a numerical failure, after which the
//! generator holds the safe stop profile documented on [`crate::Motion::plan`].
use core::fmt;

/// Which of an axis's limits is bad.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitKind {
    /// The velocity limit (units/s).
    Velocity,
    /// The acceleration limit (units/s^2).
    Acceleration,
    /// The jerk limit (units/s^3).
    Jerk,
}

/// Why a motion could not be set up or planned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotionError {
    /// A limit of `axis` is not a positive finite number.
    Limit {
        /// The axis (0-based).
        axis: usize,
        /// Which limit.
        kind: LimitKind,
    },
    /// The start state of `axis` has a non-finite position, velocity or acceleration.
    State {
        /// The axis (0-based).
        axis: usize,
    },
    /// The target state of `axis` is non-finite or outside the limits (`|v| > v_max`,
    /// `|a| > a_max`, or `|v - a |a| / (2 j_max)| > v_max`: the velocity before arrival, where the
    /// acceleration was zero, would be past the limit).
    Target {
        /// The axis (0-based).
        axis: usize,
    },
    /// No profile was found for `axis` (a numerical failure); the generator stops instead.
    NoProfile {
        /// The axis (0-based).
        axis: usize,
    },
}

impl fmt::Display for LimitKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            LimitKind::Velocity => "velocity",
            LimitKind::Acceleration => "acceleration",
            LimitKind::Jerk => "jerk",
        })
    }
}

impl fmt::Display for MotionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MotionError::Limit { axis, kind } => {
                write!(f, "axis {axis}: the {kind} limit must be positive and finite")
            }
            MotionError::State { axis } => {
                write!(f, "axis {axis}: the start state must be finite")
            }
            MotionError::Target { axis } => write!(
                f,
                "axis {axis}: the target state must be finite and inside the velocity and \
                 acceleration limits"
            ),
            MotionError::NoProfile { axis } => write!(
                f,
                "axis {axis}: no jerk-limited profile found (numerical failure); stopping instead"
            ),
        }
    }
}
