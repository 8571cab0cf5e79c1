//! The electric-drive preset (`--actuators electric`), derived per joint from the URDF's
//! `effort` (`tau_max`, N m) and `velocity` (`qd_max`, rad/s) limits.
//!
//! The drive: a brushless motor through a high-ratio gear (harmonic-drive class) and a joint
//! torque sensor on the output, the local torque loop closed on that sensor (as on the arms
//! of the fixtures, the Panda and the iiwa, which both have joint torque sensors). It is
//! emulated with the same reduced torque-loop model as the hydraulic joints
//! ([`crate::emulator::actuator`]) and the same friction law
//! ([`crate::emulator::plant::FrictionParams`]); only the numbers differ. Each number and its basis (all assumptions, no manufacturer data):
//!
//! | quantity | formula | basis |
//! |---|---|---|
//! | gear ratio `r` | `OMEGA_MOTOR / qd_max` | the joint's top speed is the motor's top speed, 600 rad/s (5,700 rpm), through the gear |
//! | rotor inertia `J_m` | `(tau_max / r) / ACCEL_MOTOR` | motor torque `tau_max / r`; a torque-to-rotor-inertia ratio of 5e4 rad/s^2, the order of small servo motors' catalogue values |
//! | armature `I_a` | `J_m r^2 = tau_max r / ACCEL_MOTOR` | the rotor's inertia seen at the joint |
//! | transmission stiffness `K` | `tau_max / THETA_FULL` | full torque winds the gear up by 0.1 deg, the order of harmonic drives' catalogue stiffness at rated torque |
//! | torque-loop bandwidth | `sqrt(K / I_a) / 2 pi`, within 20..100 Hz | the rotor against the transmission is the loop's lowest resonance; a torque loop on the output sensor reaches about that frequency; the clamp keeps it within what such loops are reported to reach |
//! | damping ratio | `1 / sqrt 2` | as the hydraulic loop: the bandwidth is the -3 dB point |
//! | slew limit | `2 pi f_bw tau_max` | the steepest slope of a full-range sine at the bandwidth |
//! | gear friction | Coulomb `0.03 tau_max`, breakaway `1.3 x`, viscous `0.05 tau_max / qd_max` | harmonic-drive starting torque of a few per cent of the rated torque; 5% of the torque lost at top speed |
//! | at the link | `FRICTION_RESIDUAL` (0.1) of that friction | the loop on the output sensor rejects friction inside it, as the hydraulic load cell does |
//! | servo velocity low-pass | [`VELOCITY_CUTOFF_HZ`] = 120 Hz (hydraulic: 40 Hz) | see below |
//!
//! The armature sits behind the torque sensor, inside the loop: it sets the loop's bandwidth
//! and is not added to the link dynamics (the controller's model, like the URDF, has none).
//!
//! The servo's velocity low-pass is part of the preset because its lag adds to the torque
//! loop's: on the Panda (torque loops of 51-56 Hz) the hydraulic arm's 40 Hz filter leaves the
//! velocity-based controllers 1 and 2 without phase margin on task 7, so that they diverge
//! even in the ideal case (`--model true --noiseless --no-friction`). The cut-off is the
//! lowest of those tried at which neither diverges on the Panda's tasks 1 and 7, ideal or
//! with noise (seeds 1-3); the figures are in `firmware-sim/DESIGN.md`.
use crate::emulator::actuator::ActuatorParams;
use crate::emulator::config::FRICTION_RESIDUAL;
use crate::emulator::plant::FrictionParams;
use rbd_dynamics::JointSpec;

/// Motor top speed (rad/s).
pub const OMEGA_MOTOR: f64 = 600.0;
/// Motor torque over rotor inertia (rad/s^2).
pub const ACCEL_MOTOR: f64 = 5.0e4;
/// Transmission wind-up at full torque (rad): 0.1 deg.
pub const THETA_FULL: f64 = 0.1 * core::f64::consts::PI / 180.0;
/// Range of the torque-loop bandwidth (Hz).
pub const BANDWIDTH_HZ: (f64, f64) = (20.0, 100.0);
/// Cut-off of the servo's velocity low-pass with electric drives (Hz; module docs).
pub const VELOCITY_CUTOFF_HZ: f64 = 120.0;

/// The derived numbers of one joint's drive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drive {
    /// Gear ratio.
    pub ratio: f64,
    /// Armature (reflected rotor inertia, kg m^2).
    pub armature: f64,
    /// The torque loop.
    pub actuator: ActuatorParams,
    /// Friction the link sees.
    pub friction: FrictionParams,
}

/// The drive of joint `j` (its `tau_max` and `qd_max` must be positive and finite).
pub fn drive(j: &JointSpec) -> Result<Drive, String> {
    let (tau_max, qd_max) = (j.tau_max, j.qd_max);
    if !(tau_max > 0.0 && tau_max < 1e8 && qd_max > 0.0 && qd_max < 1e8) {
        return Err(format!(
            "the electric preset needs finite, positive effort and velocity limits (got \
             effort {tau_max}, velocity {qd_max})"
        ));
    }
    let ratio = OMEGA_MOTOR / qd_max;
    let armature = tau_max * ratio / ACCEL_MOTOR;
    let stiffness = tau_max / THETA_FULL;
    let f_r = (stiffness / armature).sqrt() / (2.0 * core::f64::consts::PI);
    let bandwidth_hz = f_r.clamp(BANDWIDTH_HZ.0, BANDWIDTH_HZ.1);
    let actuator = ActuatorParams {
        bandwidth_hz,
        damping: core::f64::consts::FRAC_1_SQRT_2,
        tau_max,
        rate_max: 2.0 * core::f64::consts::PI * bandwidth_hz * tau_max,
    };
    let coulomb = FRICTION_RESIDUAL * 0.03 * tau_max;
    let friction = FrictionParams {
        viscous: FRICTION_RESIDUAL * 0.05 * tau_max / qd_max,
        coulomb,
        breakaway: 1.3 * coulomb,
        stribeck_velocity: 0.1,
        smoothing_velocity: 0.01,
    };
    Ok(Drive { ratio, armature, actuator, friction })
}

/// The drives of every joint; an error names the first joint without usable limits.
pub fn preset<const N: usize>(
    joints: &[JointSpec; N],
    names: &[String],
) -> Result<[Drive; N], String> {
    let mut out = [Drive {
        ratio: 0.0,
        armature: 0.0,
        actuator: ActuatorParams { bandwidth_hz: 0.0, damping: 0.0, tau_max: 0.0, rate_max: 0.0 },
        friction: FrictionParams::none(),
    }; N];
    for (i, j) in joints.iter().enumerate() {
        let name = names.get(i).map_or("?", String::as_str);
        out[i] = drive(j).map_err(|e| format!("joint `{name}`: {e}"))?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::unwrap_used)]
    fn panda_joint_1_numbers() {
        // effort 87 N m, velocity 2.175 rad/s (panda.urdf, joint 1).
        let j = JointSpec {
            tau_max: 87.0,
            qd_max: 2.175,
            ..rbd_dynamics::robots::SARCOS_MASTER_ARM.joints[0]
        };
        let d = drive(&j).unwrap();
        assert!((d.ratio - 275.86).abs() < 0.01, "{}", d.ratio);
        assert!((d.armature - 0.48).abs() < 0.001, "{}", d.armature);
        // sqrt(K / I_a) / 2 pi = sqrt(ACCEL_MOTOR / (r THETA_FULL)) / 2 pi = 51.3 Hz.
        assert!((d.actuator.bandwidth_hz - 51.29).abs() < 0.01, "{}", d.actuator.bandwidth_hz);
        assert!((d.friction.coulomb - 0.261).abs() < 1e-9);
        assert!(drive(&JointSpec { qd_max: 0.0, ..j }).is_err());
        assert!(drive(&JointSpec { tau_max: 1e9, ..j }).is_err());
    }
}
