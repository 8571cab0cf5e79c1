//! Controllers 4 and 5: simplified acceleration-based control (SPEC sec. 3).
//!
//! In: `J` (M x N) and the factor of `A = J J^T`, `y = xdd_r - Jdot qd` (M), `M(q)`,
//! `C + g` (in `data`), `q, qd`. Out: joint torques (N).
//!
//! With the acceleration `xi_2 = -K_qd qd - alpha grad G` and, where the law uses it as a
//! torque, `t = D_n xi_2` (units, see [`crate::config`]):
//! 4. `tau = M (J+ y + (I - J+ J) xi_2) + C + g = M (J^T A^-1 (y - J xi_2) + xi_2) + C + g`
//! 5. `tau = M J+ y + C + g + (I - J+ J) t = M J^T A^-1 y + C + g + t - J^T A^-1 J t`
//!
//! Controller 5 never needs `M^-1`, which makes it the most robust to an inaccurate `M`;
//! its price is the task-space leak `J M^-1 (I - J+ J) t` of the null-space torque.
use crate::config::Config;
use crate::joint;
use crate::nullspace::{tau_null, xi2};
use crate::pinv::{pinv_mul, DampedCholesky};
use fpu_real::Real;
use nalgebra::{SMatrix, SVector};
use rbd_dynamics::Data;

/// Controller 4.
pub(crate) fn c4<T: Real, const N: usize, const M: usize>(
    cfg: &Config<T, N>,
    data: &Data<T, N>,
    J: &SMatrix<T, M, N>,
    A: &DampedCholesky<T, M>,
    y: &SVector<T, M>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> SVector<T, N> {
    let xi = xi2(cfg, q, qd);
    let qdd = pinv_mul(J, A, &(y - J * xi)) + xi;
    joint::torque(data, &qdd)
}

/// Controller 5.
pub(crate) fn c5<T: Real, const N: usize, const M: usize>(
    cfg: &Config<T, N>,
    data: &Data<T, N>,
    J: &SMatrix<T, M, N>,
    A: &DampedCholesky<T, M>,
    y: &SVector<T, M>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> SVector<T, N> {
    let xi = tau_null(cfg, q, qd);
    let qdd = pinv_mul(J, A, y);
    joint::torque(data, &qdd) + xi - pinv_mul(J, A, &(J * xi))
}
