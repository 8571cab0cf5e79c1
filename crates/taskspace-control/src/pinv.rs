//! Damped pseudo-inverse through a Cholesky factor of the small Gram matrix (SPEC sec. 6).
//!
//! In: `J` (M x N, M = 3 or 6 task rows) and the Gram matrix `A = J J^T` (M x M). Out: a
//! factor of `A + lambda^2 I` whose solves give `J+ x = J^T (J J^T + lambda^2 I)^-1 x`
//! without forming an inverse, and whether damping was active; and ([`WeightedInverse`])
//! the pieces of the inertia-weighted inverse `Jbar`, damped alike.
//!
//! Damping (Nakamura and Hanafusa 1986; Maciejewski and Klein 1988):
//! `lambda^2 = (1 - (s / eps)^2) lambda_max^2` for `s < eps`, zero otherwise, so `lambda`
//! rises continuously from 0 at `s = eps` to `lambda_max` at `s = 0` (also taken when `A`
//! does not factor at all, as at an exactly singular posture). `s` estimates the smallest
//! singular value `sigma_min` of `J` from the Cholesky factor `A = L L^T` without an
//! eigen-decomposition: `s = 1 / |L^-1|_F`. Since `sigma_min = 1 / |L^-1|_2` and
//! `|L^-1|_2 <= |L^-1|_F <= sqrt(M) |L^-1|_2`, it brackets `sigma_min / sqrt(M) <= s <=
//! sigma_min` and is a smooth function of `J`. (The smallest diagonal entry of `L`, the
//! other cheap candidate, only bounds `sigma_min` from above and can stay large at a
//! near-singular posture: the test arm has `sigma_min = 0.01` with every `L_ii > 0.05`.)
use crate::config::Damping;
use fpu_real::Real;
use nalgebra::{SMatrix, SVector};
use rbd_dynamics::Cholesky;

/// `J J^T` (M x M), computed as a symmetric matrix.
pub fn gram<T: Real, const M: usize, const N: usize>(J: &SMatrix<T, M, N>) -> SMatrix<T, M, M> {
    let mut A = SMatrix::<T, M, M>::zeros();
    gram_into(J, &mut A);
    A
}

/// `A = J J^T` written in place (every entry). Accumulated column by column of `J`, one
/// rank-one update `J_k J_k^T` of the lower triangle at a time: each entry sums its products
/// in the order `k = 0..N` (the bits of a row-times-row dot product), while the columns are
/// read contiguously and the triangle can stay in registers.
pub fn gram_into<T: Real, const M: usize, const N: usize>(
    J: &SMatrix<T, M, N>,
    A: &mut SMatrix<T, M, M>,
) {
    *A = SMatrix::zeros();
    for k in 0..N {
        let c = J.fixed_view::<M, 1>(0, k);
        for i in 0..M {
            for j in 0..=i {
                A[(i, j)] += c[i] * c[j];
            }
        }
    }
    for i in 0..M {
        for j in 0..i {
            A[(j, i)] = A[(i, j)];
        }
    }
}

/// `1 / |L^-1|_F` of a Cholesky factor (see the module docs): `L^-1` by forward
/// substitution on the identity, `K^3 / 6` products.
pub fn inv_frobenius<T: Real, const K: usize>(c: &Cholesky<T, K>) -> T {
    let L = &c.L;
    let mut sum = T::zero();
    for col in 0..K {
        let mut x = [T::zero(); K];
        for i in col..K {
            let mut v = if i == col { T::one() } else { T::zero() };
            for k in col..i {
                v -= L[(i, k)] * x[k];
            }
            x[i] = v * c.inv_diag[i];
            sum += x[i] * x[i];
        }
    }
    T::one() / sum.root()
}

/// The Cholesky factor of `A + lambda^2 I`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DampedCholesky<T: Real, const K: usize> {
    /// Factor of the (damped) Gram matrix.
    pub chol: Cholesky<T, K>,
    /// The damping `lambda^2` added to the diagonal (zero when undamped).
    pub lambda2: T,
    /// The estimate `s` of the smallest singular value of `J` (zero if `A` did not factor).
    pub sigma_min: T,
}

impl<T: Real, const K: usize> DampedCholesky<T, K> {
    /// Factors `A = J J^T`, damping it as in the module docs; `None` if even the damped
    /// matrix does not factor (non-finite `A`, or `lambda_max = 0` at a singular posture).
    pub fn factor(A: &SMatrix<T, K, K>, d: &Damping<T>) -> Option<Self> {
        let mut f = Self::default();
        f.refactor(A, d).then_some(f)
    }

    /// [`Self::factor`] in place; `false` (and `self` not to be used) where that is `None`.
    pub fn refactor(&mut self, A: &SMatrix<T, K, K>, d: &Damping<T>) -> bool {
        let s = match self.chol.refactor(A) {
            Ok(()) => {
                let s = inv_frobenius(&self.chol);
                if s >= d.eps {
                    self.lambda2 = T::zero();
                    self.sigma_min = s;
                    return true;
                }
                s
            }
            Err(_) => T::zero(),
        };
        let r = s / d.eps;
        self.lambda2 = (T::one() - r * r) * d.lambda_max * d.lambda_max;
        self.sigma_min = s;
        let mut Ad = *A;
        for i in 0..K {
            Ad[(i, i)] += self.lambda2;
        }
        self.chol.refactor(&Ad).is_ok()
    }

    /// Whether damping is active.
    #[inline]
    pub fn is_damped(&self) -> bool {
        self.lambda2 > T::zero()
    }

    /// `(G + lambda^2 I)^-1 b`.
    #[inline]
    pub fn solve(&self, b: &SVector<T, K>) -> SVector<T, K> {
        self.chol.solve(b)
    }
}

/// `J+ x = J^T A^-1 x` (N) for the factor `A` of `J J^T` (or `J^T B^-1 x` for that of
/// `B = J M^-1 J^T`). Every control law uses it, some several times: out of line, it is
/// one copy in flash instead of a fully unrolled one per use.
#[inline(never)]
pub fn pinv_mul<T: Real, const M: usize, const N: usize>(
    J: &SMatrix<T, M, N>,
    A: &DampedCholesky<T, M>,
    x: &SVector<T, M>,
) -> SVector<T, N> {
    J.tr_mul(&A.solve(x))
}

/// `J+ = J^T A^-1` as a matrix (N x M); only for numerical differentiation and tests.
pub fn pinv<T: Real, const M: usize, const N: usize>(
    J: &SMatrix<T, M, N>,
    A: &DampedCholesky<T, M>,
) -> SMatrix<T, N, M> {
    A.chol.solve_mat(J).transpose()
}

/// The pieces of `Jbar = M^-1 J^T (J M^-1 J^T)^-1`: `X = M^-1 J^T` (N x M, by Cholesky
/// solves with `M`) and the factor of `B = J X = Lambda^-1` (M x M).
///
/// Damping follows the kinematics: `B` is damped exactly when `J J^T` is, with the same
/// `lambda^2` carried into each task row's own units, `B + lambda^2 diag(B_ii / A_ii)`
/// (`A = J J^T`; `B_ii / A_ii` is the inverse effective inertia along row i), so that a
/// row of metres and a row of radians are damped alike. Were `B` damped on its own
/// pivots, the spread of link inertias (a light wrist next to a heavy shoulder) would
/// trigger damping at regular postures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WeightedInverse<T: Real, const N: usize, const M: usize> {
    /// `X = M^-1 J^T`.
    pub X: SMatrix<T, N, M>,
    /// Factor of `J M^-1 J^T` (damped like `A`); its `lambda2` is the kinematic `lambda^2`.
    pub B: DampedCholesky<T, M>,
}

impl<T: Real, const N: usize, const M: usize> Default for WeightedInverse<T, N, M> {
    fn default() -> Self {
        Self { X: SMatrix::zeros(), B: DampedCholesky::default() }
    }
}

impl<T: Real, const N: usize, const M: usize> WeightedInverse<T, N, M> {
    /// From the Cholesky factor of `M`, `J` and the damped factor of `A = J J^T`; `None` if
    /// `B` does not factor even with the full damping `lambda_max`.
    pub fn new(
        Mchol: &Cholesky<T, N>,
        J: &SMatrix<T, M, N>,
        A: &DampedCholesky<T, M>,
        d: &Damping<T>,
    ) -> Option<Self> {
        let mut w = Self::default();
        w.update(Mchol, J, A, d).then_some(w)
    }

    /// [`Self::new`] in place; `false` (and `self` not to be used) where that is `None`.
    pub fn update(
        &mut self,
        Mchol: &Cholesky<T, N>,
        J: &SMatrix<T, M, N>,
        A: &DampedCholesky<T, M>,
        d: &Damping<T>,
    ) -> bool {
        for c in 0..M {
            let mut x = SVector::<T, N>::from_fn(|k, _| J[(c, k)]);
            Mchol.solve_in_place(&mut x);
            self.X.set_column(c, &x);
        }
        let mut B = SMatrix::<T, M, M>::zeros();
        for i in 0..M {
            for j in 0..=i {
                let mut s = T::zero();
                for k in 0..N {
                    s += J[(i, k)] * self.X[(k, j)];
                }
                B[(i, j)] = s;
                B[(j, i)] = s;
            }
        }
        let mut damped = |lambda2: T| {
            let mut Bd = B;
            // Undamped (the usual case): no row norms to form.
            if lambda2 > T::zero() {
                for i in 0..M {
                    let a_ii = J.row(i).norm_squared();
                    let scale = if a_ii > T::zero() { B[(i, i)] / a_ii } else { T::one() };
                    Bd[(i, i)] += lambda2 * scale;
                }
            }
            self.B.lambda2 = lambda2;
            self.B.sigma_min = A.sigma_min;
            self.B.chol.refactor(&Bd).is_ok()
        };
        // A (numerically) singular B at an undamped posture: fall back to full damping.
        damped(A.lambda2) || damped(d.lambda_max * d.lambda_max)
    }

    /// `Jbar x = X B^-1 x` (N).
    #[inline]
    pub fn jbar_mul(&self, x: &SVector<T, M>) -> SVector<T, N> {
        self.X * self.B.solve(x)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use nalgebra::{Matrix2x3, Vector2, Vector3};

    const D: Damping<f64> = Damping { eps: 0.1, lambda_max: 0.2 };

    #[test]
    fn undamped_pinv_of_a_hand_example() {
        // J = [[1, 0, 0], [0, 2, 0]]: J+ = [[1, 0], [0, 1/2], [0, 0]].
        let J = Matrix2x3::new(1.0, 0.0, 0.0, 0.0, 2.0, 0.0);
        let A = DampedCholesky::factor(&gram(&J), &D).unwrap();
        assert!(!A.is_damped());
        let x = pinv_mul(&J, &A, &Vector2::new(3.0, 4.0));
        assert!((x - Vector3::new(3.0, 2.0, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn singular_value_estimate_brackets_sigma_min() {
        // J = diag(1, sigma): L = diag(1, sigma), |L^-1|_F^2 = 1 + 1/sigma^2.
        for sigma in [1.0f64, 0.5, 0.1, 1e-3] {
            let J = Matrix2x3::new(1.0, 0.0, 0.0, 0.0, sigma, 0.0);
            let A =
                DampedCholesky::factor(&gram(&J), &Damping { eps: 1e-9, lambda_max: 0.0 }).unwrap();
            let s = A.sigma_min;
            assert!((s - 1.0 / (1.0 + 1.0 / (sigma * sigma)).sqrt()).abs() < 1e-15);
            assert!(s <= sigma && s >= sigma / 2f64.sqrt());
        }
        // Rows (1, 0, 0) and (1, 0.01, 0): L = [[1, 0], [1, 0.01]], L^-1 = [[1, 0], [-100, 100]]:
        // min L_ii = 0.01 overestimates sigma_min = 0.00707; s = 1 / sqrt(1 + 2 100^2) does not.
        let J = Matrix2x3::new(1.0, 0.0, 0.0, 1.0, 0.01, 0.0);
        let A = DampedCholesky::factor(&gram(&J), &Damping { eps: 1e-9, lambda_max: 0.0 }).unwrap();
        assert!((A.sigma_min - 1.0 / (1.0f64 + 2e4).sqrt()).abs() < 1e-12);
        let sv = J.singular_values().min();
        assert!(A.sigma_min <= sv && A.sigma_min >= sv / 2f64.sqrt());
    }

    #[test]
    fn damping_rises_continuously_to_lambda_max() {
        // J = diag(1, sigma); s(sigma) = 1 / sqrt(1 + 1/sigma^2);
        // lambda^2 = (1 - (s/eps)^2) lambda_max^2 below eps.
        let at = |sigma: f64| {
            let J = Matrix2x3::new(1.0, 0.0, 0.0, 0.0, sigma, 0.0);
            DampedCholesky::factor(&gram(&J), &D).unwrap().lambda2
        };
        let s = |sigma: f64| 1.0 / (1.0 + 1.0 / (sigma * sigma)).sqrt();
        assert_eq!(at(0.2), 0.0);
        let r = s(0.05) / 0.1;
        assert!((at(0.05) - (1.0 - r * r) * 0.04).abs() < 1e-15);
        // Continuous at the threshold (s = eps at sigma = 0.1005...).
        let sigma_eps = 1.0 / (1.0 / 0.01 - 1.0f64).sqrt();
        assert!(at(sigma_eps * 0.99999) < 1e-6 && at(sigma_eps * 1.00001) == 0.0);
        // Exactly singular: the undamped factor fails, lambda = lambda_max.
        assert!((at(0.0) - 0.04).abs() < 1e-15);
        let J = Matrix2x3::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let A = DampedCholesky::factor(&gram(&J), &D).unwrap();
        // Damped least squares: the singular direction gets zero, the other 1/(1 + l^2).
        let x = pinv_mul(&J, &A, &Vector2::new(1.0, 1.0));
        assert!((x - Vector3::new(1.0 / 1.04, 0.0, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn refactoring_in_place_forgets_the_previous_posture() {
        // A damped (singular) factor, then a regular one in the same storage: no damping
        // left over, equal to a fresh factor.
        let singular = Matrix2x3::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let regular = Matrix2x3::new(1.0, 0.0, 0.0, 0.0, 2.0, 0.0);
        let mut A = DampedCholesky::factor(&gram(&singular), &D).unwrap();
        assert!(A.is_damped());
        assert!(A.refactor(&gram(&regular), &D));
        assert_eq!(A, DampedCholesky::factor(&gram(&regular), &D).unwrap());
        assert!(!A.is_damped());
        // The same for the weighted inverse (M = diag(1, 2, 3)).
        let M = Cholesky::factor(&nalgebra::Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)))
            .unwrap();
        let As = DampedCholesky::factor(&gram(&singular), &D).unwrap();
        let mut W = WeightedInverse::new(&M, &singular, &As, &D).unwrap();
        assert!(W.B.is_damped());
        assert!(W.update(&M, &regular, &A, &D));
        assert_eq!(W, WeightedInverse::new(&M, &regular, &A, &D).unwrap());
        // X = M^-1 J^T: column 1 of J^T is (0, 2, 0), so X[(1, 1)] = 2 / 2.
        assert!((W.X[(1, 1)] - 1.0).abs() < 1e-15 && !W.B.is_damped());
    }

    #[test]
    fn no_damping_and_singular_fails() {
        let J = Matrix2x3::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let d = Damping { eps: 0.1, lambda_max: 0.0 };
        assert!(DampedCholesky::factor(&gram(&J), &d).is_none());
        let bad = Matrix2x3::new(f64::NAN, 0.0, 0.0, 0.0, 1.0, 0.0);
        assert!(DampedCholesky::factor(&gram(&bad), &D).is_none());
    }
}
