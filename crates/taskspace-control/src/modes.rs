//! The fastest modes of the joint-space and null-space loops at one posture: the `mu` that
//! [`crate::margin`] checks.
//!
//! In: `M` (N x N, positive definite), a gain inertia `D` (N, kg m^2) or the position rows
//! `J_p` of the end-effector Jacobian (3 x N, world frame). Out: a [`Mode`], its `mu` and the
//! joint that moves most in it:
//! - [`joint`]: `lambda_max(M^-1 D)` (dimensionless), the loop `tau = -D (...)` of
//!   controllers 1, 2 and of the safe torque;
//! - [`null_kinematic`]: `lambda_max(P M^-1 P)`, `P = I - J+ J` (1/kg m^2), the null-space
//!   torque `d P xi_2` of controller 5 (modes `d mu`);
//! - [`null_consistent`]: `lambda_max((M^-1 - X B^-1 X^T) D)`, `X = M^-1 J^T`, `B = J X`
//!   (dimensionless for a gain inertia `D`), the dynamically consistent null-space torque
//!   `(I - J^T Jbar^T) D xi_2` of controllers 6 and 7, whose joint accelerations are
//!   `(M^-1 - X B^-1 X^T) D xi_2`.
//!
//! Both use the position rows, whose null space contains that of the full task. Each
//! `lambda_max` is a power iteration on a matrix similar to a symmetric positive
//! semi-definite one (`D^1/2 M^-1 D^1/2`, `P M^-1 P`, `D^1/2 (M^-1 - X B^-1 X^T) D^1/2`), so
//! its eigenvalues are real and non-negative; 200 steps from the all-ones vector. `None`
//! where `M` (or `J J^T`) is not positive definite or the iteration gives no finite number.
use fpu_real::Real;
use nalgebra::{SMatrix, SVector};
use rbd_dynamics::Cholesky;

/// A mode: its `mu` and the joint that moves most in it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mode<T> {
    /// The eigenvalue.
    pub mu: T,
    /// The index of the eigenvector's largest entry (0-based).
    pub joint: usize,
}

/// The dominant eigenvalue of the operator `apply` by power iteration.
fn power<T: Real, const N: usize>(
    mut apply: impl FnMut(&SVector<T, N>) -> SVector<T, N>,
) -> Option<Mode<T>> {
    let mut x = SVector::<T, N>::repeat(T::one());
    let mut mu = T::zero();
    for _ in 0..200 {
        let y = apply(&x);
        // `root` is the FPU's square root; nalgebra's `norm` would link a software one.
        let norm = y.norm_squared().root();
        if !norm.finite() {
            return None;
        }
        if !(norm > T::zero()) {
            return Some(Mode { mu: T::zero(), joint: 0 });
        }
        mu = norm / x.norm_squared().root();
        x = y / norm;
    }
    Some(Mode { mu, joint: x.iamax() })
}

/// `lambda_max(M^-1 D)`.
pub fn joint<T: Real, const N: usize>(M: &SMatrix<T, N, N>, d: &SVector<T, N>) -> Option<Mode<T>> {
    let chol = Cholesky::factor(M).ok()?;
    power(|x| chol.solve(&d.component_mul(x)))
}

/// The null-space mode of controller 5 (module docs).
pub fn null_kinematic<T: Real, const N: usize>(
    M: &SMatrix<T, N, N>,
    Jp: &SMatrix<T, 3, N>,
) -> Option<Mode<T>> {
    let chol = Cholesky::factor(M).ok()?;
    let A = Cholesky::factor(&(Jp * Jp.transpose())).ok()?;
    let project = |x: &SVector<T, N>| x - Jp.transpose() * A.solve(&(Jp * x));
    power(|x| project(&chol.solve(&project(x))))
}

/// The null-space mode of controllers 6 and 7 with the gain inertia `d` (module docs).
pub fn null_consistent<T: Real, const N: usize>(
    M: &SMatrix<T, N, N>,
    Jp: &SMatrix<T, 3, N>,
    d: &SVector<T, N>,
) -> Option<Mode<T>> {
    let chol = Cholesky::factor(M).ok()?;
    let X = chol.solve_mat(&Jp.transpose());
    let B = Cholesky::factor(&(Jp * X)).ok()?;
    power(|x| {
        let t = d.component_mul(x);
        chol.solve(&t) - X * B.solve(&(X.transpose() * t))
    })
}
