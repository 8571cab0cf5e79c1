#![doc = include_str!("../README.md")]
//!
//! # The traits
//!
//! What the servo loop needs from the hardware, and nothing else:
//!
//! - [`Sensors`]: one [`SensorReading`] per servo tick: joint positions `q` (N, rad or m),
//!   optionally measured joint torques (load cells, N m or N), a sequence number and a
//!   timestamp (µs) so that stale frames can be detected, and a per-joint validity flag.
//! - [`Actuators`]: writes one joint-torque command `[T; N]` per tick.
//! - [`Clock`]: a monotonic microsecond counter.
//!
//! [`Slew`] is the drives' side of the torque-rate limit: the applied torque moves at most
//! one step per period from the torque applied last, whatever command arrives.
//!
//! With the feature `testing`, the module `testing` adds the two doubles that replay recorded joint
//! positions into a consumer of these traits and capture what it commands (`no_std`,
//! allocation-free): the firmware's replay images and the host generator of their test
//! vector both use them, so the two feed the servo loop the same readings.
//!
//! Plain arrays (`[T; N]`, `T: Copy`) rather than a linear-algebra type keep this crate
//! dependency-free and make it trivial to implement on top of a DMA buffer or a register
//! map. The crate owns no hardware and allocates nothing; it is `no_std`.
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]

/// What the joint sensors read in one tick: every joint sensor, sampled at one instant.
///
/// The sensor side of the servo tick, in physical units. Not a wire format: a link
/// delivers it as an encoded message (e.g. `taskspace_wire::SensorFrame`, encoder counts),
/// which its node converts into this.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorReading<T: Copy, const N: usize> {
    /// Joint positions (rad for revolute joints).
    pub q: [T; N],
    /// Measured joint torques (load cells); meaningful only where `has_torque` is set.
    pub tau_measured: [T; N],
    /// Whether `tau_measured` holds load-cell readings.
    pub has_torque: bool,
    /// Frame counter of the sensor bus; increases by one per fresh frame (wrapping).
    pub sequence: u32,
    /// Time the frame was sampled (µs, same time base as [`Clock`]).
    pub timestamp_us: u64,
    /// Per-joint validity as reported by the sensor electronics (e.g. encoder status bit).
    pub valid: [bool; N],
}

impl<T: Copy + Default, const N: usize> Default for SensorReading<T, N> {
    fn default() -> Self {
        Self {
            q: [T::default(); N],
            tau_measured: [T::default(); N],
            has_torque: false,
            sequence: 0,
            timestamp_us: 0,
            valid: [false; N],
        }
    }
}

impl<T: Copy, const N: usize> SensorReading<T, N> {
    /// Whether every joint is flagged valid.
    pub fn all_valid(&self) -> bool {
        self.valid.iter().all(|&v| v)
    }
}

/// Why a sensor read failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SensorError {
    /// No frame is available yet (bus not started, first conversion pending).
    NotReady,
    /// The read did not complete in time.
    Timeout,
    /// The bus reported a transfer or checksum error.
    Bus,
}

/// Why an actuator write failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ActuatorError {
    /// The drives are not enabled (e.g. hydraulic pressure off, e-stop).
    Disabled,
    /// The write did not complete in time.
    Timeout,
    /// The bus reported a transfer error.
    Bus,
}

/// Source of joint sensor frames.
pub trait Sensors<T: Copy, const N: usize> {
    /// Reads the latest frame; called once per servo tick.
    fn read(&mut self) -> Result<SensorReading<T, N>, SensorError>;
}

/// Sink of joint torque commands.
pub trait Actuators<T: Copy, const N: usize> {
    /// Commands the joint torques `tau` (N m or N); called once per servo tick.
    fn write(&mut self, tau: &[T; N]) -> Result<(), ActuatorError>;
}

/// A monotonic clock.
pub trait Clock {
    /// Microseconds since an arbitrary fixed origin; never decreases.
    fn now_us(&self) -> u64;
}

pub mod slew;
#[cfg(any(test, feature = "testing"))]
pub mod testing;

pub use slew::Slew;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_default_reading_is_invalid_and_has_no_torque() {
        let f = SensorReading::<f64, 3>::default();
        assert!(!f.all_valid());
        assert!(!f.has_torque);
        assert_eq!(f.q, [0.0; 3]);
    }

    #[test]
    fn a_reading_is_valid_only_if_every_joint_is() {
        let reading = |valid| SensorReading::<f32, 3> { valid, ..SensorReading::default() };
        assert!(reading([true; 3]).all_valid());
        for joint in 0..3 {
            let mut valid = [true; 3];
            valid[joint] = false;
            assert!(!reading(valid).all_valid(), "joint {joint} invalid");
        }
    }
}
