//! Collision thresholds from a measured no-contact residual plus a margin.
//!
//! In: residuals `r` (N m, N per joint) of a run without contact (the motions the arm will
//! make, at the gains and noise it will have), streamed into [`NoContactPeak`]; a
//! [`Margin`]. Out: thresholds `r_th,i = factor * peak_i + offset` (N m), where `peak_i =
//! max_t |r_i(t)|`.
//!
//! The residual of a contact-free motion is not zero (friction, model error, sensor noise:
//! [`crate::observer`]); a threshold must sit above it or the detector fires on the arm's
//! own motion, and the margin covers what the measurement run did not visit (Haddadin et
//! al., "Robot Collisions: A Survey on Detection, Isolation, and Identification", IEEE
//! T-RO 33(6), 2017, sec. 4: thresholds "chosen to avoid false positives" from the
//! residual of free motion). [`crate::detect::DetectorConfig::checked`] refuses a
//! threshold at or below the peak.
use crate::{ConfigError, NonFinite};
use fpu_real::Real;
use nalgebra::SVector;

/// `r_th = factor * peak + offset`, in the residual's scalar (so that an `f32` firmware
/// derives its thresholds without software double precision).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Margin<T: Real> {
    /// Factor on the peak, at least 1.
    pub factor: T,
    /// Offset (N m), at least 0.
    pub offset: T,
}

impl<T: Real> Margin<T> {
    /// The rule: 1.5 times the peak plus 0.5 N m, half as much again for postures and speeds
    /// the measurement did not visit, and a floor above the torque sensor's resolution.
    pub fn rule() -> Self {
        Margin { factor: T::c(1.5), offset: T::c(0.5) }
    }
}

impl<T: Real> Default for Margin<T> {
    /// [`Margin::rule`].
    fn default() -> Self {
        Self::rule()
    }
}

/// The running peak `max_t |r_i(t)|` of a no-contact run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoContactPeak<T: Real, const N: usize> {
    peak: SVector<T, N>,
    samples: u32,
}

impl<T: Real, const N: usize> Default for NoContactPeak<T, N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real, const N: usize> NoContactPeak<T, N> {
    /// No samples yet.
    pub fn new() -> Self {
        Self { peak: SVector::zeros(), samples: 0 }
    }

    /// Adds one residual; a non-finite one is refused.
    pub fn add(&mut self, r: &SVector<T, N>) -> Result<(), NonFinite> {
        if !r.iter().all(|x| x.finite()) {
            return Err(NonFinite);
        }
        for i in 0..N {
            self.peak[i] = self.peak[i].max(r[i].abs());
        }
        self.samples = self.samples.saturating_add(1);
        Ok(())
    }

    /// `max_t |r_i|` so far.
    pub fn peak(&self) -> &SVector<T, N> {
        &self.peak
    }

    /// Number of residuals seen.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// The thresholds `factor * peak + offset`; refused for a factor below 1, a negative
    /// or non-finite offset, or no samples (`Threshold(0)`).
    pub fn thresholds(&self, margin: &Margin<T>) -> Result<SVector<T, N>, ConfigError> {
        let factor_ok = margin.factor >= T::one() && margin.factor.finite();
        let offset_ok = margin.offset >= T::zero() && margin.offset.finite();
        if !(factor_ok && offset_ok) {
            return Err(ConfigError::Margin);
        }
        if self.samples == 0 {
            return Err(ConfigError::Threshold(0));
        }
        Ok(self.peak.map(|p| p * margin.factor + margin.offset))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;

    #[test]
    fn the_thresholds_are_the_peak_plus_the_margin() {
        let mut p = NoContactPeak::<f64, 3>::new();
        assert_eq!(p.thresholds(&Margin::rule()), Err(ConfigError::Threshold(0)));
        p.add(&SVector::from([0.2, -1.0, 0.0])).unwrap();
        p.add(&SVector::from([-0.4, 0.5, 0.1])).unwrap();
        assert_eq!(p.add(&SVector::from([f64::NAN, 0.0, 0.0])), Err(NonFinite));
        assert_eq!(p.samples(), 2);
        let th = p.thresholds(&Margin::rule()).unwrap();
        assert!((th - SVector::from([1.1, 2.0, 0.65])).amax() < 1e-12, "{th}");
        let bad = Margin { factor: 0.9, offset: 0.0 };
        assert_eq!(p.thresholds(&bad), Err(ConfigError::Margin));
        let bad = Margin { factor: 1.0, offset: -0.1 };
        assert_eq!(p.thresholds(&bad), Err(ConfigError::Margin));
    }
}
