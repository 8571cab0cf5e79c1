//! The configuration of collision detection in the loop and the torque of its reaction.
//!
//! In: the servo period `dt` (s), the observer bandwidths (Hz per joint), the detector's
//! thresholds (N m per joint) and tick filter, the measured peak of the residual without
//! contact (N m per joint, `taskspace_contact::NoContactPeak`), the [`Reaction`] and the
//! torque-rate limit of the reaction (N m/s per joint). Out: a validated
//! [`CollisionConfig`], or the [`CollisionConfigError`] naming what is wrong.
//!
//! Reactions (Haddadin, Albu-Schaeffer, De Luca, Hirzinger, "Collision detection and
//! reaction: a contribution to safe physical human-robot interaction", IROS 2008: strategy
//! 0, stop, and strategy 2, the "zero-gravity" torque mode), held from the detection until
//! the loop is reset and the law re-engages ([`crate::ServoLoop::reset`]):
//! - [`Reaction::Stop`]: `sat(g(q) + K (q_hit - q) - D_l qd)`, the posture at the detection
//!   held by the soft limit's spring and damper of [`crate::FaultConfig`] (the law's own,
//!   derived for its loop, where it has one; else critically damped at 5 Hz on each joint's
//!   inertia). The arm stops where it hit; a contact it was pressed
//!   into stays loaded.
//! - [`Reaction::Compliant`]: `sat(g(q) - D qd)`, gravity compensation and the fault hold's
//!   joint damping: the arm floats, and the obstacle pushes it back out.
//!
//! Every command from the detection tick on changes by at most `torque_rate dt` per tick, so
//! that the switch from the law to the reaction is no torque step (the loop's own
//! `FaultConfig::torque_rate`, when set, applies on top).
use fpu_real::Real;
use nalgebra::SVector;
use taskspace_contact::{ConfigError, DetectorConfig, ObserverGains, Viscous};

/// What the loop does on a detected collision (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Reaction {
    /// Hold the posture of the detection, with damping.
    Stop,
    /// Gravity compensation and damping.
    #[default]
    Compliant,
}

/// Why a collision configuration was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CollisionConfigError {
    /// The observer's period or a bandwidth (its gain `K_O = 2 pi f`) is not positive and
    /// finite, or a gain is above the rate.
    Observer(ConfigError),
    /// A threshold is not positive and finite, is at or below the no-contact residual, or
    /// the tick filter is zero.
    Detector(ConfigError),
    /// Joint `0`'s torque-rate limit is not positive and finite.
    TorqueRate(usize),
    /// The observer's period is not the loop's.
    Period,
}

impl core::fmt::Display for CollisionConfigError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Observer(ConfigError::Period) => {
                f.write_str("collision observer: the period must be positive and finite")
            }
            Self::Observer(ConfigError::Bandwidth(i)) => {
                write!(f, "collision observer: the gain of joint {i} must be positive and finite")
            }
            Self::Observer(ConfigError::BandwidthAboveRate(i)) => {
                write!(f, "collision observer: the gain of joint {i} is above 1 / dt (the rate)")
            }
            Self::Detector(ConfigError::ThresholdBelowResidual(i)) => write!(
                f,
                "collision detector: the threshold of joint {i} is at or below the residual \
                 measured without contact (it would fire on the arm's own motion)"
            ),
            Self::Detector(ConfigError::Threshold(i)) => write!(
                f,
                "collision detector: the threshold of joint {i} must be positive and finite"
            ),
            Self::Detector(ConfigError::Ticks) => {
                f.write_str("collision detector: the tick filter needs at least one tick")
            }
            Self::Observer(e) | Self::Detector(e) => write!(f, "collision detection: {e:?}"),
            Self::TorqueRate(i) => write!(
                f,
                "collision reaction: the torque-rate limit of joint {i} must be positive and \
                 finite"
            ),
            Self::Period => f.write_str("collision observer: its period is not the loop's"),
        }
    }
}

/// Validated collision detection and reaction (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionConfig<T: Real, const N: usize> {
    /// The observer's gains at the loop's period.
    pub(crate) gains: ObserverGains<T, N>,
    /// Whether the observer subtracts the model's viscous friction.
    pub(crate) viscous: Viscous,
    /// Thresholds and tick filter.
    pub(crate) detector: DetectorConfig<T, N>,
    /// The reaction.
    pub(crate) reaction: Reaction,
    /// The reaction's torque-rate limit (N m/s).
    pub(crate) torque_rate: SVector<T, N>,
}

impl<T: Real, const N: usize> CollisionConfig<T, N> {
    /// The configuration of `dt` (s), observer bandwidths `hz` (Hz), `thresholds` (N m)
    /// held for `ticks`, checked against the no-contact peak `no_contact_peak` (N m), the
    /// `reaction` and its `torque_rate` (N m/s); refused as [`CollisionConfigError`] says.
    pub fn new(
        dt: T,
        hz: &[T; N],
        thresholds: &SVector<T, N>,
        ticks: u16,
        no_contact_peak: &SVector<T, N>,
        reaction: Reaction,
        torque_rate: &SVector<T, N>,
    ) -> Result<Self, CollisionConfigError> {
        let gains =
            ObserverGains::from_bandwidth(dt, hz).map_err(CollisionConfigError::Observer)?;
        let detector = DetectorConfig::checked(thresholds, ticks, no_contact_peak)
            .map_err(CollisionConfigError::Detector)?;
        if let Some(i) = torque_rate.iter().position(|r| !r.positive_finite()) {
            return Err(CollisionConfigError::TorqueRate(i));
        }
        let (viscous, torque_rate) = (Viscous::Ignore, *torque_rate);
        Ok(Self { gains, viscous, detector, reaction, torque_rate })
    }

    /// The same with the observer subtracting the model's viscous friction.
    pub fn with_viscous(mut self, viscous: Viscous) -> Self {
        self.viscous = viscous;
        self
    }

    /// The observer's gains.
    pub fn gains(&self) -> &ObserverGains<T, N> {
        &self.gains
    }

    /// The detector's thresholds and filter.
    pub fn detector(&self) -> &DetectorConfig<T, N> {
        &self.detector
    }

    /// The reaction.
    pub fn reaction(&self) -> Reaction {
        self.reaction
    }

    /// The reaction's torque-rate limit (N m/s).
    pub fn torque_rate(&self) -> &SVector<T, N> {
        &self.torque_rate
    }
}
