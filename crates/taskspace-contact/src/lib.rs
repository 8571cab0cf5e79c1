#![doc = include_str!("../README.md")]
//!
//! # Algorithms
//!
//! | module | computes | reference |
//! |---|---|---|
//! | [`momentum`](mod@momentum) | `p = M(q) qd`, `C^T(q, qd) qd` and `g(q)`, exactly, in one O(N) recursion | RBDA ch. 5-6; Haddadin et al. 2017, sec. 5 |
//! | [`gains`] | the observer gains `K_O` from a bandwidth, and their discrete poles | De Luca et al. 2006 |
//! | [`observer`] | the residual `r`, the estimate of the external joint torques | De Luca and Mattone 2003; Haddadin et al. 2017, eq. 24 |
//! | [`wrench`] | the end-effector wrench `w = (J^T)^+ r`, damped near singularities | Nakamura and Hanafusa 1986 |
//! | [`thresholds`] | collision thresholds from a measured no-contact residual | Haddadin et al. 2017, sec. 4 |
//! | [`detect`] | collision events: a threshold per joint held for `n` consecutive ticks | Haddadin et al. 2017, sec. 4 |
//! | [`payload`] | mass and centre of mass of a load from wrenches at rest | Atkeson, An, Hollerbach 1986 (the gravity part) |
//! | [`holding`] | whether the arm can hold an estimated load within its torque limits | |
//!
//! Model/Data split throughout: a configuration is immutable and validated once
//! ([`ObserverGains`], [`DetectorConfig`]), the state it runs on is preallocated
//! ([`ObserverState`], [`DetectorState`], [`PayloadEstimator`]); a tick neither allocates
//! nor panics. Non-finite inputs are refused with [`NonFinite`] and leave the state as it
//! was. The servo loop runs the observer and the detector in its tick when configured
//! (`taskspace_servo::contact`), and so does the firmware's contact image (`f32` on a
//! Cortex-M4F: gains, thresholds and tick computed in `T` alone, no software double); the
//! wrench estimate (feature `wrench`, on by default) needs the controllers' damped
//! pseudo-inverse, which the loop does not link.
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]
#![allow(non_snake_case)]

pub mod detect;
pub mod gains;
pub mod holding;
pub mod momentum;
pub mod observer;
pub mod payload;
pub mod thresholds;
#[cfg(feature = "wrench")]
pub mod wrench;

pub use detect::{Collision, DetectorConfig, DetectorState};
pub use gains::ObserverGains;
pub use holding::{holding_margin, HoldingError};
pub use momentum::{momentum, Momentum};
pub use observer::{ObserverState, Viscous};
pub use payload::{Payload, PayloadError, PayloadEstimator};
pub use thresholds::{Margin, NoContactPeak};
#[cfg(feature = "wrench")]
pub use wrench::{ee_wrench, WrenchEstimate};

/// Why a configuration was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConfigError {
    /// The control period is not positive and finite.
    Period,
    /// Joint `0`'s observer bandwidth is not positive and finite.
    Bandwidth(usize),
    /// Joint `0`'s observer gain is above `1 / dt` (see [`gains`]).
    BandwidthAboveRate(usize),
    /// Joint `0`'s threshold is not positive and finite.
    Threshold(usize),
    /// Joint `0`'s threshold is at or below the measured no-contact residual.
    ThresholdBelowResidual(usize),
    /// The time filter needs at least one tick.
    Ticks,
    /// A margin factor below 1 or a negative or non-finite offset.
    Margin,
}

/// An input (`q`, `qd`, `tau`, a residual, a rotation) had a non-finite entry; nothing was
/// updated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NonFinite;

#[cfg(test)]
#[allow(clippy::panic)]
pub(crate) mod test_util {
    //! The test arm of the unit tests.
    use nalgebra::SVector;
    use rbd_dynamics::{robots::SARCOS_MASTER_ARM, Model, Real};

    /// The built-in 7-DOF arm in `T`.
    pub fn arm<T: Real>() -> Model<T, 7> {
        match Model::new(&SARCOS_MASTER_ARM) {
            Ok(m) => m,
            Err(e) => panic!("built-in arm refused: {e:?}"),
        }
    }

    /// A regular posture of the test arm (the emulator's start posture, perturbed by `s`).
    pub fn posture<T: Real>(s: f64) -> SVector<T, 7> {
        let deg = [30.0, 10.0, 0.0, 90.0, 0.0, 0.0, 0.0f64];
        SVector::from_fn(|i, _| T::c(deg[i].to_radians() + 0.3 * (1.7 * s + i as f64).sin()))
    }

    /// A joint velocity (rad/s) depending on `s`.
    pub fn velocity<T: Real>(s: f64) -> SVector<T, 7> {
        SVector::from_fn(|i, _| T::c(0.8 * (0.9 * s + 1.3 * i as f64).cos()))
    }
}
