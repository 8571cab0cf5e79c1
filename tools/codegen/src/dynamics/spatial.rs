//! 3-vectors, 3x3 matrices and the spatial operations of the algorithms over [`Sym`], with
//! the conventions of `spatial-algebra`: `X_a_b = (R, p)` maps body b's coordinates to a's
//! (`x_a = R x_b + p`), motions are `(w, v)`, forces `(n, f)`, inertias `(m, h = m c, I)`
//! about the frame origin.
use super::sym::{dot, Sym};

/// A symbolic 3-vector.
pub(crate) type V3 = [Sym; 3];
/// A symbolic 3x3 matrix, row-major.
pub(crate) type M3 = [[Sym; 3]; 3];

/// The constant vector.
pub(crate) fn k3(v: [f64; 3]) -> V3 {
    v.map(Sym::K)
}

/// The zero vector.
pub(crate) fn zero3() -> V3 {
    k3([0.0; 3])
}

/// `a + b`.
pub(crate) fn add(a: &V3, b: &V3) -> V3 {
    [a[0].clone() + b[0].clone(), a[1].clone() + b[1].clone(), a[2].clone() + b[2].clone()]
}

/// `a - b`.
pub(crate) fn sub(a: &V3, b: &V3) -> V3 {
    [a[0].clone() - b[0].clone(), a[1].clone() - b[1].clone(), a[2].clone() - b[2].clone()]
}

/// `a s`.
pub(crate) fn scale(a: &V3, s: &Sym) -> V3 {
    [a[0].clone() * s.clone(), a[1].clone() * s.clone(), a[2].clone() * s.clone()]
}

/// `a x b`.
pub(crate) fn cross(a: &V3, b: &V3) -> V3 {
    let t = |i: usize, j: usize| a[i].clone() * b[j].clone() - a[j].clone() * b[i].clone();
    [t(1, 2), t(2, 0), t(0, 1)]
}

/// `A x`.
pub(crate) fn mul(A: &M3, x: &V3) -> V3 {
    core::array::from_fn(|r| dot((0..3).map(|k| (A[r][k].clone(), x[k].clone()))))
}

/// `A^T x`.
pub(crate) fn tr_mul(A: &M3, x: &V3) -> V3 {
    core::array::from_fn(|r| dot((0..3).map(|k| (A[k][r].clone(), x[k].clone()))))
}

/// `A B`.
pub(crate) fn mm(A: &M3, B: &M3) -> M3 {
    core::array::from_fn(|r| {
        core::array::from_fn(|c| dot((0..3).map(|k| (A[r][k].clone(), B[k][c].clone()))))
    })
}

/// `A B^T`.
pub(crate) fn mm_t(A: &M3, B: &M3) -> M3 {
    core::array::from_fn(|r| {
        core::array::from_fn(|c| dot((0..3).map(|k| (A[r][k].clone(), B[c][k].clone()))))
    })
}

/// A spatial motion `(w, v)`.
#[derive(Clone, Debug)]
pub(crate) struct Mo {
    pub(crate) w: V3,
    pub(crate) v: V3,
}

/// A spatial force `(n, f)`.
#[derive(Clone, Debug)]
pub(crate) struct Fo {
    pub(crate) n: V3,
    pub(crate) f: V3,
}

/// A transform `X_a_b = (R, p)`.
#[derive(Clone, Debug)]
pub(crate) struct Xf {
    pub(crate) R: M3,
    pub(crate) p: V3,
}

impl Mo {
    /// The zero motion.
    pub(crate) fn zero() -> Mo {
        Mo { w: zero3(), v: zero3() }
    }

    /// `self + o`.
    pub(crate) fn add(&self, o: &Mo) -> Mo {
        Mo { w: add(&self.w, &o.w), v: add(&self.v, &o.v) }
    }

    /// `self x m` (RBDA eq. 2.31).
    pub(crate) fn cross_motion(&self, m: &Mo) -> Mo {
        Mo { w: cross(&self.w, &m.w), v: add(&cross(&self.w, &m.v), &cross(&self.v, &m.w)) }
    }

    /// `self x* f` (RBDA eq. 2.32).
    pub(crate) fn cross_force(&self, f: &Fo) -> Fo {
        Fo { n: add(&cross(&self.w, &f.n), &cross(&self.v, &f.f)), f: cross(&self.w, &f.f) }
    }
}

impl Fo {
    /// `self + o`.
    pub(crate) fn add(&self, o: &Fo) -> Fo {
        Fo { n: add(&self.n, &o.n), f: add(&self.f, &o.f) }
    }
}

impl Xf {
    /// `X m`: a motion in b's coordinates to a's.
    pub(crate) fn apply_motion(&self, m: &Mo) -> Mo {
        let w = mul(&self.R, &m.w);
        Mo { v: add(&mul(&self.R, &m.v), &cross(&self.p, &w)), w }
    }

    /// `X^-1 m`: a motion in a's coordinates to b's.
    pub(crate) fn inv_apply_motion(&self, m: &Mo) -> Mo {
        Mo { w: tr_mul(&self.R, &m.w), v: tr_mul(&self.R, &sub(&m.v, &cross(&self.p, &m.w))) }
    }

    /// `X^* f`: a force in b's coordinates to a's.
    pub(crate) fn apply_force(&self, f: &Fo) -> Fo {
        let lin = mul(&self.R, &f.f);
        Fo { n: add(&mul(&self.R, &f.n), &cross(&self.p, &lin)), f: lin }
    }
}

/// A spatial inertia `(m, h, I)` about the frame origin, `I` symmetric.
#[derive(Clone, Debug)]
pub(crate) struct In {
    pub(crate) m: Sym,
    pub(crate) h: V3,
    pub(crate) I: M3,
}

impl In {
    /// `I v`: the momentum of the body moving with `v`.
    pub(crate) fn mul_motion(&self, v: &Mo) -> Fo {
        Fo {
            n: add(&mul(&self.I, &v.w), &cross(&self.h, &v.v)),
            f: sub(&scale(&v.v, &self.m), &cross(&self.h, &v.w)),
        }
    }

    /// `self + o`.
    pub(crate) fn add(&self, o: &In) -> In {
        let I = core::array::from_fn(|r| {
            core::array::from_fn(|c| self.I[r][c].clone() + o.I[r][c].clone())
        });
        In { m: self.m.clone() + o.m.clone(), h: add(&self.h, &o.h), I }
    }
}

/// The skew matrix `[p]x`.
pub(crate) fn skew(p: &V3) -> M3 {
    let z = || Sym::K(0.0);
    [
        [z(), -p[2].clone(), p[1].clone()],
        [p[2].clone(), z(), -p[0].clone()],
        [-p[1].clone(), p[0].clone(), z()],
    ]
}
