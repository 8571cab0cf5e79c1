//! Controller 6: Gauss / operational-space control (Khatib 1987; SPEC sec. 3).
//!
//! In: `J` (M x N), [`WeightedInverse`] (`X = M^-1 J^T`, factor of `B = J M^-1 J^T =
//! Lambda^-1`), `y = xdd_r - Jdot qd` (M), `C + g`, the factor of `M`, `q, qd`. Out: joint
//! torques (N).
//!
//! `F = Lambda xdd_r + mu + p`, `tau = J^T F + (I - J^T Jbar^T) tau_null`, i.e.
//! `tau = M Jbar (y + J M^-1 (C + g)) + (I - J^T Jbar^T) tau_null`. With `M Jbar = J^T B^-1`
//! and `Jbar^T = B^-1 X^T` this is
//! `tau = tau_null + J^T B^-1 (y + J M^-1 (C + g - tau_null))`: one solve with `M`, one with
//! `B`. `C + g` reaches the joints only through the task space.
use crate::law::LawInput;
use crate::nullspace::tau_null;
use crate::pinv::pinv_mul;
use fpu_real::Real;
use nalgebra::SVector;

/// Controller 6.
pub(crate) fn c6<T: Real, const N: usize, const M: usize, D>(
    x: &mut LawInput<T, N, M, D>,
    y: &SVector<T, M>,
) -> SVector<T, N> {
    let (J, W) = (x.J, x.W);
    let tau_null = tau_null(&x.cfg.null.osc_inertia, &x.objective, x.q, x.qd);
    let z = x.mass.solve(&(x.data.nle - tau_null));
    tau_null + pinv_mul(J, &W.B, &(y + J * z))
}
