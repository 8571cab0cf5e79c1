//! The serial line between arm and joint controller, with seeded faults: each frame is
//! delivered, dropped or corrupted, independently in each direction.
//!
//! - Dropped: only its delimiter arrives (the bus cycle happened, its data did not), so
//!   the receiver sees an empty frame and stays in step.
//! - Corrupted: one bit flips in each of 1 to 3 consecutive encoded bytes (never the
//!   delimiter; distinct bytes, so the frame always differs from what was sent). A flip that
//!   would turn a byte into the delimiter `0x00` moves to the next bit of that byte: the
//!   framing layer of a real UART (start and stop bits) cannot create or lose a frame
//!   boundary by one bit error either, and lockstep needs the cycle boundaries intact.
//!
//! Draws: one uniform per frame for its fate, then per corrupted frame one for the number
//! of bytes and where they start, one per byte for its bit, from a generator seeded by the run's seed and the
//! direction; the same seed gives the same faults.
use std::fmt;
use taskspace_sim::emulator::noise::Rng;

/// A probability for each direction of the line.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PerDirection {
    /// Arm to controller: the setpoint and sensor frames.
    pub down: f64,
    /// Controller to arm: the command frames.
    pub up: f64,
}

impl PerDirection {
    /// The same probability both ways.
    pub const fn both(p: f64) -> Self {
        Self { down: p, up: p }
    }
}

impl fmt::Display for PerDirection {
    /// `p` when both ways alike, else `p down, q up`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.down == self.up {
            write!(f, "{}", self.down)
        } else {
            write!(f, "{} down, {} up", self.down, self.up)
        }
    }
}

/// What happened to one frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fate {
    /// Arrived as sent.
    Delivered,
    /// Only the delimiter arrived.
    Dropped,
    /// Bits flipped.
    Corrupted,
}

impl Fate {
    /// `0` delivered, `1` dropped, `2` corrupted (log code).
    pub fn code(self) -> u8 {
        match self {
            Fate::Delivered => 0,
            Fate::Dropped => 1,
            Fate::Corrupted => 2,
        }
    }
}

/// One direction of the line.
#[derive(Clone, Debug)]
pub struct Channel {
    rng: Rng,
    /// Probability that a frame is dropped.
    pub drop: f64,
    /// Probability that a frame is corrupted.
    pub corrupt: f64,
    /// Frames that arrived as sent.
    pub delivered: u64,
    /// Frames dropped.
    pub dropped: u64,
    /// Frames corrupted.
    pub corrupted: u64,
}

impl Channel {
    /// A line with the given fault probabilities; `direction` separates the two
    /// directions' streams of one seed.
    pub fn new(seed: u64, direction: u64, drop: f64, corrupt: f64) -> Self {
        let mix = seed ^ direction.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0x5049_4C00;
        Self { rng: Rng::new(mix), drop, corrupt, delivered: 0, dropped: 0, corrupted: 0 }
    }

    /// Passes one encoded frame (ending in its delimiter) through the line, appending
    /// what arrives to `out`; `outage` drops it whatever the draw.
    pub fn pass(&mut self, frame: &[u8], outage: bool, out: &mut Vec<u8>) -> Fate {
        let u = self.rng.uniform();
        let fate = if outage || u < self.drop {
            Fate::Dropped
        } else if u < self.drop + self.corrupt && frame.len() > 1 {
            Fate::Corrupted
        } else {
            Fate::Delivered
        };
        match fate {
            Fate::Delivered => {
                self.delivered += 1;
                out.extend_from_slice(frame);
            }
            Fate::Dropped => {
                self.dropped += 1;
                out.push(0);
            }
            Fate::Corrupted => {
                self.corrupted += 1;
                let start = out.len();
                out.extend_from_slice(frame);
                let body = frame.len() - 1;
                let flips = (1 + (self.rng.uniform() * 3.0) as usize).min(body);
                let first = ((self.rng.uniform() * body as f64) as usize).min(body - 1);
                for k in 0..flips {
                    let byte = start + (first + k) % body;
                    let mut bit = ((self.rng.uniform() * 8.0) as u32).min(7);
                    if out[byte] == 1 << bit {
                        bit = (bit + 1) % 8;
                    }
                    out[byte] ^= 1 << bit;
                }
            }
        }
        fate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faults_keep_the_delimiters_and_follow_the_probabilities() {
        let frame: Vec<u8> = (1..=60u8).chain([0]).collect();
        let mut ch = Channel::new(7, 1, 0.1, 0.2);
        for _ in 0..20_000 {
            let mut out = Vec::new();
            let fate = ch.pass(&frame, false, &mut out);
            assert_eq!(out.iter().filter(|b| **b == 0).count(), 1);
            assert_eq!(out.last(), Some(&0));
            match fate {
                Fate::Delivered => assert_eq!(out, frame),
                Fate::Dropped => assert_eq!(out, [0]),
                Fate::Corrupted => {
                    assert_eq!(out.len(), frame.len());
                    assert_ne!(out, frame);
                }
            }
        }
        let n = 20_000.0;
        assert!((ch.dropped as f64 / n - 0.1).abs() < 0.01, "{}", ch.dropped);
        assert!((ch.corrupted as f64 / n - 0.2).abs() < 0.01, "{}", ch.corrupted);
        let mut out = Vec::new();
        assert_eq!(Channel::new(7, 1, 0.0, 0.0).pass(&frame, true, &mut out), Fate::Dropped);
    }
}
