//! Everything a control tick needs at a measured state, in one pass over the chain.
//!
//! In: `q, qd` (N). Out in [`Data`]: poses (`X_p_i`, `oX_i`, `oX_ee`), body velocities `v`,
//! `J` (6 x N, `[linear; angular]`, world-aligned at the end effector), `ee_bias` (`Jdot qd`,
//! classical), `M` (CRBA) and `nle = C + g` (RNEA at `qdd = 0`). Sharing the kinematics
//! between the four algorithms is what makes this cheaper than calling them one by one.
//!
//! The bias accelerations `a[i]` (no gravity) serve both `Jdot qd` and RNEA: gravity is
//! added to the body forces as `I[i] X_i_o (0, -g)` instead of through `a_0`.
use crate::jacobian::{bias_accelerations, classical_ee_bias, ee_jacobian};
use crate::kinematics::forward_kinematics_vel;
use crate::rnea::backward_pass;
use crate::{crba::crba_from_kinematics, Data, Model};
use nalgebra::SVector;
use tsc_scalar::Real;
use tsc_spatial::Motion;

/// Fills poses, `J`, `ee_bias`, `M` and `nle` for the state `(q, qd)`. Never inlined: it is
/// large and called once per tick, and each inlined copy would cost its size in flash.
#[inline(never)]
pub fn compute_all<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) {
    forward_kinematics_vel(model, data, q, qd);
    bias_accelerations(model, data, qd);
    classical_ee_bias(model, data);
    ee_jacobian(model, data);
    for i in 0..N {
        let I = &model.inertias[i];
        let v = data.v[i];
        let g_i = Motion {
            w: tsc_spatial::Vec3::zeros(),
            v: -(data.oX_i[i].rot.transpose() * model.gravity),
        };
        data.f[i] = I.mul_motion(&(data.a[i] + g_i)) + v.cross_force(&I.mul_motion(&v));
    }
    backward_pass(model, &mut data.f, &data.X_p_i, &mut data.nle);
    crba_from_kinematics(model, data);
}
