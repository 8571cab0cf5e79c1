//! Every root on an interval of a residual that is a polynomial of known degree.
//!
//! Input: the residual `f` (the end position of a profile family as a function of its free
//! parameter, which is a polynomial of degree `d <= 6` in it: [`crate::step1`]), the interval
//! `[lo, hi]`. Output: its real roots there, increasing. Instead of sampling `f` densely,
//! it is interpolated at the `d + 1` Chebyshev points of the interval (exact for such a
//! polynomial up to rounding; the Lebesgue constant of these points is below 3), converted
//! from the Chebyshev to the monomial basis in `u = (x - mid) / half`, and the roots of the
//! polynomial are isolated by those of its derivatives (each derivative's roots cut the
//! interval into pieces on which the next lower one is monotone, so a piece holds a root
//! exactly when its end values differ in sign; a tangency is taken where the value at an
//! extremum is within rounding of zero). Each root is polished on `f` itself by secant
//! steps ([`crate::roots::polish`]), which removes the interpolation's rounding. A
//! non-finite value of `f` at a node falls back to the sampled search ([`crate::roots`]).
//! A polynomial whose Bernstein coefficients show no root or exactly one
//! ([`crate::bernstein`]) skips the isolation (one bracketed solve for the one).
//! Cost: `d + 1` evaluations of `f` plus a few per root, instead of dozens.
//!
//! Reference: L. N. Trefethen, *Approximation Theory and Approximation Practice*, SIAM,
//! 2013, ch. 3 and 18 (Chebyshev interpolation, roots); the isolation by derivatives is
//! Rolle's theorem; D. Berscheid, T. Kröger, RSS 2021, sec. IV-B (the residuals are
//! polynomials: the reference solves them in closed form and polishes by Newton steps).
use crate::bernstein::sign_changes;
use crate::roots::{polish, roots_graded};
use fpu_real::Real;

/// The largest degree handled.
pub const MAX_DEGREE: usize = 6;
const M: usize = MAX_DEGREE + 1;

/// `cos(pi / n)` for `n = 1..=6`.
const COS_PI_OVER: [f64; M] = [
    1.0,
    -1.0,
    0.0,
    0.5,
    core::f64::consts::FRAC_1_SQRT_2,
    0.809_016_994_374_947_4,
    0.866_025_403_784_438_6,
];

/// Up to `K` roots of `f` (a polynomial of degree `degree` on `[lo, hi]`), increasing,
/// written to `out`; returns how many.
pub fn poly_roots<T: Real, const K: usize>(
    f: impl Fn(T) -> T,
    lo: T,
    hi: T,
    degree: usize,
    out: &mut [T; K],
) -> usize {
    let n = degree.clamp(1, MAX_DEGREE);
    if !(lo < hi) || !lo.finite() || !hi.finite() {
        return 0;
    }
    let (two, half) = (T::c(2.0), T::c(0.5));
    let (mid, rad) = (half * (lo + hi), half * (hi - lo));
    // cos(i pi / n), i = 0..2n, by the Chebyshev recurrence.
    let mut cos = [T::zero(); 2 * M];
    cos[0] = T::one();
    cos[1] = T::c(COS_PI_OVER.get(n).copied().unwrap_or(0.0));
    for i in 2..2 * n {
        cos[i] = two * cos[1] * cos[i - 1] - cos[i - 2];
    }
    let mut vals = [T::zero(); M];
    let mut scale = T::zero();
    for (i, v) in vals.iter_mut().enumerate().take(n + 1) {
        *v = f(mid + rad * cos[i]);
        if !v.finite() {
            return roots_graded(f, lo, hi, 32, false, out);
        }
        if v.abs() > scale {
            scale = v.abs();
        }
    }
    let mono = monomial(&chebyshev(&vals, &cos, n), n);
    let zero = T::c(256.0) * T::EPS * scale;
    let mut us = [T::zero(); M];
    let count = match sign_changes(&mono, n, zero) {
        Some(0) => 0,
        Some(1) => {
            // Exactly one simple root: one bracketed solve on the whole interval.
            let mut d1 = [T::zero(); M];
            for (i, (x, &y)) in d1.iter_mut().zip(mono.iter().skip(1)).enumerate() {
                *x = T::from_count(i as u32 + 1) * y;
            }
            let p = |u: T| horner(&mono, n, u);
            let dp = |u: T| horner(&d1, n.saturating_sub(1), u);
            us[0] = newton(&p, &dp, -T::one(), p(-T::one()), T::one());
            1
        }
        _ => isolate(&mono, n, zero, &mut us),
    };
    let mut k = 0;
    for &u in us.iter().take(count) {
        if let Some(slot) = out.get_mut(k) {
            *slot = polish(&f, mid + rad * u, rad);
            k += 1;
        }
    }
    k
}

/// The Chebyshev coefficients of the interpolant of `vals` at `cos(i pi / n)`.
fn chebyshev<T: Real>(vals: &[T; M], cos: &[T; 2 * M], n: usize) -> [T; M] {
    let half = T::c(0.5);
    let mut a = [T::zero(); M];
    let inv = T::c(2.0) / T::from_count(n as u32);
    for (k, ak) in a.iter_mut().enumerate().take(n + 1) {
        let mut s = T::zero();
        for (i, &v) in vals.iter().enumerate().take(n + 1) {
            let w = if i == 0 || i == n { half } else { T::one() };
            s += w * v * cos[(k * i) % (2 * n)];
        }
        *ak = if k == 0 || k == n { half * inv * s } else { inv * s };
    }
    a
}

/// The monomial coefficients (increasing powers) of the Chebyshev series `a` of degree `n`.
fn monomial<T: Real>(a: &[T; M], n: usize) -> [T; M] {
    let two = T::c(2.0);
    let (mut prev, mut cur) = ([T::zero(); M], [T::zero(); M]);
    prev[0] = T::one();
    cur[1] = T::one();
    let mut c = [T::zero(); M];
    c[0] = a[0];
    for k in 1..M {
        if k > n {
            break;
        }
        // T_k has powers up to k.
        for i in 0..=k {
            c[i] += a[k] * cur[i];
        }
        // T_{k+1} = 2 u T_k - T_{k-1}.
        let mut next = [T::zero(); M];
        next[0] = -prev[0];
        for i in 1..M {
            next[i] = two * cur[i - 1] - prev[i];
        }
        (prev, cur) = (cur, next);
    }
    c
}

/// The coefficients of every derivative of the polynomial `c`: row `k` holds the `k`-th
/// derivative's.
fn derivatives<T: Real>(c: &[T; M]) -> [[T; M]; M] {
    let mut d = [[T::zero(); M]; M];
    let mut r = *c;
    for row in d.iter_mut() {
        *row = r;
        let mut next = [T::zero(); M];
        for (i, (x, &y)) in next.iter_mut().zip(r.iter().skip(1)).enumerate() {
            *x = T::from_count(i as u32 + 1) * y;
        }
        r = next;
    }
    d
}

/// The polynomial `c` of degree `n` at `u` (Horner).
fn horner<T: Real>(c: &[T; M], n: usize, u: T) -> T {
    let mut s = T::zero();
    let mut i = n.min(MAX_DEGREE) + 1;
    while i > 0 {
        i -= 1;
        s = s * u + c[i];
    }
    s
}

/// The roots in `[-1, 1]` of the polynomial `c` of degree `n`, increasing, into `out`; a
/// value within `zero` of zero at an extremum counts as a (double) root.
fn isolate<T: Real>(c: &[T; M], n: usize, zero: T, out: &mut [T; M]) -> usize {
    // Roots of the derivative of order `n - 1` (linear), then of each lower order in turn.
    let d = derivatives(c);
    let none = [T::zero(); M];
    let row = |k: usize| d.get(k).unwrap_or(&none);
    let mut crit = [T::zero(); M];
    let mut count = 0;
    for order in (0..n).rev() {
        let p = |u: T| horner(row(order), n - order, u);
        let dp = |u: T| horner(row(order + 1), n - order - 1, u);
        let mut found = [T::zero(); M];
        let mut k = 0;
        let mut put = |x: T| {
            if let Some(slot) = found.get_mut(k) {
                *slot = x;
                k += 1;
            }
        };
        let (mut a, mut pa) = (-T::one(), p(-T::one()));
        if pa == T::zero() {
            put(a);
        }
        for i in 0..=count {
            let b = if i < count { crit.get(i).copied().unwrap_or(T::one()) } else { T::one() };
            let pb = p(b);
            if pb == T::zero() {
                put(b);
            } else if pa != T::zero() && (pa < T::zero()) != (pb < T::zero()) {
                put(newton(&p, &dp, a, pa, b));
            } else if order == 0 && i < count && pb.abs() <= zero {
                put(b);
            }
            (a, pa) = (b, pb);
        }
        crit = found;
        count = k;
    }
    *out = crit;
    count
}

/// The root of `p` in `[a, b]` where `p` changes sign once (`p(a) = pa`):
/// Newton steps with the derivative `dp`, a bisection step whenever one leaves the bracket,
/// until a step is below `sqrt(eps)` (the interval is `[-1, 1]`, so the tolerance is
/// absolute): the convergence is quadratic, so the step after it would be below `eps`.
fn newton<T: Real>(p: &impl Fn(T) -> T, dp: &impl Fn(T) -> T, mut a: T, pa: T, mut b: T) -> T {
    let (half, tol) = (T::c(0.5), T::EPS.root());
    let neg_at_a = pa < T::zero();
    let mut x = half * (a + b);
    for _ in 0..60 {
        let px = p(x);
        if px == T::zero() || !px.finite() {
            return x;
        }
        if (px < T::zero()) == neg_at_a {
            a = x;
        } else {
            b = x;
        }
        let mut next = x - px / dp(x);
        if !(next > a && next < b) {
            next = half * (a + b);
        }
        let step = next - x;
        x = next;
        if step.abs() <= tol || b - a <= tol {
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn product(rs: &[f64], x: f64) -> f64 {
        rs.iter().fold(1.0, |p, r| p * (x - r))
    }

    #[test]
    fn every_root_of_a_quartic_and_a_sextic() {
        let rs = [-0.7, 0.1, 0.5, 0.9];
        let mut out = [0.0; 8];
        let n = poly_roots(|x| 3.0 * product(&rs, x), -1.0, 2.0, 4, &mut out);
        assert_eq!(n, 4, "{out:?}");
        for (x, r) in out.iter().zip(rs) {
            assert!((x - r).abs() < 1e-14, "{x} vs {r}");
        }
        // A close pair (1e-4 apart) and roots outside the interval, degree 6.
        let rs = [0.3, 0.3001, 1.2, -3.0, 5.0, 7.5];
        let n = poly_roots(|x| product(&rs, x), 0.0, 2.0, 6, &mut out);
        assert_eq!(n, 3, "{out:?}");
        for (x, r) in out.iter().zip([0.3, 0.3001, 1.2]) {
            assert!((x - r).abs() < 1e-12, "{x} vs {r}");
        }
    }

    #[test]
    fn a_double_root_and_no_root() {
        let mut out = [0.0; 8];
        let n = poly_roots(|x: f64| (x - 0.25).powi(2) * (x + 4.0), -1.0, 1.0, 3, &mut out);
        assert!(n >= 1 && (out[0] - 0.25).abs() < 1e-6, "{n} {out:?}");
        assert_eq!(poly_roots(|x: f64| x * x + 1.0, -1.0, 1.0, 2, &mut out), 0);
        assert_eq!(poly_roots(|x: f64| x, 1.0, -1.0, 1, &mut out), 0, "empty interval");
        // A non-finite residual falls back to the sampled search.
        let n =
            poly_roots(|x: f64| if x < 0.0 { f64::NAN } else { x - 0.5 }, -1.0, 1.0, 1, &mut out);
        assert!(n == 1 && (out[0] - 0.5).abs() < 1e-12, "{n} {out:?}");
    }
}
