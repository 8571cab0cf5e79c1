//! Where the nonlinear fits ([`crate::lm`], [`crate::gd`]) begin: from the free parameters
//! `v0`, their `theta`, the data residual `A theta - b` and the full residual with the prior
//! (`objective.rs`); a non-finite start ends the fit at once with
//! [`Stop::NonFinite`].
//!
//! Kept apart from `fit.rs` (the types every fit and parametrisation shares) so that those
//! types do not depend on the objective, which itself uses them.
use crate::fit::{stacked_theta, Fit, FitReport, LinkMap, Stop};
use crate::objective::Objective;
use crate::stacked::{flatten, unflatten, ChainParams};

/// Where both fits begin: the free parameters `v0`, their `theta`, the data residual
/// `A theta - b` and the full residual with the prior; or, when any is non-finite, the
/// finished [`Fit`] that says so.
pub(crate) struct Start<const P: usize> {
    pub(crate) v: [f64; P],
    pub(crate) theta: [f64; P],
    pub(crate) r_data: [f64; P],
    pub(crate) r: [f64; P],
    pub(crate) report: FitReport,
}

/// Evaluates the start of a fit (shared by Levenberg-Marquardt and gradient descent).
pub(crate) fn start<M: LinkMap, const N: usize, const P: usize>(
    obj: &Objective<'_, N, P>,
    v0: &ChainParams<N>,
) -> Result<Start<P>, Fit<N>> {
    let v: [f64; P] = flatten(v0);
    let theta = stacked_theta::<M, N, P>(&v);
    let initial_cost = obj.value(&theta, &v);
    let mut report = FitReport {
        iterations: 0,
        accepted: 0,
        stop: Stop::MaxIterations,
        initial_cost,
        cost: 0.0,
    };
    let r_data = obj.data_residual(&theta);
    match (obj.residual(&theta, &r_data), theta.iter().all(|x| x.is_finite())) {
        (Some(r), true) => Ok(Start { v, theta, r_data, r, report }),
        _ => {
            report.stop = Stop::NonFinite;
            report.cost = f64::NAN;
            Err(Fit { v: *v0, theta: unflatten(&theta), report })
        }
    }
}
