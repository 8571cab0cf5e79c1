//! Whether a polynomial keeps one sign on `[-1, 1]`, from its Bernstein coefficients.
//!
//! Input: the monomial coefficients `c` (increasing powers of `u`) of a polynomial of degree
//! `n <= 6` and a margin `zero` (the caller's threshold for a value that counts as a root).
//! Output: whether `|p(u)| > zero` with one sign for every `u` in `[-1, 1]`, so that the
//! polynomial has no root there, not even a near-tangency the root isolation would take.
//! With `u = 2 t - 1`, `p(u) = sum_k b_k B_k(t)` in the Bernstein basis `B_k(t) = C(n, k)
//! t^k (1 - t)^(n - k)` of `[0, 1]`; the `B_k` are non-negative and sum to one, so `p` lies
//! between the smallest and the largest `b_k` (the convex-hull property). The answer is
//! "yes" when every `b_k` exceeds `zero` plus a bound of the conversion's rounding, all of
//! one sign; "no" is not a claim that a root exists (the caller then isolates the roots).
//! Cost: `O(n^2)` flops, against the derivatives' root cascade of [`crate::poly`] it saves
//! for the families whose residual has no root (most of them).
//!
//! Reference: R. T. Farouki, V. T. Rajan, "On the numerical condition of polynomials in
//! Bernstein form", Computer Aided Geometric Design 4, 1987 (the basis conversion, the
//! convex-hull bound); J. M. Lane, R. F. Riesenfeld, "Bounds on a polynomial", BIT 21, 1981.
use fpu_real::Real;

/// `C(6, k)`, and the rows below by `C(n, k)` (`n <= 6`) as integers.
const BINOMIAL: [[u32; 7]; 7] = [
    [1, 0, 0, 0, 0, 0, 0],
    [1, 1, 0, 0, 0, 0, 0],
    [1, 2, 1, 0, 0, 0, 0],
    [1, 3, 3, 1, 0, 0, 0],
    [1, 4, 6, 4, 1, 0, 0],
    [1, 5, 10, 10, 5, 1, 0],
    [1, 6, 15, 20, 15, 6, 1],
];

/// Whether the polynomial `c` of degree `n` (at most 6) is above `zero` in absolute value,
/// of one sign, on all of `[-1, 1]`.
pub fn one_sign<T: Real>(c: &[T; 7], n: usize, zero: T) -> bool {
    let n = n.min(6);
    // q(t) = p(2 t - 1): a Taylor shift by -1 (repeated synthetic division), then the powers
    // of 2 and the division by C(n, i) of the Bernstein conversion.
    let mut q = *c;
    for i in 0..n {
        for k in (i..n).rev() {
            if let (Some(&hi), Some(&lo)) = (q.get(k + 1), q.get(k)) {
                if let Some(x) = q.get_mut(k) {
                    *x = lo - hi;
                }
            }
        }
    }
    let row = BINOMIAL.get(n).copied().unwrap_or([1; 7]);
    let (mut two_i, mut size) = (T::one(), T::zero());
    for (qi, &cn) in q.iter_mut().zip(row.iter()).take(n + 1) {
        *qi = *qi * two_i / T::from_count(cn);
        two_i *= T::c(2.0);
        size += qi.abs();
    }
    // b_k = sum_{i <= k} C(k, i) q_i: the binomial transform, by rows of Pascal's triangle.
    for r in 1..=n {
        for k in (r..=n).rev() {
            if let (Some(&prev), Some(x)) = (q.get(k - 1), q.get(k)) {
                let sum = *x + prev;
                if let Some(y) = q.get_mut(k) {
                    *y = sum;
                }
            }
        }
    }
    let (mut lo, mut hi) = (q[0], q[0]);
    for &b in q.iter().take(n + 1) {
        lo = if b < lo { b } else { lo };
        hi = if b > hi { b } else { hi };
    }
    let margin = zero + T::c(64.0) * T::EPS * T::c(64.0) * size;
    lo > margin || hi < -margin
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signs_of_simple_polynomials() {
        // 2 + u^2: positive on [-1, 1].
        assert!(one_sign(&[2.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0], 2, 1e-12));
        // u^2 - 0.25: roots at +-0.5.
        assert!(!one_sign(&[-0.25, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0], 2, 1e-12));
        // (u - 1.5)^6 > 0 on [-1, 1] (smallest value 0.5^6 at u = 1), and below the margin.
        let c = [11.390625, -45.5625, 75.9375, -67.5, 33.75, -9.0, 1.0];
        assert!(one_sign(&c, 6, 1e-6));
        assert!(!one_sign(&c, 6, 0.1), "0.5^6 is within a margin of 0.1");
        // A root just inside the interval: u - 0.999.
        assert!(!one_sign(&[-0.999, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0], 1, 1e-12));
        // -(2 + u^4) < 0 (Bernstein coefficients -3, -1, -3, -1, -3); for -(1 + u^4) they
        // touch zero, so the bound makes no claim (a false "no" only costs the isolation).
        assert!(one_sign(&[-2.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0], 4, 1e-12));
        assert!(!one_sign(&[-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0], 4, 1e-12));
    }
}
