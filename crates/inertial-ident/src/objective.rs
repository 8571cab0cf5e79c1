//! The objective of the nonlinear fits, evaluated from the normal equations alone.
//!
//! For stacked free parameters `v` (P = 11 N) mapped link by link to `theta(v)`
//! ([`crate::fit::LinkMap`]), with the [`FitPrior`]:
//!
//! ```text
//! F(v) = 1/2 |Y theta - tau|^2 + 1/2 sum_p w_p (v_p - v_nom_p)^2 + sum_j gamma_j D_j(theta_j)
//!      = 1/2 theta^T A theta - b^T theta + 1/2 sum |tau|^2 + priors
//! ```
//!
//! With `r = A theta - b + gamma grad D` (the gradient in `theta`) and the block-diagonal
//! Jacobian `J = d theta / d v`: gradient `g = J^T r + w (v - v_nom)`, Gauss-Newton Hessian
//! `H = J^T (A + gamma D'') J + diag w` (the residual is `Y theta(v) - tau`, its Jacobian
//! `Y J`; `D''` is exact, `D` being convex in `theta`). The change of `F` between two points
//! is computed as `Delta^T (r_data + 1/2 A Delta)` plus the priors' changes,
//! `Delta = theta_new - theta`, never as a difference of `F` values: those carry the constant
//! `1/2 |tau|^2` and would cancel to rounding noise long before a noise-free fit has
//! converged.
use crate::chol::{mat_vec, Square};
use crate::fit::{sandwich, LinkJacobian};
use crate::normal::NormalEquations;
use crate::prior::FitPrior;
use crate::stacked::unflatten;
use rbd_dynamics::params::PARAMS_PER_LINK;

const K: usize = PARAMS_PER_LINK;

/// `F`, its gradients and changes.
pub(crate) struct Objective<'a, const N: usize, const P: usize> {
    pub ne: &'a NormalEquations<N, P>,
    pub prior: &'a FitPrior<N, P>,
}

impl<const N: usize, const P: usize> Objective<'_, N, P> {
    /// The data part of the `theta` gradient, `A theta - b`.
    pub fn data_residual(&self, theta: &[f64; P]) -> [f64; P] {
        let mut r = mat_vec(&self.ne.A, theta);
        for (r, b) in r.iter_mut().zip(&self.ne.b) {
            *r -= b;
        }
        r
    }

    /// The full `theta` gradient `r_data + gamma grad D`; `None` if a pseudo-inertia is not
    /// positive definite (only possible through rounding at the far edge of the map).
    pub fn residual(&self, theta: &[f64; P], r_data: &[f64; P]) -> Option<[f64; P]> {
        let mut r = *r_data;
        if let Some(e) = &self.prior.entropic {
            let links = unflatten::<N, P>(theta);
            for (j, (t, (D, gamma))) in
                links.iter().zip(e.divergence.iter().zip(&e.gamma)).enumerate()
            {
                let (grad, _) = D.derivatives(t)?;
                for (r, g) in r.iter_mut().skip(K * j).zip(grad) {
                    *r += gamma * g;
                }
            }
        }
        Some(r)
    }

    /// `g = J^T r + w (v - v_nom)`.
    pub fn gradient(&self, jac: &[LinkJacobian<f64>; N], r: &[f64; P], v: &[f64; P]) -> [f64; P] {
        let mut g = [0.0; P];
        for (j, (Jj, r_j)) in jac.iter().zip(r.chunks_exact(K)).enumerate() {
            for (k, g) in g.iter_mut().skip(K * j).take(K).enumerate() {
                *g = Jj.iter().zip(r_j).map(|(row, r)| row[k] * r).sum();
            }
        }
        let ridge = &self.prior.ridge;
        for (p, g) in g.iter_mut().enumerate() {
            *g += ridge.w[p] * (v[p] - ridge.nominal[p]);
        }
        g
    }

    /// `sum_j gamma_j D_j(theta_j)` (0 without the entropic prior).
    fn entropic_value(&self, theta: &[f64; P]) -> f64 {
        match &self.prior.entropic {
            Some(e) => {
                let links = unflatten::<N, P>(theta);
                let terms = links.iter().zip(e.divergence.iter().zip(&e.gamma));
                terms.map(|(t, (D, gamma))| gamma * D.value(t)).sum()
            }
            None => 0.0,
        }
    }

    /// `F(v_new) - F(v)` given `r_data` at `theta = theta(v)`, `dv = v_new - v`.
    pub fn change(
        &self,
        theta: &[f64; P],
        r_data: &[f64; P],
        theta_new: &[f64; P],
        v: &[f64; P],
        dv: &[f64; P],
    ) -> f64 {
        let mut delta = [0.0; P];
        for ((d, n), t) in delta.iter_mut().zip(theta_new).zip(theta) {
            *d = n - t;
        }
        let ridge = &self.prior.ridge;
        let ridge_change: f64 =
            (0..P).map(|p| ridge.w[p] * dv[p] * (v[p] - ridge.nominal[p] + 0.5 * dv[p])).sum();
        let entropic_change = self.entropic_value(theta_new) - self.entropic_value(theta);
        self.quadratic(&delta, r_data) + ridge_change + entropic_change
    }

    /// `delta^T (r + 1/2 A delta)`.
    pub fn quadratic(&self, delta: &[f64; P], r: &[f64; P]) -> f64 {
        let Ad = mat_vec(&self.ne.A, delta);
        delta.iter().zip(r.iter().zip(&Ad)).map(|(d, (r, a))| d * (r + 0.5 * a)).sum()
    }

    /// `F` from the sums (for reports: rounding `~1e-16 |tau|^2`).
    pub fn value(&self, theta: &[f64; P], v: &[f64; P]) -> f64 {
        0.5 * self.ne.residual_sq(theta) + self.prior.ridge.energy(v) + self.entropic_value(theta)
    }

    /// The torque energy `1/2 sum |tau|^2` (floored so relative tests stay meaningful).
    pub fn energy(&self) -> f64 {
        (0.5 * self.ne.tau_sq).max(f64::MIN_POSITIVE)
    }

    /// The Gauss-Newton Hessian into `H`, block by block (`J` is block diagonal).
    pub fn hessian(&self, jac: &[LinkJacobian<f64>; N], theta: &[f64; P], H: &mut Square<P>) {
        let A = &self.ne.A;
        for (a, Ja) in jac.iter().enumerate() {
            for (b, Jb) in jac.iter().enumerate() {
                // T = A_ab J_b, then H_ab = J_a^T T (index loops: the fits' hot loop).
                let mut T = [[0.0; K]; K];
                for k in 0..K {
                    for c in 0..K {
                        let mut t = 0.0;
                        for l in 0..K {
                            t += A[K * a + k][K * b + l] * Jb[l][c];
                        }
                        T[k][c] = t;
                    }
                }
                for r in 0..K {
                    for c in 0..K {
                        let mut h = 0.0;
                        for k in 0..K {
                            h += Ja[k][r] * T[k][c];
                        }
                        H[K * a + r][K * b + c] = h;
                    }
                }
            }
        }
        if let Some(e) = &self.prior.entropic {
            let links = unflatten::<N, P>(theta);
            for (j, (t, (D, gamma))) in
                links.iter().zip(e.divergence.iter().zip(&e.gamma)).enumerate()
            {
                if let Some((_, hess)) = D.derivatives(t) {
                    let block = sandwich(&jac[j], |k, l| gamma * hess[k][l]);
                    for (k, row) in block.iter().enumerate() {
                        for (l, x) in row.iter().enumerate() {
                            H[K * j + k][K * j + l] += x;
                        }
                    }
                }
            }
        }
        for p in 0..P {
            H[p][p] += self.prior.ridge.w[p];
        }
    }
}
