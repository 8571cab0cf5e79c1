//! The stop of the numerical fallback, and the brake put in front of a profile.
//!
//! Input: one axis's start state (any finite state, inside the limits or not) and limits.
//! [`stop`] returns the profile that brakes ([`crate::brake`]), then changes velocity and
//! acceleration to zero by the fastest velocity change ([`crate::segment::fastest`]) and
//! holds the position reached: closed forms only, so it exists whenever the start is finite
//! (else it holds the start position, or zero for a non-finite one). [`braked`] and [`join`]
//! put the brake's two phases in front of a seven-phase profile planned from the braked state.
//!
//! Reference: D. Berscheid, T. Kröger, RSS 2021, sec. V-A (brake pre-trajectory; the
//! velocity interface to a standstill).
use crate::brake::brake;
use crate::profile::{Phases, Profile, PHASES};
use crate::segment::fastest;
use crate::state::{Limits, State};
use fpu_real::Real;

/// The braked state of `start` and the brake's jerks and durations in a nine-phase frame.
pub fn braked<T: Real>(start: &State<T>, lim: &Limits<T>) -> (State<T>, [T; PHASES], [T; PHASES]) {
    let b = brake(start.v, start.a, lim);
    let (mut j, mut d) = ([T::zero(); PHASES], [T::zero(); PHASES]);
    (j[0], j[1], d[0], d[1]) = (b.jerk[0], b.jerk[1], b.dur[0], b.dur[1]);
    (start.after(j[0], d[0]).after(j[1], d[1]), j, d)
}

/// `main` (seven phases from the braked state) behind the brake, from the real `start`.
pub fn join<T: Real>(
    start: &State<T>,
    j: &[T; PHASES],
    d: &[T; PHASES],
    main: &Phases<T>,
    target: &State<T>,
) -> Profile<T> {
    let (mut jk, mut du) = (*j, *d);
    jk[2..].copy_from_slice(&main.jerk);
    du[2..].copy_from_slice(&main.dur);
    Profile::new(*start, jk, du, *target)
}

/// The stop of one axis: brake, the fastest change to zero velocity and acceleration, hold.
pub fn stop<T: Real>(start: &State<T>, lim: &Limits<T>) -> Profile<T> {
    let (b, mut j, mut d) = braked(start, lim);
    if let Some((s, c)) = fastest(b.v, b.a, T::zero(), T::zero(), lim, T::zero()) {
        (j[2], j[4], d[2], d[3], d[4]) = (s * lim.j_max, -s * lim.j_max, c[0], c[1], c[2]);
        let mut end = *start;
        for k in 0..PHASES {
            end = end.after(j[k], d[k]);
        }
        if end.p.finite() {
            return Profile::new(*start, j, d, State::new(end.p, T::zero(), T::zero()));
        }
    }
    let p = if start.p.finite() { start.p } else { T::zero() };
    Profile::hold(State::new(p, T::zero(), T::zero()))
}
