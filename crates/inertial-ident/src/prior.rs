//! The priors of the nonlinear fits: a ridge on the free parameters, and for the
//! log-Cholesky fit the entropic divergence of the pseudo-inertias ([`crate::entropic`]).
//!
//! Both have the job of the OLS ridge ([`crate::ols`]): pin what the data cannot see to the
//! nominal model while leaving the identifiable combinations to the data, so their weights
//! are tiny (`rel ~ 1e-10`) and scaled to the data. Why not the OLS ridge on `theta`: its
//! optimum combines the data's identifiable part with the nominal's unidentifiable part,
//! which is often not physically consistent; the constrained optimum then lies on the
//! boundary of the consistent set, where the maps are singular (`I_com` singular, or
//! `phi -> -inf`), and the fit crawls. A ridge on the free parameters has no boundary (the
//! optimum is interior), which is what the virtual-parameter fit uses. The log-Cholesky
//! coordinates put the boundary at infinity and a ridge on them is not convex in `theta`:
//! a weak one leaves local minima far out in the logarithms. The entropic divergence is
//! convex in `theta` and a barrier at the boundary, so least squares plus it has exactly one
//! minimiser, strictly consistent, and the log-Cholesky map (a diffeomorphism) turns that
//! into the only stationary point of the fit.
use crate::entropic::Divergence;
use crate::fit::{sandwich, LinkMap};
use crate::link::Inconsistent;
use crate::normal::NormalEquations;
use crate::ols::Prior;
use crate::stacked::{flatten, ChainParams};
use rbd_dynamics::params::PARAMS_PER_LINK;

/// The entropic prior: `sum_j gamma_j D(J_j || J_nom_j)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Entropic<const N: usize> {
    /// Per-link divergence from the nominal link.
    pub divergence: [Divergence; N],
    /// Per-link weights.
    pub gamma: [f64; N],
}

/// The prior of a fit: a ridge on the free parameters, optionally the entropic divergence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitPrior<const N: usize, const P: usize> {
    /// `1/2 sum_p w_p (v_p - v_nom_p)^2`.
    pub ridge: Prior<P>,
    /// `sum_j gamma_j D(J_j || J_nom_j)`.
    pub entropic: Option<Entropic<N>>,
}

/// `J^T A_jj J` of every link at `v` (the diagonal blocks of the Gauss-Newton Hessian).
fn data_blocks<M: LinkMap, const N: usize, const P: usize>(
    ne: &NormalEquations<N, P>,
    v: &ChainParams<N>,
) -> [[[f64; PARAMS_PER_LINK]; PARAMS_PER_LINK]; N] {
    const K: usize = PARAMS_PER_LINK;
    core::array::from_fn(|j| sandwich(&M::jacobian(&v[j]), |k, l| ne.A[K * j + k][K * j + l]))
}

/// Positive, finite `x`, else `fallback`.
fn positive_or(x: f64, fallback: f64) -> f64 {
    if x > 0.0 && x.is_finite() {
        x
    } else {
        fallback
    }
}

/// A ridge toward `v_nom` in free coordinates, scaled per coordinate by the data:
/// `w_p = rel max(H_pp, 1e-8 max_q H_qq)`, `H = J^T A J` at `v_nom` (`w_p = rel` without
/// data). Scaling by `H_pp` makes the bias `~rel` relative in every coordinate (the free
/// coordinates mix units: `sqrt(kg)`, metres, logarithms); the floor still pins coordinates
/// the data does not see at all.
pub fn free_ridge<M: LinkMap, const N: usize, const P: usize>(
    ne: &NormalEquations<N, P>,
    v_nom: &ChainParams<N>,
    rel: f64,
) -> FitPrior<N, P> {
    let blocks = data_blocks::<M, N, P>(ne, v_nom);
    let mut diag = [0.0; P];
    for (j, B) in blocks.iter().enumerate() {
        for (k, row) in B.iter().enumerate() {
            diag[PARAMS_PER_LINK * j + k] = row[k];
        }
    }
    let h_max = diag.iter().fold(0.0_f64, |m, &d| m.max(d));
    let floor = positive_or(1e-8 * h_max, 1.0);
    let ridge = Prior { nominal: flatten(v_nom), w: diag.map(|d| rel.abs() * d.max(floor)) };
    FitPrior { ridge, entropic: None }
}

/// The entropic prior toward the nominal `theta(v_nom)` (which must have positive-definite
/// pseudo-inertias), plus a ridge on the friction coordinates (which `D` does not see).
/// Per link `gamma_j = rel tr(J^T A_jj J) / tr(J^T D'' J)` over the 10 inertial
/// coordinates at `v_nom`: the divergence's curvature is `rel` times the data's, link by link.
pub fn entropic_prior<M: LinkMap, const N: usize, const P: usize>(
    ne: &NormalEquations<N, P>,
    v_nom: &ChainParams<N>,
    rel: f64,
) -> Result<FitPrior<N, P>, (usize, Inconsistent)> {
    const K: usize = PARAMS_PER_LINK;
    let mut prior = free_ridge::<M, N, P>(ne, v_nom, rel);
    let blocks = data_blocks::<M, N, P>(ne, v_nom);
    let mut divergence = [Divergence::identity(); N];
    let mut gamma = [0.0; N];
    for (j, v) in v_nom.iter().enumerate() {
        let theta = M::theta(v);
        let D = Divergence::new(&theta).map_err(|e| (j, e))?;
        let (_, hess) = D.derivatives(&theta).ok_or((j, Inconsistent::TriangleInequality))?;
        let prior_block = sandwich(&M::jacobian(v), |k, l| hess[k][l]);
        let data_tr: f64 = (0..K - 1).map(|k| blocks[j][k][k]).sum();
        let prior_tr: f64 = (0..K - 1).map(|k| prior_block[k][k]).sum();
        gamma[j] = rel.abs() * positive_or(data_tr, 1.0) / positive_or(prior_tr, 1.0);
        divergence[j] = D;
        for k in 0..K - 1 {
            prior.ridge.w[K * j + k] = 0.0;
        }
    }
    prior.entropic = Some(Entropic { divergence, gamma });
    Ok(prior)
}
