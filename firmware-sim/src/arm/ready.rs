//! An arm of one's own made ready for one command: its simulator configuration (drives,
//! friction, the servo's velocity filter, pattern sizes, the ideal-case switches) and the emulated [`Arm`] at its start
//! posture, the same for `taskspace-sim --robot` and the Python binding.
//!
//! In: the fixed-size description (`N` joints), `--start` (degrees) or `None`, the drive
//! preset, the numbers of the tasks to run, the noiseless and frictionless switches.
//! Out: a [`Ready`] arm, or one line naming the task, posture or limit that refuses it.
use super::electric;
use super::setup::{build, Drives, OwnArm, TaskShape};
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use crate::runner::tasks::{task, ALL};
use rbd_dynamics::io::RobotDescription;

/// What a command needs of an arm of one's own.
#[derive(Clone, Debug)]
pub struct Ready<const N: usize> {
    /// The simulator configuration for this arm.
    pub cfg: SimConfig<N>,
    /// The same without the ideal-case switches: the arm's default emulator, on which its
    /// identified models are identified.
    pub base: SimConfig<N>,
    /// The emulated arm at its start posture.
    pub arm: Arm<N>,
    /// The choices made for it (start posture, plane, scale, drives).
    pub own: OwnArm<N>,
}

impl<const N: usize> Ready<N> {
    /// One line on the arm, its drives, start posture and pattern scale.
    pub fn summary(&self) -> String {
        format!(
            "arm {} ({N} joints, {} drives), start posture{} {:?} deg, pattern scale {:.3}",
            self.arm.desc.name,
            match (self.own.electric.is_some(), self.arm.hydraulic.is_some()) {
                (true, _) => "electric",
                (false, true) => "physical hydraulic",
                (false, false) => "hydraulic",
            },
            if self.own.start_given { "" } else { " (automatic)" },
            self.own.q0.iter().map(|q| (q.to_degrees() * 10.0).round() / 10.0).collect::<Vec<_>>(),
            self.own.scale
        )
    }
}

/// Builds the arm for a command running `tasks`; see the module docs.
pub fn ready<const N: usize>(
    robot: RobotDescription<N>,
    start_deg: Option<&str>,
    drives: Drives,
    tasks: &[u8],
    noiseless: bool,
    frictionless: bool,
) -> Result<Ready<N>, String> {
    let sizes = SimConfig::for_arm(&robot.spec, [0.0; N]);
    let shape = |n: &u8| task(*n, &sizes).map(|t| (t.number, t.name, t.pattern, t.orientation));
    let all: Vec<TaskShape<'_>> = ALL.iter().filter_map(shape).collect();
    let run: Vec<TaskShape<'_>> = tasks.iter().filter_map(shape).collect();
    let own = build(robot.clone(), start_deg, drives, &run, &all)?;
    let mut cfg = SimConfig::for_arm(&robot.spec, own.q0.into());
    cfg.figure8_size *= own.scale;
    cfg.stroke_length *= own.scale;
    if let (Some(a), Some(f)) = (own.electric_actuators(), own.electric_friction()) {
        cfg.actuators = a;
        cfg.friction = f;
        cfg.velocity_cutoff_hz = Some(electric::VELOCITY_CUTOFF_HZ);
    }
    let base = cfg;
    let mut cfg = cfg.ideal(noiseless, frictionless);
    let mut arm = Arm::new(robot, &cfg)?;
    if drives == Drives::Hydraulic {
        arm = arm.with_hydraulic(&mut cfg)?;
    }
    Ok(Ready { cfg, arm, base, own })
}
