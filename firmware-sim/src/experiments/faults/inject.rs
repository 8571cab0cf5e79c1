//! The rig hook of one scenario: it sets the reference (moved or spiked as the scenario
//! says), corrupts or loses the sensor frames ([`super::link`]'s pattern), delays the ticks, changes the controller's model or
//! rest posture, pushes the hand or puts a wall in its way ([`super::wall`]), and records per
//! tick what the measures need (with the servo's collision monitor on, the peak of its
//! residual).
//!
//! The joint whose rest posture the joint-limit scenario moves is [`freest_joint`]: the one
//! whose motion the task least constrains at the start posture, the largest diagonal entry
//! of the kinematic null-space projector `I - J+ J` (`J`: the task rows, 3 or 6 x N, of the
//! end-effector Jacobian at `q0`), so that every controller's null space can drive it.
use super::link::LossyLink;
use super::scenario::{Injection, Scenario};
use super::wall::Wall;
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use crate::emulator::plant::Plant;
use crate::rig::probe::Probe;
use crate::rig::{Delivery, Flow, Hook, Rig, Timing};
use crate::runner::tasks::{plane, Task};
use crate::runner::trajectory::{Plane, Vec3};
use nalgebra::{SMatrix, SVector};
use rbd_dynamics::{Data, Dynamics, Model};
use spatial_algebra::{Inertia, Mat3};
use taskspace_contact::NoContactPeak;
use taskspace_control::{Desired, Quat, Status, TaskController};
use taskspace_hal::{SensorError, SensorReading};
use taskspace_servo::{Flags, ServoState, TickReport};

/// Per-tick record for the measures.
pub(super) struct Row {
    pub(super) tp: f64,
    pub(super) flags: Flags,
    pub(super) running: bool,
    /// In the watchdog's hold.
    pub(super) held: bool,
    pub(super) e: f64,
}

/// The injecting hook of one scenario.
pub(super) struct Inject<'a, const N: usize> {
    sc: &'a Scenario,
    cfg: &'a SimConfig<N>,
    arm: &'a Arm<N>,
    task: &'a Task,
    plane: Plane,
    quat_d: Quat<f64>,
    settle: i64,
    /// First and last (exclusive) tick of the injection.
    inject: (i64, i64),
    bad_model: Model<f64, N>,
    /// The joint the joint-limit scenario drives to its limit.
    limit_joint: usize,
    /// The target of the out-of-reach scenario.
    o_far: Vec3,
    frozen: Option<SensorReading<f64, N>>,
    /// The reading a stuck encoder repeats.
    stuck: Option<f64>,
    /// This tick's error, measured before the sensors sample.
    e: f64,
    pub(super) rows: Vec<Row>,
    pub(super) peak_torque: f64,
    pub(super) peak_ratio: f64,
    pub(super) non_finite: bool,
    pub(super) seen: Flags,
    /// The wall of the collision scenario and its force over the next period.
    wall: Option<Wall>,
    f_wall: Vec3,
    /// The workspace of the hand's pose for the wall.
    data: Data<f64, N>,
    /// The collision monitor's residual peak after the settling.
    pub(super) residual_peak: NoContactPeak<f64, N>,
    /// The loss pattern of the lossy-link scenario.
    link: Option<LossyLink>,
}

impl<'a, const N: usize> Inject<'a, N> {
    /// The hook of `sc` on `arm`: `settle` ticks of settling, the injection's first and last
    /// (exclusive) tick, room for `ticks` records.
    pub(super) fn new(
        sc: &'a Scenario,
        cfg: &'a SimConfig<N>,
        arm: &'a Arm<N>,
        task: &'a Task,
        settle: i64,
        inject: (i64, i64),
        ticks: usize,
    ) -> Self {
        let o_far = match sc.injection {
            Injection::OutOfReach(d) => {
                arm.o_shoulder + (arm.o_p0 - arm.o_shoulder).normalize() * d
            }
            _ => arm.o_p0,
        };
        let plane = plane(arm);
        let wall = match sc.injection {
            Injection::Wall(ahead) => {
                let at = (inject.0 - settle) as f64 * cfg.servo_dt() + ahead;
                let r = plane.to_world(&task.pattern.at(at));
                Wall::new(r.p, r.v)
            }
            _ => None,
        };
        Inject {
            sc,
            cfg,
            arm,
            task,
            plane,
            quat_d: Quat::from_rotation_matrix(&arm.oR_ee0),
            settle,
            inject,
            bad_model: indefinite(&arm.truth),
            limit_joint: freest_joint(arm, task.orientation),
            o_far,
            frozen: None,
            stuck: None,
            e: 0.0,
            rows: Vec::with_capacity(ticks),
            peak_torque: 0.0,
            peak_ratio: 0.0,
            non_finite: false,
            seen: Flags::NONE,
            wall,
            f_wall: Vec3::zeros(),
            data: Data::new(),
            residual_peak: NoContactPeak::new(),
            link: None,
        }
    }

    /// The same hook with the lossy-link scenario's pattern `link`.
    pub(super) fn with_link(self, link: Option<LossyLink>) -> Self {
        Self { link, ..self }
    }

    fn tp(&self, k: u64) -> f64 {
        (k as i64 - self.settle) as f64 * self.cfg.servo_dt()
    }

    fn active(&self, k: u64) -> bool {
        let (k0, k1) = self.inject;
        (k0..k1.max(k0 + 1)).contains(&(k as i64))
    }
}

impl<const N: usize, const M: usize> Hook<N, Probe<TaskController<f64, N, M>>> for Inject<'_, N> {
    fn reference(
        &mut self,
        k: u64,
        rig: &mut Rig<N, Probe<TaskController<f64, N, M>>>,
    ) -> Result<Desired<f64>, String> {
        let tp = self.tp(k);
        let active = self.active(k);
        let (k0, k1) = self.inject;
        let at = k as i64;
        let r = self.plane.to_world(&self.task.pattern.at(tp));
        let mut desired =
            Desired { p: r.p, p_dot: r.v, p_ddot: r.a, ..Desired::hold(r.p, self.quat_d) };
        match self.sc.injection {
            Injection::Accel(a) if active => desired.p_ddot += self.plane.u * a,
            Injection::OutOfReach(_) if active => desired = Desired::hold(self.o_far, self.quat_d),
            Injection::IndefiniteModel if at == k0 => rig.servo.set_model(self.bad_model),
            Injection::JointLimit if at == k0 || at == k1 => {
                let i = self.limit_joint;
                let mut c = *rig.servo.law().law.config();
                let q_rest =
                    if at == k0 { self.arm.truth.q_max()[i] + 0.3 } else { self.arm.q0[i] };
                if let Some(q) = c.null.q_rest.get_mut(i) {
                    *q = q_rest;
                }
                rig.servo.law_mut().law.set_config(c).map_err(|e| format!("{e:?}"))?;
            }
            _ => {}
        }
        let (p, _) = rig.plant.ee_pose();
        self.e = (r.p - p).norm();
        Ok(desired)
    }

    fn inject(&mut self, k: u64, frame: &mut SensorReading<f64, N>, delivery: &mut Delivery<N>) {
        if !self.active(k) {
            return;
        }
        let dt_us = self.cfg.servo_dt_us();
        match self.sc.injection {
            Injection::NanSensor => set(&mut frame.q, 2, f64::NAN),
            Injection::OutOfRange => set(&mut frame.q, 3, 10.0),
            // A frozen bus replays the last frame before the injection, stamp and all.
            Injection::Frozen => {
                delivery.replay = Some(*self.frozen.get_or_insert(delivery.previous))
            }
            Injection::Dropped | Injection::Outage => delivery.error = Some(SensorError::Timeout),
            Injection::LossyLink => {
                let since = (k as i64 - self.inject.0).max(0) as u64;
                if self.link.is_some_and(|l| !l.delivers(since)) {
                    delivery.error = Some(SensorError::Timeout);
                }
            }
            Injection::StuckEncoder => {
                if let Some(&q) = delivery.previous.q.get(3) {
                    set(&mut frame.q, 3, *self.stuck.get_or_insert(q));
                }
            }
            Injection::Overrun => {
                if let Some(t) = delivery.timing.as_mut() {
                    *t = Timing { start_us: t.start_us + dt_us / 2, compute_us: dt_us * 5 / 4 };
                }
            }
            _ => {}
        }
    }

    fn observe(
        &mut self,
        k: u64,
        rig: &Rig<N, Probe<TaskController<f64, N, M>>>,
        report: &TickReport<Status, N>,
    ) -> Result<Flow, String> {
        self.seen.insert(report.flags);
        for (x, limit) in rig.actuators.command.iter().zip(self.arm.truth.tau_max().iter()) {
            self.non_finite |= !x.is_finite();
            self.peak_torque = self.peak_torque.max(x.abs());
            self.peak_ratio = self.peak_ratio.max(x.abs() / limit);
        }
        if k as i64 >= self.settle {
            if let Some(m) = rig.servo.contact() {
                // A non-finite residual is the detector's exceedance, not a peak.
                let _ = self.residual_peak.add(m.residual());
            }
            self.rows.push(Row {
                tp: self.tp(k),
                flags: report.flags,
                running: report.state == ServoState::Running,
                held: matches!(report.state, ServoState::Watchdog { .. }),
                e: self.e,
            });
        }
        Ok(Flow::Continue)
    }

    fn force(&mut self, k: u64) -> Vec3 {
        match self.sc.injection {
            Injection::Push(f) if self.active(k) => -self.plane.normal() * f,
            Injection::Wall(_) => self.f_wall,
            _ => Vec3::zeros(),
        }
    }

    fn stepped(&mut self, k: u64, plant: &Plant<N>) -> Result<(), String> {
        let next = self.active(k + 1);
        self.f_wall = match self.wall.as_mut() {
            Some(w) if next => {
                plant.model.forward_kinematics(&mut self.data, &plant.q);
                w.force(&self.data.oX_ee.trans, self.cfg.servo_dt())
            }
            _ => Vec3::zeros(),
        };
        if plant.q.iter().chain(plant.qd.iter()).all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(format!("{}: non-finite plant state at t = {:.3} s", self.sc.name, self.tp(k)))
        }
    }
}

/// Sets `q[i]` if there is such a joint.
fn set<const N: usize>(q: &mut [f64; N], i: usize, x: f64) {
    if let Some(v) = q.get_mut(i) {
        *v = x;
    }
}

/// The model with a negative rotational inertia in the last link: `M(q)` is not positive
/// definite anywhere (its last diagonal entry is negative).
pub fn indefinite<const N: usize>(model: &Model<f64, N>) -> Model<f64, N> {
    let mut inertias = *model.inertias();
    if let Some(last) = inertias.last_mut() {
        *last = Inertia::from_com(0.2, Vec3::zeros(), Mat3::identity() * -0.01);
    }
    model.with_inertias_unchecked(inertias)
}

/// The joint with the most null-space freedom at `arm.q0` (module docs): the largest
/// diagonal entry of `I - J+ J` for the task's rows (position, or with `orientation` pose);
/// the last joint if `J J^T` is singular there.
pub fn freest_joint<const N: usize>(arm: &Arm<N>, orientation: bool) -> usize {
    let mut d = Data::<f64, N>::new();
    arm.truth.compute_all(&mut d, &arm.q0, &SVector::zeros());
    let free = if orientation {
        null_space_diagonal(&d.J)
    } else {
        null_space_diagonal(&d.J.fixed_rows::<3>(0).into_owned())
    };
    let last = N.saturating_sub(1);
    free.map_or(last, |f| (0..N).max_by(|&a, &b| f[a].total_cmp(&f[b])).unwrap_or(last))
}

/// The diagonal of `I - J^T (J J^T)^-1 J`; `None` if `J J^T` is singular.
fn null_space_diagonal<const M: usize, const N: usize>(
    J: &SMatrix<f64, M, N>,
) -> Option<SVector<f64, N>> {
    let inv = (J * J.transpose()).try_inverse()?;
    Some((SMatrix::<f64, N, N>::identity() - J.transpose() * inv * J).diagonal())
}
