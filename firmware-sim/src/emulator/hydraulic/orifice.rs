//! Flow through the metering edges of a critically centred four-way servo valve.
//!
//! One edge: `Q = K x sqrt(|dp|) sign(dp)` (turbulent orifice, `K` the flow coefficient at
//! full opening in m^3/s/sqrt(Pa), `x` in `[0, 1]` the edge's opening, `dp` in Pa across the
//! edge). `sqrt` has an infinite slope at `dp = 0`, so the right-hand side would not be
//! Lipschitz there; below the transition pressure `p_tr` the flow is laminar-like, the odd
//! cubic `sqrt(p_tr) (5 s - s^3) / 4` with `s = dp / p_tr`, which matches the turbulent flow
//! and its slope `1 / (2 sqrt(p_tr))` at `|dp| = p_tr` (so flow and slope are continuous) and
//! is monotone; its largest slope is `5 / (4 sqrt(p_tr))` at `dp = 0`. Reference: J. Ellman,
//! R. Piché, "A modified orifice flow formula for numerical simulation of fluid power
//! systems", Proc. ASME IMECE, FPST vol. 3, 1996 (a laminar transition region of this kind).
//!
//! The four-way valve: spool position `x` in `[-1, 1]` (positive: supply to A, B to tank;
//! critically centred, zero overlap: every edge closed at `x = 0`).

/// `sign(dp) sqrt(|dp|)` with the laminar region below `p_tr` (Pa; `p_tr > 0`).
pub fn regularised_sqrt(dp: f64, p_tr: f64) -> f64 {
    if dp.abs() >= p_tr {
        dp.signum() * libm::sqrt(dp.abs())
    } else {
        let s = dp / p_tr;
        libm::sqrt(p_tr) * (5.0 * s - s * s * s) * 0.25
    }
}

/// [`regularised_sqrt`] and its slope `d/d(dp)` (1/sqrt(Pa)) at `dp`, both branches
/// evaluated and one selected (no jump in the instruction stream on the flow's regime).
pub fn regularised_sqrt_and_slope(dp: f64, p_tr: f64) -> (f64, f64) {
    let a = dp.abs();
    let r = libm::sqrt(a);
    // Turbulent: sign(dp) sqrt|dp|, slope 1 / (2 sqrt|dp|) (finite where selected, |dp| >= p_tr).
    let (gt, st) = (r.copysign(dp), 0.5 / r.max(f64::MIN_POSITIVE));
    let (s, rt) = (dp / p_tr, libm::sqrt(p_tr));
    let (gl, sl) = (rt * (5.0 * s - s * s * s) * 0.25, (5.0 - 3.0 * s * s) * 0.25 / rt);
    if a >= p_tr {
        (gt, st)
    } else {
        (gl, sl)
    }
}

/// Largest slope of [`regularised_sqrt`] over `dp` (1/sqrt(Pa)): at `dp = 0`.
pub fn max_slope(p_tr: f64) -> f64 {
    1.25 / libm::sqrt(p_tr)
}

/// Flows into chambers A and B (m^3/s) for spool position `x` (clamped to `[-1, 1]`, the
/// spool's stops), flow coefficient `k`, chamber pressures `pa`, `pb`, supply `ps`, tank `pt`.
pub fn four_way_flows(x: f64, k: f64, pa: f64, pb: f64, ps: f64, pt: f64, p_tr: f64) -> (f64, f64) {
    let x = x.clamp(-1.0, 1.0);
    let (xp, xm) = (x.max(0.0), (-x).max(0.0));
    let f = |dp: f64| regularised_sqrt(dp, p_tr);
    let qa = k * (xp * f(ps - pa) - xm * f(pa - pt));
    let qb = k * (xm * f(ps - pb) - xp * f(pb - pt));
    (qa, qb)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flow_and_slope_are_continuous_at_the_transition() {
        let p_tr = 1e5;
        let eps = 1e-3;
        for sign in [-1.0, 1.0] {
            let (a, b) = (
                regularised_sqrt(sign * (p_tr - eps), p_tr),
                regularised_sqrt(sign * (p_tr + eps), p_tr),
            );
            assert!((a - b).abs() < 1e-5, "value jump {a} {b}");
            let slope = |d: f64| {
                (regularised_sqrt(d + eps, p_tr) - regularised_sqrt(d - eps, p_tr)) / (2.0 * eps)
            };
            let (sa, sb) = (slope(sign * (p_tr - 10.0)), slope(sign * (p_tr + 10.0)));
            assert!((sa - sb).abs() < 1e-3 * sb.abs(), "slope jump {sa} {sb}");
        }
        assert_eq!(regularised_sqrt(0.0, p_tr), 0.0);
        let s0 = regularised_sqrt(1.0, p_tr);
        assert!((s0 - max_slope(p_tr)).abs() < 1e-6 * max_slope(p_tr));
        for dp in [-3e5, -0.9e5, -5e4, 0.0, 2e4, 1.1e5, 7e6] {
            let (g, sl) = regularised_sqrt_and_slope(dp, p_tr);
            let num = (regularised_sqrt(dp + 1.0, p_tr) - regularised_sqrt(dp - 1.0, p_tr)) / 2.0;
            assert!((g - regularised_sqrt(dp, p_tr)).abs() < 1e-12 * g.abs().max(1.0), "{dp}");
            assert!((sl - num).abs() < 1e-6 * num.abs(), "{dp}: {sl} vs {num}");
        }
        // Turbulent outside.
        assert!((regularised_sqrt(4e6, p_tr) - 2000.0).abs() < 1e-9);
    }

    #[test]
    fn four_way_valve_directions() {
        let (ps, pt, k) = (20e6, 1e5, 1e-8);
        let (qa, qb) = four_way_flows(0.5, k, 10e6, 10e6, ps, pt, 1e5);
        assert!(qa > 0.0 && qb < 0.0);
        let (qa, qb) = four_way_flows(-0.5, k, 10e6, 10e6, ps, pt, 1e5);
        assert!(qa < 0.0 && qb > 0.0);
        assert_eq!(four_way_flows(0.0, k, 10e6, 10e6, ps, pt, 1e5), (0.0, 0.0));
        // Spool stop: beyond 1 nothing changes.
        assert_eq!(
            four_way_flows(2.0, k, 1e6, 1e6, ps, pt, 1e5),
            four_way_flows(1.0, k, 1e6, 1e6, ps, pt, 1e5)
        );
    }
}
