//! Status flags of a joint's torque loop, one bit each.

/// Status of one tick (a set of flags; `Status::OK` is none).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Status(pub u8);

impl Status {
    /// Nothing to report.
    pub const OK: Self = Self(0);
    /// The current is at its limit this tick.
    pub const SATURATED: Self = Self(1);
    /// Fault: the current has been at its limit for longer than allowed.
    pub const SATURATED_TOO_LONG: Self = Self(2);
    /// Fault: the load-cell reading is non-finite or beyond its range; the valve is centred.
    pub const LOAD_CELL_RANGE: Self = Self(4);
    /// Fault: a pressure reading is non-finite or outside its range; the velocity
    /// compensation falls back to the nominal flow gain.
    pub const PRESSURE_RANGE: Self = Self(8);
    /// Fault: the reference or the velocity is non-finite; it is taken as zero.
    pub const BAD_INPUT: Self = Self(16);

    /// Whether every flag of `other` is set.
    pub fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// Whether a fault (anything but `SATURATED`) is set.
    pub fn is_fault(self) -> bool {
        self.0 & !Self::SATURATED.0 != 0
    }

    /// `self` with the flags of `other` set.
    #[must_use]
    pub fn with(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }
}
