//! The physical drives of an arm in the plant: per joint the hydraulic actuator, its load
//! cell and the joint torque loop of `taskspace-torque` running at its own rate; and the
//! reduced second-order form of that loop the task controller's gain derivation and setup
//! check use (`--actuators hydraulic`).
//!
//! Step over a plant step `dt` under the torque commands `tau_cmd` (N m, the servo's, held):
//! the loop ticks every `1 / rate_hz` s on the plant's clock, not on the plant's steps (at
//! 5 kHz against a 4 kHz plant a step holds zero, one or two ticks); at a tick each joint's
//! load cell reads the actuator torque (noise `torque_noise`, seeded per joint), the loop
//! sets the valve current from `tau_cmd` (saturated at `tau_max`; non-finite: 0), the load
//! cell, the joint velocity and the displacement at the angle; between ticks the actuator
//! runs under the held current with the joint moving at its step's constant velocity
//! (linearly implicit steps of [`HydraulicActuator`]: the longest step of each actuator is
//! the loop period over the least count of steps
//! [`HydraulicParams::validate_linearly_implicit`] accepts, one on the built-in arm, so a
//! segment between ticks is one step). Output: the actuators' torques at the end of the
//! step (N m).
//!
//! The loop as the task controller sees it ([`equivalent_loop`]): the gain rule puts the
//! crossover at `w_c` (`taskspace_torque::Gains::derive`); the PI's zero at `w_c / 5` and
//! the valve's pole near `4 w_c` make the closed loop's phase in the task band that of a
//! critically damped pair at `2 w_c`: at 30 Hz -27.0 deg against the -26.4 / -26.7 deg
//! measured blocked / moving on every joint of the built-in arm (`results/actuator.md`).
//! So the reduced model's parameters become bandwidth `2 w_c / 2 pi` (Hz), damping 1.
use super::actuator::HydraulicActuator;
use super::geometry::kinematics;
use super::linear::linearised;
use super::load_cell::LoadCell;
use super::params::HydraulicParams;
use crate::emulator::actuator::ActuatorParams;
use taskspace_torque::{Gains, JointTorqueLoop, LoopConfig, TorqueInput};

/// Torque-loop rate of the drives (Hz).
pub const RATE_HZ: f64 = 5000.0;
/// Most steps per loop period tried for one that resolves the valve.
const MAX_SUBSTEPS: u32 = 64;

/// One joint's drive.
#[derive(Clone, Debug)]
struct Drive {
    actuator: HydraulicActuator,
    torque_loop: JointTorqueLoop<f64>,
    cell: LoadCell,
    tau_max: f64,
    current: f64,
}

/// The drives of `N` joints.
#[derive(Clone, Debug)]
pub struct PhysicalDrives<const N: usize> {
    joints: Vec<Drive>,
    period: f64,
    /// Time to the next loop tick (s).
    until_tick: f64,
    /// The actuators' output torques (N m).
    pub tau: [f64; N],
}

/// The loop of a joint with actuator `p` at angle `q0` (rad) and torque limit `tau_max`.
fn joint_loop(p: &HydraulicParams, q0: f64, tau_max: f64) -> Result<JointTorqueLoop<f64>, String> {
    let model = linearised(p, q0, tau_max);
    let gains = Gains::derive(&model, RATE_HZ).map_err(|e| e.to_string())?;
    let mut cfg = LoopConfig::default_config();
    cfg.rate_hz = RATE_HZ;
    Ok(JointTorqueLoop::new(model, gains, cfg))
}

/// The torque loops of `params` at `q0` as the reduced model: bandwidth `2 w_c / 2 pi`,
/// damping 1, the torque and slew limits of `reduced` kept (module docs).
pub fn equivalent_loop<const N: usize>(
    params: &[HydraulicParams; N],
    q0: &[f64; N],
    reduced: &[ActuatorParams; N],
) -> Result<[ActuatorParams; N], String> {
    let mut out = *reduced;
    for ((a, p), q) in out.iter_mut().zip(params).zip(q0) {
        let lp = joint_loop(p, *q, a.tau_max)?;
        a.bandwidth_hz = 2.0 * lp.gains().crossover / (2.0 * core::f64::consts::PI);
        a.damping = 1.0;
    }
    Ok(out)
}

impl<const N: usize> PhysicalDrives<N> {
    /// Drives holding `tau0` (N m) at `q0` (rad) with the valves centred; load-cell noise
    /// `torque_noise` (N m, 1 sigma) from `seed`; refused with the first parameter or gain
    /// error.
    pub fn new(
        params: &[HydraulicParams; N],
        q0: &[f64; N],
        tau0: &[f64; N],
        tau_max: &[f64; N],
        torque_noise: f64,
        seed: u64,
    ) -> Result<Self, String> {
        let period = 1.0 / RATE_HZ;
        let mut joints = Vec::with_capacity(N);
        for j in 0..N {
            let (p, q) = (&params[j], q0[j]);
            let n = (1..=MAX_SUBSTEPS)
                .find(|n| p.validate_linearly_implicit(period / f64::from(*n)).is_ok())
                .ok_or_else(|| {
                    match p.validate_linearly_implicit(period / f64::from(MAX_SUBSTEPS)) {
                        Err(e) => format!("joint {}: {e}", j + 1),
                        Ok(()) => format!("joint {}: no stable sub-step", j + 1),
                    }
                })?;
            let actuator = HydraulicActuator::new(*p, period / f64::from(n), q, tau0[j])
                .map_err(|e| format!("joint {}: {e}", j + 1))?;
            joints.push(Drive {
                actuator,
                torque_loop: joint_loop(p, q, tau_max[j])?,
                cell: LoadCell::new(torque_noise, 0.0, seed, j),
                tau_max: tau_max[j],
                current: 0.0,
            });
        }
        let mut tau = [0.0; N];
        for ((t, d), q) in tau.iter_mut().zip(&joints).zip(q0) {
            *t = d.actuator.torque(*q, 0.0);
        }
        Ok(Self { joints, period, until_tick: 0.0, tau })
    }

    /// One loop tick at joint angles `q` and velocities `qd` (module docs).
    fn tick(&mut self, tau_cmd: &[f64; N], q: &[f64; N], qd: &[f64; N]) {
        for (j, d) in self.joints.iter_mut().enumerate() {
            let c = tau_cmd[j];
            let tau_ref = if c.is_finite() { c.clamp(-d.tau_max, d.tau_max) } else { 0.0 };
            let k = kinematics(&d.actuator.params().geometry, q[j]);
            let s = d.actuator.state;
            let input = TorqueInput {
                tau_ref,
                tau_measured: d.cell.measure(d.actuator.torque(q[j], qd[j])),
                velocity: qd[j],
                displacement: k.arm * k.area_a,
                pressures: Some((s.pa, s.pb)),
            };
            d.current = d.torque_loop.update(&input).0;
        }
    }

    /// Advances by `dt` (s) from `q` at constant `qd` under `tau_cmd`; the output torques.
    pub fn step(&mut self, tau_cmd: &[f64; N], q: &[f64; N], qd: &[f64; N], dt: f64) -> [f64; N] {
        // A tick closer than this to a segment's end falls on it (rounding of the clock).
        let eps = 1e-9 * self.period;
        let (mut elapsed, mut left) = (0.0, dt.max(0.0));
        let at = |t: f64| -> [f64; N] { core::array::from_fn(|i| q[i] + qd[i] * t) };
        while left > eps {
            if self.until_tick <= eps {
                self.tick(tau_cmd, &at(elapsed), qd);
                self.until_tick += self.period;
            }
            let h = left.min(self.until_tick);
            let qa = at(elapsed);
            for (j, d) in self.joints.iter_mut().enumerate() {
                d.actuator.step(d.current, qa[j], qd[j], h);
            }
            elapsed += h;
            left -= h;
            self.until_tick -= h;
        }
        let qe = at(elapsed);
        for ((t, d), j) in self.tau.iter_mut().zip(&self.joints).zip(0..N) {
            *t = d.actuator.torque(qe[j], qd[j]);
        }
        self.tau
    }
}
