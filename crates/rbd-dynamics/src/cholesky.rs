//! Cholesky factorisation `A = L L^T` of a small symmetric positive-definite matrix and solves
//! with it (Golub & Van Loan, *Matrix Computations*, 4th ed., alg. 4.2.1 and sec. 3.1).
//!
//! In: `A` (K x K, symmetric; only the lower triangle is read). Out: `L` (lower triangular)
//! with the reciprocals `1 / L_ii`, or [`NotPositiveDefinite`] when a pivot is not positive
//! and finite: an estimated `M` that is indefinite is reported, never square-rooted into NaN.
//! Solves are forward and backward substitution by multiplications only (a division costs
//! several multiplications on a Cortex-M4F); no inverse is ever formed.
//! [`Cholesky::refactor`] overwrites a factor in place, so a control tick that keeps its
//! factors in a preallocated workspace never moves them.
use fpu_real::Real;
use nalgebra::{SMatrix, SVector};

/// The factorisation failed at this (0-based) pivot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NotPositiveDefinite {
    /// Index of the first non-positive (or non-finite) pivot.
    pub pivot: usize,
}

/// `L` with `A = L L^T`, and `1 / L_ii`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cholesky<T: Real, const K: usize> {
    /// Lower-triangular factor (upper triangle is zero).
    pub L: SMatrix<T, K, K>,
    /// `1 / L_ii`.
    pub inv_diag: SVector<T, K>,
}

impl<T: Real, const K: usize> Default for Cholesky<T, K> {
    /// The factor of the identity.
    fn default() -> Self {
        Self { L: SMatrix::identity(), inv_diag: SVector::repeat(T::one()) }
    }
}

impl<T: Real, const K: usize> Cholesky<T, K> {
    /// Factors `a`; fails on the first pivot that is not strictly positive and finite.
    pub fn factor(a: &SMatrix<T, K, K>) -> Result<Self, NotPositiveDefinite> {
        let mut c = Self::default();
        c.refactor(a)?;
        Ok(c)
    }

    /// Factors `a` into `self` (the upper triangle stays zero); on failure `self` holds a
    /// partial factor, not to be used.
    pub fn refactor(&mut self, a: &SMatrix<T, K, K>) -> Result<(), NotPositiveDefinite> {
        let L = &mut self.L;
        for j in 0..K {
            let mut d = a[(j, j)];
            // Loops over `0..K` with a mask rather than `0..j`: constant trip counts, which the
            // compiler unrolls completely (same operations in the same order).
            for k in 0..K {
                if k < j {
                    d -= L[(j, k)] * L[(j, k)];
                }
            }
            if !d.positive_finite() {
                return Err(NotPositiveDefinite { pivot: j });
            }
            let l_jj = d.root();
            let inv = T::one() / l_jj;
            L[(j, j)] = l_jj;
            self.inv_diag[j] = inv;
            for i in 0..K {
                if i > j {
                    let mut s = a[(i, j)];
                    for k in 0..K {
                        if k < j {
                            s -= L[(i, k)] * L[(j, k)];
                        }
                    }
                    L[(i, j)] = s * inv;
                }
            }
        }
        Ok(())
    }

    /// The smallest diagonal entry of `L` (its square is the smallest pivot of `A`).
    pub fn min_diag(&self) -> T {
        let mut m = T::max_value().unwrap_or_else(T::one);
        for i in 0..K {
            if self.L[(i, i)] < m {
                m = self.L[(i, i)];
            }
        }
        m
    }

    /// Solves `A x = b` in place.
    pub fn solve_in_place(&self, x: &mut SVector<T, K>) {
        let L = &self.L;
        for i in 0..K {
            let mut s = x[i];
            for k in 0..i {
                s -= L[(i, k)] * x[k];
            }
            x[i] = s * self.inv_diag[i];
        }
        for i in (0..K).rev() {
            let mut s = x[i];
            for k in (i + 1)..K {
                s -= L[(k, i)] * x[k];
            }
            x[i] = s * self.inv_diag[i];
        }
    }

    /// `A^-1 b`.
    #[inline]
    pub fn solve(&self, b: &SVector<T, K>) -> SVector<T, K> {
        let mut x = *b;
        self.solve_in_place(&mut x);
        x
    }

    /// `A^-1 B` column by column.
    pub fn solve_mat<const C: usize>(&self, b: &SMatrix<T, K, C>) -> SMatrix<T, K, C> {
        let mut x = *b;
        for c in 0..C {
            let mut col: SVector<T, K> = x.column(c).into();
            self.solve_in_place(&mut col);
            x.set_column(c, &col);
        }
        x
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn refactor_reuses_a_factor_after_a_failure() {
        // A = [[4, 2, 0], [2, 5, 1], [0, 1, 2]]: L = [[2, 0, 0], [1, 2, 0], [0, 1/2, sqrt(7)/2]].
        let a = Matrix3::new(4.0, 2.0, 0.0, 2.0, 5.0, 1.0, 0.0, 1.0, 2.0);
        let mut c = Cholesky::factor(&(Matrix3::identity() * 9.0)).unwrap();
        assert_eq!(c.refactor(&-a), Err(NotPositiveDefinite { pivot: 0 }));
        c.refactor(&a).unwrap();
        let h = 7f64.sqrt() / 2.0;
        let L = Matrix3::new(2.0, 0.0, 0.0, 1.0, 2.0, 0.0, 0.0, 0.5, h);
        assert!((c.L - L).abs().max() < 1e-15, "upper triangle stays zero");
        assert!((c.inv_diag - Vector3::new(0.5, 0.5, 1.0 / h)).abs().max() < 1e-15);
        assert_eq!(c, Cholesky::factor(&a).unwrap());
        // A x = (2, -1, 3) for x = (1, -1, 2).
        assert!(
            (c.solve(&Vector3::new(2.0, -1.0, 3.0)) - Vector3::new(1.0, -1.0, 2.0)).norm() < 1e-14
        );
    }
}
