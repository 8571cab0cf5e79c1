//! Profiles of a given duration with jerk `+j, 0, -j, 0, +j, 0, -j` ("UDUD") for step 2.
//!
//! Input: start and target state (after the brake, in the frame where the first jerk is
//! positive), the limits, the duration `T` (s) and the middle extreme `x` of the
//! acceleration (the free parameter). The acceleration rises to `e1`, falls to `x`, rises to
//! `e3` and falls to the target's `a_f`, with ramp durations `|difference| / j`:
//! - none held: the duration and the velocity equation give `e1 + e3 = (j T + a0 + af)/2 + x`
//!   and `e1^2 + e3^2 = j dv + (a0^2 + af^2)/2 + x^2`, so `e1, e3` are the roots of a
//!   quadratic (`branch` picks which is `e1`);
//! - `e1` (or `e3`) held at `a_max`: the duration fixes the hold, the velocity equation is
//!   then `e^2 - 2 a_max e + j K = 0` for the other extreme, `K` the same in both cases.
//!
//! The caller finds the roots of the position residual over `x`. These are the profiles of
//! a target velocity reached later than the fastest way by swinging the acceleration once
//! more (e.g. two decelerations separated by an acceleration), which a velocity plateau
//! cannot stretch to.
//!
//! Reference: D. Berscheid, T. Kröger, RSS 2021, sec. IV-C (step 2, UDUD profiles).
use crate::state::{Limits, State};
use fpu_real::Real;

/// Which extreme is held at the acceleration limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Held {
    /// None.
    None,
    /// The first (`e1 = a_max`, phase 2).
    First,
    /// The third (`e3 = a_max`, phase 6).
    Third,
}

/// The jerk pattern of the family (positive first).
pub fn jerks<T: Real>(j: T) -> [T; 7] {
    [j, T::zero(), -j, T::zero(), j, T::zero(), -j]
}

/// Durations of the UDUD profile with middle extreme `x` lasting `total`, if real.
pub fn durations<T: Real>(
    st: &State<T>,
    tg: &State<T>,
    lim: &Limits<T>,
    total: T,
    x: T,
    held: Held,
    branch: T,
) -> Option<[T; 7]> {
    let (j, am, a0, af, dv) = (lim.j_max, lim.a_max, st.a, tg.a, tg.v - st.v);
    let (z, two) = (T::zero(), T::c(2.0));
    let (e1, h1, e3, h3) = match held {
        Held::None => {
            let s = (j * total + a0 + af) / two + x;
            let q = j * dv + (a0 * a0 + af * af) / two + x * x;
            let disc = two * q - s * s;
            if !(disc >= z) {
                return None;
            }
            let r = branch * disc.root();
            ((s + r) / two, z, (s - r) / two, z)
        }
        Held::First | Held::Third => {
            let k = (two * am * am - a0 * a0 - two * x * x - af * af) / (two * j)
                + am * (total - (two * am - a0 - two * x - af) / j)
                - dv;
            let disc = am * am - j * k;
            if !(disc >= z) {
                return None;
            }
            let e = am + branch * disc.root();
            let hold = total - (two * am - a0 - two * x + two * e - af) / j;
            if held == Held::First {
                (am, hold, e, z)
            } else {
                (e, z, am, hold)
            }
        }
    };
    Some([(e1 - a0) / j, h1, (e1 - x) / j, z, (e3 - x) / j, h3, (e3 - af) / j])
}
