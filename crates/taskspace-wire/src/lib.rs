#![doc = include_str!("../README.md")]
//!
//! # The frames
//!
//! | frame | direction | what |
//! |---|---|---|
//! | [`SensorFrame`] | arm -> controller | sequence, joint position counts, joint torques, status bits |
//! | [`CommandFrame`] | controller -> arm | sequence, the sensor sequence answered, torque command, enable/fault bits |
//! | [`SetpointFrame`] | host -> controller | sequence, controller mode, desired task position/orientation, velocity, acceleration |
//!
//! # Byte layout
//!
//! Every frame is a *payload*, COBS-encoded, followed by one `0x00` delimiter. All
//! integers and floats are little-endian; floats are IEEE 754 `f32`.
//!
//! ```text
//! offset  size  field
//! 0       1     version (= VERSION, 2)
//! 1       1     kind (1 sensor, 2 command, 3 setpoint)
//! 2       4     sequence (u32, +1 per frame of that kind, wrapping)
//! 6       ...   body (below)
//! L-4     4     CRC-32C (Castagnoli, CRC_32_ISCSI) of bytes 0 .. L-4
//! ```
//!
//! | kind | body | payload `L` for N = 7 |
//! |---|---|---|
//! | sensor | `counts: [i32; N]` (encoder counts), `tau: [f32; N]` (N m), `tau_applied: [f32; N]` (the torque the drives apply, N m), `status: u16` (bit `i < N`: joint `i` valid; bit 15: `tau` holds load-cell readings) | `6 + 12 N + 2 + 4` = 96 |
//! | command | `ack: u32` (the sensor sequence this answers), `tau: [f32; N]` (N m), `bits: u8` ([`CommandFrame::ENABLE`], `HOLD`, `FAULT`, `WATCHDOG`), `state: u8` (servo state code), `flags: u32` (the servo's detection flags) | `6 + 4 + 4 N + 6 + 4` = 48 |
//! | setpoint | `mode: u8` (controller 1-8 in bits 0-3, 15 ends the run; low gains in bit 4), `p: [f32; 3]` (m), `quat: [f32; 4]` (`[w, x, y, z]`), `p_dot`, `w`, `p_ddot`, `w_dot: [f32; 3]` | `6 + 1 + 76 + 4` = 87 |
//!
//! On the wire each frame is 2 bytes longer (COBS adds one byte per 254, plus the
//! delimiter).
//!
//! # Why COBS
//!
//! COBS (Cheshire and Baker 1999, as `postcard` frames its messages; the `cobs` crate)
//! removes every `0x00` from the payload, so the delimiter marks frame boundaries without
//! ambiguity: a receiver that starts mid-stream, or sees garbage, drops at most the bytes
//! up to the next `0x00` and is in step again ([`Deframer`]). Length + CRC framing has to
//! hunt for a header after an error, and a corrupted length field can swallow good frames
//! behind it. COBS costs one byte per frame below 254 bytes and a constant, small amount
//! of work per byte.
//!
//! The CRC (`crc` crate, CRC-32C, one 1 KiB table) covers version, kind, sequence and body:
//! a frame is acted on only if its COBS decoding, length, version, kind and CRC are all
//! right. A degree-32 CRC detects every error burst of up to 32 bits; of other errors it
//! misses a fraction of about `2^-32`. The tests flip every single bit and every pair of
//! bits of an encoded frame on the wire and check that each is rejected.
//!
//! | module | what |
//! |---|---|
//! | [`codec`] | header, CRC, little-endian reading and writing |
//! | [`frames`] | the three frames |
//! | [`framing`] | COBS encoding, the stream [`Deframer`], [`LinkStats`] |
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]

pub mod codec;
pub mod frames;
pub mod framing;

pub use codec::{FrameError, VERSION};
pub use frames::{CommandFrame, SensorFrame, SetpointFrame};
pub use framing::{encode_frame, Deframer, LinkStats, MAX_LINK_JOINTS, MAX_PAYLOAD, MAX_WIRE};
