//! The servo loop around a joint-space PD law with fake sensors and actuators: the fault
//! state machine, one-tick behaviour, saturation, velocity estimate, and the configurations
//! it refuses. (The task-space controllers in the loop: `tests/tests/servo_*.rs` of the
//! workspace's tests crate, which depends on both.)
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]
use nalgebra::SVector;
use rbd_dynamics::robots::SARCOS_MASTER_ARM;
use rbd_dynamics::{rnea, Data, Model};
use taskspace_hal::{ActuatorError, Actuators, SensorError, SensorReading, Sensors};
use taskspace_servo::testing::Pd;
use taskspace_servo::{Fault, FrameFault, ServoConfig, ServoConfigError, ServoLoop, ServoState};

struct FakeSensors {
    frame: SensorReading<f64, 7>,
    error: Option<SensorError>,
}

impl Sensors<f64, 7> for FakeSensors {
    fn read(&mut self) -> Result<SensorReading<f64, 7>, SensorError> {
        match self.error {
            Some(e) => Err(e),
            None => Ok(self.frame),
        }
    }
}

#[derive(Default)]
struct FakeActuators {
    last: [f64; 7],
    fail: bool,
}

impl Actuators<f64, 7> for FakeActuators {
    fn write(&mut self, tau: &[f64; 7]) -> Result<(), ActuatorError> {
        self.last = *tau;
        if self.fail {
            Err(ActuatorError::Bus)
        } else {
            Ok(())
        }
    }
}

/// The loop around `tau = g(q) + K_p (q_d - q) - K_d qd` (a switch reports an unhealthy
/// status).
fn setup() -> (ServoLoop<f64, 7, Pd<f64>>, FakeSensors, FakeActuators, SVector<f64, 7>) {
    let model = Model::new(&SARCOS_MASTER_ARM).unwrap();
    let cfg = ServoConfig {
        dt: 0.002,
        velocity_cutoff_hz: None,
        tau_max: *model.tau_max(),
        limit_margin: 0.1,
        max_missed: 2,
    };
    let q0 = SVector::<f64, 7>::from([0.5, 0.2, 0.0, 1.5, 0.0, 0.0, 0.0]);
    let frame =
        SensorReading { q: q0.into(), valid: [true; 7], sequence: 1, ..SensorReading::default() };
    let servo = ServoLoop::new(model, Pd::new(100.0, 5.0), cfg).unwrap();
    (servo, FakeSensors { frame, error: None }, FakeActuators::default(), q0)
}

#[test]
fn an_invalid_configuration_builds_no_loop() {
    let model = Model::new(&SARCOS_MASTER_ARM).unwrap();
    for f in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let cfg = ServoConfig {
            dt: 0.002,
            velocity_cutoff_hz: Some(f),
            tau_max: *model.tau_max(),
            limit_margin: 0.1,
            max_missed: 2,
        };
        let law = Pd::new(100.0, 5.0);
        assert_eq!(
            ServoLoop::new(model, law, cfg).err(),
            Some(ServoConfigError::VelocityCutoff),
            "{f}"
        );
    }
    // Torque limits other than the model's: refused, naming the joint.
    let mut cfg = ServoConfig {
        dt: 0.002,
        velocity_cutoff_hz: None,
        tau_max: *model.tau_max(),
        limit_margin: 0.1,
        max_missed: 2,
    };
    cfg.tau_max[3] *= 0.5;
    let e = ServoLoop::new(model, Pd::new(100.0, 5.0), cfg).err();
    assert_eq!(e, Some(ServoConfigError::TorqueLimit(3)));
    assert!(e.is_some_and(|e| e.to_string().contains("joint 3")));
}

#[test]
fn engages_on_the_first_valid_frame_and_holds_gravity() {
    let (mut s, mut sen, mut act, q0) = setup();
    assert_eq!(s.state(), ServoState::Init);
    sen.error = Some(SensorError::NotReady);
    let r = s.tick(&mut sen, &mut act, &q0);
    assert_eq!(r.state, ServoState::Init);
    assert_eq!(act.last, [0.0; 7], "safe torque before the first frame");
    sen.error = None;
    let r = s.tick(&mut sen, &mut act, &q0);
    assert_eq!(r.state, ServoState::Running);
    assert_eq!(s.law().engaged, 1);
    let mut data = Data::new();
    let g = *rnea::gravity(s.model(), &mut data, &q0);
    for i in 0..7 {
        assert!((act.last[i] - g[i]).abs() < 1e-12);
    }
}

#[test]
fn velocity_is_the_difference_of_fresh_frames() {
    let (mut s, mut sen, mut act, q0) = setup();
    s.tick(&mut sen, &mut act, &q0);
    sen.frame.q[3] += 0.004;
    sen.frame.sequence = 2;
    s.tick(&mut sen, &mut act, &q0);
    assert!((s.velocity()[3] - 2.0).abs() < 1e-9, "0.004 rad in 2 ms");
}

#[test]
fn stale_frames_degrade_then_fault_and_reset_recovers() {
    let (mut s, mut sen, mut act, q0) = setup();
    s.tick(&mut sen, &mut act, &q0);
    let held = act.last;
    // Same sequence number again: stale.
    let r = s.tick(&mut sen, &mut act, &q0);
    assert_eq!(r.state, ServoState::Degraded { missed: 1, reason: FrameFault::Stale });
    assert_eq!(act.last, held, "the last good command is held");
    // A fresh frame recovers, and the velocity is differenced over the whole gap (4 ms).
    sen.frame.sequence = 2;
    sen.frame.q[0] += 0.004;
    assert_eq!(s.tick(&mut sen, &mut act, &q0).state, ServoState::Running);
    assert!((s.velocity()[0] - 1.0).abs() < 1e-9);
    // Three bad frames in a row (max_missed = 2): latched fault, zero torque.
    for k in 0..3 {
        let r = s.tick(&mut sen, &mut act, &q0);
        if k < 2 {
            assert!(matches!(r.state, ServoState::Degraded { .. }));
        } else {
            assert_eq!(r.state, ServoState::Faulted(Fault::Sensor(FrameFault::Stale)));
        }
    }
    assert_eq!(act.last, [0.0; 7]);
    sen.frame.sequence = 3;
    assert!(matches!(s.tick(&mut sen, &mut act, &q0).state, ServoState::Faulted(_)), "latched");
    s.reset();
    sen.frame.sequence = 4;
    assert_eq!(s.tick(&mut sen, &mut act, &q0).state, ServoState::Running);
    assert_eq!(s.law().engaged, 2, "re-engaged after reset");
}

#[test]
fn bad_values_are_named() {
    let cases: [(usize, f64, bool, FrameFault); 3] = [
        (2, f64::NAN, true, FrameFault::NonFinite(2)),
        (4, 10.0, true, FrameFault::OutOfRange(4)),
        (5, 0.0, false, FrameFault::Invalid(5)),
    ];
    for (j, v, valid, expected) in cases {
        let (mut s, mut sen, mut act, q0) = setup();
        s.tick(&mut sen, &mut act, &q0);
        sen.frame.sequence = 2;
        sen.frame.q[j] = v;
        sen.frame.valid[j] = valid;
        let r = s.tick(&mut sen, &mut act, &q0);
        assert_eq!(r.state, ServoState::Degraded { missed: 1, reason: expected });
    }
    let (mut s, mut sen, mut act, q0) = setup();
    s.tick(&mut sen, &mut act, &q0);
    sen.error = Some(SensorError::Bus);
    let r = s.tick(&mut sen, &mut act, &q0);
    assert_eq!(
        r.state,
        ServoState::Degraded { missed: 1, reason: FrameFault::Read(SensorError::Bus) }
    );
}

#[test]
fn saturation_controller_and_actuator_faults() {
    let (mut s, mut sen, mut act, q0) = setup();
    let far = q0 + SVector::repeat(3.0);
    let r = s.tick(&mut sen, &mut act, &far);
    assert!(r.saturated.iter().all(|&x| x), "{:?}", act.last);
    for i in 0..7 {
        assert_eq!(act.last[i].abs(), s.model().tau_max()[i]);
    }
    // The limits are the model's: a replacement model brings its own.
    let mut spec = SARCOS_MASTER_ARM;
    for j in spec.joints.iter_mut() {
        j.tau_max *= 0.5;
    }
    let half = Model::new(&spec).unwrap();
    s.set_model(half);
    sen.frame.sequence = 2;
    let r = s.tick(&mut sen, &mut act, &far);
    assert!(r.saturated.iter().all(|&x| x));
    for i in 0..7 {
        assert_eq!(act.last[i].abs(), half.tau_max()[i]);
    }
    s.law_mut().fail = true;
    sen.frame.sequence = 3;
    assert_eq!(s.tick(&mut sen, &mut act, &q0).state, ServoState::Faulted(Fault::Controller));
    assert_eq!(act.last, [0.0; 7]);
    let (mut s, mut sen, mut act, q0) = setup();
    act.fail = true;
    assert_eq!(
        s.tick(&mut sen, &mut act, &q0).state,
        ServoState::Faulted(Fault::Actuator(ActuatorError::Bus))
    );
}
