//! The generalised momentum `p = M(q) qd`, `C^T(q, qd) qd` and the gravity torque `g(q)`,
//! exactly, in one O(N) recursion over the bodies' momenta.
//!
//! In: the model, `q` (rad or m), `qd` (rad/s or m/s), N each. Out: [`Momentum`] with `p`
//! (N m s or N s per joint), `ct_qd = C^T(q, qd) qd` (N m or N per joint), for the
//! Christoffel `C` of the rigid-body model (viscous friction is not part of it), so that
//! `Mdot = C + C^T` holds, and `g` (N m or N per joint), what the observer's momentum
//! balance needs. Leaves the joint transforms `X_p_i` and the body velocities `v` in `data`
//! ([`rbd_dynamics::kinematics::body_velocities`]), not the world poses: the recursion
//! works in body coordinates, and a firmware tick should not pay for poses nobody reads.
//!
//! Route (exact, no differentiation, no `N x N` matrix): with `T = 1/2 sum_k v_k . I_k v_k`
//! the kinetic energy and the Christoffel `C`, `Mdot qd - C qd = dT/dq` (Lagrange's
//! equations against `d/dt (M qd) = Mdot qd + M qdd`), so `C^T qd = Mdot qd - C qd = dT/dq`.
//! In world coordinates a change of `q_i` moves every body of the subtree `nu(i)` of body
//! `i` along the joint's screw `S_i`, which turns the later joint axes
//! (`dS_j/dq_i = S_i x S_j`) and the bodies' inertias alike; the two contributions to
//! `dT/dq_i` cancel but for one term,
//!
//! ```text
//! (M qd)_i     = S_i . H_i,                  H_i = sum_{k in nu(i)} I_k v_k
//! (C^T qd)_i   = (v_i x S_i) . H_i   = -S_i . (v_i x* H_i)
//! ```
//!
//! `H_i` is the momentum of the subtree, accumulated from the leaves like the RNEA's body
//! forces, in each body's own coordinates (the products are frame-invariant). `v_i x S_i`
//! is the world-frame rate of change of the joint axis, so `(C^T qd)_i` is the power of the
//! subtree's momentum on the moving axis. Reference: R. Featherstone, *Rigid Body Dynamics
//! Algorithms*, 2008, sec. 2.9 (momentum) and 5.3 (the backward pass); the identity
//! `C^T qd = Mdot qd - C qd` is the one of S. Haddadin, A. De Luca, A. Albu-Schaeffer,
//! "Robot Collisions: A Survey on Detection, Isolation, and Identification", IEEE T-RO
//! 33(6), 2017, sec. 5. The tests check `p` against CRBA and `C^T qd` against
//! `1/2 qd^T (dM/dq_i) qd` and `Mdot qd - C qd` by finite differences.
//!
//! `g` is the RNEA at `qd = qdd = 0` ([`rbd_dynamics::rnea::gravity`]) on the joint
//! transforms of the velocity pass, its backward pass folded: with the base accelerating at
//! `-g_world` and `a_i = R_i^T a_p` that acceleration in body `i`, the subtree's force in
//! body `i` is `(c_i x a_i, m_i a_i)`, `m_i` the subtree's mass and `c_i` its first moment
//! about the body's origin (`c_p += R_i c_i + m_i t_i` from the leaves), so
//! `g_i = S_i . (c_i x a_i, m_i a_i)`: a 3-vector per body moves to the parent instead of a
//! force. Only the axis component of a cross product is formed where a joint axis is a
//! coordinate axis (as the dynamics crate's `S_dot`), which is what the firmware tick pays for.
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::{kinematics, Data, Model};
use spatial_algebra::{Axis, Force, JointType, Vec3};

/// `p = M qd`, `C^T qd` and `g` at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Momentum<T: Real, const N: usize> {
    /// Generalised momentum `M(q) qd`.
    pub p: SVector<T, N>,
    /// `C^T(q, qd) qd`.
    pub ct_qd: SVector<T, N>,
    /// Gravity torque `g(q)`.
    pub g: SVector<T, N>,
}

/// `a . u` for the joint axis `a`.
#[inline(always)]
fn axis_dot<T: Real>(axis: &Axis<T>, u: &Vec3<T>) -> T {
    match axis {
        Axis::X => u.x,
        Axis::Y => u.y,
        Axis::Z => u.z,
        Axis::General(a) => a.dot(u),
    }
}

/// `a . (u x w)` for the joint axis `a`: one component of the cross product (nalgebra's
/// formula) for a coordinate axis.
#[inline(always)]
fn axis_cross<T: Real>(axis: &Axis<T>, u: &Vec3<T>, w: &Vec3<T>) -> T {
    match axis {
        Axis::X => u.y * w.z - u.z * w.y,
        Axis::Y => u.z * w.x - u.x * w.z,
        Axis::Z => u.x * w.y - u.y * w.x,
        Axis::General(a) => a.dot(&u.cross(w)),
    }
}

/// [`Momentum`] at `(q, qd)` (module docs).
pub fn momentum<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> Momentum<T, N> {
    kinematics::body_velocities(model, data, q, qd);
    // Gravity's forward pass: a pure linear acceleration.
    let mut a = [Vec3::zeros(); N];
    for i in 0..N {
        let a_p = match model.parent(i) {
            Some(p) => a[p],
            None => -model.gravity(),
        };
        a[i] = data.X_p_i[i].rot.tr_mul(&a_p);
    }
    let mut H = [Force::zero(); N];
    let (mut mass, mut first) = ([T::zero(); N], [Vec3::zeros(); N]);
    let z = SVector::zeros();
    let mut out = Momentum { p: z, ct_qd: z, g: z };
    for i in (0..N).rev() {
        let (j, body) = (&model.joints()[i], &model.inertias()[i]);
        let v = &data.v[i];
        H[i] += body.mul_motion(v);
        mass[i] += body.m;
        first[i] += body.h;
        let (h, axis) = (&H[i], j.axis());
        (out.p[i], out.ct_qd[i], out.g[i]) = match j.kind() {
            // S . (v x* H) = a . (w x n + v x f) for a revolute joint, a . (w x f) for a
            // prismatic one.
            JointType::Revolute => (
                axis_dot(axis, &h.n),
                -(axis_cross(axis, &v.w, &h.n) + axis_cross(axis, &v.v, &h.f)),
                axis_cross(axis, &first[i], &a[i]),
            ),
            JointType::Prismatic => (
                axis_dot(axis, &h.f),
                -axis_cross(axis, &v.w, &h.f),
                mass[i] * axis_dot(axis, &a[i]),
            ),
        };
        if let Some(p) = model.parent(i) {
            let X = &data.X_p_i[i];
            H[p] += X.apply_force(&H[i]);
            mass[p] += mass[i];
            first[p] += X.rot * first[i] + X.trans * mass[i];
        }
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;
    use crate::test_util::{arm, posture, velocity};
    use rbd_dynamics::{crba, rnea};

    type V7 = SVector<f64, 7>;

    fn mass(model: &Model<f64, 7>, q: &V7) -> nalgebra::SMatrix<f64, 7, 7> {
        *crba::crba(model, &mut Data::new(), q)
    }

    #[test]
    fn p_is_the_mass_matrix_times_qd() {
        let model = arm::<f64>();
        for s in 0..5 {
            let (q, qd) = (posture::<f64>(s as f64), velocity::<f64>(s as f64));
            let m = momentum(&model, &mut Data::new(), &q, &qd);
            let err = (m.p - mass(&model, &q) * qd).amax();
            assert!(err < 1e-12, "{err}");
        }
    }

    #[test]
    fn ct_qd_is_the_kinetic_energy_gradient_and_mdot_qd_minus_c_qd() {
        let model = arm::<f64>();
        let h = 1e-6;
        for s in 0..5 {
            let (q, qd) = (posture::<f64>(s as f64), velocity::<f64>(s as f64));
            let m = momentum(&model, &mut Data::new(), &q, &qd);
            // 1/2 qd^T dM/dq_i qd by central differences.
            let grad = V7::from_fn(|i, _| {
                let mut e = V7::zeros();
                e[i] = h;
                let dM = (mass(&model, &(q + e)) - mass(&model, &(q - e))) / (2.0 * h);
                0.5 * (qd.transpose() * dM * qd)[(0, 0)]
            });
            assert!((m.ct_qd - grad).amax() < 1e-7, "{}", (m.ct_qd - grad).amax());
            // Mdot qd - C qd, Mdot along qd by central differences, C qd from the RNEA.
            let Mdot = (mass(&model, &(q + qd * h)) - mass(&model, &(q - qd * h))) / (2.0 * h);
            let mut d = Data::new();
            let c_qd = *rnea::nle(&model, &mut d, &q, &qd) - *rnea::gravity(&model, &mut d, &q);
            let other = Mdot * qd - c_qd;
            assert!((m.ct_qd - other).amax() < 1e-7, "{}", (m.ct_qd - other).amax());
            // Nonzero, so that the comparison says something.
            assert!(m.ct_qd.amax() > 1e-2);
        }
    }

    #[test]
    fn g_is_the_rnea_gravity() {
        let model = arm::<f64>();
        for s in 0..5 {
            let (q, qd) = (posture::<f64>(s as f64), velocity::<f64>(s as f64));
            let m = momentum(&model, &mut Data::new(), &q, &qd);
            let g = *rnea::gravity(&model, &mut Data::new(), &q);
            assert!((m.g - g).amax() < 1e-12 * g.amax(), "{}", m.g - g);
            assert!(g.amax() > 1.0);
        }
    }

    /// A tree of four joints (1 and 2 children of 0, 3 of 2) with a prismatic joint, skew
    /// axes, rotated placements and offset centres of mass: every branch of the recursion.
    fn tree() -> Model<f64, 4> {
        use rbd_dynamics::{JointSpec, ModelSpec};
        let (c, s) = (0.6f64, 0.8f64);
        let joint = |kind, axis, parent, xyz, rot| JointSpec {
            kind,
            axis,
            parent,
            xyz,
            rot,
            mass: 1.5,
            com: [0.05, -0.02, 0.1],
            inertia_com: [[0.03, 0.001, 0.0], [0.001, 0.035, 0.002], [0.0, 0.002, 0.025]],
            q_min: -3.0,
            q_max: 3.0,
            qd_max: 10.0,
            tau_max: 100.0,
            viscous: 0.0,
        };
        let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let rot = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
        let spec = ModelSpec {
            joints: [
                joint(JointType::Revolute, [0.0, 0.0, 1.0], None, [0.0; 3], id),
                joint(JointType::Prismatic, [0.3, 0.4, 0.5], Some(0), [0.1, 0.0, 0.2], rot),
                joint(JointType::Revolute, [0.0, 1.0, 1.0], Some(0), [0.0, 0.2, 0.3], rot),
                joint(JointType::Revolute, [1.0, 0.0, 0.0], Some(2), [0.3, 0.0, 0.0], id),
            ],
            gravity: [0.0, 0.0, -9.81],
            ee_parent: 3,
            ee_xyz: [0.1, 0.0, 0.0],
            ee_rot: id,
        };
        match Model::new(&spec) {
            Ok(m) => m,
            Err(e) => panic!("test tree refused: {e:?}"),
        }
    }

    #[test]
    fn a_tree_with_a_prismatic_joint_and_skew_axes() {
        type V4 = SVector<f64, 4>;
        let model = tree();
        let mass = |q: &V4| *crba::crba(&model, &mut Data::new(), q);
        let h = 1e-6;
        for k in 0..3 {
            let q = V4::from_fn(|i, _| 0.4 * (1.3 * k as f64 + i as f64).sin());
            let qd = V4::from_fn(|i, _| 0.9 * (0.7 * k as f64 + 2.0 * i as f64).cos());
            let m = momentum(&model, &mut Data::new(), &q, &qd);
            assert!((m.p - mass(&q) * qd).amax() < 1e-12, "{}", m.p - mass(&q) * qd);
            let grad = V4::from_fn(|i, _| {
                let mut e = V4::zeros();
                e[i] = h;
                let dM = (mass(&(q + e)) - mass(&(q - e))) / (2.0 * h);
                0.5 * (qd.transpose() * dM * qd)[(0, 0)]
            });
            assert!((m.ct_qd - grad).amax() < 1e-7, "{}", m.ct_qd - grad);
            let g = *rnea::gravity(&model, &mut Data::new(), &q);
            assert!((m.g - g).amax() < 1e-12, "{}", m.g - g);
            assert!(m.ct_qd.amax() > 1e-3 && g.amax() > 1.0);
        }
    }

    #[test]
    fn f32_agrees_with_f64() {
        let (m64, m32) = (arm::<f64>(), arm::<f32>());
        let (q, qd) = (posture::<f64>(1.0), velocity::<f64>(1.0));
        let a = momentum(&m64, &mut Data::new(), &q, &qd);
        let b = momentum(&m32, &mut Data::new(), &q.cast::<f32>(), &qd.cast::<f32>());
        let scale = a.ct_qd.amax().max(a.p.amax());
        assert!((b.ct_qd.cast::<f64>() - a.ct_qd).amax() < 1e-5 * scale);
        assert!((b.p.cast::<f64>() - a.p).amax() < 1e-5 * scale);
    }
}
