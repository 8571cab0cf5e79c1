//! The emulator: an `N`-joint hydraulic arm as a physical object, without any controller.
//!
//! | module | what |
//! |---|---|
//! | [`config`] | every parameter of the emulator and the benchmark timing |
//! | [`noise`] | seeded xoshiro256** + Box-Muller, the one random source |
//! | [`actuator`] | hydraulic torque loop (reduced model, the default) |
//! | [`hydraulic`] | physical hydraulic actuator: valve, orifices, chambers, geometry, load cell |
//! | [`plant`] | rigid body (ABA) + friction + actuators + end stops, fixed-step integration |
//! | [`generated`] | the generated ABA of a built-in robot for the plant whose true model it is |
//! | [`sensors`] | encoder quantisation and noise, load cells; the HAL implementations |
//! | [`arm`] | an arm as a value: description, true model, start posture, stops |
//! | [`perturb`] | seeded model perturbation, payload |
//!
//! Nothing here knows of the servo loop, the tasks or the experiments: the layers above
//! ([`crate::rig`], [`crate::runner`], [`crate::experiments`]) use it, never the reverse.
pub mod actuator;
pub mod arm;
pub mod config;
pub mod generated;
pub mod hydraulic;
pub mod noise;
pub mod perturb;
pub mod plant;
pub mod sensors;
