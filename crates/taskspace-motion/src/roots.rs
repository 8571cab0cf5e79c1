//! All sign changes of a scalar function on an interval, each refined to machine precision.
//!
//! The interval `[lo, hi]` is cut into `n` equal pieces; a piece whose end values differ in
//! sign (or one that ends on an exact zero) is refined by regula falsi (Illinois variant)
//! until the bracket is a few ulps wide, in `f32` and `f64` alike; a piece with one end
//! outside the function's domain (a non-finite value) first has the domain's edge located
//! by bisection, and is searched up to it; a sample where `|f|` dips towards zero between
//! neighbours of its sign is searched (golden section) for a crossing, which gives two
//! close roots (the pair that splits off a double root, e.g. a stretched family just above
//! its minimum duration).
//! The residuals it serves (a profile's end position as a function of one free parameter)
//! are smooth rational functions of low degree, so `n` pieces of a few dozen find every
//! simple root and the dips find the close pairs; an exact double root is found only when
//! the search lands on it, which costs at most one of two coinciding profiles.
//!
//! Reference: W. H. Press et al., *Numerical Recipes*, 3rd ed., 2007, sec. 9.1-9.2 (bracketing,
//! bisection, false position); M. Dowell, P. Jarratt, "A modified regula falsi method", BIT 11, 1971
//! (the Illinois variant).
use fpu_real::Real;

/// Up to `K` roots of `f` on `[lo, hi]` from `n` pieces, in increasing order, written to
/// `out`; returns how many. Non-finite values of `f` never bracket a root.
pub fn roots<T: Real, const K: usize>(
    f: impl Fn(T) -> T,
    lo: T,
    hi: T,
    n: u32,
    out: &mut [T; K],
) -> usize {
    roots_graded(f, lo, hi, n, false, out)
}

/// [`roots`] with the pieces graded when `graded`: the `i`-th sample at
/// `lo + (hi - lo) (i/n)^2`, fine near `lo` (where the residuals of a parameter with a loose
/// upper bound keep their roots) and coarse near `hi`.
pub fn roots_graded<T: Real, const K: usize>(
    f: impl Fn(T) -> T,
    lo: T,
    hi: T,
    n: u32,
    graded: bool,
    out: &mut [T; K],
) -> usize {
    let mut count = 0;
    if !(lo <= hi) || !lo.finite() || !hi.finite() || n == 0 {
        return 0;
    }
    let inv = T::one() / T::from_count(n);
    let at = |i: u32| {
        let u = T::from_count(i) * inv;
        lo + (hi - lo) * if graded { u * u } else { u }
    };
    let mut x0 = lo;
    let mut f0 = f(x0);
    let (mut xp, mut fp) = (x0, T::c(f64::NAN));
    if f0 == T::zero() && count < K {
        put(out, &mut count, x0);
    }
    for i in 1..=n {
        let x1 = if i == n { hi } else { at(i) };
        let f1 = f(x1);
        // A dip of |f| towards zero without a sign change: two close roots (or a tangency),
        // as where a family's duration is just above its minimum.
        let same = |a: T, b: T| (a < T::zero()) == (b < T::zero());
        let dip = fp.finite() && f1.finite() && f0 != T::zero() && same(fp, f0) && same(f0, f1);
        if dip && f0.abs() < fp.abs() && f0.abs() < f1.abs() && count + 1 < K {
            if let Some(xm) = deepest(&f, xp, x1, f0) {
                let fm = f(xm);
                if fm == T::zero() {
                    put(out, &mut count, xm);
                } else {
                    put(out, &mut count, bisect(&f, xp, fp, xm, fm));
                    put(out, &mut count, bisect(&f, xm, fm, x1, f1));
                }
            }
        }
        (xp, fp) = (x0, f0);
        let bracket = f0.finite()
            && f1.finite()
            && f0 != T::zero()
            && (f1 == T::zero() || (f0 < T::zero()) != (f1 < T::zero()));
        if bracket && count < K {
            put(out, &mut count, if f1 == T::zero() { x1 } else { bisect(&f, x0, f0, x1, f1) });
        } else if f0.finite() != f1.finite() && count < K {
            if let Some(r) = at_edge(&f, x0, f0, x1, f1) {
                put(out, &mut count, r);
            }
        }
        x0 = x1;
        f0 = f1;
    }
    count
}

/// Appends `x` to the first `count` entries of `out` when there is room.
fn put<T: Real, const K: usize>(out: &mut [T; K], count: &mut usize, x: T) {
    if let Some(slot) = out.get_mut(*count) {
        *slot = x;
        *count += 1;
    }
}

/// The point of `[a, b]` where `f` (of the sign of `f_mid` at the ends and the middle
/// sample) comes closest to zero, by golden-section search (30 steps: the bracket shrinks
/// a millionfold; a pair closer than that is a duration within rounding of the minimum,
/// which the caller takes as the extremal profile itself), if it crosses zero there.
fn deepest<T: Real>(f: &impl Fn(T) -> T, mut a: T, mut b: T, f_mid: T) -> Option<T> {
    let s = if f_mid < T::zero() { -T::one() } else { T::one() };
    let g = |x: T| s * f(x);
    let r = T::c(0.618_033_988_749_894_9);
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut gc, mut gd) = (g(c), g(d));
    for _ in 0..30 {
        let wide = b - a > T::c(4.0) * T::EPS * (a.abs() + b.abs());
        if !(gc > T::zero() && gd > T::zero() && wide) {
            break;
        }
        if gc < gd {
            (b, d, gd) = (d, c, gc);
            c = b - r * (b - a);
            gc = g(c);
        } else {
            (a, c, gc) = (c, d, gd);
            d = a + r * (b - a);
            gd = g(d);
        }
    }
    if gc <= T::zero() {
        Some(c)
    } else if gd <= T::zero() {
        Some(d)
    } else {
        None
    }
}

/// A root between the finite end of `[a, b]` and the edge of `f`'s domain inside it (the
/// residuals are undefined where a square root's argument turns negative, and a root may
/// lie just before that edge).
fn at_edge<T: Real>(f: &impl Fn(T) -> T, a: T, fa: T, b: T, fb: T) -> Option<T> {
    let (mut inside, f_in, mut outside) = if fa.finite() { (a, fa, b) } else { (b, fb, a) };
    let mut f_edge = f_in;
    let half = T::c(0.5);
    for _ in 0..80 {
        let m = inside + half * (outside - inside);
        if m == inside || m == outside {
            break;
        }
        let fm = f(m);
        if fm.finite() {
            (inside, f_edge) = (m, fm);
        } else {
            outside = m;
        }
    }
    if f_in == T::zero() || f_edge == T::zero() || (f_in < T::zero()) == (f_edge < T::zero()) {
        return (f_edge == T::zero()).then_some(inside);
    }
    let (lo, flo, hi, fhi) =
        if fa.finite() { (a, f_in, inside, f_edge) } else { (inside, f_edge, b, f_in) };
    Some(bisect(f, lo, flo, hi, fhi))
}

/// The root of `f` in `[a, b]` where `f(a) = fa` and `f(b) = fb` differ in sign: the Illinois
/// variant of regula falsi (the retained end's value halved when the same end is kept twice,
/// so both ends converge superlinearly), a bisection step whenever the secant point falls
/// outside the bracket, until the bracket is a few ulps wide.
pub(crate) fn bisect<T: Real>(f: &impl Fn(T) -> T, mut a: T, mut fa: T, mut b: T, mut fb: T) -> T {
    let half = T::c(0.5);
    let mut kept = 0i8;
    for _ in 0..80 {
        let mut m = (a * fb - b * fa) / (fb - fa);
        if !(m > a && m < b) {
            m = a + half * (b - a);
        }
        if !(m > a && m < b) || b - a <= T::c(4.0) * T::EPS * (a.abs() + b.abs()) {
            break;
        }
        let fm = f(m);
        if fm == T::zero() || !fm.finite() {
            return m;
        }
        if (fm < T::zero()) == (fa < T::zero()) {
            (a, fa) = (m, fm);
            if kept == 1 {
                fb *= half;
            }
            kept = 1;
        } else {
            (b, fb) = (m, fm);
            if kept == -1 {
                fa *= half;
            }
            kept = -1;
        }
    }
    a + half * (b - a)
}

/// `x` refined as a root of `f` by up to six secant steps from `x` and a neighbour (for a
/// root of a fitted polynomial: the fit's rounding is removed on the function itself), ending
/// early once a step is within rounding of `x` (`16 eps` relative); the iterate with the
/// smallest `|f|` is kept.
pub fn polish<T: Real>(f: impl Fn(T) -> T, x: T, scale: T) -> T {
    let (mut x0, mut x1) = (x, x + scale * T::EPS.root());
    let (mut f0, mut f1) = (f(x0), f(x1));
    let (mut best, mut fbest) = if f1.abs() < f0.abs() { (x1, f1) } else { (x0, f0) };
    for _ in 0..6 {
        if f1 == f0 || !f0.finite() || !f1.finite() {
            break;
        }
        let x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
        let f2 = f(x2);
        if f2.abs() < fbest.abs() {
            (best, fbest) = (x2, f2);
        }
        if (x2 - x1).abs() <= T::c(16.0) * T::EPS * (x2.abs() + scale) {
            break;
        }
        (x0, f0, x1, f1) = (x1, f1, x2, f2);
    }
    best
}

/// The real roots of `c0 + c1 x + c2 x^2` (none, one or two, increasing), numerically stable
/// (the larger root from the formula, the smaller from Vieta).
pub fn quadratic<T: Real>(c0: T, c1: T, c2: T) -> ([T; 2], usize) {
    let z = T::zero();
    if c2.abs() <= T::EPS * (c1.abs() + c0.abs()) {
        if c1 == z {
            return ([z; 2], 0);
        }
        return ([-c0 / c1, z], 1);
    }
    let disc = c1 * c1 - T::c(4.0) * c2 * c0;
    if disc < z {
        return ([z; 2], 0);
    }
    let q = T::c(-0.5) * (c1 + disc.root().copysign(c1));
    let (r1, r2) = (q / c2, if q == z { z } else { c0 / q });
    if r1 < r2 {
        ([r1, r2], 2)
    } else {
        ([r2, r1], 2)
    }
}
