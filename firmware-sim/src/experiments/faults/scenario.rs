//! The scenarios of `taskspace-sim faults`, in report order: what each injects, for how
//! long, the flag it must raise within its deadline, whether it latches by design, and where
//! a controller is held to less ([`Scenario::exception`]) and why.
//!
//! Two stimuli are chosen so that they reach every controller they can apply to:
//! - The saturation demand is 1000 m/s^2. A demand of 300 m/s^2 leaves the operational-space
//!   and decoupling laws (controllers 6-8) within the torque limits on the built-in arm: they
//!   realise the acceleration through the task-space inertia `Lambda = (J M^-1 J^T)^-1`,
//!   which the light distal joints make small, so nothing is clamped and rightly nothing is
//!   flagged on the tick it starts. The velocity-based controllers 1-2 never see an
//!   acceleration demand (their reference is `p_d`, `pdot_d`): not applicable.
//! - The joint-limit approach moves the rest posture of the joint with the most null-space
//!   freedom at the start posture (the largest diagonal entry of `I - J+ J`, see
//!   [`super::inject::freest_joint`]; the built-in arm: joint 5, the wrist rotation, which
//!   does not move the hand there, so that every projector leaves it free). The last joint
//!   would not do for controller 8: it moves the hand, and the dynamically consistent
//!   projector `I - Jbar J` (`Jbar = M^-1 J^T Lambda`) keeps 2 % of its null-space
//!   acceleration (diagonal entry 0.022) because the light joint is the one that compensates
//!   the task; it did not reach its limit zone within 2 s. That is the law, not a fault of it.
//!
//! `firmware-sim/tests/faults.rs` checks both reasons.
//!
//! The lossy link ([`super::link`]) holds every controller to the same requirement: the
//! link-quality monitor sees the sensor frames only, before any law runs, so its hold and
//! re-engagement do not depend on the law; its thresholds do, through the delay margin of
//! the controller's gains (the same for every controller of one gain setting: the margin is
//! the least over all the loops the gains set).
use super::link::{PHASES, PHASE_WINDOWS};
use crate::emulator::config::SimConfig;
use taskspace_control::ControllerKind;
use taskspace_servo::{Flags, LinkQuality, Watchdog};

/// What is injected.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Injection {
    /// Nothing (the reference run).
    None,
    /// Joint 3's reading is NaN.
    NanSensor,
    /// Joint 4's reading is 10 rad (far outside its range on the built-in arm, 0..150 deg).
    OutOfRange,
    /// The bus repeats one frame (same sequence number and timestamp).
    Frozen,
    /// Reads time out.
    Dropped,
    /// Reads time out, with the servo's command watchdog ([`OUTAGE_WATCHDOG`]) and
    /// torque-rate limit ([`OUTAGE_TORQUE_RATE`]) on.
    Outage,
    /// The link loses sensor frames in the pattern of [`super::link`] (at, below the
    /// link-quality monitor's entry, below its exit), with the watchdog, the rate limit and
    /// the monitor on, its thresholds from the controller's delay margin.
    LossyLink,
    /// Joint 4's reading stays at its value before the injection (a stuck encoder).
    StuckEncoder,
    /// Each tick starts half a period late and computes for 1.25 periods (at 500 Hz: 1 ms
    /// late, 2.5 ms of a 2 ms budget).
    Overrun,
    /// A desired acceleration spike (m/s^2) along the plane's horizontal axis.
    Accel(f64),
    /// The target moves out of reach: this far (m) from the shoulder along the arm.
    OutOfReach(f64),
    /// The controller's model gets a negative wrist inertia (`M` not positive definite).
    IndefiniteModel,
    /// The null-space rest posture of the joint with the most null-space freedom is moved
    /// past its upper limit.
    JointLimit,
    /// A point mass (kg) at the hand, unknown to the controller, from the start.
    Payload(f64),
    /// A push (N) towards the body at the hand.
    Push(f64),
    /// A wall across the hand's path where the reference is this long (s) after the
    /// injection, with the servo's collision detection on ([`super::wall`]).
    Wall(f64),
}

/// One scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    /// Short name.
    pub name: &'static str,
    /// What is injected.
    pub injection: Injection,
    /// How long (s) from the injection time.
    pub duration: f64,
    /// The flag that must be raised (`None`: not a fault, nothing required).
    pub expect: Option<Flags>,
    /// Documented detection time (s after the injection starts).
    pub deadline: f64,
    /// Whether the fault latches by design.
    pub latches: bool,
}

/// Where a controller is held to less than a scenario's requirements, and why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Exception {
    /// The scenario's fault cannot reach the controller: its flag is not required (the run
    /// is still made, and its torques must be finite and within the limits).
    NotApplicable(&'static str),
    /// The controller may lose the task and drive a joint through its end stop: the servo
    /// then rejects the readings as out of range and latches a sensor fault, which passes
    /// only with `out-of-range` among the flags seen.
    MayLatchOutOfRange(&'static str),
}

impl Exception {
    /// Why.
    pub fn reason(&self) -> &'static str {
        match self {
            Exception::NotApplicable(r) | Exception::MayLatchOutOfRange(r) => r,
        }
    }
}

/// Why the saturation scenario does not apply to controllers 1-2.
const NO_ACCELERATION: &str = "velocity-based: the reference is the desired position and \
velocity (SPEC eq. 3), so a spike in the desired acceleration never reaches the law";

/// Why controller 2 may latch in the singular scenario.
const C2_SINGULAR: &str = "its `qdd_r` is the one-tick difference of `qd_r = J+ xd_r`, and \
near the stretched posture the damped `J+` changes fast with `q`: the arm flails at saturated \
torques until a joint passes its end stop (the built-in arm: joint 3 reaches 1.40 rad, past \
its 1.22 rad limit and the servo's 0.1 rad margin) and the servo latches a sensor fault (zero \
torque)";

impl Scenario {
    /// What this scenario requires less of controller `kind`, if anything.
    pub fn exception(&self, kind: ControllerKind) -> Option<Exception> {
        match (self.injection, kind) {
            (Injection::Accel(_), k) if k.is_velocity_based() => {
                Some(Exception::NotApplicable(NO_ACCELERATION))
            }
            (Injection::OutOfReach(_), ControllerKind::C2) => {
                Some(Exception::MayLatchOutOfRange(C2_SINGULAR))
            }
            _ => None,
        }
    }
}

/// Identical fresh readings of a joint that the servo rejects as a stuck encoder (0.2 s at
/// 500 Hz; with the emulator's half a count of noise a still joint repeats its reading this
/// often with probability below 1e-17, see `taskspace_servo::fault`).
pub(super) const STUCK_FRAMES: u32 = 100;

/// How far ahead of the injection (s of the pattern) the reference reaches the wall.
pub const WALL_AHEAD: f64 = 2.0;
/// The collision's deadline (s after the injection): the reference reaches the wall
/// [`WALL_AHEAD`] after the injection, then 250 ms for the hand's lag behind it, the
/// observer's rise (a first-order lag of `1 / K_O` = 20 ms) and the filter's
/// [`super::wall::FILTER_TICKS`] ticks. A detection before the reference reaches the wall
/// would be a false alarm; `firmware-sim/tests/faults.rs` checks there is none.
pub const WALL_DEADLINE: f64 = 2.25;

/// The command watchdog of the outage scenario: the link image's (10 ms, 10 good frames).
pub const OUTAGE_WATCHDOG: Watchdog<f64> = Watchdog { time: 0.01, recovery_frames: 10 };
/// The torque-rate limit of the outage scenario (N m/s, every joint): the link image's.
pub const OUTAGE_TORQUE_RATE: f64 = 1000.0;

/// The scenarios, in report order; glitches last whole servo periods of `cfg`.
pub fn scenarios<const N: usize>(cfg: &SimConfig<N>) -> Vec<Scenario> {
    let tick = cfg.servo_dt();
    // One phase of the lossy link's pattern (ticks).
    let phase = PHASE_WINDOWS * LinkQuality::WINDOW;
    let s = |name, injection, duration, expect: Option<Flags>, deadline, latches| Scenario {
        name,
        injection,
        duration,
        expect,
        deadline,
        latches,
    };
    vec![
        s("none", Injection::None, 0.0, None, 0.0, false),
        s("NaN sensor (1 tick)", Injection::NanSensor, tick, Some(Flags::NON_FINITE), 0.0, false),
        s(
            "out-of-range (3 ticks)",
            Injection::OutOfRange,
            3.0 * tick,
            Some(Flags::OUT_OF_RANGE),
            0.0,
            false,
        ),
        s("frozen frames (4 ticks)", Injection::Frozen, 4.0 * tick, Some(Flags::STALE), 0.0, false),
        s(
            "dropped frames (3 ticks)",
            Injection::Dropped,
            3.0 * tick,
            Some(Flags::DROPPED),
            0.0,
            false,
        ),
        s("sensor loss (100 ms)", Injection::Dropped, 0.1, Some(Flags::DROPPED), 0.0, true),
        s(
            "sensor loss (100 ms), watchdog and rate limit",
            Injection::Outage,
            0.1,
            Some(Flags::WATCHDOG),
            OUTAGE_WATCHDOG.time,
            false,
        ),
        s(
            "lossy link: at, below the monitor's entry, below its exit (3 x 64 ticks)",
            Injection::LossyLink,
            f64::from(PHASES * phase) * tick,
            Some(Flags::LINK_POOR),
            // Phase 1 at the entry threshold, then one window below it.
            f64::from(phase + LinkQuality::WINDOW) * tick,
            false,
        ),
        s(
            "stuck encoder, joint 4 (300 ms)",
            Injection::StuckEncoder,
            0.3,
            Some(Flags::STUCK),
            f64::from(STUCK_FRAMES) * tick,
            true,
        ),
        s(
            "tick overrun (3 ticks)",
            Injection::Overrun,
            3.0 * tick,
            Some(Flags::OVERRUN),
            0.0,
            false,
        ),
        s("persistent overrun (50 ms)", Injection::Overrun, 0.05, Some(Flags::OVERRUN), 0.0, true),
        s(
            "saturation: 1000 m/s^2 demand (20 ms)",
            Injection::Accel(1000.0),
            0.02,
            Some(Flags::SATURATED),
            0.0,
            false,
        ),
        s(
            "singular: target 1 m from the shoulder (2 s)",
            Injection::OutOfReach(1.0),
            2.0,
            Some(Flags::DAMPED),
            1.5,
            false,
        ),
        s("indefinite model", Injection::IndefiniteModel, 0.0, Some(Flags::MODEL_FAULT), 0.0, true),
        s(
            "joint-limit approach (2 s)",
            Injection::JointLimit,
            2.0,
            Some(Flags::JOINT_LIMIT),
            1.5,
            false,
        ),
        s("payload 1 kg", Injection::Payload(1.0), 0.0, None, 0.0, false),
        s("push 40 N (0.3 s)", Injection::Push(40.0), 0.3, None, 0.0, false),
        s(
            "collision: wall across the path 2 s ahead (3 s)",
            Injection::Wall(WALL_AHEAD),
            3.0,
            Some(Flags::COLLISION),
            WALL_DEADLINE,
            true,
        ),
    ]
}
