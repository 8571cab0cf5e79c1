//! The durations one axis can take: from its minimum on, less the blocked intervals.
//!
//! Input: the sorted extremal durations `d0 < d1 < ...` (s) of the axis's time-optimal family
//! ([`crate::step1`]) plus its brake's duration. The feasible durations form `[d0, inf)`
//! with up to a few open intervals removed: a target with a velocity or acceleration can be
//! reached early (the minimum) and late, but not in between, because no profile of the
//! family stretches continuously across. Each further pair of extremal durations bounds
//! one blocked interval: `(d1, d2)`, `(d3, d4)`; an even count (a numerically merged or
//! doubled root) pairs the last two, so two profiles block the interval between them.
//!
//! Reference: D. Berscheid, T. Kröger, RSS 2021, sec. IV-D (blocked intervals of the
//! synchronisation duration).
use fpu_real::Real;

use crate::step1::CAP;

/// The blocked duration intervals of one axis.
#[derive(Clone, Copy, Debug)]
pub struct Blocks<T> {
    /// The minimum duration (s).
    pub min: T,
    /// The blocked open intervals `(left, right)` (s), the first `count`.
    pub intervals: [(T, T); CAP / 2],
    /// How many there are.
    pub count: usize,
}

impl<T: Real> Blocks<T> {
    /// The blocks of sorted extremal durations `d` (non-empty), each shifted by `offset`.
    pub fn new(d: &[T], offset: T) -> Self {
        let z = T::zero();
        let mut b = Self {
            min: d.first().copied().unwrap_or(z) + offset,
            intervals: [(z, z); CAP / 2],
            count: 0,
        };
        let m = d.len();
        let mut add = |l: T, r: T| {
            if b.count < CAP / 2 {
                b.intervals[b.count] = (l + offset, r + offset);
                b.count += 1;
            }
        };
        let mut i = 1;
        while i + 1 < m {
            add(d[i], d[i + 1]);
            i += 2;
        }
        if m >= 2 && m.is_multiple_of(2) {
            add(d[m - 2], d[m - 1]);
        }
        b
    }

    /// The ends of the blocked intervals (s), left and right.
    pub fn edges(&self) -> impl Iterator<Item = T> + '_ {
        self.intervals.iter().take(self.count).flat_map(|&(l, r)| [l, r])
    }

    /// Whether the duration `t` (s) is blocked, with `close` (s) of slack at the edges.
    pub fn blocked(&self, t: T, close: T) -> bool {
        t < self.min - close
            || self.intervals.iter().take(self.count).any(|&(l, r)| t > l + close && t < r - close)
    }
}
