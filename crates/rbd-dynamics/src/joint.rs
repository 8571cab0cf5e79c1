//! The joint model, the only one (the recursions and the URDF loader use it): `X_p_i(q)` and
//! the products with the motion subspace `S` (RBDA table 4.1, sec. 4.4).
//!
//! The motion subspace of a one-DOF joint is a unit axis in one half of a spatial vector, so
//! `S^T f`, `S x`, `v x S x` and `I S` are selections and sign swaps, not products; the
//! coordinate axes (almost every URDF joint) skip even the 3-vector products. Every helper
//! falls back to the general formula for [`Axis::General`].
use crate::model::Joint;
use fpu_real::Real;
use nalgebra::{Matrix6, Vector6};
use spatial_algebra::{Axis, Force, Inertia, JointType, Mat3, Motion, Transform, Vec3};

/// `placement * X_J(q)`: body i's pose in its parent at joint position `q`.
#[inline]
pub(crate) fn X_p_i<T: Real>(j: &Joint<T>, q: T) -> Transform<T> {
    let P = j.placement();
    match j.kind() {
        JointType::Revolute => Transform { rot: rotate(&P.rot, j.axis(), q), trans: P.trans },
        JointType::Prismatic => {
            Transform { rot: P.rot, trans: P.trans + P.rot * (j.axis().vector() * q) }
        }
    }
}

/// `R * Rot(axis, q)`, with the coordinate-axis cases as two column combinations.
#[inline]
fn rotate<T: Real>(R: &Mat3<T>, axis: &Axis<T>, q: T) -> Mat3<T> {
    let (s, c) = q.sincos();
    let (c0, c1, c2) = (R.column(0), R.column(1), R.column(2));
    match axis {
        Axis::X => Mat3::from_columns(&[c0.into(), (c1 * c + c2 * s), (c2 * c - c1 * s)]),
        Axis::Y => Mat3::from_columns(&[(c0 * c - c2 * s), c1.into(), (c2 * c + c0 * s)]),
        Axis::Z => Mat3::from_columns(&[(c0 * c + c1 * s), (c1 * c - c0 * s), c2.into()]),
        Axis::General(_) => R * axis.rotation(q),
    }
}

/// `u x a` for the joint axis `a`.
#[inline]
fn cross_axis<T: Real>(u: &Vec3<T>, axis: &Axis<T>) -> Vec3<T> {
    let z = T::zero();
    match axis {
        Axis::X => Vec3::new(z, u.z, -u.y),
        Axis::Y => Vec3::new(-u.z, z, u.x),
        Axis::Z => Vec3::new(u.y, -u.x, z),
        Axis::General(a) => u.cross(a),
    }
}

/// `A a` for the joint axis `a`: a column of `A` for a coordinate axis.
#[inline]
pub(crate) fn mul_axis<T: Real>(A: &Mat3<T>, axis: &Axis<T>) -> Vec3<T> {
    match axis {
        Axis::X => A.column(0).into(),
        Axis::Y => A.column(1).into(),
        Axis::Z => A.column(2).into(),
        Axis::General(a) => A * a,
    }
}

/// `a^T u` for the joint axis `a`.
#[inline]
fn dot_axis<T: Real>(u: &Vec3<T>, axis: &Axis<T>) -> T {
    match axis {
        Axis::X => u.x,
        Axis::Y => u.y,
        Axis::Z => u.z,
        Axis::General(a) => a.dot(u),
    }
}

/// `S x`: the motion of joint `j` moving at rate `x`.
#[inline]
pub(crate) fn S_times<T: Real>(j: &Joint<T>, x: T) -> Motion<T> {
    let a = j.axis().vector() * x;
    match j.kind() {
        JointType::Revolute => Motion { w: a, v: Vec3::zeros() },
        JointType::Prismatic => Motion { w: Vec3::zeros(), v: a },
    }
}

/// `m + S x` without forming `S x`.
#[inline]
pub(crate) fn add_S<T: Real>(m: &Motion<T>, j: &Joint<T>, x: T) -> Motion<T> {
    let mut out = *m;
    let half = match j.kind() {
        JointType::Revolute => &mut out.w,
        JointType::Prismatic => &mut out.v,
    };
    match &j.axis() {
        Axis::X => half.x += x,
        Axis::Y => half.y += x,
        Axis::Z => half.z += x,
        Axis::General(a) => *half += a * x,
    }
    out
}

/// `v x (S x)`: the velocity-product acceleration of joint `j` moving at rate `x` inside a
/// body moving with `v` (RBDA eq. 2.31 with the zero half of `S` dropped).
#[inline]
pub(crate) fn cross_S<T: Real>(v: &Motion<T>, j: &Joint<T>, x: T) -> Motion<T> {
    match j.kind() {
        JointType::Revolute => {
            Motion { w: cross_axis(&v.w, j.axis()) * x, v: cross_axis(&v.v, j.axis()) * x }
        }
        JointType::Prismatic => Motion { w: Vec3::zeros(), v: cross_axis(&v.w, j.axis()) * x },
    }
}

/// `I S`: the momentum of body inertia `I` moving with joint `j` at unit rate.
#[inline]
pub(crate) fn I_S<T: Real>(I: &Inertia<T>, j: &Joint<T>) -> Force<T> {
    match j.kind() {
        // (I a, -h x a)
        JointType::Revolute => {
            Force { n: mul_axis(&I.I, j.axis()), f: -cross_axis(&I.h, j.axis()) }
        }
        // (h x a, m a)
        JointType::Prismatic => Force { n: cross_axis(&I.h, j.axis()), f: j.axis().vector() * I.m },
    }
}

/// `S^T f`: the generalised force of joint `j` transmitted by spatial force `f`.
#[inline]
pub(crate) fn S_dot<T: Real>(j: &Joint<T>, f: &Force<T>) -> T {
    match j.kind() {
        JointType::Revolute => dot_axis(&f.n, j.axis()),
        JointType::Prismatic => dot_axis(&f.f, j.axis()),
    }
}

/// `S^T u` for an angular-first 6-vector `u` (ABA: `D = S^T U`).
#[inline]
pub(crate) fn S_dot6<T: Real>(j: &Joint<T>, u: &Vector6<T>) -> T {
    let o = match j.kind() {
        JointType::Revolute => 0,
        JointType::Prismatic => 3,
    };
    dot_axis(&Vec3::new(u[o], u[o + 1], u[o + 2]), j.axis())
}

/// `A S` for an angular-first 6x6 `A`: a column of `A` for a coordinate axis (ABA's `U`).
#[inline]
pub(crate) fn mul_S6<T: Real>(A: &Matrix6<T>, j: &Joint<T>) -> Vector6<T> {
    let o = match j.kind() {
        JointType::Revolute => 0,
        JointType::Prismatic => 3,
    };
    match &j.axis() {
        Axis::X => A.column(o).into(),
        Axis::Y => A.column(o + 1).into(),
        Axis::Z => A.column(o + 2).into(),
        Axis::General(a) => A.fixed_columns::<3>(o) * a,
    }
}

/// `S^T (X^* f)`: the generalised force of joint `j` (in frame a) transmitted by a force `f`
/// given in frame b, with `X = X_a_b`; only the needed component of `X^* f` is formed (a
/// walk's last step into the base).
#[inline]
pub(crate) fn S_dot_moved<T: Real>(j: &Joint<T>, X: &Transform<T>, f: &Force<T>) -> T {
    match (j.kind(), &j.axis()) {
        (JointType::Revolute, Axis::X) => moment_moved(X, f, 0, 1, 2),
        (JointType::Revolute, Axis::Y) => moment_moved(X, f, 1, 2, 0),
        (JointType::Revolute, Axis::Z) => moment_moved(X, f, 2, 0, 1),
        (JointType::Prismatic, Axis::X) => row_dot(&X.rot, 0, &f.f),
        (JointType::Prismatic, Axis::Y) => row_dot(&X.rot, 1, &f.f),
        (JointType::Prismatic, Axis::Z) => row_dot(&X.rot, 2, &f.f),
        (_, Axis::General(_)) => S_dot(j, &X.apply_force(f)),
    }
}

/// Row `r` of `R` times `u`.
#[inline(always)]
fn row_dot<T: Real>(R: &Mat3<T>, r: usize, u: &Vec3<T>) -> T {
    R[(r, 0)] * u.x + R[(r, 1)] * u.y + R[(r, 2)] * u.z
}

/// Component `k` of the moment `R n + p x (R f)` of `X^* f`, `(k, k1, k2)` cyclic.
#[inline(always)]
fn moment_moved<T: Real>(X: &Transform<T>, f: &Force<T>, k: usize, k1: usize, k2: usize) -> T {
    let (R, p) = (&X.rot, &X.trans);
    row_dot(R, k, &f.n) + p[k1] * row_dot(R, k2, &f.f) - p[k2] * row_dot(R, k1, &f.f)
}

/// `S^T (X^* I X^-1) S`: the share of joint `j`'s diagonal inertia (in frame a) of a body
/// inertia `I` given in frame b, with `X = X_a_b`, without transforming `I`:
/// `s^T I s` with `s = X^-1 S`.
#[inline]
pub(crate) fn S_I_S_moved<T: Real>(j: &Joint<T>, X: &Transform<T>, I: &Inertia<T>) -> T {
    let (R, p) = (&X.rot, &X.trans);
    let Ra = match &j.axis() {
        Axis::X => Vec3::new(R[(0, 0)], R[(0, 1)], R[(0, 2)]),
        Axis::Y => Vec3::new(R[(1, 0)], R[(1, 1)], R[(1, 2)]),
        Axis::Z => Vec3::new(R[(2, 0)], R[(2, 1)], R[(2, 2)]),
        Axis::General(a) => R.tr_mul(a),
    };
    let s = match j.kind() {
        JointType::Revolute => Motion { w: Ra, v: -R.tr_mul(&cross_axis(p, j.axis())) },
        JointType::Prismatic => Motion { w: Vec3::zeros(), v: Ra },
    };
    I.kinetic_energy(&s) * T::c(2.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn unit_axis() -> impl Strategy<Value = Vec3<f64>> {
        prop::array::uniform3(-1.0..1.0_f64)
            .prop_map(|a| Vec3::new(a[0], a[1], a[2]))
            .prop_filter("inside the ball, away from 0", |a| {
                (0.01..=1.0).contains(&a.norm_squared())
            })
            .prop_map(|a| a.normalize())
    }

    proptest! {
        /// With an identity placement `X_p_i` is the joint transform `X_J(q)`: a one-parameter
        /// group whose derivative at unit rate, in child coordinates, is `S` (`S_times`).
        #[test]
        fn joint_transforms_compose_and_differentiate_to_s(u in unit_axis(), q1 in -3.0..3.0_f64, q2 in -3.0..3.0_f64) {
            let close = |a: &Transform<f64>, b: &Transform<f64>| {
                (a.rot - b.rot).norm() < 1e-12 && (a.trans - b.trans).norm() < 1e-12
            };
            for kind in [JointType::Revolute, JointType::Prismatic] {
                for axis in [Axis::X, Axis::Y, Axis::Z, Axis::General(u)] {
                    let j = Joint::new(kind, axis, None, Transform::identity());
                    let X = |q| X_p_i(&j, q);
                    prop_assert!(close(&(X(q1) * X(q2)), &X(q1 + q2)));
                    let h = 1e-6;
                    let (Xp, Xm) = (X(q1 + h), X(q1 - h));
                    let dR = (Xp.rot - Xm.rot) / (2.0 * h);
                    let dp = (Xp.trans - Xm.trans) / (2.0 * h);
                    let R = X(q1).rot;
                    let W = R.transpose() * dR;
                    let w = Vec3::new(W[(2, 1)], W[(0, 2)], W[(1, 0)]);
                    let S = S_times(&j, 1.0);
                    prop_assert!((w - S.w).norm() < 1e-8, "{:?} {:?}: {:?} vs {:?}", kind, axis, w, S.w);
                    prop_assert!((R.transpose() * dp - S.v).norm() < 1e-8);
                }
            }
        }
    }
}
