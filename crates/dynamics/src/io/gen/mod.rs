//! Robot-specialised code generation: `cargo xtask codegen-model --dynamics` writes, for one
//! robot, `no_std` Rust generic over `T: Real` computing what a tick and the emulator need
//! (kinematics, Jacobian, `Jdot qd`, RNEA, `C + g`, `g`, CRBA, ABA), with the robot's
//! numbers folded in (see [`sym`] for what folding does, [`emit`] for how temporaries are
//! named and pruned). One file per algorithm family; [`module`] assembles them.
//!
//! The algorithms are the generic ones of this crate run over symbolic scalars, so the
//! generated code computes the same quantities in the same order, minus the operations on
//! known zeros and ones; tests check generated against generic to 1e-12 relative.
mod aba;
mod crba;
mod emit;
mod joint;
mod kinematics;
mod module;
mod rnea;
mod spatial;
mod sym;

pub(crate) use joint::GenRobot;
pub(crate) use module::{module, Header};
