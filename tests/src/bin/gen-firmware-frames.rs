//! Writes `firmware/src/frames.rs`: the firmware's test vector, recorded on the host.
//!
//! 1. A `taskspace-sim` run (controller 6, task 7: figure 8 with orientation held, seed 1,
//!    the true model, sensor noise and quantisation on) logs every servo tick; the measured
//!    joint positions of [`FRAMES`] consecutive ticks from [`FIRST_TICK`] on (the arm in
//!    motion) become the sensor frames, and the desired task state of those
//!    ticks (figure-8 point, its velocity and acceleration, the start orientation) the
//!    references.
//! 2. The built-in arm, validated and converted here (`Model::<f32, 7>::new(&SARCOS_MASTER_ARM)`),
//!    becomes a `static` of the image, its `f32` parts checked again by `Model::from_parts` in
//!    const evaluation: an invalid model fails to compile, and the firmware needs no `f64` code.
//! 3. The host runs the same frames through the firmware's servo loop in `f32`: that model,
//!    `Config::high` at the start posture, every controller 1-8 at `M = 3` and `M = 6`, each
//!    in a fresh `ServoLoop` engaged on the first frame. Their torques are what the firmware
//!    must reproduce, bit for bit. The configuration becomes a `static` too (`CONFIG`): the
//!    images take their gains from it, as a firmware takes them from flash, instead of
//!    linking the setup code that computes them (2.3 KB on a Cortex-M4F).
//!
//! `cargo run -p taskspace-tests --bin gen-firmware-frames` rewrites the file (`--check`: exit 1 if
//! it is stale instead); the unit test below fails while the committed file is stale, e.g.
//! after a change to the simulator or the controllers.
//!
//! `--robot PATH --ee FRAME --out FILE`: the same for an arm of one's own (a 6- or 7-DOF URDF
//! or JSON model, as `taskspace-sim --robot`: electric drives, the automatic start posture,
//! task 7 placed in its workspace), written to `FILE` (`cargo xtask firmware --robot` writes
//! it under `firmware/target/` and builds the images with it). Built with the arm's generated
//! kinematics and dynamics (`TASKSPACE_FIRMWARE_ROBOT=1`, see `build.rs`; `cargo xtask
//! firmware --robot` generates them first), the host's torques and configuration come through
//! that code as the images run it, after it has matched the generic algorithms on 1,000
//! seeded random states (`f64`, relative error at most 1e-9 in every quantity of the
//! `Dynamics` seam). A bad flag or arm, or generated code that disagrees: one
//! line `error: ...` and exit status 2.
use nalgebra::SVector;
use rbd_dynamics::generated::SarcosMasterArm;
use rbd_dynamics::{robots::SARCOS_MASTER_ARM, Dynamics, Model, ModelSpec};
use spatial_algebra::{Axis, Inertia, Mat3, Transform, Vec3};
use std::fmt::Write as _;
use std::path::PathBuf;
use taskspace_control::config::{AccelGains, Derivatives};
use taskspace_control::{Config, ControllerKind, Desired, LoopTiming, Quat, TaskController};
use taskspace_hal::{ActuatorError, Actuators, SensorError, SensorFrame, Sensors};
use taskspace_servo::{ServoConfig, ServoLoop};
use taskspace_sim::arm::file::{load_robot, tag};
use taskspace_sim::arm::ready::ready;
use taskspace_sim::arm::setup::Drives;
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::runner::run::{run, Record, RunSpec};
use taskspace_sim::runner::tasks::{plane, task};

/// Frames in the image.
const FRAMES: usize = 8;
/// First recorded tick: 1 s settling + 2 s into the 4 s-period figure 8 (its ramp cycle, the
/// arm well in motion) at 500 Hz.
const FIRST_TICK: usize = 1500;
/// The recorded run.
const CONTROLLER: u8 = 6;
const TASK: u8 = 7;
const SEED: u64 = 1;

/// The arm a recording is made on.
struct Source<const N: usize> {
    /// The emulator configuration and arm of the recorded run.
    cfg: SimConfig<N>,
    arm: Arm<N>,
    /// The description the firmware's model is built from.
    spec: ModelSpec<N>,
    /// What the file's header says about the arm, and the model's name there.
    about: String,
    name: String,
    /// The host's torques and controller configuration through the arm's generated
    /// dynamics, if the images use them.
    generated: Option<(Host<N>, Setup<N>)>,
}

/// The host's torques of controller `kind` at task dimension `m` (3 or 6) on the frames,
/// through dynamics of one kind for `model`.
type Host<const N: usize> =
    fn(&Recording<N>, &Model<f32, N>, ControllerKind, usize) -> Result<Vec<[f32; N]>, String>;

/// The controllers' configuration on some dynamics of the model: `Config::high` at `q_rest`.
type Setup<const N: usize> =
    fn(&Model<f32, N>, &SVector<f32, N>, &LoopTiming<f32>) -> Config<f32, N>;

fn generic_setup<const N: usize>(
    model: &Model<f32, N>,
    q_rest: &SVector<f32, N>,
    timing: &LoopTiming<f32>,
) -> Config<f32, N> {
    Config::high(model, q_rest, timing)
}

fn sarcos_setup(
    model: &Model<f32, 7>,
    q_rest: &SVector<f32, 7>,
    timing: &LoopTiming<f32>,
) -> Config<f32, 7> {
    Config::high(&SarcosMasterArm::from(*model), q_rest, timing)
}

/// Through the generic algorithms ([`Model`]).
fn generic_host<const N: usize>(
    rec: &Recording<N>,
    model: &Model<f32, N>,
    kind: ControllerKind,
    m: usize,
) -> Result<Vec<[f32; N]>, String> {
    match m {
        3 => torques::<N, 3, _>(rec, *model, kind),
        _ => torques::<N, 6, _>(rec, *model, kind),
    }
}

/// Through the built-in arm's generated code.
fn sarcos_host(
    rec: &Recording<7>,
    model: &Model<f32, 7>,
    kind: ControllerKind,
    m: usize,
) -> Result<Vec<[f32; 7]>, String> {
    let arm = SarcosMasterArm::from(*model);
    match m {
        3 => torques::<7, 3, _>(rec, arm, kind),
        _ => torques::<7, 6, _>(rec, arm, kind),
    }
}

/// The built-in arm, as the committed `firmware/src/frames.rs` has it.
fn builtin() -> Result<Source<7>, String> {
    let cfg = SimConfig::builtin();
    let arm = Arm::builtin(&cfg)?;
    let about = "true model".to_string();
    let name = "SARCOS_MASTER_ARM".into();
    Ok(Source {
        cfg,
        arm,
        spec: SARCOS_MASTER_ARM,
        about,
        name,
        generated: Some((sarcos_host, sarcos_setup)),
    })
}

/// The arm's generated code (`TASKSPACE_FIRMWARE_ROBOT=1`, `build.rs`).
#[cfg(robot_code)]
#[rustfmt::skip]
#[path = "../../../firmware/target/robot/arm.rs"]
mod robot_arm;

/// Joints of the arm's generated code.
#[cfg(robot_joints = "6")]
const ROBOT_N: usize = 6;
/// Joints of the arm's generated code.
#[cfg(robot_joints = "7")]
const ROBOT_N: usize = 7;

/// The arm's generated code as the images run it: gravity from `compute_all`.
#[cfg(robot_code)]
type RobotCode<T> = rbd_dynamics::OnePass<robot_arm::RobotArm<T>>;

/// Random states of the check of the arm's generated code against the generic algorithms.
#[cfg(robot_code)]
const AGREE_STATES: usize = 1000;
/// The largest relative error (`f64`, infinity norm of a quantity) the check accepts.
#[cfg(robot_code)]
const AGREE_TOL: f64 = 1e-9;

/// The controllers' configuration through the arm's generated code.
#[cfg(robot_code)]
fn robot_setup(
    model: &Model<f32, ROBOT_N>,
    q_rest: &SVector<f32, ROBOT_N>,
    timing: &LoopTiming<f32>,
) -> Config<f32, ROBOT_N> {
    Config::high(&RobotCode::from(*model), q_rest, timing)
}

/// Through the arm's generated code.
#[cfg(robot_code)]
fn robot_host(
    rec: &Recording<ROBOT_N>,
    model: &Model<f32, ROBOT_N>,
    kind: ControllerKind,
    m: usize,
) -> Result<Vec<[f32; ROBOT_N]>, String> {
    let arm = RobotCode::from(*model);
    match m {
        3 => torques::<ROBOT_N, 3, _>(rec, arm, kind),
        _ => torques::<ROBOT_N, 6, _>(rec, arm, kind),
    }
}

/// Every quantity of the `Dynamics` seam at one state, flattened: (name, values).
#[cfg(robot_code)]
fn quantities<const N: usize, D: Dynamics<f64, N>>(
    d: &D,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: &SVector<f64, N>,
    tau: &SVector<f64, N>,
) -> Vec<(&'static str, Vec<f64>)> {
    let pose = |x: &Transform<f64>| [x.rot.as_slice(), x.trans.as_slice()].concat();
    let mut data = rbd_dynamics::Data::new();
    d.compute_all(&mut data, q, qd);
    let mut out = vec![
        ("compute_all oX_ee", pose(&data.oX_ee)),
        ("compute_all J", data.J.as_slice().to_vec()),
        ("compute_all ee_bias", data.ee_bias.as_slice().to_vec()),
        ("compute_all nle", data.nle.as_slice().to_vec()),
        ("compute_all M", data.M.as_slice().to_vec()),
        ("jacobian_dot", d.jacobian_dot(&mut data, q, qd).as_slice().to_vec()),
    ];
    let mut data = rbd_dynamics::Data::new();
    d.forward_kinematics(&mut data, q);
    out.push((
        "forward_kinematics",
        data.oX_i.iter().chain([&data.oX_ee]).flat_map(pose).collect(),
    ));
    let mut data = rbd_dynamics::Data::new();
    out.push(("jacobian", d.jacobian(&mut data, q).as_slice().to_vec()));
    out.push(("jacobian oX_ee", pose(&data.oX_ee)));
    let mut data = rbd_dynamics::Data::new();
    out.push(("jacobian_bias", d.jacobian_bias(&mut data, q, qd).as_slice().to_vec()));
    out.push(("rnea", d.rnea(&mut data, q, qd, qdd).as_slice().to_vec()));
    out.push(("nle", d.nle(&mut data, q, qd).as_slice().to_vec()));
    out.push(("gravity", d.gravity(&mut data, q).as_slice().to_vec()));
    out.push(("crba", d.crba(&mut data, q).as_slice().to_vec()));
    out.push(("aba", d.aba(&mut data, q, qd, tau).as_slice().to_vec()));
    out
}

/// The arm's generated code against the generic algorithms on [`AGREE_STATES`] seeded random
/// states (`q` uniform within the joint limits, `qd`, `qdd` in +-2, `tau` in +-50 N m); the
/// worst relative error, or which quantity missed [`AGREE_TOL`] where.
#[cfg(robot_code)]
fn agree(spec: &ModelSpec<ROBOT_N>) -> Result<f64, String> {
    let model = Model::<f64, ROBOT_N>::new(spec).map_err(|e| format!("{e:?}"))?;
    let code = RobotCode::from(model);
    let mut rng = taskspace_sim::emulator::noise::Rng::new(1);
    let mut worst = 0.0_f64;
    for k in 0..AGREE_STATES {
        let q = SVector::from_fn(|i, _| rng.uniform_in(model.q_min()[i], model.q_max()[i]));
        let qd = SVector::from_fn(|_, _| rng.uniform_in(-2.0, 2.0));
        let qdd = SVector::from_fn(|_, _| rng.uniform_in(-2.0, 2.0));
        let tau = SVector::from_fn(|_, _| rng.uniform_in(-50.0, 50.0));
        let generated = quantities(&code, &q, &qd, &qdd, &tau);
        let generic = quantities(&model, &q, &qd, &qdd, &tau);
        for ((name, a), (_, b)) in generated.iter().zip(&generic) {
            let scale = b.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            let diff = a.iter().zip(b).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
            let e = if scale > 0.0 { diff / scale } else { diff };
            // `!(e <= tol)`: a NaN fails too.
            if !(e <= AGREE_TOL) {
                return Err(format!(
                    "the generated code (firmware/target/robot/arm.rs) disagrees with the \
                     generic algorithms: {name} relative error {e:.1e} > {AGREE_TOL:.0e} at \
                     random state {k} (q = {:?})",
                    q.as_slice()
                ));
            }
            worst = worst.max(e);
        }
    }
    Ok(worst)
}

/// [`own`] with the arm's generated code, once it matches the generic algorithms.
#[cfg(robot_code)]
fn own_generated(
    desc: &rbd_dynamics::io::DynDescription,
    flags: &str,
) -> Result<Source<ROBOT_N>, String> {
    let mut src = own::<ROBOT_N>(desc, flags)?;
    let worst = agree(&src.spec)?;
    println!(
        "generated code: worst relative error {worst:.1e} against the generic algorithms over \
         {AGREE_STATES} random states"
    );
    src.generated = Some((robot_host, robot_setup));
    Ok(src)
}

/// An arm of one's own, set up as `taskspace-sim --robot PATH --ee FRAME` sets it up for task 7.
fn own<const N: usize>(
    desc: &rbd_dynamics::io::DynDescription,
    flags: &str,
) -> Result<Source<N>, String> {
    let robot = desc.to_fixed::<N>().map_err(|e| e.to_string())?;
    let spec = robot.spec;
    let r = ready(robot, None, Drives::Electric, &[TASK], false, false)?;
    let about = format!("`{flags}`, electric drives, true model\n//! ({})", r.summary());
    Ok(Source { cfg: r.cfg, arm: r.arm, spec, about, name: desc.name.clone(), generated: None })
}

/// What the generator records.
struct Recording<const N: usize> {
    dt: f64,
    cutoff_hz: Option<f64>,
    /// The loop the gains are derived for, in `f32` as the firmware has it.
    timing: LoopTiming<f32>,
    /// The servo's frame checks, as in the simulator.
    limit_margin: f64,
    max_missed: u32,
    q_rest: [f64; N],
    q: Vec<[f64; N]>,
    /// p, p_dot, p_ddot, quaternion `[w, x, y, z]`.
    desired: Vec<[f64; 13]>,
}

fn timing_f32(t: &LoopTiming<f64>) -> LoopTiming<f32> {
    LoopTiming {
        dt: t.dt as f32,
        delay_ticks: t.delay_ticks as f32,
        actuator_hz: t.actuator_hz as f32,
        actuator_damping: t.actuator_damping as f32,
        velocity_cutoff_hz: t.velocity_cutoff_hz.map(|f| f as f32),
    }
}

fn record<const N: usize>(src: &Source<N>) -> Result<Recording<N>, String> {
    let (cfg, arm) = (&src.cfg, &src.arm);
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
    let res = run(&spec, cfg, arm)?;
    if res.log.len() < FIRST_TICK + FRAMES {
        return Err(format!("the recorded run stopped early: {:?}", res.diverged));
    }
    let t = task(TASK, cfg).ok_or("no task 7")?;
    let dt = cfg.servo_dt();
    let quat = Quat::from_rotation_matrix(&arm.oR_ee0);
    let plane = plane(arm);
    let mut rec = Recording {
        dt,
        cutoff_hz: cfg.velocity_cutoff_hz,
        timing: timing_f32(&cfg.loop_timing()),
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
struct Replay<'a, const N: usize> {
    q: &'a [[f32; N]],
    next: usize,
}

impl<const N: usize> Sensors<f32, N> for Replay<'_, N> {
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
struct Capture<const N: usize>([f32; N]);

impl<const N: usize> Actuators<f32, N> for Capture<N> {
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

/// The host's `f32` torques of every frame for controller `kind` at task dimension `M`, the
/// servo loop running on `dynamics`.
fn torques<const N: usize, const M: usize, D: Dynamics<f32, N>>(
    rec: &Recording<N>,
    dynamics: D,
    kind: ControllerKind,
) -> Result<Vec<[f32; N]>, String> {
    let model = *dynamics.model();
    let q_rest = SVector::from(f32s(&rec.q_rest));
    let law = TaskController::<f32, N, M>::new(kind, Config::high(&dynamics, &q_rest, &rec.timing))
        .map_err(|e| format!("{e:?}"))?;
    let config = ServoConfig {
        dt: rec.dt as f32,
        velocity_cutoff_hz: rec.cutoff_hz.map(|f| f as f32),
        tau_max: *model.tau_max(),
        limit_margin: rec.limit_margin as f32,
        max_missed: rec.max_missed,
    };
    let mut servo = ServoLoop::new(dynamics, law, config).map_err(|e| e.to_string())?;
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

fn svec<const N: usize>(v: &SVector<f32, N>) -> String {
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

/// `model` as a Rust expression: its parts, validated by `Model::from_parts` in const
/// evaluation, so an invalid model fails to compile the firmware.
fn model_expr<const N: usize>(model: &Model<f32, N>) -> String {
    let mut s = String::from("match Model::<f32, N>::from_parts(ModelParts {\n    joints: [\n");
    for j in model.joints() {
        let axis = match j.axis() {
            Axis::X => "Axis::X".to_string(),
            Axis::Y => "Axis::Y".to_string(),
            Axis::Z => "Axis::Z".to_string(),
            Axis::General(v) => format!("Axis::General({})", vec3(v)),
        };
        let _ = writeln!(
            s,
            "        Joint::new(\n            JointType::{:?},\n            {axis},\n            \
             {:?},\n            {},\n        ),",
            j.kind(),
            j.parent(),
            transform(j.placement())
        );
    }
    s.push_str("    ],\n    inertias: [\n");
    for i in model.inertias() {
        let _ = writeln!(s, "        {},", inertia(i));
    }
    s.push_str("    ],\n");
    for (name, v) in [
        ("viscous", model.viscous()),
        ("q_min", model.q_min()),
        ("q_max", model.q_max()),
        ("qd_max", model.qd_max()),
        ("tau_max", model.tau_max()),
    ] {
        let _ = writeln!(s, "    {name}: {},", svec(v));
    }
    let _ = writeln!(s, "    gravity: {},", vec3(model.gravity()));
    let _ = writeln!(s, "    ee_parent: {},", model.ee_parent());
    let _ = writeln!(s, "    ee_placement: {},", transform(model.ee_placement()));
    s.push_str(
        "}) {\n    Ok(m) => m,\n    Err(_) => panic!(\"the generated model is invalid\"),\n}",
    );
    s
}

/// `config` as a Rust expression (every field named: a new one fails to compile the
/// firmware until it is written here).
fn config_expr<const N: usize>(c: &Config<f32, N>) -> String {
    let acc = |g: &AccelGains<f32>| {
        format!("AccelGains {{ kp: {:?}, kd: {:?}, ko: {:?}, kwo: {:?} }}", g.kp, g.kd, g.ko, g.kwo)
    };
    let (j, n) = (&c.joint, &c.null);
    let derivatives = match c.hhs_derivatives {
        Derivatives::Analytic => "Analytic",
        #[allow(unreachable_patterns)]
        _ => "Numerical",
    };
    format!(
        "Config {{\n    vel: VelocityGains {{ kp: {:?}, ko: {:?} }},\n    acc: {},\n    hhs: {},\n    \
         joint: JointGains {{\n        kqp: {},\n        kqd: {},\n        ksafe: {},\n    }},\n    \
         null: NullSpace {{\n        alpha: {:?},\n        kw: {},\n        q_rest: {},\n        \
         kn: {:?},\n        kqd: {},\n        inertia: {},\n    }},\n    \
         damping: Damping {{ eps: {:?}, lambda_max: {:?} }},\n    cutoff_hz: {:?},\n    \
         hhs_derivatives: Derivatives::{derivatives},\n    mass_check: MassCheck::{:?},\n    \
         shortest_path: {},\n}}",
        c.vel.kp,
        c.vel.ko,
        acc(&c.acc),
        acc(&c.hhs),
        svec(&j.kqp),
        svec(&j.kqd),
        svec(&j.ksafe),
        n.alpha,
        svec(&n.kw),
        svec(&n.q_rest),
        n.kn,
        svec(&n.kqd),
        svec(&n.inertia),
        c.damping.eps,
        c.damping.lambda_max,
        c.cutoff_hz,
        c.mass_check,
        c.shortest_path,
    )
}

/// The imports of `frames.rs`.
const USES: &str =
    "use nalgebra::{ArrayStorage, Matrix};\nuse rbd_dynamics::{Joint, Model, ModelParts};\n\
                    use spatial_algebra::{Axis, Inertia, JointType, Transform};\n\
                    use taskspace_control::config::{\n    AccelGains, Config, Damping, Derivatives, \
                    JointGains, MassCheck, NullSpace, VelocityGains,\n};";

/// The text of `frames.rs` for a recording on `src`.
fn generate<const N: usize>(src: &Source<N>, rec: &Recording<N>) -> Result<String, String> {
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(
        w,
        "//! Recorded sensor frames and the host's `f32` torques for them: the firmware's test vector.
//!
//! GENERATED by `cargo run -p taskspace-tests --bin gen-firmware-frames` (see that file for how);
//! do not edit. Source: a `taskspace-sim` run of controller {CONTROLLER} on task {TASK}, seed {SEED},
//! {}, ticks {FIRST_TICK}..{} (500 Hz). Torques: `TAU_M*_C{{controller}}[frame][joint]` (N m),
//! the host's `ServoLoop<f32, N, TaskController<f32, N, M>>` on these frames.
#![allow(clippy::excessive_precision, clippy::approx_constant, clippy::unreadable_literal)]
{USES}

/// Joints of the arm.
pub const N: usize = {N};
/// Frames in the recording.
pub const FRAMES: usize = {FRAMES};
/// Servo period (s).
pub const DT: f32 = {:?};
/// Cut-off of the servo's velocity low-pass (Hz).
pub const VELOCITY_CUTOFF_HZ: Option<f32> = {:?};
/// Position margin past the joint limits before a frame is rejected (rad).
pub const LIMIT_MARGIN: f32 = {:?};
/// Bad frames tolerated in a row.
pub const MAX_MISSED: u32 = {};
/// Null-space rest posture = start posture (rad).
pub const Q_REST: [f32; N] = {};",
        src.about,
        FIRST_TICK + FRAMES,
        rec.dt as f32,
        rec.cutoff_hz.map(|f| f as f32),
        rec.limit_margin as f32,
        rec.max_missed,
        array(&f32s(&rec.q_rest)),
    );
    let model = Model::<f32, N>::new(&src.spec).map_err(|e| format!("{e:?}"))?;
    let _ = writeln!(
        w,
        "\n/// The arm (`{}`), converted to `f32` on the host and validated again at compile\n\
         /// time (`Model::from_parts` in const evaluation).",
        src.name
    );
    let _ = writeln!(w, "pub static MODEL: Model<f32, N> = {};", model_expr(&model));
    let _ = writeln!(w, "\n/// Measured joint positions (rad), one sensor frame per tick.");
    let _ = writeln!(w, "pub static Q: [[f32; N]; FRAMES] = [");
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
    // The images' dynamics: the generated code (`TAU_M*`) unless built with the generic
    // algorithms (`TAU_M*_GENERIC`, feature `generic-model`; an arm of one's own has only these).
    let mut sets: Vec<(&str, &str, Host<N>, Setup<N>)> = Vec::new();
    if let Some((host, setup)) = src.generated {
        sets.push(("", "the arm's generated dynamics", host, setup));
    }
    sets.push(("_GENERIC", "the generic algorithms", generic_host::<N>, generic_setup::<N>));
    // One static per controller, so that an image with one controller carries its torques
    // alone; `TAU_M{m}` indexes them by controller.
    let q_rest = SVector::from(f32s(&rec.q_rest));
    for (suffix, what, host, setup) in sets {
        let _ = writeln!(
            w,
            "\n/// The controllers' configuration, `Config::high` at `Q_REST` through {what}: data,\n\
             /// so that an image needs no setup code to reproduce the host's gains bit for bit."
        );
        let _ = writeln!(
            w,
            "pub static CONFIG{suffix}: Config<f32, N> = {};",
            config_expr(&setup(&model, &q_rest, &rec.timing))
        );
        for m in [3, 6] {
            for kind in ControllerKind::ALL {
                let c = kind.number();
                let taus = host(rec, &model, kind, m)?;
                let _ =
                    writeln!(w, "\n/// Host torques of controller {c} at M = {m}, through {what}.");
                let _ = writeln!(w, "pub static TAU_M{m}{suffix}_C{c}: [[f32; N]; FRAMES] = [");
                for t in &taus {
                    let _ = writeln!(w, "    {},", array(t));
                }
                let _ = writeln!(w, "];");
            }
            let _ = writeln!(w, "\n/// Host torques at M = {m} by controller, through {what}.");
            let _ = writeln!(w, "pub static TAU_M{m}{suffix}: [&[[f32; N]; FRAMES]; 8] = [");
            let refs: Vec<String> = ControllerKind::ALL
                .iter()
                .map(|k| format!("&TAU_M{m}{suffix}_C{}", k.number()))
                .collect();
            let _ = writeln!(w, "    {},", refs.join(", "));
            let _ = writeln!(w, "];");
        }
    }
    Ok(s)
}

fn target() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../firmware/src/frames.rs")
}

/// The command line: `--check`, or `--robot PATH --ee FRAME --out FILE`.
#[derive(Debug, Default, PartialEq)]
struct Args {
    check: bool,
    robot: Option<String>,
    ee: Option<String>,
    out: Option<String>,
}

fn parse_args(args: &[String]) -> Result<Args, String> {
    let mut a = Args::default();
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let mut value = || it.next().cloned().ok_or(format!("`{flag}` needs a value"));
        match flag.as_str() {
            "--check" => a.check = true,
            "--robot" => a.robot = Some(value()?),
            "--ee" => a.ee = Some(value()?),
            "--out" => a.out = Some(value()?),
            other => {
                return Err(format!(
                    "unknown flag `{other}` (known: --check, --robot, --ee, --out)"
                ))
            }
        }
    }
    if a.robot.is_some() != a.out.is_some() || (a.ee.is_some() && a.robot.is_none()) {
        return Err(
            "an arm of one's own needs `--robot PATH --out FILE` (and `--ee FRAME` for a URDF)"
                .into(),
        );
    }
    Ok(a)
}

/// The file's text, where it goes and, for an arm of one's own, its tag (the name of its
/// results directory, as `taskspace-sim --robot` has it).
fn text(a: &Args) -> Result<(String, PathBuf, Option<String>), String> {
    let (Some(robot), Some(out)) = (&a.robot, &a.out) else {
        let src = builtin()?;
        return Ok((generate(&src, &record(&src)?)?, target(), None));
    };
    let desc = load_robot(std::path::Path::new(robot), a.ee.as_deref())?;
    let flags = match &a.ee {
        Some(ee) => format!("--robot {robot} --ee {ee}"),
        None => format!("--robot {robot}"),
    };
    let text = match desc.joints.len() {
        #[cfg(robot_code)]
        n if n == ROBOT_N => {
            own_generated(&desc, &flags).and_then(|src| generate(&src, &record(&src)?))?
        }
        #[cfg(robot_code)]
        n => return Err(format!("{n} joints, but the generated code has {ROBOT_N}")),
        #[cfg(not(robot_code))]
        6 => own::<6>(&desc, &flags).and_then(|src| generate(&src, &record(&src)?))?,
        #[cfg(not(robot_code))]
        7 => own::<7>(&desc, &flags).and_then(|src| generate(&src, &record(&src)?))?,
        #[cfg(not(robot_code))]
        n => return Err(format!("{n} joints: --robot needs 6 or 7")),
    };
    Ok((text, PathBuf::from(out), Some(tag(&desc, std::path::Path::new(robot)))))
}

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = parse_args(&args).and_then(|a| {
        let (text, path, tag) = text(&a)?;
        if let Some(tag) = tag {
            // Read by `cargo xtask firmware --robot`.
            println!("arm {tag}");
        }
        let old = std::fs::read_to_string(&path).unwrap_or_default();
        if a.check {
            return if old == text {
                Ok(format!("{}: up to date", path.display()))
            } else {
                Err(format!("{}: stale", path.display()))
            };
        }
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(format!("{}: written", path.display()))
    });
    match result {
        Ok(what) => {
            println!("{what}");
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: gen-firmware-frames: {e}");
            std::process::ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
    use super::*;

    #[test]
    fn frames_are_current_and_meaningful() {
        let src = builtin().unwrap();
        let rec = record(&src).unwrap();
        assert_eq!((rec.q.len(), rec.desired.len()), (FRAMES, FRAMES));
        // The arm moves over the frames, and two controllers give different torques.
        let (first, last) = (rec.q[0], rec.q[FRAMES - 1]);
        assert!((0..7).any(|i| first[i] != last[i]));
        let model = Model::<f32, 7>::new(&src.spec).unwrap();
        let t4 = generic_host(&rec, &model, ControllerKind::C4, 6).unwrap();
        let t5 = generic_host(&rec, &model, ControllerKind::C5, 6).unwrap();
        assert_ne!(t4, t5);
        // Every controller through the generated code agrees with the generic algorithms to
        // `f32` rounding (a law reading what the generated code leaves unset would not).
        for kind in ControllerKind::ALL {
            for m in [3, 6] {
                let g = sarcos_host(&rec, &model, kind, m).unwrap();
                let t = generic_host(&rec, &model, kind, m).unwrap();
                for (a, b) in g.iter().flatten().zip(t.iter().flatten()) {
                    assert!(
                        (a - b).abs() <= 1e-4 * (1.0 + b.abs()),
                        "{kind:?} m = {m}: {a} vs {b}"
                    );
                }
            }
        }
        let text = generate(&src, &rec).unwrap();
        let committed = std::fs::read_to_string(target()).unwrap();
        assert!(
            text == committed,
            "firmware/src/frames.rs is stale: run `cargo run -p taskspace-tests --bin gen-firmware-frames`"
        );
    }

    #[test]
    fn flags_are_checked() {
        let args = |s: &str| s.split_whitespace().map(String::from).collect::<Vec<_>>();
        assert_eq!(parse_args(&args("--check")).unwrap(), Args { check: true, ..Args::default() });
        let a = parse_args(&args("--robot a.urdf --ee hand --out f.rs")).unwrap();
        assert_eq!((a.robot.as_deref(), a.ee.as_deref()), (Some("a.urdf"), Some("hand")));
        for bad in ["--robot a.urdf", "--ee hand", "--out f.rs", "--robot", "--bogus"] {
            assert!(parse_args(&args(bad)).is_err(), "{bad}");
        }
        let missing = Args {
            robot: Some("no/such.urdf".into()),
            ee: Some("x".into()),
            out: Some("f".into()),
            check: false,
        };
        assert!(text(&missing).is_err());
    }
}
