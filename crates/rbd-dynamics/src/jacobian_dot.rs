//! The time derivative `Jdot` (6 x N) of the end-effector Jacobian, column by column.
//!
//! In: [`Data`] after [`crate::state::compute_all`] (or forward kinematics with
//! velocity) at `(q, qd)`: body poses `oX_i`, body velocities `v[i]`, `oX_ee`. Out: `Jdot`
//! with the layout of `data.J` (rows `[linear; angular]`, world-aligned axes at the end
//! effector), so that `Jdot qd = data.ee_bias`.
//!
//! Column i of `J` is `[z_i x (p_e - p_i); z_i]` for a revolute joint (world axis `z_i`, joint
//! origin `p_i`, end-effector origin `p_e`) and `[z_i; 0]` for a prismatic one. The axis is
//! fixed in body i, so `d/dt z_i = w_i x z_i` with `w_i` body i's world angular velocity, and
//! `d/dt (z_i x (p_e - p_i)) = (w_i x z_i) x (p_e - p_i) + z_i x (v_e - v_i)`
//! with `v_i` the velocity of body i's origin and `v_e` that of the end effector
//! (Siciliano et al., *Robotics*, 2009, sec. 3.1).
//!
//! [`from_jacobian`] gets the same `Jdot` from `J` and `qd` alone, which is what
//! robot-specialised code has (it keeps no body poses or velocities). Differentiating the
//! columns `J_k = [Jv_k; Jw_k]` with respect to each joint gives the kinematic Hessian
//! (Haviland and Corke, *Manipulator differential kinematics, part II*, IEEE RAM 2023):
//! `d Jw_i / d q_k = Jw_k x Jw_i` for `k < i` and zero otherwise, `d Jv_i / d q_k =
//! Jw_k x Jv_i` for `k <= i` and `Jw_i x Jv_k` for `k > i` (joint k before i turns column i
//! as a whole; one after it moves only the end effector). Contracting with `qd`:
//!
//! `Jdot_i = [w_i x Jv_i + Jw_i x u_i; w_i x Jw_i]`, `w_i = sum_{k <= i} qd_k Jw_k`,
//! `u_i = sum_{k > i} qd_k Jv_k`.
//!
//! `w_i` is body i's angular velocity and the sums run over the joints before and after i
//! in index order: joints off the end effector's path have zero columns, and those on it
//! are each other's ancestors in index order (the model's topological order). O(N): one
//! forward and one backward sweep.
use crate::jacobian::support;
use crate::kinematics::ee_velocity;
use crate::{Data, Model};
use fpu_real::Real;
use nalgebra::{SMatrix, SVector};
use spatial_algebra::{JointType, Vec3};

/// `Jdot(q, qd)` of the end-effector frame (6 x N, `[linear; angular]`).
pub fn ee_jacobian_dot<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &Data<T, N>,
) -> SMatrix<T, 6, N> {
    let on = support(model);
    let p_e = data.oX_ee.trans;
    let v_e = ee_velocity(model, data).v;
    let mut Jdot = SMatrix::<T, 6, N>::zeros();
    for i in 0..N {
        if !on[i] {
            continue;
        }
        let oX = &data.oX_i[i];
        let z = oX.rot * model.joints()[i].axis().vector();
        let w_i = oX.rot * data.v[i].w;
        let v_i = oX.rot * data.v[i].v;
        let z_dot = w_i.cross(&z);
        let (lin, ang) = match model.joints()[i].kind() {
            JointType::Revolute => (z_dot.cross(&(p_e - oX.trans)) + z.cross(&(v_e - v_i)), z_dot),
            JointType::Prismatic => (z_dot, Vec3::zeros()),
        };
        Jdot.fixed_view_mut::<3, 1>(0, i).copy_from(&lin);
        Jdot.fixed_view_mut::<3, 1>(3, i).copy_from(&ang);
    }
    Jdot
}

/// `Jdot(q, qd)` (6 x N, `[linear; angular]`) from `J(q)` of the same layout and `qd`
/// (module docs): no body poses or velocities needed.
pub fn from_jacobian<T: Real, const N: usize>(
    J: &SMatrix<T, 6, N>,
    qd: &SVector<T, N>,
) -> SMatrix<T, 6, N> {
    let lin = |i: usize| Vec3::new(J[(0, i)], J[(1, i)], J[(2, i)]);
    let ang = |i: usize| Vec3::new(J[(3, i)], J[(4, i)], J[(5, i)]);
    // `u_i` for every i, by a backward sweep; then `w_i` forward.
    let mut u = [Vec3::zeros(); N];
    let mut acc = Vec3::zeros();
    for i in (0..N).rev() {
        u[i] = acc;
        acc += lin(i) * qd[i];
    }
    let mut Jdot = SMatrix::<T, 6, N>::zeros();
    let mut w = Vec3::zeros();
    for i in 0..N {
        let (Jv, Jw) = (lin(i), ang(i));
        w += Jw * qd[i];
        let l = w.cross(&Jv) + Jw.cross(&u[i]);
        let a = w.cross(&Jw);
        Jdot.fixed_view_mut::<3, 1>(0, i).copy_from(&l);
        Jdot.fixed_view_mut::<3, 1>(3, i).copy_from(&a);
    }
    Jdot
}
