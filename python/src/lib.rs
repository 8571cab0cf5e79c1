//! `taskspace._native`: the PyO3 extension behind the `taskspace` Python package.
//!
//! A thin layer: it converts NumPy arrays and Python objects to the crates' fixed-size types
//! and back, dispatches a run-time DOF to the const-generic code (`arm`), and maps every
//! refusal to a `ValueError` (subclass) with the crate's message. The algorithms, controllers
//! and emulator are those of `rbd-dynamics`, `taskspace-control` and `taskspace-sim`.
#![allow(non_snake_case)]

mod algorithms;
mod arm;
mod config;
mod contact;
mod controller;
mod desired;
mod errors;
mod hydraulic;
mod model;
mod motion;
mod run;
mod sim;

use pyo3::prelude::*;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<model::Model>()?;
    m.add_class::<desired::Desired>()?;
    m.add_class::<controller::Controller>()?;
    m.add_class::<contact::Observer>()?;
    m.add_class::<sim::Task>()?;
    m.add_class::<sim::TaskPath>()?;
    m.add_function(wrap_pyfunction!(controller::default_config, m)?)?;
    m.add_function(wrap_pyfunction!(run::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(run::paper, m)?)?;
    m.add_function(wrap_pyfunction!(sim::rollout, m)?)?;
    m.add_function(wrap_pyfunction!(hydraulic::hydraulic_one_link, m)?)?;
    m.add_function(wrap_pyfunction!(motion::motion_plan, m)?)?;
    m.add("LoadError", m.py().get_type::<errors::LoadError>())?;
    m.add("ConfigError", m.py().get_type::<errors::ConfigError>())?;
    m.add("MAX_DOF", arm::MAX_DOF)?;
    m.add("STATUS_BITS", controller::status_bits(m.py())?)?;
    Ok(())
}
