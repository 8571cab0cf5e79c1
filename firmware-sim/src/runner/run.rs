//! One run of the benchmark: the emulated arm, the servo loop with one controller, one task.
//!
//! Timeline (servo ticks of `dt = 1 / servo_rate`):
//! 1. The plant starts at rest at the start posture `q0`, its actuators holding it against
//!    gravity. The controller is engaged on the first frame and holds the start point (the
//!    end effector's position and orientation at `q0`) for `settle_time`.
//! 2. The pattern runs in the task plane; its time `tp = t - settle_time`.
//! 3. RMS errors are taken over the pattern's window (figure 8: the cycles after the ramp
//!    cycle; star: all 16 strokes) from the *true* end-effector pose of the plant:
//!    `|p_d - p|` (m) and, for tasks 7-8, `|e_o|` (SPEC eq. 37).
//!
//! Each tick is one tick of the rig ([`crate::rig`]): errors are measured on the plant
//! before the sensors sample, the servo ticks, the plant steps under the previous command.
//!
//! Divergence: a position error above `divergence_m`, a non-finite plant state or a latched
//! servo fault stops the run with a note. Its RMS then counts the error at the stop for
//! the rest of the window, so a diverged run never looks better than one that kept going.
//!
//! Task plane: [`crate::runner::tasks::plane`]; horizontal axis `u = up x n`. A push (`--push`) acts at the end-effector origin along
//! `-n` (horizontally towards the body).
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use crate::emulator::perturb::with_payload;
use crate::rig::{Flow, Hook, Rig};
use crate::runner::tasks::{plane, task, Gains, Task};
use crate::runner::trajectory::{Plane, Vec3};
use hamilton_quat::orientation_error;
use nalgebra::SVector;
use rbd_dynamics::Model;
use taskspace_control::margin::accepted_margin;
use taskspace_control::{
    check, derive, Config, ControllerKind, Desired, JointLimits, NullObjective, Quat,
    TaskController,
};
use taskspace_servo::{Flags, ServoState, TickReport};

/// A scripted push at the end effector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Push {
    /// Force magnitude (N), along `-n` of the task plane.
    pub force: f64,
    /// Start, pattern time (s).
    pub start: f64,
    /// Duration (s).
    pub duration: f64,
}

/// What a run records besides its RMS errors.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Record {
    /// One [`TickRow`] per tick.
    pub log: bool,
    /// Desired and actual paths in plane coordinates over the window.
    pub path: bool,
    /// `(tp, p)` of every tick (for the compliance measures).
    pub trace: bool,
}

/// One run to do on an `N`-joint arm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSpec<const N: usize> {
    /// Controller 1-8.
    pub controller: u8,
    /// Task 1-8.
    pub task: u8,
    /// Noise seed.
    pub seed: u64,
    /// The controller's model.
    pub model: Model<f64, N>,
    /// Payload at the end effector (kg), unknown to the controller.
    pub payload_kg: f64,
    /// Optional push.
    pub push: Option<Push>,
    /// What to record.
    pub record: Record,
    /// Stop after this much pattern time (s), e.g. for a preview; `None`: the whole pattern.
    pub max_time: Option<f64>,
}

/// Everything logged at one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickRow<const N: usize> {
    /// Time since the start of the run (s).
    pub t: f64,
    /// Desired end-effector position (m).
    pub p_d: [f64; 3],
    /// True end-effector position (m).
    pub p: [f64; 3],
    /// Position error norm (m).
    pub e_p: f64,
    /// Orientation error norm `|e_o|`.
    pub e_o: f64,
    /// True joint positions (rad).
    pub q: [f64; N],
    /// Measured joint positions (rad).
    pub q_meas: [f64; N],
    /// Estimated joint velocities (rad/s).
    pub qd_est: [f64; N],
    /// Torque command written this tick (N m).
    pub tau_cmd: [f64; N],
    /// Actuator output torque (N m).
    pub tau_act: [f64; N],
    /// Load-cell reading (N m).
    pub tau_meas: [f64; N],
    /// Servo state ([`ServoState::code`]): 0 init, 1 running, 2 degraded, 3 faulted, 4 watchdog
    /// hold.
    pub state: u8,
    /// Controller status bits (`taskspace_control::Status`).
    pub status: u16,
}

/// The outcome of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunResult<const N: usize> {
    /// The run.
    pub spec: RunSpec<N>,
    /// RMS position error over the window (m).
    pub rms_position: f64,
    /// RMS orientation error `|e_o|` over the window (tasks 7-8).
    pub rms_orientation: Option<f64>,
    /// Largest position error while the pattern runs (m).
    pub peak_position: f64,
    /// Why the run was stopped early, if it was.
    pub diverged: Option<String>,
    /// Ticks on which each servo flag of `taskspace_servo::Flags::NAMED` was raised.
    pub flag_ticks: [u32; Flags::NAMED.len()],
    /// The task plane.
    pub plane: Plane,
    /// Desired path over the window, plane coordinates (m).
    pub path_desired: Vec<(f64, f64)>,
    /// Actual path over the window, plane coordinates (m).
    pub path_actual: Vec<(f64, f64)>,
    /// `(tp, p_d, p)` per tick.
    pub trace: Vec<(f64, Vec3, Vec3)>,
    /// Per-tick log.
    pub log: Vec<TickRow<N>>,
}

/// Runs `spec` on `arm` with the parameters of `cfg`.
pub fn run<const N: usize>(
    spec: &RunSpec<N>,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
) -> Result<RunResult<N>, String> {
    let t = task(spec.task, cfg).ok_or_else(|| format!("no task {}", spec.task))?;
    let kind = ControllerKind::from_number(spec.controller)
        .ok_or_else(|| format!("no controller {}", spec.controller))?;
    if t.orientation {
        run_m::<N, 6>(spec, cfg, arm, &t, kind)
    } else {
        run_m::<N, 3>(spec, cfg, arm, &t, kind)
    }
}

/// The benchmark's hook: reference from the pattern, errors, records, divergence, push.
struct Bench<'a, const N: usize> {
    spec: &'a RunSpec<N>,
    cfg: &'a SimConfig<N>,
    task: &'a Task,
    plane: Plane,
    quat_d: Quat<f64>,
    /// Ticks of the settling, first and last (exclusive) tick of the window.
    settle: i64,
    window: (i64, i64),
    /// This tick's reference position and errors, measured before the sensors sample.
    p_d: Vec3,
    p: Vec3,
    e_p: f64,
    e_o: f64,
    last_o: f64,
    sum_p: f64,
    sum_o: f64,
    count: usize,
    res: RunResult<N>,
}

impl<const N: usize> Bench<'_, N> {
    fn tp(&self, k: u64) -> f64 {
        (k as i64 - self.settle) as f64 * self.cfg.servo_dt()
    }
}

impl<const N: usize, const M: usize> Hook<N, TaskController<f64, N, M>> for Bench<'_, N> {
    fn reference(
        &mut self,
        k: u64,
        rig: &mut Rig<N, TaskController<f64, N, M>>,
    ) -> Result<Desired<f64>, String> {
        let tp = self.tp(k);
        let r = self.plane.to_world(&self.task.pattern.at(tp));
        let desired =
            Desired { p: r.p, p_dot: r.v, p_ddot: r.a, ..Desired::hold(r.p, self.quat_d) };
        let (p, R) = rig.plant.ee_pose();
        let quat = Quat::from_rotation_matrix(&R);
        let e_p = (r.p - p).norm();
        let e_o = orientation_error(&quat, &self.quat_d.same_hemisphere(&quat)).norm();
        let k = k as i64;
        if k >= self.settle {
            self.res.peak_position = self.res.peak_position.max(e_p);
        }
        if (self.window.0..self.window.1).contains(&k) {
            self.sum_p += e_p * e_p;
            self.sum_o += e_o * e_o;
            self.count += 1;
            if self.spec.record.path {
                self.res.path_desired.push(tuple(self.plane.coords(&r.p)));
                self.res.path_actual.push(tuple(self.plane.coords(&p)));
            }
        }
        if self.spec.record.trace {
            self.res.trace.push((tp, r.p, p));
        }
        (self.p_d, self.p, self.e_p, self.e_o) = (r.p, p, e_p, e_o);
        Ok(desired)
    }

    fn observe(
        &mut self,
        k: u64,
        rig: &Rig<N, TaskController<f64, N, M>>,
        report: &TickReport<taskspace_control::Status, N>,
    ) -> Result<Flow, String> {
        for (n, (f, _)) in self.res.flag_ticks.iter_mut().zip(Flags::NAMED) {
            *n += u32::from(report.flags.intersects(f));
        }
        let (e_p, e_o) = (self.e_p, self.e_o);
        let plant = &rig.plant;
        if self.spec.record.log {
            let f = rig.sensors.frame();
            self.res.log.push(TickRow {
                t: k as f64 * self.cfg.servo_dt(),
                p_d: self.p_d.into(),
                p: self.p.into(),
                e_p,
                e_o,
                q: plant.q.into(),
                q_meas: f.q,
                qd_est: rig.servo.velocity().into(),
                tau_cmd: rig.actuators.command,
                tau_act: plant.actuators.tau,
                tau_meas: f.tau_measured,
                state: report.state.code(),
                status: report.law.map_or(0, |s| s.bits()),
            });
        }
        let cfg = self.cfg;
        let why =
            if !e_p.is_finite() || !plant.q.iter().chain(plant.qd.iter()).all(|x| x.is_finite()) {
                Some("non-finite plant state".to_string())
            } else if e_p > cfg.divergence_m {
                Some(format!("position error {e_p:.3} m > {} m", cfg.divergence_m))
            } else if let ServoState::Faulted(f) = report.state {
                Some(format!("servo fault {f:?}"))
            } else {
                None
            };
        let Some(why) = why else {
            self.last_o = e_o;
            return Ok(Flow::Continue);
        };
        let tp = self.tp(k);
        self.res.diverged = Some(format!("diverged at t = {tp:.3} s: {why}"));
        let fill_p = if e_p.is_finite() { e_p.max(cfg.divergence_m) } else { cfg.divergence_m };
        let fill_o = if e_o.is_finite() { e_o.max(self.last_o) } else { 1.0 };
        let (k, (w0, w1)) = (k as i64, self.window);
        let rest = (w1 - k.max(w0)).max(0) as usize;
        // The sample of this tick is already counted when inside the window.
        let rest = if (w0..w1).contains(&k) { rest.saturating_sub(1) } else { rest };
        self.sum_p += fill_p * fill_p * rest as f64;
        self.sum_o += fill_o * fill_o * rest as f64;
        self.count += rest;
        Ok(Flow::Stop)
    }

    fn force(&mut self, k: u64) -> Vec3 {
        let tp = self.tp(k);
        match self.spec.push {
            Some(ps) if tp >= ps.start && tp < ps.start + ps.duration => {
                -self.plane.normal() * ps.force
            }
            _ => Vec3::zeros(),
        }
    }
}

/// Controller `kind`'s configuration for the model at the start posture `q0` and the rig's
/// loop ([`SimConfig::loop_timing`]): the derived gains, refused with the setup check's
/// message where a loop of `kind` is outside the stability margin (unless
/// [`SimConfig::refuse_outside_margin`] is off). Every experiment builds its controllers
/// with this.
pub fn controller_config<const N: usize>(
    model: &Model<f64, N>,
    q0: &SVector<f64, N>,
    gains: Gains,
    cfg: &SimConfig<N>,
    kind: ControllerKind,
) -> Result<Config<f64, N>, String> {
    let timing = cfg.loop_timing();
    let ccfg = match gains {
        Gains::High => Config::high(model, q0, &timing),
        Gains::Low => Config::low(model, q0, &timing),
    };
    if cfg.refuse_outside_margin {
        check(&ccfg, model, q0, &timing, kind)
            .map_err(|e| format!("controller setup refused: {e}"))?;
    }
    Ok(ccfg)
}

/// Two lines for a person: the derived gains with their factors, and the margins the setup
/// check found for controller `kind` (`sim` prints them, so that a user sees why an arm is
/// slow or refused).
pub fn describe_gains<const N: usize>(
    model: &Model<f64, N>,
    q0: &SVector<f64, N>,
    cfg: &SimConfig<N>,
    kind: ControllerKind,
) -> [String; 2] {
    let timing = cfg.loop_timing();
    let d = derive(model, q0, &timing);
    let deg = |x: Option<f64>| x.map_or("-".into(), |r| format!("{:.1} deg", r.to_degrees()));
    let list =
        |v: &SVector<f64, N>| v.iter().map(|x| format!("{x:.3}")).collect::<Vec<_>>().join(", ");
    let factor = |f: Option<f64>| f.map_or("none holds".into(), |s| format!("{s:.3}"));
    let sag = d.osc_sag.sag.map_or("no equilibrium".into(), |s| {
        format!("sag {s:.3} rad at joint {}", d.osc_sag.joint + 1)
    });
    let gains = format!(
        "gains: K_qd = [{}] N m s/rad (D x {}, fastest joint mode {:.2}, margin {}); \
         velocity reference's null-space rate alpha_v = {:.2} /s (x {}, margin {}); \
         null-space inertia: controller 5 d = {:.4} kg m^2 (margin {}), controller 7 \
         D_n = [{}] (x {}, margin {}), controller 6 D_n = [{}] (x {}, margin {}, {sag})",
        list(&d.joint.kqd),
        factor(d.joint_fit.scale),
        d.joint_fit.mu,
        deg(d.joint_fit.margin),
        d.velocity_alpha,
        factor(d.velocity_fit.scale),
        deg(d.velocity_fit.margin),
        d.kinematic_inertia,
        deg(d.kinematic_fit.margin),
        list(&d.decoupled_inertia),
        factor(d.decoupled_fit.scale),
        deg(d.decoupled_fit.margin),
        list(&d.osc_inertia),
        factor(d.osc_fit.scale),
        deg(d.osc_fit.margin),
    );
    let ccfg = Config::high_from(&d, q0);
    let margin = match check(&ccfg, model, q0, &timing, kind) {
        Ok(m) => match m.least(kind) {
            Some(l) => format!(
                "margin: least {} in the {} (accepted from {}; {:.0} Hz servo, {:.0} Hz torque loops)",
                deg(Some(l.margin)),
                l.name,
                deg(Some(accepted_margin())),
                1.0 / timing.dt,
                timing.actuator_hz
            ),
            None => "margin: no loop".into(),
        },
        Err(e) => format!("margin: setup refuses the configuration: {e}"),
    };
    [gains, margin]
}

fn run_m<const N: usize, const M: usize>(
    spec: &RunSpec<N>,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
    task: &Task,
    kind: ControllerKind,
) -> Result<RunResult<N>, String> {
    let mut ccfg = controller_config(&spec.model, &arm.q0, task.gains, cfg, kind)?;
    scale_task_gains(&mut ccfg, cfg.task_gain_scale);
    let mut law = TaskController::<f64, N, M>::new(kind, ccfg)
        .map_err(|e| format!("controller configuration rejected: {e:?}"))?;
    if cfg.null_objective != NullObjective::Posture {
        // The model's limits with the rule of `JointLimits::from_limits` (the posture's
        // weights); the paper's runs keep the posture alone and never come here.
        let (lo, hi) = (spec.model.q_min(), spec.model.q_max());
        let limits = JointLimits::from_limits(lo, hi, &ccfg.null.kw)
            .map_err(|_| "joint-limit objective: the model's limits are not a valid range")?;
        law.set_null_objective(cfg.null_objective, &limits)
            .map_err(|_| "joint-limit objective rejected".to_string())?;
    }
    let truth = with_payload(&arm.truth, spec.payload_kg);
    let mut rig = Rig::new(cfg, arm, truth, arm.q0, spec.model, law, spec.seed)?;
    let plane = plane(arm);

    let settle = cfg.ticks(cfg.settle_time);
    let (w0, w1) = task.pattern.window();
    let (w0, w1) = (settle + cfg.ticks(w0), settle + cfg.ticks(w1));
    let mut total = settle + cfg.ticks(task.pattern.duration());
    if let Some(m) = spec.max_time {
        total = total.min(settle + cfg.ticks(m.max(0.0)));
    }
    let mut bench = Bench {
        spec,
        cfg,
        task,
        plane,
        quat_d: Quat::from_rotation_matrix(&arm.oR_ee0),
        settle,
        window: (w0, w1.min(total)),
        p_d: Vec3::zeros(),
        p: Vec3::zeros(),
        e_p: 0.0,
        e_o: 0.0,
        last_o: 0.0,
        sum_p: 0.0,
        sum_o: 0.0,
        count: 0,
        res: RunResult {
            spec: *spec,
            rms_position: 0.0,
            rms_orientation: None,
            peak_position: 0.0,
            diverged: None,
            flag_ticks: [0; Flags::NAMED.len()],
            plane,
            path_desired: Vec::new(),
            path_actual: Vec::new(),
            trace: Vec::new(),
            log: Vec::new(),
        },
    };
    rig.run(total.max(0) as u64, &mut bench)?;
    let n = bench.count.max(1) as f64;
    let mut res = bench.res;
    res.rms_position = (bench.sum_p / n).sqrt();
    res.rms_orientation = task.orientation.then(|| (bench.sum_o / n).sqrt());
    Ok(res)
}

/// Scales the task gains by `s`: stiffnesses (`K_p`, `K_o`; the velocity-based gains, which
/// are rates) by `s`, dampings (`K_d`, `K_w_o`) by `sqrt s`, so the damping ratio of the
/// task error dynamics stays as set and its natural frequency moves by `sqrt s`.
fn scale_task_gains<const N: usize>(c: &mut Config<f64, N>, s: f64) {
    if s == 1.0 {
        return;
    }
    let r = s.sqrt();
    c.vel.kp *= s;
    c.vel.ko *= s;
    for g in [&mut c.acc, &mut c.hhs] {
        g.kp *= s;
        g.ko *= s;
        g.kd *= r;
        g.kwo *= r;
    }
}

fn tuple(x: [f64; 2]) -> (f64, f64) {
    (x[0], x[1])
}

/// The per-tick log as CSV: time, desired and true end-effector position, error norms,
/// true and measured joint positions, estimated velocities, commanded, actuator and
/// measured torques, servo state and controller status bits. Floats are printed in
/// Rust's shortest round-trip form, so equal runs give equal bytes.
pub fn log_csv<const N: usize>(log: &[TickRow<N>]) -> String {
    use std::fmt::Write as _;
    let mut s = String::from("t,p_d_x,p_d_y,p_d_z,p_x,p_y,p_z,e_p,e_o");
    for name in ["q", "q_meas", "qd_est", "tau_cmd", "tau_act", "tau_meas"] {
        for j in 1..=N {
            let _ = write!(s, ",{name}{j}");
        }
    }
    s.push_str(",state,status\n");
    for r in log {
        let _ = write!(
            s,
            "{},{},{},{},{},{},{},{},{}",
            r.t, r.p_d[0], r.p_d[1], r.p_d[2], r.p[0], r.p[1], r.p[2], r.e_p, r.e_o
        );
        for v in [&r.q, &r.q_meas, &r.qd_est, &r.tau_cmd, &r.tau_act, &r.tau_meas] {
            for x in v.iter() {
                let _ = write!(s, ",{x}");
            }
        }
        let _ = writeln!(s, ",{},{}", r.state, r.status);
    }
    s
}
