//! Writes `firmware/src/frames.rs`: the firmware's test vector, recorded on the host.
//!
//! 1. A `taskspace-sim` run (controller 6, task 7: figure 8 with orientation held, seed 1,
//!    the true model, sensor noise and quantisation on) logs every servo tick; the measured
//!    joint positions of [`FRAMES`] consecutive ticks from [`FIRST_TICK`] on (the arm in
//!    motion) become the sensor frames, and the desired task state of those
//!    ticks (figure-8 point, its velocity and acceleration, the start orientation) the
//!    references.
//! 2. The built-in arm, validated and converted here (`Model::<f32, 7>::new(&SARCOS_MASTER_ARM)`),
//!    becomes a `static` of the image: the firmware needs no `f64` validation code.
//! 3. The host runs the same frames through the firmware's servo loop in `f32`: that model,
//!    `Config::high` at the start posture,
//!    every controller 1-8 at `M = 3` and `M = 6`, each in a fresh `ServoLoop` engaged on the
//!    first frame. Their torques are what the firmware must reproduce, bit for bit.
//!
//! `cargo run -p taskspace-tests --bin gen-firmware-frames` rewrites the file (`--check`: exit 1 if
//! it is stale instead); the unit test below fails while the committed file is stale, e.g.
//! after a change to the simulator or the controllers.
use nalgebra::SVector;
use rbd_dynamics::{robots::SARCOS_MASTER_ARM, Model};
use spatial_algebra::{Axis, Inertia, Mat3, Transform, Vec3};
use std::fmt::Write as _;
use std::path::PathBuf;
use taskspace_control::{Config, ControllerKind, Desired, Quat, TaskController};
use taskspace_hal::{ActuatorError, Actuators, SensorError, SensorFrame, Sensors};
use taskspace_servo::{ServoConfig, ServoLoop};
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::{SimConfig, BUILTIN_N as N};
use taskspace_sim::runner::run::{run, Record, RunSpec};
use taskspace_sim::runner::tasks::{plane, task};

/// Frames in the image.
const FRAMES: usize = 12;
/// First recorded tick: 1 s settling + 2 s into the 4 s-period figure 8 (its ramp cycle, the
/// arm well in motion) at 500 Hz.
const FIRST_TICK: usize = 1500;
/// The recorded run.
const CONTROLLER: u8 = 6;
const TASK: u8 = 7;
const SEED: u64 = 1;

/// What the generator records.
struct Recording {
    dt: f64,
    cutoff_hz: f64,
    /// The servo's frame checks, as in the simulator.
    limit_margin: f64,
    max_missed: u32,
    q_rest: [f64; N],
    q: Vec<[f64; N]>,
    /// p, p_dot, p_ddot, quaternion `[w, x, y, z]`.
    desired: Vec<[f64; 13]>,
}

fn record() -> Result<Recording, String> {
    let cfg = SimConfig::builtin();
    let arm = Arm::builtin(&cfg)?;
    let spec = RunSpec {
        controller: CONTROLLER,
        task: TASK,
        seed: SEED,
        model: arm.truth,
        payload_kg: 0.0,
        push: None,
        record: Record { log: true, ..Record::default() },
        // Pattern time up to the last recorded tick, and a little more.
        max_time: Some((FIRST_TICK + FRAMES) as f64 * cfg.servo_dt()),
    };
    let res = run(&spec, &cfg, &arm)?;
    if res.log.len() < FIRST_TICK + FRAMES {
        return Err(format!("the recorded run stopped early: {:?}", res.diverged));
    }
    let t = task(TASK, &cfg).ok_or("no task 7")?;
    let dt = cfg.servo_dt();
    let quat = Quat::from_rotation_matrix(&arm.oR_ee0);
    let plane = plane(&arm);
    let mut rec = Recording {
        dt,
        cutoff_hz: cfg.velocity_cutoff_hz,
        limit_margin: cfg.limit_margin,
        max_missed: cfg.max_missed,
        q_rest: cfg.start_posture,
        q: Vec::new(),
        desired: Vec::new(),
    };
    for row in &res.log[FIRST_TICK..FIRST_TICK + FRAMES] {
        // The simulator's pattern time: the run time less the settling time.
        let r = plane.to_world(&t.pattern.at(row.t - cfg.settle_time));
        let mut d = [0.0; 13];
        for i in 0..3 {
            (d[i], d[3 + i], d[6 + i]) = (r.p[i], r.v[i], r.a[i]);
        }
        d[9..].copy_from_slice(&quat.to_array());
        rec.q.push(row.q_meas);
        rec.desired.push(d);
    }
    Ok(rec)
}

/// The frames as the firmware's sensor bus delivers them.
struct Replay<'a> {
    q: &'a [[f32; N]],
    next: usize,
}

impl Sensors<f32, N> for Replay<'_> {
    fn read(&mut self) -> Result<SensorFrame<f32, N>, SensorError> {
        let q = *self.q.get(self.next).ok_or(SensorError::NotReady)?;
        self.next += 1;
        Ok(SensorFrame {
            q,
            sequence: self.next as u32,
            valid: [true; N],
            ..SensorFrame::default()
        })
    }
}

/// The last command.
struct Capture([f32; N]);

impl Actuators<f32, N> for Capture {
    fn write(&mut self, tau: &[f32; N]) -> Result<(), ActuatorError> {
        self.0 = *tau;
        Ok(())
    }
}

fn f32s<const K: usize>(a: &[f64; K]) -> [f32; K] {
    a.map(|x| x as f32)
}

fn desired(d: &[f32; 13]) -> Desired<f32> {
    let v = |i: usize| nalgebra::Vector3::new(d[i], d[i + 1], d[i + 2]);
    let quat = Quat::new(d[9], d[10], d[11], d[12]);
    Desired { p: v(0), p_dot: v(3), p_ddot: v(6), ..Desired::hold(v(0), quat) }
}

/// The host's `f32` torques of every frame for controller `kind` at task dimension `M`.
fn torques<const M: usize>(rec: &Recording, kind: ControllerKind) -> Result<Vec<[f32; N]>, String> {
    let model = Model::<f32, N>::new(&SARCOS_MASTER_ARM).map_err(|e| format!("{e:?}"))?;
    let q_rest = SVector::from(f32s(&rec.q_rest));
    let law = TaskController::<f32, N, M>::new(kind, Config::high(&model, &q_rest))
        .map_err(|e| format!("{e:?}"))?;
    let config = ServoConfig {
        dt: rec.dt as f32,
        velocity_cutoff_hz: rec.cutoff_hz as f32,
        tau_max: model.tau_max,
        limit_margin: rec.limit_margin as f32,
        max_missed: rec.max_missed,
    };
    let mut servo = ServoLoop::new(model, law, config);
    let q: Vec<[f32; N]> = rec.q.iter().map(f32s).collect();
    let mut sensors = Replay { q: &q, next: 0 };
    let mut act = Capture([0.0; N]);
    let mut out = Vec::new();
    for d in &rec.desired {
        let report = servo.tick(&mut sensors, &mut act, &desired(&f32s(d)));
        if report.law.is_none_or(|s| s.is_safe_torque()) {
            return Err(format!(
                "controller {} M = {M}: no healthy tick ({report:?})",
                kind.number()
            ));
        }
        out.push(act.0);
    }
    Ok(out)
}

fn array<const K: usize>(a: &[f32; K]) -> String {
    let items: Vec<String> = a.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

fn vec3(v: &Vec3<f32>) -> String {
    format!("Matrix::from_array_storage(ArrayStorage([{}]))", array(&[v.x, v.y, v.z]))
}

fn svec(v: &SVector<f32, N>) -> String {
    let a: [f32; N] = (*v).into();
    format!("Matrix::from_array_storage(ArrayStorage([{}]))", array(&a))
}

/// Column-major, as `ArrayStorage` stores it.
fn mat3(m: &Mat3<f32>) -> String {
    let cols: Vec<String> = (0..3).map(|c| array(&[m[(0, c)], m[(1, c)], m[(2, c)]])).collect();
    format!("Matrix::from_array_storage(ArrayStorage([{}]))", cols.join(", "))
}

fn transform(x: &Transform<f32>) -> String {
    format!("Transform {{ rot: {}, trans: {} }}", mat3(&x.rot), vec3(&x.trans))
}

fn inertia(i: &Inertia<f32>) -> String {
    format!("Inertia {{ m: {:?}, h: {}, I: {} }}", i.m, vec3(&i.h), mat3(&i.I))
}

/// `model` as a Rust expression.
fn model_literal(model: &Model<f32, N>) -> String {
    let mut s = String::from("Model {\n    joints: [\n");
    for j in &model.joints {
        let axis = match j.axis {
            Axis::X => "Axis::X".to_string(),
            Axis::Y => "Axis::Y".to_string(),
            Axis::Z => "Axis::Z".to_string(),
            Axis::General(v) => format!("Axis::General({})", vec3(&v)),
        };
        let _ = writeln!(
            s,
            "        Joint {{\n            kind: JointType::{:?},\n            axis: {axis},\n            \
             parent: {:?},\n            placement: {},\n        }},",
            j.kind,
            j.parent,
            transform(&j.placement)
        );
    }
    s.push_str("    ],\n    inertias: [\n");
    for i in &model.inertias {
        let _ = writeln!(s, "        {},", inertia(i));
    }
    s.push_str("    ],\n");
    for (name, v) in [
        ("viscous", &model.viscous),
        ("q_min", &model.q_min),
        ("q_max", &model.q_max),
        ("qd_max", &model.qd_max),
        ("tau_max", &model.tau_max),
    ] {
        let _ = writeln!(s, "    {name}: {},", svec(v));
    }
    let _ = writeln!(s, "    gravity: {},", vec3(&model.gravity));
    let _ = writeln!(s, "    ee_parent: {},", model.ee_parent);
    let _ = writeln!(s, "    ee_placement: {},", transform(&model.ee_placement));
    s.push('}');
    s
}

/// The imports of `frames.rs`.
const USES: &str = "use nalgebra::{ArrayStorage, Matrix};\nuse rbd_dynamics::{Joint, Model};\n\
                    use spatial_algebra::{Axis, Inertia, JointType, Transform};";

/// The text of `frames.rs` for a recording.
fn generate(rec: &Recording) -> Result<String, String> {
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(
        w,
        "//! Recorded sensor frames and the host's `f32` torques for them: the firmware's test vector.
//!
//! GENERATED by `cargo run -p taskspace-tests --bin gen-firmware-frames` (see that file for how);
//! do not edit. Source: a `taskspace-sim` run of controller {CONTROLLER} on task {TASK}, seed {SEED},
//! true model, ticks {FIRST_TICK}..{} (500 Hz). Torques: `[controller 1-8][frame][joint]` (N m),
//! the host's `ServoLoop<f32, 7, TaskController<f32, 7, M>>` on these frames.
#![allow(clippy::excessive_precision, clippy::approx_constant, clippy::unreadable_literal)]
{USES}

/// Frames in the recording.
pub const FRAMES: usize = {FRAMES};
/// Servo period (s).
pub const DT: f32 = {:?};
/// Cut-off of the servo's velocity low-pass (Hz).
pub const VELOCITY_CUTOFF_HZ: f32 = {:?};
/// Position margin past the joint limits before a frame is rejected (rad).
pub const LIMIT_MARGIN: f32 = {:?};
/// Bad frames tolerated in a row.
pub const MAX_MISSED: u32 = {};
/// Null-space rest posture = start posture (rad).
pub const Q_REST: [f32; 7] = {};",
        FIRST_TICK + FRAMES,
        rec.dt as f32,
        rec.cutoff_hz as f32,
        rec.limit_margin as f32,
        rec.max_missed,
        array(&f32s(&rec.q_rest)),
    );
    let model = Model::<f32, N>::new(&SARCOS_MASTER_ARM).map_err(|e| format!("{e:?}"))?;
    let _ = writeln!(
        w,
        "\n/// The built-in arm (`SARCOS_MASTER_ARM`), validated and converted to `f32` on the host."
    );
    let _ = writeln!(w, "pub static MODEL: Model<f32, 7> = {};", model_literal(&model));
    let _ = writeln!(w, "\n/// Measured joint positions (rad), one sensor frame per tick.");
    let _ = writeln!(w, "pub static Q: [[f32; 7]; FRAMES] = [");
    for q in &rec.q {
        let _ = writeln!(w, "    {},", array(&f32s(q)));
    }
    let _ = writeln!(w, "];");
    let _ = writeln!(
        w,
        "\n/// Desired task state per tick: `p`, `p_dot`, `p_ddot` (m, m/s, m/s^2), quaternion \
         `[w, x, y, z]`\n/// (held, zero angular velocity and acceleration)."
    );
    let _ = writeln!(w, "pub static DESIRED: [[f32; 13]; FRAMES] = [");
    for d in &rec.desired {
        let _ = writeln!(w, "    {},", array(&f32s(d)));
    }
    let _ = writeln!(w, "];");
    for m in [3, 6] {
        let _ = writeln!(w, "\n/// Host torques at M = {m}.");
        let _ = writeln!(w, "pub static TAU_M{m}: [[[f32; 7]; FRAMES]; 8] = [");
        for kind in ControllerKind::ALL {
            let taus = if m == 3 { torques::<3>(rec, kind)? } else { torques::<6>(rec, kind)? };
            let _ = writeln!(w, "    // controller {}", kind.number());
            let _ = writeln!(w, "    [");
            for t in &taus {
                let _ = writeln!(w, "        {},", array(t));
            }
            let _ = writeln!(w, "    ],");
        }
        let _ = writeln!(w, "];");
    }
    Ok(s)
}

fn target() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../firmware/src/frames.rs")
}

fn main() -> std::process::ExitCode {
    let check = std::env::args().any(|a| a == "--check");
    let path = target();
    let result = record().and_then(|rec| generate(&rec)).and_then(|text| {
        let old = std::fs::read_to_string(&path).unwrap_or_default();
        if check {
            return if old == text { Ok("up to date") } else { Err("stale".to_string()) };
        }
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok("written")
    });
    match result {
        Ok(what) => {
            println!("{}: {what}", path.display());
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("gen-firmware-frames: {}: {e}", path.display());
            std::process::ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
    use super::*;

    #[test]
    fn frames_are_current_and_meaningful() {
        let rec = record().unwrap();
        assert_eq!((rec.q.len(), rec.desired.len()), (FRAMES, FRAMES));
        // The arm moves over the frames, and two controllers give different torques.
        let (first, last) = (rec.q[0], rec.q[FRAMES - 1]);
        assert!((0..N).any(|i| first[i] != last[i]));
        let t4 = torques::<6>(&rec, ControllerKind::C4).unwrap();
        let t5 = torques::<6>(&rec, ControllerKind::C5).unwrap();
        assert_ne!(t4, t5);
        let text = generate(&rec).unwrap();
        let committed = std::fs::read_to_string(target()).unwrap();
        assert!(
            text == committed,
            "firmware/src/frames.rs is stale: run `cargo run -p taskspace-tests --bin gen-firmware-frames`"
        );
    }
}
