#![doc = include_str!("../README.md")]
//!
//! # Modules
//!
//! The fault model is documented in [`fault`]; a controller plugs in through [`ControlLaw`].
//!
//! | module | what |
//! |---|---|
//! | [`collision`] | collision detection's configuration and reactions |
//! | [`config`] | the loop's and the fault model's parameters |
//! | [`contact`] | the collision monitor the tick runs (none by default) |
//! | [`fault`] | the fault model: detections, safe behaviours, the state machine `next` |
//! | [`flags`] | what a tick detected |
//! | [`limits`] | soft joint limits |
//! | [`link`] | the link-quality monitor |
//! | [`rate`] | the torque-rate limit |
//! | [`servo`] | the tick, as its sequence of stages |
//! | `timing` | when a tick starts late or computes past its budget, the run of overruns |
//! | `accept` | whether a frame may be used, and the time since the last one that was |
//! | [`testing`] | stub laws for tests (feature `testing`) |
//!
//! # The law interface
//!
//! [`ControlLaw`] and the types of one tick, [`TickInput`] and [`TickOutput`], live in the
//! crate `taskspace-law`, below this one and below `taskspace-control`, and are re-exported
//! here so that a firmware names them with the loop. Why a crate of their own: with the
//! trait here, the controllers would depend on the servo loop (its fault model and the
//! hardware traits, for a user of the controllers alone); with it in `taskspace-control`,
//! the loop would depend on the controllers and every firmware would link all eight laws,
//! whichever it runs. Below both, the loop depends on fpu-real, rbd-dynamics,
//! taskspace-hal, taskspace-law, taskspace-contact (without its wrench estimate, the one part
//! that needs the controllers) and nalgebra only, and `taskspace-control` implements the
//! trait for its `TaskController`.
//!
//! # Torque limits
//!
//! One source: the model the law runs on ([`rbd_dynamics::Model::tau_max`]). The law
//! saturates to it, and so does the loop (after adding the soft-limit torque, and in the
//! fault hold); [`ServoConfig::tau_max`] states the same limits and
//! [`ServoLoop::new`] refuses a configuration whose limits differ
//! ([`ServoConfigError::TorqueLimit`], naming the joint).
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]
#![allow(non_snake_case)]

mod accept;
pub mod collision;
pub mod config;
pub mod contact;
pub mod fault;
pub mod flags;
pub mod limits;
pub mod link;
pub mod rate;
pub mod servo;
#[cfg(feature = "testing")]
pub mod testing;
mod timing;

pub use collision::{CollisionConfig, CollisionConfigError, Reaction};
pub use config::{FaultConfig, ServoConfig, ServoConfigError, Watchdog};
pub use contact::{CollisionMonitor, ContactMonitor, NoContact};
pub use fault::{next, Action, Event, Fault, FrameFault, ServoState, Transition, TRANSITIONS};
pub use flags::Flags;
pub use link::{LinkMonitor, LinkQuality};
pub use servo::{Output, ServoLoop, TickReport};
pub use taskspace_law::{ControlLaw, SoftLimit, TickInput, TickOutput};
