//! Host emulation of a hydraulic, back-drivable arm and its servo loop, and the experiments
//! run on it (`taskspace-sim paper | sim | compliance | identify | faults | sweep`).
//!
//! The emulator implements the `taskspace-hal` traits; the firmware's `taskspace-servo` loop
//! runs on top of them unchanged, with the task-space controllers of `taskspace-control`.
//! Everything is deterministic: one seed drives all noise, so the same seed gives
//! bit-identical logs. Arms are values ([`emulator::arm::Arm`], any number of joints `N`);
//! the built-in one is the 7-DOF `SARCOS_MASTER_ARM` of `rbd-dynamics`.
//!
//! Layers, each using only those above it in this table:
//!
//! | layer | what |
//! |---|---|
//! | [`emulator`] | configuration, noise, actuators, plant, sensors, the arm as a value |
//! | [`rig`] | the one stepping loop of plant, sensors and servo, with a hook for injection and logging |
//! | [`runner`] | tasks and patterns, one benchmark run, parallel runs |
//! | [`arm`] | an arm of one's own: loading, electric drives, start posture, task placement and reach |
//! | [`experiments`] | the benchmark grid (`paper`), compliance, fault injection, identification, the controller's model |
//! | [`cli`] | argument parsing of `taskspace-sim` (the binary dispatches) |
#![allow(non_snake_case)]

pub mod arm;
pub mod cli;
pub mod emulator;
pub mod experiments;
pub mod rig;
pub mod runner;
