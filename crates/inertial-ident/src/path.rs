//! The recommended driver of the nonlinear fits: continuation in the prior weight, from a
//! strong prior down to a negligible one, each stage started from the previous solution.
//!
//! In: [`NormalEquations`], the nominal free parameters `v_nom` (the prior's centre and the
//! first start), the kind of prior, a [`Path`] of relative weights, the method and its
//! options. Out: the last stage's [`Fit`] with iterations summed over the stages.
//!
//! Why: from a start far from the solution (a nominal model off by 50 %), the first
//! linearisations aim at inconsistent parameters, and a weakly regularised fit follows them
//! to the edge of the consistent set (the log-Cholesky logarithms toward `-inf`, a virtual
//! `L` diagonal to 0) and crawls there. A strong prior keeps the first stage near the
//! nominal model, where the maps are well conditioned; relaxing it geometrically then
//! tracks the minimiser as it moves to the data's solution. With the entropic prior this is
//! the central path of an interior-point method (the prior is a log-det barrier plus a
//! linear term), and each stage is a well-conditioned, strictly convex problem in `theta`.
use crate::fit::{Fit, FitOptions, LinkMap, Workspace};
use crate::gd::gradient_descent;
use crate::link::Inconsistent;
use crate::lm::levenberg_marquardt;
use crate::normal::NormalEquations;
use crate::prior::{entropic_prior, free_ridge};
use crate::stacked::ChainParams;

/// Which prior pins the unidentifiable directions ([`crate::prior`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PriorKind {
    /// Ridge on the free parameters (virtual parameters).
    Ridge,
    /// Entropic divergence of the pseudo-inertias, ridge on friction (log-Cholesky).
    Entropic,
}

/// The optimiser of each stage.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// [`crate::lm::levenberg_marquardt`].
    LevenbergMarquardt,
    /// [`crate::gd::gradient_descent`] (the original method, for comparison).
    GradientDescent,
}

/// Relative prior weights `start, start factor, ..., end`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Path {
    /// First weight.
    pub start: f64,
    /// Last weight (the one the result is regularised with).
    pub end: f64,
    /// Ratio between stages, in (0, 1).
    pub factor: f64,
}

impl Default for Path {
    /// `1e-2, 1e-4, ..., 1e-10`: on noise-free data the last stage's bias is at rounding
    /// level; with noise, a larger `end` trades bias for variance.
    fn default() -> Self {
        Self { start: 1e-2, end: 1e-10, factor: 1e-2 }
    }
}

/// Stage budget: a path that does not reach `end` within it stops at its last stage.
const MAX_STAGES: usize = 64;

/// One stage: the prior of weight `rel` centred at `v_nom`, started from `v`.
fn stage<M: LinkMap, const N: usize, const P: usize>(
    ne: &NormalEquations<N, P>,
    v_nom: &ChainParams<N>,
    v: &ChainParams<N>,
    rel: f64,
    kind: PriorKind,
    method: Method,
    opts: &FitOptions,
    ws: &mut Workspace<P>,
) -> Result<Fit<N>, (usize, Inconsistent)> {
    let prior = match kind {
        PriorKind::Ridge => free_ridge::<M, N, P>(ne, v_nom, rel),
        PriorKind::Entropic => entropic_prior::<M, N, P>(ne, v_nom, rel)?,
    };
    Ok(match method {
        Method::LevenbergMarquardt => levenberg_marquardt::<M, N, P>(ne, &prior, v, opts, ws),
        Method::GradientDescent => gradient_descent::<M, N, P>(ne, &prior, v, opts),
    })
}

/// Fits along the path; fails only if the nominal parameters admit no entropic prior
/// (a pseudo-inertia not positive definite: link index and reason).
pub fn fit_path<M: LinkMap, const N: usize, const P: usize>(
    ne: &NormalEquations<N, P>,
    v_nom: &ChainParams<N>,
    kind: PriorKind,
    path: &Path,
    method: Method,
    opts: &FitOptions,
    ws: &mut Workspace<P>,
) -> Result<Fit<N>, (usize, Inconsistent)> {
    let valid = path.factor > 0.0 && path.factor < 1.0 && path.start > path.end;
    let mut rel = if valid { path.start } else { path.end };
    let mut fit = stage::<M, N, P>(ne, v_nom, v_nom, rel, kind, method, opts, ws)?;
    for _ in 1..MAX_STAGES {
        if rel <= path.end {
            break;
        }
        rel = (rel * path.factor).max(path.end);
        let mut next = stage::<M, N, P>(ne, v_nom, &fit.v, rel, kind, method, opts, ws)?;
        next.report.iterations += fit.report.iterations;
        next.report.accepted += fit.report.accepted;
        next.report.initial_cost = fit.report.initial_cost;
        fit = next;
    }
    Ok(fit)
}
