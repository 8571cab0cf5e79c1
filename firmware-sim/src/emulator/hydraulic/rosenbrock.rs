//! The linearly implicit step of one actuator that the plant runs: the spool exactly, the
//! chamber pressures by the two-stage Rosenbrock method ROS2, one step per torque-loop
//! segment.
//!
//! State `y = [x, x', p_A, p_B]` (normalised, 1/s, Pa, Pa), held spool command `u`, joint
//! moving from `q0` (rad) at constant `qd` (rad/s) over the step `h` (s). The spool is
//! linear under the held command: its state at `t0 + h` is exact
//! ([`super::valve::spool_transition`]). The pressures `p = [p_A, p_B]` follow
//! `p' = g(t, p)` of [`super::chamber`] with the flows at the spool's exact position and the
//! volumes at `q(t)`; with `P = dg/dp` at the step's start (`W = I - gamma h P`,
//! `gamma = 1 + 1/sqrt 2`):
//!
//! ```text
//! W k1 = g(t0, p0)
//! W k2 = g(t0 + h, p0 + h k1) - 2 k1
//! p1   = p0 + h (3 k1 + k2) / 2
//! ```
//!
//! Second order for any `W` (a W-method: the time dependence through `x(t)`, `q(t)` needs
//! no term of its own) and L-stable, so the stiff pressure build-up (`beta / V` times the
//! flow slope, up to `4e4` 1/s on the built-in arm) sets no step limit: the step is the
//! segment between loop ticks, where RK4 needed two to four sub-steps of four evaluations
//! each. `P` is diagonal but for the cross-piston leakage, its diagonal negative and its
//! off-diagonal positive, so `det W >= 1`: `W` is inverted in closed form, once per step.
//! The flows use only the two metering edges the spool's sign opens ([`flows`]), as
//! selects, not branches. The pressures are clamped at the vapour pressure after the step,
//! as in [`super::actuator`]. Reference: J. G. Verwer, E. J. Spee, J. G. Blom, W.
//! Hundsdorfer, "A second-order Rosenbrock method applied to photochemical dispersion
//! problems", SIAM J. Sci. Comput. 20(4), 1999; E. Hairer, G. Wanner, *Solving Ordinary
//! Differential Equations II*, Springer 1996, sec. IV.7.
use super::chamber::{stiffness_over_volume, volumes};
use super::geometry::kinematics;
use super::orifice::regularised_sqrt_and_slope;
use super::params::HydraulicParams;
use super::valve::spool_transition;

/// `gamma` of ROS2.
const GAMMA: f64 = 1.0 + core::f64::consts::FRAC_1_SQRT_2;

/// Flows `(Q_A, Q_B)` (m^3/s) of the two open metering edges at spool `x` (clamped to
/// `[-1, 1]`) and their slopes `(dQ_A/dp_A, dQ_B/dp_B)` (m^3/s/Pa): `x >= 0` opens supply
/// to A and B to tank, `x < 0` the other two (the flows of
/// [`super::orifice::four_way_flows`]).
pub fn flows(p: &HydraulicParams, x: f64, pa: f64, pb: f64) -> ([f64; 2], [f64; 2]) {
    let x = x.clamp(-1.0, 1.0);
    let (ps, pt, k) = (p.supply_pressure, p.tank_pressure, p.flow_coefficient);
    let open_a = x >= 0.0;
    // Pressure drops across the open edges, positive along the flow into A and out of B.
    let da = if open_a { ps - pa } else { pa - pt };
    let db = if open_a { pb - pt } else { ps - pb };
    let (ga, sa) = regularised_sqrt_and_slope(da, p.transition_pressure);
    let (gb, sb) = regularised_sqrt_and_slope(db, p.transition_pressure);
    let kx = k * x.abs();
    ([k * x * ga, -k * x * gb], [-kx * sa, -kx * sb])
}

/// Pressure rates `g` (Pa/s) and `dg/dp` (1/s) at spool `x`, angle `q`, velocity `qd`.
fn pressure_rates(
    p: &HydraulicParams,
    x: f64,
    pr: &[f64; 2],
    q: f64,
    qd: f64,
) -> ([f64; 2], [[f64; 2]; 2]) {
    let g = kinematics(&p.geometry, q);
    let (va, vb) = volumes(p, g.stroke, g.area_a, g.area_b, g.stroke_length);
    let (ca, cb) = (
        stiffness_over_volume(p, va, p.hose_volume_a),
        stiffness_over_volume(p, vb, p.hose_volume_b),
    );
    let (qv, slope) = flows(p, x, pr[0], pr[1]);
    let (ci, ce, pt) = (p.internal_leakage, p.external_leakage, p.tank_pressure);
    let s_dot = g.arm * qd;
    let q_int = ci * (pr[0] - pr[1]);
    let rates = [
        ca * (qv[0] - g.area_a * s_dot - q_int - ce * (pr[0] - pt)),
        cb * (qv[1] + g.area_b * s_dot + q_int - ce * (pr[1] - pt)),
    ];
    (rates, [[ca * (slope[0] - ci - ce), ca * ci], [cb * ci, cb * (slope[1] - ci - ce)]])
}

/// One step of `y` over `h` (s) under spool command `u`, the joint moving from `q0` at
/// `qd` (module docs); the pressures clamped at the vapour pressure.
pub fn step(p: &HydraulicParams, y: &[f64; 4], q0: f64, qd: f64, u: f64, h: f64) -> [f64; 4] {
    let w = 2.0 * core::f64::consts::PI * p.valve_bandwidth_hz;
    let (x1, v1) = spool_transition(p.spool, w, y[0], y[1], u, h);
    let p0 = [y[2], y[3]];
    let (g0, jp) = pressure_rates(p, y[0], &p0, q0, qd);
    let gh = GAMMA * h;
    let (a11, a12, a21, a22) =
        (1.0 - gh * jp[0][0], -gh * jp[0][1], -gh * jp[1][0], 1.0 - gh * jp[1][1]);
    let inv = 1.0 / (a11 * a22 - a12 * a21);
    let solve = |r: [f64; 2]| [(a22 * r[0] - a12 * r[1]) * inv, (a11 * r[1] - a21 * r[0]) * inv];
    let k1 = solve(g0);
    let (g1, _) = pressure_rates(p, x1, &[p0[0] + h * k1[0], p0[1] + h * k1[1]], q0 + qd * h, qd);
    let k2 = solve([g1[0] - 2.0 * k1[0], g1[1] - 2.0 * k1[1]]);
    let floor = |pi: f64| if pi >= p.vapour_pressure { pi } else { p.vapour_pressure };
    [
        x1,
        v1,
        floor(p0[0] + 0.5 * h * (3.0 * k1[0] + k2[0])),
        floor(p0[1] + 0.5 * h * (3.0 * k1[1] + k2[1])),
    ]
}
