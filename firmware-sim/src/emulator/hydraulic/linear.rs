//! The linearised valve-chamber model of an actuator at a joint angle, as the torque loop's
//! gain rule wants it ([`taskspace_torque::ActuatorModel`]).
//!
//! At angle `q` (stroke `s`, moment arm `r`, areas `A_A`, `A_B`, chamber volumes `V_A`,
//! `V_B` and effective bulk moduli `beta_A`, `beta_B` of [`super::chamber`]), the blocked
//! torque rate per unit flow `K_q x` into A and out of B is
//! `r (A_A beta_A / V_A + A_B beta_B / V_B)`. The symmetric model's `2 beta D / V` matches it
//! with `D = r (A_A + A_B) / 2`, `beta = (beta_A + beta_B) / 2` and
//! `V = beta (A_A + A_B) / (A_A beta_A / V_A + A_B beta_B / V_B)`; for a rotary actuator at
//! mid range that is exactly its displacement, chamber volume and bulk modulus.
use super::chamber::{effective_bulk_modulus, volumes};
use super::geometry::kinematics;
use super::params::HydraulicParams;
use taskspace_torque::ActuatorModel;

/// The linearised model at angle `q` (rad) with torque limit `tau_max` (N m).
pub fn linearised(p: &HydraulicParams, q: f64, tau_max: f64) -> ActuatorModel<f64> {
    let k = kinematics(&p.geometry, q);
    let (va, vb) = volumes(p, k.stroke, k.area_a, k.area_b, k.stroke_length);
    let (ba, bb) = (
        effective_bulk_modulus(p, va, p.hose_volume_a),
        effective_bulk_modulus(p, vb, p.hose_volume_b),
    );
    let beta = 0.5 * (ba + bb);
    let per_flow = k.area_a * ba / va + k.area_b * bb / vb;
    ActuatorModel {
        displacement: k.arm.abs() * 0.5 * (k.area_a + k.area_b),
        chamber_volume: beta * (k.area_a + k.area_b) / per_flow,
        bulk_modulus: beta,
        flow_coefficient: p.flow_coefficient,
        supply_pressure: p.supply_pressure,
        tank_pressure: p.tank_pressure,
        leakage: 2.0 * p.internal_leakage + p.external_leakage,
        valve_bandwidth_hz: p.valve_bandwidth_hz,
        rated_current: p.rated_current,
        tau_max,
    }
}
