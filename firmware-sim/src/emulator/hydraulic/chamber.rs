//! Chamber volumes, effective bulk modulus and the pressure build-up of the two chambers.
//!
//! Volumes (m^3): `V_A = V_hA + A_A s`, `V_B = V_hB + A_B (s_max - s)`, stroke `s` clamped to
//! `[0, s_max]` (the end stops; beyond them the volume stays the hose volume). Effective bulk
//! modulus (Pa): `1 / beta_eff = 1 / beta_oil + V_h / (V beta_hose)`: the compliances of oil and hose add,
//! the hose's in proportion to its share of the volume (the form of Exudyn's
//! `ObjectConnectorHydraulicActuatorSimple` with its cylinder term off; N. D. Manring,
//! *Hydraulic Control Systems*, 2005, ch. 2). Pressure build-up (continuity with a
//! compressible fluid, Merritt 1967 sec. 5.1):
//!
//! ```text
//! p_A' = beta_A / V_A (Q_A - A_A s' - Q_int - C_ext (p_A - p_t))
//! p_B' = beta_B / V_B (Q_B + A_B s' + Q_int - C_ext (p_B - p_t)),   Q_int = C_int (p_A - p_B)
//! ```
use super::params::HydraulicParams;

/// Chamber volumes `(V_A, V_B)` at stroke `s` (m), areas and stroke length of the geometry.
pub fn volumes(p: &HydraulicParams, s: f64, area_a: f64, area_b: f64, s_max: f64) -> (f64, f64) {
    let s = s.clamp(0.0, s_max);
    (p.hose_volume_a + area_a * s, p.hose_volume_b + area_b * (s_max - s))
}

/// Effective bulk modulus of a chamber of total volume `v` with hose volume `v_h` (Pa).
pub fn effective_bulk_modulus(p: &HydraulicParams, v: f64, v_h: f64) -> f64 {
    1.0 / (1.0 / p.oil_bulk_modulus + v_h / (v * p.hose_bulk_modulus))
}

/// `beta_eff / V` (Pa/m^3) of a chamber of total volume `v` with hose volume `v_h`:
/// `1 / (V / beta_oil + V_h / beta_hose)`, the same as [`effective_bulk_modulus`] over `v`
/// with one division.
pub fn stiffness_over_volume(p: &HydraulicParams, v: f64, v_h: f64) -> f64 {
    1.0 / (v / p.oil_bulk_modulus + v_h / p.hose_bulk_modulus)
}

/// Pressure rates `(p_A', p_B')` (Pa/s) for valve flows `qa`, `qb` (m^3/s) and stroke rate
/// `s_dot` (m/s or rad/s) at stroke `s`.
pub fn pressure_rates(
    p: &HydraulicParams,
    pa: f64,
    pb: f64,
    qa: f64,
    qb: f64,
    s: f64,
    s_dot: f64,
    area_a: f64,
    area_b: f64,
    s_max: f64,
) -> (f64, f64) {
    let (va, vb) = volumes(p, s, area_a, area_b, s_max);
    let (ba, bb) = (
        effective_bulk_modulus(p, va, p.hose_volume_a),
        effective_bulk_modulus(p, vb, p.hose_volume_b),
    );
    let q_int = p.internal_leakage * (pa - pb);
    let (ea, eb) =
        (p.external_leakage * (pa - p.tank_pressure), p.external_leakage * (pb - p.tank_pressure));
    (ba / va * (qa - area_a * s_dot - q_int - ea), bb / vb * (qb + area_b * s_dot + q_int - eb))
}
