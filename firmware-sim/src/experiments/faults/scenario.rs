//! The scenarios of `taskspace-sim faults`, in report order: what each injects, for how
//! long, the flag it must raise within its deadline, and whether it latches by design.
use crate::emulator::config::SimConfig;
use taskspace_servo::{Flags, Watchdog};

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
    /// The null-space rest posture of the last joint is moved past its upper limit.
    JointLimit,
    /// A point mass (kg) at the hand, unknown to the controller, from the start.
    Payload(f64),
    /// A push (N) towards the body at the hand.
    Push(f64),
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

/// Identical fresh readings of a joint that the servo rejects as a stuck encoder (0.2 s at
/// 500 Hz; with the emulator's half a count of noise a still joint repeats its reading this
/// often with probability below 1e-17, see `taskspace_servo::fault`).
pub(super) const STUCK_FRAMES: u32 = 100;

/// The command watchdog of the outage scenario: the link image's (10 ms, 10 good frames).
pub const OUTAGE_WATCHDOG: Watchdog<f64> = Watchdog { time: 0.01, recovery_frames: 10 };
/// The torque-rate limit of the outage scenario (N m/s, every joint): the link image's.
pub const OUTAGE_TORQUE_RATE: f64 = 1000.0;

/// The scenarios, in report order; glitches last whole servo periods of `cfg`.
pub fn scenarios<const N: usize>(cfg: &SimConfig<N>) -> Vec<Scenario> {
    let tick = cfg.servo_dt();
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
            "saturation: 300 m/s^2 demand (20 ms)",
            Injection::Accel(300.0),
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
    ]
}
