//! The torque-loop image's run: the seven joint torque loops of the built-in arm
//! (`taskspace_torque::TorqueLoops<f32, 7>`) over the recorded inputs of
//! [`torque_frames`], each tick between the probe markers, the currents and statuses
//! checked against the host's.
//!
//! Setup (outside the windows): the gains derived on the target from the embedded `f32`
//! models at [`torque_frames::RATE_HZ`], velocity compensation and pressure feedback on (the
//! heavier path), as the host generator did. A tick's currents match when
//! `max_j |i_j - i_host_j| <= TOLERANCE * max(max_j |i_host_j|, CURRENT_FLOOR)`; it is exact
//! when every current has the host's bits and every status is the host's.
use crate::{probe, stack, torque_frames as tf};
use core::mem::MaybeUninit;
use taskspace_torque::{Gains, JointTorqueLoop, LoopConfig, Status, TorqueInput, TorqueLoops};

/// Relative current tolerance against the host.
pub const TOLERANCE: f32 = 1e-4;
/// Current scale below which the tolerance is absolute (A).
pub const CURRENT_FLOOR: f32 = 1e-6;

/// The loops of the seven joints.
pub type Loops = TorqueLoops<f32, { tf::JOINTS }>;

/// What the run measured.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TorqueResult {
    /// Ticks run.
    pub ticks: u32,
    /// Ticks whose currents missed the host's beyond the tolerance, or whose statuses differ.
    pub mismatches: u32,
    /// Ticks with a current whose bits differ from the host's.
    pub inexact: u32,
    /// Largest relative current difference, in units of 1e-9.
    pub max_rel_e9: u32,
    /// Stack of one tick, deepest over the run (bytes).
    pub stack_bytes: u32,
    /// Union of the statuses' bits.
    pub status: u8,
    /// Whether every joint's gains derived.
    pub healthy: bool,
}

/// The loop configuration of the test vector.
fn config() -> LoopConfig<f32> {
    let mut c = LoopConfig::default_config();
    c.rate_hz = tf::RATE_HZ;
    c.pressure_feedback = true;
    c
}

/// One tick's outputs: the currents (A) and statuses.
type Outputs = ([f32; tf::JOINTS], [Status; tf::JOINTS]);

/// One tick of every joint into `out`, out of line so that its stack frame is measured (and
/// `out` in memory the markers fence: the comparison cannot move into the window).
#[inline(never)]
fn tick(loops: &mut Loops, inputs: &[TorqueInput<f32>; tf::JOINTS], out: &mut Outputs) {
    *out = loops.update(inputs);
}

/// Relative difference of two current vectors; non-finite input gives infinity.
fn rel_diff(i: &[f32; tf::JOINTS], host: &[f32; tf::JOINTS]) -> f32 {
    let (mut scale, mut diff) = (CURRENT_FLOOR, 0.0_f32);
    for (a, h) in i.iter().zip(host) {
        scale = scale.max(h.abs());
        let d = (a - h).abs();
        diff = if d.is_finite() { diff.max(d) } else { f32::INFINITY };
    }
    diff / scale
}

/// Builds the loops in `slot` and runs every recorded tick against the host.
#[inline(never)]
pub fn run(slot: &mut MaybeUninit<Loops>) -> TorqueResult {
    let mut res = TorqueResult::default();
    let mut joints = [None; tf::JOINTS];
    for (j, m) in joints.iter_mut().zip(&tf::MODELS) {
        *j = Gains::derive(m, tf::RATE_HZ).ok().map(|g| JointTorqueLoop::new(*m, g, config()));
    }
    let Some(first) = joints[0] else { return res };
    let loops = core::hint::black_box(slot)
        .write(TorqueLoops { joints: joints.map(|j| j.unwrap_or(first)) });
    res.healthy = true;
    let mut worst = 0.0_f32;
    let mut out: Outputs = ([0.0; tf::JOINTS], [Status::OK; tf::JOINTS]);
    let sp = stack::paint_below_sp();
    for ((inputs, host), host_status) in tf::INPUTS.iter().zip(&tf::CURRENTS).zip(&tf::STATUSES) {
        probe::probe_start();
        tick(loops, inputs, &mut out);
        probe::probe_stop();
        let (currents, statuses) = &out;
        let e = rel_diff(currents, host);
        let same_status = statuses.iter().zip(host_status).all(|(s, h)| s.0 == *h);
        if !(e <= TOLERANCE && same_status) {
            res.mismatches += 1;
        }
        if !currents.iter().zip(host).all(|(a, h)| a.to_bits() == h.to_bits()) {
            res.inexact += 1;
        }
        res.status |= statuses.iter().fold(0, |a, s| a | s.0);
        worst = if e.is_finite() { worst.max(e) } else { f32::INFINITY };
        res.ticks += 1;
    }
    res.healthy &= joints.iter().all(Option::is_some);
    let deepest = stack::deepest(sp);
    res.stack_bytes = (sp - deepest) as u32;
    res.max_rel_e9 = if worst.is_finite() { (worst * 1e9) as u32 } else { u32::MAX };
    res
}
