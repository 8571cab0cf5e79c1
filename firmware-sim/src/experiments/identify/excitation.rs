//! The excitation experiment: a periodic Fourier-series joint trajectory run on the emulated
//! arm under a joint-space controller, every servo tick recorded.
//!
//! Trajectory (Swevers et al. 1997, [`inertial_ident::Fourier`]): `L` = [`HARMONICS`] harmonics of
//! a fundamental period `T` per joint, centred at the middle of each joint's range, with
//! seeded coefficients `a_il, b_il ~ U(-1, 1) / l` (a spectrum falling with the harmonic, so
//! the accelerations are not all in the top harmonic), scaled down by
//! [`Fourier::scale_into`] until the position stays `margin` inside the joint limits, the
//! velocity below `velocity_fraction qd_max` and the acceleration below `acceleration_max`.
//! Random coefficients already excite every identifiable parameter combination (the rank is
//! checked and reported); optimising them for the regressor's condition number, as Swevers et
//! al. do, would sharpen the weakly excited ones further.
//!
//! Ramp-in: the arm starts at rest at `q_F(0)` and the reference is
//! `q_r = q_F(0) + w(t) (q_F(t) - q_F(0))` with the quintic `w = 10 s^3 - 15 s^4 + 6 s^5`,
//! `s = t / ramp`, so the reference starts with zero velocity and acceleration and is the pure
//! Fourier trajectory from `t = ramp` on; only that part is used for identification.
//!
//! Controller ([`JointPd`], through the firmware's servo loop, i.e. the same sensors, velocity
//! estimate, one tick of compute delay and saturation as the benchmark): PD plus feedforward
//! from the nominal model evaluated on the reference (not computed torque on the measured
//! state), `tau = ID_nom(q_r, qd_r, qdd_r) + d_nom qd_r + K_p (q_r - q) + K_d (qd_r - qd)`, with
//! the documented joint gains of the task controllers (`K_qp = 400 M_ii`, `K_qd = 40 M_ii` at
//! the trajectory centre, `taskspace_control::JointGains`). Tracking need not be good: the
//! regression uses the measured motion, not the reference.
//!
//! Recorded per tick: the sensor frame (quantised noisy `q`, load-cell torque), the command,
//! and for the tests the plant's true `q, qd`, its acceleration at that instant and the
//! actuator torque.
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use crate::emulator::noise::Rng;
use crate::emulator::plant::Plant;
use crate::rig::{Flow, Hook, Rig};
use inertial_ident::Fourier;
use nalgebra::SVector;
use rbd_dynamics::{crba, rnea, Data, Model};
use taskspace_servo::{ControlLaw, ServoState, TickInput, TickOutput, TickReport};

/// Harmonics per joint.
pub const HARMONICS: usize = 5;

/// One excitation trajectory and how long it runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExcitationSpec {
    /// Seed of the Fourier coefficients.
    pub seed: u64,
    /// Fundamental period `T` (s).
    pub period: f64,
    /// Periods recorded after the ramp.
    pub periods: u32,
    /// Ramp-in time (s).
    pub ramp: f64,
    /// Velocity bound as a fraction of each joint's `qd_max`.
    pub velocity_fraction: f64,
    /// Acceleration bound (rad/s^2, every joint).
    pub acceleration_max: f64,
    /// Position margin as a fraction of the room between the centre and the limits.
    pub margin: f64,
    /// Natural frequency `w_n` of the controller's error dynamics (rad/s).
    pub bandwidth: f64,
}

/// The Fourier trajectory of `spec` within the limits of `model`.
pub fn trajectory<const N: usize>(
    model: &Model<f64, N>,
    spec: &ExcitationSpec,
) -> Fourier<f64, N, HARMONICS> {
    let mut rng = Rng::new(spec.seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0x4558_4349_5445);
    let mut coeff = || -> [[f64; HARMONICS]; N] {
        core::array::from_fn(|_| {
            core::array::from_fn(|l| rng.uniform_in(-1.0, 1.0) / (l + 1) as f64)
        })
    };
    let (a, b) = (coeff(), coeff());
    let omega = 2.0 * core::f64::consts::PI / spec.period;
    let q0 = (model.q_min() + model.q_max()) * 0.5;
    let mut f = Fourier { omega, q0, a, b };
    let qd_max = model.qd_max() * spec.velocity_fraction;
    let qdd_max = SVector::repeat(spec.acceleration_max);
    f.scale_into(model.q_min(), model.q_max(), &qd_max, &qdd_max, spec.margin);
    f
}

/// A joint-space reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointReference<const N: usize> {
    /// Positions (rad).
    pub q: SVector<f64, N>,
    /// Velocities (rad/s).
    pub qd: SVector<f64, N>,
    /// Accelerations (rad/s^2).
    pub qdd: SVector<f64, N>,
}

/// The ramped-in reference at time `t` (see the module docs).
pub fn reference<const N: usize>(
    f: &Fourier<f64, N, HARMONICS>,
    ramp: f64,
    t: f64,
) -> JointReference<N> {
    let (q, qd, qdd) = f.eval(t);
    if ramp <= 0.0 || t >= ramp {
        return JointReference { q, qd, qdd };
    }
    let q_start = f.eval(0.0).0;
    let s = (t / ramp).max(0.0);
    let w = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    let w1 = 30.0 * s * s * (1.0 - s) * (1.0 - s) / ramp;
    let w2 = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / (ramp * ramp);
    let dq = q - q_start;
    JointReference {
        q: q_start + dq * w,
        qd: dq * w1 + qd * w,
        qdd: dq * w2 + qd * (2.0 * w1) + qdd * w,
    }
}

/// PD plus nominal-model feedforward on the reference, the PD scaled by the nominal
/// `M(q_r)` (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointPd {
    /// Natural frequency of the error dynamics (rad/s).
    pub wn: f64,
    /// Damping ratio of the error dynamics.
    pub zeta: f64,
}

impl<const N: usize> ControlLaw<f64, N> for JointPd {
    type Reference = JointReference<N>;
    type Status = ();
    type Detail = ();

    fn engage(&mut self, _q: &SVector<f64, N>, _qd: &SVector<f64, N>) {}

    fn tick(
        &mut self,
        model: &Model<f64, N>,
        data: &mut Data<f64, N>,
        input: &TickInput<f64, N, JointReference<N>>,
        _dt: f64,
    ) -> TickOutput<f64, N, ()> {
        let (q, qd, r) = (&input.q, &input.qd, &input.reference);
        let M = *crba::crba(model, data, &r.q);
        let ff =
            *rnea::rnea(model, data, &r.q, &r.qd, &r.qdd) + model.viscous().component_mul(&r.qd);
        let a = (r.q - q) * (self.wn * self.wn) + (r.qd - qd) * (2.0 * self.zeta * self.wn);
        TickOutput { tau: ff + M * a, status: (), detail: () }
    }

    fn healthy(_status: &()) -> bool {
        true
    }
}

/// Everything recorded, one entry per servo tick.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recording<const N: usize> {
    /// Servo period (s).
    pub dt: f64,
    /// First tick of the Fourier trajectory proper (after the ramp).
    pub start: usize,
    /// Measured joint positions (quantised, noisy).
    pub q_meas: Vec<[f64; N]>,
    /// Load-cell torques (zeros without load cells).
    pub tau_meas: Vec<[f64; N]>,
    /// Commands written by the servo loop.
    pub tau_cmd: Vec<[f64; N]>,
    /// True joint positions.
    pub q: Vec<[f64; N]>,
    /// True joint velocities.
    pub qd: Vec<[f64; N]>,
    /// True joint accelerations at the sample instant.
    pub qdd: Vec<[f64; N]>,
    /// Actuator output torques.
    pub tau_act: Vec<[f64; N]>,
    /// Largest `|q_r - q|` over the joints and the Fourier part (rad).
    pub peak_tracking_error: f64,
    /// Ticks on which the servo clipped a command.
    pub saturated_ticks: usize,
    /// Ticks on which a joint was beyond its limits (in an end stop).
    pub stop_ticks: usize,
}

/// The excitation's hook: the ramped reference, the records.
struct Excite<'a, const N: usize> {
    f: Fourier<f64, N, HARMONICS>,
    ramp: f64,
    dt: f64,
    limits: (&'a SVector<f64, N>, &'a SVector<f64, N>),
    rec: Recording<N>,
}

impl<const N: usize> Hook<N, JointPd> for Excite<'_, N> {
    fn reference(
        &mut self,
        k: u64,
        rig: &mut Rig<N, JointPd>,
    ) -> Result<JointReference<N>, String> {
        let t = k as f64 * self.dt;
        let r = reference(&self.f, self.ramp, t);
        let plant = &mut rig.plant;
        let tau_act = plant.actuators.tau;
        let qdd = plant.acceleration(&SVector::from(tau_act));
        let q: [f64; N] = plant.q.into();
        let (q_min, q_max) = self.limits;
        if (0..N).any(|i| q[i] < q_min[i] || q[i] > q_max[i]) {
            self.rec.stop_ticks += 1;
        }
        if k as usize >= self.rec.start {
            self.rec.peak_tracking_error = self.rec.peak_tracking_error.max((r.q - plant.q).amax());
        }
        self.rec.q.push(q);
        self.rec.qd.push(plant.qd.into());
        self.rec.qdd.push(qdd.into());
        self.rec.tau_act.push(tau_act);
        Ok(r)
    }

    fn observe(
        &mut self,
        k: u64,
        rig: &Rig<N, JointPd>,
        report: &TickReport<(), N>,
    ) -> Result<Flow, String> {
        if let ServoState::Faulted(why) = report.state {
            let t = k as f64 * self.dt;
            return Err(format!("excitation: servo fault {why:?} at t = {t:.3} s"));
        }
        if report.saturated.iter().any(|&s| s) {
            self.rec.saturated_ticks += 1;
        }
        let frame = rig.sensors.frame();
        self.rec.q_meas.push(frame.q);
        self.rec.tau_meas.push(frame.tau_measured);
        self.rec.tau_cmd.push(rig.actuators.command);
        Ok(Flow::Continue)
    }

    fn stepped(&mut self, k: u64, plant: &Plant<N>) -> Result<(), String> {
        if plant.q.iter().chain(plant.qd.iter()).all(|x| x.is_finite()) {
            Ok(())
        } else {
            let t = k as f64 * self.dt;
            Err(format!("excitation: non-finite plant state at t = {t:.3} s"))
        }
    }
}

/// Runs the excitation `spec` on the emulated arm (noise seed `noise_seed`) under the
/// controller with the `nominal` model.
pub fn record<const N: usize>(
    spec: &ExcitationSpec,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
    nominal: &Model<f64, N>,
    noise_seed: u64,
) -> Result<Recording<N>, String> {
    let f = trajectory(&arm.truth, spec);
    let law = JointPd { wn: spec.bandwidth, zeta: 1.0 };
    let mut rig = Rig::new(cfg, arm, arm.truth, f.eval(0.0).0, *nominal, law, noise_seed)?;
    let ticks_of = |s: f64| cfg.ticks(s).max(0) as usize;
    let start = ticks_of(spec.ramp);
    let total = start + ticks_of(spec.period * f64::from(spec.periods));
    let dt = cfg.servo_dt();
    let rec = Recording { dt, start, ..Recording::default() };
    let limits = (arm.truth.q_min(), arm.truth.q_max());
    let mut hook = Excite { f, ramp: spec.ramp, dt, limits, rec };
    rig.run(total as u64, &mut hook)?;
    Ok(hook.rec)
}
