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
//! | `STUCK` | (with `stuck_frames = K > 0`) joint `i` read the bit-identical position in `K` consecutive fresh frames | the `K`-th such frame | frame rejected; persisting: [`Fault::Sensor`] | a changing reading |
//! | `DROPPED` | the read failed, or the sequence skipped frames | the tick it happens | read failure: rejected; skipped frames: used, velocity differenced over the gap | next frame in sequence |
//! | `OVERRUN` | (with a clock) the tick started more than `overrun_tolerance` after `dt` since the last, or ran longer than `budget` | the tick it happens | velocity differenced over the measured interval; more than `max_overruns` in a row: [`Fault::Overrun`] | a tick on time |
//! | `SATURATED` | a commanded torque was clamped to `+-tau_max` | the tick it happens | clamp | the next unclamped tick |
//! | `DAMPED` | the law reports damping at an exact or near singular posture ([`crate::ControlLaw::damped`]; controller `DAMPED`: `s < eps`) | the tick it happens | the law's damped least squares (bounded) | the flag clears with `s >= eps` |
//! | `MODEL_FAULT` | the law reports its model unusable ([`crate::ControlLaw::model_fault`]; controller `MODEL_FAULT`: `M` not positive definite, non-finite dynamics) | the first tick on that model | [`Fault::Model`]: pure joint damping (no gravity term: the model is the faulty part) | latched; [`crate::ServoLoop::reset`] |
//! | `LAW_FAULT` | the law is otherwise unhealthy (e.g. a non-finite reference) or returned a non-finite torque | the tick it happens | [`Fault::Controller`]: gravity compensation and joint damping | latched; reset |
//! | `JOINT_LIMIT` | `q_i` within `limit_zone` of a limit | the first tick in the zone | repulsive spring `k (w - d)` plus damping of the motion towards the limit, added to the law's torque (see [`crate::limits`]) | leaves the zone |
//! | `WATCHDOG` | (with [`crate::config::Watchdog`]) no accepted frame for its `time` | the tick the time is reached | [`ServoState::Watchdog`]: `sat(g(q) - D qd)` on good frames, `sat(g(q_last))` without (no velocity to damp) | `recovery_frames` good frames in a row: the law re-engages; a hold longer than `hold_time`: [`Fault::Sensor`] |
//! | `RATE_LIMITED` | (with `torque_rate`) a command changed faster than the limit | the tick it happens | that joint moves `torque_rate dt` towards the command | the first tick within the limit |
//! | `LINK_POOR` | (with `link_quality` and the watchdog) fewer than `enter_below` of the last `window` frames accepted ([`crate::link`], thresholds from the loop's delay margin) | the tick it happens | [`ServoState::Watchdog`]'s safe hold: an accepted frame is `Silent` outside the hold and never `Recovered` in it; while the link is poor the hold time counts from the last accepted frame, so a poor link that still delivers keeps the hold | `exit_at` of the last `window` frames accepted, then `recovery_frames` in a row |
//! | `ACTUATOR` | the torque write failed | the tick it happens | [`Fault::Actuator`]: zero torque | latched; reset |
//! | `COLLISION` | (with a collision monitor, [`crate::contact`]) the momentum observer's residual `|r_i|` above joint `i`'s threshold for `n` ticks in a row | `n` ticks after the residual crosses (its rise is a first-order lag of `1 / K_O`) | [`Fault::Collision`]: the configured reaction, stop (hold the posture of the detection, with damping) or compliant (gravity compensation and damping), changing by at most its torque rate per tick ([`crate::collision`]) | latched; reset (the law re-engages) |
//!
//! A stuck encoder (a constant reading while the sequence advances) is told from a still
//! joint by the analogue noise before the quantiser: with noise of standard deviation
//! `sigma` (in counts) a reading repeats with probability at most
//! `p = erf(0.5 / (sigma sqrt 2))` whatever the position, so `K` identical fresh frames
//! happen by chance with probability at most `p^(K-1)`; for `sigma = 0.5` counts `p = 0.68`
//! and `K = 100` give `1e-17`. A quiet encoder (`sigma << 1` count) repeats its reading
//! whenever the joint holds still, and then neither the reading nor the commanded torque
//! (unchanged while a joint drifts unseen) tells a stuck encoder from a still joint:
//! that takes a second sensor or a model-based observer. So the check is off by default
//! (`stuck_frames = 0`) and is for sensors whose noise dithers the last count.
//!
//! # States
//!
//! | state | output |
//! |---|---|
//! | `Init` | zero, until the first good frame |
//! | `Running` | `sat(tau_law + tau_limit)` |
//! | `Degraded { missed, reason }` | the last command, held over `missed <= max_missed` rejected frames in a row |
//! | `Watchdog { good }` | the safe hold, gravity compensation and joint damping, while `good < recovery_frames` frames in a row have arrived |
//! | `Faulted(f)` | latched until [`crate::ServoLoop::reset`]. `Sensor`, `Actuator`: zero. `Model`: `sat(-D qd)`; `Controller`, `Overrun`: `sat(g(q) - D qd)`; on good frames only, for `hold_time`, then zero (torque off). `Collision`: the reaction of [`crate::collision`] for as long as it is latched (the last posture, no velocity, over rejected frames) |
//!
//! # Transitions
//!
//! One tick feeds the machine up to four [`Event`]s in this order: the frame
//! (`Frame`, `Rejected`, or `Lost` when it is the `max_missed + 1`-th rejected frame in a
//! row; with the watchdog: `Silent` instead of `Lost` once no frame was accepted for its
//! time, `Recovered` for the good frame that completes its run, and `Lost` when its hold
//! outlasts `hold_time`), `Collision` when the frame's [`Action`] would run the law and the
//! collision monitor detects one (the law then does not run), else the law's verdict when
//! the action ran it (`Healthy`, `ModelFault`, `LawFault`), `Overruns` when more than `max_overruns` ticks in a row were late or long,
//! and `WriteFailed` when the torque write failed. [`ServoLoop::reset`](crate::ServoLoop::reset)
//! is the event `Reset`. [`next`] is the whole machine; this table is [`TRANSITIONS`], and a
//! test checks [`next`] against every row and this text against the constant.
//!
//! | from | event | to | action |
//! |---|---|---|---|
//! | Init | Frame | unchanged | Engage |
//! | Init | Rejected, Lost, Silent | unchanged | Off |
//! | Running, Degraded | Frame | unchanged | Control |
//! | Running, Degraded | Rejected | Degraded + 1 | Repeat |
//! | Running, Degraded | Lost | Faulted(Sensor) | Off |
//! | Running, Degraded | Silent | Watchdog | Hold |
//! | Watchdog | Frame | Watchdog + 1 | Hold |
//! | Watchdog | Rejected, Silent | Watchdog | Hold |
//! | Watchdog | Recovered | Init | Engage |
//! | Watchdog | Lost | Faulted(Sensor) | Off |
//! | Init, Running, Degraded | Healthy | Running | Apply |
//! | Init, Running, Degraded | ModelFault | Faulted(Model) | Hold |
//! | Init, Running, Degraded | LawFault | Faulted(Controller) | Hold |
//! | Watchdog | Healthy, ModelFault, LawFault | unchanged | Keep |
//! | Running, Degraded, Watchdog | Overruns | Faulted(Overrun) | Keep |
//! | Init, Faulted | Overruns | unchanged | Keep |
//! | Faulted | Frame, Rejected, Lost, Silent | unchanged | Hold |
//! | Faulted | Healthy, ModelFault, LawFault | unchanged | Keep |
//! | Init, Running, Degraded, Faulted | Recovered | unchanged | Keep |
//! | Running, Degraded | Collision | Faulted(Collision) | Hold |
//! | Init, Watchdog, Faulted | Collision | unchanged | Keep |
//! | Init, Running, Degraded, Watchdog, Faulted | WriteFailed | Faulted(Actuator) | Off |
//! | Init, Running, Degraded, Watchdog, Faulted | Reset | Init | Off |
//!
//! `Degraded + 1` is `Degraded { missed: missed + 1, reason }` (`missed: 1` from
//! `Running`); `Watchdog` is `Watchdog { good: 0 }` (a rejected frame restarts the run),
//! `Watchdog + 1` counts a good frame; `Recovered` passes through `Init` so that the law
//! re-engages at the measured posture, as at start; `Faulted(Sensor)` carries the rejected frame's reason, `Faulted(Actuator)`
//! the write error. Entering a `Faulted` state (or another fault) restarts the hold clock.
//!
//! `D` is the law's joint damping ([`crate::ControlLaw::joint_damping`]); a law that
//! declares none (zero) gets zero torque in every `Faulted` state and no soft-limit torque
//! (the flag is still raised), which is the loop's behaviour without a fault model.
//!
//! The safe torque on a hydraulic arm: zero centres the valves; what the arm then does
//! (sagging under gravity, brakes, pressure dump) is the hardware interlock's business. The
//! hold before it brings a moving arm to rest first, with gravity compensation only when
//! the model is not what failed.
use crate::flags::Flags;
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
    /// Joint `i`'s reading has not changed over `stuck_frames` fresh frames.
    Stuck(usize),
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
            FrameFault::Stuck(_) => Flags::STUCK,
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
    /// The collision monitor detected a collision; its reaction holds the arm.
    Collision,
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
    /// The command watchdog's safe hold after no frame was accepted for its time; `good`
    /// frames in a row have arrived since.
    Watchdog {
        /// Good frames in a row so far.
        good: u32,
    },
    /// Latched fault; the safe torque of the module table.
    Faulted(Fault),
}

impl ServoState {
    /// [`ServoState::code`] of [`ServoState::Init`].
    pub const CODE_INIT: u8 = 0;
    /// [`ServoState::code`] of [`ServoState::Running`].
    pub const CODE_RUNNING: u8 = 1;
    /// [`ServoState::code`] of [`ServoState::Degraded`].
    pub const CODE_DEGRADED: u8 = 2;
    /// [`ServoState::code`] of [`ServoState::Faulted`].
    pub const CODE_FAULTED: u8 = 3;
    /// [`ServoState::code`] of [`ServoState::Watchdog`].
    pub const CODE_WATCHDOG: u8 = 4;

    /// The state's one-byte code, without its payload: the `state` byte of the wire's
    /// command frame and of the simulator's tick log (0 init, 1 running, 2 degraded,
    /// 3 faulted, 4 watchdog hold; the `CODE_*` constants).
    pub fn code(&self) -> u8 {
        match self {
            ServoState::Init => Self::CODE_INIT,
            ServoState::Running => Self::CODE_RUNNING,
            ServoState::Degraded { .. } => Self::CODE_DEGRADED,
            ServoState::Faulted(_) => Self::CODE_FAULTED,
            ServoState::Watchdog { .. } => Self::CODE_WATCHDOG,
        }
    }

    /// Whether the controller's torques (fresh or held) are being applied.
    pub fn is_active(&self) -> bool {
        matches!(self, ServoState::Running | ServoState::Degraded { .. })
    }
}

/// What happened, as the machine sees it (module docs: the order within a tick).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Event {
    /// A frame passed every check.
    Frame,
    /// A frame was rejected, at most `max_missed` in a row.
    Rejected(FrameFault),
    /// A frame was rejected, the `max_missed + 1`-th in a row (with the watchdog: its hold
    /// lasted `hold_time`).
    Lost(FrameFault),
    /// With the watchdog: a frame was rejected and none was accepted for its time.
    Silent,
    /// With the watchdog: the good frame that completes its run of `recovery_frames`.
    Recovered,
    /// The law ran and its torque may be applied.
    Healthy,
    /// The law reported its model unusable.
    ModelFault,
    /// The law was otherwise unhealthy or its torque not finite.
    LawFault,
    /// More than `max_overruns` ticks in a row were late or too long.
    Overruns,
    /// The torque write failed.
    WriteFailed(ActuatorError),
    /// The collision monitor detected a collision (before the law ran).
    Collision,
    /// The operator cleared the loop ([`crate::ServoLoop::reset`]).
    Reset,
}

/// What the loop does on a transition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Write zero.
    Off,
    /// Start the velocity estimate at this frame, engage the law, then as `Control`.
    Engage,
    /// Run the law on this frame; its verdict is the next event.
    Control,
    /// Write the law's torque plus the soft-limit torque, saturated.
    Apply,
    /// Write the last command again.
    Repeat,
    /// Write the fault hold of the new state (module table), zero without a good frame.
    Hold,
    /// Nothing more this tick: what was written stays written.
    Keep,
}

/// The transition on `event` in `state`: the next state and what to do (module table).
pub fn next(state: ServoState, event: Event) -> (ServoState, Action) {
    use Action as A;
    use ServoState as S;
    match (state, event) {
        (_, Event::Reset) => (S::Init, A::Off),
        (_, Event::WriteFailed(e)) => (S::Faulted(Fault::Actuator(e)), A::Off),
        (S::Faulted(_), Event::Frame | Event::Rejected(_) | Event::Lost(_) | Event::Silent) => {
            (state, A::Hold)
        }
        (
            S::Faulted(_) | S::Watchdog { .. },
            Event::Healthy | Event::ModelFault | Event::LawFault,
        ) => (state, A::Keep),
        (S::Init | S::Faulted(_), Event::Overruns) => (state, A::Keep),
        (S::Running | S::Degraded { .. } | S::Watchdog { .. }, Event::Overruns) => {
            (S::Faulted(Fault::Overrun), A::Keep)
        }
        (S::Running | S::Degraded { .. }, Event::Collision) => {
            (S::Faulted(Fault::Collision), A::Hold)
        }
        (S::Init | S::Watchdog { .. } | S::Faulted(_), Event::Collision) => (state, A::Keep),
        (S::Watchdog { .. }, Event::Recovered) => (S::Init, A::Engage),
        (_, Event::Recovered) => (state, A::Keep),
        (S::Watchdog { good }, Event::Frame) => {
            (S::Watchdog { good: good.saturating_add(1) }, A::Hold)
        }
        (S::Watchdog { .. }, Event::Rejected(_) | Event::Silent) => {
            (S::Watchdog { good: 0 }, A::Hold)
        }
        (S::Watchdog { .. }, Event::Lost(r)) => (S::Faulted(Fault::Sensor(r)), A::Off),
        (S::Running | S::Degraded { .. }, Event::Silent) => (S::Watchdog { good: 0 }, A::Hold),
        (S::Init, Event::Frame) => (state, A::Engage),
        (S::Init, Event::Rejected(_) | Event::Lost(_) | Event::Silent) => (state, A::Off),
        (S::Running | S::Degraded { .. }, Event::Frame) => (state, A::Control),
        (S::Running, Event::Rejected(reason)) => (S::Degraded { missed: 1, reason }, A::Repeat),
        (S::Degraded { missed, .. }, Event::Rejected(reason)) => {
            (S::Degraded { missed: missed.saturating_add(1), reason }, A::Repeat)
        }
        (S::Running | S::Degraded { .. }, Event::Lost(r)) => (S::Faulted(Fault::Sensor(r)), A::Off),
        (S::Init | S::Running | S::Degraded { .. }, Event::Healthy) => (S::Running, A::Apply),
        (S::Init | S::Running | S::Degraded { .. }, Event::ModelFault) => {
            (S::Faulted(Fault::Model), A::Hold)
        }
        (S::Init | S::Running | S::Degraded { .. }, Event::LawFault) => {
            (S::Faulted(Fault::Controller), A::Hold)
        }
    }
}

/// One row of the transition table, by name (the module docs render these rows).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Transition {
    /// The states the row applies to (`ServoState` variant names, comma-separated).
    pub from: &'static str,
    /// The events it applies to (`Event` variant names, comma-separated).
    pub event: &'static str,
    /// The next state: `unchanged`, a state name, `Degraded + 1` or `Faulted(<fault>)`.
    pub to: &'static str,
    /// What the loop does.
    pub action: Action,
}

/// The transition table of the module docs, row by row.
pub const TRANSITIONS: [Transition; 23] = [
    Transition { from: "Init", event: "Frame", to: "unchanged", action: Action::Engage },
    Transition {
        from: "Init",
        event: "Rejected, Lost, Silent",
        to: "unchanged",
        action: Action::Off,
    },
    Transition {
        from: "Running, Degraded",
        event: "Frame",
        to: "unchanged",
        action: Action::Control,
    },
    Transition {
        from: "Running, Degraded",
        event: "Rejected",
        to: "Degraded + 1",
        action: Action::Repeat,
    },
    Transition {
        from: "Running, Degraded",
        event: "Lost",
        to: "Faulted(Sensor)",
        action: Action::Off,
    },
    Transition { from: "Running, Degraded", event: "Silent", to: "Watchdog", action: Action::Hold },
    Transition { from: "Watchdog", event: "Frame", to: "Watchdog + 1", action: Action::Hold },
    Transition {
        from: "Watchdog",
        event: "Rejected, Silent",
        to: "Watchdog",
        action: Action::Hold,
    },
    Transition { from: "Watchdog", event: "Recovered", to: "Init", action: Action::Engage },
    Transition { from: "Watchdog", event: "Lost", to: "Faulted(Sensor)", action: Action::Off },
    Transition {
        from: "Init, Running, Degraded",
        event: "Healthy",
        to: "Running",
        action: Action::Apply,
    },
    Transition {
        from: "Init, Running, Degraded",
        event: "ModelFault",
        to: "Faulted(Model)",
        action: Action::Hold,
    },
    Transition {
        from: "Init, Running, Degraded",
        event: "LawFault",
        to: "Faulted(Controller)",
        action: Action::Hold,
    },
    Transition {
        from: "Watchdog",
        event: "Healthy, ModelFault, LawFault",
        to: "unchanged",
        action: Action::Keep,
    },
    Transition {
        from: "Running, Degraded, Watchdog",
        event: "Overruns",
        to: "Faulted(Overrun)",
        action: Action::Keep,
    },
    Transition { from: "Init, Faulted", event: "Overruns", to: "unchanged", action: Action::Keep },
    Transition {
        from: "Faulted",
        event: "Frame, Rejected, Lost, Silent",
        to: "unchanged",
        action: Action::Hold,
    },
    Transition {
        from: "Faulted",
        event: "Healthy, ModelFault, LawFault",
        to: "unchanged",
        action: Action::Keep,
    },
    Transition {
        from: "Init, Running, Degraded, Faulted",
        event: "Recovered",
        to: "unchanged",
        action: Action::Keep,
    },
    Transition {
        from: "Running, Degraded",
        event: "Collision",
        to: "Faulted(Collision)",
        action: Action::Hold,
    },
    Transition {
        from: "Init, Watchdog, Faulted",
        event: "Collision",
        to: "unchanged",
        action: Action::Keep,
    },
    Transition {
        from: "Init, Running, Degraded, Watchdog, Faulted",
        event: "WriteFailed",
        to: "Faulted(Actuator)",
        action: Action::Off,
    },
    Transition {
        from: "Init, Running, Degraded, Watchdog, Faulted",
        event: "Reset",
        to: "Init",
        action: Action::Off,
    },
];
