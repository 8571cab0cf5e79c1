//! The common part of every frame: the header (version, kind, sequence), the CRC-32C
//! trailer, and bounds-checked little-endian reading and writing of the fields.
//!
//! In: a payload buffer. Out: the fields, or a [`FrameError`]; nothing here indexes out of
//! bounds or panics on any input ([`Writer`] and [`Reader`] stop at the buffer's end and
//! report it).
use crc::{Crc, CRC_32_ISCSI};

/// Protocol version carried in byte 0 of every frame (2: the sensor frame carries the
/// applied torque).
pub const VERSION: u8 = 2;
/// Header bytes: version, kind, sequence.
pub const HEADER: usize = 6;
/// CRC bytes at the end of every payload.
pub const CRC_LEN: usize = 4;

/// CRC-32C (Castagnoli), as iSCSI and SCTP use it; one 256-entry table.
const CRC32C: Crc<u32> = Crc::<u32>::new(&CRC_32_ISCSI);

/// Why a frame was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameError {
    /// Nothing between two delimiters.
    Empty,
    /// More bytes before a delimiter than any frame has.
    Overflow,
    /// The bytes are not a valid COBS encoding.
    Cobs,
    /// The decoded payload has the wrong length for its kind.
    Length,
    /// The version byte is not [`VERSION`].
    Version,
    /// The kind byte is not the expected frame's.
    Kind,
    /// The CRC does not match.
    Crc,
    /// The frame type cannot carry this many joints (at most 15).
    Joints,
    /// The output buffer is too small.
    Buffer,
}

/// The CRC-32C of `bytes`.
pub fn crc32c(bytes: &[u8]) -> u32 {
    CRC32C.checksum(bytes)
}

/// Little-endian writer over a fixed buffer; a write past the end is remembered and makes
/// [`Writer::finish`] fail.
pub struct Writer<'a> {
    buf: &'a mut [u8],
    at: usize,
    full: bool,
}

impl<'a> Writer<'a> {
    /// Starts a frame of `kind` with `sequence` in `buf`.
    pub fn new(buf: &'a mut [u8], kind: u8, sequence: u32) -> Self {
        let mut w = Self { buf, at: 0, full: false };
        w.bytes(&[VERSION, kind]);
        w.bytes(&sequence.to_le_bytes());
        w
    }

    /// Appends raw bytes.
    pub fn bytes(&mut self, b: &[u8]) {
        match self.buf.get_mut(self.at..self.at + b.len()) {
            Some(dst) => {
                dst.copy_from_slice(b);
                self.at += b.len();
            }
            None => self.full = true,
        }
    }

    /// Appends a `u32`.
    pub fn u32(&mut self, x: u32) {
        self.bytes(&x.to_le_bytes());
    }

    /// Appends `f32`s.
    pub fn f32s(&mut self, xs: &[f32]) {
        for x in xs {
            self.bytes(&x.to_le_bytes());
        }
    }

    /// Appends the CRC of everything so far; the payload length.
    pub fn finish(mut self) -> Result<usize, FrameError> {
        let crc = self.buf.get(..self.at).map(crc32c).unwrap_or(0);
        self.bytes(&crc.to_le_bytes());
        if self.full {
            Err(FrameError::Buffer)
        } else {
            Ok(self.at)
        }
    }
}

/// Little-endian reader over a checked payload (see [`Reader::open`]); reads past the end
/// give zeros, which [`Reader::open`]'s length check rules out.
pub struct Reader<'a> {
    buf: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    /// Checks a payload of `kind` that must be `len` bytes long: length, CRC, version and
    /// kind, in that order (so a corrupted frame of the right length fails on its CRC);
    /// on success a reader at the first body byte and the sequence number.
    pub fn open(payload: &'a [u8], kind: u8, len: usize) -> Result<(Self, u32), FrameError> {
        if payload.len() != len || len < HEADER + CRC_LEN {
            return Err(FrameError::Length);
        }
        let (body, crc) = payload.split_at(len - CRC_LEN);
        let mut r = Self { buf: crc, at: 0 };
        if r.u32() != crc32c(body) {
            return Err(FrameError::Crc);
        }
        let mut r = Self { buf: body, at: 0 };
        if r.u8() != VERSION {
            return Err(FrameError::Version);
        }
        if r.u8() != kind {
            return Err(FrameError::Kind);
        }
        let sequence = r.u32();
        Ok((r, sequence))
    }

    fn array<const K: usize>(&mut self) -> [u8; K] {
        let mut out = [0u8; K];
        if let Some(src) = self.buf.get(self.at..self.at + K) {
            out.copy_from_slice(src);
        }
        self.at += K;
        out
    }

    /// Reads a `u8`.
    pub fn u8(&mut self) -> u8 {
        u8::from_le_bytes(self.array())
    }

    /// Reads a `u16`.
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes(self.array())
    }

    /// Reads a `u32`.
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.array())
    }

    /// Reads an `i32`.
    pub fn i32(&mut self) -> i32 {
        i32::from_le_bytes(self.array())
    }

    /// Reads `K` `f32`s.
    pub fn f32s<const K: usize>(&mut self) -> [f32; K] {
        core::array::from_fn(|_| f32::from_le_bytes(self.array()))
    }
}
