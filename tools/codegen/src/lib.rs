//! The workspace's code generators, host only (`std`), in one crate so that no library
//! carries a generator and no generator lives in a test crate.
//!
//! | module | generates | run it as |
//! |---|---|---|
//! | [`request`] | the command line of `codegen-model`: a URDF or built-in robot to one of the two below | `cargo xtask codegen-model` |
//! | [`model`] | a `const` Rust model (`ModelSpec`) of a URDF chain, for firmware that cannot parse files | `cargo xtask codegen-model --urdf FILE --ee FRAME` |
//! | `dynamics` | robot-specialised kinematics and dynamics (a type implementing `rbd_dynamics::Dynamics`) | `cargo xtask codegen-model ... --dynamics` |
//! | [`frames`] | the firmware's test vector: recorded sensor frames and the host's torques | `cargo run -p taskspace-codegen --bin gen-firmware-frames` |
//! | [`torque`] | the torque-loop image's test vector: recorded torque-loop inputs and the host's currents | `cargo run -p taskspace-codegen --bin gen-torque-frames` |
//!
//! What they write and where it is committed: `crates/rbd-dynamics/src/robots/{panda,iiwa}.rs`
//! ([`model`]), `crates/rbd-dynamics/src/generated/*.rs` (`dynamics`), `firmware/src/frames.rs`
//! ([`frames`]); for `cargo xtask firmware --robot` also `firmware/target/robot/{arm,frames}.rs`,
//! never committed. This crate's tests regenerate every committed file and fail when one
//! differs from its generator's output by a byte.
//!
//! Dependencies run one way: the generators depend on the libraries (`rbd-dynamics` with its
//! loaders, the controllers, the servo loop, the simulator, `taskspace-hal`'s test doubles);
//! nothing depends on this crate.
// Matrices and spatial quantities keep the textbook's capitals (`M`, `X`, `R`, `Ia`), as in
// `rbd-dynamics`, whose algorithms the generator mirrors.
#![allow(non_snake_case)]

mod dynamics;
pub mod frames;
pub mod model;
pub mod request;
pub mod torque;
