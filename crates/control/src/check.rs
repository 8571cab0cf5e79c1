//! The stability criterion at setup: every joint-space, null-space and task loop of a
//! configuration keeps, at its fastest mode at the start posture, at least
//! [`accepted_margin`] of phase margin behind the loop's timing ([`crate::margin`]).
//!
//! In: a [`Config`], the model, the start posture `q0` (N, rad), the [`LoopTiming`]. Out:
//! [`Margins`] (each loop's fastest mode and margin), or a [`MarginError`] naming the first
//! loop outside, its joint and the numbers. Run once at setup, never per tick.
//!
//! | loop | mode `mu` | `(k_p, k_d)` |
//! |---|---|---|
//! | joint, controllers 1, 2 | `lambda_max(M^-1 K_qd)` | `(max_i K_qp_i / K_qd_i, 1)` |
//! | safe torque | `lambda_max(M^-1 K_safe)` | `(0, 1)` |
//! | null space, controllers 5-7 | `max_i D_n,i` times [`modes::null`] | `(alpha max K_w, max K_qd)` |
//! | null space, controllers 4, 8 (through `M`) | 1 | `(alpha max K_w, max K_qd)` |
//! | null space, controller 3 (through `M`) | 1 | `(0, K_N)` |
//! | task, controllers 4-8 and 3 (through `M`) | 1 | `(K_p, K_d)`, `(K_o, K_w_o)` |
//!
//! The velocity-level task gains of controllers 1, 2 act through their joint loop, which is
//! checked; with the model, the task loops of 3-8 are decoupled (`mu = 1`). Where `M(q0)`
//! is not positive definite the three loops whose modes need it are not checked: that model
//! is the controllers' own mass check's to refuse, at their first tick
//! ([`crate::config::MassCheck`]).
use crate::config::Config;
use crate::margin::{accepted_margin, phase_margin, LoopTiming};
use crate::modes::{self, Mode};
use core::fmt;
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::{Data, Dynamics};

/// The loops of the table, in its order.
pub const LOOPS: [&str; 9] = [
    "joint loop (controllers 1, 2)",
    "safe torque",
    "null space (controllers 5-7)",
    "null space (controllers 4, 8)",
    "null space (controller 3)",
    "task position (controllers 4-8)",
    "task orientation (controllers 4-8)",
    "task position (controller 3)",
    "task orientation (controller 3)",
];

/// One loop's fastest mode and its margin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopMargin<T> {
    /// Its name, from [`LOOPS`].
    pub name: &'static str,
    /// The fastest mode.
    pub mu: T,
    /// The joint that moves most in it.
    pub joint: usize,
    /// Its phase margin (rad).
    pub margin: T,
}

/// The loops of a configuration that has passed ([`LOOPS`] order; `None`: a loop with zero
/// gains, or not checked for an `M(q0)` that is not positive definite).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Margins<T> {
    /// One per loop.
    pub loops: [Option<LoopMargin<T>>; 9],
}

impl<T: Real> Margins<T> {
    /// The loop with the least margin.
    pub fn least(&self) -> Option<LoopMargin<T>> {
        self.loops.iter().flatten().copied().reduce(|a, b| if b.margin < a.margin { b } else { a })
    }
}

/// Why setup refused a configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MarginError<T> {
    /// The timing is not positive and finite.
    Unusable,
    /// A loop's fastest mode keeps less than the accepted margin (negative: unstable).
    Loop {
        /// The loop and its numbers.
        at: LoopMargin<T>,
        /// The accepted margin (rad).
        accepted: T,
    },
}

impl<T: Real + fmt::Display> fmt::Display for MarginError<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let deg = |x: T| x.f64() * 180.0 / core::f64::consts::PI;
        match self {
            Self::Unusable => {
                write!(f, "no stability check: the loop timing is not positive and finite")
            }
            Self::Loop { at, accepted } => write!(
                f,
                "{} is outside the stability margin: its fastest mode (mu = {:.4}, mostly joint {}) keeps {:.1} deg of phase margin, {:.0} deg are required",
                at.name,
                at.mu,
                at.joint + 1,
                deg(at.margin),
                deg(*accepted)
            ),
        }
    }
}

/// The largest finite entry of `v` (zero if none is positive).
fn largest<T: Real, const N: usize>(v: &SVector<T, N>) -> T {
    v.iter().fold(T::zero(), |m, &x| if x.finite() && x > m { x } else { m })
}

/// The ratio `K_qp / K_qd` the joint loop is checked with: the largest over the joints.
fn ratio<T: Real, const N: usize>(kqp: &SVector<T, N>, kqd: &SVector<T, N>) -> T {
    let mut r = T::zero();
    for i in 0..N {
        if kqd[i] > T::zero() && kqp[i] / kqd[i] > r {
            r = kqp[i] / kqd[i];
        }
    }
    r
}

/// Checks every loop of `cfg` (module docs).
pub fn check<T: Real, const N: usize>(
    cfg: &Config<T, N>,
    model: &impl Dynamics<T, N>,
    q0: &SVector<T, N>,
    timing: &LoopTiming<T>,
) -> Result<Margins<T>, MarginError<T>> {
    if !timing.is_valid() {
        return Err(MarginError::Unusable);
    }
    let mut data = Data::new();
    model.compute_all(&mut data, q0, &SVector::zeros());
    let M = data.M;
    let Jp = model.jacobian(&mut data, q0).fixed_rows::<3>(0).into_owned();
    let unit = Some(Mode { mu: T::one(), joint: 0 });
    let (j, n) = (&cfg.joint, &cfg.null);
    let null_inertia = largest(&n.inertia);
    let (alpha, kqd) = (n.alpha * largest(&n.kw), largest(&n.kqd));
    // `None` where `M` (or `J J^T`) is not positive definite: not checked (module docs).
    let null = modes::null(&M, &Jp).map(|m| Mode { mu: m.mu * null_inertia, ..m });
    let loops: [(Option<Mode<T>>, T, T); 9] = [
        (modes::joint(&M, &j.kqd), ratio(&j.kqp, &j.kqd), T::one()),
        (modes::joint(&M, &j.ksafe), T::zero(), T::one()),
        (null, alpha, kqd),
        (unit, alpha, kqd),
        (unit, T::zero(), n.kn),
        (unit, cfg.acc.kp, cfg.acc.kd),
        (unit, cfg.acc.ko, cfg.acc.kwo),
        (unit, cfg.hhs.kp, cfg.hhs.kd),
        (unit, cfg.hhs.ko, cfg.hhs.kwo),
    ];
    let accepted = accepted_margin::<T>();
    let mut out = Margins { loops: [None; 9] };
    for (k, (mode, kp, kd)) in loops.iter().enumerate() {
        let Some(mode) = mode else { continue };
        let Some(margin) = phase_margin(mode.mu, *kp, *kd, timing) else { continue };
        let at = LoopMargin { name: LOOPS[k], mu: mode.mu, joint: mode.joint, margin };
        if !(margin >= accepted) {
            return Err(MarginError::Loop { at, accepted });
        }
        out.loops[k] = Some(at);
    }
    Ok(out)
}
