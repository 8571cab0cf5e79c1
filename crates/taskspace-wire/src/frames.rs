//! The three frames (layout in the crate docs) and their encoding to and decoding from a
//! payload (before COBS). `N` is the number of joints, at most [`MAX_JOINTS`] (one status
//! bit each).
//!
//! `encode` writes into a caller's buffer and returns the payload length; `decode` checks
//! length, CRC, version and kind ([`crate::codec::Reader::open`]) before it reads a field.
use crate::codec::{FrameError, Reader, Writer, CRC_LEN, HEADER};

/// Joints a frame can carry.
pub const MAX_JOINTS: usize = 15;
/// Kind byte of [`SensorFrame`].
pub const KIND_SENSOR: u8 = 1;
/// Kind byte of [`CommandFrame`].
pub const KIND_COMMAND: u8 = 2;
/// Kind byte of [`SetpointFrame`].
pub const KIND_SETPOINT: u8 = 3;

/// The kind byte of a payload, if it has one.
pub fn kind(payload: &[u8]) -> Option<u8> {
    payload.get(1).copied()
}

fn joints(n: usize) -> Result<(), FrameError> {
    if n <= MAX_JOINTS {
        Ok(())
    } else {
        Err(FrameError::Joints)
    }
}

/// The encoded message of one reading of the arm's joint sensors (arm -> controller): joint
/// positions in encoder counts, as the bus carries them (the link's node turns it into the
/// servo loop's `taskspace_hal::SensorReading`, in radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorFrame<const N: usize> {
    /// Frame counter (+1 per frame, wrapping).
    pub sequence: u32,
    /// Joint positions in encoder counts.
    pub counts: [i32; N],
    /// Measured joint torques (N m), meaningful when [`SensorFrame::TORQUE_VALID`] is set.
    pub tau: [f32; N],
    /// The torque the drives apply at the sample instant (N m): the command they last took,
    /// after their own rate limit. The controller's rate limit steps from it, so a lost or
    /// refused command never makes the next one a step from a torque the drives never had.
    pub tau_applied: [f32; N],
    /// Bit `i < N`: joint `i`'s reading is valid; bit 15: `tau` holds load-cell readings.
    pub status: u16,
}

impl<const N: usize> SensorFrame<N> {
    /// Payload length.
    pub const LEN: usize = HEADER + 12 * N + 2 + CRC_LEN;
    /// Status bit: `tau` holds load-cell readings.
    pub const TORQUE_VALID: u16 = 1 << 15;

    /// Whether joint `i` is flagged valid.
    pub fn valid(&self, i: usize) -> bool {
        i < N && self.status & (1 << i) != 0
    }

    /// Writes the payload into `buf`; its length.
    pub fn encode(&self, buf: &mut [u8]) -> Result<usize, FrameError> {
        joints(N)?;
        let mut w = Writer::new(buf, KIND_SENSOR, self.sequence);
        for c in &self.counts {
            w.bytes(&c.to_le_bytes());
        }
        w.f32s(&self.tau);
        w.f32s(&self.tau_applied);
        w.bytes(&self.status.to_le_bytes());
        w.finish()
    }

    /// Reads a payload.
    pub fn decode(payload: &[u8]) -> Result<Self, FrameError> {
        joints(N)?;
        let (mut r, sequence) = Reader::open(payload, KIND_SENSOR, Self::LEN)?;
        let counts = core::array::from_fn(|_| r.i32());
        let tau = r.f32s();
        let tau_applied = r.f32s();
        Ok(Self { sequence, counts, tau, tau_applied, status: r.u16() })
    }
}

/// The joint controller's output (controller -> arm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommandFrame<const N: usize> {
    /// Frame counter (+1 per frame, wrapping).
    pub sequence: u32,
    /// The sequence number of the sensor frame this command was computed from; 0 when the
    /// tick had no valid one (the command is then a hold).
    pub ack: u32,
    /// Joint torque command (N m).
    pub tau: [f32; N],
    /// [`CommandFrame::ENABLE`], [`CommandFrame::HOLD`], [`CommandFrame::FAULT`],
    /// [`CommandFrame::WATCHDOG`].
    pub bits: u8,
    /// The servo loop's state code (0 init, 1 running, 2 degraded, 3 faulted, 4 watchdog hold;
    /// `taskspace_servo::ServoState::code`).
    pub state: u8,
    /// The servo loop's detection flags of the tick.
    pub flags: u32,
}

impl<const N: usize> CommandFrame<N> {
    /// Payload length.
    pub const LEN: usize = HEADER + 4 + 4 * N + 6 + CRC_LEN;
    /// The drives may apply `tau`.
    pub const ENABLE: u8 = 1;
    /// `tau` is a safe hold, not the controller's output.
    pub const HOLD: u8 = 1 << 1;
    /// The servo loop latched a fault.
    pub const FAULT: u8 = 1 << 2;
    /// The command watchdog is engaged (no valid sensor frame for too long).
    pub const WATCHDOG: u8 = 1 << 3;

    /// Writes the payload into `buf`; its length.
    pub fn encode(&self, buf: &mut [u8]) -> Result<usize, FrameError> {
        joints(N)?;
        let mut w = Writer::new(buf, KIND_COMMAND, self.sequence);
        w.u32(self.ack);
        w.f32s(&self.tau);
        w.bytes(&[self.bits, self.state]);
        w.bytes(&self.flags.to_le_bytes());
        w.finish()
    }

    /// Reads a payload.
    pub fn decode(payload: &[u8]) -> Result<Self, FrameError> {
        joints(N)?;
        let (mut r, sequence) = Reader::open(payload, KIND_COMMAND, Self::LEN)?;
        let ack = r.u32();
        let tau = r.f32s();
        let (bits, state) = (r.u8(), r.u8());
        Ok(Self { sequence, ack, tau, bits, state, flags: r.u32() })
    }
}

/// The desired task state (host -> controller), when the task-space controller runs on
/// the joint controller.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SetpointFrame {
    /// Frame counter (+1 per frame, wrapping).
    pub sequence: u32,
    /// Controller 1-8 in bits 0-3 ([`SetpointFrame::END`]: the end of the run); bit 4: low
    /// task gains (SPEC section 7).
    pub mode: u8,
    /// Desired position `p_d` (m, world).
    pub p: [f32; 3],
    /// Desired orientation, unit quaternion `[w, x, y, z]`.
    pub quat: [f32; 4],
    /// Desired velocity `p_dot_d` (m/s).
    pub p_dot: [f32; 3],
    /// Desired angular velocity `w_d` (rad/s, world).
    pub w: [f32; 3],
    /// Desired acceleration `p_ddot_d` (m/s^2).
    pub p_ddot: [f32; 3],
    /// Desired angular acceleration `w_dot_d` (rad/s^2, world).
    pub w_dot: [f32; 3],
}

impl SetpointFrame {
    /// Payload length.
    pub const LEN: usize = HEADER + 1 + 4 * 19 + CRC_LEN;
    /// Mode bit: low task gains.
    pub const LOW_GAINS: u8 = 1 << 4;
    /// Mode (controller 15): the run is over; the joint controller stops.
    pub const END: u8 = 0x0f;

    /// The controller number of `mode` (1-8 when valid).
    pub fn controller(&self) -> u8 {
        self.mode & 0x0f
    }

    /// Writes the payload into `buf`; its length.
    pub fn encode(&self, buf: &mut [u8]) -> Result<usize, FrameError> {
        let mut w = Writer::new(buf, KIND_SETPOINT, self.sequence);
        w.bytes(&[self.mode]);
        for v in [&self.p[..], &self.quat, &self.p_dot, &self.w, &self.p_ddot, &self.w_dot] {
            w.f32s(v);
        }
        w.finish()
    }

    /// Reads a payload.
    pub fn decode(payload: &[u8]) -> Result<Self, FrameError> {
        let (mut r, sequence) = Reader::open(payload, KIND_SETPOINT, Self::LEN)?;
        let mode = r.u8();
        let (p, quat) = (r.f32s(), r.f32s());
        let (p_dot, w) = (r.f32s(), r.f32s());
        let (p_ddot, w_dot) = (r.f32s(), r.f32s());
        Ok(Self { sequence, mode, p, quat, p_dot, w, p_ddot, w_dot })
    }
}
