//! The jerk-limited velocity change of one axis: `(v0, a0)` to `(v1, a1)` in three phases.
//!
//! The phases have jerk `s j_max`, `0`, `-s j_max` (`s = +1`: the acceleration rises to a peak
//! `a_p >= max(a0, a1)`, holds it if it is `a_max`, and falls to `a1`; `s = -1` mirrored). The
//! velocity change fixes the peak: `dv = (2 a_p^2 - a0^2 - a1^2) / (2 j)` without a hold; with
//! `a_p = a_max` the hold makes up the rest, `t_hold = (dv - (2 a_max^2 - a0^2 - a1^2) /
//! (2 j)) / a_max`. Position is free. It is the building block of the profiles with a
//! velocity plateau (to and from the plateau) and of the stop profile.
//!
//! Reference: D. Berscheid, T. Kröger, RSS 2021, sec. IV-A (the velocity interface, here the
//! time-optimal second-order sub-problem of the position profile).
use crate::check::pos;
use crate::state::Limits;
use fpu_real::Real;

/// The durations `[rise, hold, fall]` of the change with jerk sign `s` (+1 or -1), or `None`
/// when that sign cannot do it (a negative duration beyond `tol` seconds).
pub fn change<T: Real>(
    v0: T,
    a0: T,
    v1: T,
    a1: T,
    s: T,
    lim: &Limits<T>,
    tol: T,
) -> Option<[T; 3]> {
    let (a0, a1, dv) = (s * a0, s * a1, s * (v1 - v0));
    let (j, am) = (lim.j_max, lim.a_max);
    let two = T::c(2.0);
    let h = j * dv + (a0 * a0 + a1 * a1) / two;
    if !(h >= -tol * j * am) {
        return None;
    }
    let mut peak = pos(h).root();
    let mut hold = T::zero();
    if peak > am {
        peak = am;
        hold = (dv - (two * am * am - a0 * a0 - a1 * a1) / (two * j)) / am;
    }
    let (rise, fall) = ((peak - a0) / j, (peak - a1) / j);
    if rise >= -tol && fall >= -tol && hold >= -tol {
        Some([pos(rise), pos(hold), pos(fall)])
    } else {
        None
    }
}

/// The fastest change `(sign, [rise, hold, fall])`; `None` only on non-finite input.
pub fn fastest<T: Real>(
    v0: T,
    a0: T,
    v1: T,
    a1: T,
    lim: &Limits<T>,
    tol: T,
) -> Option<(T, [T; 3])> {
    let up = change(v0, a0, v1, a1, T::one(), lim, tol);
    let down = change(v0, a0, v1, a1, -T::one(), lim, tol);
    let total = |d: &[T; 3]| d[0] + d[1] + d[2];
    match (up, down) {
        (Some(u), Some(d)) if total(&d) < total(&u) => Some((-T::one(), d)),
        (Some(u), _) => Some((T::one(), u)),
        (None, Some(d)) => Some((-T::one(), d)),
        (None, None) => None,
    }
}
