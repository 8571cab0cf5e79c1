//! The null-space objective and the projectors of SPEC secs. 2 and 3, applied in rank-`M`
//! form (never as N x N matrices).
//!
//! - `grad G = K_w (q - q_rest)`, `h = -alpha grad G`, `hdot = -alpha K_w qd` (SPEC eq. 5),
//!   with the joint-limit criterion `G_L` of [`crate::limits_objective`] instead of or added
//!   to the posture's as the [`Objective`] says (`hdot = -alpha (K_w + H_L) qd` then),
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
use crate::config::NullSpace;
use crate::limits_objective::{JointLimits, NullObjective};
use crate::pinv::{pinv_mul, DampedCholesky};
use fpu_real::Real;
use nalgebra::{SMatrix, SVector};

/// The null-space objective of a tick: the posture's parameters, which criterion, the
/// limits' parameters (read only for [`NullObjective::Limits`] and [`NullObjective::Both`]).
#[derive(Clone, Copy, Debug)]
pub struct Objective<'a, T: Real, const N: usize> {
    /// `alpha`, `K_w`, `q_rest`, `K_qd` and the rest of the posture objective.
    pub null: &'a NullSpace<T, N>,
    /// Which criterion.
    pub kind: NullObjective,
    /// The limit criterion's parameters.
    pub limits: &'a JointLimits<T, N>,
}

/// `grad G = K_w (q - q_rest)` (the posture alone).
#[inline]
pub fn grad_G<T: Real, const N: usize>(ns: &NullSpace<T, N>, q: &SVector<T, N>) -> SVector<T, N> {
    ns.kw.component_mul(&(q - ns.q_rest))
}

/// `grad G` of the objective `o`: the posture's, the limits', or their sum.
#[inline]
pub fn grad<T: Real, const N: usize>(o: &Objective<'_, T, N>, q: &SVector<T, N>) -> SVector<T, N> {
    match o.kind {
        NullObjective::Posture => grad_G(o.null, q),
        NullObjective::Limits => o.limits.gradient(q),
        NullObjective::Both => grad_G(o.null, q) + o.limits.gradient(q),
    }
}

/// `d/dt grad G` along `qd`: `K_w qd`, `H_L qd` or their sum.
#[inline]
fn grad_dot<T: Real, const N: usize>(
    o: &Objective<'_, T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> SVector<T, N> {
    match o.kind {
        NullObjective::Posture => o.null.kw.component_mul(qd),
        NullObjective::Limits => o.limits.hessian_mul(q, qd),
        NullObjective::Both => o.null.kw.component_mul(qd) + o.limits.hessian_mul(q, qd),
    }
}

/// `h = -alpha grad G`.
#[inline]
pub fn h<T: Real, const N: usize>(o: &Objective<'_, T, N>, q: &SVector<T, N>) -> SVector<T, N> {
    -grad(o, q) * o.null.alpha
}

/// `hdot = -alpha d/dt grad G` (`-alpha K_w qd` for the posture: `K_w` constant).
#[inline]
pub fn h_dot<T: Real, const N: usize>(
    o: &Objective<'_, T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> SVector<T, N> {
    -grad_dot(o, q, qd) * o.null.alpha
}

/// `xi_2 = qdd_0 = -K_qd qd - alpha grad G` (an acceleration, controllers 4 and 8).
#[inline]
pub fn xi2<T: Real, const N: usize>(
    o: &Objective<'_, T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> SVector<T, N> {
    -o.null.kqd.component_mul(qd) - grad(o, q) * o.null.alpha
}

/// `tau_null = D_n xi_2` of controller 6 (`D_n` = `null.osc_inertia`) or 7
/// (`null.inertia`).
#[inline]
pub fn tau_null<T: Real, const N: usize>(
    inertia: &SVector<T, N>,
    o: &Objective<'_, T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> SVector<T, N> {
    inertia.component_mul(&xi2(o, q, qd))
}

/// `tau_null = d xi_2` of controller 5, `d` = `null.kinematic_inertia`.
#[inline]
pub fn tau_null_kinematic<T: Real, const N: usize>(
    o: &Objective<'_, T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> SVector<T, N> {
    xi2(o, q, qd) * o.null.kinematic_inertia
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
            alpha_velocity: 2.0,
            kw: Vector3::new(1.0, 2.0, 3.0),
            q_rest: Vector3::new(0.5, 0.0, -1.0),
            kn: 1.0,
            kqd: Vector3::repeat(1.0),
            inertia: Vector3::repeat(1.0),
            osc_inertia: Vector3::repeat(1.0),
            kinematic_inertia: 1.0,
        };
        let q = Vector3::new(1.0, 1.0, 1.0);
        let limits = JointLimits::none();
        let o = Objective { null: &ns, kind: NullObjective::Posture, limits: &limits };
        assert_eq!(grad_G(&ns, &q), Vector3::new(0.5, 2.0, 6.0));
        assert_eq!(h(&o, &q), Vector3::new(-1.0, -4.0, -12.0));
        assert_eq!(h_dot(&o, &q, &Vector3::new(1.0, -1.0, 0.5)), Vector3::new(-2.0, 4.0, -3.0));
        // Limits [-1, 1] on every joint, zones 0.3: joint 0 at 1 is 0.3 into its upper zone,
        // g = 1 * 0.3^2 / 0.6 = 0.15; with the posture the two add.
        let limits = JointLimits {
            q_min: Vector3::repeat(-1.0),
            q_max: Vector3::repeat(1.0),
            zone: Vector3::repeat(0.3),
            weight: Vector3::repeat(1.0),
        };
        let both = Objective { kind: NullObjective::Both, limits: &limits, ..o };
        let g =
            grad(&both, &Vector3::new(1.0, 0.0, -1.0)) - grad_G(&ns, &Vector3::new(1.0, 0.0, -1.0));
        assert!((g - Vector3::new(0.15, 0.0, -0.15)).norm() < 1e-15, "{g}");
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
