//! The entropic (log-determinant Bregman) divergence of a link's pseudo-inertia from a
//! nominal one, a prior that is convex in `theta` and a barrier at the boundary of physical
//! consistency (Lee, Wensing & Park 2020, "Geometric robot dynamic identification: a convex
//! programming approach", IEEE T-RO 36(2)).
//!
//! In: `theta` (SPEC eq. 44) and a nominal pseudo-inertia `J_n > 0` ([`crate::link`]).
//! Out: `D(J || J_n) = tr(J_n^-1 J) - ln det J + ln det J_n - 4` (`+inf` unless `J > 0`),
//! its gradient `dD/dtheta_k = tr((J_n^-1 - J^-1) E_k)` and Hessian
//! `d^2 D / dtheta_k dtheta_l = tr(J^-1 E_k J^-1 E_l)` (positive definite), `E_k = dJ/dtheta_k`
//! (constant: `J` is linear in `theta`; friction does not enter). `D >= 0` with equality iff
//! `J = J_n`; it is invariant to the choice of link frame, so it needs no unit scaling.
//! Added to the convex least-squares cost it makes the problem strictly convex with its
//! unique minimiser strictly inside the consistent set: the log-Cholesky fit then has one
//! stationary point, the global minimum, and nothing pulls it toward the boundary.
use crate::chol::{factor_in_place, solve_in_place};
use crate::fit::LinkJacobian;
use crate::link::{pseudo_inertia, to_square, Inconsistent};
use nalgebra::ComplexField;
use rbd_dynamics::params::{LinkParams, PARAMS_PER_LINK};

type Mat4 = [[f64; 4]; 4];

/// `E_k = dJ / dtheta_k` as sums of `coefficient e_a e_b^T` (at most three terms; `E_10 = 0`),
/// from `J = [[1/2 tr(I) 1 - I, h], [h^T, m]]`. Sparse, because the Hessian needs
/// `tr(X E_k X E_l) = sum c c' X[b][c'] X[d][a]` for 121 pairs.
const BASIS: [&[(f64, usize, usize)]; PARAMS_PER_LINK] = [
    &[(1.0, 3, 3)],
    &[(1.0, 0, 3), (1.0, 3, 0)],
    &[(1.0, 1, 3), (1.0, 3, 1)],
    &[(1.0, 2, 3), (1.0, 3, 2)],
    &[(-0.5, 0, 0), (0.5, 1, 1), (0.5, 2, 2)],
    &[(-1.0, 0, 1), (-1.0, 1, 0)],
    &[(-1.0, 0, 2), (-1.0, 2, 0)],
    &[(0.5, 0, 0), (-0.5, 1, 1), (0.5, 2, 2)],
    &[(-1.0, 1, 2), (-1.0, 2, 1)],
    &[(0.5, 0, 0), (0.5, 1, 1), (-0.5, 2, 2)],
    &[],
];

/// `ln det J` and `J^-1` of a positive-definite `J`, or `None`.
fn log_det_inverse(J: &Mat4) -> Option<(f64, Mat4)> {
    let mut L = *J;
    factor_in_place(&mut L).ok()?;
    let log_det = 2.0 * (0..4).map(|i| L[i][i].ln()).sum::<f64>();
    let mut inv = [[0.0; 4]; 4];
    for c in 0..4 {
        let mut e = [0.0; 4];
        e[c] = 1.0;
        solve_in_place(&L, &mut e);
        for (row, x) in inv.iter_mut().zip(e) {
            row[c] = x;
        }
    }
    Some((log_det, inv))
}

/// The divergence from one nominal link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Divergence {
    J_n_inv: Mat4,
    log_det_n: f64,
}

impl Divergence {
    /// From a nominal `theta` with a positive-definite pseudo-inertia.
    pub fn new(nominal: &LinkParams<f64>) -> Result<Self, Inconsistent> {
        if !nominal.iter().all(|x| x.is_finite()) {
            return Err(Inconsistent::NonFinite);
        }
        let J_n = to_square(&pseudo_inertia(nominal));
        let (log_det_n, J_n_inv) = log_det_inverse(&J_n).ok_or(Inconsistent::TriangleInequality)?;
        Ok(Self { J_n_inv, log_det_n })
    }

    /// The divergence from the unit pseudo-inertia (a placeholder for array initialisation).
    pub fn identity() -> Self {
        let mut J_n_inv = [[0.0; 4]; 4];
        for (i, row) in J_n_inv.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        Self { J_n_inv, log_det_n: 0.0 }
    }

    /// `D(J(theta) || J_n)`, `+inf` unless `J(theta) > 0`.
    pub fn value(&self, theta: &LinkParams<f64>) -> f64 {
        let J = to_square(&pseudo_inertia(theta));
        match log_det_inverse(&J) {
            Some((log_det, _)) => {
                let tr: f64 =
                    (0..4).map(|a| (0..4).map(|b| self.J_n_inv[a][b] * J[b][a]).sum::<f64>()).sum();
                tr - log_det + self.log_det_n - 4.0
            }
            None => f64::INFINITY,
        }
    }

    /// Gradient and Hessian in `theta`; `None` unless `J(theta) > 0`.
    pub fn derivatives(
        &self,
        theta: &LinkParams<f64>,
    ) -> Option<(LinkParams<f64>, LinkJacobian<f64>)> {
        let (_, X) = log_det_inverse(&to_square(&pseudo_inertia(theta)))?;
        let mut grad = [0.0; PARAMS_PER_LINK];
        let mut hess = [[0.0; PARAMS_PER_LINK]; PARAMS_PER_LINK];
        for (k, Ek) in BASIS.iter().enumerate() {
            // tr((J_n^-1 - J^-1) e_a e_b^T) = (J_n^-1 - J^-1)[b][a].
            grad[k] = Ek.iter().map(|&(c, a, b)| c * (self.J_n_inv[b][a] - X[b][a])).sum();
            for (l, El) in BASIS.iter().enumerate() {
                let mut s = 0.0;
                for &(c1, a, b) in Ek.iter() {
                    for &(c2, c, d) in El.iter() {
                        s += c1 * c2 * X[b][c] * X[d][a];
                    }
                }
                hess[k][l] = s;
            }
        }
        Some((grad, hess))
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
    use super::*;
    use crate::log_cholesky::theta_from_log_cholesky;
    use crate::test_util::{cfg, fd_error};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(cfg(256))]

        #[test]
        fn derivatives_match_finite_differences(
            a in prop::array::uniform11(-1.0..1.0_f64),
            b in prop::array::uniform11(-1.0..1.0_f64),
        ) {
            let (nominal, theta) = (theta_from_log_cholesky(&a), theta_from_log_cholesky(&b));
            let D = Divergence::new(&nominal).unwrap();
            prop_assert!(D.value(&nominal).abs() < 1e-12);
            prop_assert!(D.value(&theta) >= -1e-12);
            let (grad, hess) = D.derivatives(&theta).unwrap();
            // The gradient as an 11 x 11 "Jacobian" of the scalar (row 0), then the Hessian.
            let value_row = |t: &[f64; 11]| { let mut o = [0.0; 11]; o[0] = D.value(t); o };
            let mut g_rows = [[0.0; 11]; 11];
            g_rows[0] = grad;
            let scale = theta.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
            prop_assert!(fd_error(value_row, &g_rows, &theta) < 1e-5 * scale.max(1.0));
            let grad_of = |t: &[f64; 11]| D.derivatives(t).unwrap().0;
            let err = fd_error(grad_of, &hess, &theta);
            let h_max = hess.iter().flatten().fold(1.0_f64, |m, x| m.max(x.abs()));
            prop_assert!(err < 1e-5 * h_max, "error {err} of {h_max}");
        }
    }

    #[test]
    fn sparse_basis_is_the_derivative_of_the_pseudo_inertia() {
        for (k, Ek) in BASIS.iter().enumerate() {
            let mut unit = [0.0; PARAMS_PER_LINK];
            unit[k] = 1.0;
            let mut E = [[0.0; 4]; 4];
            for &(c, a, b) in Ek.iter() {
                E[a][b] += c;
            }
            assert_eq!(E, to_square(&pseudo_inertia(&unit)), "E_{k}");
        }
    }

    #[test]
    fn is_a_barrier() {
        // A rod meeting the triangle inequality with equality has a singular J: D = inf.
        let nominal = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0];
        let D = Divergence::new(&nominal).unwrap();
        let rod = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 2.0, 0.0];
        assert_eq!(D.value(&rod), f64::INFINITY);
        assert!(D.derivatives(&rod).is_none());
        let near = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 1.999, 0.0];
        assert!(D.value(&near) > 3.0);
    }
}
