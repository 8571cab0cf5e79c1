//! Soft joint limits: a repulsive spring and a one-sided damper inside a zone of width `w`
//! next to each joint limit, added to the law's torque before saturation.
//!
//! In: measured `q`, estimated `qd` (N), the limits `q_min, q_max`, per-joint stiffness `k`
//! and damping `D`. Out: `tau_limit` (N, N m) and whether any joint is in its zone. With
//! `d_lo = q_i - q_min_i` and `d_hi = q_max_i - q_i` the distances to the limits:
//!
//! ```text
//! d_lo < w:  tau_i = k_i (w - d_lo) - D_i min(qd_i, 0)      (pushes up, brakes downward motion)
//! d_hi < w:  tau_i = -k_i (w - d_hi) - D_i max(qd_i, 0)     (pushes down, brakes upward motion)
//! else:      tau_i = 0
//! ```
//!
//! The torque never pulls a joint towards a limit and is continuous at the zone boundary
//! (zero there), so it does not kick; `k w` is the repulsion at the limit itself. A range
//! narrower than `2 w` has both zones overlapping: the two terms are summed, which centres
//! the joint. A position beyond the limit (within the frame check's margin) meets the
//! repulsion `k (w + |overshoot|)`, growing, until saturation caps it.
use fpu_real::Real;
use nalgebra::SVector;

/// `tau_limit` and whether any joint lies in its zone (see the module docs).
pub fn soft_limit_torque<T: Real, const N: usize>(
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    q_min: &SVector<T, N>,
    q_max: &SVector<T, N>,
    zone: T,
    stiffness: &SVector<T, N>,
    damping: &SVector<T, N>,
) -> (SVector<T, N>, bool) {
    let mut inside = false;
    let mut tau = SVector::<T, N>::zeros();
    if !zone.positive_finite() {
        return (tau, false);
    }
    for i in 0..N {
        let (d_lo, d_hi) = (q[i] - q_min[i], q_max[i] - q[i]);
        // Away from both limits (the common case) nothing else is computed.
        if d_lo < zone || d_hi < zone {
            inside = true;
            tau[i] = zone_torque(d_lo, d_hi, zone, stiffness[i], damping[i], qd[i]);
        }
    }
    (tau, inside)
}

/// The torque of one joint inside a zone (module docs), zero if it is not finite. Out of
/// line: one copy for all joints in firmware (flash).
#[inline(never)]
fn zone_torque<T: Real>(d_lo: T, d_hi: T, zone: T, k: T, d: T, qd: T) -> T {
    let v = if qd.finite() { qd } else { T::zero() };
    let mut tau = T::zero();
    if d_lo < zone {
        tau += k * (zone - d_lo) - d * v.min(T::zero());
    }
    if d_hi < zone {
        tau -= k * (zone - d_hi) + d * v.max(T::zero());
    }
    if tau.finite() {
        tau
    } else {
        T::zero()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn hand_computed_zone_torques() {
        let (lo, hi) = (Vector2::<f64>::new(-1.0, -1.0), Vector2::new(1.0, 1.0));
        let (k, d) = (Vector2::new(100.0, 100.0), Vector2::new(10.0, 10.0));
        // Joint 0 at -0.97 (d_lo = 0.03 < w = 0.05), moving down at 0.5 rad/s:
        // 100 (0.05 - 0.03) + 10 * 0.5 = 2 + 5 = 7 (pushes up).
        // Joint 1 at 0.98 moving *away* from the upper limit: spring only, -100 * 0.03 = -3.
        let q = Vector2::new(-0.97, 0.98);
        let qd = Vector2::new(-0.5, -0.2);
        let (tau, inside) = soft_limit_torque(&q, &qd, &lo, &hi, 0.05, &k, &d);
        assert!(inside);
        assert!((tau[0] - 7.0).abs() < 1e-12, "{tau}");
        assert!((tau[1] + 3.0).abs() < 1e-12, "{tau}");
        // Outside the zones: nothing, and continuous at the boundary.
        let (tau, inside) =
            soft_limit_torque(&Vector2::new(0.0, 0.95), &qd, &lo, &hi, 0.05, &k, &d);
        assert!(!inside);
        assert_eq!(tau, Vector2::zeros());
        // Non-finite inputs give a finite torque.
        let (tau, _) = soft_limit_torque(
            &Vector2::new(f64::NAN, 2.0),
            &Vector2::new(f64::INFINITY, f64::NAN),
            &lo,
            &hi,
            0.05,
            &k,
            &d,
        );
        assert!(tau.iter().all(|x| x.is_finite()));
        assert!((tau[1] + 100.0 * 1.05).abs() < 1e-12, "past the limit: growing repulsion");
    }
}
