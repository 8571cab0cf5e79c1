//! A profile of one axis: up to nine phases of constant jerk, sampled at any time.
//!
//! Phases 0-1 are the brake ([`crate::brake`]) that brings a start state outside the limits
//! back inside; phases 2-8 are the seven phases of the third-order profile (jerk `+j, 0, -j,
//! 0, -j, 0, +j` or its mirror for the time-optimal one, any signs for a synchronised one).
//! The state at each phase start is stored, so a sample is a scan over at most nine end
//! times and one cubic: a few dozen flops. At and after the end the sample is the target
//! state exactly (zero jerk); before the start it is the start state.
//!
//! Reference: D. Berscheid, T. Kröger, "Jerk-limited Real-time Trajectory Generation with
//! Arbitrary Target States", RSS 2021, sec. III (the seven-phase profile).
use crate::state::{Sample, State};
use fpu_real::Real;

/// Number of phases: two of brake and seven of the profile proper.
pub const PHASES: usize = 9;

/// A candidate of the seven phases proper (no brake): jerks and durations (s), small enough
/// to be kept by value while planning, where a whole [`Profile`] would be copied.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Phases<T> {
    /// The jerk of each phase.
    pub jerk: [T; 7],
    /// The (non-negative) duration of each phase (s).
    pub dur: [T; 7],
}

impl<T: Real> Phases<T> {
    /// The total duration (s).
    pub fn duration(&self) -> T {
        self.dur.iter().fold(T::zero(), |s, d| s + *d)
    }
}

/// A jerk-limited profile of one axis from a start state to a target state.
#[derive(Clone, Copy, Debug)]
pub struct Profile<T> {
    /// The state at the start of each phase.
    knots: [State<T>; PHASES],
    /// The jerk of each phase.
    jerk: [T; PHASES],
    /// The end time of each phase, from the profile's start (non-decreasing).
    ends: [T; PHASES],
    /// The target, returned exactly from the end on.
    target: State<T>,
}

impl<T: Real> Profile<T> {
    /// Holding `state` (zero velocity and acceleration assumed by the caller) forever.
    pub fn hold(state: State<T>) -> Self {
        let z = T::zero();
        Self { knots: [state; PHASES], jerk: [z; PHASES], ends: [z; PHASES], target: state }
    }

    /// The profile from `start` with the given jerks and (non-negative) durations; it ends
    /// at `target`, which the caller has checked the integration reaches.
    pub fn new(start: State<T>, jerk: [T; PHASES], dur: [T; PHASES], target: State<T>) -> Self {
        let mut knots = [start; PHASES];
        let mut ends = [T::zero(); PHASES];
        let mut s = start;
        let mut t = T::zero();
        for k in 0..PHASES {
            knots[k] = s;
            s = s.after(jerk[k], dur[k]);
            t += dur[k];
            ends[k] = t;
        }
        Self { knots, jerk, ends, target }
    }

    /// The total duration (s).
    pub fn duration(&self) -> T {
        self.ends[PHASES - 1]
    }

    /// The target state this profile ends at.
    pub fn target(&self) -> State<T> {
        self.target
    }

    /// The jerks of the phases.
    pub fn jerks(&self) -> [T; PHASES] {
        self.jerk
    }

    /// The durations of the phases.
    pub fn durations(&self) -> [T; PHASES] {
        let mut d = self.ends;
        for k in (1..PHASES).rev() {
            d[k] = self.ends[k] - self.ends[k - 1];
        }
        d
    }

    /// Position, velocity, acceleration and jerk `t` seconds after the start (`t` NaN counts
    /// as the start).
    pub fn sample(&self, t: T) -> Sample<T> {
        if !(t > T::zero()) {
            let s = self.knots[0];
            return Sample { p: s.p, v: s.v, a: s.a, j: self.jerk[0] };
        }
        let mut begin = T::zero();
        for k in 0..PHASES {
            if t < self.ends[k] {
                let s = self.knots[k].after(self.jerk[k], t - begin);
                return Sample { p: s.p, v: s.v, a: s.a, j: self.jerk[k] };
            }
            begin = self.ends[k];
        }
        let s = self.target;
        Sample { p: s.p, v: s.v, a: s.a, j: T::zero() }
    }
}
