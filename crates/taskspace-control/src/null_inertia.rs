//! The null-space torque inertias `D_n` of controllers 5, 6 and 7, derived from the arm at
//! its start posture (`tau_null = D_n xi_2` turns the null-space acceleration into a
//! torque; SPEC sec. 3 leaves the units open).
//!
//! In: `M(q_rest)` (N x N), the position rows `J_p` (3 x N) at `q_rest`, the floored inertia
//! diagonal `D` (N, kg m^2, [`crate::derive()`]), the model and `q_rest` (controller 6's
//! gravity), and `fit`: the factor in `(0, 1]` that brings a loop's fastest mode to the
//! required margin, with its [`LoopFit`]. Out: each `D_n` with its loop.
//!
//! - **Controller 5**, `D_n = d I`: a multiple of `I`, so that the kinematically projected
//!   torque `(I - J+ J) d xi_2` stays passive (`M^-1 P D` has real non-negative eigenvalues
//!   for `D = d I`, not for every diagonal `D`). `d` is the largest value up to `max_i D_i`
//!   whose mode `d mu_5`, `mu_5` of [`modes::null_kinematic`], keeps the margin: the
//!   stiffest posture control the lags allow, on a light wrist a soft one.
//! - **Controller 7**, `D_n = s max(d, NULL_INERTIA_FRACTION D)` per joint: the dynamically
//!   consistent projection keeps a diagonal `D_n` passive, so each joint gets a share of its
//!   own inertia (a posture loop of `sqrt(alpha NULL_INERTIA_FRACTION)` rad/s on every
//!   joint, where `d` alone is held to the light wrist's and lets the null space of a heavy
//!   shoulder drift under a cyclic task), and at least controller 5's `d`; `s` from the mode
//!   of [`modes::null_consistent`].
//! - **Controller 6**, controller 7's `D_n`, raised joint by joint until the null space
//!   holds against the gravity it leaves uncompensated (SPEC sec. 3): while the predicted
//!   sag ([`crate::sag`]) of a joint exceeds [`GRAVITY_SAG`], its `D_n,i` grows by the
//!   ratio (all joints double where there is no equilibrium), at most 16 rounds. Then back
//!   into the margin joint by joint: the joint that moves most in the fastest mode
//!   ([`modes::null_consistent`]) gives up the factor that would bring that mode to the
//!   margin (at most half per round, 32 rounds), so that the joints gravity loads keep
//!   their raise where a light wrist is the one that rings; a last uniform factor, if any
//!   is still needed. A light wrist whose centre of mass sits off its axes would otherwise
//!   sink into its joint limits.
use crate::config::{GRAVITY_SAG, NULL_INERTIA_FRACTION};
use crate::derive::LoopFit;
use crate::modes;
use crate::sag::{null_sag, Sag};
use fpu_real::Real;
use nalgebra::{SMatrix, SVector};
use rbd_dynamics::Dynamics;

/// A loop's factor and fit for its fastest mode `mu` (the closure of [`crate::derive()`]).
pub type Fit<'a, T> = &'a dyn Fn(T) -> (T, LoopFit<T>);

/// Controller 5's `d` and its loop.
pub fn kinematic<T: Real, const N: usize>(
    M: &SMatrix<T, N, N>,
    Jp: &SMatrix<T, 3, N>,
    d: &SVector<T, N>,
    fit: Fit<'_, T>,
) -> (T, LoopFit<T>) {
    let d_max = d.max();
    let (s, f) = fit(modes::null_kinematic(M, Jp).map_or(T::zero(), |m| m.mu) * d_max);
    (s * d_max, f)
}

/// `D_n` scaled into the margin by its dynamically consistent mode.
fn consistent<T: Real, const N: usize>(
    M: &SMatrix<T, N, N>,
    Jp: &SMatrix<T, 3, N>,
    dn: &SVector<T, N>,
    fit: Fit<'_, T>,
) -> (SVector<T, N>, LoopFit<T>) {
    let (s, f) = fit(modes::null_consistent(M, Jp, dn).map_or(T::zero(), |m| m.mu));
    (dn * s, f)
}

/// Controller 7's `D_n` and its loop, from controller 5's `d`.
pub fn decoupled<T: Real, const N: usize>(
    M: &SMatrix<T, N, N>,
    Jp: &SMatrix<T, 3, N>,
    d: &SVector<T, N>,
    d5: T,
    fit: Fit<'_, T>,
) -> (SVector<T, N>, LoopFit<T>) {
    let share = T::c(NULL_INERTIA_FRACTION);
    consistent(M, Jp, &d.map(|x| (x * share).max(d5)), fit)
}

/// Controller 6's `D_n`, its loop and its sag, from controller 7's `D_n`.
#[allow(clippy::too_many_arguments)]
pub fn gravity_held<T: Real, const N: usize>(
    model: &impl Dynamics<T, N>,
    q_rest: &SVector<T, N>,
    M: &SMatrix<T, N, N>,
    Jp: &SMatrix<T, 3, N>,
    d7: &SVector<T, N>,
    alpha: T,
    fit: Fit<'_, T>,
) -> (SVector<T, N>, LoopFit<T>, Sag<T>) {
    let kw = SVector::<T, N>::repeat(T::one());
    let theta = T::c(GRAVITY_SAG);
    let mut dn = *d7;
    for _ in 0..16 {
        match null_sag(model, q_rest, Jp, alpha, &kw, &dn) {
            Some(dq) if dq.iter().all(|x| x.abs() <= theta) => break,
            Some(dq) => {
                dn = dn.zip_map(&dq, |x, s| if s.abs() > theta { x * (s.abs() / theta) } else { x })
            }
            None => dn *= T::c(2.0),
        }
    }
    // Back into the margin joint by joint: the joint that moves most in the fastest mode
    // gives up the factor that would bring that mode to the margin, so that the joints
    // gravity needs keep their raise where they are not the ones ringing.
    for _ in 0..32 {
        let Some(m) = modes::null_consistent(M, Jp, &dn) else { break };
        let (s, _) = fit(m.mu);
        if !(s < T::one()) {
            break;
        }
        if let Some(x) = dn.get_mut(m.joint) {
            *x *= s.max(T::c(0.5));
        }
    }
    let (dn, f) = consistent(M, Jp, &dn, fit);
    let dq = null_sag(model, q_rest, Jp, alpha, &kw, &dn);
    (dn, f, Sag::of(&dq, q_rest, model.model().q_min(), model.model().q_max()))
}
