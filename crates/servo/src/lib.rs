//! The servo loop that firmware links: per tick it reads the joint sensors, rejects bad
//! frames, estimates joint velocities (causal difference + first-order low-pass), runs the
//! selected control law, adds soft joint limits, saturates the torques and writes them,
//! keeping a small, documented fault state machine ([`fault`]).
//!
//! It owns no hardware: sensors and actuators come in through the `taskspace-hal` traits on every
//! tick, and the controller through the [`ControlLaw`] trait (implemented for the
//! task-space controllers of `taskspace-control` and by any test law). `no_std`, no allocation, no
//! panics; generic over `f32`/`f64` and the number of joints.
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
