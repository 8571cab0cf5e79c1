//! The emulator's hydraulic actuator from Python (`hydraulic_one_link`): a one-link arm
//! under gravity driven by a cylinder on a lever, as compared with Exudyn's
//! HydraulicActuatorSimple in `python/tests/test_exudyn_hydraulic.py`.
//!
//! The valve has no spool dynamics (the opening sequence is the spool position), no
//! leakage and no seal friction: the settings under which the model is Exudyn's. The
//! stepping is that of `taskspace_sim::emulator::hydraulic::bench` (RK4 of joint and
//! chambers together), one sub-step per `dt`.
use crate::errors::value_error;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use taskspace_sim::emulator::hydraulic::bench::{Bench, LinkLoad, Load};
use taskspace_sim::emulator::hydraulic::{Geometry, HydraulicParams, SpoolModel};

fn get(d: &Bound<'_, PyDict>, key: &str) -> PyResult<f64> {
    d.get_item(key)?
        .ok_or_else(|| value_error(format!("params: missing key {key:?}")))?
        .extract::<f64>()
        .map_err(|_| value_error(format!("params[{key:?}]: expected a float")))
}

fn pair(d: &Bound<'_, PyDict>, key: &str) -> PyResult<[f64; 2]> {
    d.get_item(key)?
        .ok_or_else(|| value_error(format!("params: missing key {key:?}")))?
        .extract::<[f64; 2]>()
        .map_err(|_| value_error(format!("params[{key:?}]: expected two floats")))
}

/// Simulates the one-link arm for `duration` s with step `dt`, the valve opening (in
/// `[-1, 1]`, positive: supply to the piston side) held at `openings[k]` over
/// `[k period, (k + 1) period)`. `params` keys (SI): `area_a, area_b, base, link,
/// offset_length, stroke_length, hose_volume_a, hose_volume_b, oil_bulk_modulus,
/// hose_bulk_modulus, flow_coefficient, transition_pressure, supply_pressure,
/// tank_pressure, inertia, mass_moment, gravity, q0, pa0, pb0`. Returns arrays `t, q, qd,
/// pa, pb, tau` at every step, the start included.
#[pyfunction]
pub fn hydraulic_one_link<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyDict>,
    openings: PyReadonlyArray1<'py, f64>,
    period: f64,
    dt: f64,
    duration: f64,
) -> PyResult<Bound<'py, PyDict>> {
    if !(dt > 0.0 && period >= dt && duration > 0.0 && duration.is_finite()) {
        return Err(value_error(format!(
            "dt = {dt}, period = {period}, duration = {duration}: need 0 < dt <= period, duration > 0"
        )));
    }
    let openings = openings.as_array().to_vec();
    let p = HydraulicParams {
        valve_bandwidth_hz: 1.0,
        spool: SpoolModel::Instant,
        rated_current: 1.0,
        flow_coefficient: get(params, "flow_coefficient")?,
        transition_pressure: get(params, "transition_pressure")?,
        supply_pressure: get(params, "supply_pressure")?,
        tank_pressure: get(params, "tank_pressure")?,
        vapour_pressure: 0.0,
        oil_bulk_modulus: get(params, "oil_bulk_modulus")?,
        hose_bulk_modulus: get(params, "hose_bulk_modulus")?,
        hose_volume_a: get(params, "hose_volume_a")?,
        hose_volume_b: get(params, "hose_volume_b")?,
        internal_leakage: 0.0,
        external_leakage: 0.0,
        geometry: Geometry::Lever {
            area_a: get(params, "area_a")?,
            area_b: get(params, "area_b")?,
            base: pair(params, "base")?,
            link: pair(params, "link")?,
            offset_length: get(params, "offset_length")?,
            stroke_length: get(params, "stroke_length")?,
        },
        seal_coulomb: 0.0,
        seal_viscous: 0.0,
        seal_smoothing: 1.0,
    };
    let link = LinkLoad {
        inertia: get(params, "inertia")?,
        mass_moment: get(params, "mass_moment")?,
        gravity: get(params, "gravity")?,
        damping: 0.0,
    };
    let mut bench = Bench::new(p, Load::Link(link), dt, get(params, "q0")?, 0.0)
        .map_err(|e| value_error(e.to_string()))?;
    (bench.y[4], bench.y[5]) = (get(params, "pa0")?, get(params, "pb0")?);
    let steps = (duration / dt).round() as usize;
    let mut cols: [Vec<f64>; 6] = Default::default();
    let mut push = |b: &Bench, t: f64| {
        for (c, v) in cols.iter_mut().zip([t, b.y[0], b.y[1], b.y[4], b.y[5], b.torque()]) {
            c.push(v);
        }
    };
    push(&bench, 0.0);
    for k in 0..steps {
        let t = k as f64 * dt;
        // The small offset keeps a step that starts on a period boundary in the new period.
        let idx = ((t + 1e-9 * dt) / period).floor() as usize;
        let u = openings.get(idx).or(openings.last()).copied().unwrap_or(0.0);
        bench.step_command(u, dt);
        push(&bench, (k + 1) as f64 * dt);
    }
    let out = PyDict::new(py);
    for (name, c) in ["t", "q", "qd", "pa", "pb", "tau"].into_iter().zip(cols) {
        out.set_item(name, PyArray1::from_vec(py, c))?;
    }
    Ok(out)
}
