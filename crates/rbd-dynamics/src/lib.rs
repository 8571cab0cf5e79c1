#![doc = include_str!("../README.md")]
//!
//! # Algorithms
//!
//! After R. Featherstone, *Rigid Body Dynamics Algorithms* (RBDA), Springer, 2008.
//!
//! `no_std`, allocation-free, generic over `f32`/`f64` and the number of joints `N`. The
//! algorithms never panic: non-finite input propagates to non-finite output, which callers
//! on the control path check (the controllers do).
//!
//! | module | computes | reference |
//! |---|---|---|
//! | [`kinematics`] | body and end-effector poses, body velocities | RBDA sec. 4.3 |
//! | [`jacobian`] | end-effector Jacobian and classical bias `Jdot qd` | RBDA sec. 4.4 |
//! | [`jacobian_dot`] | the full `Jdot` of the end-effector Jacobian, spatially or from `J` and `qd` | Siciliano et al. 2009, sec. 3.1; Haviland and Corke 2023 |
//! | [`rnea`] | `tau = M qdd + C + g`, `C + g`, `g` | RBDA sec. 5.3 |
//! | [`crba`] | `M(q)` | RBDA sec. 6.2 |
//! | [`aba`] | `qdd = M^-1 (tau - C - g)` | RBDA sec. 7.3 |
//! | [`cholesky`] | `M = L L^T`, solves | Golub & Van Loan, alg. 4.2.1 |
//! | [`regressor`] | `Y(q, qd, qdd)` with `tau = Y theta` | Atkeson, An, Hollerbach 1986 |
//! | [`state`] | everything a control tick needs, in one pass | |
//! | [`safe`] | the fallback torque `g - K qd`; torque saturation (one meaning of a limit) | |
//! | [`dynamics`] | the [`Dynamics`] trait: these quantities from `Model` or from generated code | |
//! | [`generated`] | the built-in robots' generated, robot-specialised kinematics and dynamics | RobCoGen (Frigerio et al., 2016) |
//! | [`one_pass`] | [`OnePass`]: `g` from `compute_all` at rest (one generated pass in firmware) | |
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]
#![allow(non_snake_case)]

#[cfg(feature = "std")]
extern crate std;

pub mod aba;
pub mod cholesky;
pub mod crba;
pub mod data;
pub mod dynamics;
pub mod generated;
#[cfg(feature = "std")]
pub mod io;
pub mod jacobian;
pub mod jacobian_dot;
mod joint;
pub mod kinematics;
pub mod model;
pub mod one_pass;
pub mod params;
pub mod regressor;
pub mod rnea;
pub mod robots;
pub mod safe;
pub mod state;

pub use cholesky::{Cholesky, NotPositiveDefinite};
pub use data::Data;
pub use dynamics::{mass_matrix, Dynamics};
pub use fpu_real::Real;
pub use model::{Joint, JointSpec, Model, ModelError, ModelParts, ModelSpec};
pub use one_pass::OnePass;
