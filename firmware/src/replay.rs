//! The recorded frames through the servo loop, one case (controller, task dimension `M`)
//! at a time, checked against the host's `f32` torques.
//!
//! Per case: a fresh `ServoLoop<f32, N, TaskController<f32, N, M>>` with the arm of the test
//! vector (the built-in one, or that of `cargo xtask firmware --robot`), the controller
//! configuration and servo settings of [`frames`] (what the host generator used: its
//! `Config::high` at the rest posture); a [`Replay`] sensor bus delivering [`frames::Q`]
//! with increasing sequence numbers; a [`Capture`] actuator keeping the last command (the
//! `taskspace-hal` test doubles, which the host generator of [`frames`] ran too, so both
//! feed the loop the same readings). Each tick runs between
//! the probe markers, with the stack below it freshly painted. A tick's torques match when
//! `max_i |tau_i - tau_host_i| <= TOLERANCE * max(max_i |tau_host_i|, TAU_FLOOR)` (relative
//! to the tick's largest torque); a tick is exact when every torque has the host's bits
//! (`f32::to_bits`), which is what "bit-identical" means in the reports.
use crate::{frames, probe, stack};
use core::mem::MaybeUninit;
use nalgebra::{SVector, Vector3};
use rbd_dynamics::{Data, Dynamics, Model};
use taskspace_control::{Config, ControllerKind, Desired, Quat, Status, TaskController};
use taskspace_hal::testing::{Capture, Replay};
use taskspace_servo::{ContactMonitor, ControlLaw, ServoConfig, ServoLoop, TickReport};

/// Joints of the arm (of the test vector's model).
pub use crate::frames::N;
/// Relative torque tolerance against the host.
pub const TOLERANCE: f32 = 1e-4;
/// Torque scale below which the tolerance is absolute (N m).
pub const TAU_FLOOR: f32 = 1e-3;

/// The kinematics and dynamics the images run on: the built-in arm's generated code, its
/// safe-torque gravity from the tick's `compute_all` ([`rbd_dynamics::OnePass`], bit for bit
/// the generated gravity); with another arm's test vector (`cargo xtask firmware --robot`)
/// that arm's generated code, the same way; the generic algorithms with the feature
/// `generic-model`. The host torques of [`frames`] are those of the same.
#[cfg(not(any(feature = "generic-model", robot_frames)))]
pub type Arm = rbd_dynamics::OnePass<rbd_dynamics::generated::SarcosMasterArm<f32>>;
/// The kinematics and dynamics the images run on (see the first configuration).
#[cfg(all(robot_frames, not(feature = "generic-model")))]
pub type Arm = rbd_dynamics::OnePass<crate::robot_arm::RobotArm<f32>>;
/// The kinematics and dynamics the images run on (see the first configuration).
#[cfg(feature = "generic-model")]
pub type Arm = Model<f32, N>;

/// The servo loop of one case.
pub type Servo<const M: usize> = ServoLoop<f32, N, TaskController<f32, N, M>, Arm>;

/// The recording [`Replay`] delivers: [`frames::Q`], by a zero-sized handle, so that a tick
/// reads the frames at the static's address, known at link time, instead of loading it.
#[derive(Clone, Copy, Debug)]
pub struct RecordedQ;

impl AsRef<[[f32; N]]> for RecordedQ {
    fn as_ref(&self) -> &[[f32; N]] {
        &frames::Q
    }
}

/// What one case measured.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CaseResult {
    /// Controller 1-8 (0: the dynamics-only case).
    pub controller: u8,
    /// Task dimension.
    pub m: u8,
    /// Ticks run.
    pub ticks: u32,
    /// Ticks whose torques missed the host's beyond the tolerance.
    pub mismatches: u32,
    /// Ticks with a torque whose bits differ from the host's.
    pub inexact: u32,
    /// Largest relative torque difference, in units of 1e-9.
    pub max_rel_e9: u32,
    /// Stack of one tick, deepest over the case (bytes).
    pub stack_bytes: u32,
    /// Lowest stack address the case reached (for the image's high-water mark).
    pub deepest: u32,
    /// Union of the controller's status bits.
    pub status: u16,
    /// Whether every tick ran the control law (no fault, no safe torque).
    pub healthy: bool,
}

/// The desired task state of one frame.
pub fn desired(d: &[f32; 13]) -> Desired<f32> {
    let v = |i: usize| Vector3::new(d[i], d[i + 1], d[i + 2]);
    let quat = Quat::new(d[9], d[10], d[11], d[12]);
    Desired { p: v(0), p_dot: v(3), p_ddot: v(6), ..Desired::hold(v(0), quat) }
}

/// Relative difference of two torque vectors (see the module docs); NaN-safe: non-finite
/// input gives infinity.
pub fn rel_diff(tau: &[f32; N], host: &[f32; N]) -> f32 {
    let (mut scale, mut diff) = (TAU_FLOOR, 0.0_f32);
    for (t, h) in tau.iter().zip(host) {
        scale = scale.max(h.abs());
        diff = worse(diff, t - h);
    }
    diff / scale
}

/// The larger of `worst` and `|d|`, infinity once either is not finite. Out of line: one
/// copy for all joints (flash).
#[inline(never)]
fn worse(worst: f32, d: f32) -> f32 {
    let d = d.abs();
    if d.is_finite() && worst.is_finite() {
        worst.max(d)
    } else {
        f32::INFINITY
    }
}

/// Whether every torque has the host's bits. Out of line: one copy for all the cases.
#[inline(never)]
pub fn exact(tau: &[f32; N], host: &[f32; N]) -> bool {
    tau.iter().zip(host).all(|(t, h)| t.to_bits() == h.to_bits())
}

/// What a tick reads and writes besides the loop: one argument, so that setting up the call
/// inside the measured window costs as few instructions as possible.
pub struct Bench {
    /// The reference of the tick.
    pub desired: Desired<f32>,
    /// The sensor bus, replaying [`frames::Q`].
    pub sensors: Replay<RecordedQ>,
    /// The actuator bus.
    pub act: Capture<f32, N>,
}

/// One servo tick, kept out of line so that its stack frame is measured.
#[inline(never)]
pub fn tick<L, K>(
    servo: &mut ServoLoop<f32, N, L, Arm, K>,
    bench: &mut Bench,
) -> TickReport<L::Status, N>
where
    L: ControlLaw<f32, N, Arm, Reference = Desired<f32>>,
    K: ContactMonitor<f32, N>,
{
    servo.tick(&mut bench.sensors, &mut bench.act, &bench.desired)
}

impl Bench {
    /// The bench of a case's first tick: the recording from its first frame, no command.
    #[inline(always)]
    pub fn new() -> Self {
        Self {
            sensors: Replay::new(RecordedQ),
            act: Capture::default(),
            desired: Desired::hold(Vector3::zeros(), Quat::identity()),
        }
    }
}

impl Default for Bench {
    fn default() -> Self {
        Self::new()
    }
}

/// Builds the loop of controller `kind` at task dimension `M` in `slot`, as the law `wrap`
/// makes of it, with the collision monitor `attach` gives it (`Some` for none); `None` if
/// the controller, the loop or the monitor refused its configuration. The controller is the
/// host generator's: its `Config::high` at the rest posture, taken from the test vector
/// ([`config`]) as a firmware takes its gains from flash.
#[inline(always)]
pub fn build<'a, L, K, const M: usize>(
    slot: &'a mut MaybeUninit<ServoLoop<f32, N, L, Arm, K>>,
    model: &Model<f32, N>,
    kind: ControllerKind,
    wrap: impl FnOnce(TaskController<f32, N, M>) -> L,
    attach: impl FnOnce(ServoLoop<f32, N, L, Arm>) -> Option<ServoLoop<f32, N, L, Arm, K>>,
) -> Option<&'a mut ServoLoop<f32, N, L, Arm, K>>
where
    L: ControlLaw<f32, N, Arm, Reference = Desired<f32>, Status = Status>,
    K: ContactMonitor<f32, N>,
{
    let arm = Arm::from(*model);
    let law = TaskController::<f32, N, M>::new(kind, *config()).ok()?;
    let config = ServoConfig {
        dt: frames::DT,
        velocity_cutoff_hz: frames::VELOCITY_CUTOFF_HZ,
        tau_max: *model.tau_max(),
        limit_margin: frames::LIMIT_MARGIN,
        max_missed: frames::MAX_MISSED,
    };
    // A configuration `ServoLoop::new` refuses runs no case: the result of a law that did not
    // build (no ticks, not healthy), like a controller that refuses its gains above.
    let built = attach(ServoLoop::new(arm, wrap(law), config).ok()?)?;
    // The slot's address hidden from the optimiser: known (a static's), every access to the
    // loop's fields becomes a 32-bit absolute address (`movw` + `movt`), which costs the
    // single-controller image 1.3 KB of flash and its tick some 190 instructions.
    Some(core::hint::black_box(slot).write(built))
}

/// Runs controller `kind` at task dimension `M` over every frame ([`build`]'s loop),
/// comparing with `host`; returns the result and the loop it built in `slot`. Out of line,
/// so that the setup temporaries of one case at a time occupy the stack.
#[inline(never)]
pub fn run_case<'a, L, K, const M: usize>(
    slot: &'a mut MaybeUninit<ServoLoop<f32, N, L, Arm, K>>,
    model: &Model<f32, N>,
    kind: ControllerKind,
    wrap: impl FnOnce(TaskController<f32, N, M>) -> L,
    attach: impl FnOnce(ServoLoop<f32, N, L, Arm>) -> Option<ServoLoop<f32, N, L, Arm, K>>,
    host: &[[f32; N]; frames::FRAMES],
) -> (CaseResult, Option<&'a mut ServoLoop<f32, N, L, Arm, K>>)
where
    L: ControlLaw<f32, N, Arm, Reference = Desired<f32>, Status = Status>,
    K: ContactMonitor<f32, N>,
{
    let mut res = CaseResult { controller: kind.number(), m: M as u8, ..CaseResult::default() };
    let Some(servo) = build(slot, model, kind, wrap, attach) else {
        return (res, None);
    };
    let mut bench = Bench::new();
    let mut worst = 0.0_f32;
    res.healthy = true;
    let sp = stack::paint_below_sp();
    for (d, expected) in frames::DESIRED.iter().zip(host) {
        bench.desired = desired(d);
        probe::probe_start();
        let report = tick(servo, &mut bench);
        probe::probe_stop();
        let act = &bench.act;
        let status: Status = report.law.unwrap_or(Status::MODEL_FAULT);
        res.status |= status.bits();
        res.healthy &= !status.is_safe_torque();
        let e = rel_diff(&act.tau, expected);
        let within = e <= TOLERANCE;
        if !within {
            res.mismatches += 1;
        }
        if !exact(&act.tau, expected) {
            res.inexact += 1;
        }
        worst = if e.is_finite() { worst.max(e) } else { f32::INFINITY };
        res.ticks += 1;
    }
    let deepest = stack::deepest(sp);
    res.stack_bytes = (sp - deepest) as u32;
    res.deepest = deepest as u32;
    res.max_rel_e9 = if worst.is_finite() { (worst * 1e9) as u32 } else { u32::MAX };
    (res, Some(servo))
}

/// `compute_all` alone (the dynamics share of a tick) over every frame, `qd` by the causal
/// difference of the frames; no host comparison.
#[inline(never)]
pub fn run_dynamics(model: &Arm, data: &mut Data<f32, N>) -> CaseResult {
    let mut res = CaseResult { healthy: true, ..CaseResult::default() };
    let mut prev = SVector::from(frames::Q_REST);
    let sp = stack::paint_below_sp();
    for q in &frames::Q {
        let q = SVector::from(*q);
        let qd = (q - prev) / frames::DT;
        prev = q;
        probe::probe_start();
        dynamics(model, data, &q, &qd);
        probe::probe_stop();
        res.healthy &= data.nle.iter().all(|x| x.is_finite());
        res.ticks += 1;
    }
    let deepest = stack::deepest(sp);
    res.stack_bytes = (sp - deepest) as u32;
    res.deepest = deepest as u32;
    res
}

#[inline(never)]
fn dynamics(model: &Arm, data: &mut Data<f32, N>, q: &SVector<f32, N>, qd: &SVector<f32, N>) {
    model.compute_all(data, q, qd);
}

/// Cases of one image, in the order the probe windows appear: controllers 1-8 at its task
/// dimension, then the dynamics-only case.
pub const CASES: usize = 9;

/// The controllers' configuration the host computed through [`Arm`].
#[cfg(not(feature = "generic-model"))]
pub fn config() -> &'static Config<f32, N> {
    &frames::CONFIG
}

/// The controllers' configuration the host computed through [`Arm`].
#[cfg(feature = "generic-model")]
pub fn config() -> &'static Config<f32, N> {
    &frames::CONFIG_GENERIC
}

/// The host's torques for task dimension `M` through [`Arm`] (none for other `M`).
#[cfg(not(feature = "generic-model"))]
pub fn host_torques<const M: usize>() -> Option<&'static [&'static [[f32; N]; frames::FRAMES]; 8]> {
    match M {
        3 => Some(&frames::TAU_M3),
        6 => Some(&frames::TAU_M6),
        _ => None,
    }
}

/// The host's torques for task dimension `M` through [`Arm`] (none for other `M`).
#[cfg(feature = "generic-model")]
pub fn host_torques<const M: usize>() -> Option<&'static [&'static [[f32; N]; frames::FRAMES]; 8]> {
    match M {
        3 => Some(&frames::TAU_M3_GENERIC),
        6 => Some(&frames::TAU_M6_GENERIC),
        _ => None,
    }
}

/// Runs every case at task dimension `M`; the servo loop lives in the caller's static
/// slot (the dynamics-only case borrows the model and workspace of the last one).
pub fn run_all<const M: usize>(
    model: &Model<f32, N>,
    slot: &mut MaybeUninit<Servo<M>>,
) -> [CaseResult; CASES] {
    let mut out = [CaseResult::default(); CASES];
    let Some(host) = host_torques::<M>() else { return out };
    let (laws, dyn_case) = out.split_at_mut(8);
    let mut last = None;
    for ((r, kind), host) in laws.iter_mut().zip(ControllerKind::ALL).zip(host) {
        (*r, last) = run_case::<_, _, M>(slot, model, kind, |law| law, Some, host);
    }
    if let (Some(servo), Some(r)) = (last, dyn_case.first_mut()) {
        let (model, data) = servo.model_and_workspace();
        *r = run_dynamics(model, data);
    }
    out
}
