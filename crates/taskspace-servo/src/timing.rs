//! The timing of the servo ticks: when a tick starts late, when it computes past its budget,
//! and the run of overrunning ticks that faults the loop (SPEC sec. 6; the `OVERRUN` row
//! of [`crate::fault`]).
//!
//! In: the clock's reading (µs) at a tick's start and after its write, when the loop is
//! ticked with a clock ([`crate::ServoLoop::tick_timed`]); the period `dt`, the lateness
//! tolerance and the compute budget (s, [`crate::FaultConfig`]). Out: whether the tick
//! overran, and whether the run of overrunning ticks is longer than allowed. Without a
//! clock nothing is late.
use fpu_real::Real;

/// A tick's start as the clock saw it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Start<T> {
    /// The clock's reading (µs); `None` without a clock.
    pub at: Option<u64>,
    /// The time since the previous tick's start (s), when that is later than the period
    /// allows.
    pub late: Option<T>,
}

/// The timing state across ticks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Timing {
    /// The start of the last tick with a clock.
    last_start: Option<u64>,
    /// Overrunning ticks in a row.
    overruns: u32,
}

impl Timing {
    /// A tick starts at `at`: late if more than `dt + tolerance` after the previous start
    /// (or not comparable with it).
    #[inline(always)]
    pub fn start<T: Real>(&mut self, at: Option<u64>, dt: T, tolerance: T) -> Start<T> {
        let mut late = None;
        if let (Some(s), Some(p)) = (at, self.last_start) {
            let period = seconds::<T>(s.saturating_sub(p));
            if !(period <= dt + tolerance) {
                late = Some(period);
            }
        }
        self.last_start = at.or(self.last_start);
        Start { at, late }
    }

    /// Whether a tick that started at `start` and wrote by `end` computed longer than
    /// `budget` (s).
    #[inline(always)]
    pub fn over_budget<T: Real>(start: &Start<T>, end: Option<u64>, budget: T) -> bool {
        match (start.at, end) {
            (Some(s), Some(e)) => !(seconds::<T>(e.saturating_sub(s)) <= budget),
            _ => false,
        }
    }

    /// Counts a tick into the run of overrunning ticks (an on-time tick ends the run);
    /// whether the run is longer than `max`.
    #[inline(always)]
    pub fn count(&mut self, overrun: bool, max: u32) -> bool {
        if overrun {
            self.overruns = self.overruns.saturating_add(1);
            self.overruns > max
        } else {
            self.overruns = 0;
            false
        }
    }

    /// Forgets the run of overrunning ticks (the loop's reset); the last start stays, so
    /// the next tick's lateness is still measured.
    pub fn reset(&mut self) {
        self.overruns = 0;
    }
}

/// Microseconds as seconds.
pub(crate) fn seconds<T: Real>(us: u64) -> T {
    // Saturated at u32::MAX us (71 min), far beyond every limit it is compared with, so the
    // conversion stays a single FPU instruction.
    T::from_count(u32::try_from(us).unwrap_or(u32::MAX)) * T::c(1e-6)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_start_later_than_the_tolerance_is_late_and_a_run_longer_than_max_faults() {
        let mut t = Timing::default();
        assert_eq!(t.start(Some(0), 2e-3, 5e-4), Start { at: Some(0), late: None });
        assert_eq!(t.start(Some(2_400), 2e-3, 5e-4).late, None, "within the tolerance");
        let late = t.start(Some(5_000), 2e-3_f64, 5e-4).late.unwrap_or(0.0);
        assert!((late - 2.6e-3).abs() < 1e-12, "{late}");
        // Without a clock nothing is late, and the last start is kept.
        assert_eq!(t.start::<f64>(None, 2e-3, 5e-4).late, None);
        assert!(t.start(Some(8_000), 2e-3, 5e-4).late.is_some());
        assert!(!t.count(true, 1) && t.count(true, 1), "the second overrun in a row");
        assert!(!t.count(false, 1) && !t.count(true, 1), "an on-time tick ends the run");
        t.reset();
        assert!(!t.count(true, 1));
    }

    #[test]
    fn a_tick_over_its_budget_overruns_only_with_a_clock() {
        let start = Start::<f32> { at: Some(100), late: None };
        assert!(!Timing::over_budget(&start, Some(2_100), 2e-3));
        assert!(Timing::over_budget(&start, Some(2_101), 2e-3));
        assert!(!Timing::over_budget(&Start::<f32> { at: None, late: None }, Some(9_999), 2e-3));
    }
}
