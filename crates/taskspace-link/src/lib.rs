#![doc = include_str!("../README.md")]
//!
//! # The bus cycle
//!
//! The arm side sends, per servo period, two frames: a [`SetpointFrame`] (the desired task
//! state) then a [`SensorFrame`] (the joint readings), each ending in its `0x00` delimiter.
//! The second delimiter of a cycle triggers the tick: the loop is *bus-synchronous*, as
//! with EtherCAT distributed clocks or a CAN SYNC, rather than timed by a local 500 Hz
//! timer. Why: the sample instant and the tick are then locked to the arm's clock, with a
//! constant one-period latency and no drift or beat between two oscillators; and the
//! processor-in-the-loop run is deterministic, since the guest does nothing between cycles
//! that depends on when the host's bytes arrive. A frame lost on the way still leaves its
//! delimiter (the cycle happened, its data did not arrive: an empty frame) and a corrupted
//! frame fails its CRC; in both cases the tick still runs, on no data, which is what the
//! servo loop's missed-frame and watchdog rules are for.
//!
//! Per cycle:
//! 1. a valid setpoint becomes the reference (a rejected or non-finite one leaves the
//!    previous reference; its `mode` selects the controller, and a new mode builds and
//!    engages a fresh servo loop);
//! 2. a valid sensor frame becomes the servo loop's reading (`q = counts * rad_per_count`,
//!    validity and load-cell bits from `status`); a rejected one is a failed read
//!    ([`taskspace_hal::SensorError::Timeout`] for an empty frame, `Bus` otherwise), never
//!    a reading;
//! 3. the servo ticks (no servo yet: zero torque) and the command frame answers with the
//!    sensor sequence it used (`ack`, 0 for none), the torques, and the
//!    enable/hold/fault/watchdog bits. Before the servo has engaged (no controller yet,
//!    or its `Init` state) the command is the applied torque of the last valid sensor frame
//!    with the enable and hold bits (the drives keep what they apply), else zero. The node's servo loop runs with the command
//!    watchdog and the torque-rate limit of [`NodeConfig`] on: a gap in the frames is held
//!    with gravity compensation and damping, and no transition steps the torque. The limit
//!    steps from the torque the drives report applying (the sensor frame's `tau_applied`,
//!    [`taskspace_servo::ServoLoop::set_applied`]), not from the last command sent: a
//!    command lost on the way up leaves the drives on an older torque, and the next one
//!    must be one step from that. The drives limit the rate again on their side
//!    ([`taskspace_hal::Slew`]), so no loss steps the applied torque either way.
//!
//! With [`NodeConfig::link_monitor`] the servo loop also runs the link-quality monitor
//! ([`taskspace_servo::link`]): its thresholds come from the selected gains' delay margin
//! ([`delay::delay_margin`], measured at construction with the margins), and a link too
//! poor for the law holds the arm as the watchdog does until it is good again.
//!
//! A valid setpoint whose mode is [`SetpointFrame::END`] ends the run ([`Node::finished`]).
//! Every rejected frame is counted in [`Node::setpoints`] / [`Node::sensors`].
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]
#![allow(non_snake_case)]

pub mod delay;
mod node;

pub use node::{Node, NodeConfig, CYCLE_BYTES};
pub use taskspace_wire::{CommandFrame, SensorFrame, SetpointFrame};
