//! Test doubles of [`Sensors`] and [`Actuators`] (feature `testing`): a sensor bus that
//! replays recorded joint positions and an actuator bus that keeps the last command.
//!
//! In: the recorded joint positions, one `[T; N]` per tick (rad or m), borrowed. Out: per
//! [`Sensors::read`] of a [`Replay`], the next recorded position as a [`SensorReading`]
//! with every joint valid, no load-cell torque, timestamp 0 and sequence numbers 1, 2, 3,
//! ... (a fresh reading every tick); after the last one, [`SensorError::NotReady`]. A
//! [`Capture`] keeps the torques of the last [`Actuators::write`] and never fails.
//!
//! The firmware's replay images and the host that records the torques they must reproduce
//! both run the servo loop on these two, so the readings the images get are those the host
//! got, bit for bit. `no_std`, no allocation, no panics.
//!
//! ```
//! use taskspace_hal::testing::{Capture, Replay};
//! use taskspace_hal::{Actuators, SensorError, Sensors};
//!
//! let recorded = [[0.1_f32, 0.2], [0.3, 0.4]];
//! let mut sensors = Replay::new(&recorded);
//! let first = sensors.read()?;
//! assert_eq!((first.q, first.sequence), ([0.1, 0.2], 1));
//! assert!(first.all_valid() && !first.has_torque);
//! assert_eq!(sensors.read()?.sequence, 2);
//! assert_eq!(sensors.read(), Err(SensorError::NotReady));
//!
//! let mut drives = Capture::<f32, 2>::default();
//! drives.write(&[1.5, -0.5]).map_err(|_| SensorError::Bus)?;
//! assert_eq!(drives.tau, [1.5, -0.5]);
//! # Ok::<(), SensorError>(())
//! ```
use crate::{ActuatorError, Actuators, SensorError, SensorReading, Sensors};

/// A sensor bus replaying recorded joint positions, one per read (see the module docs).
///
/// `Q` is the recording: anything that views as a slice of positions, `AsRef<[[T; N]]>` (a
/// slice, an array, a `Vec`, a reference to one), or a zero-sized handle that returns a
/// `static`'s contents, whose address and length a firmware image then knows at compile time
/// instead of loading them per read.
#[derive(Clone, Copy, Debug)]
pub struct Replay<Q> {
    /// The recording.
    q: Q,
    /// Index of the next position to deliver.
    next: usize,
}

impl<Q> Replay<Q> {
    /// A bus that will deliver `q` from its first position on.
    pub const fn new(q: Q) -> Self {
        Self { q, next: 0 }
    }
}

impl<T: Copy + Default, const N: usize, Q: AsRef<[[T; N]]>> Sensors<T, N> for Replay<Q> {
    fn read(&mut self) -> Result<SensorReading<T, N>, SensorError> {
        let q = *self.q.as_ref().get(self.next).ok_or(SensorError::NotReady)?;
        self.next += 1;
        Ok(SensorReading {
            q,
            // Wraps past `u32::MAX` readings, as a sensor bus's counter does.
            sequence: self.next as u32,
            valid: [true; N],
            ..SensorReading::default()
        })
    }
}

/// An actuator bus keeping the last command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capture<T, const N: usize> {
    /// The torques of the last write (zero before the first).
    pub tau: [T; N],
}

impl<T: Copy + Default, const N: usize> Default for Capture<T, N> {
    fn default() -> Self {
        Self { tau: [T::default(); N] }
    }
}

impl<T: Copy, const N: usize> Actuators<T, N> for Capture<T, N> {
    fn write(&mut self, tau: &[T; N]) -> Result<(), ActuatorError> {
        self.tau = *tau;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_replay_delivers_each_position_once_in_order_then_is_not_ready() {
        // Negative zero and a NaN payload: the positions come through bit for bit.
        let recorded = [[-0.0_f32, 1.0], [f32::from_bits(0x7fc0_0001), 2.5e-8], [3.0, -4.0]];
        let mut bus = Replay::new(&recorded);
        for (k, q) in recorded.iter().enumerate() {
            let r = bus.read();
            let r = r.as_ref().map_err(|e| *e);
            assert_eq!(r.map(|r| r.q.map(f32::to_bits)), Ok(q.map(f32::to_bits)), "tick {k}");
            assert_eq!(r.map(|r| r.sequence), Ok(k as u32 + 1), "tick {k}");
            assert_eq!(
                r.map(|r| (r.valid, r.has_torque, r.timestamp_us)),
                Ok(([true; 2], false, 0))
            );
        }
        for _ in 0..2 {
            assert_eq!(bus.read(), Err(SensorError::NotReady));
        }
    }

    #[test]
    fn an_empty_replay_is_never_ready() {
        let mut bus = Replay::new([[0.0_f64; 3]; 0]);
        assert_eq!(bus.read(), Err(SensorError::NotReady));
    }

    #[test]
    fn a_capture_keeps_the_last_command_only() {
        let mut drives = Capture::<f64, 2>::default();
        assert_eq!(drives.tau, [0.0; 2]);
        for tau in [[1.0, -2.0], [3.0, 4.0]] {
            assert_eq!(drives.write(&tau), Ok(()));
            assert_eq!(drives.tau, tau);
        }
    }
}
