//! Everything a control tick needs at a measured state, in one pass over the chain.
//!
//! In: `q, qd` (N). Out in [`Data`]: poses (`X_p_i`, `oX_i`, `oX_ee`), body velocities `v`,
//! `J` (6 x N, `[linear; angular]`, world-aligned at the end effector), `ee_bias` (`Jdot qd`,
//! classical), `M` (CRBA) and `nle = C + g` (RNEA at `qdd = 0`). Sharing the kinematics
//! between the four algorithms is what makes this cheaper than calling them one by one.
//!
//! One forward sweep forms `X_p_i`, `oX_i`, `v`, the accelerations `a` at `qdd = 0` and the
//! body forces. Gravity enters as RNEA's fictitious base acceleration `a_0 = (0, -g)`, which
//! the velocity recursion carries into every body for free; `Jdot qd` takes it back out at
//! the end effector, where it arrives as the pure translation `-g` (so `data.a` includes it).
use crate::jacobian::{classical_ee_bias, ee_jacobian};
use crate::joint::{add_S, cross_S, S_times, X_p_i};
use crate::kinematics::update_ee;
use crate::rnea::backward_pass;
use crate::{crba::crba_from_kinematics, Data, Model};
use fpu_real::Real;
use nalgebra::SVector;
use spatial_algebra::{Motion, Vec3};

/// Fills poses, `J`, `ee_bias`, `M` and `nle` for the state `(q, qd)`. Never inlined: it is
/// large and called once per tick, and each inlined copy would cost its size in flash.
#[inline(never)]
pub fn compute_all<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) {
    let a_0 = -model.gravity();
    for i in 0..N {
        let j = &model.joints()[i];
        data.X_p_i[i] = X_p_i(j, q[i]);
        let X = &data.X_p_i[i];
        let (oX, v, a) = match model.parent(i) {
            Some(p) => {
                let v = add_S(&X.inv_apply_motion(&data.v[p]), j, qd[i]);
                let a = X.inv_apply_motion(&data.a[p]) + cross_S(&v, j, qd[i]);
                (&data.oX_i[p] * X, v, a)
            }
            // A base body moves with `S qd` alone, and `S qd x S qd = 0`.
            None => (*X, S_times(j, qd[i]), Motion { w: Vec3::zeros(), v: X.rot.tr_mul(&a_0) }),
        };
        let I = &model.inertias()[i];
        data.f[i] = I.mul_motion(&a) + v.cross_force(&I.mul_motion(&v));
        data.oX_i[i] = oX;
        data.v[i] = v;
        data.a[i] = a;
    }
    update_ee(model, data);
    classical_ee_bias(model, data, &a_0);
    ee_jacobian(model, data);
    backward_pass(model, &mut data.f, &data.X_p_i, &mut data.nle);
    crba_from_kinematics(model, data);
}
