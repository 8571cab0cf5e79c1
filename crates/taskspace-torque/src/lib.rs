#![doc = include_str!("../README.md")]
//!
//! | module | what |
//! |---|---|
//! | [`model`] | the actuator's linearised parameters ([`ActuatorModel`]) and the plant gain |
//! | [`gains`] | the gain rule ([`Gains::derive`]) |
//! | [`status`] | fault and saturation flags ([`Status`]) |
//! | [`joint`] | one joint's loop ([`JointTorqueLoop`]) |
//! | [`loops`] | `N` joints ([`TorqueLoops`]) |
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]

pub mod gains;
pub mod joint;
pub mod loops;
pub mod model;
pub mod status;

pub use gains::{GainError, Gains};
pub use joint::{JointTorqueLoop, LoopConfig, TorqueInput};
pub use loops::TorqueLoops;
pub use model::ActuatorModel;
pub use status::Status;
