//! The brake: at most two phases that bring a start state outside the limits back inside.
//!
//! Input: the start `(v0, a0)` of one axis and its limits; output: jerks and durations of two
//! phases (jerk `-s j_max`, then jerk 0 at the acceleration reached), both zero when the
//! start is inside. A start needs a brake when `|a0| > a_max`, when `|v0| > v_max`, or when
//! `a0` would carry the velocity past the limit before a maximal jerk could take the
//! acceleration back to zero (`v0 + a0 |a0| / (2 j_max)` outside `[-v_max, v_max]`). The brake
//! applies the maximal jerk against the excess until the acceleration is back at the limit
//! or the velocity back inside, holding the acceleration limit in between if need be; the
//! time-optimal profile then starts from the braked state. This is not part of the
//! time-optimal problem (a start outside the limits has no feasible profile) but the
//! behaviour the reference defines, so durations agree with it.
//!
//! Reference: D. Berscheid, T. Kröger, RSS 2021, sec. V-A ("brake pre-trajectory").
use crate::state::Limits;
use fpu_real::Real;

/// A brake: jerks and durations of its two phases.
#[derive(Clone, Copy, Debug, Default)]
pub struct Brake<T> {
    /// Jerks of the two phases.
    pub jerk: [T; 2],
    /// Durations of the two phases (s).
    pub dur: [T; 2],
}

/// The brake of a start `(v0, a0)` under `lim` (zero durations when none is needed).
pub fn brake<T: Real>(v0: T, a0: T, lim: &Limits<T>) -> Brake<T> {
    let (vm, am, j) = (lim.v_max, lim.a_max, lim.j_max);
    let two = T::c(2.0);
    let drift = |v: T, a: T, sign: T| v + sign * a * a / (two * j);
    let mirrored = |b: Brake<T>| Brake { jerk: [-b.jerk[0], -b.jerk[1]], dur: b.dur };
    if a0 > am {
        acceleration(v0, a0, lim)
    } else if a0 < -am {
        mirrored(acceleration(-v0, -a0, lim))
    } else if (v0 > vm && drift(v0, a0, -T::one()) > -vm)
        || (a0 > T::zero() && drift(v0, a0, T::one()) > vm)
    {
        velocity(v0, a0, lim)
    } else if (v0 < -vm && drift(v0, a0, T::one()) < vm)
        || (a0 < T::zero() && drift(v0, a0, -T::one()) < -vm)
    {
        mirrored(velocity(-v0, -a0, lim))
    } else {
        Brake::default()
    }
}

/// Velocity after `t` seconds from `(v, a)` under jerk `j`.
fn v_at<T: Real>(v: T, a: T, j: T, t: T) -> T {
    v + t * (a + j * t / T::c(2.0))
}

/// `a0 > a_max`: jerk `-j_max` down to `a_max` (or into a velocity brake when the velocity
/// would pass `v_max` meanwhile), then hold `a_max` while the velocity is below `-v_max`.
fn acceleration<T: Real>(v0: T, a0: T, lim: &Limits<T>) -> Brake<T> {
    let (vm, am, j) = (lim.v_max, lim.a_max, lim.j_max);
    let eps = T::EPS * T::c(100.0);
    let to_am = (a0 - am) / j;
    if v_at(v0, a0, -j, a0 / j) > vm {
        return velocity(v0, a0, lim);
    }
    let v_am = v_at(v0, a0, -j, to_am);
    let mut hold = T::zero();
    if v_am < -vm {
        let to_vmin = -(v_am + vm) / am;
        let to_vmax = -am / (T::c(2.0) * j) - (v_am - vm) / am;
        hold = to_vmin.min(to_vmax - eps).max(T::zero());
    }
    Brake { jerk: [-j, T::zero()], dur: [to_am + eps, hold] }
}

/// The velocity passes or will pass `v_max`: jerk `-j_max` until the velocity is back at
/// the limit, through a hold at `-a_max` when the acceleration gets there first.
fn velocity<T: Real>(v0: T, a0: T, lim: &Limits<T>) -> Brake<T> {
    let (vm, am, j) = (lim.v_max, lim.a_max, lim.j_max);
    let (z, two) = (T::zero(), T::c(2.0));
    let eps = T::EPS * T::c(100.0);
    let to_amin = (a0 + am) / j;
    let to_vmax = a0 / j + (a0 * a0 + two * j * (v0 - vm)).max(z).root() / j;
    let to_vmin = a0 / j + (a0 * a0 / two + j * (v0 + vm)).max(z).root() / j;
    let first = to_vmax.min(to_vmin);
    if to_amin < first {
        let v_amin = v_at(v0, a0, -j, to_amin);
        let with_vmax = (v_amin - vm) / am;
        let with_vmin = -am / (two * j) + (v_amin + vm) / am;
        let hold = with_vmax.min(with_vmin).max(z);
        Brake { jerk: [-j, z], dur: [(to_amin - eps).max(z), hold] }
    } else {
        Brake { jerk: [-j, z], dur: [(first - eps).max(z), z] }
    }
}
