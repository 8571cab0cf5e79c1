//! The sign changes of a polynomial's Bernstein coefficients on `[-1, 1]`: how many roots it
//! can have there.
//!
//! Input: the monomial coefficients `c` (increasing powers of `u`) of a polynomial of degree
//! `n <= 6` and a margin `zero` (the caller's threshold for a value that counts as a root).
//! Output: the number `V` of sign changes of its Bernstein coefficients `b_k`, when every
//! `|b_k|` exceeds `zero` plus a bound of the conversion's rounding. With `u = 2 t - 1`,
//! `p(u) = sum_k b_k B_k(t)` in the Bernstein basis `B_k(t) = C(n, k) t^k (1 - t)^(n - k)`
//! of `[0, 1]`, and the number of roots in the interval, with multiplicity, is at most `V`
//! and of its parity (Descartes' rule of signs in the Bernstein form). So `V = 0`: no root;
//! `V = 1`: exactly one, simple. Neither has a near-tangency that the root isolation would
//! take for a double root: `p - p(x)` for a `|p(x)| <= zero` shifts every `b_k` by `p(x)`
//! (the `B_k` sum to one), keeps their signs, and would need `V >= 2` for a double root at
//! `x`. Cost: `O(n^2)` flops, against the derivatives' root cascade of [`crate::poly`] it
//! saves for the families whose residual has no root or one.
//!
//! Reference: R. T. Farouki, V. T. Rajan, "On the numerical condition of polynomials in
//! Bernstein form", Computer Aided Geometric Design 4, 1987 (the basis conversion); J. M.
//! Lane, R. F. Riesenfeld, "Bounds on a polynomial", BIT 21, 1981 (the rule of signs in the
//! Bernstein form).
use fpu_real::Real;

/// The binomial coefficients `C(n, k)` (row `n <= 6`), as integers.
const BINOMIAL: [[u32; 7]; 7] = [
    [1, 0, 0, 0, 0, 0, 0],
    [1, 1, 0, 0, 0, 0, 0],
    [1, 2, 1, 0, 0, 0, 0],
    [1, 3, 3, 1, 0, 0, 0],
    [1, 4, 6, 4, 1, 0, 0],
    [1, 5, 10, 10, 5, 1, 0],
    [1, 6, 15, 20, 15, 6, 1],
];

/// The number of sign changes of the Bernstein coefficients of the polynomial `c` of degree
/// `n` (at most 6) on `[-1, 1]`, when every coefficient is beyond `zero` (plus the rounding
/// bound) in absolute value; `None` when one is not.
pub fn sign_changes<T: Real>(c: &[T; 7], n: usize, zero: T) -> Option<usize> {
    let n = n.min(6);
    // q(t) = p(2 t - 1): a Taylor shift by -1 (repeated synthetic division), then the powers
    // of 2 and the division by C(n, i) of the Bernstein conversion.
    // The loops run to the fixed size and skip the powers above `n` (bounds known at compile
    // time, so no index can be out of range).
    let mut q = *c;
    for i in 0..6 {
        for k in (i..6).rev() {
            if k < n {
                q[k] -= q[k + 1];
            }
        }
    }
    let row = BINOMIAL[n];
    let (mut two_i, mut size) = (T::one(), T::zero());
    for i in 0..7 {
        if i <= n {
            q[i] = q[i] * two_i / T::from_count(row[i]);
            two_i *= T::c(2.0);
            size += q[i].abs();
        }
    }
    // b_k = sum_{i <= k} C(k, i) q_i: the binomial transform, by rows of Pascal's triangle.
    for r in 1..7 {
        for k in (r..7).rev() {
            if k <= n {
                q[k] += q[k - 1];
            }
        }
    }
    let margin = zero + T::c(4096.0) * T::EPS * size;
    let mut changes = 0;
    for (&b, &next) in q.iter().zip(q.iter().skip(1)).take(n) {
        if !(b.abs() > margin) {
            return None;
        }
        changes += usize::from((b < T::zero()) != (next < T::zero()));
    }
    q.get(n).is_some_and(|b| b.abs() > margin).then_some(changes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_changes_of_simple_polynomials() {
        let z = [0.0; 7];
        let with = |c: &[f64]| {
            let mut x = z;
            x[..c.len()].copy_from_slice(c);
            x
        };
        // 2 + u^2: positive on [-1, 1].
        assert_eq!(sign_changes(&with(&[2.0, 0.0, 1.0]), 2, 1e-12), Some(0));
        // u^2 - 0.25: roots at +-0.5 (b = -0.25, -1.25, 0.75).
        assert_eq!(sign_changes(&with(&[-0.25, 0.0, 1.0]), 2, 1e-12), Some(2));
        // (u - 1.5)^6 > 0 on [-1, 1] (b_k = 2.5^(6-k) 0.5^k), and within a margin of 0.1.
        let c = [11.390625, -45.5625, 75.9375, -67.5, 33.75, -9.0, 1.0];
        assert_eq!(sign_changes(&c, 6, 1e-6), Some(0));
        assert_eq!(sign_changes(&c, 6, 0.1), None);
        // A single root just inside the interval: u - 0.999.
        assert_eq!(sign_changes(&with(&[-0.999, 1.0]), 1, 1e-12), Some(1));
        // -(2 + u^4) < 0 (b = -3, -1, -3, -1, -3); for -(1 + u^4) they touch zero.
        assert_eq!(sign_changes(&with(&[-2.0, 0.0, 0.0, 0.0, -1.0]), 4, 1e-12), Some(0));
        assert_eq!(sign_changes(&with(&[-1.0, 0.0, 0.0, 0.0, -1.0]), 4, 1e-12), None);
    }
}
