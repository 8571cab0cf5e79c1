//! What a scenario run takes ([`FaultOptions`]) and gives ([`Outcome`]), and when an outcome
//! passes.
use super::link::LinkOutcome;
use super::scenario::{Exception, Scenario};
use std::path::PathBuf;
use taskspace_servo::Flags;

/// Pattern time of every injection (s).
pub const INJECT_AT: f64 = 1.0;
/// Recovery tolerance above the fault-free run's peak error (m).
pub const RECOVERY_SLACK: f64 = 0.005;

/// Options of `taskspace-sim faults`.
#[derive(Clone, Debug, PartialEq)]
pub struct FaultOptions {
    /// Controllers 1-8, each run through every scenario (`--controller N`, `--controllers
    /// LIST`; default all eight).
    pub controllers: Vec<u8>,
    /// Task 1-8.
    pub task: u8,
    /// Noise seed.
    pub seed: u64,
    /// Pattern time simulated (s), at least `inject_at + 0.5`.
    pub duration: f64,
    /// Pattern time of every injection (s).
    pub inject_at: f64,
    /// Output directory.
    pub out: PathBuf,
    /// The arm flags (` --robot PATH --ee FRAME ...`) for the report's command line; empty
    /// for the built-in arm.
    pub robot_flags: String,
}

/// The outcome of one scenario under one controller.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The scenario.
    pub scenario: Scenario,
    /// The controller (1-8).
    pub controller: u8,
    /// What the scenario requires less of this controller ([`Scenario::exception`]).
    pub exception: Option<Exception>,
    /// Time from the injection to the expected flag (s); `None`: not raised in time.
    pub detect_time: Option<f64>,
    /// Largest `|tau_cmd_i|` written (N m).
    pub peak_torque: f64,
    /// Largest `|tau_cmd_i| / tau_max_i`.
    pub peak_ratio: f64,
    /// Largest position error against the undisturbed pattern, after settling (m).
    pub max_error: f64,
    /// Recovery time after the injection ends (s); `None`: not recovered in the run.
    pub recovery: Option<f64>,
    /// Whether the servo ended latched in a fault.
    pub latched: bool,
    /// Whether the controller returned a NaN or infinite torque on some tick (seen by a
    /// [`Probe`](crate::rig::probe::Probe) before the servo replaces it) or any written
    /// torque was one.
    pub non_finite: bool,
    /// Every flag seen during the run.
    pub seen: Flags,
    /// The lossy-link scenario's measures of the link-quality monitor.
    pub link: Option<LinkOutcome>,
}

impl Outcome {
    /// Whether the scenario met its requirements: expected flag in time (unless not
    /// applicable to the controller), finite torques within the limits, and latched exactly
    /// when documented (or, where the controller may lose the task, on out-of-range readings;
    /// where the scenario does not apply, never), and in the lossy-link scenario the
    /// monitor's hold and re-engagement as its thresholds require ([`LinkOutcome::passed`]).
    pub fn passed(&self) -> bool {
        let waived = matches!(self.exception, Some(Exception::NotApplicable(_)));
        let detected = self.scenario.expect.is_none() || waived || self.detect_time.is_some();
        let out_of_range = matches!(self.exception, Some(Exception::MayLatchOutOfRange(_)))
            && self.seen.contains(Flags::OUT_OF_RANGE);
        // A scenario that does not apply need not latch, but must not latch either.
        let latch = self.latched == self.scenario.latches
            || (self.latched && out_of_range)
            || (waived && !self.latched);
        let link = self.link.is_none_or(|l| l.passed() || waived);
        detected && !self.non_finite && self.peak_ratio <= 1.0 && latch && link
    }
}
