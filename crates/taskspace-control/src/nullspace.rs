//! The null-space objective and the projectors of SPEC secs. 2 and 3, applied in rank-`M`
//! form (never as N x N matrices).
//!
//! - `grad G = K_w (q - q_rest)`, `h = -alpha grad G`, `hdot = -alpha K_w qd` (SPEC eq. 5),
//!   with the joint-limit criterion `G_L` of [`crate::limits_objective`] instead of or added
//!   to the posture's as the [`Objective`] says (`hdot = -alpha (K_w + H_L) qd` then; the
//!   velocity level of controllers 1, 2 scales the sum of both, [`grad_velocity`]),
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

/// `grad G` of `o` for the velocity-level null space of controllers 1 and 2: [`grad`], but
/// for [`NullObjective::Both`] the sum scaled on each joint by `max(K_w, k) / (K_w + k)`
/// (`k` the limit weight; 1/2 with the rule of [`JointLimits::from_limits`]), so that the
/// sum is never stiffer than the stiffer of its two parts alone (module docs of
/// [`crate::limits_objective`]). Posture and limits alone are [`grad`] bit for bit.
#[inline]
pub fn grad_velocity<T: Real, const N: usize>(
    o: &Objective<'_, T, N>,
    q: &SVector<T, N>,
) -> SVector<T, N> {
    match o.kind {
        NullObjective::Both => {
            let g = grad_G(o.null, q) + o.limits.gradient(q);
            let (kw, k) = (&o.null.kw, &o.limits.weight);
            SVector::from_fn(|i, _| {
                let sum = kw[i] + k[i];
                // Both weights zero: the sum is zero too, and stays so.
                let s = if sum > T::zero() { kw[i].max(k[i]) / sum } else { T::one() };
                g[i] * s
            })
        }
        _ => grad(o, q),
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
    fn velocity_level_sum_is_never_stiffer_than_either_part() {
        let ns = NullSpace {
            alpha: 50.0,
            alpha_velocity: 50.0,
            kw: Vector3::new(1.0, 2.0, 0.0),
            q_rest: Vector3::new(-0.9, 0.0, 0.0),
            kn: 1.0,
            kqd: Vector3::repeat(1.0),
            inertia: Vector3::repeat(1.0),
            osc_inertia: Vector3::repeat(1.0),
            kinematic_inertia: 1.0,
        };
        let (lo, hi) = (Vector3::repeat(-1.0), Vector3::repeat(1.0));
        let limits = JointLimits::from_limits(&lo, &hi, &Vector3::new(1.0, 2.0, 1.0)).unwrap();
        let o = Objective { null: &ns, kind: NullObjective::Both, limits: &limits };
        // Rest posture inside joint 0's lower zone: the sum's slope there reaches 2 K_w; the
        // velocity level's is at most the stiffer part's (joint 2: no posture, limits alone).
        let (mut worst, h) = (0.0f64, 1e-6);
        for i in 0..=600 {
            let q = Vector3::repeat(-1.2 + 0.004 * f64::from(i));
            let dq = Vector3::repeat(h);
            let slope = (grad_velocity(&o, &(q + dq)) - grad_velocity(&o, &(q - dq))) / (2.0 * h);
            let full = (grad(&o, &(q + dq)) - grad(&o, &(q - dq))) / (2.0 * h);
            for j in 0..3 {
                let cap = ns.kw[j].max(limits.weight[j]);
                assert!(slope[j] <= cap * (1.0 + 1e-6), "{q} {j}: {}", slope[j]);
                worst = worst.max(full[j] / cap);
            }
        }
        assert!(worst > 1.9, "the plain sum reaches twice the stiffness: {worst}");
        // Posture and limits alone are the plain gradient, bit for bit.
        let q = Vector3::new(-0.95, 0.9, 0.99);
        for kind in [NullObjective::Posture, NullObjective::Limits] {
            let alone = Objective { kind, ..o };
            assert_eq!(grad_velocity(&alone, &q), grad(&alone, &q));
        }
        // Both still pushes away from the limit: below the rest angle, in the zone, the
        // gradient is negative (q rises).
        assert!(grad_velocity(&o, &Vector3::new(-0.95, 0.0, 0.0))[0] < 0.0);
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
