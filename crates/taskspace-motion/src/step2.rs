//! A profile of one axis with a given duration (time synchronisation).
//!
//! Input: start (inside the limits) and target state, the limits, the duration `T` (s), at
//! least the axis's minimum and outside its blocked intervals. Output: a valid profile of
//! exactly that duration, or `None`. The family: a velocity change to a plateau at velocity
//! `v_c` with zero acceleration, the plateau, and a velocity change to the target
//! ([`crate::segment::fastest`] for both), so `t4 = T - t_A(v_c) - t_B(v_c)` and the end
//! position is a continuous function of `v_c` in `[-v_max, v_max]`; its roots with `t4 >= 0`
//! are the profiles (the first valid one is taken), searched from 8 pieces, then from 32 when
//! those give none. With zero acceleration at the plateau, the jerk sign of each velocity
//! change follows from `v_c` (one comparison, no second change tried). This covers the stretched versions of
//! every profile whose acceleration passes through zero between its rise and its fall. The
//! others (e.g. a velocity change whose acceleration never changes sign) are stretched by
//! holding one acceleration extreme of the jerk pattern `+j, 0, -j, -j, 0, +j` (or its
//! mirror) at a free level below the limit: with the peak `a_p` free and the trough held
//! (or the trough `a_t` free and the peak held), the duration fixes the hold and the
//! velocity equation is a quadratic for the other extreme; the position residual's roots
//! over the free extreme give the profiles. Last, the swinging profiles of [`crate::udud`].
//!
//! Reference: D. Berscheid, T. Kröger, RSS 2021, sec. IV-C (step 2, profiles of a given
//! duration; the plateau of phase 4 at a free velocity).
use crate::check::{accept, end_position, time_scale, tol};
use crate::profile::Phases;
use crate::roots::roots;
use crate::segment::{change, fastest};
use crate::state::{Limits, State};
use crate::udud::{self, Held};
use fpu_real::Real;

/// The velocities `(k_a, k_b)` that split the plateau's two velocity changes by jerk sign:
/// the start's velocity once its acceleration is brought to zero by the maximal jerk, and
/// the target's before its acceleration was built up. With zero acceleration at the
/// plateau, only one sign can do each change: up to a plateau above `k_a`, down from a
/// plateau above `k_b`.
fn splits<T: Real>(start: &State<T>, target: &State<T>, lim: &Limits<T>) -> (T, T) {
    let two_j = T::c(2.0) * lim.j_max;
    (start.v + start.a * start.a.abs() / two_j, target.v - target.a * target.a.abs() / two_j)
}

/// One velocity change with the jerk sign `up` predicts ([`splits`]), else the fastest (at
/// the split, within the tolerance, either may be the one that exists).
fn leg<T: Real>(
    v0: T,
    a0: T,
    v1: T,
    a1: T,
    up: bool,
    lim: &Limits<T>,
    t_tol: T,
) -> Option<(T, [T; 3])> {
    let s = if up { T::one() } else { -T::one() };
    match change(v0, a0, v1, a1, s, lim, t_tol) {
        Some(d) => Some((s, d)),
        None => fastest(v0, a0, v1, a1, lim, t_tol),
    }
}

/// Jerks and durations of the plateau profile at velocity `vc` lasting `total` seconds
/// (`t4` may come out negative, which [`accept`] rejects); `k` from [`splits`].
fn plateau<T: Real>(
    (start, target): (&State<T>, &State<T>),
    lim: &Limits<T>,
    (vc, total): (T, T),
    k: (T, T),
    t_tol: T,
) -> Option<([T; 7], [T; 7])> {
    let z = T::zero();
    let (sa, a) = leg(start.v, start.a, vc, z, vc >= k.0, lim, t_tol)?;
    let (sb, b) = leg(vc, z, target.v, target.a, vc <= k.1, lim, t_tol)?;
    let j = lim.j_max;
    let t4 = total - (a[0] + a[1] + a[2]) - (b[0] + b[1] + b[2]);
    Some(([sa * j, z, -sa * j, z, sb * j, z, -sb * j], [a[0], a[1], a[2], t4, b[0], b[1], b[2]]))
}

/// A valid profile from `start` to `target` lasting `total` seconds, if the family has one.
pub fn with_duration<T: Real>(
    start: &State<T>,
    target: &State<T>,
    lim: &Limits<T>,
    total: T,
) -> Option<Phases<T>> {
    let (k, t_tol) = (splits(start, target, lim), tol::<T>() * time_scale(lim));
    let ends = (start, target);
    let residual = |vc: T| match plateau(ends, lim, (vc, total), k, t_tol) {
        Some((jk, d)) => end_position(start, &jk, &d) - target.p,
        None => T::c(f64::NAN),
    };
    let mut xs = [T::zero(); 8];
    // A coarse search first (it finds the root of almost every case), a fine one when it
    // did not (two roots within one piece of the coarse one, as near a blocked interval).
    for pieces in [8, 32] {
        let n = roots(residual, -lim.v_max, lim.v_max, pieces, &mut xs);
        for &vc in xs.iter().take(n) {
            if let Some((jk, d)) = plateau(ends, lim, (vc, total), k, t_tol) {
                if let Some(p) = accept(start, target, &jk, &d, lim) {
                    return Some(p);
                }
            }
        }
    }
    for dir in [T::one(), -T::one()] {
        let (st, tg) =
            if dir > T::zero() { (*start, *target) } else { (start.neg(), target.neg()) };
        let base = [lim.j_max, T::zero(), -lim.j_max, T::zero(), -lim.j_max, T::zero(), lim.j_max];
        let jerk = base.map(|j| j * dir);
        for peak_free in [true, false] {
            for branch in [T::one(), -T::one()] {
                let res = |x: T| match held(&st, &tg, lim, total, x, peak_free, branch) {
                    Some(d) => end_position(&st, &base, &d) - tg.p,
                    None => T::c(f64::NAN),
                };
                let n = roots(res, -lim.a_max, lim.a_max, 16, &mut xs);
                for &x in xs.iter().take(n) {
                    let found = held(&st, &tg, lim, total, x, peak_free, branch)
                        .and_then(|d| accept(start, target, &jerk, &d, lim));
                    if found.is_some() {
                        return found;
                    }
                }
            }
        }
        let ud = udud::jerks(lim.j_max);
        let jerk = ud.map(|j| j * dir);
        for held in [Held::None, Held::First, Held::Third] {
            for branch in [T::one(), -T::one()] {
                let res = |x: T| match udud::durations(&st, &tg, lim, total, x, held, branch) {
                    Some(d) => end_position(&st, &ud, &d) - tg.p,
                    None => T::c(f64::NAN),
                };
                let n = roots(res, -lim.a_max, lim.a_max, 16, &mut xs);
                for &x in xs.iter().take(n) {
                    let found = udud::durations(&st, &tg, lim, total, x, held, branch)
                        .and_then(|d| accept(start, target, &jerk, &d, lim));
                    if found.is_some() {
                        return found;
                    }
                }
            }
        }
    }
    None
}

/// Durations of the jerk pattern `+j, 0, -j, 0, -j, 0, +j` lasting `total` with one extreme
/// `x` given and the other held: `peak_free` gives the peak `a_p = x` and holds the trough
/// (phase 6), else the trough `a_t = x` and holds the peak (phase 2); `branch` picks the
/// root of the velocity equation's quadratic for the other extreme.
fn held<T: Real>(
    st: &State<T>,
    tg: &State<T>,
    lim: &Limits<T>,
    total: T,
    x: T,
    peak_free: bool,
    branch: T,
) -> Option<[T; 7]> {
    let (j, a0, af, dv) = (lim.j_max, st.a, tg.a, tg.v - st.v);
    let two = T::c(2.0);
    // y^2 q2 + y q1 + q0 = 0 for the held extreme y.
    let (q2, q1, q0) = if peak_free {
        (
            T::one() / j,
            total - (two * x - a0 + af) / j,
            (two * x * x - a0 * a0 + af * af) / (two * j) - dv,
        )
    } else {
        (
            -T::one() / j,
            total + (a0 + two * x - af) / j,
            (af * af - a0 * a0) / (two * j) - x * x / j - dv,
        )
    };
    let disc = q1 * q1 - T::c(4.0) * q2 * q0;
    if !(disc >= T::zero()) {
        return None;
    }
    let y = (-q1 + branch * disc.root()) / (two * q2);
    let (ap, at) = if peak_free { (x, y) } else { (y, x) };
    let ramps = (two * ap - a0 - two * at + af) / j;
    let hold = total - ramps;
    let z = T::zero();
    let (t2, t6) = if peak_free { (z, hold) } else { (hold, z) };
    Some([(ap - a0) / j, t2, (ap - at) / j, z, z, t6, (af - at) / j])
}
