//! The fastest modes of the joint-space and null-space loops at one posture: the `mu` that
//! [`crate::margin`] checks.
//!
//! In: `M` (N x N, positive definite), a gain inertia `D` (N, kg m^2) or the position rows
//! `J_p` of the end-effector Jacobian (3 x N, world frame). Out: a [`Mode`], its `mu` and the
//! joint that moves most in it:
//! - [`joint`]: `lambda_max(M^-1 D)` (dimensionless), the loop `tau = -D (...)` of
//!   controllers 1, 2 and of the safe torque;
//! - [`null`]: the larger of `lambda_max(M^-1 (I - J+ J))` (controller 5's kinematic
//!   projection) and `lambda_max(M^-1 - X B^-1 X^T)`, `X = M^-1 J^T`, `B = J X` (controllers
//!   6, 7: the dynamically consistent one) (1/kg m^2), with the position rows, whose null
//!   space contains that of the full task: the null-space torque `d xi_2` of 5-7 has the
//!   modes `d mu`;
//!
//! Each `lambda_max` is a power iteration on a matrix similar to a symmetric positive
//! semi-definite one (`D^1/2 M^-1 D^1/2`, `P M^-1 P`), so its eigenvalues are real and
//! non-negative; 200 steps from the all-ones vector. `None` where `M` (or `J J^T`) is not
//! positive definite or the iteration gives no finite number.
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

/// The null-space mode of controllers 5-7 (module docs).
pub fn null<T: Real, const N: usize>(
    M: &SMatrix<T, N, N>,
    Jp: &SMatrix<T, 3, N>,
) -> Option<Mode<T>> {
    let chol = Cholesky::factor(M).ok()?;
    let A = Cholesky::factor(&(Jp * Jp.transpose())).ok()?;
    let project = |x: &SVector<T, N>| x - Jp.transpose() * A.solve(&(Jp * x));
    let kinematic = power(|x| project(&chol.solve(&project(x))))?;
    let X = chol.solve_mat(&Jp.transpose());
    let B = Cholesky::factor(&(Jp * X)).ok()?;
    let consistent = power(|x| chol.solve(x) - X * B.solve(&(X.transpose() * x)))?;
    Some(if consistent.mu > kinematic.mu { consistent } else { kinematic })
}
