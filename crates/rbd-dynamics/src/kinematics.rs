//! Forward kinematics: body poses, the end-effector pose and body velocities (RBDA sec. 4.3).
//!
//! In: `q`, `qd` (N). Out in [`Data`]: `X_p_i` (body i in its parent), `oX_i` (body i in the
//! world), `oX_ee` (end-effector frame in the world) and, with velocity, `v[i]` (body
//! velocity in body coordinates): `v[i] = X_i_p v[p] + S_i qd_i`.
use crate::joint::{add_S, S_times, X_p_i};
use crate::{Data, Model};
use fpu_real::Real;
use nalgebra::SVector;
use spatial_algebra::Motion;

/// Poses of every body and of the end-effector frame.
pub fn forward_kinematics<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    q: &SVector<T, N>,
) {
    for i in 0..N {
        let j = &model.joints()[i];
        data.X_p_i[i] = X_p_i(j, q[i]);
        data.oX_i[i] = match model.parent(i) {
            Some(p) => data.oX_i[p] * data.X_p_i[i],
            None => data.X_p_i[i],
        };
    }
    update_ee(model, data);
}

/// Poses and body velocities: [`body_velocities`], then the world poses from its joint
/// transforms.
pub fn forward_kinematics_vel<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) {
    body_velocities(model, data, q, qd);
    for i in 0..N {
        data.oX_i[i] = match model.parent(i) {
            Some(p) => data.oX_i[p] * data.X_p_i[i],
            None => data.X_p_i[i],
        };
    }
    update_ee(model, data);
}

/// The joint transforms `X_p_i` and body velocities `v` (each body's coordinates) alone:
/// what a recursion over the bodies' momenta needs, without the world poses of
/// [`forward_kinematics_vel`].
pub fn body_velocities<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) {
    for i in 0..N {
        let j = &model.joints()[i];
        data.X_p_i[i] = X_p_i(j, q[i]);
        data.v[i] = match model.parent(i) {
            Some(p) => add_S(&data.X_p_i[i].inv_apply_motion(&data.v[p]), j, qd[i]),
            None => S_times(j, qd[i]),
        };
    }
}

/// `oX_ee` from `oX_i` of the end-effector body.
pub(crate) fn update_ee<T: Real, const N: usize>(model: &Model<T, N>, data: &mut Data<T, N>) {
    if let Some(oX_b) = data.oX_i.get(model.ee_parent()) {
        data.oX_ee = oX_b * model.ee_placement();
    }
}

/// The world-frame velocity `[linear; angular]` of the end-effector frame origin, from `v`
/// after [`forward_kinematics_vel`].
pub fn ee_velocity<T: Real, const N: usize>(model: &Model<T, N>, data: &Data<T, N>) -> Motion<T> {
    match data.v.get(model.ee_parent()) {
        Some(v_b) => {
            let oR_b = data.oX_i[model.ee_parent()].rot;
            let w = oR_b * v_b.w;
            let r = data.oX_ee.trans - data.oX_i[model.ee_parent()].trans;
            Motion { w, v: oR_b * v_b.v + w.cross(&r) }
        }
        None => Motion::zero(),
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::robots::SARCOS_MASTER_ARM;

    /// Alone on a fresh `Data` (no world poses), the body velocities carry the arm's kinetic
    /// energy `qd^T M qd / 2`.
    #[test]
    fn body_velocities_alone_carry_the_kinetic_energy() {
        let m = Model::<f64, 7>::new(&SARCOS_MASTER_ARM).unwrap();
        let q = SVector::from_fn(|i, _| 0.3 + 0.2 * i as f64);
        let qd = SVector::from_fn(|i, _| 0.5 - 0.1 * i as f64);
        let M = *crate::crba::crba(&m, &mut Data::new(), &q);
        let mut d = Data::new();
        body_velocities(&m, &mut d, &q, &qd);
        let bodies: f64 = (0..7).map(|i| m.inertias()[i].kinetic_energy(&d.v[i])).sum();
        let joint = 0.5 * (qd.transpose() * M * qd)[0];
        assert!(joint > 0.1, "a moving arm");
        assert!((bodies - joint).abs() < 1e-12 * joint, "{bodies} vs {joint}");
    }
}
