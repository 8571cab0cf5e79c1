//! The lossy-link scenario: which sensor frames the emulated link between the arm and the
//! servo delivers, phase by phase, and what the servo's link-quality monitor must then do,
//! derived from its thresholds.
//!
//! In: the monitor's thresholds ([`LinkQuality`]: a window of `W` ticks, poor below `E`
//! good frames, good again at `X`), derived as the link node derives them: the delay margin
//! `D` (extra servo ticks) of the controller's gains at the start posture
//! ([`taskspace_link::delay::delay_margin`]), then [`LinkQuality::from_delay_margin`]; and
//! the watchdog's `recovery_frames`. Out: per tick since the injection, whether its sensor
//! frame arrives ([`LossyLink::delivers`]), and from the servo's per-tick state the measures
//! and verdict of [`LinkOutcome`].
//!
//! Pattern: three phases of [`PHASE_WINDOWS`] windows each, then every frame again (the end
//! of the injection). In a phase of `g` good frames per window, tick `i` delivers iff
//! `floor((i + 1) g / W) > floor(i g / W)` (the losses spread evenly, as Bresenham's line
//! spreads its steps): every `W` consecutive ticks of a phase deliver exactly `g`, a window
//! across two phases of whole windows between the two counts, and no gap is longer than
//! `ceil(W / g) - 1` ticks, so the gap watchdog stays out of it. The phases and what each
//! requires:
//! 1. `g = E`, at the entry threshold, not below it: the law keeps running, no hold;
//! 2. `g = E - 1`, below the entry: `LINK_POOR` and the hold within one window;
//! 3. `g = X - 1`, at or above the entry and below the exit: the hold lasts (hysteresis);
//! 4. every frame: within `max(W, recovery_frames)` ticks the window is full (`W >= X`) and
//!    the run of good frames complete, so the law re-engages by then.
//!
//! A link losing whole bus cycles loses the command of a cycle whose sensor frame it lost,
//! and that command is the repeat of the last one (the servo repeats over a rejected frame):
//! the plant sees the same torque, so losing the sensor frames is the whole effect here.
//! Reference: K. J. Astrom, R. M. Murray, *Feedback Systems*, 2nd ed., 2021, sec. 10.3 (the
//! delay margin behind the thresholds, `taskspace_servo::link`).
use super::inject::Row;
use crate::emulator::config::SimConfig;
use nalgebra::SVector;
use rbd_dynamics::Model;
use taskspace_control::Config;
use taskspace_servo::{Flags, LinkQuality, Watchdog};

/// Windows per phase: one to reach the phase's count, one at it.
pub const PHASE_WINDOWS: u32 = 2;
/// The phases with losses.
pub const PHASES: u32 = 3;

/// The loss pattern of one run and the thresholds it tests.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LossyLink {
    /// The delay margin of the controller's gains (extra servo ticks).
    pub delay_margin: f64,
    /// The monitor's thresholds, from the delay margin.
    pub quality: LinkQuality,
    /// Good frames in a row that end the watchdog's hold.
    pub recovery_frames: u32,
}

/// What the monitor did in one run of the pattern, against what its thresholds require.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkOutcome {
    /// The pattern and thresholds.
    pub link: LossyLink,
    /// Ticks of phase 1 (at the entry threshold) held or flagged `LINK_POOR`: must be 0.
    pub held_at_entry: u32,
    /// From the start of phase 2 to the first held tick flagged `LINK_POOR` (s); `None`:
    /// not within phase 2.
    pub hold: Option<f64>,
    /// Ticks not held from the hold's start to the end of phase 3: must be 0.
    pub released: u32,
    /// From the end of phase 3 (every frame again) to the law running again (s); `None`:
    /// not in the run.
    pub engage: Option<f64>,
    /// The hold's deadline (s): one window.
    pub hold_deadline: f64,
    /// The re-engagement's deadline (s): `max(W, recovery_frames)` ticks.
    pub engage_deadline: f64,
}

impl LossyLink {
    /// The pattern for `gains` on `model` at `q0`, the loop timing of `cfg`, the watchdog
    /// `watchdog` (module docs).
    pub fn derive<const N: usize>(
        gains: &Config<f64, N>,
        model: &Model<f64, N>,
        q0: &SVector<f64, N>,
        cfg: &SimConfig<N>,
        watchdog: &Watchdog<f64>,
    ) -> Self {
        let delay_margin =
            taskspace_link::delay::delay_margin(gains, model, q0, &cfg.loop_timing());
        let quality = LinkQuality::from_delay_margin(delay_margin);
        Self { delay_margin, quality, recovery_frames: watchdog.recovery_frames }
    }

    /// Ticks of one phase.
    pub fn phase_ticks(&self) -> u64 {
        u64::from(PHASE_WINDOWS * self.quality.window)
    }

    /// Good frames per window in phases 1-3.
    pub fn good_per_window(&self) -> [u32; PHASES as usize] {
        let q = &self.quality;
        [q.enter_below, q.enter_below.saturating_sub(1), q.exit_at.saturating_sub(1)]
    }

    /// Whether the frame of tick `i` after the injection's start arrives.
    pub fn delivers(&self, i: u64) -> bool {
        let phase = i / self.phase_ticks().max(1);
        let Some(&g) = self.good_per_window().get(phase as usize) else { return true };
        let (w, j) = (u64::from(self.quality.window.max(1)), i % self.phase_ticks().max(1));
        (j + 1) * u64::from(g) / w > j * u64::from(g) / w
    }

    /// The measures from the servo's ticks since the injection's start, at the period
    /// `dt` (s).
    pub(super) fn check(&self, ticks: &[Row], dt: f64) -> LinkOutcome {
        let p = self.phase_ticks() as usize;
        let poor = |r: &Row| r.held && r.flags.contains(Flags::LINK_POOR);
        let phase = |k: usize| ticks.iter().skip(k * p).take(p);
        let held_at_entry =
            phase(0).filter(|r| r.held || r.flags.contains(Flags::LINK_POOR)).count() as u32;
        let start = phase(1).position(poor);
        let released = start.map_or(0, |s| {
            ticks.iter().take(PHASES as usize * p).skip(p + s).filter(|r| !r.held).count() as u32
        });
        let engage = ticks.iter().skip(PHASES as usize * p).position(|r| r.running);
        let w = self.quality.window;
        LinkOutcome {
            link: *self,
            held_at_entry,
            hold: start.map(|s| s as f64 * dt),
            released,
            engage: engage.map(|e| e as f64 * dt),
            hold_deadline: f64::from(w) * dt,
            engage_deadline: f64::from(w.max(self.recovery_frames)) * dt,
        }
    }
}

impl LinkOutcome {
    /// Whether the monitor did what its thresholds require (module docs).
    pub fn passed(&self) -> bool {
        let within = |t: Option<f64>, d: f64| t.is_some_and(|t| t <= d + 1e-9);
        self.held_at_entry == 0
            && within(self.hold, self.hold_deadline)
            && self.released == 0
            && within(self.engage, self.engage_deadline)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn link(enter_below: u32, exit_at: u32) -> LossyLink {
        let quality = LinkQuality { window: 32, enter_below, exit_at };
        LossyLink { delay_margin: 3.0, quality, recovery_frames: 10 }
    }

    #[test]
    fn every_window_holds_the_phase_count_or_between_two_phases() {
        let l = link(20, 24);
        let n = (PHASES + 1) as u64 * l.phase_ticks();
        let got: Vec<bool> = (0..n).map(|i| l.delivers(i)).collect();
        let p = l.phase_ticks() as usize;
        for (end, _) in got.iter().enumerate().skip(31) {
            let count = got[end - 31..=end].iter().filter(|x| **x).count() as u32;
            let (a, b) = ((end - 31) / p, end / p);
            let g = |k: usize| l.good_per_window().get(k).copied().unwrap_or(32);
            let (lo, hi) = (g(a).min(g(b)), g(a).max(g(b)));
            assert!((lo..=hi).contains(&count), "window ending {end}: {count}");
        }
        // No gap longer than ceil(32 / 19) - 1 = 1 tick in the phase below the entry.
        assert!(got.windows(2).all(|w| w[0] || w[1]));
    }

    #[test]
    fn the_verdict_needs_each_requirement() {
        let l = link(20, 24);
        let p = l.phase_ticks() as usize;
        let row = |held: bool, poor: bool| Row {
            tp: 0.0,
            flags: if poor { Flags::LINK_POOR } else { Flags::NONE },
            running: !held,
            held,
            e: 0.0,
        };
        // Held from 10 ticks into phase 2 to 5 ticks after the losses end.
        let mut ticks: Vec<Row> = (0..5 * p)
            .map(|k| {
                let held = (p + 10..3 * p + 5).contains(&k);
                row(held, held)
            })
            .collect();
        let dt = 0.002;
        let ok = l.check(&ticks, dt);
        assert!(ok.passed(), "{ok:?}");
        assert_eq!((ok.hold, ok.engage), (Some(10.0 * dt), Some(5.0 * dt)));
        ticks[2 * p] = row(false, false);
        let released = l.check(&ticks, dt);
        assert_eq!(released.released, 1);
        assert!(!released.passed());
        ticks[2 * p] = row(true, true);
        ticks[3] = row(false, true);
        assert!(!l.check(&ticks, dt).passed(), "flagged at the entry threshold");
        ticks[3] = row(false, false);
        for t in ticks.iter_mut().skip(3 * p) {
            *t = row(true, true);
        }
        let never = l.check(&ticks, dt);
        assert_eq!(never.engage, None, "never re-engaged");
        assert!(!never.passed());
    }
}
