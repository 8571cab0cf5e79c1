//! The link-quality monitor: the fraction of good frames over the last `window` ticks, with
//! hysteresis, to hold the arm safely while the link is too poor for the law.
//!
//! In: per tick, whether the frame was accepted. Out: whether the link is poor. A lost
//! frame makes the loop act on an older sample (the last command is repeated), an extra
//! delay of one tick per tick lost; with a fraction `f` of the frames arriving, lost
//! independently, in both directions alike (one line), the loop closes on a fraction `f^2`
//! of the ticks and the mean extra delay is `(1 - f^2) / f^2` ticks. The loop tolerates
//! `D` extra ticks of delay before its least phase margin is gone (the delay margin,
//! [`LinkQuality::from_delay_margin`]; the link node measures it at setup with
//! `taskspace_control::margins` at growing delays). The link is *poor* once the mean extra
//! delay exceeds `D / 2` (half the delay margin kept as the safety factor of
//! `taskspace-control`'s accepted margin), `f^2 < 1 / (1 + D/2)`, and *good* again once
//! it is within `D / 4`, `f^2 >= 1 / (1 + D/4)`: the gap between the two thresholds is the
//! hysteresis that keeps a link near the threshold from toggling the law on and off.
//! Reference: K. J. Astrom, R. M. Murray, *Feedback Systems*, 2nd ed., 2021, sec. 10.3
//! (delay margin); the window is a moving average of the loss indicator.
use fpu_real::Real;

/// The thresholds: good frames of the last [`LinkQuality::window`] ticks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LinkQuality {
    /// Ticks of the window (1 to 32).
    pub window: u32,
    /// Fewer good frames than this in a full window: the link is poor.
    pub enter_below: u32,
    /// At least this many in the window: the link is good again.
    pub exit_at: u32,
}

impl LinkQuality {
    /// The ticks of the window: 32 (64 ms at 500 Hz), a few periods of the slowest loop.
    pub const WINDOW: u32 = 32;

    /// The thresholds for a loop with `delay_margin` extra ticks of delay (module docs);
    /// a margin that is not a positive number gives the strictest monitor (poor below a
    /// full window, good only at a full window).
    pub fn from_delay_margin<T: Real>(delay_margin: T) -> Self {
        let w = T::from_count(Self::WINDOW);
        let count = |frac_sq: T| {
            // Good frames `w sqrt(frac_sq)`, rounded up, within [1, window].
            let n = w * frac_sq.root();
            let mut k = 1u32;
            while k < Self::WINDOW && T::from_count(k) < n {
                k += 1;
            }
            k
        };
        if !(delay_margin > T::zero()) || !delay_margin.finite() {
            return Self { window: Self::WINDOW, enter_below: Self::WINDOW, exit_at: Self::WINDOW };
        }
        let enter = T::one() / (T::one() + delay_margin / T::c(2.0));
        let exit = T::one() / (T::one() + delay_margin / T::c(4.0));
        Self { window: Self::WINDOW, enter_below: count(enter), exit_at: count(exit) }
    }
}

/// The monitor's state: the last ticks' outcomes and the verdict.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LinkMonitor {
    /// Bit `k`: the frame `k` ticks ago was good.
    history: u32,
    /// Ticks recorded, up to the window.
    seen: u32,
    poor: bool,
}

impl LinkMonitor {
    /// Records one tick; whether the link is poor after it. Until a full window is seen the
    /// link counts as good (engaging needs no history).
    pub fn record(&mut self, good: bool, q: &LinkQuality) -> bool {
        let window = q.window.clamp(1, 32);
        let mask = if window == 32 { u32::MAX } else { (1u32 << window) - 1 };
        self.history = ((self.history << 1) | u32::from(good)) & mask;
        self.seen = (self.seen + 1).min(window);
        let n = self.history.count_ones();
        if self.seen == window {
            if !self.poor && n < q.enter_below {
                self.poor = true;
            } else if self.poor && n >= q.exit_at {
                self.poor = false;
            }
        }
        self.poor
    }

    /// Whether the link is poor.
    pub fn poor(&self) -> bool {
        self.poor
    }

    /// Good frames in the window.
    pub fn good(&self) -> u32 {
        self.history.count_ones()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thresholds_follow_the_delay_margin() {
        // D = 3 ticks: enter below f = sqrt(0.4) (21 of 32), exit at sqrt(4/7) (25 of 32).
        let q = LinkQuality::from_delay_margin(3.0f64);
        assert_eq!((q.window, q.enter_below, q.exit_at), (32, 21, 25));
        let strict = LinkQuality::from_delay_margin(f64::NAN);
        assert_eq!((strict.enter_below, strict.exit_at), (32, 32));
        let loose = LinkQuality::from_delay_margin(100.0f64);
        assert!(loose.enter_below < q.enter_below && loose.exit_at > loose.enter_below);
    }

    #[test]
    fn poor_below_the_entry_good_again_at_the_exit_not_between() {
        let q = LinkQuality { window: 8, enter_below: 4, exit_at: 7 };
        let mut m = LinkMonitor::default();
        for _ in 0..7 {
            assert!(!m.record(false, &q), "no verdict before a full window");
        }
        assert!(m.record(false, &q), "a full window of losses");
        for _ in 0..5 {
            m.record(true, &q);
        }
        assert!(m.poor() && m.good() == 5, "5 of 8: between the thresholds, still poor");
        m.record(true, &q);
        m.record(true, &q);
        assert!(!m.poor(), "7 of 8: good");
        for _ in 0..3 {
            m.record(false, &q);
        }
        assert!(!m.poor() && m.good() == 5, "5 of 8 from good: still good");
        m.record(false, &q);
        m.record(false, &q);
        assert!(m.poor(), "3 of 8");
    }
}
