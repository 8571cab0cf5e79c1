//! The rig: the emulated arm under the firmware's servo loop, and the one loop that steps
//! them. Every experiment (a benchmark run, fault injection, the excitation of the
//! identification) is this loop with its own [`Hook`].
//!
//! Per servo tick `k` (period `dt = 1 / servo_rate`, time `t_k = k dt`):
//! 1. [`Hook::reference`]: the servo's reference for this tick; the hook may look at the plant
//!    (true state, end-effector pose) and change the servo (an injected model or setting);
//! 2. the sensors sample the plant at `t_k` (timestamp `k dt` in microseconds);
//! 3. [`Hook::inject`]: the hook may change what the bus delivers (a corrupted, repeated or
//!    missing frame, a late or long tick);
//! 4. the servo ticks once (with a clock when the rig is [`Rig::timed`]) and writes `tau_k`;
//! 5. [`Hook::observe`]: logging and measures; the hook may stop the run here;
//! 6. the plant integrates `substeps` steps over `[t_k, t_k+1)` under the command of the
//!    previous tick `tau_{k-1}` (one tick of compute delay) and the external force of
//!    [`Hook::force`]; then `tau_k` becomes the applied command; [`Hook::stepped`] may refuse
//!    the new state.
//!
//! The servo's settings come from the configuration in one place ([`servo_config`]); the
//! torque limits are those of the controller's model, as on the real arm.
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use crate::emulator::generated::generated_aba;
use crate::emulator::hydraulic::drives::PhysicalDrives;
use crate::emulator::plant::Plant;
use crate::emulator::sensors::{SimActuators, SimSensors};
use core::cell::Cell;
use nalgebra::{SVector, Vector3};
use rbd_dynamics::Model;
use taskspace_hal::{Clock, SensorError, SensorReading, Sensors};
use taskspace_servo::{CollisionMonitor, ControlLaw, ServoConfig, ServoLoop, TickReport};

pub mod probe;

/// The servo loop's settings for the configuration `cfg` and the torque limits `tau_max`.
pub fn servo_config<const N: usize>(
    cfg: &SimConfig<N>,
    tau_max: SVector<f64, N>,
) -> ServoConfig<f64, N> {
    ServoConfig {
        dt: cfg.servo_dt(),
        velocity_cutoff_hz: cfg.velocity_cutoff_hz,
        tau_max,
        limit_margin: cfg.limit_margin,
        max_missed: cfg.max_missed,
    }
}

/// Whether the run goes on after a tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    /// Step the plant and go on.
    Continue,
    /// Stop before the plant steps.
    Stop,
}

/// The timing of one tick as the servo's clock reports it (microseconds).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Timing {
    /// When the tick starts.
    pub start_us: u64,
    /// How long it computes.
    pub compute_us: u64,
}

/// What the bus delivers to the servo this tick; [`Hook::inject`] may change it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Delivery<const N: usize> {
    /// The frame sampled before this tick's (for a bus that repeats itself).
    pub previous: SensorReading<f64, N>,
    /// Deliver this frame instead of the sensors' one.
    pub replay: Option<SensorReading<f64, N>>,
    /// Fail the read with this error.
    pub error: Option<SensorError>,
    /// The clock of a timed rig (`None`: the servo ticks without one).
    pub timing: Option<Timing>,
}

/// What an experiment does at each tick (module docs); only [`Hook::reference`] and
/// [`Hook::observe`] are required.
pub trait Hook<const N: usize, L: ControlLaw<f64, N>> {
    /// The reference of tick `k`, before the sensors sample.
    fn reference(&mut self, k: u64, rig: &mut Rig<N, L>) -> Result<L::Reference, String>;

    /// Changes the sampled `frame` or the `delivery` of tick `k`.
    fn inject(&mut self, _k: u64, _frame: &mut SensorReading<f64, N>, _delivery: &mut Delivery<N>) {
    }

    /// Sees tick `k`'s outcome; [`Flow::Stop`] ends the run before the plant steps.
    fn observe(
        &mut self,
        k: u64,
        rig: &Rig<N, L>,
        report: &TickReport<L::Status, N>,
    ) -> Result<Flow, String>;

    /// External force at the end effector, world frame (N), over the steps after tick `k`.
    fn force(&mut self, _k: u64) -> Vector3<f64> {
        Vector3::zeros()
    }

    /// Checks the plant after the steps of tick `k`.
    fn stepped(&mut self, _k: u64, _plant: &Plant<N>) -> Result<(), String> {
        Ok(())
    }
}

/// The emulated arm, its sensors and actuator bus, and the servo loop with law `L`.
pub struct Rig<const N: usize, L: ControlLaw<f64, N>> {
    /// The true plant.
    pub plant: Plant<N>,
    /// The emulated sensors.
    pub sensors: SimSensors<N>,
    /// The actuator bus (the servo's last command).
    pub actuators: SimActuators<N>,
    /// The firmware's servo loop, with a collision monitor that is off unless an experiment
    /// switches it on ([`ServoLoop::set_contact`]).
    pub servo: ServoLoop<f64, N, L, Model<f64, N>, Option<CollisionMonitor<f64, N>>>,
    /// The command the plant runs under (the previous tick's).
    applied: [f64; N],
    substeps: u32,
    dt_us: u64,
    /// Nominal compute time (us) of a timed rig.
    compute_us: Option<u64>,
}

impl<const N: usize, L: ControlLaw<f64, N>> Rig<N, L> {
    /// The plant `plant_model` with the stops of `arm`, at rest at `q_start` with its
    /// actuators holding it against gravity; the servo with `controller_model` and `law`;
    /// sensor noise from `seed`. Errors if [`ServoLoop::new`] refuses the servo's settings
    /// ([`ServoConfig::validate`]).
    pub fn new(
        cfg: &SimConfig<N>,
        arm: &Arm<N>,
        plant_model: Model<f64, N>,
        q_start: SVector<f64, N>,
        controller_model: Model<f64, N>,
        law: L,
        seed: u64,
    ) -> Result<Self, String> {
        let servo_cfg = servo_config(cfg, *controller_model.tau_max());
        let servo = ServoLoop::new(controller_model, law, servo_cfg)
            .and_then(|s| s.with_contact(None))
            .map_err(|e| format!("servo configuration rejected: {e}"))?;
        let mut plant =
            Plant::new(plant_model, cfg.friction, cfg.actuators, cfg.plant_dt(), q_start);
        plant.stops = Some(arm.stops);
        if let Some(params) = &arm.hydraulic {
            // The physical plant's rigid body by the generated code; the reduced and electric
            // plants keep the generic ABA, so their results stay bit for bit.
            plant.generated_aba = generated_aba(&plant.model);
            let (q, tau0) = (q_start.into(), plant.actuators.tau);
            let tau_max: [f64; N] = (*plant.model.tau_max()).into();
            let drives =
                PhysicalDrives::new(params, &q, &tau0, &tau_max, cfg.sensors.torque_noise, seed)?;
            plant.actuators.tau = drives.tau;
            plant.hydraulic = Some(drives);
        }
        Ok(Self {
            applied: plant.actuators.tau,
            plant,
            sensors: SimSensors::new(cfg.sensors, seed),
            actuators: SimActuators::default(),
            servo,
            substeps: cfg.substeps.max(1),
            dt_us: cfg.servo_dt_us(),
            compute_us: None,
        })
    }

    /// The same rig with its servo ticked by a clock: each tick starts on time and computes
    /// for `compute_us` unless [`Hook::inject`] says otherwise.
    pub fn timed(mut self, compute_us: u64) -> Self {
        self.compute_us = Some(compute_us);
        self
    }

    /// Runs up to `ticks` ticks under `hook` (module docs); stops early when the hook says.
    pub fn run<H: Hook<N, L>>(&mut self, ticks: u64, hook: &mut H) -> Result<(), String> {
        for k in 0..ticks {
            let reference = hook.reference(k, self)?;
            let t_us = k.saturating_mul(self.dt_us);
            let q_true: [f64; N] = self.plant.q.into();
            let previous = *self.sensors.frame();
            self.sensors.sample(&q_true, &self.plant.actuators.tau, t_us);
            let mut delivery = Delivery {
                previous,
                replay: None,
                error: None,
                timing: self.compute_us.map(|c| Timing { start_us: t_us, compute_us: c }),
            };
            hook.inject(k, self.sensors.frame_mut(), &mut delivery);
            let mut bus = Bus { sensors: &mut self.sensors, delivery: &delivery };
            let report = match delivery.timing {
                Some(timing) => {
                    let clock = TickClock { timing, reads: Cell::new(0) };
                    self.servo.tick_timed(&mut bus, &mut self.actuators, &clock, &reference)
                }
                None => self.servo.tick(&mut bus, &mut self.actuators, &reference),
            };
            if hook.observe(k, self, &report)? == Flow::Stop {
                return Ok(());
            }
            self.plant.f_ext = hook.force(k);
            for _ in 0..self.substeps {
                self.plant.step(&self.applied);
            }
            self.applied = self.actuators.command;
            hook.stepped(k, &self.plant)?;
        }
        Ok(())
    }
}

/// The servo's clock for one tick: the first read is the start, later ones the end of the
/// computation.
struct TickClock {
    timing: Timing,
    reads: Cell<u32>,
}

impl Clock for TickClock {
    fn now_us(&self) -> u64 {
        let n = self.reads.get();
        self.reads.set(n.saturating_add(1));
        if n == 0 {
            self.timing.start_us
        } else {
            self.timing.start_us.saturating_add(self.timing.compute_us)
        }
    }
}

/// The bus between the emulated sensors and the servo, as the tick's delivery says.
struct Bus<'a, const N: usize> {
    sensors: &'a mut SimSensors<N>,
    delivery: &'a Delivery<N>,
}

impl<const N: usize> Sensors<f64, N> for Bus<'_, N> {
    fn read(&mut self) -> Result<SensorReading<f64, N>, SensorError> {
        if let Some(e) = self.delivery.error {
            return Err(e);
        }
        match self.delivery.replay {
            Some(f) => Ok(f),
            None => self.sensors.read(),
        }
    }
}
