//! One processor-in-the-loop run: the emulated arm of `taskspace-sim` on the host, a
//! [`Controller`] on the other end of a faulty [`Channel`] pair, lockstep, one bus cycle
//! per servo period.
//!
//! Per tick `k` (the timeline of `taskspace_sim::rig`): the sensors sample the plant
//! at `t_k`; the arm side sends a setpoint frame (the task's reference at `t_k`, the mode
//! selecting controller and gains) and a sensor frame (`counts = round(q_meas / res)`,
//! load-cell torques, all joints valid), each through the down channel; the controller
//! answers one command frame, through the up channel; the plant integrates over
//! `[t_k, t_k+1)` under the previously applied command, then this tick's command, if the
//! arm side accepts it, becomes the applied one. The arm side (the drives) accepts a
//! command only if it decodes (COBS, length, CRC), answers this tick's sensor frame
//! (`ack`; 0: the controller had no reading this tick and holds), is enabled or zero from
//! an engaged node (not `Init`),
//! and is finite and within `tau_max`; otherwise it keeps
//! the last accepted command, which is what a valve driver's hold does. The drives then
//! limit the rate of the torque they apply against the torque they applied last
//! ([`taskspace_hal::Slew`], the node's `torque_rate`), whatever was accepted, and report
//! it in the next sensor frame (`tau_applied`); they start from the plant's actuator torque.
//!
//! Checks on every decoded command, refused or not: finite, and its largest
//! `|tau_i| / tau_max_i`; on the applied torque, its change per period per joint (reported
//! as a rate, N m/s); on every accepted command, the step from the previous accepted
//! command (informative: the drives' limit makes it harmless). RMS position error:
//! over the task's window, as in `taskspace-sim`, from the plant's true pose. A position
//! error above `divergence_m` (or not finite) ends the run early with
//! [`PilResult::diverged`] set: the run still reports.
use crate::channel::{Channel, PerDirection};
use crate::controller::{Controller, TORQUE_RATE};
use rbd_dynamics::{robots::SARCOS_MASTER_ARM, Model};
use taskspace_control::Quat;
use taskspace_hal::Slew;
use taskspace_servo::{Flags, ServoState};
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::{SimConfig, BUILTIN_N as N};
use taskspace_sim::emulator::plant::Plant;
use taskspace_sim::emulator::sensors::SimSensors;
use taskspace_sim::runner::tasks::{plane, task, Gains};
use taskspace_wire::{
    encode_frame, CommandFrame, Deframer, LinkStats, SensorFrame, SetpointFrame, MAX_PAYLOAD,
    MAX_WIRE,
};

/// One run to do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PilSpec {
    /// Controller 1-8.
    pub controller: u8,
    /// Task 1-8.
    pub task: u8,
    /// Noise and fault seed.
    pub seed: u64,
    /// Probability of dropping a frame, per direction.
    pub drop: PerDirection,
    /// Probability of corrupting a frame, per direction.
    pub corrupt: PerDirection,
    /// An outage: every frame of both directions dropped over `[start, start + length)`
    /// (pattern time, s).
    pub burst: Option<(f64, f64)>,
    /// Stop after this much pattern time (s).
    pub max_time: Option<f64>,
}

/// One logged tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// Time since the start (s).
    pub t: f64,
    /// Position error norm (m).
    pub e_p: f64,
    /// The command applied from this tick on (N m).
    pub tau: [f64; N],
    /// Servo state code of the accepted command (255: none accepted this tick).
    pub state: u8,
    /// Command bits of the accepted command.
    pub bits: u8,
    /// Fates of setpoint, sensor and command frame ([`crate::channel::Fate::code`]).
    pub fates: [u8; 3],
}

/// What a run measured.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PilResult {
    /// RMS position error over the window (m).
    pub rms_position: f64,
    /// Ticks run.
    pub ticks: u64,
    /// Down channel: setpoint and sensor frames (delivered, dropped, corrupted).
    pub down: [u64; 3],
    /// Up channel: command frames (delivered, dropped, corrupted).
    pub up: [u64; 3],
    /// The arm side's decoding of the command frames.
    pub arm_rx: LinkStats,
    /// Decoded commands refused (an `ack` of an older sensor frame, non-finite, over the
    /// limit, disabled and non-zero).
    pub arm_refused: u64,
    /// Accepted commands with a non-finite torque (must be 0).
    pub non_finite: u64,
    /// Largest `|tau_i| / tau_max_i` of the finite decoded commands, accepted or refused:
    /// above 1 the node sent a torque over the limit (which the arm refuses).
    pub peak_ratio: f64,
    /// Largest rate of the applied torque, any joint, per period (N m/s).
    pub max_rate: f64,
    /// Largest torque rate between consecutive accepted commands, any joint, over the
    /// periods between them (N m/s).
    pub command_rate: f64,
    /// Why and when the run ended early: the arm diverged (`None`: it ran to the end).
    pub diverged: Option<String>,
    /// Ticks whose accepted command was a hold (the [`CommandFrame::HOLD`] bit).
    pub hold_ticks: u64,
    /// Ticks whose accepted command had the watchdog bit.
    pub watchdog_ticks: u64,
    /// Ticks whose accepted command had the link-quality monitor's flag.
    pub link_poor_ticks: u64,
    /// The servo state code of the last accepted command.
    pub last_state: u8,
    /// Bytes on the wire per cycle: down, up.
    pub wire_bytes: (usize, usize),
    /// Per-tick log.
    pub log: Vec<Row>,
}

fn wire(payload: &[u8]) -> Result<Vec<u8>, String> {
    let mut out = [0u8; MAX_WIRE];
    let n = encode_frame(payload, &mut out).map_err(|e| format!("encoding: {e:?}"))?;
    Ok(out[..n].to_vec())
}

/// The wire bytes of the end-of-run cycle (a setpoint with mode [`SetpointFrame::END`]).
pub fn end_cycle() -> Result<Vec<u8>, String> {
    let mut p = [0u8; MAX_PAYLOAD];
    let end = SetpointFrame {
        mode: SetpointFrame::END,
        quat: [1.0, 0.0, 0.0, 0.0],
        ..Default::default()
    };
    let n = end.encode(&mut p).map_err(|e| format!("{e:?}"))?;
    let mut bytes = wire(&p[..n])?;
    bytes.push(0);
    Ok(bytes)
}

/// Runs `spec` against `controller`.
pub fn run(
    spec: &PilSpec,
    cfg: &SimConfig<N>,
    controller: &mut dyn Controller,
) -> Result<PilResult, String> {
    let task = task(spec.task, cfg).ok_or_else(|| format!("no task {}", spec.task))?;
    if !(1..=8).contains(&spec.controller) {
        return Err(format!("no controller {}", spec.controller));
    }
    let arm = Arm::builtin(cfg)?;
    let plane = plane(&arm);
    let tau_max =
        *Model::<f64, N>::new(&SARCOS_MASTER_ARM).map_err(|e| format!("{e:?}"))?.tau_max();
    let dt = cfg.servo_dt();
    let res = cfg.sensors.resolution;
    if !(res > 0.0) {
        return Err("the link carries encoder counts: the sensors need a resolution".into());
    }
    let mut sensors = SimSensors::<N>::new(cfg.sensors, spec.seed);
    let mut plant = Plant::new(arm.truth, cfg.friction, cfg.actuators, cfg.plant_dt(), arm.q0);
    plant.stops = Some(arm.stops);
    let mut applied = plant.actuators.tau;
    let mut accepted = applied;
    let mut drives = Slew::new(applied, [f64::from(TORQUE_RATE) * dt; N]);
    let quat_d = Quat::from_rotation_matrix(&arm.oR_ee0);
    let mode =
        spec.controller | if task.gains == Gains::Low { SetpointFrame::LOW_GAINS } else { 0 };
    let (mut down, mut up) = (
        Channel::new(spec.seed, 1, spec.drop.down, spec.corrupt.down),
        Channel::new(spec.seed, 2, spec.drop.up, spec.corrupt.up),
    );
    let mut rx = Deframer::<MAX_PAYLOAD>::new();

    let ticks_of = |s: f64| (s * cfg.servo_rate_hz).round() as i64;
    let settle = ticks_of(cfg.settle_time);
    let (w0, w1) = task.pattern.window();
    let (w0, w1) = (settle + ticks_of(w0), settle + ticks_of(w1));
    let mut total = settle + ticks_of(task.pattern.duration());
    if let Some(m) = spec.max_time {
        total = total.min(settle + ticks_of(m.max(0.0)));
    }
    let w1 = w1.min(total);
    let mut out = PilResult { last_state: 255, ..PilResult::default() };
    let (mut sum, mut count) = (0.0, 0usize);
    let mut payload = [0u8; MAX_PAYLOAD];
    let mut last_accepted: Option<([f64; N], i64)> = None;
    for k in 0..total {
        let t = k as f64 * dt;
        let tp = (k - settle) as f64 * dt;
        let r = plane.to_world(&task.pattern.at(tp));
        let (p, _) = plant.ee_pose();
        let e_p = (r.p - p).norm();
        if (w0..w1).contains(&k) {
            sum += e_p * e_p;
            count += 1;
        }
        let q_true: [f64; N] = plant.q.into();
        sensors.sample(&q_true, &plant.actuators.tau, (k as u64) * 2000);
        let f = sensors.frame();
        let f32s = |v: &nalgebra::Vector3<f64>| [v.x as f32, v.y as f32, v.z as f32];
        let setpoint = SetpointFrame {
            sequence: k as u32,
            mode,
            p: f32s(&r.p),
            quat: [quat_d.w as f32, quat_d.x as f32, quat_d.y as f32, quat_d.z as f32],
            p_dot: f32s(&r.v),
            w: [0.0; 3],
            p_ddot: f32s(&r.a),
            w_dot: [0.0; 3],
        };
        let sensor = SensorFrame::<N> {
            sequence: f.sequence,
            counts: f.q.map(|q| (q / res).round() as i32),
            tau: f.tau_measured.map(|x| x as f32),
            tau_applied: applied.map(|x| x as f32),
            status: 0x7f | if f.has_torque { SensorFrame::<N>::TORQUE_VALID } else { 0 },
        };
        let outage = spec.burst.is_some_and(|(s, l)| tp >= s && tp < s + l);
        let mut bytes = Vec::with_capacity(2 * MAX_WIRE);
        let n = setpoint.encode(&mut payload).map_err(|e| format!("{e:?}"))?;
        let w_set = wire(&payload[..n])?;
        let f_set = down.pass(&w_set, outage, &mut bytes);
        let n = sensor.encode(&mut payload).map_err(|e| format!("{e:?}"))?;
        let w_sen = wire(&payload[..n])?;
        let f_sen = down.pass(&w_sen, outage, &mut bytes);
        let reply = controller.exchange(&bytes)?;
        let mut got = Vec::with_capacity(MAX_WIRE);
        let f_cmd = up.pass(&reply, outage, &mut got);
        out.wire_bytes = (w_set.len() + w_sen.len(), reply.len());

        let mut row = Row {
            t,
            e_p,
            tau: applied,
            state: 255,
            bits: 0,
            fates: [f_set.code(), f_sen.code(), f_cmd.code()],
        };
        let mut decoded = None;
        for b in &got {
            if let Some(r) = rx.push(*b) {
                let c = r.and_then(CommandFrame::<N>::decode);
                out.arm_rx.record(&c);
                decoded = c.ok();
            }
        }
        if let Some(c) = decoded {
            let finite = c.tau.iter().all(|x| x.is_finite());
            let within = c.tau.iter().zip(tau_max.iter()).all(|(x, m)| f64::from(x.abs()) <= *m);
            // Torque off (disabled, zero) from a node that has engaged; from one that has not
            // (`Init`) it is no decision to take the torque off a held arm.
            let enabled = c.bits & CommandFrame::<N>::ENABLE != 0
                || (c.tau.iter().all(|x| *x == 0.0) && c.state != ServoState::CODE_INIT);
            out.non_finite += u64::from(!finite);
            if finite {
                for (x, m) in c.tau.iter().zip(tau_max.iter()) {
                    out.peak_ratio = out.peak_ratio.max(f64::from(x.abs()) / m);
                }
            }
            let fresh = c.ack == 0 || c.ack == sensor.sequence;
            if fresh && finite && within && enabled {
                let tau = c.tau.map(f64::from);
                for i in 0..N {
                    // Per controller tick: commands lost in between span several periods.
                    if let Some((prev, k_prev)) = last_accepted {
                        let span = (k - k_prev).max(1) as f64 * dt;
                        out.command_rate = out.command_rate.max((tau[i] - prev[i]).abs() / span);
                    }
                }
                last_accepted = Some((tau, k));
                accepted = tau;
                row.state = c.state;
                row.bits = c.bits;
                out.last_state = c.state;
                out.hold_ticks += u64::from(c.bits & CommandFrame::<N>::HOLD != 0);
                out.watchdog_ticks += u64::from(c.bits & CommandFrame::<N>::WATCHDOG != 0);
                out.link_poor_ticks += u64::from(c.flags & Flags::LINK_POOR.0 != 0);
            } else {
                out.arm_refused += 1;
            }
        }
        for _ in 0..cfg.substeps.max(1) {
            plant.step(&applied);
        }
        let next = drives.step(Some(&accepted));
        for (a, b) in next.iter().zip(applied.iter()) {
            out.max_rate = out.max_rate.max((a - b).abs() / dt);
        }
        applied = next;
        row.tau = applied;
        out.log.push(row);
        out.ticks += 1;
        if !e_p.is_finite() || e_p > cfg.divergence_m {
            out.diverged = Some(format!("diverged at t = {tp:.3} s (error {e_p:.3} m)"));
            break;
        }
    }
    out.down = [down.delivered, down.dropped, down.corrupted];
    out.up = [up.delivered, up.dropped, up.corrupted];
    out.rms_position = (sum / count.max(1) as f64).sqrt();
    Ok(out)
}
