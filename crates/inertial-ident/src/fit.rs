//! What the nonlinear fits ([`crate::lm`], [`crate::gd`]) share: the per-link parameter
//! maps, options, report and scratch memory. The objective (evaluated from the normal
//! equations alone) is in `objective.rs`, the priors in [`crate::prior`], the shared start
//! in `start.rs`.
use crate::chol::Square;
use crate::link::Inconsistent;
use crate::stacked::{flatten, unflatten, ChainParams};
use rbd_dynamics::params::{LinkParams, PARAMS_PER_LINK};

/// `J[r][k] = d theta_r / d v_k` of one link.
pub type LinkJacobian<T> = [[T; PARAMS_PER_LINK]; PARAMS_PER_LINK];

/// A smooth map from 11 free parameters to a link's `theta` (SPEC eq. 44).
pub trait LinkMap {
    /// `theta(v)`.
    fn theta(v: &LinkParams<f64>) -> LinkParams<f64>;
    /// `d theta / d v`.
    fn jacobian(v: &LinkParams<f64>) -> LinkJacobian<f64>;
    /// Free parameters reproducing a consistent `theta` (initialisation from a nominal model).
    fn free(theta: &LinkParams<f64>) -> Result<LinkParams<f64>, Inconsistent>;
    /// The second-order term of the Hessian, `sum_k r_k d^2 theta_k / dv^2`, for a `theta`
    /// gradient `r`, if the map provides it (Gauss-Newton drops it).
    fn curvature(v: &LinkParams<f64>, r: &LinkParams<f64>) -> Option<LinkJacobian<f64>> {
        let _ = (v, r);
        None
    }
}

/// `theta(v)` of every link.
pub fn chain_theta<M: LinkMap, const N: usize>(v: &ChainParams<N>) -> ChainParams<N> {
    v.map(|v| M::theta(&v))
}

/// Free parameters of every link of a consistent `theta`; the error names the first link
/// that has none.
pub fn chain_free<M: LinkMap, const N: usize>(
    theta: &ChainParams<N>,
) -> Result<ChainParams<N>, (usize, Inconsistent)> {
    let mut v = [[0.0; PARAMS_PER_LINK]; N];
    for (j, (v, th)) in v.iter_mut().zip(theta).enumerate() {
        *v = M::free(th).map_err(|e| (j, e))?;
    }
    Ok(v)
}

/// Stopping criteria. Costs are relative to the torque energy `1/2 sum |tau|^2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitOptions {
    /// Iteration budget (per stage of a [`crate::path::Path`]; Levenberg-Marquardt counts
    /// rejected steps too).
    pub max_iterations: usize,
    /// Stop when an accepted step lowered `F` by less than this times the torque energy.
    pub tol_cost: f64,
    /// Stop when `|step|_inf <= tol_step (|v|_inf + tol_step)`.
    pub tol_step: f64,
    /// Add the map's second-order term ([`LinkMap::curvature`]) to the Gauss-Newton Hessian:
    /// a full Newton model, which sees the negative curvature at the saddle points of
    /// squared parametrisations (an `L` diagonal of the virtual parameters at zero), where
    /// Gauss-Newton stalls. The log-Cholesky map is a diffeomorphism without such points
    /// and provides none.
    pub second_order: bool,
    /// Initial Levenberg-Marquardt damping, relative to the diagonal of `H` (Madsen, Nielsen
    /// & Tingleff 2004 suggest 1e-6 near a good start to 1 far from one).
    pub damping: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            max_iterations: 200,
            tol_cost: 1e-20,
            tol_step: 1e-14,
            second_order: true,
            damping: 1e-3,
        }
    }
}

/// Why a fit stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// The last accepted step changed the cost negligibly (converged).
    CostChange,
    /// The step became negligible (converged).
    Step,
    /// The gradient is exactly zero.
    Gradient,
    /// No decrease could be found (damping or backtracking exhausted).
    Stalled,
    /// The iteration budget ran out.
    MaxIterations,
    /// The start point maps to non-finite parameters.
    NonFinite,
}

/// Summary of a fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitReport {
    /// Iterations used.
    pub iterations: usize,
    /// Accepted steps.
    pub accepted: usize,
    /// Why it stopped.
    pub stop: Stop,
    /// `F` at the start (computed from the sums: rounding `~1e-16 |tau|^2`, a report only).
    pub initial_cost: f64,
    /// `F` at the end (same caveat).
    pub cost: f64,
}

/// A fitted chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit<const N: usize> {
    /// Free parameters.
    pub v: ChainParams<N>,
    /// `theta(v)`.
    pub theta: ChainParams<N>,
    /// How it went.
    pub report: FitReport,
}

/// Scratch memory of the Levenberg-Marquardt fit: `H` and its damped factor, `16 P^2`
/// bytes (95 KB for P = 77; with the normal equations 142 KB in all). Caller-owned so that
/// firmware can place it statically.
#[derive(Clone, Debug, PartialEq)]
pub struct Workspace<const P: usize> {
    pub(crate) H: Square<P>,
    pub(crate) F: Square<P>,
}

impl<const P: usize> Workspace<P> {
    /// Zeroed scratch memory.
    pub const fn new() -> Self {
        Self { H: [[0.0; P]; P], F: [[0.0; P]; P] }
    }
}

impl<const P: usize> Default for Workspace<P> {
    fn default() -> Self {
        Self::new()
    }
}

/// Per-link Jacobians at stacked `v`.
pub(crate) fn jacobians<M: LinkMap, const N: usize, const P: usize>(
    v: &[f64; P],
) -> [LinkJacobian<f64>; N] {
    unflatten::<N, P>(v).map(|v| M::jacobian(&v))
}

/// Stacked `theta(v)` of stacked `v`.
pub(crate) fn stacked_theta<M: LinkMap, const N: usize, const P: usize>(v: &[f64; P]) -> [f64; P] {
    flatten(&chain_theta::<M, N>(&unflatten(v)))
}

/// `J^T B J` for one link, `B` given entrywise.
pub(crate) fn sandwich(
    J: &LinkJacobian<f64>,
    B: impl Fn(usize, usize) -> f64,
) -> LinkJacobian<f64> {
    const K: usize = PARAMS_PER_LINK;
    let mut BJ = [[0.0; K]; K];
    for (k, row) in BJ.iter_mut().enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = (0..K).map(|l| B(k, l) * J[l][c]).sum();
        }
    }
    let mut out = [[0.0; K]; K];
    for (r, row) in out.iter_mut().enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = (0..K).map(|k| J[k][r] * BJ[k][c]).sum();
        }
    }
    out
}
