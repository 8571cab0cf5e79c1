//! The torques a controller or servo loop falls back on, and the one meaning of a torque
//! limit.
//!
//! [`gravity_and_damping`]: `g(q) - K qd` (or `-K qd`), the torque that brings an arm to
//! rest where it is when its control law cannot run. Entries that cannot be computed are
//! dropped term by term: a non-finite `q` drops `g`, a non-finite `qd_i` (or `K_i qd_i`)
//! drops its damping, a non-finite `g_i` (a broken model) is replaced by zero. In: `q, qd`
//! (N, joint space), `K` (N, N m s / rad); out: N joint torques, always finite.
//!
//! [`saturate`]: the torque limit `tau_max_i` of joint `i` bounds `|tau_i|`. A limit that is
//! not a positive number (zero, negative, NaN) means **zero torque** on that joint (a joint
//! without a usable limit is not driven); "no limit" is `+inf` (or any number larger than
//! the torques in question). This is the meaning everywhere in the workspace: the model's
//! `tau_max` ([`crate::Model`]), the controllers' saturation and the servo loop's. The
//! loaders map the "unknown" conventions of their formats (`effort = 0` in URDF) to an
//! unlimited value before a model is built. A non-finite torque becomes the limit with its
//! sign (an infinity) or zero (NaN, or an infinity without a finite limit), so the output
//! is finite for every input.
use fpu_real::{clamp, Real};
use nalgebra::SVector;

use crate::{Data, Dynamics};

/// `g(q) - K qd` (or `-K qd` without `gravity`), term by term as in the module docs, always
/// finite, not saturated; `g` from `dynamics` (the generic algorithms or generated code). Out
/// of line, so that firmware carries one copy for the controllers' safe torque and the
/// servo loop's fault hold.
#[inline(never)]
pub fn gravity_and_damping<T: Real, const N: usize>(
    dynamics: &impl Dynamics<T, N>,
    data: &mut Data<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    k: &SVector<T, N>,
    gravity: bool,
) -> SVector<T, N> {
    let g = if gravity && q.iter().all(|x| x.finite()) {
        *dynamics.gravity(data, q)
    } else {
        SVector::zeros()
    };
    SVector::<T, N>::from_fn(|i, _| joint_hold(g[i], k[i], qd[i]))
}

/// One joint of [`gravity_and_damping`]. Out of line: one copy for all joints in firmware
/// (flash), a call per joint on the fallback path.
#[inline(never)]
fn joint_hold<T: Real>(g: T, k: T, qd: T) -> T {
    let g = if g.finite() { g } else { T::zero() };
    let d = k * qd;
    g - if d.finite() { d } else { T::zero() }
}

/// Clamps `tau` to `+-tau_max` in place (module docs); entry `i` of the result says whether
/// joint `i` is at its limit or was clamped, zeroed or replaced.
#[inline(never)]
pub fn saturate<T: Real, const N: usize>(
    tau: &mut SVector<T, N>,
    tau_max: &SVector<T, N>,
) -> [bool; N] {
    let mut at = [false; N];
    for ((t, lim), at) in tau.iter_mut().zip(tau_max.iter()).zip(at.iter_mut()) {
        // The common case in one comparison: `|t| < lim` holds only for a finite `t` within
        // a positive limit, which `clamp_joint` would return unchanged and unmarked.
        let inside = t.abs() < *lim;
        if !inside {
            (*t, *at) = clamp_joint(*t, *lim);
        }
    }
    at
}

/// One joint of [`saturate`] outside the common case: the clamped torque and whether it is
/// at its limit. Out of line: firmware carries one copy of it instead of one per joint.
#[inline(never)]
fn clamp_joint<T: Real>(t: T, lim: T) -> (T, bool) {
    // False for a NaN limit too.
    let limited = lim > T::zero();
    // NaN becomes 0; the clamp takes +-inf to +-lim; what is still not finite (an
    // infinite command under an infinite limit) and an undriven joint give 0.
    #[allow(clippy::eq_op)]
    let t0 = if t == t { t } else { T::zero() };
    let c = clamp(t0, -lim, lim);
    let out = if limited && c.finite() { c } else { T::zero() };
    (out, !limited || out != t || out.abs() >= lim)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::{rnea::gravity, robots::SARCOS_MASTER_ARM, Model};
    use nalgebra::Vector4;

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
    fn the_common_case_shortcut_agrees_with_the_full_rule() {
        let special = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            2.0,
            -2.0,
            f64::MIN_POSITIVE,
            f64::MAX,
            -f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        for &t in &special {
            for &lim in &special {
                let mut tau = SVector::<f64, 1>::new(t);
                let at = saturate(&mut tau, &SVector::<f64, 1>::new(lim));
                let (out, full) = clamp_joint(t, lim);
                assert_eq!((tau[0].to_bits(), at[0]), (out.to_bits(), full), "t {t}, lim {lim}");
            }
        }
    }

    #[test]
    fn a_limit_that_is_not_positive_gives_zero_torque() {
        let nan = f64::NAN;
        let mut t = Vector4::new(5.0, -5.0, 1.0, 0.0);
        let at = saturate(&mut t, &Vector4::new(0.0, -1.0, nan, 0.0));
        assert_eq!(t, Vector4::zeros());
        assert_eq!(at, [true; 4], "an undriven joint counts as saturated");
    }

    #[test]
    fn clamps_marks_and_keeps_the_output_finite() {
        let inf = f64::INFINITY;
        let mut t = Vector4::new(5.0, -5.0, inf, f64::NAN);
        let at = saturate(&mut t, &Vector4::new(2.0, 9.0, 3.0, 1.0));
        assert_eq!(t, Vector4::new(2.0, -5.0, 3.0, 0.0));
        assert_eq!(at, [true, false, true, true]);
        // An infinite limit is no limit; an infinite torque under it becomes zero.
        let mut t = Vector4::new(1e30, -2.0, 2.0, -inf);
        let at = saturate(&mut t, &Vector4::new(inf, 2.0, 9.0, inf));
        assert_eq!(t, Vector4::new(1e30, -2.0, 2.0, 0.0));
        assert_eq!(at, [false, true, false, true], "at the limit counts");
    }
}
