//! The servo loop's fault model: what is detected, how it is flagged, what the loop then
//! writes, and how it recovers, as a small explicit state machine.
//!
//! # Detections (per tick, reported in [`Flags`])
//!
//! | flag | detection rule | detected | safe behaviour | recovery |
//! |---|---|---|---|---|
//! | `NON_FINITE` | a measured `q_i` is NaN or infinite | the tick it arrives | frame rejected ([`ServoState::Degraded`]) | next good frame |
//! | `OUT_OF_RANGE` | `q_i` outside `[q_min - margin, q_max + margin]` | the tick it arrives | frame rejected | next good frame |
//! | `INVALID` | the electronics flagged joint `i` invalid | the tick it arrives | frame rejected | next good frame |
//! | `STALE` | the sequence number did not advance, the timestamp went back, or (with a clock) the frame is older than `max_age` | the tick it arrives | frame rejected | next fresh frame |
//! | `DROPPED` | the read failed, or the sequence skipped frames | the tick it happens | read failure: rejected; skipped frames: used, velocity differenced over the gap | next frame in sequence |
//! | `OVERRUN` | (with a clock) the tick started more than `overrun_tolerance` after `dt` since the last, or ran longer than `budget` | the tick it happens | velocity differenced over the measured interval; more than `max_overruns` in a row: [`Fault::Overrun`] | a tick on time |
//! | `SATURATED` | a commanded torque was clamped to `+-tau_max` | the tick it happens | clamp | the next unclamped tick |
//! | `SINGULAR` | the law reports damping at an exact or near singular posture ([`crate::ControlLaw::singular`]; controller `DAMPED`: `s < eps`) | the tick it happens | the law's damped least squares (bounded) | the flag clears with `s >= eps` |
//! | `MODEL_FAULT` | the law reports its model unusable ([`crate::ControlLaw::model_fault`]; controller `MODEL_FAULT`: `M` not positive definite, non-finite dynamics) | the first tick on that model | [`Fault::Model`]: pure joint damping (no gravity term: the model is the faulty part) | latched; [`crate::ServoLoop::reset`] |
//! | `LAW_FAULT` | the law is otherwise unhealthy (e.g. a non-finite reference) or returned a non-finite torque | the tick it happens | [`Fault::Controller`]: gravity compensation and joint damping | latched; reset |
//! | `JOINT_LIMIT` | `q_i` within `limit_zone` of a limit | the first tick in the zone | repulsive spring `k (w - d)` plus damping of the motion towards the limit, added to the law's torque (see [`crate::limits`]) | leaves the zone |
//! | `ACTUATOR` | the torque write failed | the tick it happens | [`Fault::Actuator`]: zero torque | latched; reset |
//!
//! # States
//!
//! | state | entry condition | output | exit condition |
//! |---|---|---|---|
//! | `Init` | [`crate::ServoLoop::new`], `reset` | zero | a good frame: engage the law, `Running` |
//! | `Running` | a good frame and a healthy law | `sat(tau_law + tau_limit)` | a rejected frame: `Degraded`; a law or model fault, `max_overruns` exceeded, a failed write: `Faulted` |
//! | `Degraded { missed, reason }` | a rejected frame while `Running` (or `Degraded`), at most `max_missed` in a row | the last command, held | a good frame: `Running`; more than `max_missed` in a row: `Faulted(Sensor)` |
//! | `Faulted(f)` | see above; latched | `Sensor`, `Actuator`: zero. `Model`: `sat(-D qd)`; `Controller`, `Overrun`: `sat(g(q) - D qd)`; on good frames only, for `hold_time`, then zero (torque off) | [`crate::ServoLoop::reset`]: `Init` |
//!
//! `D` is the law's joint damping ([`crate::ControlLaw::joint_damping`]); a law that
//! declares none (zero) gets zero torque in every `Faulted` state and no soft-limit torque
//! (the flag is still raised), which is the loop's behaviour without a fault model.
//!
//! The safe torque on a hydraulic arm: zero centres the valves; what the arm then does
//! (sagging under gravity, brakes, pressure dump) is the hardware interlock's business. The
//! hold before it brings a moving arm to rest first, with gravity compensation only when
//! the model is not what failed.
use fpu_real::Real;
use taskspace_hal::{ActuatorError, SensorError};

/// Why a frame was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameFault {
    /// The sensor read failed.
    Read(SensorError),
    /// The electronics flagged joint `i` invalid.
    Invalid(usize),
    /// Joint `i`'s position is NaN or infinite.
    NonFinite(usize),
    /// Joint `i`'s position is outside its limits by more than the margin.
    OutOfRange(usize),
    /// The frame is not fresh: its sequence number did not advance, its timestamp went
    /// back, or it is older than the allowed age.
    Stale,
}

impl FrameFault {
    /// The flag of this rejection.
    pub fn flag(self) -> Flags {
        match self {
            FrameFault::Read(_) => Flags::DROPPED,
            FrameFault::Invalid(_) => Flags::INVALID,
            FrameFault::NonFinite(_) => Flags::NON_FINITE,
            FrameFault::OutOfRange(_) => Flags::OUT_OF_RANGE,
            FrameFault::Stale => Flags::STALE,
        }
    }
}

/// Why the loop latched into [`ServoState::Faulted`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// Too many bad frames in a row; the last one's reason.
    Sensor(FrameFault),
    /// The control law was unhealthy (its model was fine) or returned non-finite torques.
    Controller,
    /// The law reported its model unusable (e.g. `M` not positive definite).
    Model,
    /// More than `max_overruns` ticks in a row were late or too long.
    Overrun,
    /// Writing the torques failed.
    Actuator(ActuatorError),
}

/// State of the servo loop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ServoState {
    /// Waiting for the first valid frame.
    Init,
    /// Controlling.
    Running,
    /// Holding the last command after `missed` bad frames in a row.
    Degraded {
        /// Bad frames in a row so far.
        missed: u32,
        /// The last bad frame's reason.
        reason: FrameFault,
    },
    /// Latched fault; the safe torque of the module table.
    Faulted(Fault),
}

impl ServoState {
    /// Whether the controller's torques (fresh or held) are being applied.
    pub fn is_active(&self) -> bool {
        matches!(self, ServoState::Running | ServoState::Degraded { .. })
    }
}

/// What the loop detected during one tick (a bit set, see the module table).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Flags(pub u16);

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
    /// The law damped its pseudo-inverse at a (near) singular posture.
    pub const SINGULAR: Flags = Flags(1 << 7);
    /// The law's model was unusable.
    pub const MODEL_FAULT: Flags = Flags(1 << 8);
    /// The law was otherwise unhealthy or its torque not finite.
    pub const LAW_FAULT: Flags = Flags(1 << 9);
    /// A joint was inside the soft-limit zone.
    pub const JOINT_LIMIT: Flags = Flags(1 << 10);
    /// The torque write failed.
    pub const ACTUATOR: Flags = Flags(1 << 11);

    /// Every flag with its name, for reports.
    pub const NAMED: [(Flags, &'static str); 12] = [
        (Self::NON_FINITE, "non-finite"),
        (Self::OUT_OF_RANGE, "out-of-range"),
        (Self::INVALID, "invalid"),
        (Self::STALE, "stale"),
        (Self::DROPPED, "dropped"),
        (Self::OVERRUN, "overrun"),
        (Self::SATURATED, "saturated"),
        (Self::SINGULAR, "singular"),
        (Self::MODEL_FAULT, "model-fault"),
        (Self::LAW_FAULT, "law-fault"),
        (Self::JOINT_LIMIT, "joint-limit"),
        (Self::ACTUATOR, "actuator"),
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

/// Which torque the loop wrote in a tick.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Output {
    /// Zero (before the first frame, after a sensor or actuator fault, after the hold).
    #[default]
    Off,
    /// The law's torque of this tick (plus the soft-limit torque), saturated.
    Law,
    /// The last command, held over a rejected frame.
    Held,
    /// The fault hold: joint damping, with gravity compensation unless the model failed.
    Hold,
}

/// Parameters of the fault model (see the module table); [`FaultConfig::new`] gives the
/// documented defaults.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultConfig<T: Real, const N: usize> {
    /// Allowed lateness of a tick start beyond the period (s).
    pub overrun_tolerance: T,
    /// Compute budget of one tick, read to write (s).
    pub budget: T,
    /// Overrunning ticks tolerated in a row before [`Fault::Overrun`].
    pub max_overruns: u32,
    /// Largest age of a frame at the tick start (s), with a clock.
    pub max_age: T,
    /// Width `w` of the soft-limit zone inside each joint limit (rad or m).
    pub limit_zone: T,
    /// Soft-limit stiffness `k` per joint (N m / rad): the repulsion at the limit is `k w`.
    pub limit_stiffness: nalgebra::SVector<T, N>,
    /// Soft-limit damping per joint (N m s / rad) of the motion towards a limit.
    pub limit_damping: nalgebra::SVector<T, N>,
    /// Joint damping `D` per joint (N m s / rad) of the fault hold.
    pub damping: nalgebra::SVector<T, N>,
    /// How long the fault hold lasts before the torque goes off (s).
    pub hold_time: T,
}

impl<T: Real, const N: usize> FaultConfig<T, N> {
    /// Defaults for period `dt`, the joint inertias `m` (diagonal of `M`) and the law's
    /// joint damping `D`: tolerance `dt / 4`, budget `dt`, 5 overruns, age `2 dt`, zone
    /// 0.05 rad, hold 1 s; where the law declares damping, a soft limit of
    /// `w_l = 2 pi 5 Hz` per joint, `k = w_l^2 m` and damping `2 w_l m` (critically damped
    /// on the joint's own inertia, slow enough for a 500 Hz loop behind a torque loop of
    /// tens of Hz: a stiffer sampled spring rings on the light wrist joints), and no soft
    /// limit (flag only) elsewhere.
    pub fn new(dt: T, m: &nalgebra::SVector<T, N>, damping: &nalgebra::SVector<T, N>) -> Self {
        let zone = T::c(0.05);
        let wl = T::two_pi() * T::c(5.0);
        let on = |i: usize| damping[i] > T::zero() && m[i].finite() && m[i] > T::zero();
        let gain = |scale: T| {
            nalgebra::SVector::<T, N>::from_fn(|i, _| if on(i) { scale * m[i] } else { T::zero() })
        };
        Self {
            overrun_tolerance: dt * T::c(0.25),
            budget: dt,
            max_overruns: 5,
            max_age: dt + dt,
            limit_zone: zone,
            limit_stiffness: gain(wl * wl),
            limit_damping: gain(wl + wl),
            damping: damping.map(|d| if d.finite() && d > T::zero() { d } else { T::zero() }),
            hold_time: T::one(),
        }
    }
}
