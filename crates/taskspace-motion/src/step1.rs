//! The time-optimal profile of one axis and the set of its extremal durations.
//!
//! Input: a start state inside the limits (after the brake), a target state, the limits.
//! Output: every valid profile of the time-optimal family, sorted by duration (s): the first
//! is the minimum-time profile, the others bound the blocked duration intervals
//! ([`crate::block`]). The family has jerk `+j, 0, -j, 0, -j, 0, +j` ("UDDU") in direction `s`
//! (both signs are tried by mirroring the problem); its types are the limits it reaches:
//! - velocity (`t4 > 0` at `s v_max`, zero acceleration): two velocity changes
//!   ([`crate::segment`]) and the plateau from the position, closed form;
//! - none, or the acceleration limit in phase 2 (`acc0`), phase 6 (`acc1`) or both: phases 3
//!   and 5 merge, the peak `a_p` and trough `a_t` fix `t1 = (a_p - a0)/j`,
//!   `t35 = (a_p - a_t)/j`, `t7 = (a_f - a_t)/j`; the velocity equation leaves one free
//!   parameter (`a_p - a_t` for none, `a_t` for acc0, `a_p` for acc1, `t2` for both), whose
//!   position residual's roots give the profiles; the residual is a polynomial in the
//!   parameter (times `(a_p - a_t)^3` for none), solved as one ([`crate::poly`]).
//!
//! Reference: D. Berscheid, T. Kröger, "Jerk-limited Real-time Trajectory Generation with
//! Arbitrary Target States", RSS 2021, sec. IV-B (step 1, profile types) .
use crate::check::{accept, end_position, pos, time_scale, tol};
use crate::poly::poly_roots;
use crate::profile::Phases;
use crate::roots::{polish, quadratic};
use crate::segment::{change, fastest};
use crate::state::{Limits, State};
use fpu_real::Real;

/// At most this many valid profiles are kept.
pub const CAP: usize = 8;

/// The valid extremal profiles of one axis, sorted by duration, near-equal ones merged.
#[derive(Clone, Copy, Debug)]
pub struct Extremals<T> {
    /// The profiles' seven phases (the first `count`).
    pub list: [Phases<T>; CAP],
    /// Their durations (s).
    pub durations: [T; CAP],
    /// How many there are.
    pub count: usize,
}

impl<T: Real> Extremals<T> {
    /// Adds `p` (if valid and new); whether it was valid.
    fn push(&mut self, p: Option<Phases<T>>) -> bool {
        let Some(p) = p else { return false };
        let d = p.duration();
        let close = tol::<T>() * (T::one() + d);
        if self.durations.iter().take(self.count).any(|&q| (q - d).abs() <= close) {
            return true;
        }
        if self.count < CAP {
            let mut i = self.count;
            while i > 0 && self.durations[i - 1] > d {
                self.list[i] = self.list[i - 1];
                self.durations[i] = self.durations[i - 1];
                i -= 1;
            }
            self.list[i] = p;
            self.durations[i] = d;
            self.count += 1;
        }
        true
    }

    /// The profile whose duration is within `close` of `t` (s), if any.
    pub fn of_duration(&self, t: T, close: T) -> Option<Phases<T>> {
        let mut found = self.list.iter().zip(self.durations.iter()).take(self.count);
        found.find(|(_, &d)| (d - t).abs() <= close).map(|(p, _)| *p)
    }
}

/// All valid profiles of the time-optimal family from `start` to `target`.
pub fn extremals<T: Real>(start: &State<T>, target: &State<T>, lim: &Limits<T>) -> Extremals<T> {
    let z = T::zero();
    let mut out = Extremals { list: [Phases::default(); CAP], durations: [z; CAP], count: 0 };
    let t_tol = tol::<T>() * time_scale(lim);
    if (start.p - target.p).abs() <= T::EPS * (T::one() + start.p.abs())
        && (start.v - target.v).abs() <= T::EPS * lim.v_max
        && (start.a - target.a).abs() <= T::EPS * lim.a_max
    {
        out.push(accept(start, target, &[z; 7], &[z; 7], lim));
    }
    // A target at rest has no blocked interval and a single valid profile (the reference's
    // observation): the search stops at the first, in the direction of the displacement
    // that is left once the start's velocity and acceleration are brought to rest (where a
    // fast start overshoots, the profile begins by braking).
    let rest = target.v == T::zero() && target.a == T::zero();
    let p_rest = match fastest(start.v, start.a, z, z, lim, t_tol) {
        Some((sg, d)) => {
            let j = sg * lim.j_max;
            start.after(j, d[0]).after(z, d[1]).after(-j, d[2]).p
        }
        None => start.p,
    };
    let dirs = if rest && target.p < p_rest { [-1i8, 1] } else { [1i8, -1] };
    for dir in dirs {
        let s = if dir > 0 { T::one() } else { -T::one() };
        let (st, tg) = if dir > 0 { (*start, *target) } else { (start.neg(), target.neg()) };
        let (j, am, vm) = (lim.j_max, lim.a_max, lim.v_max);
        let jerk = [s * j, T::zero(), -s * j, T::zero(), -s * j, T::zero(), s * j];
        // Built in the mirrored frame, checked in the real one.
        let mut try_dur = |d: [T; 7]| out.push(accept(start, target, &jerk, &d, lim));
        let mut found = false;
        let base = [j, T::zero(), -j, T::zero(), -j, T::zero(), j];
        let residual = |d: &[T; 7]| end_position(&st, &base, d) - tg.p;
        let (a0, af, dv) = (st.a, tg.a, tg.v - st.v);
        let two = T::c(2.0);
        // Velocity plateau.
        if let (Some(ra), Some(rb)) = (
            change(st.v, a0, vm, T::zero(), T::one(), lim, t_tol),
            change(vm, T::zero(), tg.v, af, -T::one(), lim, t_tol),
        ) {
            let mut d = [ra[0], ra[1], ra[2], T::zero(), rb[0], rb[1], rb[2]];
            d[3] = -residual(&d) / vm;
            found |= try_dur(d);
        }
        if rest && found {
            return out;
        }
        // A single jerk phase.
        found |= try_dur([
            (af - a0) / j,
            T::zero(),
            T::zero(),
            T::zero(),
            T::zero(),
            T::zero(),
            T::zero(),
        ]);
        // Acc0 and acc1: the parameter is t2; the residual is quadratic in it. The families
        // go from the cheapest solve to the dearest, as a target at rest stops at the first.
        let shift = (dv - (af * af - a0 * a0) / (two * j)) / am;
        let both = |t2: T| {
            [(am - a0) / j, t2, two * am / j, T::zero(), T::zero(), t2 - shift, (af + am) / j]
        };
        let (x0, h) = (pos(shift), am / j);
        let (r0, r1, r2) =
            (residual(&both(x0)), residual(&both(x0 + h)), residual(&both(x0 + two * h)));
        let c2 = (r2 - two * r1 + r0) / two;
        let (us, n) = quadratic(r0, r1 - r0 - c2, c2);
        for &u in us.iter().take(n) {
            let x = polish(|x| residual(&both(x)), x0 + u * h, h);
            found |= try_dur(both(x));
        }
        if rest && found {
            return out;
        }
        // Acc0: a_p = a_max, the parameter is a_t. Its hold is t2 = shift - (a_max^2 - a_t^2)
        // / (j a_max) <= shift, so it needs shift >= 0 (within the tolerance); acc1's hold
        // t6 <= -shift needs shift <= 0: at most one of the two unless shift is near zero.
        let mut xs = [T::zero(); 8];
        if shift >= -two * t_tol {
            let acc0 = |at: T| {
                let ramps = (am * am - a0 * a0) + (am * am - at * at) + (af * af - at * at);
                let t2 = (dv - ramps / (two * j)) / am;
                [(am - a0) / j, t2, (am - at) / j, T::zero(), T::zero(), T::zero(), (af - at) / j]
            };
            let n = poly_roots(|at| residual(&acc0(at)), -am, af.min(am), 4, &mut xs);
            for &x in xs.iter().take(n) {
                found |= try_dur(acc0(x));
            }
            if rest && found {
                return out;
            }
        }
        // Acc1: a_t = -a_max, the parameter is a_p.
        if shift <= two * t_tol {
            let acc1 = |ap: T| {
                let ramps = (ap * ap - a0 * a0) + (ap * ap - am * am) + (af * af - am * am);
                let t6 = (ramps / (two * j) - dv) / am;
                [(ap - a0) / j, T::zero(), (ap + am) / j, T::zero(), T::zero(), t6, (af + am) / j]
            };
            let n = poly_roots(|ap| residual(&acc1(ap)), a0.max(-am), am, 4, &mut xs);
            for &x in xs.iter().take(n) {
                found |= try_dur(acc1(x));
            }
            if rest && found {
                return out;
            }
        }
        // None: the parameter is D = a_p - a_t, with a_p^2 - a_t^2 = c.
        let c = (two * j * dv + a0 * a0 - af * af) / two;
        let none = |dd: T| {
            let (ap, at) = ((dd + c / dd) / two, (c / dd - dd) / two);
            [(ap - a0) / j, T::zero(), dd / j, T::zero(), T::zero(), T::zero(), (af - at) / j]
        };
        let lo = (c.abs() / (two * am)).max(am * T::c(1e-9));
        let cube = |dd: T| dd * dd * dd * residual(&none(dd));
        let n = poly_roots(cube, lo, two * am, 6, &mut xs);
        for &x in xs.iter().take(n) {
            found |= try_dur(none(x));
        }
        if rest && found {
            return out;
        }
    }
    out
}
