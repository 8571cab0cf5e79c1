#![doc = include_str!("../README.md")]
//!
//! # Why a crate of its own
//!
//! The servo loop (`taskspace-servo`) runs a law; the controllers (`taskspace-control`)
//! are laws. With the interface in either of them, the other would depend on it: the
//! servo on the controllers (every firmware would link all eight laws, whichever it runs),
//! or the controllers on the servo loop (its fault model and the hardware traits, for a
//! user of the controllers alone). Here, below both, each depends on the interface only.
//!
//! | module | what |
//! |---|---|
//! | [`law`] | the [`ControlLaw`] trait |
//! | [`tick`] | what one tick reads ([`TickInput`]) and returns ([`TickOutput`]) |
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]

pub mod law;
pub mod tick;

pub use law::{ControlLaw, SoftLimit};
pub use tick::{TickInput, TickOutput};
