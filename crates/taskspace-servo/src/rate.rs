//! The torque-rate limit: each joint's command moves at most `max_step` from the previous
//! one, so no change of command (engaging, a fault's hold, the watchdog, recovery, torque
//! off) is a torque step.
//!
//! In: the command `tau` (N, N m, already saturated), the previous command `prev`, the
//! largest step per joint `max_step = torque_rate * dt` (N m). Out: the limited command,
//! `prev_i + clamp(tau_i - prev_i, -max_step_i, max_step_i)`, and whether any joint was
//! limited. It lies between `prev` and `tau`, so within `+-tau_max` when both are. A step
//! that is not a positive number (NaN included) keeps the joint at `prev_i`; a non-finite
//! `tau_i` does too.
use fpu_real::{clamp, Real};
use nalgebra::SVector;

/// The limited command and whether any joint was limited.
pub fn rate_limit<T: Real, const N: usize>(
    tau: &SVector<T, N>,
    prev: &SVector<T, N>,
    max_step: &SVector<T, N>,
) -> (SVector<T, N>, bool) {
    let mut out = *prev;
    let mut limited = false;
    for i in 0..N {
        let (t, any) = limit_joint(tau[i], prev[i], max_step[i]);
        out[i] = t;
        limited |= any;
    }
    (out, limited)
}

/// One joint of [`rate_limit`]: its command and whether it was limited. Out of line: one
/// copy of the body instead of one per joint in firmware (flash), a call per joint.
#[inline(never)]
fn limit_joint<T: Real>(tau: T, prev: T, step: T) -> (T, bool) {
    let want = tau - prev;
    if !(step > T::zero()) || !want.finite() {
        return (prev, want != T::zero());
    }
    let d = clamp(want, -step, step);
    (prev + d, d != want)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn steps_are_clamped_per_joint() {
        let prev = Vector3::new(0.0, 10.0, -5.0);
        let tau = Vector3::new(5.0, 10.5, f64::NAN);
        let (out, limited) = rate_limit(&tau, &prev, &Vector3::new(2.0, 2.0, 2.0));
        assert!(limited);
        assert_eq!(out, Vector3::new(2.0, 10.5, -5.0));
        let (out, limited) = rate_limit(&prev, &prev, &Vector3::new(0.0, f64::NAN, 1.0));
        assert_eq!((out, limited), (prev, false), "no change needs no step");
        let (out, _) = rate_limit(&tau, &prev, &Vector3::new(-1.0, f64::NAN, 1.0));
        assert_eq!(out, prev, "a step that is not positive holds the joint");
    }
}
