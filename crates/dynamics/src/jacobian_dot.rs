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
use crate::jacobian::support;
use crate::kinematics::ee_velocity;
use crate::{Data, Model};
use fpu_real::Real;
use nalgebra::SMatrix;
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
