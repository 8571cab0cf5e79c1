//! Ordinary least squares on the normal equations, regularised toward a nominal model, and
//! the numerical rank of the problem.
//!
//! In: [`NormalEquations`] (`A = Y^T Y`, `b = Y^T tau`) and a [`Prior`] (`theta_nom`, weights
//! `w`). Out: `theta = argmin |Y theta - tau|^2 + sum_p w_p (theta_p - theta_nom_p)^2`, i.e.
//! `(A + diag w) theta = b + diag(w) theta_nom`, solved by Cholesky (Golub & Van Loan 4th ed.
//! alg. 4.2.1; Tikhonov regularisation, e.g. Hansen 1998, *Rank-deficient and discrete
//! ill-posed problems*).
//!
//! Why regularise: the regressor is rank deficient. Some parameters never affect the torques
//! (the first link's inertia about axes other than its joint axis, its mass and first moment
//! when that axis is vertical) and others only in combination (a link's mass with the next
//! one's first moment). `A` is then singular and plain OLS has no unique solution; with a
//! small `w > 0` the identifiable combinations are fitted as if unregularised (bias of order
//! `w / lambda_i` along an eigenvector of `A` with eigenvalue `lambda_i`) while every
//! unidentifiable direction stays at the nominal model's value instead of drifting to
//! whatever rounding dictates. [`Prior::ridge`] scales `w` to the data (`A` grows with the
//! sample count). How much is unidentifiable is reported by [`spectrum`]: the eigenvalues of
//! `A` (Jacobi, [`crate::jacobi`]), optionally column-equilibrated so that the count does not
//! depend on units. Nothing here enforces physical consistency: see [`crate::fit`].
use crate::chol::{factor_in_place, solve_in_place, Square};
use crate::jacobi::{eigenvalues_in_place, Eigenvalues};
use crate::normal::NormalEquations;
use crate::stacked::{flatten, unflatten, ChainParams};
use fpu_real::Real;
use rbd_dynamics::NotPositiveDefinite;

/// The quadratic prior `sum_p w_p (x_p - nominal_p)^2` added to `|Y theta - tau|^2`, on the
/// parameters `x = theta` for [`solve`], on the free parameters for the fits
/// ([`crate::prior::free_ridge`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prior<const P: usize> {
    /// The centre: nominal stacked parameters (e.g. of a CAD model).
    pub nominal: [f64; P],
    /// Non-negative weights (`lambda^2 W^T W` for a diagonal `W`).
    pub w: [f64; P],
}

impl<const P: usize> Prior<P> {
    /// No prior (plain least squares; fails on rank-deficient data).
    pub const fn none() -> Self {
        Self { nominal: [0.0; P], w: [0.0; P] }
    }

    /// A ridge toward `nominal`: `w_p = rel tr(A) / P`, i.e. `rel` times the average
    /// information per parameter, so the same `rel` means the same thing for any amount of
    /// data (`w_p = rel` without data). `rel ~ 1e-10` leaves the torque fit at rounding level
    /// on noise-free data; with noise, larger values trade bias for variance.
    pub fn ridge<const N: usize>(
        ne: &NormalEquations<N, P>,
        nominal: &ChainParams<N>,
        rel: f64,
    ) -> Self {
        let trace: f64 = (0..P).map(|p| ne.A[p][p]).sum();
        let scale = if trace > 0.0 && trace.is_finite() { trace / P as f64 } else { 1.0 };
        Self { nominal: flatten(nominal), w: [rel.abs() * scale; P] }
    }

    /// `0.5 sum_p w_p (x_p - nominal_p)^2`.
    pub fn energy(&self, x: &[f64; P]) -> f64 {
        let terms = self.w.iter().zip(x.iter().zip(&self.nominal));
        terms.map(|(w, (t, n))| 0.5 * w * (t - n) * (t - n)).sum()
    }
}

/// The regularised least-squares parameters; `work` (P x P) receives the Cholesky factor of
/// `A + diag w`. Fails (pivot = stacked index `11 link + param`) when that matrix is not
/// positive definite: rank-deficient data without a prior.
pub fn solve<const N: usize, const P: usize>(
    ne: &NormalEquations<N, P>,
    prior: &Prior<P>,
    work: &mut Square<P>,
) -> Result<ChainParams<N>, NotPositiveDefinite> {
    *work = ne.A;
    let mut x = ne.b;
    for p in 0..P {
        work[p][p] += prior.w[p];
        x[p] += prior.w[p] * prior.nominal[p];
    }
    factor_in_place(work)?;
    solve_in_place(work, &mut x);
    Ok(unflatten(&x))
}

/// Eigenvalues of `A` (or, with `equilibrate`, of `D^-1/2 A D^-1/2`, `D = diag A`, columns
/// that were never excited left zero), ascending; `work` (P x P) is overwritten. Their count
/// above a relative tolerance ([`Eigenvalues::rank`]) is the number of identifiable
/// parameter combinations; the rest are fixed by the prior.
pub fn spectrum<const N: usize, const P: usize>(
    ne: &NormalEquations<N, P>,
    equilibrate: bool,
    work: &mut Square<P>,
) -> Eigenvalues<P> {
    *work = ne.A;
    if equilibrate {
        let mut s = [0.0; P];
        for (p, s) in s.iter_mut().enumerate() {
            let d = ne.A[p][p];
            *s = if d > 0.0 { 1.0 / d.root() } else { 0.0 };
        }
        for (row, s_p) in work.iter_mut().zip(&s) {
            for (a, s_q) in row.iter_mut().zip(&s) {
                *a *= s_p * s_q;
            }
        }
    }
    eigenvalues_in_place(work)
}
