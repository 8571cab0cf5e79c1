//! Actuator parameters of the built-in arm from published component data and sizing rules.
//!
//! No data of the original (Sarcos Master Arm) actuators are public; the values below are
//! those of current components of the same class, and the sizes follow from each joint's
//! torque and velocity limits (`tau_max`, `qd_max`, the range `[q_min, q_max]` of the model) by
//! the rules stated here. Sources and reasoning per value: `firmware-sim/DESIGN.md`,
//! section "Hydraulic actuator".
//!
//! | value | rule |
//! |---|---|
//! | geometry | rotary (vane) actuator, the Sarcos arms' joint type; range = joint range + 10 deg each side |
//! | displacement | `D = 1.5 tau_max / (p_s - p_t)`: supply pressure gives the torque limit with margin 1.5 |
//! | flow coefficient | `k = 1.5 D qd_max / sqrt((p_s - p_t) / 2)`: full opening moves the unloaded joint at 1.5 `qd_max` |
//! | dead volume per side | `0.5 cm^3 + 0.1 D range` (manifold-mounted valve, short passages) |
use super::params::{Geometry, HydraulicParams, SpoolModel};

/// Supply pressure (Pa, absolute): 20 MPa, about 3000 psi.
pub const SUPPLY_PRESSURE: f64 = 20.0e6;
/// Tank pressure (Pa, absolute): return line back-pressure.
pub const TANK_PRESSURE: f64 = 0.2e6;
/// Torque margin of the displacement rule.
pub const TORQUE_MARGIN: f64 = 1.5;
/// Speed margin of the valve sizing rule.
pub const SPEED_MARGIN: f64 = 1.5;

/// The actuator of a joint with torque limit `tau_max` (N m), velocity limit `qd_max`
/// (rad/s) and range `[q_min, q_max]` (rad).
pub fn joint(tau_max: f64, qd_max: f64, q_min: f64, q_max: f64) -> HydraulicParams {
    let (ps, pt) = (SUPPLY_PRESSURE, TANK_PRESSURE);
    let displacement = TORQUE_MARGIN * tau_max / (ps - pt);
    let margin = 10f64.to_radians();
    let (q_lo, q_hi) = (q_min - margin, q_max + margin);
    let dead = 0.5e-6 + 0.1 * displacement * (q_hi - q_lo);
    HydraulicParams {
        valve_bandwidth_hz: 250.0,
        spool: SpoolModel::SecondOrder { damping: 0.7 },
        rated_current: 0.01,
        flow_coefficient: SPEED_MARGIN * displacement * qd_max / libm::sqrt(0.5 * (ps - pt)),
        transition_pressure: 0.1e6,
        supply_pressure: ps,
        tank_pressure: pt,
        vapour_pressure: 1.0e3,
        oil_bulk_modulus: 1.5e9,
        hose_bulk_modulus: 0.15e9,
        hose_volume_a: dead,
        hose_volume_b: dead,
        internal_leakage: 1.0e-13,
        external_leakage: 0.0,
        geometry: Geometry::Rotary { displacement, q_lo, q_hi },
        seal_coulomb: 0.01 * tau_max,
        seal_viscous: 0.02 * tau_max / qd_max,
        seal_smoothing: 0.01,
    }
}

/// Every joint of a model: `joint` on each joint's limits.
pub fn for_model<const N: usize>(model: &rbd_dynamics::Model<f64, N>) -> [HydraulicParams; N] {
    core::array::from_fn(|i| {
        joint(model.tau_max()[i], model.qd_max()[i], model.q_min()[i], model.q_max()[i])
    })
}
