//! What the report says about the plant an identification ran on: which arm, which drives,
//! the emulator's sensor and friction figures, and the arm flags of the command that
//! reproduces it.
//!
//! In: the arm and the emulator configuration. Out: [`Plant`]. The built-in arm's text is that
//! of its `results/identification.md`; another arm is named with its end effector, its drive
//! preset told apart by the actuators of `cfg` (the hydraulic preset is what
//! [`SimConfig::for_arm`] gives; anything else is the electric one of `crate::arm::electric`).
use crate::emulator::arm::{builtin_description, Arm};
use crate::emulator::config::SimConfig;

/// The plant's description for the report.
#[derive(Clone, Debug, PartialEq)]
pub struct Plant {
    /// The sentence after "Plant:".
    pub text: String,
    /// The arm flags of the command that reproduces the run (empty for the built-in arm).
    pub robot_flags: String,
    /// Joint names (the report's columns and rows).
    pub joint_names: Vec<String>,
}

/// The emulator's sensors and friction.
fn emulator<const N: usize>(cfg: &SimConfig<N>) -> String {
    let s = &cfg.sensors;
    let coulomb = cfg.friction.iter().map(|f| format!("{}", f.coulomb)).collect::<Vec<_>>();
    format!(
        "encoder resolution {:.3e} rad and noise {:.1e} rad, load-cell noise {} N m, Coulomb \
         friction {} N m",
        s.resolution,
        s.position_noise,
        if s.load_cells { s.torque_noise.to_string() } else { "- (no load cells)".into() },
        coulomb.join(" / ")
    )
}

/// Whether `arm` is the built-in arm (its name and joint names).
pub fn is_builtin<const N: usize>(arm: &Arm<N>) -> bool {
    let builtin = builtin_description();
    arm.desc.name == builtin.name && arm.desc.joint_names == builtin.joint_names
}

/// Whether `cfg` drives `arm` with the hydraulic preset (module docs).
pub fn hydraulic<const N: usize>(arm: &Arm<N>, cfg: &SimConfig<N>) -> bool {
    cfg.actuators == SimConfig::for_arm(&arm.desc.spec, cfg.start_posture).actuators
}

/// The plant of `arm` on `cfg` (module docs); `FILE` stands for the arm's file in the flags.
pub fn describe<const N: usize>(arm: &Arm<N>, cfg: &SimConfig<N>) -> Plant {
    let joint_names = arm.desc.joint_names.clone();
    if is_builtin(arm) {
        let text = format!(
            "the built-in arm (`SARCOS_MASTER_ARM`) on the emulator (ABA, 60 Hz hydraulic torque \
             loops, viscous + Coulomb/Stribeck joint friction: \
             `firmware-sim/src/emulator/config.rs`; {})",
            emulator(cfg)
        );
        return Plant { text, robot_flags: String::new(), joint_names };
    }
    let bw = cfg.actuators.iter().map(|a| a.bandwidth_hz);
    let (lo, hi) = bw.fold((f64::INFINITY, 0.0_f64), |(l, h), b| (l.min(b), h.max(b)));
    let drives = if hydraulic(arm, cfg) {
        "the hydraulic preset's 60 Hz torque loops (`--actuators hydraulic`)".to_string()
    } else {
        format!(
            "electric drives derived from the effort and velocity limits \
             (`firmware-sim/src/arm/electric.rs`), torque bandwidth {lo:.0}-{hi:.0} Hz"
        )
    };
    let text = format!(
        "`{}` ({N} joints, end effector `{}`) on the emulator (ABA, {drives}, viscous + \
         Coulomb/Stribeck joint friction: `firmware-sim/src/emulator/config.rs`; {})",
        arm.desc.name,
        arm.desc.ee_name,
        emulator(cfg)
    );
    let robot_flags = format!(" --robot FILE --ee {}", arm.desc.ee_name);
    Plant { text, robot_flags, joint_names }
}
