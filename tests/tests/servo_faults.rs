//! The fault model of the servo loop (the tables of `taskspace_servo::fault`) with the task-space
//! controller 5 on the built-in arm: each detection raises its flag on the tick it happens,
//! each safe behaviour writes the documented torque, and recovery follows the rules; and the
//! controllers through the loop's law interface (`taskspace_law::ControlLaw`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]
use nalgebra::SVector;
use rbd_dynamics::robots::SARCOS_MASTER_ARM;
use rbd_dynamics::{kinematics, rnea, Data, Model};
use spatial_algebra::{Inertia, Mat3, Vec3};
use std::cell::Cell;
use taskspace_control::{Config, ControllerKind, Desired, LoopTiming, Quat, TaskController};
use taskspace_hal::{ActuatorError, Actuators, Clock, SensorError, SensorReading, Sensors};
use taskspace_servo::{Fault, Flags, FrameFault, Output, ServoConfig, ServoLoop, ServoState};

type Law = TaskController<f64, 7, 3>;

struct Bus {
    frame: SensorReading<f64, 7>,
    error: Option<SensorError>,
}

impl Sensors<f64, 7> for Bus {
    fn read(&mut self) -> Result<SensorReading<f64, 7>, SensorError> {
        self.error.map_or(Ok(self.frame), Err)
    }
}

#[derive(Default)]
struct Drive(Vec<[f64; 7]>);

impl Actuators<f64, 7> for Drive {
    fn write(&mut self, tau: &[f64; 7]) -> Result<(), ActuatorError> {
        self.0.push(*tau);
        Ok(())
    }
}

impl Drive {
    fn last(&self) -> SVector<f64, 7> {
        SVector::from(*self.0.last().unwrap())
    }
}

/// A clock that advances by `step` at every read (so a tick "takes" `step`).
struct Stopwatch {
    t: Cell<u64>,
    step: Cell<u64>,
}

impl Clock for Stopwatch {
    fn now_us(&self) -> u64 {
        let t = self.t.get();
        self.t.set(t + self.step.get());
        t
    }
}

const Q0: [f64; 7] = [0.52, 0.17, 0.0, 1.57, 0.0, 0.0, -0.09];

struct Rig {
    servo: ServoLoop<f64, 7, Law>,
    bus: Bus,
    drive: Drive,
    clock: Stopwatch,
    desired: Desired<f64>,
}

impl Rig {
    fn new() -> Self {
        Self::at(Q0)
    }

    /// Engaged at `q` (desired: its hand position), `q_rest = Q0`.
    fn at(q: [f64; 7]) -> Self {
        let model = Model::new(&SARCOS_MASTER_ARM).unwrap();
        let q0 = SVector::from(Q0);
        let law = Law::new(
            ControllerKind::C5,
            Config::high(&model, &q0, &LoopTiming::builtin_hydraulic()),
        )
        .unwrap();
        let cfg = ServoConfig {
            dt: 0.002,
            velocity_cutoff_hz: None,
            tau_max: *model.tau_max(),
            limit_margin: 0.2,
            max_missed: 3,
        };
        let mut data = Data::new();
        kinematics::forward_kinematics(&model, &mut data, &SVector::from(q));
        let desired = Desired::hold(data.oX_ee.trans, Quat::identity());
        let frame = SensorReading { q, valid: [true; 7], sequence: 0, ..SensorReading::default() };
        Rig {
            servo: ServoLoop::new(model, law, cfg).unwrap(),
            bus: Bus { frame, error: None },
            drive: Drive::default(),
            clock: Stopwatch { t: Cell::new(0), step: Cell::new(100) },
            desired,
        }
    }

    /// A fresh frame 2 ms after the last, read 2 ms after the last tick start.
    fn fresh(&mut self) {
        self.bus.frame.sequence += 1;
        self.bus.frame.timestamp_us = u64::from(self.bus.frame.sequence) * 2000;
        self.clock.t.set(self.bus.frame.timestamp_us);
    }

    fn tick(&mut self) -> taskspace_servo::TickReport<taskspace_control::Status, 7> {
        self.servo.tick_timed(&mut self.bus, &mut self.drive, &self.clock, &self.desired)
    }

    fn engaged() -> Self {
        let mut r = Rig::new();
        r.fresh();
        assert_eq!(r.tick().state, ServoState::Running);
        r
    }
}

#[test]
fn bad_values_are_flagged_on_arrival_and_held_over() {
    for (j, v, flag) in [(2, f64::NAN, Flags::NON_FINITE), (3, 9.0, Flags::OUT_OF_RANGE)] {
        let mut r = Rig::engaged();
        let held = r.drive.last();
        r.fresh();
        r.bus.frame.q[j] = v;
        let rep = r.tick();
        assert!(rep.flags.contains(flag), "{:?}", rep.flags);
        assert_eq!(rep.output, Output::Repeat);
        assert_eq!(r.drive.last(), held);
        // Recovery: the next good frame.
        r.fresh();
        r.bus.frame.q[j] = Q0[j];
        let rep = r.tick();
        assert_eq!((rep.state, rep.output), (ServoState::Running, Output::Law));
        assert!(rep.flags.contains(Flags::DROPPED) || rep.flags == Flags::NONE);
    }
}

#[test]
fn frozen_old_and_dropped_frames() {
    let mut r = Rig::engaged();
    // Frozen bus: the same frame again.
    r.clock.t.set(r.clock.t.get() + 2000);
    let rep = r.tick();
    assert!(rep.flags.contains(Flags::STALE));
    assert_eq!(rep.state, ServoState::Degraded { missed: 1, reason: FrameFault::Stale });
    // A frame with a new sequence number but sampled 10 ms before the tick: too old.
    r.fresh();
    r.clock.t.set(r.bus.frame.timestamp_us + 10_000);
    assert!(r.tick().flags.contains(Flags::STALE));
    // Frames skipped on the bus (sequence +3 with only two ticks missed): used, flagged,
    // the velocity differenced over the timestamps (a 3 mm step over 6 ms = 0.5 rad/s).
    r.bus.frame.sequence += 2;
    r.fresh();
    r.bus.frame.q[0] += 0.003;
    let rep = r.tick();
    assert!(rep.flags.contains(Flags::DROPPED), "{:?}", rep.flags);
    assert_eq!(rep.state, ServoState::Running);
    assert!((r.servo.velocity()[0] - 0.003 / 0.008).abs() < 1e-9, "{}", r.servo.velocity()[0]);
    // Read errors: dropped; more than max_missed (3) in a row latch a sensor fault: zero.
    r.bus.error = Some(SensorError::Timeout);
    for k in 0..4 {
        r.clock.t.set(r.clock.t.get() + 2000);
        let rep = r.tick();
        assert!(rep.flags.contains(Flags::DROPPED));
        assert_eq!(matches!(rep.state, ServoState::Faulted(_)), k == 3, "{:?}", rep.state);
    }
    assert_eq!(r.drive.last(), SVector::<f64, 7>::zeros());
    assert_eq!(
        r.servo.state(),
        ServoState::Faulted(Fault::Sensor(FrameFault::Read(SensorError::Timeout)))
    );
}

#[test]
fn overruns_are_flagged_and_persistent_ones_latch_a_hold() {
    let mut r = Rig::engaged();
    // One late start (3 ms after the previous 2 ms tick start): flagged, still running.
    r.fresh();
    r.clock.t.set(r.clock.t.get() + 1000);
    r.bus.frame.timestamp_us += 1000;
    let rep = r.tick();
    assert!(rep.flags.contains(Flags::OVERRUN));
    assert_eq!(rep.state, ServoState::Running);
    // Ticks on time clear it.
    r.fresh();
    assert!(!r.tick().flags.contains(Flags::OVERRUN));
    // Ticks that take 2.5 ms of a 2 ms budget: the sixth in a row latches.
    r.clock.step.set(2500);
    for k in 0..6 {
        r.fresh();
        let rep = r.tick();
        assert!(rep.flags.contains(Flags::OVERRUN));
        assert_eq!(rep.state == ServoState::Faulted(Fault::Overrun), k == 5, "{k}");
    }
    // The hold: gravity compensation and damping (the model is fine), here at rest.
    r.clock.step.set(100);
    r.fresh();
    let rep = r.tick();
    assert_eq!(rep.output, Output::Hold);
    let g = *rnea::gravity(r.servo.model(), &mut Data::new(), &SVector::from(Q0));
    let qd = r.servo.velocity();
    let D = r.servo.faults().damping;
    let want = g - D.component_mul(&qd);
    assert!((r.drive.last() - want).amax() < 1e-9, "{} vs {want}", r.drive.last());
    // Torque off after the hold time (1 s = 500 ticks).
    for _ in 0..500 {
        r.fresh();
        r.tick();
    }
    assert_eq!(r.drive.last(), SVector::<f64, 7>::zeros());
    r.servo.reset();
    r.fresh();
    assert_eq!(r.tick().state, ServoState::Running, "reset recovers");
}

#[test]
fn an_indefinite_model_latches_pure_damping_then_torque_off() {
    let mut r = Rig::engaged();
    // Move a little so that the velocity estimate is not zero.
    r.fresh();
    r.bus.frame.q[1] += 0.002;
    r.tick();
    // The wrist link with a negative rotational inertia: M is not positive definite.
    let mut inertias = *r.servo.model().inertias();
    inertias[6] = Inertia::from_com(0.2, Vec3::zeros(), Mat3::identity() * -0.01);
    r.servo.set_model(r.servo.model().with_inertias_unchecked(inertias));
    r.fresh();
    r.bus.frame.q[1] += 0.002;
    let rep = r.tick();
    assert!(rep.flags.contains(Flags::MODEL_FAULT), "{:?}", rep.flags);
    assert_eq!(rep.state, ServoState::Faulted(Fault::Model));
    let qd = r.servo.velocity();
    assert!(qd.amax() > 0.1);
    let want = -r.servo.faults().damping.component_mul(&qd);
    assert_eq!(rep.output, Output::Hold);
    assert!((r.drive.last() - want).amax() < 1e-12, "pure damping, no gravity term");
    for _ in 0..500 {
        r.fresh();
        r.tick();
    }
    assert_eq!(r.drive.last(), SVector::<f64, 7>::zeros());
    assert_eq!(r.servo.state(), ServoState::Faulted(Fault::Model), "latched");
}

#[test]
fn soft_limits_repel_and_saturation_and_singularity_are_flagged() {
    // Joint 7 (WAA, lower limit -40 deg) 0.02 rad inside its 0.05 rad zone, at rest: the
    // spring adds k (w - d) = 0.03 k, k the law's derived soft-limit stiffness (below the
    // 5 Hz design on the joint's inertia, which has no margin on this arm).
    let m = Model::new(&SARCOS_MASTER_ARM).unwrap();
    let mut q = Q0;
    q[6] = m.q_min()[6] + 0.02;
    let mut plain = Rig::at(q);
    let mut f = *plain.servo.faults();
    f.limit_stiffness = SVector::zeros();
    plain.servo.set_faults(f);
    plain.fresh();
    let rep = plain.tick();
    assert!(rep.flags.contains(Flags::JOINT_LIMIT), "flag even without repulsion");
    let mut r = Rig::at(q);
    r.fresh();
    let rep = r.tick();
    assert!(rep.flags.contains(Flags::JOINT_LIMIT));
    let q0 = SVector::from(Q0);
    let M77 = rbd_dynamics::crba::crba(&m, &mut Data::new(), &q0)[(6, 6)];
    let k = r.servo.faults().limit_stiffness[6];
    assert_eq!(k, r.servo.law().config().joint.klimit[6]);
    let design = (2.0 * std::f64::consts::PI * 5.0).powi(2) * M77;
    assert!(k > 0.0 && k < design, "{k} {design}");
    let extra = r.drive.last() - plain.drive.last();
    assert!((extra[6] - 0.03 * k).abs() < 1e-9, "{extra}");
    assert!(extra.rows(0, 6).amax() < 1e-12, "only the joint in its zone");
    // A target 2 m away: the law saturates and the servo flags it.
    let mut r = Rig::engaged();
    r.desired.p += Vec3::new(2.0, 0.0, 0.0);
    r.fresh();
    let rep = r.tick();
    assert!(rep.flags.contains(Flags::SATURATED), "{:?}", rep.flags);
    for i in 0..7 {
        assert!(r.drive.last()[i].abs() <= m.tau_max()[i]);
    }
    // The straight arm (elbow at 0): the position Jacobian loses rank; damped, flagged.
    let mut r = Rig::at([0.0; 7]);
    r.fresh();
    let rep = r.tick();
    assert!(rep.flags.contains(Flags::DAMPED), "{:?} {:?}", rep.flags, rep.law);
    assert!(r.drive.last().iter().all(|x| x.is_finite()));
}

#[test]
fn a_stuck_encoder_is_rejected_then_latched_and_a_dithering_one_is_not() {
    let count = 2.0 * std::f64::consts::PI / 65536.0;
    for stuck_joint in [None, Some(2)] {
        let mut r = Rig::engaged();
        let mut f = *r.servo.faults();
        f.stuck_frames = 10;
        r.servo.set_faults(f);
        let mut flagged = None;
        for k in 0..40 {
            r.fresh();
            // Noise of about one count on every joint, except the stuck one.
            for i in 0..7 {
                let dither = [0.0, count, -count][(k + i) % 3];
                r.bus.frame.q[i] = if stuck_joint == Some(i) { Q0[i] } else { Q0[i] + dither };
            }
            let rep = r.tick();
            if rep.flags.contains(Flags::STUCK) && flagged.is_none() {
                flagged = Some(k);
            }
        }
        match stuck_joint {
            None => {
                assert_eq!(flagged, None);
                assert_eq!(r.servo.state(), ServoState::Running);
            }
            Some(j) => {
                // Frames 0..=9 repeat the reading the engaging frame already had: the 10th
                // identical one (k = 8) is rejected, then three more are tolerated.
                assert_eq!(flagged, Some(8));
                let want = Fault::Sensor(FrameFault::Stuck(j));
                assert_eq!(r.servo.state(), ServoState::Faulted(want));
                assert_eq!(r.drive.last(), SVector::<f64, 7>::zeros());
            }
        }
    }
}

#[test]
fn task_controller_runs_in_the_loop() {
    let model = Model::new(&SARCOS_MASTER_ARM).unwrap();
    let q0 = SVector::<f64, 7>::from([0.5, 0.2, 0.0, 1.5, 0.0, 0.0, 0.0]);
    let law = TaskController::<f64, 7, 3>::new(
        ControllerKind::C7,
        Config::high(&model, &q0, &LoopTiming::builtin_hydraulic()),
    )
    .unwrap();
    let cfg = ServoConfig {
        dt: 0.002,
        velocity_cutoff_hz: Some(40.0),
        tau_max: *model.tau_max(),
        limit_margin: 0.1,
        max_missed: 2,
    };
    let mut s = ServoLoop::new(model, law, cfg).unwrap();
    let mut data = Data::new();
    kinematics::forward_kinematics(&model, &mut data, &q0);
    let desired = Desired::hold(data.oX_ee.trans, Quat::identity());
    let frame =
        SensorReading { q: q0.into(), valid: [true; 7], sequence: 1, ..SensorReading::default() };
    let mut bus = Bus { frame, error: None };
    let mut drive = Drive::default();
    let r = s.tick(&mut bus, &mut drive, &desired);
    assert_eq!(r.state, ServoState::Running);
    let g = *rnea::gravity(&model, &mut data, &q0);
    // Holding still at the desired point and at q_rest: controller 7 (C + g in joint space)
    // commands exactly the gravity torque.
    let tau = drive.last();
    for i in 0..7 {
        assert!((tau[i] - g[i]).abs() < 1e-6, "joint {i}: {} vs {}", tau[i], g[i]);
    }
}
