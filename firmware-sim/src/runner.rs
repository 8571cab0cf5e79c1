//! The runner: benchmark runs on the rig, one at a time or many in parallel.
//!
//! | module | what |
//! |---|---|
//! | [`trajectory`] | figure 8, star of minimum-jerk strokes, the task plane |
//! | [`tasks`] | the eight benchmark tasks of SPEC section 7 |
//! | [`run`] | one run: a controller tracking a task on the rig, its errors and records |
//! | [`pool`] | parallel runs on a few threads, results in input order |
//!
//! Uses [`crate::emulator`] and [`crate::rig`]; the experiments build on it.
pub mod pool;
pub mod run;
pub mod tasks;
pub mod trajectory;
