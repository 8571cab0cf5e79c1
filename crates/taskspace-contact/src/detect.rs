//! Collision detection: a threshold per joint on the residual, held for `n` consecutive
//! control periods, gives one event.
//!
//! In, per period: the residual `r` (N m, N per joint, [`crate::observer`]). Config: the
//! thresholds `r_th` (N m, N, positive; [`crate::thresholds`] derives them) and `n >= 1`.
//! Out: a [`Collision`] on the period the filter trips (once, until
//! [`DetectorState::reset`]): the joints whose `|r_i|` exceeded `r_th,i` for the last `n`
//! periods and the number of periods since the detector was reset.
//!
//! The count filter (Haddadin et al., "Robot Collisions: A Survey on Detection, Isolation,
//! and Identification", IEEE T-RO 33(6), 2017, sec. 4) rejects single-period spikes of
//! sensor noise; it adds exactly `n - 1` periods to the latency of a clean step, on top of
//! the observer's rise to the threshold (`-ln(1 - r_th / tau_ext) / K_O` for a step
//! `tau_ext > r_th`). A non-finite residual counts as an exceedance on that joint: an
//! observer that fails is not a reason to miss a collision.
use crate::ConfigError;
use fpu_real::Real;
use nalgebra::SVector;

/// Validated thresholds and time filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DetectorConfig<T: Real, const N: usize> {
    threshold: SVector<T, N>,
    ticks: u16,
}

impl<T: Real, const N: usize> DetectorConfig<T, N> {
    /// Thresholds `threshold` (N m, each positive and finite) held for `ticks >= 1` periods.
    pub fn new(threshold: &SVector<T, N>, ticks: u16) -> Result<Self, ConfigError> {
        if ticks == 0 {
            return Err(ConfigError::Ticks);
        }
        if let Some(i) = threshold.iter().position(|t| !t.positive_finite()) {
            return Err(ConfigError::Threshold(i));
        }
        Ok(Self { threshold: *threshold, ticks })
    }

    /// [`Self::new`], also refusing a threshold at or below `no_contact_peak`, the measured
    /// peak of the residual without contact ([`crate::thresholds::NoContactPeak::peak`]),
    /// where the detector would fire on the arm's own motion.
    pub fn checked(
        threshold: &SVector<T, N>,
        ticks: u16,
        no_contact_peak: &SVector<T, N>,
    ) -> Result<Self, ConfigError> {
        let c = Self::new(threshold, ticks)?;
        match (0..N).find(|&i| !(threshold[i] > no_contact_peak[i])) {
            Some(i) => Err(ConfigError::ThresholdBelowResidual(i)),
            None => Ok(c),
        }
    }

    /// The thresholds (N m).
    pub fn threshold(&self) -> &SVector<T, N> {
        &self.threshold
    }

    /// Periods an exceedance must last.
    pub fn ticks(&self) -> u16 {
        self.ticks
    }
}

/// A detected collision.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Collision {
    /// Bit `i` set: joint `i` was over its threshold for the last `n` periods (joints
    /// beyond 31 are not reported).
    pub joints: u32,
    /// Periods since [`DetectorState::reset`] (or creation), counting this one.
    pub tick: u32,
}

/// Per-joint exceedance counts and whether the detector has tripped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DetectorState<const N: usize> {
    count: [u16; N],
    tick: u32,
    tripped: Option<Collision>,
}

impl<const N: usize> Default for DetectorState<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> DetectorState<N> {
    /// Untripped, no counts.
    pub const fn new() -> Self {
        Self { count: [0; N], tick: 0, tripped: None }
    }

    /// Back to [`Self::new`].
    pub fn reset(&mut self) {
        *self = Self::new();
    }

    /// The event this detector tripped with, if it has.
    pub fn tripped(&self) -> Option<Collision> {
        self.tripped
    }

    /// One period: `Some` on the period the detector trips, `None` otherwise (also after).
    pub fn update<T: Real>(
        &mut self,
        cfg: &DetectorConfig<T, N>,
        r: &SVector<T, N>,
    ) -> Option<Collision> {
        self.tick = self.tick.saturating_add(1);
        let mut joints = 0u32;
        for i in 0..N {
            // `!(|r| <= th)`: a NaN residual counts as over.
            let over = !(r[i].abs() <= cfg.threshold[i]);
            self.count[i] = if over { self.count[i].saturating_add(1) } else { 0 };
            if self.count[i] >= cfg.ticks && i < 32 {
                joints |= 1 << i;
            }
        }
        if joints == 0 || self.tripped.is_some() {
            return None;
        }
        let event = Collision { joints, tick: self.tick };
        self.tripped = Some(event);
        Some(event)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;

    type V3 = SVector<f64, 3>;

    #[test]
    fn an_exceedance_must_last_n_ticks() {
        let cfg = DetectorConfig::new(&V3::from([1.0, 2.0, 3.0]), 3).unwrap();
        let mut st = DetectorState::new();
        let quiet = V3::from([0.9, -1.9, 2.9]);
        let over = V3::from([0.0, -2.5, 0.0]);
        // Two periods over, then quiet: the count restarts, no event.
        assert_eq!(st.update(&cfg, &over), None);
        assert_eq!(st.update(&cfg, &over), None);
        assert_eq!(st.update(&cfg, &quiet), None);
        assert_eq!(st.update(&cfg, &over), None);
        assert_eq!(st.update(&cfg, &over), None);
        assert_eq!(st.update(&cfg, &over), Some(Collision { joints: 0b010, tick: 6 }));
        // Reported once.
        assert_eq!(st.update(&cfg, &over), None);
        assert_eq!(st.tripped(), Some(Collision { joints: 0b010, tick: 6 }));
        st.reset();
        assert_eq!(st.tripped(), None);
    }

    #[test]
    fn nan_counts_as_over() {
        let cfg = DetectorConfig::new(&V3::from([1.0; 3]), 1).unwrap();
        let mut st = DetectorState::new();
        let e = st.update(&cfg, &V3::from([0.0, f64::NAN, 0.0])).unwrap();
        assert_eq!(e.joints, 0b010);
    }

    #[test]
    fn bad_configurations_are_refused() {
        let th = V3::from([1.0, 2.0, 3.0]);
        assert_eq!(DetectorConfig::new(&th, 0), Err(ConfigError::Ticks));
        let bad = V3::from([1.0, 0.0, 3.0]);
        assert_eq!(DetectorConfig::new(&bad, 2), Err(ConfigError::Threshold(1)));
        let peak = V3::from([0.5, 1.5, 3.0]);
        assert_eq!(
            DetectorConfig::checked(&th, 2, &peak),
            Err(ConfigError::ThresholdBelowResidual(2))
        );
        assert!(DetectorConfig::checked(&th, 2, &V3::from([0.5, 1.5, 2.9])).is_ok());
    }
}
