//! The model-dependent numbers of a [`crate::Config`], derived from the arm at its start posture and
//! the loop's timing by one rule: as designed, unless the fastest mode of the loop would keep
//! less than [`required_margin`] of phase margin ([`crate::margin`]), then scaled down to
//! exactly that margin.
//!
//! In: the model (`M(q_rest)`, the end-effector Jacobian's position rows `J_p`), `q_rest`
//! (N, rad) and the [`LoopTiming`]. Out: [`Derivation`], the joint and null-space gains with
//! the mode, the factor and the margin of each loop.
//!
//! - **Joint gains** (controllers 1, 2, the safe torque): `D = diag(m_i)`,
//!   `m_i = M_ii(q_rest)` floored at `1e-3 max_j M_jj`; `K_qp = JOINT_KP D`,
//!   `K_qd = JOINT_KD D`, `K_safe = SAFE_KD D` (a critically damped 10 rad/s loop on each
//!   joint's own inertia). The coupling through `M^-1 D` makes the fastest mode
//!   `mu_J = lambda_max(M^-1 D)` times faster; `D` is scaled by the largest factor in
//!   `(0, 1]` whose modes `s mu_J (JOINT_KD s + JOINT_KP) / s^2` and
//!   `s mu_J SAFE_KD / s` keep the margin, and that brings `s mu_J` to at most
//!   [`JOINT_COUPLING_MAX`]: the joint loop carries the velocity-level task and null-space
//!   loops of controllers 1 and 2, whose phase the single-loop margin leaves out, and with
//!   the margin alone controller 2 diverged on the Panda (`s mu_J = 5.1`, 30 deg) where the
//!   bound (4, 41 deg there) holds.
//! - **The servo's soft joint limits**: `K_lim = w_l^2 D`, `D_lim = 2 w_l D` with
//!   `w_l = 2 pi` [`SOFT_LIMIT_HZ`], a PD loop on the same modes `mu_J`; `D` is scaled by
//!   the largest factor in `(0, 1]` whose mode `s mu_J (2 w_l s + w_l^2) / s^2` keeps the
//!   margin (inside the zone the limit is the loop that acts).
//! - **The velocity reference's null-space rate** `alpha_v` of controllers 1 and 2 (1/s):
//!   their `qd_r` feeds the posture back at `alpha` in the null space, and that rate adds
//!   to the joint loop's own crossover ([`crate::margin`]'s reference loop). `alpha_v` is
//!   [`ALPHA`] times the largest factor that keeps the margin on the joint loop's fastest
//!   mode (`s mu_J`, with controller 1's `K_qp`, which makes it the slower of the two).
//!   The task gains' rates (`K_p`, `K_o / 2` on `e_o`, half the rotation vector) are SPEC's
//!   and stay; the coupling bound below is what keeps their share of the loop.
//! - **Null-space torque inertias** `D_n` of controllers 5, 6 and 7: [`crate::null_inertia`],
//!   each the stiffest posture control its loop's margin allows, with controller 6's also
//!   holding the null space against gravity.
//!
//! Where no factor holds the margin (a timing with too little bandwidth for any gain), the
//! smallest tried (`2^-64`) is used and [`crate::check()`] refuses the configuration.
use crate::config::{
    JointGains, ALPHA, JOINT_COUPLING_MAX, JOINT_KD, JOINT_KP, NULL_KD, SAFE_KD, SOFT_LIMIT_HZ,
};
use crate::margin::{
    largest_reference_rate, largest_scale, phase_margin, reference_margin, required_margin,
    LoopTiming,
};
use crate::modes;
use crate::null_inertia::{self, Fit};
use crate::sag::Sag;
use fpu_real::Real;
use nalgebra::{SMatrix, SVector};
use rbd_dynamics::{Data, Dynamics};

/// The factor used where none holds the margin: `2^-64`, the smallest tried.
const TINY: f64 = 5.421_010_862_427_522e-20;

/// One loop of the derivation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopFit<T> {
    /// The fastest mode `mu` with the loop as designed (see the module docs for its units).
    pub mu: T,
    /// The factor applied (1: as designed); `None`: no factor holds the margin.
    pub scale: Option<T>,
    /// The phase margin of the fastest mode after scaling (rad); `None`: no loop.
    pub margin: Option<T>,
}

/// The derived gains and how they were obtained.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Derivation<T: Real, const N: usize> {
    /// `K_qp`, `K_qd`, `K_safe`, the soft limits' `K_lim`, `D_lim`.
    pub joint: JointGains<T, N>,
    /// The joint loop (`mu_J`, the factor on `D`).
    pub joint_fit: LoopFit<T>,
    /// The soft limits' loop (`mu_J`, the factor on `D`).
    pub limit_fit: LoopFit<T>,
    /// `alpha_v`, the null-space rate of controllers 1 and 2's velocity reference (1/s).
    pub velocity_alpha: T,
    /// Its loop (the joint loop's fastest mode `s mu_J`, the factor on [`ALPHA`]).
    pub velocity_fit: LoopFit<T>,
    /// `d` of controller 5's `D_n = d I` (kg m^2).
    pub kinematic_inertia: T,
    /// Controller 5's null-space loop (`mu_5 max_i M_ii`, the factor on `max_i M_ii` that
    /// gives `d`).
    pub kinematic_fit: LoopFit<T>,
    /// `D_n` of controller 7 (kg m^2, per joint).
    pub decoupled_inertia: SVector<T, N>,
    /// Its null-space loop (the mode before scaling, the factor).
    pub decoupled_fit: LoopFit<T>,
    /// `D_n` of controller 6 (kg m^2, per joint).
    pub osc_inertia: SVector<T, N>,
    /// Its null-space loop.
    pub osc_fit: LoopFit<T>,
    /// Its null space's static sag under gravity with that `D_n` ([`crate::sag`]).
    pub osc_sag: Sag<T>,
}

/// The floored inertia diagonal `D` from `M` (1 everywhere if `M` has no positive finite
/// diagonal entry).
pub(crate) fn inertia_diagonal<T: Real, const N: usize>(M: &SMatrix<T, N, N>) -> SVector<T, N> {
    let mut max = T::zero();
    for i in 0..N {
        if M[(i, i)].finite() && M[(i, i)] > max {
            max = M[(i, i)];
        }
    }
    let floor = if max > T::zero() { max * T::c(1e-3) } else { T::one() };
    SVector::<T, N>::from_fn(|i, _| {
        let d = M[(i, i)];
        if d.finite() && d > floor {
            d
        } else {
            floor
        }
    })
}

/// The smaller of two optional factors (`None` wins: no factor holds).
fn min_scale<T: Real>(a: Option<T>, b: Option<T>) -> Option<T> {
    Some(a?.min(b?))
}

/// Derives the joint and null-space gains (module docs).
pub fn derive<T: Real, const N: usize>(
    model: &impl Dynamics<T, N>,
    q_rest: &SVector<T, N>,
    timing: &LoopTiming<T>,
) -> Derivation<T, N> {
    let required = required_margin::<T>();
    let mut data = Data::new();
    model.compute_all(&mut data, q_rest, &SVector::zeros());
    let M = data.M;
    let Jp = model.jacobian(&mut data, q_rest).fixed_rows::<3>(0).into_owned();

    let d = inertia_diagonal(&M);
    let (kp, kd, ks) = (T::c(JOINT_KP), T::c(JOINT_KD), T::c(SAFE_KD));
    let mu_j = modes::joint(&M, &d).map_or(T::zero(), |m| m.mu);
    let coupling =
        if mu_j > T::c(JOINT_COUPLING_MAX) { T::c(JOINT_COUPLING_MAX) / mu_j } else { T::one() };
    let scale_j = min_scale(
        largest_scale(mu_j, kp, kd, timing, required),
        largest_scale(mu_j, T::zero(), ks, timing, required),
    )
    .map(|s| s.min(coupling));
    let s = scale_j.unwrap_or(T::c(TINY));
    let joint_fit =
        LoopFit { mu: mu_j, scale: scale_j, margin: phase_margin(s * mu_j, kp, kd, timing) };
    let m = d * s;

    let wl = T::two_pi() * T::c(SOFT_LIMIT_HZ);
    let (kl, dl) = (wl * wl, wl + wl);
    let scale_l = largest_scale(mu_j, kl, dl, timing, required);
    let sl = scale_l.unwrap_or(T::c(TINY));
    let limit_fit =
        LoopFit { mu: mu_j, scale: scale_l, margin: phase_margin(sl * mu_j, kl, dl, timing) };
    let ml = d * sl;

    let alpha = T::c(ALPHA);
    let scale_v = largest_reference_rate(s * mu_j, kp, kd, alpha, timing, required);
    let alpha_v = alpha * scale_v.unwrap_or(T::c(TINY));
    let velocity_fit = LoopFit {
        mu: s * mu_j,
        scale: scale_v,
        margin: reference_margin(s * mu_j, kp, kd, alpha_v, timing),
    };

    let kn = T::c(NULL_KD);
    let null_fit = |mu: T| {
        let scale = largest_scale(mu, alpha, kn, timing, required);
        let s = scale.unwrap_or(T::c(TINY));
        (s, LoopFit { mu, scale, margin: phase_margin(s * mu, alpha, kn, timing) })
    };
    let fit: Fit<'_, T> = &null_fit;
    let (d5, kinematic_fit) = null_inertia::kinematic(&M, &Jp, &d, fit);
    let (d7, decoupled_fit) = null_inertia::decoupled(&M, &Jp, &d, d5, fit);
    let (d6, osc_fit, osc_sag) =
        null_inertia::gravity_held(model, q_rest, &M, &Jp, &d7, alpha, fit);

    Derivation {
        joint: JointGains {
            kqp: m * kp,
            kqd: m * kd,
            ksafe: m * ks,
            klimit: ml * kl,
            dlimit: ml * dl,
        },
        joint_fit,
        limit_fit,
        velocity_alpha: alpha_v,
        velocity_fit,
        kinematic_inertia: d5,
        kinematic_fit,
        decoupled_inertia: d7,
        decoupled_fit,
        osc_inertia: d6,
        osc_fit,
        osc_sag,
    }
}
