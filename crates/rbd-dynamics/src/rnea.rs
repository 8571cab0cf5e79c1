//! Recursive Newton-Euler inverse dynamics (RBDA sec. 5.3, table 5.1).
//!
//! In: `q, qd, qdd` (N). Out: `tau = M(q) qdd + C(q, qd) + g(q)` (N), rigid body only:
//! viscous friction is not included (the plant and the regressor add `d qd` explicitly).
//! Gravity enters as a fictitious base acceleration `a_0 = -g` (RBDA sec. 5.3).
//!
//! Forward: `v[i] = X_i_p v[p] + S qd`, `a[i] = X_i_p a[p] + S qdd + v[i] x S qd`,
//! `f[i] = I[i] a[i] + v[i] x* I[i] v[i]`; backward: `tau_i = S^T f[i]`, `f[p] += X_p_i^* f[i]`.
//! [`gravity`] runs a reduced pass: with `qd = qdd = 0` every body acceleration is the pure
//! translation `(0, -R_i^T g)`, so only its linear half is propagated.
use crate::joint::{add_S, cross_S, S_dot, X_p_i};
use crate::{Data, Model};
use fpu_real::Real;
use nalgebra::SVector;
use spatial_algebra::{Force, Motion, Transform, Vec3};

/// Forward pass: transforms, velocities, accelerations (with `a_0 = -g`) and body forces.
/// `qdd = None` stands for zero.
pub(crate) fn forward_pass<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    qdd: Option<&SVector<T, N>>,
) {
    let a_0 = Motion { w: Vec3::zeros(), v: -model.gravity() };
    for i in 0..N {
        let j = &model.joints()[i];
        let X = X_p_i(j, q[i]);
        let (v_p, a_p) = match model.parent(i) {
            Some(p) => (X.inv_apply_motion(&data.v[p]), X.inv_apply_motion(&data.a[p])),
            None => (Motion::zero(), X.inv_apply_motion(&a_0)),
        };
        let v = add_S(&v_p, j, qd[i]);
        let mut a = a_p + cross_S(&v, j, qd[i]);
        if let Some(qdd) = qdd {
            a = add_S(&a, j, qdd[i]);
        }
        let I = &model.inertias()[i];
        data.f[i] = I.mul_motion(&a) + v.cross_force(&I.mul_motion(&v));
        data.X_p_i[i] = X;
        data.v[i] = v;
        data.a[i] = a;
    }
}

/// Backward pass: joint torques from the body forces into `out`.
pub(crate) fn backward_pass<T: Real, const N: usize>(
    model: &Model<T, N>,
    f: &mut [Force<T>; N],
    X_p_i: &[Transform<T>; N],
    out: &mut SVector<T, N>,
) {
    for i in (0..N).rev() {
        let j = &model.joints()[i];
        out[i] = S_dot(j, &f[i]);
        if let Some(p) = model.parent(i) {
            let f_p = X_p_i[i].apply_force(&f[i]);
            f[p] += f_p;
        }
    }
}

/// `tau = M(q) qdd + C(q, qd) + g(q)` into `data.tau`.
pub fn rnea<'a, T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &'a mut Data<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    qdd: &SVector<T, N>,
) -> &'a SVector<T, N> {
    forward_pass(model, data, q, qd, Some(qdd));
    backward_pass(model, &mut data.f, &data.X_p_i, &mut data.tau);
    &data.tau
}

/// `C(q, qd) + g(q)` (RNEA at `qdd = 0`) into `data.nle`.
pub fn nle<'a, T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &'a mut Data<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> &'a SVector<T, N> {
    forward_pass(model, data, q, qd, None);
    backward_pass(model, &mut data.f, &data.X_p_i, &mut data.nle);
    &data.nle
}

/// `g(q)` (RNEA at `qd = qdd = 0`) into `data.grav`. Does not touch `data.v`; leaves
/// `data.a[i] = (0, -R_o_i^T g)`.
pub fn gravity<'a, T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &'a mut Data<T, N>,
    q: &SVector<T, N>,
) -> &'a SVector<T, N> {
    for i in 0..N {
        let j = &model.joints()[i];
        let X = X_p_i(j, q[i]);
        let a_p = match model.parent(i) {
            Some(p) => data.a[p].v,
            None => -model.gravity(),
        };
        // a[i] = X_i_p (0, a_p): no angular part, so no translation term either.
        let a = X.rot.tr_mul(&a_p);
        let I = &model.inertias()[i];
        data.f[i] = Force { n: I.h.cross(&a), f: a * I.m };
        data.a[i] = Motion { w: Vec3::zeros(), v: a };
        data.X_p_i[i] = X;
    }
    backward_pass(model, &mut data.f, &data.X_p_i, &mut data.grav);
    &data.grav
}
