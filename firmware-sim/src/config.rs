//! The emulator's one configuration: every physical parameter of the emulated arm and its
//! servo loop, with its source. Nothing else in the crate holds a tunable number.
//!
//! | group | parameter | default | source / reasoning |
//! |---|---|---|---|
//! | servo | rate | 500 Hz | the original arm's controllers ran at a few hundred Hz to 1 kHz; 500 Hz is the conservative end of that range |
//! | servo | compute delay | 1 tick | the torque computed from the frame of tick k is applied at tick k+1 (SPEC sec. 8) |
//! | servo | velocity low-pass | 40 Hz | first order after the causal difference; above the task loops (< 10 Hz), below the 250 Hz Nyquist limit |
//! | plant | integration | semi-implicit Euler, 8 steps per tick (4 kHz) | 8x the servo rate; stable for the stiffest terms (regularised friction, actuator loop), see `plant.rs` |
//! | rigid body | links, masses, inertias, limits, viscous friction | `rbd_dynamics::robots::SARCOS_MASTER_ARM` | de Leva 1996 anthropometrics plus actuator masses (documented there) |
//! | actuator | torque-loop bandwidth | 60 Hz, damping 1/sqrt 2 | hydraulic joint torque loops reach a few tens of Hz (Boaventura et al., ICRA 2012); at 40 Hz and 500 Hz servo the joint loops of controllers 1-2 lose stability on this arm, so the value matters and is a parameter |
//! | actuator | torque limit | `tau_max` of the model (150 / 80 / 30 / 25 N m) | the model's actuator assumptions |
//! | actuator | slew limit | 10 `tau_max` per second | assumption: the valve's flow limit lets the torque traverse its range in 0.1 s |
//! | friction | where | outside the torque loop | the load cell sits between actuator and link, so the loop rejects the actuator's own seal friction and hydraulic damping; the link sees only what the loop leaves plus bearing friction |
//! | friction | residual fraction | 0.1 | assumption: a static disturbance rejection of 10 (torque-loop gain about 9) |
//! | friction | viscous `b` | 0.1 x the model's viscous coefficient (0.2 / 0.2 / 0.15 / 0.15 / 0.05 / 0.05 / 0.05 N m s/rad) | residual of the actuator damping of `SARCOS_MASTER_ARM` |
//! | friction | Coulomb `F_c` | 0.1% of `tau_max` (0.15 / 0.15 / 0.08 / 0.08 / 0.03 / 0.025 / 0.025 N m) | assumption: seal friction of about 1% of the rated torque, of which the torque loop leaves the residual fraction |
//! | friction | breakaway `F_s` | 1.3 `F_c` | assumption: a moderate Stribeck peak |
//! | friction | Stribeck velocity | 0.1 rad/s | assumption, typical order for lubricated contacts (Canudas de Wit et al. 1995) |
//! | friction | sign regularisation | 0.01 rad/s | numerical: small against the motions of the tasks, yet the explicit friction term stays stable at 4 kHz with margin (test `explicit_friction_is_stable`) |
//! | plant | joint stops | at the model's limits; stiffness `tau_max / 2 deg`, damping ratio 0.7 on `M_ii` at the start posture | assumption: rubber-padded hard stops that hold full actuator torque within 2 degrees |
//! | sensors | position resolution | 2 pi / 2^16 rad | a 16-bit absolute encoder (or pot + ADC) over a full turn |
//! | sensors | position noise | 5e-5 rad (1 sigma) | assumption: about half a count of analogue noise before the quantiser |
//! | sensors | load cells | yes, 0.05 N m (1 sigma) | joint torque sensing of hydraulic arms; logged, not used by the controllers |
//! | experiment | settle time | 1 s | the arm holds the start point before the pattern starts (SPEC sec. 7) |
//! | experiment | task gain scale | 1 | the gains of SPEC sec. 7 as published; other values (stiffnesses times `s`, dampings times `sqrt s`) only for sensitivity sweeps |
//! | experiment | divergence | 0.5 m position error or non-finite state | far outside any tracking error; the run is stopped and recorded |
//! | experiment | start posture | SFE 30, SAA 10, HR 0, EB 90, WR 0, WFE 0, WAA 0 deg | elbow bent, hand in front of the shoulder, away from singularities; wrist joints at the middle of their ranges; also `q_rest`. Over the tasks (controller 3, true model) the joints stay within SFE 21..46, SAA -3..24, HR -12..12, EB 70..95, WR -14..13, WFE -14..13, WAA -20..23 deg: at least 15 deg from every limit |
//! | experiment | pattern plane | vertical, through the start hand position, facing the shoulder | SPEC sec. 7 ("vertical plane in front of the shoulder") |
//!
//! `SimConfig::noiseless` switches sensor noise and quantisation off, `SimConfig::frictionless`
//! the joint friction (together with the true model: the ideal case).
use crate::actuator::ActuatorParams;
use crate::plant::FrictionParams;
use crate::sensors::SensorParams;
use rbd_dynamics::ModelSpec;

/// Joints of the built-in arm.
pub const N: usize = 7;

/// Start posture (deg), also the null-space rest posture.
pub const START_POSTURE_DEG: [f64; N] = [30.0, 10.0, 0.0, 90.0, 0.0, 0.0, 0.0];

/// Fraction of the actuator's friction that the load-cell torque loop leaves to the link.
pub const FRICTION_RESIDUAL: f64 = 0.1;

/// Everything the emulator needs besides the rigid-body model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    /// Servo rate (Hz).
    pub servo_rate_hz: f64,
    /// Plant integration steps per servo tick.
    pub substeps: u32,
    /// Cut-off of the servo's velocity low-pass (Hz).
    pub velocity_cutoff_hz: f64,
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
    /// Factor on the task gains (see `crate::experiment`); 1: as published.
    pub task_gain_scale: f64,
    /// Figure-8 height and width (m).
    pub figure8_size: f64,
    /// Measured figure-8 cycles after the ramp cycle.
    pub figure8_cycles: u32,
    /// Star stroke length (m).
    pub stroke_length: f64,
}

impl SimConfig {
    /// The documented defaults for the arm `spec` (see the module table).
    pub fn for_arm(spec: &ModelSpec<N>) -> Self {
        let mut actuators = [ActuatorParams {
            bandwidth_hz: 60.0,
            damping: core::f64::consts::FRAC_1_SQRT_2,
            tau_max: 0.0,
            rate_max: 0.0,
        }; N];
        let mut friction = [FrictionParams::none(); N];
        for i in 0..N {
            let j = &spec.joints[i];
            actuators[i].tau_max = j.tau_max;
            actuators[i].rate_max = 10.0 * j.tau_max;
            let coulomb = 0.01 * FRICTION_RESIDUAL * j.tau_max;
            friction[i] = FrictionParams {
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
            velocity_cutoff_hz: 40.0,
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
            start_posture: START_POSTURE_DEG.map(f64::to_radians),
            settle_time: 1.0,
            divergence_m: 0.5,
            task_gain_scale: 1.0,
            figure8_size: 0.225,
            figure8_cycles: 2,
            stroke_length: 0.1125,
        }
    }

    /// The same configuration without joint friction (for the ideal case).
    pub fn frictionless(mut self) -> Self {
        self.friction = [FrictionParams::none(); N];
        self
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

    /// Plant step (s).
    pub fn plant_dt(&self) -> f64 {
        self.servo_dt() / f64::from(self.substeps.max(1))
    }
}
