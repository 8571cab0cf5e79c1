//! Controllers 7 and 8: dynamical decoupling (SPEC sec. 3).
//!
//! In: `J` (M x N), [`WeightedInverse`] (`X = M^-1 J^T`, factor of `B = J M^-1 J^T`),
//! `y = xdd_r - Jdot qd` (M), `M`, `C + g`, the factor of `M`, `q, qd`. Out: torques (N).
//!
//! With the acceleration `qdd_0 = -K_qd qd - alpha grad G`, the torque
//! `tau_null = D_n qdd_0` (units, see [`crate::config`]) and `M Jbar = J^T B^-1`:
//! 7. `tau = M Jbar y + C + g + (I - J^T Jbar^T) tau_null
//!        = C + g + tau_null + J^T B^-1 (y - J M^-1 tau_null)`
//! 8. `tau = M (Jbar y + (I - Jbar J) qdd_0) + C + g = M qdd_0 + C + g + J^T B^-1 (y - J qdd_0)`
use crate::joint;
use crate::law::LawInput;
use crate::nullspace::{tau_null, xi2};
use crate::pinv::pinv_mul;
use fpu_real::Real;
use nalgebra::SVector;

/// Controller 7.
pub(crate) fn c7<T: Real, const N: usize, const M: usize, D>(
    x: &mut LawInput<T, N, M, D>,
    y: &SVector<T, M>,
) -> SVector<T, N> {
    let (J, W) = (x.J, x.W);
    let tau_null = tau_null(&x.cfg.null.inertia, &x.objective, x.q, x.qd);
    let z = x.mass.solve(&tau_null);
    x.data.nle + tau_null + pinv_mul(J, &W.B, &(y - J * z))
}

/// Controller 8.
pub(crate) fn c8<T: Real, const N: usize, const M: usize, D>(
    x: &mut LawInput<T, N, M, D>,
    y: &SVector<T, M>,
) -> SVector<T, N> {
    let (J, W) = (x.J, x.W);
    let qdd_0 = xi2(&x.objective, x.q, x.qd);
    joint::torque(x.data, &qdd_0) + pinv_mul(J, &W.B, &(y - J * qdd_0))
}
