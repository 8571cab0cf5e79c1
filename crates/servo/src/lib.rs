#![doc = include_str!("../README.md")]
//!
//! # Modules
//!
//! The fault model is documented in [`fault`]; a controller plugs in through [`ControlLaw`].
//!
//! | module | what |
//! |---|---|
//! | [`config`] | the loop's and the fault model's parameters |
//! | [`fault`] | the fault model: detections, safe behaviours, the state machine `next` |
//! | [`flags`] | what a tick detected |
//! | [`limits`] | soft joint limits |
//! | [`rate`] | the torque-rate limit |
//! | [`law`] | the controller interface |
//! | [`servo`] | the tick |
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]
#![allow(non_snake_case)]

pub mod config;
pub mod fault;
pub mod flags;
pub mod law;
pub mod limits;
pub mod rate;
pub mod servo;

pub use config::{FaultConfig, ServoConfig, ServoConfigError, Watchdog};
pub use fault::{next, Action, Event, Fault, FrameFault, ServoState, Transition, TRANSITIONS};
pub use flags::Flags;
pub use law::ControlLaw;
pub use servo::{Output, ServoLoop, TickReport};
