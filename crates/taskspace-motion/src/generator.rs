//! The N-axis generator: time-optimal per axis, synchronised so all axes arrive together.
//!
//! Inputs: per axis the limits (at setup), the start and target states (each plan, e.g.
//! every tick the target changes); output: one profile per axis, sampled at any time `t`
//! (s, from the plan) for position, velocity, acceleration and jerk. Planning: each axis's
//! brake ([`crate::brake`]), its extremal profiles ([`crate::step1`]) and blocked durations
//! ([`crate::block`]); the common duration is the smallest time at least every axis's
//! minimum that no axis blocks (the maximum of the minima, or the right end of a blocked
//! interval); each axis then takes its own extremal profile of that duration or one of the
//! family of [`crate::step2`]. Memory is fixed: one profile per axis, plus the extremals of
//! one axis at a time on the stack while planning.
//!
//! Reference: D. Berscheid, T. Kröger, "Jerk-limited Real-time Trajectory Generation with
//! Arbitrary Target States", RSS 2021, sec. III (the algorithm: brake, step 1, synchronisation
//! with blocked intervals, step 2).
use crate::block::Blocks;
use crate::check::tol;
use crate::error::MotionError;
use crate::profile::{Phases, Profile};
use crate::state::{Limits, Sample, State};
use crate::step1::extremals;
use crate::step2::with_duration;
use crate::stop::{braked, join, stop};
use fpu_real::Real;

/// What a plan came to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plan<T> {
    /// The duration of the motion (s): the longest axis's.
    pub duration: T,
    /// Whether all axes arrive together (`false` only on the numerical fallback where each
    /// axis takes its own minimum-time profile).
    pub synchronised: bool,
}

/// A jerk-limited motion of `N` axes.
#[derive(Clone, Copy, Debug)]
pub struct Motion<T, const N: usize> {
    limits: [Limits<T>; N],
    profiles: [Profile<T>; N],
    plan: Plan<T>,
}

impl<T: Real, const N: usize> Motion<T, N> {
    /// A generator at rest at zero with the given limits, or which limit is bad.
    pub fn new(limits: [Limits<T>; N]) -> Result<Self, MotionError> {
        for (axis, l) in limits.iter().enumerate() {
            l.check(axis)?;
        }
        let z = T::zero();
        let profiles = [Profile::hold(State::new(z, z, z)); N];
        Ok(Self { limits, profiles, plan: Plan { duration: z, synchronised: true } })
    }

    /// The limits of the axes.
    pub fn limits(&self) -> &[Limits<T>; N] {
        &self.limits
    }

    /// The last plan.
    pub fn last_plan(&self) -> Plan<T> {
        self.plan
    }

    /// The profile of each axis.
    pub fn profiles(&self) -> &[Profile<T>; N] {
        &self.profiles
    }

    /// Plans from `start` to `target`; time 0 of [`Motion::sample`] is `start`.
    ///
    /// Errors: a non-finite start ([`MotionError::State`]) or a target outside the limits
    /// ([`MotionError::Target`]) leaves the previous profiles untouched. A numerical failure
    /// ([`MotionError::NoProfile`]) replaces them with a stop of every axis from `start`
    /// (brake, then zero velocity and acceleration, then hold), which stays inside the
    /// limits; if synchronisation alone fails, each axis takes its own minimum-time profile
    /// and the plan says `synchronised: false`.
    pub fn plan(
        &mut self,
        start: &[State<T>; N],
        target: &[State<T>; N],
    ) -> Result<Plan<T>, MotionError> {
        for axis in 0..N {
            if !start[axis].finite() {
                return Err(MotionError::State { axis });
            }
            self.limits[axis].check_target(&target[axis], axis)?;
        }
        let z = T::zero();
        let mut blocks =
            [Blocks { min: z, intervals: [(z, z); crate::step1::CAP / 2], count: 0 }; N];
        let mut sync = z;
        for axis in 0..N {
            let lim = &self.limits[axis];
            let (b, j, d) = braked(&start[axis], lim);
            let ext = extremals(&b, &target[axis], lim);
            if ext.count == 0 {
                for k in 0..N {
                    self.profiles[k] = stop(&start[k], &self.limits[k]);
                }
                self.plan = Plan { duration: self.duration_of_profiles(), synchronised: false };
                return Err(MotionError::NoProfile { axis });
            }
            blocks[axis] = Blocks::new(ext.durations.get(..ext.count).unwrap_or(&[]), d[0] + d[1]);
            self.profiles[axis] = join(&start[axis], &j, &d, &ext.list[0], &target[axis]);
            sync = sync.max(blocks[axis].min);
        }
        // The profiles hold every axis's minimum until a synchronised set replaces them.
        let mut candidate = Some(sync);
        while let Some(t) = candidate {
            if self.synchronise(start, target, &blocks, t) {
                self.plan = Plan { duration: t, synchronised: true };
                return Ok(self.plan);
            }
            candidate = next_end(&blocks, t);
        }
        self.plan = Plan { duration: self.duration_of_profiles(), synchronised: false };
        Ok(self.plan)
    }

    /// The online use, once per tick: when `target` differs from the current plan's, plans
    /// anew from the sample at `t` (seconds into the current plan), so the motion continues
    /// without a jump in position, velocity or acceleration, and returns `true` (the new
    /// plan's time 0 is now); an unchanged target keeps the plan and returns `false`. Errors
    /// as [`Motion::plan`] (a refused target keeps the current plan).
    pub fn retarget(&mut self, t: T, target: &[State<T>; N]) -> Result<bool, MotionError> {
        if self.profiles.iter().zip(target.iter()).all(|(p, g)| p.target() == *g) {
            return Ok(false);
        }
        let now = self.sample(t).map(|x| State::new(x.p, x.v, x.a));
        self.plan(&now, target)?;
        Ok(true)
    }

    /// Every axis's profile of duration `t` when none blocks it; the profiles are only
    /// replaced when all axes have one.
    fn synchronise(
        &mut self,
        start: &[State<T>; N],
        target: &[State<T>; N],
        blocks: &[Blocks<T>; N],
        t: T,
    ) -> bool {
        let close = tol::<T>() * (T::one() + t);
        if blocks.iter().any(|b| b.blocked(t, close)) {
            return false;
        }
        // Seven phases per stretched axis (small), written into the profiles only when
        // every axis has one.
        let mut chosen: [Option<Phases<T>>; N] = [None; N];
        for axis in 0..N {
            if (self.profiles[axis].duration() - t).abs() <= close {
                continue;
            }
            let lim = &self.limits[axis];
            let (b, _, d) = braked(&start[axis], lim);
            let main = t - d[0] - d[1];
            // `t` at an edge of a blocked interval is one of the axis's own extremal profiles
            // (recomputed, rarely); elsewhere a profile of the stretched families.
            let edge = blocks[axis].edges().any(|e| (e - t).abs() <= close);
            let own = if edge {
                extremals(&b, &target[axis], lim).of_duration(main, close)
            } else {
                None
            };
            match own.or_else(|| with_duration(&b, &target[axis], lim, main)) {
                Some(p) => chosen[axis] = Some(p),
                None => return false,
            }
        }
        for axis in 0..N {
            if let Some(p) = &chosen[axis] {
                let (_, j, d) = braked(&start[axis], &self.limits[axis]);
                self.profiles[axis] = join(&start[axis], &j, &d, p, &target[axis]);
            }
        }
        true
    }

    fn duration_of_profiles(&self) -> T {
        self.profiles.iter().fold(T::zero(), |m, p| m.max(p.duration()))
    }

    /// The state and jerk of every axis `t` seconds into the plan; from the plan's duration
    /// on, every axis's target exactly (zero jerk), so all arrive together to the bit.
    pub fn sample(&self, t: T) -> [Sample<T>; N] {
        let mut out = [Sample::default(); N];
        let end = self.plan.synchronised && t >= self.plan.duration;
        for (o, p) in out.iter_mut().zip(self.profiles.iter()) {
            *o = if end { p.sample(p.duration().max(t)) } else { p.sample(t) };
        }
        out
    }
}

/// The smallest right end of a blocked interval of any axis beyond `t`.
fn next_end<T: Real, const N: usize>(blocks: &[Blocks<T>; N], t: T) -> Option<T> {
    let mut best: Option<T> = None;
    for b in blocks {
        for &(_, r) in b.intervals.iter().take(b.count) {
            if r > t && best.is_none_or(|x| r < x) {
                best = Some(r);
            }
        }
    }
    best
}
