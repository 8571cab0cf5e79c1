//! What defines an identification run ([`Protocol`]: trajectories, filter, estimator
//! weights, the nominal model and the `M(q)` check) and the nominal model itself.
//!
//! The standard protocol's choices and why: 30 s of training data (three periods of 10 s,
//! five harmonics up to 0.5 Hz, so the accelerations are a few rad/s^2 and the torques well
//! above the load-cell noise) and 14 s of held-out test data on other coefficients and a
//! 7 s period; an 8 Hz zero-phase filter (16 times the highest harmonic, a fifth of the
//! velocity filter of the servo), every second tick (250 Hz, far above the filtered band);
//! a validation trajectory of 7 s (other coefficients) that picks the consistent estimators'
//! MAP prior width `rho` from [`PRIOR_STDS`] ([`super::estimate`] says why the prior must be
//! that of a belief, not a tiny regulariser); OLS's ridge `1e-8` relative to the data, which
//! only fixes what the data cannot see; the nominal model 30 % off.
use super::estimate::Settings;
use super::excitation::ExcitationSpec;
use super::samples::Processing;
use crate::emulator::noise::{Rng, Stream};
use crate::emulator::perturb::perturb;
use inertial_ident::FitOptions;
use rbd_dynamics::Model;

/// Candidate relative standard deviations `rho` of the nominal model (the MAP prior's
/// width, [`super::estimate`]): from "the CAD model is good to 30 %" (`0.3`, the bound of the
/// nominal's perturbation) down to 3 %; the validation trajectory picks one.
pub const PRIOR_STDS: [f64; 4] = [0.3, 0.1, 0.03, 0.01];

/// Mixed into the validation trajectory's seed (distinct from training `2 s`, test `2 s + 1`).
const VALIDATION_SEED: u64 = 0x5641_4c49_4441_5445;

/// Which samples the fits see.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DataSource {
    /// Filtered sensor data (what a real identification has).
    Measured,
    /// The plant's true state, acceleration and actuator torque (tests).
    Exact,
}

/// Everything that defines an identification run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Protocol {
    /// Seed (trajectories, noise).
    pub seed: u64,
    /// `standard` or `quick` (the `taskspace-sim identify` flag that selects it).
    pub name: &'static str,
    /// Training trajectory.
    pub train: ExcitationSpec,
    /// Held-out test trajectory.
    pub test: ExcitationSpec,
    /// Validation trajectory (selects the prior's width; neither trained on nor reported as
    /// the held-out error).
    pub validation: ExcitationSpec,
    /// Filtering and decimation.
    pub processing: Processing,
    /// Measured or exact samples.
    pub data: DataSource,
    /// Estimator weights and budgets.
    pub settings: Settings,
    /// Perturbation of the nominal model.
    pub nominal_fraction: f64,
    /// Seed of the nominal model (fixed: a CAD model does not change with the noise).
    pub nominal_seed: u64,
    /// Random postures of the `M(q)` check.
    pub postures: usize,
}

impl Protocol {
    /// The documented protocol (module docs): 30 s of training, 14 s of test data.
    pub fn standard(seed: u64) -> Self {
        let spec = |seed, period, periods| ExcitationSpec {
            seed,
            period,
            periods,
            ramp: 0.5 * period,
            velocity_fraction: 0.5,
            acceleration_max: 8.0,
            margin: 0.15,
            bandwidth: 30.0,
        };
        Self {
            seed,
            name: "standard",
            train: spec(seed.wrapping_mul(2), 10.0, 3),
            test: spec(seed.wrapping_mul(2).wrapping_add(1), 7.0, 2),
            validation: spec(seed.wrapping_mul(2) ^ VALIDATION_SEED, 7.0, 1),
            processing: Processing { cutoff_hz: 8.0, trim_end: 0.5, decimate: 2 },
            data: DataSource::Measured,
            settings: Settings {
                rel: 1e-8,
                path_start: 1e-2,
                path_factor: 1e-2,
                opts: FitOptions { second_order: false, ..FitOptions::default() },
                newton_iterations: 300,
                gd_iterations: 2000,
                prior_stds: PRIOR_STDS,
            },
            nominal_fraction: 0.3,
            nominal_seed: 1,
            postures: 10_000,
        }
    }

    /// A short protocol for tests: 8 s of training and 3 s of test data, 1,000 postures.
    pub fn quick(seed: u64) -> Self {
        let mut p = Self::standard(seed);
        (p.train.period, p.train.periods, p.train.ramp) = (4.0, 2, 1.5);
        (p.test.period, p.test.periods, p.test.ramp) = (3.0, 1, 1.0);
        (p.validation.period, p.validation.periods, p.validation.ramp) = (3.0, 1, 1.0);
        p.processing.decimate = 4;
        p.settings.gd_iterations = 0;
        p.postures = 1000;
        p.name = "quick";
        p
    }
}

/// The nominal model: [`perturb`] of `truth` by `fraction`, viscous friction scaled too.
pub fn nominal_model<const N: usize>(
    truth: &Model<f64, N>,
    fraction: f64,
    seed: u64,
) -> Model<f64, N> {
    let m = perturb(truth, fraction, seed);
    let mut rng = Rng::stream(seed ^ 0x5649_5343, Stream::Model);
    let mut viscous = *m.viscous();
    for d in viscous.iter_mut() {
        *d *= rng.uniform_in(1.0 - fraction, 1.0 + fraction);
    }
    m.with_viscous_unchecked(viscous)
}
