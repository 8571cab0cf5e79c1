//! Controllers 4 and 5: simplified acceleration-based control (SPEC sec. 3).
//!
//! In: `J` (M x N) and the factor of `A = J J^T`, `y = xdd_r - Jdot qd` (M), `M(q)`,
//! `C + g` (in `data`), `q, qd`. Out: joint torques (N).
//!
//! With the acceleration `xi_2 = -K_qd qd - alpha grad G` and, where the law uses it as a
//! torque, `t = d xi_2` (units, see [`crate::config`]):
//! 4. `tau = M (J+ y + (I - J+ J) xi_2) + C + g = M (J^T A^-1 (y - J xi_2) + xi_2) + C + g`
//! 5. `tau = M J+ y + C + g + (I - J+ J) t = M J^T A^-1 y + C + g + t - J^T A^-1 J t`
//!
//! Controller 5 never needs `M^-1`, which makes it the most robust to an inaccurate `M`;
//! its price is the task-space leak `J M^-1 (I - J+ J) t` of the null-space torque.
use crate::joint;
use crate::law::LawInput;
use crate::nullspace::{tau_null_kinematic, xi2};
use crate::pinv::pinv_mul;
use fpu_real::Real;
use nalgebra::SVector;

/// Controller 4.
pub(crate) fn c4<T: Real, const N: usize, const M: usize, D>(
    x: &mut LawInput<T, N, M, D>,
    y: &SVector<T, M>,
) -> SVector<T, N> {
    let (J, A, q, qd) = (x.J, x.A, x.q, x.qd);
    let xi = xi2(&x.objective, q, qd);
    let qdd = pinv_mul(J, A, &(y - J * xi)) + xi;
    joint::torque(x.data, &qdd)
}

/// Controller 5.
pub(crate) fn c5<T: Real, const N: usize, const M: usize, D>(
    x: &mut LawInput<T, N, M, D>,
    y: &SVector<T, M>,
) -> SVector<T, N> {
    let (J, A, q, qd) = (x.J, x.A, x.q, x.qd);
    let xi = tau_null_kinematic(&x.objective, q, qd);
    let qdd = pinv_mul(J, A, y);
    joint::torque(x.data, &qdd) + xi - pinv_mul(J, A, &(J * xi))
}
