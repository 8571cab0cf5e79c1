//! Bring your own arm: what the experiments need to run on a 6- or 7-DOF arm other than the
//! built-in one, each choice documented in its module.
//!
//! | module | what |
//! |---|---|
//! | [`mod@file`] | the arm from a URDF or JSON model (`--robot PATH --ee FRAME`), 6 or 7 DOF |
//! | [`electric`] | the electric-drive preset derived from the URDF's effort and velocity limits |
//! | [`reach`] | whether a task's path stays in the reachable workspace and the joint limits |
//! | [`place`] | where the task plane goes and how large the patterns are |
//! | [`start`] | the start posture: `--start` in degrees, or the automatic choice |
//! | [`setup`] | all of it together, and the check of the tasks to run |
//! | [`ready`] | the configuration and the emulated arm for one command |
//! | [`random`] | random 6- and 7-DOF arms as URDF, for the tests |
pub mod electric;
pub mod file;
pub mod place;
pub mod random;
pub mod reach;
pub mod ready;
pub mod setup;
pub mod start;
