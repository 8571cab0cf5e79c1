//! COBS framing on a byte stream: [`encode_frame`] turns a payload into wire bytes (COBS,
//! then the `0x00` delimiter); [`Deframer`] decodes the bytes up to each delimiter as they
//! arrive; [`LinkStats`] counts what arrived.
//!
//! Resynchronisation: the delimiter never occurs inside an encoded frame, so after any
//! garbage (noise, a cut frame, a receiver started mid-stream) the first delimiter ends
//! the bad bytes, which are reported once as an error, and the next frame decodes. A run
//! that decodes to more than the buffer holds is discarded up to its delimiter
//! ([`FrameError::Overflow`]), so the receiver's memory is fixed.
use crate::codec::FrameError;
use crate::frames::{SensorFrame, SetpointFrame};
use cobs::{DecodeResult, DecoderState};

/// Joints of the longest sensor frame the buffers hold (the 7-joint arm's).
pub const MAX_LINK_JOINTS: usize = 7;
/// The longest payload of any frame of up to [`MAX_LINK_JOINTS`] joints: the sensor
/// frame's (96 bytes at 7 joints; the setpoint's is 87).
pub const MAX_PAYLOAD: usize = if SensorFrame::<MAX_LINK_JOINTS>::LEN > SetpointFrame::LEN {
    SensorFrame::<MAX_LINK_JOINTS>::LEN
} else {
    SetpointFrame::LEN
};
/// The longest frame on the wire: COBS overhead (one byte per 254, at least one) and the
/// delimiter.
pub const MAX_WIRE: usize = MAX_PAYLOAD + MAX_PAYLOAD / 254 + 2;

/// Encodes `payload` into `out` (COBS, then `0x00`); the bytes written.
pub fn encode_frame(payload: &[u8], out: &mut [u8]) -> Result<usize, FrameError> {
    let n = cobs::try_encode(payload, out).map_err(|_| FrameError::Buffer)?;
    let end = out.get_mut(n).ok_or(FrameError::Buffer)?;
    *end = 0;
    Ok(n + 1)
}

/// Stream receiver: feed it every byte; it yields a decoded payload or an error at each
/// delimiter. Bytes are COBS-decoded as they arrive (`cobs::DecoderState`); `CAP` bounds the
/// decoded payload it accepts. After an error the rest of the bytes up to the delimiter are
/// skipped, so each delimiter gives exactly one result.
pub struct Deframer<const CAP: usize> {
    buf: [u8; CAP],
    len: usize,
    state: DecoderState,
    error: Option<FrameError>,
}

impl<const CAP: usize> Default for Deframer<CAP> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const CAP: usize> Deframer<CAP> {
    /// An empty receiver.
    pub const fn new() -> Self {
        Self { buf: [0; CAP], len: 0, state: DecoderState::Idle, error: None }
    }

    /// Takes one byte; at a delimiter, the decoded payload or why the bytes since the last
    /// delimiter are not a frame.
    pub fn push(&mut self, byte: u8) -> Option<Result<&[u8], FrameError>> {
        if byte != 0 {
            if self.error.is_none() {
                self.error = match self.state.feed(byte) {
                    Ok(DecodeResult::DataStart) => {
                        self.len = 0;
                        None
                    }
                    Ok(DecodeResult::DataContinue(b)) => match self.buf.get_mut(self.len) {
                        Some(slot) => {
                            *slot = b;
                            self.len += 1;
                            None
                        }
                        None => Some(FrameError::Overflow),
                    },
                    Ok(_) => None,
                    Err(_) => Some(FrameError::Cobs),
                };
            }
            return None;
        }
        let state = core::mem::take(&mut self.state);
        let (len, error) = (self.len, self.error.take());
        self.len = 0;
        if let Some(e) = error {
            return Some(Err(e));
        }
        if matches!(state, DecoderState::Idle) {
            return Some(Err(FrameError::Empty));
        }
        let mut state = state;
        Some(match state.feed(0) {
            Ok(DecodeResult::DataComplete) => self.buf.get(..len).ok_or(FrameError::Overflow),
            _ => Err(FrameError::Cobs),
        })
    }
}

/// What a receiver saw: good frames and each kind of rejection.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LinkStats {
    /// Frames decoded and accepted.
    pub good: u32,
    /// Delimiters with nothing before them (a frame dropped on the way, the bus cycle kept).
    pub empty: u32,
    /// Runs longer than any frame.
    pub overflow: u32,
    /// Invalid COBS.
    pub cobs: u32,
    /// Wrong payload length.
    pub length: u32,
    /// Wrong version byte.
    pub version: u32,
    /// Wrong kind byte.
    pub kind: u32,
    /// CRC mismatch.
    pub crc: u32,
}

impl LinkStats {
    /// Counts one result.
    pub fn record<T>(&mut self, r: &Result<T, FrameError>) {
        let slot = match r {
            Ok(_) => &mut self.good,
            Err(FrameError::Empty) => &mut self.empty,
            Err(FrameError::Overflow) => &mut self.overflow,
            Err(FrameError::Cobs) => &mut self.cobs,
            Err(FrameError::Length | FrameError::Joints | FrameError::Buffer) => &mut self.length,
            Err(FrameError::Version) => &mut self.version,
            Err(FrameError::Kind) => &mut self.kind,
            Err(FrameError::Crc) => &mut self.crc,
        };
        *slot = slot.saturating_add(1);
    }

    /// Frames rejected as corrupt (everything but good and empty).
    pub fn rejected(&self) -> u32 {
        [self.overflow, self.cobs, self.length, self.version, self.kind, self.crc]
            .iter()
            .fold(0u32, |a, x| a.saturating_add(*x))
    }
}
