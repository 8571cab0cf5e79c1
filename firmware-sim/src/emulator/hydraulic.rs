//! Physical model of a valve-controlled hydraulic joint actuator: servo valve, orifice flow,
//! chamber pressures, actuator geometry, seal friction and load cell, per joint.
//!
//! The alternative to the reduced torque-loop model of [`crate::emulator::actuator`] (still
//! the default of every experiment; `--actuators hydraulic` selects this one): here the
//! torque is what the chamber pressures make it, and a torque controller
//! (`taskspace-torque`) closes the loop on the load cell.
//!
//! | module | what |
//! |---|---|
//! | [`params`] | parameters of one joint's actuator, their validation ([`ParamError`]) |
//! | [`valve`] | spool dynamics (second or first order) from the saturated input current |
//! | [`orifice`] | flow through one metering edge, laminar near `dp = 0`; the four-way valve |
//! | [`chamber`] | effective bulk modulus, chamber volumes and the pressure build-up |
//! | [`geometry`] | rotary actuator or cylinder on a lever: stroke, moment arm; seal friction |
//! | [`actuator`] | state, right-hand side, RK4 and the plant's step of one actuator |
//! | [`rosenbrock`] | the linearly implicit (ROS2) step the plant's actuators take |
//! | [`load_cell`] | the torque sensor: noise and quantisation, seeded |
//! | [`linear`] | the linearised valve-chamber model for the torque loop's gains |
//! | [`defaults`] | parameters of the built-in arm from published component data |
//! | [`closed_loop`] | the torque loop closed on a bench joint; frequency response, bandwidth |
//! | [`drives`] | the drives of an arm in the plant: actuators, load cells, torque loops at their rate |
//! | [`bench`](mod@bench) | one joint on a test bench: blocked, imposed motion, or a link under gravity |
//!
//! Reference: H. E. Merritt, *Hydraulic Control Systems*, Wiley 1967 (valve, chambers,
//! linearised analysis); N. D. Manring, *Hydraulic Control Systems*, Wiley 2005.
pub mod actuator;
pub mod bench;
pub mod chamber;
pub mod closed_loop;
pub mod defaults;
pub mod drives;
pub mod geometry;
pub mod linear;
pub mod load_cell;
pub mod orifice;
pub mod params;
pub mod rosenbrock;
pub mod valve;

pub use actuator::{HydraulicActuator, HydraulicState};
pub use params::{Geometry, HydraulicParams, ParamError, SpoolModel};
