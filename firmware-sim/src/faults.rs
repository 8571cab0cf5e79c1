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
//! - *max error*: the largest `|p_nominal - p|` after the settling, against the undisturbed
//!   pattern (a step or out-of-reach target moves the reference on purpose; what matters is
//!   how far the arm left the task);
//! - *recovery*: from the end of the injection until, for the rest of the run, the servo is
//!   `Running`, the scenario's flag is clear and the error is within the fault-free run's
//!   peak plus 5 mm; `latched` when the fault latches by design (reset needed).
use crate::config::{SimConfig, N};
use crate::experiment::Arm;
use crate::models::with_payload;
use crate::plant::Plant;
use crate::sensors::{SimActuators, SimSensors};
use crate::tasks::{task, Gains, Task};
use crate::trajectory::Vec3;
use spatial_algebra::{Inertia, Mat3};
use std::cell::Cell;
use std::fmt::Write as _;
use std::path::PathBuf;
use taskspace_control::{Config, ControllerKind, Desired, Quat, TaskController};
use taskspace_hal::{Clock, SensorError, SensorFrame, Sensors};
use taskspace_servo::{Flags, ServoConfig, ServoLoop, ServoState};

/// Pattern time of every injection (s).
pub const INJECT_AT: f64 = 1.0;
/// Recovery tolerance above the fault-free run's peak error (m).
pub const RECOVERY_SLACK: f64 = 0.005;

/// What is injected.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Injection {
    /// Nothing (the reference run).
    None,
    /// Joint 3's reading is NaN.
    NanSensor,
    /// Joint 4's reading is 10 rad (far outside 0..150 deg).
    OutOfRange,
    /// The bus repeats one frame (same sequence number and timestamp).
    Frozen,
    /// Reads time out.
    Dropped,
    /// Joint 4's reading stays at its value before the injection (a stuck encoder).
    StuckEncoder,
    /// Each tick starts 1 ms late and computes for 2.5 ms (budget 2 ms).
    Overrun,
    /// A desired acceleration spike (m/s^2) along the plane's horizontal axis.
    Accel(f64),
    /// The target moves out of reach: this far (m) from the shoulder along the arm.
    OutOfReach(f64),
    /// The controller's model gets a negative wrist inertia (`M` not positive definite).
    IndefiniteModel,
    /// The null-space rest posture of joint 7 is moved past its upper limit.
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

/// The scenarios, in report order.
pub fn scenarios() -> Vec<Scenario> {
    let tick = 0.002;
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
            "stuck encoder, joint 4 (300 ms)",
            Injection::StuckEncoder,
            0.3,
            Some(Flags::STUCK),
            STUCK_FRAMES as f64 * tick,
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
    /// Whether any written torque was NaN or infinite.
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

/// A clock read twice per tick: the start (`start`), then `start + compute`.
struct TickClock {
    start: Cell<u64>,
    compute: Cell<u64>,
    reads: Cell<u32>,
}

impl Clock for TickClock {
    fn now_us(&self) -> u64 {
        let n = self.reads.get();
        self.reads.set(n + 1);
        if n == 0 {
            self.start.get()
        } else {
            self.start.get() + self.compute.get()
        }
    }
}

/// The bus between the emulated sensors and the servo, with its faults.
struct Bus<'a> {
    sensors: &'a mut SimSensors<N>,
    error: Option<SensorError>,
    frozen: Option<SensorFrame<f64, N>>,
}

impl Sensors<f64, N> for Bus<'_> {
    fn read(&mut self) -> Result<SensorFrame<f64, N>, SensorError> {
        if let Some(e) = self.error {
            return Err(e);
        }
        match self.frozen {
            Some(f) => Ok(f),
            None => self.sensors.read(),
        }
    }
}

/// Runs one scenario; `baseline_peak` is the fault-free run's peak error (for recovery).
pub fn run(
    sc: &Scenario,
    o: &FaultOptions,
    cfg: &SimConfig,
    arm: &Arm,
    baseline_peak: f64,
) -> Result<Outcome, String> {
    let t = task(o.task, cfg).ok_or_else(|| format!("no task {}", o.task))?;
    let kind = ControllerKind::from_number(o.controller)
        .ok_or_else(|| format!("no controller {}", o.controller))?;
    if t.orientation {
        run_m::<6>(sc, o, cfg, arm, &t, kind, baseline_peak)
    } else {
        run_m::<3>(sc, o, cfg, arm, &t, kind, baseline_peak)
    }
}

/// Per-tick record for the measures.
struct Row {
    tp: f64,
    flags: Flags,
    running: bool,
    e: f64,
}

fn run_m<const M: usize>(
    sc: &Scenario,
    o: &FaultOptions,
    cfg: &SimConfig,
    arm: &Arm,
    task: &Task,
    kind: ControllerKind,
    baseline_peak: f64,
) -> Result<Outcome, String> {
    let dt = cfg.servo_dt();
    let dt_us = libm::round(dt * 1e6) as u64;
    let model = arm.truth;
    let ccfg = match task.gains {
        Gains::High => Config::high(&model, &arm.q0),
        Gains::Low => Config::low(&model, &arm.q0),
    };
    let law = TaskController::<f64, N, M>::new(kind, ccfg)
        .map_err(|e| format!("controller configuration rejected: {e:?}"))?;
    let servo_cfg = ServoConfig {
        dt,
        velocity_cutoff_hz: cfg.velocity_cutoff_hz,
        tau_max: model.tau_max,
        limit_margin: 0.2,
        max_missed: 5,
    };
    let mut servo = ServoLoop::new(model, law, servo_cfg);
    let mut faults = *servo.faults();
    // The stuck-encoder check is sound when the noise dithers the last count.
    let dithered = cfg.sensors.position_noise > 0.3 * cfg.sensors.resolution;
    faults.stuck_frames = if dithered { STUCK_FRAMES } else { 0 };
    servo.set_faults(faults);
    let mut stuck_reading = None;
    let mut sensors = SimSensors::<N>::new(cfg.sensors, o.seed);
    let mut act = SimActuators::<N>::default();
    let payload = if let Injection::Payload(kg) = sc.injection { kg } else { 0.0 };
    let mut plant = Plant::new(
        with_payload(&arm.truth, payload),
        cfg.friction,
        cfg.actuators,
        cfg.plant_dt(),
        arm.q0,
    );
    plant.stops = Some(arm.stops);
    let mut applied = plant.actuators.tau;
    let quat_d = Quat::from_rotation_matrix(&arm.R0);
    let plane = arm.plane;
    let clock = TickClock { start: Cell::new(0), compute: Cell::new(50), reads: Cell::new(0) };
    let ticks_of = |s: f64| libm::round(s * cfg.servo_rate_hz) as i64;
    let settle = ticks_of(cfg.settle_time);
    let total = settle + ticks_of(o.duration.min(task.pattern.duration()));
    let (k0, k1) = (settle + ticks_of(o.inject_at), settle + ticks_of(o.inject_at + sc.duration));
    let shoulder = model_shoulder(arm);
    let shoulder_to_hand = (arm.p0 - shoulder).normalize();
    let mut rows = Vec::with_capacity(total.max(0) as usize);
    let (mut peak_torque, mut peak_ratio, mut non_finite) = (0.0f64, 0.0f64, false);
    let mut seen = Flags::NONE;
    let mut frozen_frame = None;
    let bad_model = indefinite(servo.model());
    for k in 0..total {
        let tp = (k - settle) as f64 * dt;
        let active = k >= k0 && k < k1.max(k0 + 1);
        let r = plane.to_world(&task.pattern.at(tp));
        let mut desired = Desired { p: r.p, p_dot: r.v, p_ddot: r.a, ..Desired::hold(r.p, quat_d) };
        match sc.injection {
            Injection::Accel(a) if active => desired.p_ddot += plane.u * a,
            Injection::OutOfReach(d) if active => {
                desired = Desired::hold(shoulder + shoulder_to_hand * d, quat_d)
            }
            Injection::IndefiniteModel if k == k0 => servo.set_model(bad_model),
            Injection::JointLimit if k == k0 || k == k1 => {
                let mut c = *servo.law().config();
                c.null.q_rest[6] = if k == k0 { arm.truth.q_max[6] + 0.3 } else { arm.q0[6] };
                servo.law_mut().set_config(c).map_err(|e| format!("{e:?}"))?;
            }
            _ => {}
        }
        let (p, _) = plant.ee_pose();
        let e = (r.p - p).norm();

        let t_us = (k as u64) * dt_us;
        let q_true: [f64; N] = plant.q.into();
        let previous = *sensors.frame();
        sensors.sample(&q_true, &plant.actuators.tau, t_us);
        let (mut error, mut frozen) = (None, None);
        clock.start.set(t_us);
        clock.compute.set(50);
        clock.reads.set(0);
        match sc.injection {
            Injection::NanSensor if active => sensors.frame_mut().q[2] = f64::NAN,
            Injection::OutOfRange if active => sensors.frame_mut().q[3] = 10.0,
            // A frozen bus replays the last frame before the injection, stamp and all.
            Injection::Frozen if active => frozen = Some(*frozen_frame.get_or_insert(previous)),
            Injection::Dropped if active => error = Some(SensorError::Timeout),
            Injection::StuckEncoder if active => {
                sensors.frame_mut().q[3] = *stuck_reading.get_or_insert(previous.q[3])
            }
            Injection::Overrun if active => {
                clock.start.set(t_us + 1000);
                clock.compute.set(2500);
            }
            _ => {}
        }
        let report = {
            let mut bus = Bus { sensors: &mut sensors, error, frozen };
            servo.tick_timed(&mut bus, &mut act, &clock, &desired)
        };
        seen.insert(report.flags);
        for i in 0..N {
            let x = act.command[i];
            non_finite |= !x.is_finite();
            peak_torque = peak_torque.max(x.abs());
            peak_ratio = peak_ratio.max(x.abs() / model.tau_max[i]);
        }
        if k >= settle {
            rows.push(Row {
                tp,
                flags: report.flags,
                running: report.state == ServoState::Running,
                e,
            });
        }

        let pushing = matches!(sc.injection, Injection::Push(_)) && active;
        plant.f_ext = match sc.injection {
            Injection::Push(f) if pushing => -plane.normal() * f,
            _ => Vec3::zeros(),
        };
        for _ in 0..cfg.substeps.max(1) {
            plant.step(&applied);
        }
        applied = act.command;
        if !plant.q.iter().chain(plant.qd.iter()).all(|x| x.is_finite()) {
            return Err(format!("{}: non-finite plant state at t = {tp:.3} s", sc.name));
        }
    }
    let t_inject = o.inject_at;
    let detect_time = sc.expect.and_then(|f| {
        rows.iter()
            .find(|r| r.tp >= t_inject - 1e-9 && r.flags.contains(f))
            .map(|r| r.tp - t_inject)
            .filter(|d| *d <= sc.deadline + 1e-9)
    });
    let max_error = rows.iter().map(|r| r.e).fold(0.0, f64::max);
    let latched = matches!(servo.state(), ServoState::Faulted(_));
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
            Some(i) if i + 1 < rows.len() => Some((rows[i + 1].tp - t_end).max(0.0)),
            Some(_) => None,
        }
    };
    Ok(Outcome {
        scenario: *sc,
        detect_time,
        peak_torque,
        peak_ratio,
        max_error,
        recovery,
        latched,
        non_finite,
        seen,
    })
}

/// World position of the shoulder (joint 1's origin).
fn model_shoulder(arm: &Arm) -> Vec3 {
    let mut data = rbd_dynamics::Data::new();
    rbd_dynamics::kinematics::forward_kinematics(&arm.truth, &mut data, &arm.q0);
    data.oX_i[0].trans
}

/// The model with a negative rotational inertia in the last link: `M(q)` is not positive
/// definite anywhere (its last diagonal entry is negative).
pub fn indefinite(model: &rbd_dynamics::Model<f64, N>) -> rbd_dynamics::Model<f64, N> {
    let mut inertias = model.inertias;
    inertias[N - 1] = Inertia::from_com(0.2, Vec3::zeros(), Mat3::identity() * -0.01);
    model.with_inertias(inertias)
}

/// Runs every scenario (the fault-free one first, for the recovery tolerance).
pub fn run_all(o: &FaultOptions, cfg: &SimConfig, arm: &Arm) -> Result<Vec<Outcome>, String> {
    let all = scenarios();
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

/// Usage of `taskspace-sim faults`.
pub const USAGE: &str = "usage: taskspace-sim faults [--controller N] [--task K] [--seed S] \
[--duration S] [--out DIR]
  --controller N   controller 1-8 (default 5)
  --task K         task 1-8 (default 1)
  --seed S         noise seed (default 1)
  --duration S     pattern time simulated per scenario (default 6 s)
  --out DIR        output directory (default: results/ in the workspace root)";

/// Parses the flags after `faults`.
pub fn parse_args(args: &[String]) -> Result<FaultOptions, String> {
    let mut o = FaultOptions {
        controller: 5,
        task: 1,
        seed: 1,
        duration: 6.0,
        inject_at: INJECT_AT,
        out: crate::cli::default_out(),
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let (flag, inline) = match a.split_once('=') {
            Some((k, v)) => (k, Some(v.to_string())),
            None => (a.as_str(), None),
        };
        if !["--controller", "--task", "--seed", "--duration", "--out"].contains(&flag) {
            return Err(format!("unknown flag `{flag}` for `faults` (see --help)"));
        }
        let v = match inline {
            Some(v) => v,
            None => it.next().cloned().ok_or_else(|| format!("{flag}: missing value"))?,
        };
        let one_to_eight = |v: &str| match v.parse::<u8>() {
            Ok(n) if (1..=8).contains(&n) => Ok(n),
            _ => Err(format!("{flag}: `{v}` is not a number from 1 to 8")),
        };
        match flag {
            "--controller" => o.controller = one_to_eight(&v)?,
            "--task" => o.task = one_to_eight(&v)?,
            "--seed" => {
                o.seed =
                    v.parse().map_err(|_| format!("{flag}: `{v}` is not an unsigned integer"))?
            }
            "--duration" => {
                o.duration = match v.parse::<f64>() {
                    Ok(x) if x.is_finite() && x >= o.inject_at + 0.5 => x,
                    _ => {
                        return Err(format!(
                            "{flag}: `{v}` must be a number >= {}",
                            o.inject_at + 0.5
                        ))
                    }
                }
            }
            _ => o.out = PathBuf::from(v),
        }
    }
    Ok(o)
}

/// `taskspace-sim faults`: runs the scenarios, prints and writes `faults.md`; an error if any
/// scenario failed its requirements (the report is written first).
pub fn main(o: &FaultOptions, cfg: &SimConfig, arm: &Arm) -> Result<(), String> {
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
