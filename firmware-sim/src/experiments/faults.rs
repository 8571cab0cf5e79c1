//! Fault injection (`taskspace-sim faults`, `cargo xtask faults`): each fault of the servo loop's
//! fault model (`taskspace_servo::fault`), plus a 1 kg payload, a strong push and a collision with a
//! wall (the one scenario with the servo's collision detection on), injected during
//! a benchmark task; per scenario: detected or not, time to detect, peak torque, largest
//! tracking error, recovery time, any non-finite output. Written to `results/faults.md`.
//!
//! Setup: task 1 (slow figure 8) under each of the eight controllers by default (or those
//! of `--controller N` / `--controllers LIST`), the controller's model the
//! plant's own (`true`: so that a fault is the injected one only), sensor noise on, the
//! servo ticked with a clock ([`taskspace_servo::ServoLoop::tick_timed`]). Every fault starts at
//! pattern time [`INJECT_AT`] = 1 s (after the 1 s settling; `FaultOptions::inject_at`). Measures:
//! - *detected*: the scenario's flag was raised within its deadline after the injection
//!   (not required where the scenario cannot apply to the controller,
//!   [`Scenario::exception`]);
//! - *peak torque*: the largest `|tau_cmd|` written, and its ratio to `tau_max` (<= 1);
//! - *non-finite*: the controller returned a NaN or infinite torque on some tick (seen by
//!   [`Probe`](crate::rig::probe::Probe) inside the servo loop, which writes only finite
//!   torques) or a written torque was one;
//! - *max error*: the largest `|p_nominal - p|` after the settling, against the undisturbed
//!   pattern (a step or out-of-reach target moves the reference on purpose; what matters is
//!   how far the arm left the task);
//! - *recovery*: from the end of the injection until, for the rest of the run, the servo is
//!   `Running`, the scenario's flag is clear and the error is within the fault-free run's
//!   peak plus 5 mm; `latched` when the fault latches by design (reset needed).
//!
//! The lossy link's scenario also measures what the link-quality monitor did against what
//! its thresholds require (no hold at the entry threshold, the hold below it and below the
//! exit, re-engagement on a good link: [`link`]), in a table of its own.
//!
//! | module | what |
//! |---|---|
//! | [`scenario`] | the scenarios and what each injects |
//! | [`outcome`] | the options of a run and the measures of a scenario |
//! | [`inject`] | the rig hook that injects a scenario and records each tick |
//! | [`link`] | the lossy link's pattern and what the link-quality monitor must do |
//! | [`run`](mod@run) | one scenario on the rig and its measures; all of them |
//! | [`report`] | `faults.md` and the command |
//! | [`wall`] | the collision scenario's wall and the servo's collision monitor |
pub mod inject;
pub mod link;
pub mod outcome;
pub mod report;
pub mod run;
pub mod scenario;
pub mod wall;

pub use inject::{freest_joint, indefinite};
pub use link::{LinkOutcome, LossyLink, PHASES, PHASE_WINDOWS};
pub use outcome::{FaultOptions, Outcome, INJECT_AT, RECOVERY_SLACK};
pub use report::{main, markdown};
pub use run::{run, run_all, run_controller, NOMINAL_COMPUTE_US};
pub use scenario::{
    scenarios, Exception, Injection, Scenario, OUTAGE_TORQUE_RATE, OUTAGE_WATCHDOG, WALL_AHEAD,
    WALL_DEADLINE,
};
