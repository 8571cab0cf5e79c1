//! The null-space objective and the projectors of SPEC secs. 2 and 3, applied in rank-`M`
//! form (never as N x N matrices).
//!
//! - `grad G = K_w (q - q_rest)`, `h = -alpha grad G`, `hdot = -alpha K_w qd` (SPEC eq. 5),
//!   `xi_2 = qdd_0 = -K_qd qd - alpha grad G` (an acceleration, controllers 4 and 8) and
//!   `tau_null = D_n xi_2` (a torque: `D_n = d I` for controller 5, per joint for 6 and 7;
//!   see [`crate::config`]).
//! - `(I - J+ J) x = x - J^T A^-1 (J x)` with `A = J J^T` (kinematic projector).
//! - `(I - Jbar J) x = x - X B^-1 (J x)` and `(I - J^T Jbar^T) t = t - J^T B^-1 (X^T t)`
//!   with `X = M^-1 J^T` (N x M) and `B = J X = J M^-1 J^T` (dynamically consistent
//!   projectors, Khatib 1987).
//!
//! In: `J` (M x N), the Cholesky factor of `A` or `B` ([`DampedCholesky`]), `X`. Out:
//! N-vectors. Cost `O(M N)` per projection instead of `O(N^2)`.
use crate::config::{Config, NullSpace};
use crate::pinv::{pinv_mul, DampedCholesky};
use fpu_real::Real;
use nalgebra::{SMatrix, SVector};

/// `grad G = K_w (q - q_rest)`.
#[inline]
pub fn grad_G<T: Real, const N: usize>(ns: &NullSpace<T, N>, q: &SVector<T, N>) -> SVector<T, N> {
    ns.kw.component_mul(&(q - ns.q_rest))
}

/// `h = -alpha grad G`.
#[inline]
pub fn h<T: Real, const N: usize>(ns: &NullSpace<T, N>, q: &SVector<T, N>) -> SVector<T, N> {
    -grad_G(ns, q) * ns.alpha
}

/// `hdot = -alpha K_w qd` (`K_w` constant).
#[inline]
pub fn h_dot<T: Real, const N: usize>(ns: &NullSpace<T, N>, qd: &SVector<T, N>) -> SVector<T, N> {
    -ns.kw.component_mul(qd) * ns.alpha
}

/// `xi_2 = qdd_0 = -K_qd qd - alpha grad G` (an acceleration, controllers 4 and 8).
#[inline]
pub fn xi2<T: Real, const N: usize>(
    cfg: &Config<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> SVector<T, N> {
    -cfg.null.kqd.component_mul(qd) - grad_G(&cfg.null, q) * cfg.null.alpha
}

/// `tau_null = D_n xi_2` of controller 6 (`D_n` = `cfg.null.osc_inertia`) or 7
/// (`cfg.null.inertia`).
#[inline]
pub fn tau_null<T: Real, const N: usize>(
    inertia: &SVector<T, N>,
    cfg: &Config<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> SVector<T, N> {
    inertia.component_mul(&xi2(cfg, q, qd))
}

/// `tau_null = d xi_2` of controller 5, `d` = `cfg.null.kinematic_inertia`.
#[inline]
pub fn tau_null_kinematic<T: Real, const N: usize>(
    cfg: &Config<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> SVector<T, N> {
    xi2(cfg, q, qd) * cfg.null.kinematic_inertia
}

/// `(I - J+ J) x`.
#[inline]
pub fn project<T: Real, const M: usize, const N: usize>(
    J: &SMatrix<T, M, N>,
    A: &DampedCholesky<T, M>,
    x: &SVector<T, N>,
) -> SVector<T, N> {
    x - pinv_mul(J, A, &(J * x))
}

/// `(I - Jbar J) x` with `X = M^-1 J^T` and `B = J X`.
#[inline]
pub fn project_dyn<T: Real, const M: usize, const N: usize>(
    J: &SMatrix<T, M, N>,
    X: &SMatrix<T, N, M>,
    B: &DampedCholesky<T, M>,
    x: &SVector<T, N>,
) -> SVector<T, N> {
    x - X * B.solve(&(J * x))
}

/// `(I - J^T Jbar^T) t` with `X = M^-1 J^T` and `B = J X`.
#[inline]
pub fn project_dyn_transpose<T: Real, const M: usize, const N: usize>(
    J: &SMatrix<T, M, N>,
    X: &SMatrix<T, N, M>,
    B: &DampedCholesky<T, M>,
    t: &SVector<T, N>,
) -> SVector<T, N> {
    t - pinv_mul(J, B, &X.tr_mul(t))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::config::Damping;
    use crate::pinv::gram;
    use nalgebra::{Matrix1x3, Vector3};

    #[test]
    fn hand_computed_objective() {
        let ns = NullSpace {
            alpha: 2.0,
            kw: Vector3::new(1.0, 2.0, 3.0),
            q_rest: Vector3::new(0.5, 0.0, -1.0),
            kn: 1.0,
            kqd: Vector3::repeat(1.0),
            inertia: Vector3::repeat(1.0),
            osc_inertia: Vector3::repeat(1.0),
            kinematic_inertia: 1.0,
        };
        let q = Vector3::new(1.0, 1.0, 1.0);
        assert_eq!(grad_G(&ns, &q), Vector3::new(0.5, 2.0, 6.0));
        assert_eq!(h(&ns, &q), Vector3::new(-1.0, -4.0, -12.0));
        assert_eq!(h_dot(&ns, &Vector3::new(1.0, -1.0, 0.5)), Vector3::new(-2.0, 4.0, -3.0));
    }

    #[test]
    fn projector_removes_the_row_direction() {
        // J = [1, 1, 0]: (I - J+ J) (1, 0, 0) = (1/2, -1/2, 0).
        let J = Matrix1x3::new(1.0, 1.0, 0.0);
        let A = DampedCholesky::factor(&gram(&J), &Damping { eps: 0.1, lambda_max: 0.1 }).unwrap();
        let p = project(&J, &A, &Vector3::new(1.0, 0.0, 0.0));
        assert!((p - Vector3::new(0.5, -0.5, 0.0)).norm() < 1e-15);
    }
}
