//! The arm a recording is made on: the built-in arm (the committed `firmware/src/frames.rs`)
//! or an arm of one's own, with the simulator's configuration for it, the description the
//! firmware's model is built from and, when the images run generated code, the host's
//! torques and gains through that code.
use super::host::{torques, Host, Setup};
use super::record::Recording;
use super::TASK;
use nalgebra::SVector;
use rbd_dynamics::generated::SarcosMasterArm;
use rbd_dynamics::io::DynDescription;
use rbd_dynamics::{robots::SARCOS_MASTER_ARM, Model, ModelSpec};
use taskspace_control::{Config, ControllerKind, LoopTiming};
use taskspace_sim::arm::ready::ready;
use taskspace_sim::arm::setup::Drives;
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::SimConfig;

/// The arm a recording is made on.
pub(super) struct Source<const N: usize> {
    /// The emulator configuration and arm of the recorded run.
    pub(super) cfg: SimConfig<N>,
    pub(super) arm: Arm<N>,
    /// The description the firmware's model is built from.
    pub(super) spec: ModelSpec<N>,
    /// What the file's header says about the arm, and the model's name there.
    pub(super) about: String,
    pub(super) name: String,
    /// The host's torques and controller configuration through the arm's generated
    /// dynamics, if the images use them.
    pub(super) generated: Option<(Host<N>, Setup<N>)>,
}

/// The controllers' configuration through the built-in arm's generated code.
fn sarcos_setup(
    model: &Model<f32, 7>,
    q_rest: &SVector<f32, 7>,
    timing: &LoopTiming<f32>,
) -> Config<f32, 7> {
    Config::high(&SarcosMasterArm::from(*model), q_rest, timing)
}

/// Through the built-in arm's generated code.
pub(super) fn sarcos_host(
    rec: &Recording<7>,
    model: &Model<f32, 7>,
    kind: ControllerKind,
    m: usize,
) -> Result<Vec<[f32; 7]>, String> {
    let arm = SarcosMasterArm::from(*model);
    match m {
        3 => torques::<7, 3, _>(rec, arm, kind),
        _ => torques::<7, 6, _>(rec, arm, kind),
    }
}

/// The built-in arm, as the committed `firmware/src/frames.rs` has it.
pub(super) fn builtin() -> Result<Source<7>, String> {
    let cfg = SimConfig::builtin();
    let arm = Arm::builtin(&cfg)?;
    let about = "true model".to_string();
    let name = "SARCOS_MASTER_ARM".into();
    Ok(Source {
        cfg,
        arm,
        spec: SARCOS_MASTER_ARM,
        about,
        name,
        generated: Some((sarcos_host, sarcos_setup)),
    })
}
/// An arm of one's own, set up as `taskspace-sim --robot PATH --ee FRAME` sets it up for task 7.
pub(super) fn own<const N: usize>(desc: &DynDescription, flags: &str) -> Result<Source<N>, String> {
    let robot = desc.to_fixed::<N>().map_err(|e| e.to_string())?;
    let spec = robot.spec;
    let r = ready(robot, None, Drives::Electric, &[TASK], false, false)?;
    let about = format!("`{flags}`, electric drives, true model\n//! ({})", r.summary());
    Ok(Source { cfg: r.cfg, arm: r.arm, spec, about, name: desc.name.clone(), generated: None })
}
