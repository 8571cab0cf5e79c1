//! Acceptance of a candidate seven-phase profile: non-negative durations, the target
//! reached, the limits kept.
//!
//! Inputs: start and target state of one axis, the seven jerks and durations (s) of a
//! candidate, the limits. The candidates come from closed forms and refined roots, so the
//! check is what makes a profile valid: durations above `-tol * t_scale` (then clamped to
//! zero), the integrated end within `tol` of the target relative to the problem's scales,
//! and [`Profile::inside`] the limits. `tol` is `sqrt(eps)` of the scalar (1.5e-8 for `f64`,
//! 3.5e-4 for `f32`).
//!
//! Reference: D. Berscheid, T. Kröger, RSS 2021, sec. IV (each profile type is checked for
//! validity after its equations are solved).
use crate::profile::{Profile, PHASES};
use crate::state::{Limits, State};
use fpu_real::Real;

/// The relative tolerance of the checks: `sqrt(eps)`.
pub fn tol<T: Real>() -> T {
    T::EPS.root()
}

/// `x` clamped at zero from below (NaN gives zero): comparisons, where `max` is a library
/// call for `f32` on the target.
#[inline(always)]
pub fn pos<T: Real>(x: T) -> T {
    if x > T::zero() {
        x
    } else {
        T::zero()
    }
}

/// The characteristic time of the limits, `a_max / j_max + v_max / a_max` (s).
pub fn time_scale<T: Real>(lim: &Limits<T>) -> T {
    lim.a_max / lim.j_max + lim.v_max / lim.a_max
}

/// The nine-phase profile of a candidate (no brake) when it is valid.
pub fn accept<T: Real>(
    start: &State<T>,
    target: &State<T>,
    jerk: &[T; 7],
    dur: &[T; 7],
    lim: &Limits<T>,
) -> Option<Profile<T>> {
    let tol = tol::<T>();
    let t_tol = tol * time_scale(lim);
    let mut j9 = [T::zero(); PHASES];
    let mut d9 = [T::zero(); PHASES];
    for k in 0..7 {
        if !(dur[k] >= -t_tol) || !jerk[k].finite() {
            return None;
        }
        j9[k + 2] = jerk[k];
        d9[k + 2] = pos(dur[k]);
    }
    let mut end = *start;
    for k in 0..7 {
        end = end.after(jerk[k], d9[k + 2]);
    }
    let total: T = d9.iter().fold(T::zero(), |s, d| s + *d);
    let p_scale = T::one() + start.p.abs() + target.p.abs() + lim.v_max * total;
    let ok = (end.p - target.p).abs() <= tol * p_scale
        && (end.v - target.v).abs() <= tol * lim.v_max
        && (end.a - target.a).abs() <= tol * lim.a_max;
    let profile = Profile::new(*start, j9, d9, *target);
    (ok && profile.inside(lim, 2, tol)).then_some(profile)
}

/// End position of the seven phases from `start` (durations may be negative: the residual
/// of a root search is smooth across the valid region's edges).
pub fn end_position<T: Real>(start: &State<T>, jerk: &[T; 7], dur: &[T; 7]) -> T {
    let mut s = *start;
    for k in 0..7 {
        s = s.after(jerk[k], dur[k]);
    }
    s.p
}
