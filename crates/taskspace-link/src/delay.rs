//! The delay margin of a gain setting: how many extra servo ticks of delay its loops take
//! before the least phase margin is gone, for the link-quality monitor's thresholds
//! ([`taskspace_servo::link::LinkQuality::from_delay_margin`]).
//!
//! In: the gains, the controller's model, the rest posture `q_rest` (rad) and the loop's
//! [`LoopTiming`]. Out: the extra delay `D` (ticks, `0 ..= MAX_EXTRA`). Rule: measure every
//! loop ([`taskspace_control::margins`]) at `delay_ticks + d` for `d = 0, 1, ...`; at the first
//! `d` whose least phase margin is not positive, interpolate linearly between `d - 1` and
//! `d` (a delay's phase lag grows linearly with it at the crossover, so the least margin
//! falls nearly linearly per tick: about 9.5 degrees per tick for the built-in arm, 29 degrees
//! at no extra delay, `D = 3.1`). Run at setup only; generic over the precision, so that the
//! node (`f32`) and the host's fault experiment (`f64`, `taskspace-sim faults`) derive the
//! monitor's thresholds by the one rule. Reference: K. J. Astrom, R. M. Murray,
//! *Feedback Systems*, 2nd ed., 2021, sec. 10.3 (delay margin `phi_m / w_gc`).
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::Model;
use taskspace_control::{margins, Config, LoopTiming};

/// The largest extra delay measured (ticks).
pub const MAX_EXTRA: u32 = 8;

/// The least phase margin of every measured loop (rad); `None` for an unusable timing or
/// no measured loop.
fn least<T: Real, const N: usize>(
    gains: &Config<T, N>,
    model: &Model<T, N>,
    q_rest: &SVector<T, N>,
    timing: &LoopTiming<T>,
) -> Option<T> {
    let m = margins(gains, model, q_rest, timing).ok()?;
    m.loops.iter().flatten().map(|l| l.margin).reduce(T::min)
}

/// The delay margin `D` of `gains` (module docs).
pub fn delay_margin<T: Real, const N: usize>(
    gains: &Config<T, N>,
    model: &Model<T, N>,
    q_rest: &SVector<T, N>,
    timing: &LoopTiming<T>,
) -> T {
    let mut previous: Option<T> = None;
    for d in 0..=MAX_EXTRA {
        let mut t = *timing;
        t.delay_ticks = timing.delay_ticks + T::from_count(d);
        let Some(m) = least(gains, model, q_rest, &t) else { return T::zero() };
        if !(m > T::zero()) {
            return match previous {
                Some(p) if p - m > T::zero() => T::from_count(d - 1) + p / (p - m),
                _ => T::zero(),
            };
        }
        previous = Some(m);
    }
    T::from_count(MAX_EXTRA)
}
