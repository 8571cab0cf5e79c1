//! In-place Cholesky factorisation `A = L L^T` and solves for the large (P x P, e.g. 77 x 77)
//! identification matrices (Golub & Van Loan, *Matrix Computations*, 4th ed., alg. 4.2.1,
//! row-oriented).
//!
//! In: a symmetric `K x K` array (only the lower triangle, diagonal included, is read). Out:
//! `L` in that lower triangle (the strict upper triangle is left as it was), or
//! [`NotPositiveDefinite`] on the first pivot that is not positive and finite. Plain
//! `[[f64; K]; K]` rather than nalgebra matrices so that the factor can overwrite its input:
//! one 47 KB array for P = 77 instead of two, which matters on a microcontroller.
use fpu_real::Real;
use rbd_dynamics::NotPositiveDefinite;

/// A dense square `f64` array, row-major: `a[row][col]`.
pub type Square<const K: usize> = [[f64; K]; K];

/// Overwrites the lower triangle of `a` with its Cholesky factor `L`.
pub fn factor_in_place<const K: usize>(a: &mut Square<K>) -> Result<(), NotPositiveDefinite> {
    // Index loops rather than iterator chains: this is the hot loop of the fits, and plain
    // loops stay fast in unoptimised (test) builds too.
    for i in 0..K {
        for j in 0..=i {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            if i == j {
                // Written so that NaN fails too.
                if s > 0.0 && s.is_finite() {
                    a[i][i] = s.root();
                } else {
                    return Err(NotPositiveDefinite { pivot: i });
                }
            } else {
                a[i][j] = s / a[j][j];
            }
        }
    }
    Ok(())
}

/// Solves `L L^T x = b` in place, `L` the lower triangle written by [`factor_in_place`].
pub fn solve_in_place<const K: usize>(L: &Square<K>, x: &mut [f64; K]) {
    for i in 0..K {
        let mut s = x[i];
        for k in 0..i {
            s -= L[i][k] * x[k];
        }
        x[i] = s / L[i][i];
    }
    for i in (0..K).rev() {
        let mut s = x[i];
        for k in (i + 1)..K {
            s -= L[k][i] * x[k];
        }
        x[i] = s / L[i][i];
    }
}

/// `y = A x` for a full square array.
pub fn mat_vec<const K: usize>(A: &Square<K>, x: &[f64; K]) -> [f64; K] {
    let mut y = [0.0; K];
    for i in 0..K {
        let mut s = 0.0;
        for j in 0..K {
            s += A[i][j] * x[j];
        }
        y[i] = s;
    }
    y
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
    use super::*;

    #[test]
    fn factors_and_solves_a_hand_computed_case() {
        // A = L L^T with L = [[2, 0, 0], [1, 3, 0], [-1, 2, 1]].
        let mut a = [[4.0, 2.0, -2.0], [2.0, 10.0, 5.0], [-2.0, 5.0, 6.0]];
        let a0 = a;
        factor_in_place(&mut a).unwrap();
        let L = [[2.0, 0.0, 0.0], [1.0, 3.0, 0.0], [-1.0, 2.0, 1.0]];
        for i in 0..3 {
            for j in 0..=i {
                assert!((a[i][j] - L[i][j]).abs() < 1e-14, "L[{i}][{j}] = {}", a[i][j]);
            }
        }
        let x_true = [1.0, -2.0, 0.5];
        let mut x = mat_vec(&a0, &x_true);
        solve_in_place(&a, &mut x);
        for (x, t) in x.iter().zip(&x_true) {
            assert!((x - t).abs() < 1e-13);
        }
    }

    #[test]
    fn refuses_indefinite_and_nan() {
        let mut a = [[1.0, 2.0], [2.0, 1.0]];
        assert_eq!(factor_in_place(&mut a), Err(NotPositiveDefinite { pivot: 1 }));
        let mut a = [[f64::NAN, 0.0], [0.0, 1.0]];
        assert_eq!(factor_in_place(&mut a), Err(NotPositiveDefinite { pivot: 0 }));
    }
}
