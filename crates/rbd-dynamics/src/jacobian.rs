//! End-effector Jacobian and acceleration bias (RBDA sec. 4.4; Pinocchio's
//! `getFrameJacobian(LOCAL_WORLD_ALIGNED)` and classical `Jdot qd`).
//!
//! In: [`Data`] after forward kinematics (with velocity for the bias). Out: `data.J` (6 x N,
//! rows `[linear; angular]`, world-aligned axes, origin at the end-effector frame) and
//! `data.ee_bias` = `Jdot qd`, the classical (not spatial) acceleration of the end-effector
//! frame at `qdd = 0`, same layout. Columns of joints that do not support the end effector
//! are zero.
use crate::joint::{cross_S, mul_axis};
use crate::{Data, Model};
use fpu_real::Real;
use nalgebra::Vector6;
use spatial_algebra::{JointType, Motion, Transform, Vec3};

/// Marks the joints on the path from the end-effector body to the base (the columns of the
/// end-effector Jacobian that are not zero).
pub fn support<T: Real, const N: usize>(model: &Model<T, N>) -> [bool; N] {
    let mut on = [false; N];
    let mut k = Some(model.ee_parent());
    // Parents are earlier joints, so the walk ends after at most N steps.
    while let Some(i) = k.filter(|&i| i < N) {
        on[i] = true;
        k = model.parent(i);
    }
    on
}

/// `J(q)` of the end-effector frame into `data.J`.
pub fn ee_jacobian<T: Real, const N: usize>(model: &Model<T, N>, data: &mut Data<T, N>) {
    let on = support(model);
    let o_p_ee = data.oX_ee.trans;
    for i in 0..N {
        let (lin, ang) = if on[i] {
            let oX = &data.oX_i[i];
            let o_axis = mul_axis(&oX.rot, model.joints()[i].axis());
            match model.joints()[i].kind() {
                JointType::Revolute => (o_axis.cross(&(o_p_ee - oX.trans)), o_axis),
                JointType::Prismatic => (o_axis, Vec3::zeros()),
            }
        } else {
            (Vec3::zeros(), Vec3::zeros())
        };
        data.J.fixed_view_mut::<3, 1>(0, i).copy_from(&lin);
        data.J.fixed_view_mut::<3, 1>(3, i).copy_from(&ang);
    }
}

/// Body bias accelerations `a[i] = X_i_p a[p] + v[i] x S_i qd_i` (no gravity, `qdd = 0`) into
/// `data.a`, from `data.v` and `qd`.
pub(crate) fn bias_accelerations<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    qd: &nalgebra::SVector<T, N>,
) {
    for i in 0..N {
        let j = &model.joints()[i];
        let c = cross_S(&data.v[i], j, qd[i]);
        data.a[i] = match model.parent(i) {
            Some(p) => data.X_p_i[i].inv_apply_motion(&data.a[p]) + c,
            None => c,
        };
    }
}

/// Converts body-frame spatial velocity and acceleration of the end-effector body into the
/// classical acceleration of the end-effector origin, world-aligned. `a_0` is the linear
/// base acceleration `data.a` was propagated from (RNEA's fictitious `-g`, or zero): a pure
/// translation reaches the world-aligned frame unchanged, so it is subtracted at the end.
pub(crate) fn classical_ee_bias<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    a_0: &Vec3<T>,
) {
    let b = model.ee_parent();
    let (Some(v_b), Some(a_b), Some(oX_b)) = (data.v.get(b), data.a.get(b), data.oX_i.get(b))
    else {
        return;
    };
    // The world-aligned frame at the end effector sees body b's origin at `p_b - p_ee`.
    let X_lwa_b = Transform::new(oX_b.rot, oX_b.trans - data.oX_ee.trans);
    let v: Motion<T> = X_lwa_b.apply_motion(v_b);
    let a: Motion<T> = X_lwa_b.apply_motion(a_b);
    let lin = a.v + v.w.cross(&v.v) - a_0;
    data.ee_bias = Vector6::new(lin.x, lin.y, lin.z, a.w.x, a.w.y, a.w.z);
}

/// `Jdot qd` of the end-effector frame into `data.ee_bias`; needs
/// [`crate::kinematics::forward_kinematics_vel`] with the same `qd` first.
pub fn ee_acc_bias<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    qd: &nalgebra::SVector<T, N>,
) {
    bias_accelerations(model, data, qd);
    classical_ee_bias(model, data, &Vec3::zeros());
}
