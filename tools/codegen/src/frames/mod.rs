//! `gen-firmware-frames`: writes `firmware/src/frames.rs`, the firmware's test vector, recorded
//! on the host.
//!
//! 1. A `taskspace-sim` run (controller 6, task 7: figure 8 with orientation held, seed 1,
//!    the true model, sensor noise and quantisation on) logs every servo tick; the measured
//!    joint positions of `FRAMES` (8) consecutive ticks from `FIRST_TICK` (1500) on (the arm in
//!    motion) become the sensor frames, and the desired task state of those
//!    ticks (figure-8 point, its velocity and acceleration, the start orientation) the
//!    references.
//! 2. The built-in arm, validated and converted here (`Model::<f32, 7>::new(&SARCOS_MASTER_ARM)`),
//!    becomes a `static` of the image, its `f32` parts checked again by `Model::from_parts` in
//!    const evaluation: an invalid model fails to compile, and the firmware needs no `f64` code.
//! 3. The host runs the same frames through the firmware's servo loop in `f32`: that model,
//!    `Config::high` at the start posture, every controller 1-8 at `M = 3` and `M = 6`, each
//!    in a fresh `ServoLoop` engaged on the first frame. Their torques are what the firmware
//!    must reproduce, bit for bit. The configuration becomes a `static` too (`CONFIG`): the
//!    images take their gains from it, as a firmware takes them from flash, instead of
//!    linking the setup code that computes them (2.3 KB on a Cortex-M4F).
//!
//! `cargo run -p taskspace-codegen --bin gen-firmware-frames` rewrites the file (`--check`:
//! exit status 2 if it is stale, instead); a unit test of this module fails while the
//! committed file is stale, e.g. after a change to the simulator or the controllers.
//!
//! `--robot PATH --ee FRAME --out FILE`: the same for an arm of one's own (a 6- or 7-DOF URDF
//! or JSON model, as `taskspace-sim --robot`: electric drives, the automatic start posture,
//! task 7 placed in its workspace), written to `FILE` (`cargo xtask firmware --robot` writes
//! it under `firmware/target/` and builds the images with it). Built with the arm's generated
//! kinematics and dynamics (`TASKSPACE_FIRMWARE_ROBOT=1`, see this crate's `build.rs`;
//! `cargo xtask firmware --robot` generates them first), the host's torques and configuration
//! come through that code as the images run it, after it has matched the generic algorithms
//! on 1,000 seeded random states (`f64`, relative error at most 1e-9 in every quantity of the
//! `Dynamics` seam). A bad flag or arm, or generated code that disagrees: one line
//! `error: ...` and exit status 2.
//!
//! | module | job |
//! |---|---|
//! | `source` | the arm a recording is made on: the built-in one, or one of one's own |
//! | `record` | the simulator run and the frames and references taken from it |
//! | `host` | the host's `f32` torques: the servo loop on the frames, per controller |
//! | `robot` | with `TASKSPACE_FIRMWARE_ROBOT=1`: the arm's generated code, checked first |
//! | `expr` | values (model, configuration, arrays) as Rust expressions |
//! | `text` | the text of `frames.rs` |
//! | `args` | the command line, and which file is written for it |
mod args;
mod expr;
mod host;
mod record;
#[cfg(robot_code)]
mod robot;
mod source;
#[cfg(test)]
mod tests;
mod text;

pub use args::{output, parse_args, Args};

/// Frames in the image.
const FRAMES: usize = 8;
/// First recorded tick: 1 s settling + 2 s into the 4 s-period figure 8 (its ramp cycle, the
/// arm well in motion) at 500 Hz.
const FIRST_TICK: usize = 1500;
/// The recorded run: controller, task, seed.
const CONTROLLER: u8 = 6;
const TASK: u8 = 7;
const SEED: u64 = 1;
