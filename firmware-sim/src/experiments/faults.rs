//! Fault injection (`taskspace-sim faults`, `cargo xtask faults`): each fault of the servo loop's
//! fault model (`taskspace_servo::fault`), plus a 1 kg payload and a strong push, injected during
//! a benchmark task; per scenario: detected or not, time to detect, peak torque, largest
//! tracking error, recovery time, any non-finite output. Written to `results/faults.md`.
//!
//! Setup: task 1 (slow figure 8) under controller 5 by default, the controller's model the
//! plant's own (`true`: so that a fault is the injected one only), sensor noise on, the
//! servo ticked with a clock ([`taskspace_servo::ServoLoop::tick_timed`]). Every fault starts at
//! pattern time [`INJECT_AT`] = 1 s (after the 1 s settling; `FaultOptions::inject_at`). Measures:
//! - *detected*: the scenario's flag was raised within its deadline after the injection;
//! - *peak torque*: the largest `|tau_cmd|` written, and its ratio to `tau_max` (<= 1);
//! - *non-finite*: the controller returned a NaN or infinite torque on some tick (seen by
//!   [`Probe`] inside the servo loop, which writes only finite torques) or a written torque
//!   was one;
//! - *max error*: the largest `|p_nominal - p|` after the settling, against the undisturbed
//!   pattern (a step or out-of-reach target moves the reference on purpose; what matters is
//!   how far the arm left the task);
//! - *recovery*: from the end of the injection until, for the rest of the run, the servo is
//!   `Running`, the scenario's flag is clear and the error is within the fault-free run's
//!   peak plus 5 mm; `latched` when the fault latches by design (reset needed).
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use crate::emulator::perturb::with_payload;
use crate::emulator::plant::Plant;
use crate::rig::probe::Probe;
use crate::rig::{Delivery, Flow, Hook, Rig, Timing};
use crate::runner::tasks::{plane, task, Gains, Task};
use crate::runner::trajectory::{Plane, Vec3};
use rbd_dynamics::Model;
use spatial_algebra::{Inertia, Mat3};
use std::fmt::Write as _;
use std::path::PathBuf;
use taskspace_control::{Config, ControllerKind, Desired, Quat, Status, TaskController};
use taskspace_hal::{SensorError, SensorFrame};
use taskspace_servo::{Flags, ServoState, TickReport, Watchdog};

/// Pattern time of every injection (s).
pub const INJECT_AT: f64 = 1.0;
/// Recovery tolerance above the fault-free run's peak error (m).
pub const RECOVERY_SLACK: f64 = 0.005;
/// Compute time of a tick on time (us): well within the budget.
pub const NOMINAL_COMPUTE_US: u64 = 50;

/// What is injected.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Injection {
    /// Nothing (the reference run).
    None,
    /// Joint 3's reading is NaN.
    NanSensor,
    /// Joint 4's reading is 10 rad (far outside its range on the built-in arm, 0..150 deg).
    OutOfRange,
    /// The bus repeats one frame (same sequence number and timestamp).
    Frozen,
    /// Reads time out.
    Dropped,
    /// Reads time out, with the servo's command watchdog ([`OUTAGE_WATCHDOG`]) and
    /// torque-rate limit ([`OUTAGE_TORQUE_RATE`]) on.
    Outage,
    /// Joint 4's reading stays at its value before the injection (a stuck encoder).
    StuckEncoder,
    /// Each tick starts half a period late and computes for 1.25 periods (at 500 Hz: 1 ms
    /// late, 2.5 ms of a 2 ms budget).
    Overrun,
    /// A desired acceleration spike (m/s^2) along the plane's horizontal axis.
    Accel(f64),
    /// The target moves out of reach: this far (m) from the shoulder along the arm.
    OutOfReach(f64),
    /// The controller's model gets a negative wrist inertia (`M` not positive definite).
    IndefiniteModel,
    /// The null-space rest posture of the last joint is moved past its upper limit.
    JointLimit,
    /// A point mass (kg) at the hand, unknown to the controller, from the start.
    Payload(f64),
    /// A push (N) towards the body at the hand.
    Push(f64),
}

/// One scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    /// Short name.
    pub name: &'static str,
    /// What is injected.
    pub injection: Injection,
    /// How long (s) from the injection time.
    pub duration: f64,
    /// The flag that must be raised (`None`: not a fault, nothing required).
    pub expect: Option<Flags>,
    /// Documented detection time (s after the injection starts).
    pub deadline: f64,
    /// Whether the fault latches by design.
    pub latches: bool,
}

/// Identical fresh readings of a joint that the servo rejects as a stuck encoder (0.2 s at
/// 500 Hz; with the emulator's half a count of noise a still joint repeats its reading this
/// often with probability below 1e-17, see `taskspace_servo::fault`).
const STUCK_FRAMES: u32 = 100;

/// The command watchdog of the outage scenario: the link image's (10 ms, 10 good frames).
pub const OUTAGE_WATCHDOG: Watchdog<f64> = Watchdog { time: 0.01, recovery_frames: 10 };
/// The torque-rate limit of the outage scenario (N m/s, every joint): the link image's.
pub const OUTAGE_TORQUE_RATE: f64 = 1000.0;

/// The scenarios, in report order; glitches last whole servo periods of `cfg`.
pub fn scenarios<const N: usize>(cfg: &SimConfig<N>) -> Vec<Scenario> {
    let tick = cfg.servo_dt();
    let s = |name, injection, duration, expect: Option<Flags>, deadline, latches| Scenario {
        name,
        injection,
        duration,
        expect,
        deadline,
        latches,
    };
    vec![
        s("none", Injection::None, 0.0, None, 0.0, false),
        s("NaN sensor (1 tick)", Injection::NanSensor, tick, Some(Flags::NON_FINITE), 0.0, false),
        s(
            "out-of-range (3 ticks)",
            Injection::OutOfRange,
            3.0 * tick,
            Some(Flags::OUT_OF_RANGE),
            0.0,
            false,
        ),
        s("frozen frames (4 ticks)", Injection::Frozen, 4.0 * tick, Some(Flags::STALE), 0.0, false),
        s(
            "dropped frames (3 ticks)",
            Injection::Dropped,
            3.0 * tick,
            Some(Flags::DROPPED),
            0.0,
            false,
        ),
        s("sensor loss (100 ms)", Injection::Dropped, 0.1, Some(Flags::DROPPED), 0.0, true),
        s(
            "sensor loss (100 ms), watchdog and rate limit",
            Injection::Outage,
            0.1,
            Some(Flags::WATCHDOG),
            OUTAGE_WATCHDOG.time,
            false,
        ),
        s(
            "stuck encoder, joint 4 (300 ms)",
            Injection::StuckEncoder,
            0.3,
            Some(Flags::STUCK),
            f64::from(STUCK_FRAMES) * tick,
            true,
        ),
        s(
            "tick overrun (3 ticks)",
            Injection::Overrun,
            3.0 * tick,
            Some(Flags::OVERRUN),
            0.0,
            false,
        ),
        s("persistent overrun (50 ms)", Injection::Overrun, 0.05, Some(Flags::OVERRUN), 0.0, true),
        s(
            "saturation: 300 m/s^2 demand (20 ms)",
            Injection::Accel(300.0),
            0.02,
            Some(Flags::SATURATED),
            0.0,
            false,
        ),
        s(
            "singular: target 1 m from the shoulder (2 s)",
            Injection::OutOfReach(1.0),
            2.0,
            Some(Flags::SINGULAR),
            1.5,
            false,
        ),
        s("indefinite model", Injection::IndefiniteModel, 0.0, Some(Flags::MODEL_FAULT), 0.0, true),
        s(
            "joint-limit approach (2 s)",
            Injection::JointLimit,
            2.0,
            Some(Flags::JOINT_LIMIT),
            1.5,
            false,
        ),
        s("payload 1 kg", Injection::Payload(1.0), 0.0, None, 0.0, false),
        s("push 40 N (0.3 s)", Injection::Push(40.0), 0.3, None, 0.0, false),
    ]
}

/// The outcome of one scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The scenario.
    pub scenario: Scenario,
    /// Time from the injection to the expected flag (s); `None`: not raised in time.
    pub detect_time: Option<f64>,
    /// Largest `|tau_cmd_i|` written (N m).
    pub peak_torque: f64,
    /// Largest `|tau_cmd_i| / tau_max_i`.
    pub peak_ratio: f64,
    /// Largest position error against the undisturbed pattern, after settling (m).
    pub max_error: f64,
    /// Recovery time after the injection ends (s); `None`: not recovered in the run.
    pub recovery: Option<f64>,
    /// Whether the servo ended latched in a fault.
    pub latched: bool,
    /// Whether the controller returned a NaN or infinite torque on some tick (seen by a
    /// [`Probe`] before the servo replaces it) or any written torque was one.
    pub non_finite: bool,
    /// Every flag seen during the run.
    pub seen: Flags,
}

impl Outcome {
    /// Whether the scenario met its requirements: expected flag in time, finite torques
    /// within the limits, and latched exactly when documented.
    pub fn passed(&self) -> bool {
        let detected = self.scenario.expect.is_none() || self.detect_time.is_some();
        detected
            && !self.non_finite
            && self.peak_ratio <= 1.0
            && self.latched == self.scenario.latches
    }
}

/// Options of `taskspace-sim faults`.
#[derive(Clone, Debug, PartialEq)]
pub struct FaultOptions {
    /// Controller 1-8.
    pub controller: u8,
    /// Task 1-8.
    pub task: u8,
    /// Noise seed.
    pub seed: u64,
    /// Pattern time simulated (s), at least `inject_at + 0.5`.
    pub duration: f64,
    /// Pattern time of every injection (s).
    pub inject_at: f64,
    /// Output directory.
    pub out: PathBuf,
}

/// Runs one scenario on `arm`; `baseline_peak` is the fault-free run's peak error (for
/// recovery).
pub fn run<const N: usize>(
    sc: &Scenario,
    o: &FaultOptions,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
    baseline_peak: f64,
) -> Result<Outcome, String> {
    let t = task(o.task, cfg).ok_or_else(|| format!("no task {}", o.task))?;
    let kind = ControllerKind::from_number(o.controller)
        .ok_or_else(|| format!("no controller {}", o.controller))?;
    if t.orientation {
        run_m::<N, 6>(sc, o, cfg, arm, &t, kind, baseline_peak)
    } else {
        run_m::<N, 3>(sc, o, cfg, arm, &t, kind, baseline_peak)
    }
}

/// Per-tick record for the measures.
struct Row {
    tp: f64,
    flags: Flags,
    running: bool,
    e: f64,
}

/// The injecting hook of one scenario.
struct Inject<'a, const N: usize> {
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
    /// The target of the out-of-reach scenario.
    o_far: Vec3,
    frozen: Option<SensorFrame<f64, N>>,
    /// The reading a stuck encoder repeats.
    stuck: Option<f64>,
    /// This tick's error, measured before the sensors sample.
    e: f64,
    rows: Vec<Row>,
    peak_torque: f64,
    peak_ratio: f64,
    non_finite: bool,
    seen: Flags,
}

impl<const N: usize> Inject<'_, N> {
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
                let last = N - 1;
                let mut c = *rig.servo.law().law.config();
                let q_rest =
                    if at == k0 { self.arm.truth.q_max()[last] + 0.3 } else { self.arm.q0[last] };
                if let Some(q) = c.null.q_rest.get_mut(last) {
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

    fn inject(&mut self, k: u64, frame: &mut SensorFrame<f64, N>, delivery: &mut Delivery<N>) {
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
            self.rows.push(Row {
                tp: self.tp(k),
                flags: report.flags,
                running: report.state == ServoState::Running,
                e: self.e,
            });
        }
        Ok(Flow::Continue)
    }

    fn force(&mut self, k: u64) -> Vec3 {
        match self.sc.injection {
            Injection::Push(f) if self.active(k) => -self.plane.normal() * f,
            _ => Vec3::zeros(),
        }
    }

    fn stepped(&mut self, k: u64, plant: &Plant<N>) -> Result<(), String> {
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

fn run_m<const N: usize, const M: usize>(
    sc: &Scenario,
    o: &FaultOptions,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
    task: &Task,
    kind: ControllerKind,
    baseline_peak: f64,
) -> Result<Outcome, String> {
    let model = arm.truth;
    let ccfg = match task.gains {
        Gains::High => Config::high(&model, &arm.q0),
        Gains::Low => Config::low(&model, &arm.q0),
    };
    let law = TaskController::<f64, N, M>::new(kind, ccfg)
        .map_err(|e| format!("controller configuration rejected: {e:?}"))?;
    let payload = if let Injection::Payload(kg) = sc.injection { kg } else { 0.0 };
    let plant = with_payload(&arm.truth, payload);
    let law = Probe::new(law);
    let mut rig = Rig::new(cfg, arm, plant, arm.q0, model, law, o.seed)?.timed(NOMINAL_COMPUTE_US);
    let mut faults = *rig.servo.faults();
    // The stuck-encoder check is sound when the noise dithers the last count.
    let dithered = cfg.sensors.position_noise > 0.3 * cfg.sensors.resolution;
    faults.stuck_frames = if dithered { STUCK_FRAMES } else { 0 };
    if sc.injection == Injection::Outage {
        faults.watchdog = Some(OUTAGE_WATCHDOG);
        faults.torque_rate = Some(nalgebra::SVector::repeat(OUTAGE_TORQUE_RATE));
    }
    rig.servo.set_faults(faults);
    let settle = cfg.ticks(cfg.settle_time);
    let total = settle + cfg.ticks(o.duration.min(task.pattern.duration()));
    let inject = (settle + cfg.ticks(o.inject_at), settle + cfg.ticks(o.inject_at + sc.duration));
    let o_far = match sc.injection {
        Injection::OutOfReach(d) => arm.o_shoulder + (arm.o_p0 - arm.o_shoulder).normalize() * d,
        _ => arm.o_p0,
    };
    let mut hook = Inject {
        sc,
        cfg,
        arm,
        task,
        plane: plane(arm),
        quat_d: Quat::from_rotation_matrix(&arm.oR_ee0),
        settle,
        inject,
        bad_model: indefinite(&model),
        o_far,
        frozen: None,
        stuck: None,
        e: 0.0,
        rows: Vec::with_capacity(total.max(0) as usize),
        peak_torque: 0.0,
        peak_ratio: 0.0,
        non_finite: false,
        seen: Flags::NONE,
    };
    rig.run(total.max(0) as u64, &mut hook)?;
    let rows = hook.rows;
    let t_inject = o.inject_at;
    let detect_time = sc.expect.and_then(|f| {
        rows.iter()
            .find(|r| r.tp >= t_inject - 1e-9 && r.flags.contains(f))
            .map(|r| r.tp - t_inject)
            .filter(|d| *d <= sc.deadline + 1e-9)
    });
    let max_error = rows.iter().map(|r| r.e).fold(0.0, f64::max);
    let latched = matches!(rig.servo.state(), ServoState::Faulted(_));
    let t_end = t_inject + sc.duration;
    let flag = sc.expect.unwrap_or(Flags::NONE);
    let ok =
        |r: &Row| r.running && !r.flags.intersects(flag) && r.e <= baseline_peak + RECOVERY_SLACK;
    // The last tick that is not recovered; recovery is the tick after it.
    let recovery = if latched {
        None
    } else {
        let last_bad = rows.iter().rposition(|r| r.tp >= t_end - 1e-9 && !ok(r));
        match last_bad {
            None => Some(0.0),
            Some(i) => rows.get(i + 1).map(|next| (next.tp - t_end).max(0.0)),
        }
    };
    Ok(Outcome {
        scenario: *sc,
        detect_time,
        peak_torque: hook.peak_torque,
        peak_ratio: hook.peak_ratio,
        max_error,
        recovery,
        latched,
        non_finite: hook.non_finite || rig.servo.law().non_finite,
        seen: hook.seen,
    })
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

/// Runs every scenario on `arm` (the fault-free one first, for the recovery tolerance).
pub fn run_all<const N: usize>(
    o: &FaultOptions,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
) -> Result<Vec<Outcome>, String> {
    let all = scenarios(cfg);
    let base = run(&all[0], o, cfg, arm, f64::INFINITY)?;
    let peak = base.max_error;
    let mut out = vec![Outcome { recovery: Some(0.0), ..base }];
    for sc in &all[1..] {
        out.push(run(sc, o, cfg, arm, peak)?);
    }
    Ok(out)
}

fn flag_names(f: Flags) -> String {
    let names: Vec<&str> =
        Flags::NAMED.iter().filter(|(g, _)| f.contains(*g)).map(|(_, n)| *n).collect();
    if names.is_empty() {
        "-".into()
    } else {
        names.join(", ")
    }
}

/// The report: setup, the scenario table, the definitions.
pub fn markdown(o: &FaultOptions, results: &[Outcome]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Fault injection\n");
    let _ = writeln!(
        s,
        "Controller {}, task {}, seed {}, the plant's own model, {} s of the pattern; every \
         fault starts at pattern time {} s. Generated by `cargo xtask faults`.\n",
        o.controller, o.task, o.seed, o.duration, o.inject_at
    );
    let _ = writeln!(
        s,
        "| scenario | expected flag | detected | time to detect (ms) | deadline (ms) | peak torque (N m) | peak / limit | max error (mm) | recovery (ms) | non-finite | flags seen | pass |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in results {
        let sc = &r.scenario;
        let (expect, detected, dt) = match sc.expect {
            None => ("-".to_string(), "n/a".to_string(), "-".to_string()),
            Some(f) => (
                flag_names(f),
                if r.detect_time.is_some() { "yes" } else { "NO" }.to_string(),
                r.detect_time.map_or("-".into(), |t| format!("{:.0}", t * 1e3)),
            ),
        };
        let recovery = if r.latched {
            "latched (reset)".to_string()
        } else if matches!(sc.injection, Injection::Payload(_)) {
            "n/a (persistent)".to_string()
        } else {
            r.recovery.map_or("not in run".into(), |t| format!("{:.0}", t * 1e3))
        };
        let _ = writeln!(
            s,
            "| {} | {expect} | {detected} | {dt} | {} | {:.1} | {:.3} | {:.1} | {recovery} | {} | {} | {} |",
            sc.name,
            if sc.expect.is_some() { format!("{:.0}", sc.deadline * 1e3) } else { "-".into() },
            r.peak_torque,
            r.peak_ratio,
            r.max_error * 1e3,
            if r.non_finite { "YES" } else { "no" },
            flag_names(r.seen),
            if r.passed() { "yes" } else { "NO" },
        );
    }
    let _ = writeln!(
        s,
        "\nDetection: the expected flag raised within the deadline after the injection (0 ms: \
         the same tick). Peak torque: largest commanded `|tau_i|`; peak / limit: largest \
         `|tau_i| / tau_max_i` (at most 1). Max error: largest distance of the hand from the \
         undisturbed pattern after settling. Recovery: from the end of the injection until, for \
         the rest of the run, the servo runs, the scenario's flag is clear and the error is \
         within the fault-free run's peak + {:.0} mm; `latched`: the documented latched fault \
         (sensor loss beyond `max_missed`, persistent overrun, model fault), which holds \
         (damping, with gravity compensation unless the model failed) for 1 s and then turns \
         the torque off until a reset. The fault model is documented in \
         `crates/servo/src/fault.rs`.",
        RECOVERY_SLACK * 1e3
    );
    s
}

/// `taskspace-sim faults`: runs the scenarios, prints and writes `faults.md`; an error if any
/// scenario failed its requirements (the report is written first).
pub fn main<const N: usize>(
    o: &FaultOptions,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
) -> Result<(), String> {
    let results = run_all(o, cfg, arm)?;
    let md = markdown(o, &results);
    std::fs::create_dir_all(&o.out)
        .map_err(|e| format!("cannot create {}: {e}", o.out.display()))?;
    let p = o.out.join("faults.md");
    std::fs::write(&p, &md).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    println!("{md}");
    println!("wrote {}", p.display());
    let failed: Vec<&str> =
        results.iter().filter(|r| !r.passed()).map(|r| r.scenario.name).collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!("fault scenarios failed: {}", failed.join("; ")))
    }
}
