//! The servo loop on arbitrary sensor frames: positions (finite or not), validity bits,
//! sequence numbers (fresh, repeated, skipped), timestamps, read errors, a clock that jumps
//! (overruns) and a failing actuator, around controller 5 or 7. Every torque written to
//! the actuators must be finite and within the configured limits.
#![no_main]
use libfuzzer_sys::fuzz_target;
use nalgebra::SVector;
use rbd_dynamics::{robots::SARCOS_MASTER_ARM, Model};
use taskspace_control::{Config, ControllerKind, Desired, LoopTiming, Quat, TaskController};
use taskspace_fuzz::Bytes;
use taskspace_hal::{ActuatorError, Actuators, Clock, SensorError, SensorReading, Sensors};
use taskspace_servo::{ServoConfig, ServoLoop};

const N: usize = 7;

struct Bus<'a, 'b> {
    b: &'a mut Bytes<'b>,
    frame: SensorReading<f64, N>,
    now: u64,
}

impl Sensors<f64, N> for Bus<'_, '_> {
    fn read(&mut self) -> Result<SensorReading<f64, N>, SensorError> {
        let op = self.b.byte();
        match op % 16 {
            0 => return Err(SensorError::Timeout),
            1 => return Err(SensorError::Bus),
            2 => return Ok(self.frame),
            _ => {}
        }
        let q0 = [0.52, 0.17, 0.0, 1.57, 0.0, 0.0, -0.09];
        for i in 0..N {
            // Mostly small offsets from the start posture (up to 0.33 rad); sometimes
            // anything at all.
            let x = self.b.real(1e-5);
            self.frame.q[i] = if op & 0x80 != 0 { x } else { q0[i] + x };
        }
        let valid = self.b.byte();
        self.frame.valid = core::array::from_fn(|i| valid & (1 << i) != 0 || op & 0x40 == 0);
        self.frame.sequence = self.frame.sequence.wrapping_add(u32::from(self.b.byte() % 4));
        // Mostly sampled at the tick start, sometimes earlier or later by anything.
        self.frame.timestamp_us = match self.b.byte() {
            0..=191 => self.now,
            0xc0..=0xdf => self.now.wrapping_sub(u64::from(u16::from_le_bytes(self.b.array()))),
            _ => self.now.wrapping_add(u64::from(u16::from_le_bytes(self.b.array()))),
        };
        Ok(self.frame)
    }
}

struct Drive {
    fail: bool,
    limit: SVector<f64, N>,
}

impl Actuators<f64, N> for Drive {
    fn write(&mut self, tau: &[f64; N]) -> Result<(), ActuatorError> {
        for i in 0..N {
            assert!(tau[i].is_finite(), "tau[{i}] = {}", tau[i]);
            assert!(tau[i].abs() <= self.limit[i], "|tau[{i}]| = {} > {}", tau[i], self.limit[i]);
        }
        if self.fail {
            Err(ActuatorError::Timeout)
        } else {
            Ok(())
        }
    }
}

struct Time(u64);

impl Clock for Time {
    fn now_us(&self) -> u64 {
        self.0
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(model) = Model::<f64, N>::new(&SARCOS_MASTER_ARM) else { return };
    let mut b = Bytes::new(data);
    let head = b.byte();
    let q0 = SVector::from([0.52, 0.17, 0.0, 1.57, 0.0, 0.0, -0.09]);
    let kind = if head & 1 == 0 { ControllerKind::C5 } else { ControllerKind::C7 };
    let Ok(law) = TaskController::<f64, N, 3>::new(
        kind,
        Config::high(&model, &q0, &LoopTiming::builtin_hydraulic()),
    ) else {
        return;
    };
    let cfg = ServoConfig {
        dt: 0.002,
        velocity_cutoff_hz: Some(40.0),
        tau_max: *model.tau_max(),
        limit_margin: 0.2,
        max_missed: u32::from(head >> 4),
    };
    let Ok(mut servo) = ServoLoop::new(model, law, cfg) else { return };
    let mut drive = Drive { fail: false, limit: *model.tau_max() };
    let mut clock = Time(0);
    let mut frame = SensorReading::<f64, N>::default();
    frame.valid = [true; N];
    let p = nalgebra::Vector3::new(0.3, 0.2, -0.2);
    for _ in 0..256 {
        if b.is_empty() {
            break;
        }
        let op = b.byte();
        drive.fail = op == 0xff;
        if op == 0xfe {
            servo.reset();
        }
        // The clock follows the frames' 2 ms, with occasional lateness.
        clock.0 = clock.0.wrapping_add(match b.byte() {
            0..=191 => 2000,
            x => u64::from(x) * 40,
        });
        let d = b.reals::<3>(1e-4);
        let desired = Desired::hold(p + nalgebra::Vector3::from(d), Quat::identity());
        let mut bus = Bus { b: &mut b, frame, now: clock.0 };
        servo.tick_timed(&mut bus, &mut drive, &clock, &desired);
        frame = bus.frame;
    }
});
