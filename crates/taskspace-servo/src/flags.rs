//! What the servo loop detected during one tick: a bit set, one flag per detection of the
//! table in [`crate::fault`].
/// What the loop detected during one tick (a bit set, see the module table).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Flags(pub u32);

impl Flags {
    /// Nothing detected.
    pub const NONE: Flags = Flags(0);
    /// A measured position was NaN or infinite.
    pub const NON_FINITE: Flags = Flags(1);
    /// A measured position was outside the limits plus margin.
    pub const OUT_OF_RANGE: Flags = Flags(1 << 1);
    /// A joint was flagged invalid by the electronics.
    pub const INVALID: Flags = Flags(1 << 2);
    /// The frame was not fresh.
    pub const STALE: Flags = Flags(1 << 3);
    /// The read failed or frames were skipped.
    pub const DROPPED: Flags = Flags(1 << 4);
    /// The tick started late or ran too long.
    pub const OVERRUN: Flags = Flags(1 << 5);
    /// A torque was clamped to its limit.
    pub const SATURATED: Flags = Flags(1 << 6);
    /// The law damped its pseudo-inverse at a (near) singular posture (the controller's
    /// `Status::DAMPED`; printed `singular`, the name of the reports).
    pub const DAMPED: Flags = Flags(1 << 7);
    /// The law's model was unusable.
    pub const MODEL_FAULT: Flags = Flags(1 << 8);
    /// The law was otherwise unhealthy or its torque not finite.
    pub const LAW_FAULT: Flags = Flags(1 << 9);
    /// A joint was inside the soft-limit zone.
    pub const JOINT_LIMIT: Flags = Flags(1 << 10);
    /// The torque write failed.
    pub const ACTUATOR: Flags = Flags(1 << 11);
    /// A joint's reading did not change over `stuck_frames` fresh frames.
    pub const STUCK: Flags = Flags(1 << 12);
    /// The command watchdog holds the arm (no accepted frame for its time).
    pub const WATCHDOG: Flags = Flags(1 << 13);
    /// A torque's change was limited to the torque-rate limit.
    pub const RATE_LIMITED: Flags = Flags(1 << 14);
    /// The link-quality monitor finds the link too poor for the law.
    pub const LINK_POOR: Flags = Flags(1 << 15);
    /// The collision monitor detected a collision (its residual over the thresholds for
    /// their ticks; [`crate::contact`]).
    pub const COLLISION: Flags = Flags(1 << 16);

    /// Every flag with its name, for reports.
    pub const NAMED: [(Flags, &'static str); 17] = [
        (Self::NON_FINITE, "non-finite"),
        (Self::OUT_OF_RANGE, "out-of-range"),
        (Self::INVALID, "invalid"),
        (Self::STALE, "stale"),
        (Self::DROPPED, "dropped"),
        (Self::OVERRUN, "overrun"),
        (Self::SATURATED, "saturated"),
        (Self::DAMPED, "singular"),
        (Self::MODEL_FAULT, "model-fault"),
        (Self::LAW_FAULT, "law-fault"),
        (Self::JOINT_LIMIT, "joint-limit"),
        (Self::ACTUATOR, "actuator"),
        (Self::STUCK, "stuck"),
        (Self::WATCHDOG, "watchdog"),
        (Self::RATE_LIMITED, "rate-limited"),
        (Self::LINK_POOR, "link-poor"),
        (Self::COLLISION, "collision"),
    ];

    /// Whether every flag of `other` is set.
    #[inline]
    pub fn contains(self, other: Flags) -> bool {
        self.0 & other.0 == other.0
    }

    /// Whether any flag of `other` is set.
    #[inline]
    pub fn intersects(self, other: Flags) -> bool {
        self.0 & other.0 != 0
    }

    /// Sets the flags of `other`.
    #[inline]
    pub fn insert(&mut self, other: Flags) {
        self.0 |= other.0;
    }
}

impl core::ops::BitOr for Flags {
    type Output = Flags;
    #[inline]
    fn bitor(self, o: Flags) -> Flags {
        Flags(self.0 | o.0)
    }
}
