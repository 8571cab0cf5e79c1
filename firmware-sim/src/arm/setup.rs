//! An arm of one's own made ready for the experiments: its model, start posture, task plane,
//! pattern scale and drives, and the check that the tasks to run stay within its reach.
//!
//! In: the loaded description (`N` joints), `--start` (degrees) or `None` for the automatic
//! posture ([`super::start`]), the drive preset, and the tasks as `(number, name, pattern at
//! the built-in size, orientation held)`. Out: an [`OwnArm`], or one line saying which task
//! leaves the workspace or the limits, where, and which joint stops it.
use super::{electric, place, reach, start};
use crate::emulator::actuator::ActuatorParams;
use crate::emulator::plant::FrictionParams;
use crate::runner::trajectory::{Pattern, Plane};
use nalgebra::SVector;
use rbd_dynamics::io::RobotDescription;
use rbd_dynamics::Model;

/// A task as the reach check needs it: number, name, pattern (built-in size), orientation held.
pub type TaskShape<'a> = (u8, &'a str, Pattern, bool);

/// Which drive preset emulates the joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Drives {
    /// The reduced model of the built-in arm's hydraulic torque loops
    /// ([`crate::emulator::config`]).
    Reduced,
    /// Physical hydraulic actuators sized from the arm's limits under the torque loops of
    /// `taskspace-torque` ([`crate::emulator::hydraulic::drives`]).
    Hydraulic,
    /// Electric drives derived from the effort and velocity limits ([`electric`]).
    Electric,
}

impl Drives {
    /// Parses `--actuators reduced|hydraulic|electric`.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "reduced" => Ok(Drives::Reduced),
            "hydraulic" => Ok(Drives::Hydraulic),
            "electric" => Ok(Drives::Electric),
            other => Err(format!("--actuators {other}: want reduced, hydraulic or electric")),
        }
    }

    /// The flag's value.
    pub fn name(self) -> &'static str {
        match self {
            Drives::Reduced => "reduced",
            Drives::Hydraulic => "hydraulic",
            Drives::Electric => "electric",
        }
    }
}

/// Everything the experiments need of an arm of one's own.
#[derive(Clone, Debug)]
pub struct OwnArm<const N: usize> {
    /// The description (names, limits, inertias).
    pub robot: RobotDescription<N>,
    /// The rigid-body model (the true plant's, before friction and payload).
    pub model: Model<f64, N>,
    /// Start and rest posture (rad).
    pub q0: SVector<f64, N>,
    /// Whether `q0` was given (`--start`) or chosen automatically.
    pub start_given: bool,
    /// The task plane through the hand at `q0`.
    pub plane: Plane,
    /// Factor on the built-in pattern sizes.
    pub scale: f64,
    /// Electric drives, when that preset was chosen (`None`: hydraulic, reduced or physical).
    pub electric: Option<[electric::Drive; N]>,
}

impl<const N: usize> OwnArm<N> {
    /// Actuator parameters of the electric preset, if chosen.
    pub fn electric_actuators(&self) -> Option<[ActuatorParams; N]> {
        self.electric.map(|d| d.map(|x| x.actuator))
    }

    /// Friction of the electric preset, if chosen.
    pub fn electric_friction(&self) -> Option<[FrictionParams; N]> {
        self.electric.map(|d| d.map(|x| x.friction))
    }
}

/// Checks every task of `tasks` from `q0`; the error names the task, the arm and where.
pub fn check_tasks<const N: usize>(
    robot: &RobotDescription<N>,
    model: &Model<f64, N>,
    q0: &SVector<f64, N>,
    scale: f64,
    tasks: &[TaskShape<'_>],
) -> Result<(), String> {
    let plane = place::plane(model, q0);
    for (number, name, pattern, orientation) in tasks {
        let pattern = place::scaled(*pattern, scale);
        reach::check(model, q0, &plane, &pattern, *orientation, &robot.joint_names).map_err(
            |e| format!("task {number} ({name}) leaves what `{}` can reach {e}", robot.name),
        )?;
    }
    Ok(())
}

/// Builds the arm; see the module docs. The automatic posture must fit every task of
/// `all_tasks`; a given one, those of `tasks` (the ones to run).
pub fn build<const N: usize>(
    robot: RobotDescription<N>,
    start_deg: Option<&str>,
    drives: Drives,
    tasks: &[TaskShape<'_>],
    all_tasks: &[TaskShape<'_>],
) -> Result<OwnArm<N>, String> {
    let model = Model::<f64, N>::new(&robot.spec).map_err(|e| format!("model refused: {e:?}"))?;
    let scale = place::size_scale(place::reach(&model));
    let (q0, start_given) = match start_deg {
        Some(text) => (start::parse_deg(text, &model, &robot.joint_names)?, true),
        None => {
            let fits =
                |q: &SVector<f64, N>| check_tasks(&robot, &model, q, scale, all_tasks).is_ok();
            let q0 = start::automatic(&model, fits).ok_or(format!(
                "no automatic start posture of `{}` fits every task; give one with --start",
                robot.name
            ))?;
            (q0, false)
        }
    };
    check_tasks(&robot, &model, &q0, scale, tasks)?;
    let electric = match drives {
        Drives::Reduced | Drives::Hydraulic => None,
        Drives::Electric => Some(electric::preset(&robot.spec.joints, &robot.joint_names)?),
    };
    let plane = place::plane(&model, &q0);
    Ok(OwnArm { robot, model, q0, start_given, plane, scale, electric })
}
