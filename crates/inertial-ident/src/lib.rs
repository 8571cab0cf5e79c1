#![doc = include_str!("../README.md")]
//!
//! # Method
//!
//! The problem is that of SPEC section 5. Data flow: samples `(q, qd, qdd, tau)` -> [`rbd_dynamics::regressor::regressor`] ->
//! [`NormalEquations`] (`Y^T Y`, `Y^T tau`; streaming, `f64`) -> one of three estimators,
//! all minimising `|Y theta - tau|^2` plus a small prior toward a nominal model that fixes
//! the directions the data cannot see (the regressor is rank deficient: 52 of 77 for the
//! test arm):
//!
//! | estimator | parameters | prior | consistency | modules |
//! |---|---|---|---|---|
//! | regularised least squares | `theta` (11 per link) | ridge on `theta` | none | [`ols`] |
//! | virtual parameters, LM (or gradient descent) | `v` (SPEC sec. 5) | ridge on `v` | `m > 0`, `I_com >= 0`, `d >= 0` | [`virtual_params`], [`lm`], [`gd`] |
//! | log-Cholesky, LM | `phi` (Rucker & Wensing 2022) | entropic divergence | full, triangle inequalities included | [`log_cholesky`], [`entropic`], [`lm`] |
//!
//! Data come from periodic excitation ([`excitation`]). The nonlinear fits run through [`fit_path`], a continuation from a strong prior to a
//! negligible one ([`path`] says why; [`prior`] why the priors differ). [`consistency`]
//! checks the results per link and `M(q)` over postures.
//!
//! Memory for a 7-DOF arm (P = 77 parameters): normal equations 47 KB, OLS or the rank
//! ([`ols::spectrum`]) one more 47 KB array, Levenberg-Marquardt a 95 KB [`Workspace`]
//! (142 KB in all, beyond most Cortex-M4 parts' RAM: accumulate on the controller, fit on
//! the host, or identify a sub-chain); gradient descent only a few `P`-vectors on the stack.
//! All sizes are const generics: firmware picks `N` (and `P = 11 N`) and places the arrays
//! where it likes (the constructors are `const fn`, so they can initialise statics). Everything is `f64` (software floating point on a single-precision FPU):
//! identification is a background task, where accuracy matters more than speed.
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]
#![allow(non_snake_case)]

pub mod chol;
pub mod consistency;
pub mod entropic;
pub mod excitation;
pub mod fit;
pub mod gd;
pub mod jacobi;
pub mod link;
pub mod lm;
pub mod log_cholesky;
pub mod normal;
mod objective;
pub mod ols;
pub mod path;
pub mod prior;
pub mod stacked;
mod start;
pub mod virtual_params;

pub use consistency::{check_link, check_mass_matrix, LinkConsistency, MassMatrixCheck};
pub use excitation::Fourier;
pub use fit::{chain_free, chain_theta, Fit, FitOptions, FitReport, LinkMap, Stop, Workspace};
pub use gd::gradient_descent;
pub use link::Inconsistent;
pub use lm::levenberg_marquardt;
pub use log_cholesky::LogCholesky;
pub use normal::{NonFiniteSample, NormalEquations, SizeMismatch};
pub use ols::Prior;
pub use path::{fit_path, Method, Path, PriorKind};
pub use prior::{entropic_prior, free_ridge, FitPrior};
pub use stacked::{flatten, model_params, unflatten, with_params, ChainParams};
pub use virtual_params::Virtual;

#[cfg(test)]
pub(crate) mod test_util {
    //! Deterministic proptest configuration for the unit tests.
    use proptest::test_runner::{Config, RngSeed};

    /// Fixed seed, no persistence files.
    pub fn cfg(cases: u32) -> Config {
        Config {
            cases,
            rng_seed: RngSeed::Fixed(12345),
            failure_persistence: None,
            ..Config::default()
        }
    }

    /// Central finite differences of `f` at `x`, compared with `J[r][k]`; returns the
    /// largest error relative to `1 + |J|`.
    pub fn fd_error(
        f: impl Fn(&[f64; 11]) -> [f64; 11],
        J: &[[f64; 11]; 11],
        x: &[f64; 11],
    ) -> f64 {
        let mut worst = 0.0_f64;
        for k in 0..11 {
            let h = 1e-6 * (1.0 + x[k].abs());
            let (mut xp, mut xm) = (*x, *x);
            xp[k] += h;
            xm[k] -= h;
            let (fp, fm) = (f(&xp), f(&xm));
            for r in 0..11 {
                let fd = (fp[r] - fm[r]) / (2.0 * h);
                worst = worst.max((fd - J[r][k]).abs() / (1.0 + J[r][k].abs()));
            }
        }
        worst
    }
}
