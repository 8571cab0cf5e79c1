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
//! Per tick `k`: the sensors sample the plant at `t_k`; the servo ticks and writes
//! `tau_k`; the plant integrates over `[t_k, t_k+1)` under the command of the previous tick
//! `tau_{k-1}` (one tick of compute delay); then `tau_k` becomes the applied command.
//!
//! Divergence: a position error above `divergence_m`, a non-finite plant state or a latched
//! servo fault stops the run with a note. Its RMS then counts the error at the stop for
//! the rest of the window, so a diverged run never looks better than one that kept going.
//!
//! Task plane: vertical, through the start hand position `p0`, its normal the horizontal
//! direction from the shoulder joint centre (the world origin of the built-in arm) to `p0`;
//! horizontal axis `u = z x n`. A push (`--push`) acts at the end-effector origin along
//! `-n` (horizontally towards the body).
use crate::config::{SimConfig, N};
use crate::models::{with_payload, ModelChoice};
use crate::plant::{Plant, StopParams};
use crate::sensors::{SimActuators, SimSensors};
use crate::tasks::{task, Gains, Task};
use crate::trajectory::{Plane, Vec3};
use hamilton_quat::orientation_error;
use nalgebra::{Matrix3, SVector};
use rbd_dynamics::{crba, kinematics, robots::SARCOS_MASTER_ARM, Data, Model};
use taskspace_control::{Config, ControllerKind, Desired, Quat, TaskController};
use taskspace_servo::{Flags, ServoConfig, ServoLoop, ServoState};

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

/// One run to do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSpec {
    /// Controller 1-8.
    pub controller: u8,
    /// Task 1-8.
    pub task: u8,
    /// Noise seed.
    pub seed: u64,
    /// The controller's model.
    pub model: ModelChoice,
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
pub struct TickRow {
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
    /// Servo state: 0 init, 1 running, 2 degraded, 3 faulted.
    pub state: u8,
    /// Controller status bits (`taskspace_control::Status`).
    pub status: u16,
}

/// The outcome of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunResult {
    /// The run.
    pub spec: RunSpec,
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
    pub log: Vec<TickRow>,
}

/// The built-in arm at its start posture.
#[derive(Clone, Debug)]
pub struct Arm {
    /// The true rigid-body model (no payload).
    pub truth: Model<f64, N>,
    /// Start posture (rad).
    pub q0: SVector<f64, N>,
    /// End-effector position at `q0` (m).
    pub p0: Vec3,
    /// End-effector rotation at `q0`.
    pub R0: Matrix3<f64>,
    /// The task plane.
    pub plane: Plane,
    /// Joint end stops of the plant.
    pub stops: [StopParams; N],
}

/// The built-in arm (`SARCOS_MASTER_ARM`) at the start posture of `cfg`.
pub fn arm(cfg: &SimConfig) -> Result<Arm, String> {
    let mut spec = SARCOS_MASTER_ARM;
    for (j, f) in spec.joints.iter_mut().zip(&cfg.friction) {
        j.viscous = f.viscous;
    }
    let truth = Model::new(&spec).map_err(|e| format!("built-in arm rejected: {e:?}"))?;
    let q0 = SVector::from(cfg.start_posture);
    let mut data = Data::new();
    kinematics::forward_kinematics(&truth, &mut data, &q0);
    let (p0, R0) = (data.oX_ee.trans, data.oX_ee.rot);
    let shoulder = data.oX_i[0].trans;
    let plane = Plane::facing(p0, p0 - shoulder, -truth.gravity);
    let M = *crba::crba(&truth, &mut data, &q0);
    let stops = core::array::from_fn(|i| {
        let k = truth.tau_max[i] / cfg.stop_penetration;
        StopParams {
            q_min: truth.q_min[i],
            q_max: truth.q_max[i],
            stiffness: k,
            damping: 2.0 * cfg.stop_damping_ratio * (k * M[(i, i)]).sqrt(),
        }
    });
    Ok(Arm { truth, q0, p0, R0, plane, stops })
}

fn state_code(s: ServoState) -> u8 {
    match s {
        ServoState::Init => 0,
        ServoState::Running => 1,
        ServoState::Degraded { .. } => 2,
        ServoState::Faulted(_) => 3,
    }
}

/// Runs `spec` with the parameters of `cfg`.
pub fn run(spec: &RunSpec, cfg: &SimConfig, arm: &Arm) -> Result<RunResult, String> {
    let t = task(spec.task, cfg).ok_or_else(|| format!("no task {}", spec.task))?;
    let kind = ControllerKind::from_number(spec.controller)
        .ok_or_else(|| format!("no controller {}", spec.controller))?;
    if t.orientation {
        run_m::<6>(spec, cfg, arm, &t, kind)
    } else {
        run_m::<3>(spec, cfg, arm, &t, kind)
    }
}

fn run_m<const M: usize>(
    spec: &RunSpec,
    cfg: &SimConfig,
    arm: &Arm,
    task: &Task,
    kind: ControllerKind,
) -> Result<RunResult, String> {
    let dt = cfg.servo_dt();
    let ctrl_model = spec.model.build(&arm.truth)?;
    let mut ccfg = match task.gains {
        Gains::High => Config::high(&ctrl_model, &arm.q0),
        Gains::Low => Config::low(&ctrl_model, &arm.q0),
    };
    scale_task_gains(&mut ccfg, cfg.task_gain_scale);
    let law = TaskController::<f64, N, M>::new(kind, ccfg)
        .map_err(|e| format!("controller configuration rejected: {e:?}"))?;
    let servo_cfg = ServoConfig {
        dt,
        velocity_cutoff_hz: cfg.velocity_cutoff_hz,
        tau_max: ctrl_model.tau_max,
        limit_margin: 0.2,
        max_missed: 5,
    };
    let mut servo = ServoLoop::new(ctrl_model, law, servo_cfg);
    let mut sensors = SimSensors::<N>::new(cfg.sensors, spec.seed);
    let mut act = SimActuators::<N>::default();
    let truth = with_payload(&arm.truth, spec.payload_kg);
    let mut plant = Plant::new(truth, cfg.friction, cfg.actuators, cfg.plant_dt(), arm.q0);
    plant.stops = Some(arm.stops);
    let mut applied = plant.actuators.tau;
    let quat_d = Quat::from_rotation_matrix(&arm.R0);
    let plane = arm.plane;
    let push_dir = -plane.normal();

    let ticks_of = |s: f64| libm::round(s * cfg.servo_rate_hz) as i64;
    let settle = ticks_of(cfg.settle_time);
    let (w0, w1) = task.pattern.window();
    let (w0, w1) = (settle + ticks_of(w0), settle + ticks_of(w1));
    let mut total = settle + ticks_of(task.pattern.duration());
    if let Some(m) = spec.max_time {
        total = total.min(settle + ticks_of(m.max(0.0)));
    }
    let w1 = w1.min(total);

    let mut res = RunResult {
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
    };
    let (mut sum_p, mut sum_o, mut count) = (0.0, 0.0, 0usize);
    let mut last_o = 0.0;
    let mut k = 0i64;
    while k < total {
        let t = k as f64 * dt;
        let tp = (k - settle) as f64 * dt;
        let r = plane.to_world(&task.pattern.at(tp));
        let desired = Desired { p: r.p, p_dot: r.v, p_ddot: r.a, ..Desired::hold(r.p, quat_d) };

        let (p, R) = plant.ee_pose();
        let quat = Quat::from_rotation_matrix(&R);
        let e_p = (r.p - p).norm();
        let e_o = orientation_error(&quat, &quat_d.same_hemisphere(&quat)).norm();
        if k >= settle {
            res.peak_position = res.peak_position.max(e_p);
        }
        if (w0..w1).contains(&k) {
            sum_p += e_p * e_p;
            sum_o += e_o * e_o;
            count += 1;
            if spec.record.path {
                res.path_desired.push(tuple(plane.coords(&r.p)));
                res.path_actual.push(tuple(plane.coords(&p)));
            }
        }
        if spec.record.trace {
            res.trace.push((tp, r.p, p));
        }

        let t_us = (k as u64).saturating_mul(libm::round(dt * 1e6) as u64);
        let q_true: [f64; N] = plant.q.into();
        sensors.sample(&q_true, &plant.actuators.tau, t_us);
        let report = servo.tick(&mut sensors, &mut act, &desired);
        for (n, (f, _)) in res.flag_ticks.iter_mut().zip(Flags::NAMED) {
            *n += u32::from(report.flags.intersects(f));
        }
        if spec.record.log {
            let f = sensors.frame();
            res.log.push(TickRow {
                t,
                p_d: r.p.into(),
                p: p.into(),
                e_p,
                e_o,
                q: q_true,
                q_meas: f.q,
                qd_est: servo.velocity().into(),
                tau_cmd: act.command,
                tau_act: plant.actuators.tau,
                tau_meas: f.tau_measured,
                state: state_code(report.state),
                status: report.law.map_or(0, |s| s.bits()),
            });
        }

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
        if let Some(why) = why {
            res.diverged = Some(format!("diverged at t = {tp:.3} s: {why}"));
            let fill_p = if e_p.is_finite() { e_p.max(cfg.divergence_m) } else { cfg.divergence_m };
            let fill_o = if e_o.is_finite() { e_o.max(last_o) } else { 1.0 };
            let rest = (w1 - k.max(w0)).max(0) as usize;
            let already = (w0..w1).contains(&k);
            // The sample of this tick is already counted when inside the window.
            let rest = if already { rest.saturating_sub(1) } else { rest };
            sum_p += fill_p * fill_p * rest as f64;
            sum_o += fill_o * fill_o * rest as f64;
            count += rest;
            break;
        }
        last_o = e_o;

        let pushing = spec.push.is_some_and(|ps| tp >= ps.start && tp < ps.start + ps.duration);
        plant.f_ext = match (pushing, spec.push) {
            (true, Some(ps)) => push_dir * ps.force,
            _ => Vec3::zeros(),
        };
        for _ in 0..cfg.substeps.max(1) {
            plant.step(&applied);
        }
        applied = act.command;
        k += 1;
    }
    let n = count.max(1) as f64;
    res.rms_position = (sum_p / n).sqrt();
    res.rms_orientation = task.orientation.then(|| (sum_o / n).sqrt());
    Ok(res)
}

/// Scales the task gains by `s`: stiffnesses (`K_p`, `K_o`; the velocity-based gains, which
/// are rates) by `s`, dampings (`K_d`, `K_w_o`) by `sqrt s`, so the damping ratio of the
/// task error dynamics stays as set and its natural frequency moves by `sqrt s`.
fn scale_task_gains(c: &mut Config<f64, N>, s: f64) {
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
pub fn log_csv(log: &[TickRow]) -> String {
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
