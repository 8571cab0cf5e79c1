//! Host emulation of a hydraulic, back-drivable 7-DOF arm and its servo loop, and the
//! benchmark of SPEC section 7 run on it (`taskspace-sim paper | sim | compliance | identify`).
//!
//! The emulator implements the `taskspace-hal` traits; the firmware's `taskspace-servo` loop runs on
//! top of them unchanged, with the task-space controllers of `taskspace-control`. Everything is
//! deterministic: one seed drives all noise, so the same seed gives bit-identical logs.
//!
//! | module | what |
//! |---|---|
//! | [`config`] | every parameter of the emulator, with sources |
//! | [`noise`] | seeded xoshiro256** + Box-Muller |
//! | [`arm`] | an arm of one's own: loading, electric drives, start posture, task placement and reach |
//! | [`actuator`] | hydraulic torque loop (reduced model) |
//! | [`plant`] | rigid body (ABA) + friction + actuators, fixed-step integration |
//! | [`sensors`] | encoder quantisation and noise, load cells; the HAL implementations |
//! | [`trajectory`] | figure 8, star of minimum-jerk strokes, the task plane |
//! | [`tasks`] | the eight benchmark tasks |
//! | [`models`] | the controller's model (true, perturbed, identified, from a file) and the payload |
//! | [`identify`] | identification of the arm's parameters on the emulator (SPEC section 5) |
//! | [`experiment`] | one run |
//! | [`faults`] | fault injection scenarios, `results/faults.md` |
//! | [`paper`] | the 8 x 8 x 3 grid, `runs.csv`, tables, plots |
//! | [`compliance`] | the push experiment |
//! | [`plot`] | PNG plots |
//! | [`sweep`] | grids of model error, payload, noise, gains, bandwidth; shards, merge, report |
//! | [`cli`] | argument parsing of `taskspace-sim` |
#![allow(non_snake_case)]

pub mod actuator;
pub mod arm;
pub mod cli;
pub mod compliance;
pub mod config;
pub mod experiment;
pub mod faults;
pub mod identify;
pub mod models;
pub mod noise;
pub mod paper;
pub mod plant;
pub mod plot;
pub mod sensors;
pub mod sweep;
pub mod tasks;
pub mod trajectory;
