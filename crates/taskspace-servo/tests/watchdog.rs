//! The command watchdog and the torque-rate limit: a 100 ms outage engages the safe hold
//! (gravity and damping), a run of good frames re-engages the law, an outage longer than
//! the hold time latches a sensor fault, and no tick, through every transition, changes a
//! torque by more than the rate limit allows.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use nalgebra::SVector;
use rbd_dynamics::robots::SARCOS_MASTER_ARM;
use rbd_dynamics::{rnea, Data, Model};
use taskspace_hal::{ActuatorError, Actuators, SensorError, SensorReading, Sensors};
use taskspace_servo::testing::Pd;
use taskspace_servo::{
    Fault, Flags, FrameFault, Output, ServoConfig, ServoLoop, ServoState, Watchdog,
};

const DT: f64 = 0.002;
const RATE: f64 = 1000.0; // N m/s

struct Bus {
    frame: SensorReading<f64, 7>,
    up: bool,
}

impl Sensors<f64, 7> for Bus {
    fn read(&mut self) -> Result<SensorReading<f64, 7>, SensorError> {
        self.frame.sequence += 1;
        if self.up {
            Ok(self.frame)
        } else {
            Err(SensorError::Timeout)
        }
    }
}

struct Drives([f64; 7]);

impl Actuators<f64, 7> for Drives {
    fn write(&mut self, tau: &[f64; 7]) -> Result<(), ActuatorError> {
        self.0 = *tau;
        Ok(())
    }
}

/// The loop around `tau = g(q) + K_p (q_d - q) - K_d qd`, declaring joint damping for the
/// hold.
fn rig() -> (ServoLoop<f64, 7, Pd<f64>>, Bus, SVector<f64, 7>) {
    let model = Model::new(&SARCOS_MASTER_ARM).unwrap();
    let config = ServoConfig {
        dt: DT,
        velocity_cutoff_hz: Some(40.0),
        tau_max: *model.tau_max(),
        limit_margin: 0.2,
        max_missed: 5,
    };
    let mut servo = ServoLoop::new(model, Pd::new(400.0, 20.0).with_damping(5.0), config).unwrap();
    let mut faults = *servo.faults();
    faults.watchdog = Some(Watchdog { time: 0.01, recovery_frames: 10 });
    faults.torque_rate = Some(SVector::repeat(RATE));
    servo.set_faults(faults);
    let q0 = SVector::from([0.5, 0.2, 0.0, 1.5, 0.0, 0.0, 0.0]);
    let frame = SensorReading {
        q: q0.into(),
        tau_measured: [0.0; 7],
        has_torque: false,
        sequence: 0,
        timestamp_us: 0,
        valid: [true; 7],
    };
    (servo, Bus { frame, up: true }, q0)
}

#[test]
fn an_outage_is_held_and_recovered_without_a_torque_step() {
    let (mut servo, mut bus, q0) = rig();
    let mut drives = Drives([0.0; 7]);
    let (mut prev, mut worst) = ([0.0; 7], 0.0_f64);
    let mut states = Vec::new();
    // 0.5 s up, 100 ms (50 ticks) down, 0.5 s up; the target 0.1 rad away on joint 4.
    let target = q0 + SVector::from([0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0]);
    for k in 0..550 {
        bus.up = !(250..300).contains(&k);
        let r = servo.tick(&mut bus, &mut drives, &target);
        for i in 0..7 {
            assert!(drives.0[i].is_finite());
            worst = worst.max((drives.0[i] - prev[i]).abs() / DT);
        }
        prev = drives.0;
        states.push((k, r.state, r.output, r.flags));
    }
    assert!(worst <= RATE * (1.0 + 1e-9), "largest torque rate {worst} N m/s");
    // Engaging from zero torque is rate limited too: gravity is reached over many ticks.
    assert!(states[1].3.contains(Flags::RATE_LIMITED));
    // The last command repeated for 4 ticks, then (at 10 ms without a frame) the watchdog's hold.
    assert!(matches!(states[250].1, ServoState::Degraded { missed: 1, .. }));
    assert!(matches!(states[253].1, ServoState::Degraded { .. }));
    assert_eq!(states[254].1, ServoState::Watchdog { good: 0 });
    assert_eq!(states[254].2, Output::Hold);
    assert!(states[254].3.contains(Flags::WATCHDOG));
    assert!(states[299].1 == ServoState::Watchdog { good: 0 });
    // Good frames from tick 300: nine counted, the tenth re-engages the law.
    assert_eq!(states[308].1, ServoState::Watchdog { good: 9 });
    assert_eq!((states[309].1, states[309].2), (ServoState::Running, Output::Law));
    assert_eq!(states[549].1, ServoState::Running);
}

#[test]
fn an_outage_longer_than_the_hold_latches_a_sensor_fault() {
    let (mut servo, mut bus, q0) = rig();
    let mut drives = Drives([0.0; 7]);
    for _ in 0..200 {
        servo.tick(&mut bus, &mut drives, &q0);
    }
    let held = drives.0;
    bus.up = false;
    let mut states = Vec::new();
    for _ in 0..600 {
        states.push(servo.tick(&mut bus, &mut drives, &q0).state);
    }
    // In the hold the torque stays at the gravity torque of the last posture.
    let g = {
        let model = Model::<f64, 7>::new(&SARCOS_MASTER_ARM).unwrap();
        *rnea::gravity(&model, &mut Data::new(), &q0)
    };
    assert!(states[100] == ServoState::Watchdog { good: 0 });
    assert!(held.iter().zip(g.iter()).all(|(h, g)| (h - g).abs() < 5.0));
    let latched = states.iter().position(|s| matches!(s, ServoState::Faulted(_))).unwrap();
    assert_eq!(
        states[latched],
        ServoState::Faulted(Fault::Sensor(FrameFault::Read(SensorError::Timeout)))
    );
    // 4 degraded ticks, then the 1 s hold (500 ticks).
    assert_eq!(latched, 4 + 500);
    // Torque off, reached at the rate limit.
    assert_eq!(drives.0, [0.0; 7]);
}
