//! The recorded run: a `taskspace-sim` run of controller [`CONTROLLER`] on task [`TASK`]
//! (figure 8, orientation held), seed [`SEED`], on the arm of a [`Source`], logging every
//! servo tick. Out: the measured joint positions of [`FRAMES`] consecutive ticks from
//! [`FIRST_TICK`] on (the sensor frames), the desired task state of those ticks (figure-8
//! point, its velocity and acceleration, the start orientation), and the servo and loop
//! settings of the run, as the firmware needs them.
use super::source::Source;
use super::{CONTROLLER, FIRST_TICK, FRAMES, SEED, TASK};
use taskspace_control::{LoopTiming, Quat};
use taskspace_sim::runner::run::{run, Record, RunSpec};
use taskspace_sim::runner::tasks::{plane, task};

/// What the generator records.
pub(super) struct Recording<const N: usize> {
    pub(super) dt: f64,
    pub(super) cutoff_hz: Option<f64>,
    /// The loop the gains are derived for, in `f32` as the firmware has it.
    pub(super) timing: LoopTiming<f32>,
    /// The servo's frame checks, as in the simulator.
    pub(super) limit_margin: f64,
    pub(super) max_missed: u32,
    pub(super) q_rest: [f64; N],
    pub(super) q: Vec<[f64; N]>,
    /// p, p_dot, p_ddot, quaternion `[w, x, y, z]`.
    pub(super) desired: Vec<[f64; 13]>,
}

/// The loop timing in `f32`, as the firmware has it.
fn timing_f32(t: &LoopTiming<f64>) -> LoopTiming<f32> {
    LoopTiming {
        dt: t.dt as f32,
        delay_ticks: t.delay_ticks as f32,
        actuator_hz: t.actuator_hz as f32,
        actuator_damping: t.actuator_damping as f32,
        velocity_cutoff_hz: t.velocity_cutoff_hz.map(|f| f as f32),
    }
}

/// Runs the simulator on `src` and takes the frames (see the module docs).
pub(super) fn record<const N: usize>(src: &Source<N>) -> Result<Recording<N>, String> {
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
