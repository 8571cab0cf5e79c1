//! The emulator's one configuration ([`SimConfig`]): every physical parameter of an emulated
//! `N`-joint arm and its servo loop, and the benchmark's timing. Nothing else in the crate
//! holds a tunable number, so a configuration value fixes a run completely (with the arm and
//! the seed).
//!
//! [`SimConfig::for_arm`] derives the documented defaults from an arm's rigid-body
//! description (torque limits, viscous coefficients) and a start posture;
//! [`SimConfig::builtin`] is that for the built-in 7-DOF arm. The table of the defaults with
//! their sources and the reasoning behind each is in `firmware-sim/DESIGN.md`.
//! [`SimConfig::noiseless`] switches sensor noise and quantisation off,
//! [`SimConfig::frictionless`] the joint friction (together with the true model: the ideal
//! case).
use crate::emulator::actuator::ActuatorParams;
use crate::emulator::plant::FrictionParams;
use crate::emulator::sensors::SensorParams;
use rbd_dynamics::robots::SARCOS_MASTER_ARM;
use rbd_dynamics::ModelSpec;
use taskspace_control::LoopTiming;
use taskspace_control::NullObjective;

/// Joints of the built-in arm.
pub const BUILTIN_N: usize = 7;

/// Start posture of the built-in arm (deg), also the null-space rest posture: SFE 30,
/// SAA 10, HR 0, EB 90, WR 0, WFE 0, WAA 0.
pub const START_POSTURE_DEG: [f64; BUILTIN_N] = [30.0, 10.0, 0.0, 90.0, 0.0, 0.0, 0.0];

/// Fraction of the actuator's friction that the load-cell torque loop leaves to the link.
pub const FRICTION_RESIDUAL: f64 = 0.1;

/// Everything the emulator needs besides the rigid-body model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig<const N: usize> {
    /// Servo rate (Hz).
    pub servo_rate_hz: f64,
    /// Plant integration steps per servo tick.
    pub substeps: u32,
    /// Cut-off of the servo's velocity low-pass (Hz); `None`: the raw difference
    /// ([`taskspace_servo::ServoConfig::velocity_cutoff_hz`]).
    pub velocity_cutoff_hz: Option<f64>,
    /// How far (rad) a measured joint may lie outside its limits before the servo refuses
    /// the frame as out of range.
    pub limit_margin: f64,
    /// Consecutive missed frames the servo bridges before it latches a fault.
    pub max_missed: u32,
    /// Actuator parameters per joint.
    pub actuators: [ActuatorParams; N],
    /// Friction per joint.
    pub friction: [FrictionParams; N],
    /// Stop stiffness: full actuator torque at this penetration (rad).
    pub stop_penetration: f64,
    /// Damping ratio of the stops.
    pub stop_damping_ratio: f64,
    /// Sensor parameters.
    pub sensors: SensorParams,
    /// Start posture (rad); also `q_rest` of the controllers.
    pub start_posture: [f64; N],
    /// Time the arm holds the start point before the pattern (s).
    pub settle_time: f64,
    /// Position error that counts as divergence (m).
    pub divergence_m: f64,
    /// Factor on the task gains ([`crate::runner::run`]); 1: as published (SPEC sec. 7),
    /// other values only for sensitivity sweeps.
    pub task_gain_scale: f64,
    /// Whether a controller configuration outside the stability margin is refused at setup
    /// ([`taskspace_control::check()`]); `false` only for sensitivity sweeps, which measure
    /// what happens outside it.
    pub refuse_outside_margin: bool,
    /// Figure-8 height and width (m).
    pub figure8_size: f64,
    /// Measured figure-8 cycles after the ramp cycle.
    pub figure8_cycles: u32,
    /// Star stroke length (m).
    pub stroke_length: f64,
    /// What the controllers spend the redundancy on: the rest posture (default, the paper's
    /// setting), joint-limit avoidance or both ([`taskspace_control::limits_objective`];
    /// `sim --null-space`).
    pub null_objective: NullObjective,
}

impl SimConfig<BUILTIN_N> {
    /// The documented defaults for the built-in arm at [`START_POSTURE_DEG`].
    pub fn builtin() -> Self {
        Self::for_arm(&SARCOS_MASTER_ARM, START_POSTURE_DEG.map(f64::to_radians))
    }
}

impl<const N: usize> SimConfig<N> {
    /// The documented defaults for the arm `spec` starting at `start_posture` (rad).
    pub fn for_arm(spec: &ModelSpec<N>, start_posture: [f64; N]) -> Self {
        let mut actuators = [ActuatorParams {
            bandwidth_hz: 60.0,
            damping: core::f64::consts::FRAC_1_SQRT_2,
            tau_max: 0.0,
            rate_max: 0.0,
        }; N];
        let mut friction = [FrictionParams::none(); N];
        for ((a, f), j) in actuators.iter_mut().zip(friction.iter_mut()).zip(&spec.joints) {
            a.tau_max = j.tau_max;
            a.rate_max = 10.0 * j.tau_max;
            let coulomb = 0.01 * FRICTION_RESIDUAL * j.tau_max;
            *f = FrictionParams {
                viscous: FRICTION_RESIDUAL * j.viscous,
                coulomb,
                breakaway: 1.3 * coulomb,
                stribeck_velocity: 0.1,
                smoothing_velocity: 0.01,
            };
        }
        Self {
            servo_rate_hz: 500.0,
            substeps: 8,
            velocity_cutoff_hz: Some(40.0),
            limit_margin: 0.2,
            max_missed: 5,
            actuators,
            friction,
            stop_penetration: 2f64.to_radians(),
            stop_damping_ratio: 0.7,
            sensors: SensorParams {
                resolution: 2.0 * core::f64::consts::PI / 65536.0,
                position_noise: 5e-5,
                load_cells: true,
                torque_noise: 0.05,
            },
            start_posture,
            settle_time: 1.0,
            divergence_m: 0.5,
            task_gain_scale: 1.0,
            refuse_outside_margin: true,
            figure8_size: 0.225,
            figure8_cycles: 2,
            stroke_length: 0.1125,
            null_objective: NullObjective::Posture,
        }
    }

    /// The same configuration without joint friction (for the ideal case).
    pub fn frictionless(mut self) -> Self {
        self.friction = [FrictionParams::none(); N];
        self
    }

    /// The ideal-case switches of the command line: without noise, without friction.
    pub fn ideal(self, noiseless: bool, frictionless: bool) -> Self {
        let cfg = if noiseless { self.noiseless() } else { self };
        if frictionless {
            cfg.frictionless()
        } else {
            cfg
        }
    }

    /// The same configuration without sensor noise or quantisation.
    pub fn noiseless(mut self) -> Self {
        self.sensors.resolution = 0.0;
        self.sensors.position_noise = 0.0;
        self.sensors.torque_noise = 0.0;
        self
    }

    /// Servo period (s).
    pub fn servo_dt(&self) -> f64 {
        1.0 / self.servo_rate_hz
    }

    /// Servo period in whole microseconds (the sensor timestamps' unit).
    pub fn servo_dt_us(&self) -> u64 {
        libm::round(self.servo_dt() * 1e6) as u64
    }

    /// Servo ticks in `seconds`, rounded to the nearest tick.
    pub fn ticks(&self, seconds: f64) -> i64 {
        libm::round(seconds * self.servo_rate_hz) as i64
    }

    /// Plant step (s).
    pub fn plant_dt(&self) -> f64 {
        self.servo_dt() / f64::from(self.substeps.max(1))
    }

    /// The controller's loop as the gain derivation and the setup check see it: the servo
    /// period, the rig's one tick of compute delay, the slowest joint's torque loop and the
    /// servo's velocity low-pass.
    pub fn loop_timing(&self) -> LoopTiming<f64> {
        let slowest =
            self.actuators.iter().min_by(|a, b| a.bandwidth_hz.total_cmp(&b.bandwidth_hz));
        LoopTiming {
            dt: self.servo_dt(),
            delay_ticks: 1.0,
            actuator_hz: slowest.map_or(f64::NAN, |a| a.bandwidth_hz),
            actuator_damping: slowest.map_or(f64::NAN, |a| a.damping),
            velocity_cutoff_hz: self.velocity_cutoff_hz,
        }
    }
}
