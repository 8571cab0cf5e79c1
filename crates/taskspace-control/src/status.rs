//! Per-tick status flags of a controller: a small bit set in a `u16`.
//!
//! A tick always returns a finite torque; the flags say how it was obtained. Faults
//! ([`Status::MODEL_FAULT`], [`Status::INPUT_FAULT`]) and [`Status::NOT_ENGAGED`] mean the
//! torque is the documented safe torque of [`crate::safe`], not the control law.
use core::ops::{BitOr, BitOrAssign};

/// A set of status flags (bitwise OR of the associated constants).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Status(pub u16);

impl Status {
    /// Nothing to report: the control law ran undamped and unsaturated.
    pub const OK: Status = Status(0);
    /// The pseudo-inverse (or `Lambda`) was damped near a singular posture.
    pub const DAMPED: Status = Status(1);
    /// The model produced something unusable: `M` not positive definite, a non-finite
    /// `M`, `J`, `C + g`, or a non-finite torque. The output is the safe torque.
    pub const MODEL_FAULT: Status = Status(1 << 1);
    /// A non-finite measured state, desired state or tick period, a zero desired quaternion
    /// or a non-positive period. The output is the safe torque.
    pub const INPUT_FAULT: Status = Status(1 << 2);
    /// At least one torque was clamped to the model's limit.
    pub const SATURATED: Status = Status(1 << 3);
    /// The controller has not been engaged: the output is the safe torque.
    pub const NOT_ENGAGED: Status = Status(1 << 4);
    /// The controller (re)initialised its state from the measured state during this tick
    /// (first tick after [`crate::TaskController::engage`] or after a fault).
    pub const RESTARTED: Status = Status(1 << 5);

    /// The raw bits.
    #[inline]
    pub fn bits(self) -> u16 {
        self.0
    }

    /// Whether every flag of `other` is set.
    #[inline]
    pub fn contains(self, other: Status) -> bool {
        self.0 & other.0 == other.0
    }

    /// Sets the flags of `other`.
    #[inline]
    pub fn insert(&mut self, other: Status) {
        self.0 |= other.0;
    }

    /// A model or input fault.
    #[inline]
    pub fn is_fault(self) -> bool {
        self.0 & (Self::MODEL_FAULT.0 | Self::INPUT_FAULT.0) != 0
    }

    /// Whether the torque is the safe fallback rather than the control law.
    #[inline]
    pub fn is_safe_torque(self) -> bool {
        self.is_fault() || self.contains(Self::NOT_ENGAGED)
    }
}

impl BitOr for Status {
    type Output = Status;
    #[inline]
    fn bitor(self, o: Status) -> Status {
        Status(self.0 | o.0)
    }
}

impl BitOrAssign for Status {
    #[inline]
    fn bitor_assign(&mut self, o: Status) {
        self.0 |= o.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_combine_and_classify() {
        let s = Status::DAMPED | Status::SATURATED;
        assert!(s.contains(Status::DAMPED) && s.contains(Status::SATURATED));
        assert!(!s.contains(Status::MODEL_FAULT) && !s.is_fault() && !s.is_safe_torque());
        assert!(Status::INPUT_FAULT.is_fault() && Status::MODEL_FAULT.is_safe_torque());
        assert!(Status::NOT_ENGAGED.is_safe_torque() && !Status::NOT_ENGAGED.is_fault());
        assert_eq!(Status::OK.bits(), 0);
    }
}
