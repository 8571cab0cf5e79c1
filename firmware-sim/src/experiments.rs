//! The experiments, each built on the runner or directly on the rig.
//!
//! | module | what |
//! |---|---|
//! | [`actuator`] | the physical hydraulic actuator under its torque loop: `actuator.md`, Bode plot |
//! | [`paper`] | the 8 x 8 x 3 grid of SPEC section 7: `runs.csv`, tables, plots |
//! | [`compliance`] | the push experiment: `compliance.md` |
//! | [`faults`] | fault injection scenarios on the rig: `faults.md` |
//! | [`limits`] | a figure 8 next to a joint limit, posture vs joint-limit avoidance: `limits.md` |
//! | [`identify`] | identification of the arm's parameters on the emulator (SPEC section 5) |
//! | [`sweep`] | grids of model error, payload, noise, gains, bandwidth; shards, merge, report |
//! | [`models`] | the controller's model: the choice and its resolution into a value |
//! | [`plot`] | PNG plots |
pub mod actuator;
pub mod compliance;
pub mod faults;
pub mod identify;
pub mod limits;
pub mod models;
pub mod paper;
pub mod plot;
pub mod sweep;
