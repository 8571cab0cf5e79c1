//! Running the scenarios: one on the rig with its hook, and the measures of its outcome
//! from the hook's per-tick records; all of them for one controller, the fault-free one
//! first; all of them for every controller of the options.
use super::inject::{Inject, Row};
use super::link::LossyLink;
use super::outcome::{FaultOptions, Outcome, RECOVERY_SLACK};
use super::scenario::{
    scenarios, Exception, Injection, Scenario, OUTAGE_TORQUE_RATE, OUTAGE_WATCHDOG, STUCK_FRAMES,
};
use super::wall::monitor;
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use crate::emulator::perturb::with_payload;
use crate::rig::probe::Probe;
use crate::rig::Rig;
use crate::runner::run::controller_config;
use crate::runner::tasks::{task, Task};
use taskspace_contact::NoContactPeak;
use taskspace_control::{ControllerKind, TaskController};
use taskspace_servo::{CollisionMonitor, Flags, LinkQuality, ServoState};

/// Compute time of a tick on time (us): well within the budget.
pub const NOMINAL_COMPUTE_US: u64 = 50;

/// Runs one scenario under `controller` on `arm`; `baseline_peak` is the fault-free run's
/// peak error (for recovery).
pub fn run<const N: usize>(
    sc: &Scenario,
    controller: u8,
    o: &FaultOptions,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
    baseline_peak: f64,
) -> Result<Outcome, String> {
    let t = task(o.task, cfg).ok_or_else(|| format!("no task {}", o.task))?;
    let kind = ControllerKind::from_number(controller)
        .ok_or_else(|| format!("no controller {controller}"))?;
    if t.orientation {
        run_m::<N, 6>(sc, o, cfg, arm, &t, kind, baseline_peak)
    } else {
        run_m::<N, 3>(sc, o, cfg, arm, &t, kind, baseline_peak)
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
    // The collision scenario's thresholds: over the residual of a contact-free run.
    let contact = match sc.injection {
        Injection::Wall(_) => {
            let free = Scenario { injection: Injection::None, expect: None, ..*sc };
            let calibration = monitor(cfg.servo_dt(), None)?;
            let o_free = FaultOptions { seed: o.seed.wrapping_add(1), ..o.clone() };
            let (_, peak) = run_rig::<N, M>(
                &free,
                &o_free,
                cfg,
                arm,
                task,
                kind,
                f64::INFINITY,
                Some(calibration),
            )?;
            Some(monitor(cfg.servo_dt(), Some(&peak))?)
        }
        _ => None,
    };
    run_rig::<N, M>(sc, o, cfg, arm, task, kind, baseline_peak, contact).map(|(out, _)| out)
}

/// One run of `sc` with the collision monitor `contact` (`None`: off); the outcome and the
/// monitor's residual peak after the settling.
fn run_rig<const N: usize, const M: usize>(
    sc: &Scenario,
    o: &FaultOptions,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
    task: &Task,
    kind: ControllerKind,
    baseline_peak: f64,
    contact: Option<CollisionMonitor<f64, N>>,
) -> Result<(Outcome, NoContactPeak<f64, N>), String> {
    let model = arm.truth;
    let ccfg = controller_config(&model, &arm.q0, task.gains, cfg, kind)?;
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
    let link = (sc.injection == Injection::LossyLink)
        .then(|| LossyLink::derive(&ccfg, &model, &arm.q0, cfg, &OUTAGE_WATCHDOG));
    if matches!(sc.injection, Injection::Outage | Injection::LossyLink) {
        faults.watchdog = Some(OUTAGE_WATCHDOG);
        faults.torque_rate = Some(nalgebra::SVector::repeat(OUTAGE_TORQUE_RATE));
        faults.link_quality = link.map(|l| l.quality);
    }
    rig.servo.set_faults(faults);
    rig.servo.set_contact(contact).map_err(|e| format!("servo configuration rejected: {e}"))?;
    let settle = cfg.ticks(cfg.settle_time);
    let total = settle + cfg.ticks(o.duration.min(task.pattern.duration()));
    let inject = (settle + cfg.ticks(o.inject_at), settle + cfg.ticks(o.inject_at + sc.duration));
    let mut hook =
        Inject::new(sc, cfg, arm, task, settle, inject, total.max(0) as usize).with_link(link);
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
    let since: Vec<Row> = rows.into_iter().filter(|r| r.tp >= t_inject - 1e-9).collect();
    let link = link.map(|l| l.check(&since, cfg.servo_dt()));
    let outcome = Outcome {
        scenario: *sc,
        controller: kind.number(),
        exception: sc.exception(kind).or(out_of_run(sc, o, cfg.servo_dt())),
        detect_time,
        peak_torque: hook.peak_torque,
        peak_ratio: hook.peak_ratio,
        max_error,
        recovery,
        latched,
        non_finite: hook.non_finite || rig.servo.law().non_finite,
        seen: hook.seen,
        link,
    };
    Ok((outcome, hook.residual_peak))
}

/// Why the collision scenario does not apply to a run too short for the reference to
/// reach the wall.
const WALL_OUT_OF_RUN: &str = "the run ends before the reference reaches the wall";
/// Why the lossy-link scenario does not apply to a run too short for the law to re-engage.
const LINK_OUT_OF_RUN: &str = "the run ends before the law can re-engage on the good link";

/// [`WALL_OUT_OF_RUN`] when the run ends before the collision's deadline,
/// [`LINK_OUT_OF_RUN`] before the lossy link's re-engagement deadline (servo period `tick`).
fn out_of_run(sc: &Scenario, o: &FaultOptions, tick: f64) -> Option<Exception> {
    let reason = match sc.injection {
        Injection::Wall(_) if o.inject_at + sc.deadline > o.duration => WALL_OUT_OF_RUN,
        Injection::LossyLink => {
            let w = LinkQuality::WINDOW.max(OUTAGE_WATCHDOG.recovery_frames);
            if o.inject_at + sc.duration + f64::from(w) * tick <= o.duration {
                return None;
            }
            LINK_OUT_OF_RUN
        }
        _ => return None,
    };
    Some(Exception::NotApplicable(reason))
}

/// Runs every scenario under `controller` on `arm` (the fault-free one first, for the
/// recovery tolerance).
pub fn run_controller<const N: usize>(
    controller: u8,
    o: &FaultOptions,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
) -> Result<Vec<Outcome>, String> {
    let all = scenarios(cfg);
    let Some((first, rest)) = all.split_first() else { return Ok(Vec::new()) };
    let base = run(first, controller, o, cfg, arm, f64::INFINITY)?;
    let peak = base.max_error;
    let mut out = vec![Outcome { recovery: Some(0.0), ..base }];
    for sc in rest {
        out.push(run(sc, controller, o, cfg, arm, peak)?);
    }
    Ok(out)
}

/// Runs every scenario under every controller of `o`, controller by controller.
pub fn run_all<const N: usize>(
    o: &FaultOptions,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
) -> Result<Vec<Outcome>, String> {
    let mut out = Vec::new();
    for &c in &o.controllers {
        out.extend(run_controller(c, o, cfg, arm)?);
    }
    Ok(out)
}
