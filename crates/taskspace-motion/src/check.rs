//! Acceptance of a candidate seven-phase profile: non-negative durations, the target
//! reached, the limits kept.
//!
//! Inputs: start and target state of one axis, the seven jerks and durations (s) of a
//! candidate, the limits. The candidates come from closed forms and refined roots, so the
//! check is what makes a profile valid: durations above `-tol * t_scale` (then clamped to
//! zero), the integrated end within `tol` of the target relative to the problem's scales,
//! and the limits kept. `tol` is `sqrt(eps)` of the scalar (1.5e-8 for `f64`,
//! 3.5e-4 for `f32`).
//!
//! Reference: D. Berscheid, T. Kröger, RSS 2021, sec. IV (each profile type is checked for
//! validity after its equations are solved).
use crate::profile::Phases;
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

/// The candidate with its durations clamped at zero, when it is valid: durations above
/// `-tol * t_scale`, the end within `tol` of the target, and inside the limits (relative
/// tolerance `tol`): the acceleration at the end of every phase, the velocity there and
/// where the acceleration crosses zero inside a phase. The velocity of the first two phases
/// is not checked: a braked start may still be beyond the velocity limit while its
/// acceleration brings it back (the reference's rule; from a start inside the limits the
/// velocity there is bounded by the later checks). One pass over the phases, no profile
/// built.
pub fn accept<T: Real>(
    start: &State<T>,
    target: &State<T>,
    jerk: &[T; 7],
    dur: &[T; 7],
    lim: &Limits<T>,
) -> Option<Phases<T>> {
    let tol = tol::<T>();
    let t_tol = tol * time_scale(lim);
    let (vm, am) = (lim.v_max * (T::one() + tol), lim.a_max * (T::one() + tol));
    let mut d = [T::zero(); 7];
    let (mut end, mut total) = (*start, T::zero());
    for k in 0..7 {
        let j = jerk[k];
        if !(dur[k] >= -t_tol) || !j.finite() {
            return None;
        }
        d[k] = pos(dur[k]);
        let s = end;
        end = s.after(j, d[k]);
        total += d[k];
        if !end.finite() || end.a.abs() > am || (k >= 2 && end.v.abs() > vm) {
            return None;
        }
        if k >= 2 && j != T::zero() {
            let t0 = -s.a / j;
            if t0 > T::zero() && t0 < d[k] && s.after(j, t0).v.abs() > vm {
                return None;
            }
        }
    }
    let p_scale = T::one() + start.p.abs() + target.p.abs() + lim.v_max * total;
    let ok = (end.p - target.p).abs() <= tol * p_scale
        && (end.v - target.v).abs() <= tol * lim.v_max
        && (end.a - target.a).abs() <= tol * lim.a_max;
    ok.then_some(Phases { jerk: *jerk, dur: d })
}

/// End position of the seven phases from `start` (durations may be negative: the residual
/// of a root search is smooth across the valid region's edges).
pub fn end_position<T: Real>(start: &State<T>, jerk: &[T; 7], dur: &[T; 7]) -> T {
    let mut s = *start;
    for k in 0..7 {
        // A phase of zero duration leaves the state as it is (most families have a few).
        if dur[k] != T::zero() {
            s = s.after(jerk[k], dur[k]);
        }
    }
    s.p
}
