//! The momentum observer's gains `K_O` from a bandwidth, and their discrete poles.
//!
//! In: the control period `dt` (s) and a bandwidth per joint `f_i` (Hz). Out:
//! [`ObserverGains`] with `K_O,i = 2 pi f_i` (1/s) and the pole `a_i = exp(-K_O,i dt)` of
//! the discrete residual.
//!
//! Rule: in continuous time the residual obeys `rd = K_O (tau_ext - r)` (De Luca et al.,
//! "Collision detection and safe reaction with the DLR-III lightweight manipulator arm",
//! IROS 2006): each joint's residual is a first-order low-pass of its external torque with
//! corner `K_O,i`, whatever the arm's inertia, so the bandwidth alone sets the gain and no
//! model quantity enters. Sampled at `dt` with the torque held over a period, the exact
//! discretisation of that low-pass has the pole `a_i = exp(-K_O,i dt)`. [`ObserverGains::rule`]
//! picks `K_O = 0.1 / dt` on every joint (8 Hz at the 500 Hz servo rate: a step of
//! external torque is within 1 % after `ln(100) / K_O` = 92 ms), a tenth of the rate so that
//! the residual, a scaled momentum difference, does not pass the velocity noise of a single
//! period. Refused: `dt` or any `f_i` not positive and finite, and `K_O,i dt > 1` (a corner
//! above the rate divided by `2 pi`, where the residual is essentially the one-period
//! momentum difference). The construction computes in `T` alone (the pole by
//! [`Real::exponential`]), so that an `f32` firmware builds its gains on a single-precision
//! FPU without software double precision, and the host's `f32` gains have the target's bits.
use crate::ConfigError;
use fpu_real::Real;
use nalgebra::SVector;

/// `K_O dt` of [`ObserverGains::rule`].
pub const RULE_GAIN_TIMES_DT: f64 = 0.1;

/// Validated observer gains at one control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverGains<T: Real, const N: usize> {
    dt: T,
    k: SVector<T, N>,
    pole: SVector<T, N>,
}

impl<T: Real, const N: usize> ObserverGains<T, N> {
    /// Gains of bandwidths `hz` (per joint) at the period `dt` (module docs).
    pub fn from_bandwidth(dt: T, hz: &[T; N]) -> Result<Self, ConfigError> {
        if !dt.positive_finite() {
            return Err(ConfigError::Period);
        }
        let mut k = SVector::zeros();
        let mut pole = SVector::zeros();
        for (i, &f) in hz.iter().enumerate() {
            if !f.positive_finite() {
                return Err(ConfigError::Bandwidth(i));
            }
            let ki = T::c(core::f64::consts::TAU) * f;
            if ki * dt > T::one() {
                return Err(ConfigError::BandwidthAboveRate(i));
            }
            k[i] = ki;
            pole[i] = (-ki * dt).exponential();
        }
        Ok(Self { dt, k, pole })
    }

    /// The same bandwidth `hz` on every joint.
    pub fn uniform(dt: T, hz: T) -> Result<Self, ConfigError> {
        Self::from_bandwidth(dt, &[hz; N])
    }

    /// The default rule: `K_O = 0.1 / dt` on every joint (module docs).
    pub fn rule(dt: T) -> Result<Self, ConfigError> {
        Self::uniform(dt, Self::rule_hz(dt))
    }

    /// The bandwidth (Hz) of [`Self::rule`] at the period `dt` (s): `0.1 / (2 pi dt)`.
    pub fn rule_hz(dt: T) -> T {
        T::c(RULE_GAIN_TIMES_DT) / (T::c(core::f64::consts::TAU) * dt)
    }

    /// The control period (s).
    pub fn dt(&self) -> T {
        self.dt
    }

    /// `K_O` per joint (1/s).
    pub fn gain(&self) -> &SVector<T, N> {
        &self.k
    }

    /// The discrete pole `exp(-K_O dt)` per joint.
    pub fn pole(&self) -> &SVector<T, N> {
        &self.pole
    }

    /// The time (s) after which the residual of a step of external torque is within
    /// `fraction` (e.g. 0.01) of it on every joint: `ln(1 / fraction) / min K_O`, rounded
    /// up to whole periods; `fraction` is clamped to `[1e-9, 1]`. In `f64` (a figure for
    /// reports and tests, not for a tick).
    pub fn settling_time(&self, fraction: f64) -> f64 {
        let f = fraction.clamp(1e-9, 1.0);
        let k = self.k.iter().fold(f64::INFINITY, |m, k| m.min(k.f64()));
        let dt = self.dt.f64();
        libm::ceil(libm::log(1.0 / f) / (k * dt)) * dt
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_gives_a_tenth_of_the_rate() {
        let g = ObserverGains::<f64, 7>::rule(0.002).unwrap();
        assert!(g.gain().iter().all(|k| (k - 50.0).abs() < 1e-9));
        assert!(g.pole().iter().all(|a| (a - (-0.1f64).exp()).abs() < 1e-15));
        // ln(100) / 50 = 92.1 ms, whole periods.
        assert!((g.settling_time(0.01) - 0.094).abs() < 1e-12, "{}", g.settling_time(0.01));
    }

    #[test]
    fn bad_gains_are_refused() {
        type G = ObserverGains<f32, 3>;
        assert_eq!(G::from_bandwidth(0.0, &[1.0; 3]), Err(ConfigError::Period));
        assert_eq!(G::from_bandwidth(f32::NAN, &[1.0; 3]), Err(ConfigError::Period));
        assert_eq!(G::from_bandwidth(f32::INFINITY, &[1.0; 3]), Err(ConfigError::Period));
        assert_eq!(G::from_bandwidth(0.002, &[1.0, 0.0, 1.0]), Err(ConfigError::Bandwidth(1)));
        assert_eq!(G::from_bandwidth(0.002, &[1.0, 1.0, -2.0]), Err(ConfigError::Bandwidth(2)));
        assert_eq!(G::from_bandwidth(0.002, &[f32::NAN; 3]), Err(ConfigError::Bandwidth(0)));
        // 1 / (2 pi dt) = 79.6 Hz at 2 ms: just below is accepted, above is refused.
        assert!(G::uniform(0.002, 79.0).is_ok());
        assert_eq!(G::uniform(0.002, 80.0), Err(ConfigError::BandwidthAboveRate(0)));
    }

    #[test]
    fn f32_gains_are_those_of_f64_to_rounding() {
        let (g32, g64) = (
            ObserverGains::<f32, 7>::rule(0.002).unwrap(),
            ObserverGains::<f64, 7>::rule(0.002).unwrap(),
        );
        for i in 0..7 {
            let (k, a) = (f64::from(g32.gain()[i]), f64::from(g32.pole()[i]));
            assert!((k - g64.gain()[i]).abs() < 4.0 * f64::from(f32::EPSILON) * 50.0, "{k}");
            assert!((a - g64.pole()[i]).abs() < 4.0 * f64::from(f32::EPSILON), "{a}");
        }
    }
}
