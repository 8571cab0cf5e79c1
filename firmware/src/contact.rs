//! Controller 5 alone at `M = 6` with the momentum observer and collision detection on: the
//! case of the contact image (generic over the controller and `M` like [`crate::single`], so
//! that its code is compiled into that image alone).
//!
//! The loop is the single-controller image's ([`crate::single`]) with a
//! `CollisionMonitor<f32, 7>` (`taskspace_servo::contact`): every tick after engaging runs the
//! generalised-momentum observer (`p = M qd` and `C^T qd` by the exact recursion of
//! `taskspace_contact::momentum`, `g(q)` by the RNEA, both on the model) and the per-joint
//! threshold detector before the law. Configured on the target, in `f32`, by the rules the host
//! uses (`firmware-sim`'s collision scenario): the observer at the rule gain `K_O = 0.1 / dt`
//! (`taskspace_contact::gains`); the thresholds `1.5 peak + 0.5 N m`
//! (`taskspace_contact::Margin::rule`) over the residual's peak in a contact-free run; a
//! [`FILTER_TICKS`]-tick filter; the compliant reaction, its torque rate `tau_max` per
//! [`REACTION_TICKS`] periods.
//!
//! The contact-free run is the recording itself (the host generator's simulation applies no
//! external force): a calibration pass of the frames through the same loop with the detector
//! out of reach (thresholds `f32::MAX`), outside the probe windows. Then the measured pass:
//! the same frames, the monitor at the derived thresholds, each tick between the probe
//! markers, its torques against the host's of controller 5 at `M = 6`. A monitor changes the
//! torque only once it has detected a collision, so on a contact-free run the torques are
//! the host's bit for bit, and a false detection shows as a mismatch.
use crate::replay::{self, Arm, Bench, CaseResult, N};
use crate::{frames, single::Only};
use core::mem::MaybeUninit;
use nalgebra::SVector;
use rbd_dynamics::Model;
use taskspace_contact::{Margin, NoContactPeak, ObserverGains};
use taskspace_servo::{CollisionConfig, CollisionMonitor, Reaction, ServoLoop};

/// The monitor of the case.
pub type Monitor = CollisionMonitor<f32, N>;
/// The loop of controller `C` at task dimension `M` with the monitor.
pub type Servo<const C: u8, const M: usize> = ServoLoop<f32, N, Only<C, M>, Arm, Monitor>;

/// Ticks the residual must stay over a threshold (as `firmware-sim`'s collision scenario).
pub const FILTER_TICKS: u16 = 3;
/// Periods the reaction takes at least to change a joint's torque by its `tau_max`.
pub const REACTION_TICKS: f32 = 50.0;

/// The monitor at the rule's gains with thresholds `threshold` over the no-contact peak
/// `peak` (N m); `None` if refused. Inline: generic code and what only it calls is compiled
/// into the image that uses it, not into the library the other images share (where it would
/// change their inlining).
#[inline]
fn monitor(
    model: &Model<f32, N>,
    threshold: &SVector<f32, N>,
    peak: &SVector<f32, N>,
) -> Option<Monitor> {
    let dt = frames::DT;
    let hz = [ObserverGains::<f32, N>::rule_hz(dt); N];
    let rate = model.tau_max() / (REACTION_TICKS * dt);
    let c =
        CollisionConfig::new(dt, &hz, threshold, FILTER_TICKS, peak, Reaction::Compliant, &rate);
    c.ok().map(Monitor::new)
}

/// The calibration pass (module docs): the residual's peak over the frames.
#[inline(never)]
fn calibrate<const C: u8, const M: usize>(
    slot: &mut MaybeUninit<Servo<C, M>>,
    model: &Model<f32, N>,
) -> Option<NoContactPeak<f32, N>> {
    let off = monitor(model, &SVector::repeat(f32::MAX), &SVector::zeros())?;
    let attach = |s: ServoLoop<f32, N, Only<C, M>, Arm>| s.with_contact(off).ok();
    let servo = replay::build::<_, _, M>(slot, model, Only::<C, M>::KIND, Only, attach)?;
    let mut bench = Bench::new();
    let mut peak = NoContactPeak::new();
    for d in &frames::DESIRED {
        bench.desired = replay::desired(d);
        replay::tick(servo, &mut bench);
        peak.add(servo.contact().residual()).ok()?;
    }
    Some(peak)
}

/// The case of controller `C` at task dimension `M` (module docs: 5 and 6); a result with no
/// ticks if a configuration was refused.
pub fn run<const C: u8, const M: usize>(slot: &mut MaybeUninit<Servo<C, M>>) -> CaseResult {
    let model = &frames::MODEL;
    let refused = CaseResult { controller: C, m: M as u8, ..CaseResult::default() };
    let host = replay::host_torques::<M>().and_then(|h| h.get(usize::from(C) - 1).copied());
    let Some((host, peak)) = host.zip(calibrate(slot, model)) else {
        return refused;
    };
    let on = peak.thresholds(&Margin::rule()).ok().and_then(|th| monitor(model, &th, peak.peak()));
    let Some(on) = on else {
        return refused;
    };
    let attach = |s: ServoLoop<f32, N, Only<C, M>, Arm>| s.with_contact(on).ok();
    replay::run_case::<_, _, M>(slot, model, Only::<C, M>::KIND, Only, attach, host).0
}
