//! The stability criterion at setup: every joint-space, null-space and task loop a
//! controller runs keeps, at its fastest mode at the start posture, at least
//! [`accepted_margin`] of phase margin behind the loop's timing ([`crate::margin`]), and
//! controller 6's null space holds against gravity.
//!
//! In: a [`Config`], the model, the start posture `q0` (N, rad), the [`LoopTiming`] and, for
//! the verdict, the controller. Out: [`Margins`] (each loop's fastest mode and margin, and
//! controller 6's sag), or a [`MarginError`] naming the first loop of that controller outside,
//! its joint and the numbers. Run once at setup, never per tick: [`margins`] measures every
//! loop, [`Margins::verdict`] judges one controller (cheap, so that a node that measured
//! once can switch controllers without measuring again), [`check()`] does both.
//!
//! | loop | controllers | mode `mu` | `(k_p, k_d)` |
//! |---|---|---|---|
//! | joint | 1, 2 | `lambda_max(M^-1 K_qd)` | `(max_i K_qp_i / K_qd_i, 1)`, reference rate `alpha_v max K_w` |
//! | safe torque | all | `lambda_max(M^-1 K_safe)` | `(0, 1)` |
//! | soft limits | all | `lambda_max(M^-1 D_lim)` | `(max_i K_lim_i / D_lim_i, 1)` |
//! | null space | 5 | `d` times [`modes::null_kinematic`] | `(alpha max K_w, max K_qd)` |
//! | null space | 6, 7 | [`modes::null_consistent`] with its `D_n` | `(alpha max K_w, max K_qd)` |
//! | null space (through `M`) | 4, 8 | 1 | `(alpha max K_w, max K_qd)` |
//! | null space (through `M`) | 3 | 1 | `(0, K_N)` |
//! | task (through `M`) | 4-8; 3 | 1 | `(K_p, K_d)`, `(K_o, K_w_o)` |
//!
//! The velocity reference of controllers 1, 2 acts through their joint loop, which is
//! checked with the reference's null-space rate ([`crate::margin::reference_margin`]); with the model, the task loops of 3-8 are decoupled (`mu = 1`). Controller 6's
//! null space must have an equilibrium under gravity near the start posture, and its sag
//! there ([`crate::sag`]) must stop short of every joint limit. Where `M(q0)` is not positive definite the
//! loops whose modes need it are not checked: that model is the controllers' own mass
//! check's to refuse, at their first tick ([`crate::config::MassCheck`]).
use crate::config::Config;
use crate::kind::ControllerKind;
use crate::margin::{accepted_margin, reference_margin, LoopTiming};
use crate::modes::{self, Mode};
use crate::sag::{null_sag, Sag};
use core::fmt;
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::{Data, Dynamics};

/// The loops of the table, in its order.
pub const LOOPS: [&str; 12] = [
    "joint loop (controllers 1, 2)",
    "safe torque",
    "soft joint limits",
    "null space (controller 5)",
    "null space (controller 6)",
    "null space (controller 7)",
    "null space (controllers 4, 8)",
    "null space (controller 3)",
    "task position (controllers 4-8)",
    "task orientation (controllers 4-8)",
    "task position (controller 3)",
    "task orientation (controller 3)",
];

/// Whether loop `k` of [`LOOPS`] runs in controller `kind`.
fn runs_in(k: usize, kind: ControllerKind) -> bool {
    use ControllerKind as K;
    match k {
        0 => matches!(kind, K::C1 | K::C2),
        1 | 2 => true,
        3 => kind == K::C5,
        4 => kind == K::C6,
        5 => kind == K::C7,
        6 => matches!(kind, K::C4 | K::C8),
        7 | 10 | 11 => kind == K::C3,
        _ => matches!(kind, K::C4 | K::C5 | K::C6 | K::C7 | K::C8),
    }
}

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

/// The loops of a configuration ([`LOOPS`] order; `None`: a loop with zero gains, or not
/// checked for an `M(q0)` that is not positive definite) and controller 6's sag.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Margins<T> {
    /// One per loop.
    pub loops: [Option<LoopMargin<T>>; 12],
    /// Controller 6's static null-space sag under gravity.
    pub sag: Sag<T>,
}

impl<T: Real> Margins<T> {
    /// The loop of `kind` with the least margin.
    pub fn least(&self, kind: ControllerKind) -> Option<LoopMargin<T>> {
        let ran = self.loops.iter().enumerate().filter(|(k, _)| runs_in(*k, kind));
        ran.filter_map(|(_, l)| *l).reduce(|a, b| if b.margin < a.margin { b } else { a })
    }

    /// Whether `kind`'s loops keep the accepted margin (and, for controller 6, its null
    /// space the accepted sag); the first loop outside otherwise.
    pub fn verdict(&self, kind: ControllerKind) -> Result<(), MarginError<T>> {
        let accepted = accepted_margin::<T>();
        for (k, l) in self.loops.iter().enumerate() {
            match l {
                Some(at) if runs_in(k, kind) && !(at.margin >= accepted) => {
                    return Err(MarginError::Loop { at: *at, accepted });
                }
                _ => {}
            }
        }
        if kind == ControllerKind::C6 && !self.sag.holds() {
            return Err(MarginError::Sag { sag: self.sag });
        }
        Ok(())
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
    /// Controller 6's null space sags under gravity by more than the accepted sag, or has
    /// no equilibrium near the start posture.
    Sag {
        /// The sag, its joint and the room to that joint's limit.
        sag: Sag<T>,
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
            Self::Sag { sag: Sag { sag: Some(s), joint, room } } => write!(
                f,
                "the null space of controller 6 (gravity compensated only through the task) sags under gravity into the limit of joint {}: by {:.3} rad, {:.3} rad from the start posture",
                joint + 1,
                s,
                room
            ),
            Self::Sag { sag: Sag { sag: None, .. }, .. } => write!(
                f,
                "the null space of controller 6 (gravity compensated only through the task) has no stable equilibrium near the start posture: gravity outweighs its posture spring"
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

/// Measures every loop of `cfg` and controller 6's sag (module docs); `Err` only for a
/// timing that is not usable.
pub fn margins<T: Real, const N: usize>(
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
    let (alpha, kqd) = (n.alpha * largest(&n.kw), largest(&n.kqd));
    // `None` where `M` (or `J J^T`) is not positive definite: not checked (module docs).
    let kinematic =
        modes::null_kinematic(&M, &Jp).map(|m| Mode { mu: m.mu * n.kinematic_inertia, ..m });
    let (z, reference) = (T::zero(), n.alpha_velocity * largest(&n.kw));
    // Each loop's mode, `k_p`, `k_d` and reference rate.
    let loops: [(Option<Mode<T>>, T, T, T); 12] = [
        (modes::joint(&M, &j.kqd), ratio(&j.kqp, &j.kqd), T::one(), reference),
        (modes::joint(&M, &j.ksafe), z, T::one(), z),
        (modes::joint(&M, &j.dlimit), ratio(&j.klimit, &j.dlimit), T::one(), z),
        (kinematic, alpha, kqd, z),
        (modes::null_consistent(&M, &Jp, &n.osc_inertia), alpha, kqd, z),
        (modes::null_consistent(&M, &Jp, &n.inertia), alpha, kqd, z),
        (unit, alpha, kqd, z),
        (unit, z, n.kn, z),
        (unit, cfg.acc.kp, cfg.acc.kd, z),
        (unit, cfg.acc.ko, cfg.acc.kwo, z),
        (unit, cfg.hhs.kp, cfg.hhs.kd, z),
        (unit, cfg.hhs.ko, cfg.hhs.kwo, z),
    ];
    let dq = null_sag(model, q0, &Jp, n.alpha, &n.kw, &n.osc_inertia);
    let sag = Sag::of(&dq, q0, model.model().q_min(), model.model().q_max());
    let mut out = Margins { loops: [None; 12], sag };
    for (((mode, kp, kd, r), name), slot) in loops.iter().zip(LOOPS).zip(out.loops.iter_mut()) {
        let Some(mode) = mode else { continue };
        let Some(margin) = reference_margin(mode.mu, *kp, *kd, *r, timing) else { continue };
        *slot = Some(LoopMargin { name, mu: mode.mu, joint: mode.joint, margin });
    }
    Ok(out)
}

/// Checks the loops of controller `kind` on `cfg` (module docs).
pub fn check<T: Real, const N: usize>(
    cfg: &Config<T, N>,
    model: &impl Dynamics<T, N>,
    q0: &SVector<T, N>,
    timing: &LoopTiming<T>,
    kind: ControllerKind,
) -> Result<Margins<T>, MarginError<T>> {
    let m = margins(cfg, model, q0, timing)?;
    m.verdict(kind)?;
    Ok(m)
}
