#![doc = include_str!("../README.md")]
//!
//! # Use
//!
//! The controllers are those of SPEC sec. 3 (null space and orientation: SPEC sec. 4).
//! A servo loop owns a [`TaskController`] per arm, [`engage`](TaskController::engage)s it
//! at the measured state and calls [`tick`](TaskController::tick) once per period with
//! the measured `q, qd` and the desired task state; it gets torques, a [`Status`] and the
//! task error. That is the signature of the servo loop's interface [`ControlLaw`](taskspace_law::ControlLaw) (crate
//! `taskspace-law`, which the controller implements with it: [`control_law`]), so any
//! loop that runs a `ControlLaw`, `taskspace-servo`'s among them, runs these controllers.
//!
//! | # | controller | module |
//! |---|---|---|
//! | 1, 2 | velocity-based, with / without joint velocity integration | `velocity` |
//! | 3 | acceleration-based, Hsu-Hauser-Sastry | `hhs` |
//! | 4, 5 | simplified acceleration-based, with / without `M` in the null space | `simplified` |
//! | 6 | Gauss / operational space (Khatib) | `osc` |
//! | 7, 8 | dynamical decoupling, null-space torque / acceleration | `decoupling` |
//!
//! Numerics (SPEC sec. 6): `J+` and `Jbar` are never formed; every law is written with
//! Cholesky solves of the small `M x M` matrices `J J^T` and `J M^-1 J^T` ([`pinv`]),
//! damped smoothly near singular postures, and with solves of `M`; projectors are applied
//! in rank-`M` form ([`nullspace`]). `Jdot qd` comes from the dynamics recursion, the full
//! `Jdot` that controller 3 needs from [`rbd_dynamics::jacobian_dot`].
//!
//! Feature `numerical-derivatives` (off by default): controller 3's `Jdot` and `d/dt(J+)`
//! by causal differences, the original experiments' method ([`Derivatives`]). Off by
//! default because it adds the differentiators' code and state to every controller, which
//! firmware that keeps the analytic derivatives would carry for nothing.
//!
//! References: J. Nakanishi, R. Cory, M. Mistry, J. Peters, S. Schaal, "Operational space
//! control: a theoretical and empirical comparison", IJRR 27(6), 2008 (the comparison the
//! SPEC restates); O. Khatib, "A unified approach for motion and force control of robot
//! manipulators", IEEE J. Robot. Autom. 3(1), 1987; P. Hsu, J. Hauser, S. Sastry, "Dynamic
//! control of redundant manipulators", J. Robotic Systems 6(2), 1989.
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]
#![allow(non_snake_case)]

pub mod check;
pub mod config;
pub mod control_law;
pub mod controller;
mod decoupling;
pub mod derive;
mod hhs;
#[cfg(test)]
mod hhs_reference;
mod joint;
pub mod kind;
mod law;
pub mod limits_objective;
pub mod margin;
pub mod modes;
pub mod null_inertia;
pub mod nullspace;
mod osc;
pub mod pinv;
pub mod safe;
pub mod sag;
mod simplified;
pub mod status;
pub mod task;
mod velocity;

pub use check::{check, margins, LoopMargin, MarginError, Margins};
pub use config::{
    joint_inertia, AccelGains, Config, ConfigError, Damping, Derivatives, JointGains, MassCheck,
    NullSpace, VelocityGains, ALPHA, GRAVITY_SAG, JOINT_COUPLING_MAX, JOINT_KD, JOINT_KP,
    NULL_INERTIA_FRACTION, NULL_KD, SAFE_KD, SOFT_LIMIT_HZ,
};
pub use controller::{TaskController, TaskDetail, TickInput, TickOutput};
pub use derive::{derive, Derivation, LoopFit};
pub use hamilton_quat::Quat;
pub use kind::ControllerKind;
pub use limits_objective::{JointLimits, NullObjective};
pub use margin::LoopTiming;
pub use modes::Mode;
pub use status::Status;
pub use task::{Desired, Measured, TaskError};
