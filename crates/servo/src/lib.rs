#![doc = include_str!("../README.md")]
//!
//! # Modules
//!
//! The fault model is documented in [`fault`]; a controller plugs in through [`ControlLaw`].
//!
//! | module | what |
//! |---|---|
//! | [`estimator`] | velocity by differentiation and low-pass (SPEC section 6) |
//! | [`fault`] | the fault model: detections, flags, safe behaviours, the state machine |
//! | [`limits`] | soft joint limits |
//! | [`law`] | the controller interface |
//! | [`servo`] | the tick |
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]
#![allow(non_snake_case)]

pub mod estimator;
pub mod fault;
pub mod law;
pub mod limits;
pub mod servo;

pub use estimator::VelocityEstimator;
pub use fault::{Fault, FaultConfig, Flags, FrameFault, Output, ServoState};
pub use law::ControlLaw;
pub use servo::{ServoConfig, ServoLoop, TickReport};
