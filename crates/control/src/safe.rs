//! The safe torque of a fault (or of a controller not engaged) and torque saturation.
//!
//! Safe torque: `tau = sat(g(q) - K_safe qd)`: gravity compensation with the controller's
//! model plus joint damping, so an arm whose controller cannot run comes to rest where it
//! is instead of falling or being kicked. Entries that cannot be computed are dropped
//! term by term: a non-finite `q` drops `g`, a non-finite `qd_i` drops its damping, a
//! non-finite `g_i` (broken model) is replaced by zero.
//!
//! Saturation clamps each torque to `[-tau_max_i, tau_max_i]` of the model; a limit that is
//! zero, negative or not finite means "no limit" (URDFs often write `effort = 0` for
//! unknown). Any entry still not finite (overflow) becomes zero, so the output is finite
//! for every input.
use fpu_real::{clamp, Real};
use nalgebra::SVector;
use rbd_dynamics::{Data, Model};

/// `sat(g(q) - K_safe qd)`, always finite; the flag says whether a limit was hit.
pub fn safe_torque<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    ksafe: &SVector<T, N>,
) -> (SVector<T, N>, bool) {
    let mut tau = gravity_and_damping(model, data, q, qd, ksafe, true);
    let sat = saturate(&mut tau, &model.tau_max);
    (tau, sat)
}

/// `g(q) - K qd` (or `-K qd` without `gravity`), term by term as in the module docs, always
/// finite, not saturated: the safe torque here and the servo loop's fault hold. Out of line,
/// so that firmware carries one copy for both.
#[inline(never)]
pub fn gravity_and_damping<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    k: &SVector<T, N>,
    gravity: bool,
) -> SVector<T, N> {
    let g = if gravity && q.iter().all(|x| x.finite()) {
        *rbd_dynamics::rnea::gravity(model, data, q)
    } else {
        SVector::zeros()
    };
    SVector::<T, N>::from_fn(|i, _| {
        let g_i = if g[i].finite() { g[i] } else { T::zero() };
        let d_i = k[i] * qd[i];
        g_i - if d_i.finite() { d_i } else { T::zero() }
    })
}

/// Clamps `tau` to `+-tau_max` in place (see module docs); returns whether anything was
/// clamped or zeroed.
pub fn saturate<T: Real, const N: usize>(tau: &mut SVector<T, N>, tau_max: &SVector<T, N>) -> bool {
    let mut hit = false;
    for i in 0..N {
        let t = tau[i];
        let lim = tau_max[i];
        let limited = lim.finite() && lim > T::zero();
        let out = if t.finite() {
            if limited {
                clamp(t, -lim, lim)
            } else {
                t
            }
        } else if limited && t > T::zero() {
            lim
        } else if limited && t < T::zero() {
            -lim
        } else {
            // NaN, or an infinity with no limit to clamp it to.
            T::zero()
        };
        hit |= out != t;
        tau[i] = out;
    }
    hit
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use nalgebra::{SVector, Vector4};
    use rbd_dynamics::{rnea::gravity, robots::SARCOS_MASTER_ARM};

    #[test]
    fn gravity_and_damping_drops_what_cannot_be_computed() {
        let model = Model::<f64, 7>::new(&SARCOS_MASTER_ARM).unwrap();
        let mut data = Data::new();
        let q = SVector::<f64, 7>::repeat(0.3);
        let g = *gravity(&model, &mut data, &q);
        let k = SVector::<f64, 7>::repeat(2.0);
        let mut qd = SVector::<f64, 7>::repeat(0.5);
        qd[2] = f64::NAN;
        let tau = gravity_and_damping(&model, &mut data, &q, &qd, &k, true);
        for i in 0..7 {
            let d = if i == 2 { 0.0 } else { 1.0 };
            assert_eq!(tau[i], g[i] - d, "joint {i}");
        }
        let tau = gravity_and_damping(&model, &mut data, &q, &qd, &k, false);
        assert_eq!(tau[0], -1.0);
        assert_eq!(tau[2], 0.0);
        let mut bad_q = q;
        bad_q[4] = f64::INFINITY;
        let tau =
            gravity_and_damping(&model, &mut data, &bad_q, &SVector::<f64, 7>::zeros(), &k, true);
        assert_eq!(tau, SVector::<f64, 7>::zeros(), "no gravity without a finite posture");
    }

    #[test]
    fn saturation_cases() {
        let mut t = Vector4::new(5.0, -5.0, f64::INFINITY, f64::NAN);
        let hit = saturate(&mut t, &Vector4::new(2.0, 0.0, 3.0, 1.0));
        assert!(hit);
        assert_eq!(t, Vector4::new(2.0, -5.0, 3.0, 0.0));
        let mut t = Vector4::new(1.0, 2.0, -3.0, f64::NEG_INFINITY);
        assert!(saturate(&mut t, &Vector4::new(9.0, 9.0, 9.0, f64::INFINITY)));
        assert_eq!(t, Vector4::new(1.0, 2.0, -3.0, 0.0));
        let mut t = Vector4::new(1.0, 2.0, -3.0, 4.0);
        assert!(!saturate(&mut t, &Vector4::new(9.0, 9.0, 9.0, 9.0)));
    }
}
