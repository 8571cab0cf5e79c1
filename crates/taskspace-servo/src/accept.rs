//! Frame acceptance: whether a tick's sensor frame may be used, and the time since the last
//! one that was (the frame rows of [`crate::fault`]).
//!
//! In: the sensor read (a [`SensorReading`] of N joints, or the [`SensorError`]), the tick's
//! [`Start`], the model's joint limits with the loop's margin (rad or m), the frame-age limit
//! and stuck-encoder count ([`FaultConfig`]), the period `dt` (s). Out: the accepted
//! posture `q` (N) with `h`, the time (s) since the previous accepted frame (the velocity
//! estimate's step: from the timestamps with a clock, else the gap in ticks, a degraded
//! spell included), or the [`FrameFault`]; the frame's load-cell torques (N m) when it has
//! them and passed the checks; the flags `DROPPED` and the fault's own.
use crate::config::FaultConfig;
use crate::fault::FrameFault;
use crate::flags::Flags;
use crate::timing::{seconds, Start};
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::Model;
use taskspace_hal::{SensorError, SensorReading};

/// The accepted posture with the time since the previous accepted frame (s), or why the
/// frame was rejected.
pub(crate) type Accepted<T, const N: usize> = Result<(SVector<T, N>, T), FrameFault>;

/// What acceptance made of one read.
pub(crate) struct Frame<T: Real, const N: usize> {
    /// The posture and its step, or the fault.
    pub accepted: Accepted<T, N>,
    /// The frame's load-cell torques, when it has them and passed the checks.
    pub measured: Option<SVector<T, N>>,
}

/// What acceptance remembers across ticks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FrameGate<T: Real, const N: usize> {
    last_sequence: Option<u32>,
    last_timestamp: Option<u64>,
    /// Ticks since the last accepted frame (0: the previous tick's frame was accepted).
    since_good: u32,
    /// The last fresh reading per joint and how many fresh frames in a row repeated it.
    last_q: SVector<T, N>,
    repeats: [u32; N],
}

impl<T: Real, const N: usize> FrameGate<T, N> {
    /// No frame seen.
    pub fn new() -> Self {
        Self {
            last_sequence: None,
            last_timestamp: None,
            since_good: 0,
            last_q: SVector::zeros(),
            repeats: [0; N],
        }
    }

    /// Forgets the accepted frames (the loop's reset): any next frame is fresh.
    pub fn reset(&mut self) {
        self.last_sequence = None;
        self.last_timestamp = None;
        self.since_good = 0;
        self.repeats = [0; N];
    }

    /// Ticks since the last accepted frame.
    pub fn since_good(&self) -> u32 {
        self.since_good
    }

    /// Checks and counts the read of a tick that started at `start`; raises `DROPPED` and
    /// a rejected frame's flag in `flags`.
    #[inline(always)]
    pub fn accept(
        &mut self,
        read: Result<SensorReading<T, N>, SensorError>,
        start: &Start<T>,
        model: &Model<T, N>,
        margin: T,
        faults: &FaultConfig<T, N>,
        dt: T,
        flags: &mut Flags,
    ) -> Frame<T, N> {
        let checked = match read {
            Ok(frame) => self.check(&frame, start.at, model, margin, faults).map(|q| (q, frame)),
            Err(e) => Err(FrameFault::Read(e)),
        };
        let measured = match &checked {
            Ok((_, f)) if f.has_torque => Some(SVector::from(f.tau_measured)),
            _ => None,
        };
        let accepted = match checked {
            Ok((q, frame)) => {
                let advance = self.last_sequence.map_or(1, |s| frame.sequence.wrapping_sub(s));
                if advance > self.since_good.saturating_add(1) {
                    flags.insert(Flags::DROPPED);
                }
                // From the timestamps with a clock; else the gap in ticks, or after a late
                // start the time since the previous one.
                let gap = dt * T::from_count(self.since_good.saturating_add(1));
                let h = match (start.at, self.last_timestamp) {
                    (Some(_), Some(t)) if frame.timestamp_us > t => seconds(frame.timestamp_us - t),
                    _ => start.late.unwrap_or(gap),
                };
                self.last_sequence = Some(frame.sequence);
                self.last_timestamp = Some(frame.timestamp_us);
                self.since_good = 0;
                Ok((q, h))
            }
            Err(reason) => {
                flags.insert(reason.flag());
                self.since_good = self.since_good.saturating_add(1);
                Err(reason)
            }
        };
        Frame { accepted, measured }
    }

    /// Checks a frame; `Ok(q)` when it may be used. `now`: the tick start, with a clock.
    fn check(
        &mut self,
        frame: &SensorReading<T, N>,
        now: Option<u64>,
        model: &Model<T, N>,
        margin: T,
        faults: &FaultConfig<T, N>,
    ) -> Result<SVector<T, N>, FrameFault> {
        if self.last_sequence == Some(frame.sequence)
            || self.last_timestamp.is_some_and(|t| frame.timestamp_us < t)
        {
            return Err(FrameFault::Stale);
        }
        if let Some(now) = now {
            let age = seconds::<T>(now.saturating_sub(frame.timestamp_us));
            if age > faults.max_age {
                return Err(FrameFault::Stale);
            }
        }
        for i in 0..N {
            let q = frame.q[i];
            if !frame.valid[i] {
                return Err(FrameFault::Invalid(i));
            }
            if !q.finite() {
                return Err(FrameFault::NonFinite(i));
            }
            if !(q >= model.q_min()[i] - margin && q <= model.q_max()[i] + margin) {
                return Err(FrameFault::OutOfRange(i));
            }
        }
        let q = SVector::from(frame.q);
        if faults.stuck_frames > 0 {
            let mut stuck = None;
            let limit = faults.stuck_frames - 1;
            for i in 0..N {
                if repeated(q[i], self.last_q[i], &mut self.repeats[i], limit) && stuck.is_none() {
                    stuck = Some(i);
                }
            }
            self.last_q = q;
            if let Some(i) = stuck {
                return Err(FrameFault::Stuck(i));
            }
        }
        Ok(q)
    }
}

/// Counts a fresh reading `q` of a joint into `repeats` (the readings in a row bit-identical
/// to the previous `last`); whether the count reached `limit`. Out of line: one copy for all
/// joints in firmware (flash), a call per joint, and only with the stuck-encoder check on.
#[inline(never)]
fn repeated<T: Real>(q: T, last: T, repeats: &mut u32, limit: u32) -> bool {
    *repeats = if q == last { repeats.saturating_add(1) } else { 0 };
    *repeats >= limit
}
