//! The joint-limit benchmark: a slow figure 8 placed next to a joint limit, run with the
//! rest posture alone and with joint-limit avoidance in the null space
//! ([`taskspace_control::limits_objective`]): `results/limits.md`.
//!
//! Placement: task 1 (figure 8, 4 s per cycle, high gains, position only) on the built-in
//! arm started (and at rest) at [`START_DEG`], the paper's start posture with the shoulder
//! abduction SAA at -25 deg, 5 deg (0.087 rad) above its -30 deg limit; the figure 8 is
//! centred on the hand there, in the paper's task plane through it. With the posture alone
//! the null space holds SAA at its rest angle and the figure 8's swing takes it into the
//! servo's soft-limit zone (0.05 rad inside the limit), where the servo's spring fights the
//! task; avoidance starts `ZONE_FRACTION` of the range (31.5 deg for SAA) from the limit.
//! What it achieves per controller is in `results/limits.md` and asserted in
//! `tests/limits.rs` (avoidance alone keeps every joint out under 1-5 and 7, both objectives
//! together under 1-4 and 6; under 6 with avoidance alone and under 8 with every objective a
//! wrist joint enters, for the reasons the table's caption gives).
//!
//! In: the controllers, the null-space objectives, the number of measured cycles. Out: per
//! run the least distance of any joint of the plant to its limit over the run (rad, true
//! joint angles), the deepest penetration into the servo's zone (rad, 0: never inside), the
//! ticks the servo flagged a joint in its zone, and the RMS position error over the measured
//! cycles (m). The controllers' model is the true one and the sensors are noiseless, so that
//! the table shows the objectives and nothing else.
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use crate::runner::run::{run, Record, RunSpec};
use taskspace_control::NullObjective;
use taskspace_servo::Flags;

/// The start and rest posture of the benchmark (deg): SAA 5 deg above its lower limit.
pub const START_DEG: [f64; 7] = [30.0, -25.0, 0.0, 90.0, 0.0, 0.0, 0.0];

/// The servo's soft-limit zone (rad), `taskspace_servo::FaultConfig::new`'s.
pub const SERVO_ZONE: f64 = 0.05;

/// How much the RMS position error may grow with avoidance on against the posture alone
/// (m): the null space moves the arm, the task must not notice beyond this. 7.5 mm is the
/// growth measured for controller 7 (6.8 mm) with a margin, not a design target; under 1-5
/// the error falls.
pub const RMS_ALLOWANCE: f64 = 7.5e-3;

/// One run of the benchmark.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitsRow {
    /// Controller 1-8.
    pub controller: u8,
    /// The null-space objective.
    pub objective: NullObjective,
    /// The least distance of any joint to its limit over the run (rad), and that joint
    /// (0-based).
    pub min_margin: f64,
    /// The joint of `min_margin`.
    pub joint: usize,
    /// The deepest penetration into the servo's zone (rad; 0: never inside).
    pub penetration: f64,
    /// Ticks on which the servo flagged a joint inside its zone.
    pub zone_ticks: u32,
    /// RMS position error over the measured cycles (m).
    pub rms_position: f64,
    /// Why the run stopped early, if it did.
    pub diverged: Option<&'static str>,
}

/// The objective's name on the command line and in the table.
pub fn objective_name(o: NullObjective) -> &'static str {
    match o {
        NullObjective::Posture => "posture",
        NullObjective::Limits => "limits",
        NullObjective::Both => "both",
    }
}

/// Runs controller `controller` with `objective` for `cycles` measured figure-8 cycles
/// after the ramp cycle.
pub fn limits_run(
    controller: u8,
    objective: NullObjective,
    cycles: u32,
) -> Result<LimitsRow, String> {
    let mut cfg = SimConfig::builtin().ideal(true, false);
    cfg.start_posture = START_DEG.map(f64::to_radians);
    cfg.null_objective = objective;
    cfg.figure8_cycles = cycles;
    let arm = Arm::builtin(&cfg)?;
    let spec = RunSpec {
        controller,
        task: 1,
        seed: 1,
        model: arm.truth,
        payload_kg: 0.0,
        push: None,
        record: Record { log: true, path: false, trace: false },
        max_time: None,
    };
    let r = run(&spec, &cfg, &arm)?;
    let (lo, hi) = (arm.truth.q_min(), arm.truth.q_max());
    let (mut min_margin, mut joint) = (f64::INFINITY, 0);
    for row in &r.log {
        for (i, q) in row.q.iter().enumerate() {
            let m = (q - lo[i]).min(hi[i] - q);
            if m < min_margin {
                (min_margin, joint) = (m, i);
            }
        }
    }
    let zone = Flags::NAMED.iter().position(|(f, _)| *f == Flags::JOINT_LIMIT);
    Ok(LimitsRow {
        controller,
        objective,
        min_margin,
        joint,
        penetration: (SERVO_ZONE - min_margin).max(0.0),
        zone_ticks: zone.map_or(0, |k| r.flag_ticks[k]),
        rms_position: r.rms_position,
        diverged: r.diverged.map(|_| "diverged"),
    })
}

/// The markdown table of `rows` (one line per controller and objective).
pub fn limits_table(rows: &[LimitsRow]) -> String {
    let mut s = String::from(
        "# Joint-limit avoidance in the null space\n\n\
         Task 1 (figure 8, 4 s per cycle) centred on the hand at the start posture \
         [30, -25, 0, 90, 0, 0, 0] deg (shoulder abduction 5 deg above its -30 deg limit); \
         true model, noiseless sensors. Margin: the least distance of any joint to its \
         limit over the run; penetration: how deep into the servo's 0.05 rad soft-limit \
         zone; zone ticks: ticks the servo flagged a joint there; RMS: position error over \
         the measured cycles (one after the ramp cycle). Written by `cargo xtask limits`.\n\n\
         Controllers 1 and 2 run both objectives' sum scaled to the stiffness of either \
         alone (their velocity-level null space has no margin for more), at the null-space \
         rate their joint loop's margin leaves (`alpha_v`): slow enough that \
         with both objectives the shoulder dips a few mrad into the zone where the limits \
         alone keep it out. Where a wrist \
         joint still enters the zone it is the law, not a gain: controller 6 compensates \
         gravity only through the task, so with the limits alone its null space has no \
         spring outside the zones and sinks into joint 7's under gravity (use both \
         objectives with it); controller 8 projects its null-space acceleration in the metric \
         of `M`, which drops a light wrist joint's push where moving it out would need the \
         heavy shoulder to move (its wrist enters with the posture alone too, and a faster \
         null space makes it worse). Why: `crates/taskspace-control/DESIGN.md`.\n\n\
         | controller | null space | least margin (rad) | joint | penetration (rad) | zone ticks | RMS (mm) |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s += &format!(
            "| {} | {} | {:.4} | {} | {:.4} | {} | {:.3}{} |\n",
            r.controller,
            objective_name(r.objective),
            r.min_margin,
            r.joint + 1,
            r.penetration,
            r.zone_ticks,
            r.rms_position * 1e3,
            r.diverged.map_or(String::new(), |d| format!(" ({d})")),
        );
    }
    s
}
