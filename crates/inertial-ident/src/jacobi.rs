//! Eigenvalues of a symmetric matrix by the cyclic Jacobi method (Golub & Van Loan, *Matrix
//! Computations*, 4th ed., sec. 8.5, algs. 8.5.1 and 8.5.3; update formulas as in Rutishauser
//! 1966).
//!
//! In: a symmetric `K x K` array (overwritten: it converges to the diagonal of eigenvalues).
//! Out: [`Eigenvalues`], ascending, and whether the off-diagonal mass fell below
//! `1e-15 ||A||_F` within the sweep budget. Fixed size and allocation-free, accurate to
//! `~eps ||A||` in every eigenvalue; used for 3 x 3 inertias, 4 x 4 pseudo-inertias, `M(q)`
//! and the 77 x 77 `Y^T Y` (about ten sweeps of `K^3` operations each).
use crate::chol::Square;
use fpu_real::Real;

/// Sweep budget: Jacobi converges quadratically, typically in 6 to 10 sweeps.
const MAX_SWEEPS: usize = 40;

/// Eigenvalues of a symmetric matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eigenvalues<const K: usize> {
    /// Ascending (NaN last).
    pub values: [f64; K],
    /// Whether the iteration converged (false for non-finite input).
    pub converged: bool,
    /// Sweeps used.
    pub sweeps: usize,
}

impl<const K: usize> Eigenvalues<K> {
    /// The smallest eigenvalue (`NaN` for `K = 0`).
    pub fn min(&self) -> f64 {
        self.values.first().copied().unwrap_or(f64::NAN)
    }

    /// The largest eigenvalue (`NaN` for `K = 0`).
    pub fn max(&self) -> f64 {
        self.values.last().copied().unwrap_or(f64::NAN)
    }

    /// Numerical rank: the number of eigenvalues above `rel_tol` times the largest magnitude.
    pub fn rank(&self, rel_tol: f64) -> usize {
        let scale = self.values.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        self.values.iter().filter(|&&x| x > rel_tol * scale).count()
    }
}

fn off_and_norm<const K: usize>(a: &Square<K>) -> (f64, f64) {
    let (mut off, mut all) = (0.0, 0.0);
    for (i, row) in a.iter().enumerate() {
        for (j, x) in row.iter().enumerate() {
            all += x * x;
            if i != j {
                off += x * x;
            }
        }
    }
    (off.root(), all.root())
}

/// Eigenvalues of the symmetric `a` (destroyed).
pub fn eigenvalues_in_place<const K: usize>(a: &mut Square<K>) -> Eigenvalues<K> {
    let mut converged = false;
    let mut sweeps = 0;
    let finite = a.iter().flatten().all(|x| x.is_finite());
    while finite && sweeps < MAX_SWEEPS {
        let (off, norm) = off_and_norm(a);
        if off <= 1e-15 * norm {
            converged = true;
            break;
        }
        sweeps += 1;
        for p in 0..K {
            for q in (p + 1)..K {
                let apq = a[p][q];
                if apq == 0.0 {
                    continue;
                }
                // The smaller root t = tan(angle) of t^2 + 2 tau t - 1 = 0 zeroes a[p][q].
                let tau = (a[q][q] - a[p][p]) / (2.0 * apq);
                let r = (1.0 + tau * tau).root();
                let t = if tau >= 0.0 { 1.0 / (tau + r) } else { -1.0 / (r - tau) };
                let c = 1.0 / (1.0 + t * t).root();
                let s = t * c;
                a[p][p] -= t * apq;
                a[q][q] += t * apq;
                a[p][q] = 0.0;
                a[q][p] = 0.0;
                for r in 0..K {
                    if r != p && r != q {
                        let (arp, arq) = (a[r][p], a[r][q]);
                        a[r][p] = c * arp - s * arq;
                        a[p][r] = a[r][p];
                        a[r][q] = s * arp + c * arq;
                        a[q][r] = a[r][q];
                    }
                }
            }
        }
    }
    let mut values = [f64::NAN; K];
    for (i, v) in values.iter_mut().enumerate() {
        *v = a[i][i];
    }
    values.sort_unstable_by(f64::total_cmp);
    Eigenvalues { values, converged, sweeps }
}

/// Eigenvalues of a symmetric matrix given by value (copied: meant for small `K`).
pub fn eigenvalues<const K: usize>(a: &Square<K>) -> Eigenvalues<K> {
    let mut w = *a;
    eigenvalues_in_place(&mut w)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
    use super::*;

    #[test]
    fn hand_computed_2x2_and_3x3() {
        // [[2, 1], [1, 2]] has eigenvalues 1 and 3.
        let e = eigenvalues(&[[2.0, 1.0], [1.0, 2.0]]);
        assert!(e.converged);
        assert!((e.values[0] - 1.0).abs() < 1e-15 && (e.values[1] - 3.0).abs() < 1e-15);
        // Tridiagonal [2 -1 0; -1 2 -1; 0 -1 2]: 2 - sqrt 2, 2, 2 + sqrt 2.
        let e = eigenvalues(&[[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 2.0]]);
        let s = 2.0_f64.sqrt();
        for (x, t) in e.values.iter().zip([2.0 - s, 2.0, 2.0 + s]) {
            assert!((x - t).abs() < 1e-14, "{x} vs {t}");
        }
        assert_eq!(e.rank(1e-12), 3);
    }

    #[test]
    fn matches_nalgebra_on_a_random_symmetric_matrix() {
        let mut seed = 7_u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut a = [[0.0; 12]; 12];
        for i in 0..12 {
            for j in 0..=i {
                a[i][j] = rnd();
                a[j][i] = a[i][j];
            }
        }
        let m = nalgebra::SMatrix::<f64, 12, 12>::from_fn(|i, j| a[i][j]);
        let mut reference: [f64; 12] = m.symmetric_eigenvalues().into();
        reference.sort_unstable_by(f64::total_cmp);
        let e = eigenvalues(&a);
        assert!(e.converged);
        for (x, r) in e.values.iter().zip(&reference) {
            assert!((x - r).abs() < 1e-13, "{x} vs {r}");
        }
    }

    #[test]
    fn non_finite_input_is_reported() {
        let e = eigenvalues(&[[1.0, f64::NAN], [f64::NAN, 1.0]]);
        assert!(!e.converged);
    }
}
