//! The `const` path to a [`Model`]: parts already in `f32` or `f64`, validated in const
//! evaluation, for models embedded in firmware.
//!
//! In: [`ModelParts`] (the model's fields, e.g. printed by a generator from a model that
//! [`Model::new`] converted on the host, so the image needs no `f64` code). Out: the model,
//! or the first [`ModelError`]. A generated model is written
//! `static MODEL: Model<f32, 7> = match Model::from_parts(PARTS) { Ok(m) => m, Err(_) => panic!("..") };`,
//! so an invalid one fails to compile (the `panic!` runs in const evaluation) and never at
//! run time.
//!
//! These are the model's only checks: [`Model::new`] runs the `f64` ones on its spec
//! converted to `f64`, the loaders on theirs (mapping the joint index of the error to a
//! name), [`Model::with_inertias`] and [`Model::with_viscous`] on the changed parts. They
//! refuse: non-finite numbers; parents that are not earlier joints; a general axis not of unit
//! length; rotations not orthonormal with determinant 1; negative mass; an `I` that is not
//! symmetric or a pseudo-inertia `J = [[tr(I)/2 1 - I, h], [h^T, m]]` that is not positive
//! semidefinite, which is "`I_c` positive semidefinite with the triangle inequalities of its
//! principal moments" stated about the frame origin (P. M. Wensing, S. Kim, J.-J. E. Slotine,
//! "Linear matrix inequalities for physically consistent inertial parameter identification",
//! IEEE RA-L 3(1), 2018); limits out of order, negative velocity or torque limits or friction;
//! an end-effector body that is not a joint. Trait methods cannot be called in a `const fn`,
//! so the checks are written once per scalar type (a macro), with tolerances for that type's
//! rounding.
use super::{Joint, Model, ModelError};
use nalgebra::SVector;
use spatial_algebra::{Axis, Inertia, Mat3, Transform, Vec3};

/// The fields of a [`Model`], unchecked; [`Model::from_parts`] validates them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelParts<T: fpu_real::Real, const N: usize> {
    /// Joints, parents first.
    pub joints: [Joint<T>; N],
    /// Spatial inertia of body i about joint frame i's origin, in that frame.
    pub inertias: [Inertia<T>; N],
    /// Viscous friction coefficients.
    pub viscous: SVector<T, N>,
    /// Lower position limits.
    pub q_min: SVector<T, N>,
    /// Upper position limits.
    pub q_max: SVector<T, N>,
    /// Velocity limits.
    pub qd_max: SVector<T, N>,
    /// Torque limits (magnitudes).
    pub tau_max: SVector<T, N>,
    /// Gravity in the world frame.
    pub gravity: Vec3<T>,
    /// Body carrying the end-effector frame.
    pub ee_parent: usize,
    /// `X_parent_ee`.
    pub ee_placement: Transform<T>,
}

macro_rules! const_path {
    ($module:ident, $t:ty, $tol_unit:expr, $tol_inertia:expr) => {
        pub(crate) mod $module {
            use super::*;
            type T = $t;

            const fn at(v: &Vec3<T>, k: usize) -> T {
                v.data.0[0][k]
            }

            const fn m3(m: &Mat3<T>, r: usize, c: usize) -> T {
                m.data.0[c][r]
            }

            const fn abs(x: T) -> T {
                if x < 0.0 {
                    -x
                } else {
                    x
                }
            }

            const fn finite3(v: &Vec3<T>) -> bool {
                at(v, 0).is_finite() && at(v, 1).is_finite() && at(v, 2).is_finite()
            }

            const fn finite33(m: &Mat3<T>) -> bool {
                let mut k = 0;
                while k < 9 {
                    if !m.data.0[k / 3][k % 3].is_finite() {
                        return false;
                    }
                    k += 1;
                }
                true
            }

            const fn finite_transform(x: &Transform<T>) -> bool {
                finite33(&x.rot) && finite3(&x.trans)
            }

            /// `R^T R = 1` and `det R = 1`, entrywise within the tolerance.
            const fn is_rotation(r: &Mat3<T>) -> bool {
                let mut err: T = 0.0;
                let mut k = 0;
                while k < 9 {
                    let (a, b) = (k / 3, k % 3);
                    let dot = m3(r, 0, a) * m3(r, 0, b)
                        + m3(r, 1, a) * m3(r, 1, b)
                        + m3(r, 2, a) * m3(r, 2, b);
                    let e = abs(dot - if a == b { 1.0 } else { 0.0 });
                    if e > err {
                        err = e;
                    }
                    k += 1;
                }
                let det = m3(r, 0, 0) * (m3(r, 1, 1) * m3(r, 2, 2) - m3(r, 1, 2) * m3(r, 2, 1))
                    - m3(r, 0, 1) * (m3(r, 1, 0) * m3(r, 2, 2) - m3(r, 1, 2) * m3(r, 2, 0))
                    + m3(r, 0, 2) * (m3(r, 1, 0) * m3(r, 2, 1) - m3(r, 1, 1) * m3(r, 2, 0));
                err < $tol_unit && abs(det - 1.0) < $tol_unit
            }

            /// `I` symmetric and `J + tol s 1` positive definite (every pivot of its
            /// `L D L^T` positive), `s` the largest entry of `J`.
            pub(crate) const fn is_physical(b: &Inertia<T>) -> bool {
                let half_trace = 0.5 * (m3(&b.I, 0, 0) + m3(&b.I, 1, 1) + m3(&b.I, 2, 2));
                let mut j = [[0.0 as T; 4]; 4];
                let mut scale = abs(b.m);
                let mut k = 0;
                while k < 9 {
                    let (r, c) = (k / 3, k % 3);
                    j[r][c] = if r == c { half_trace } else { 0.0 } - m3(&b.I, r, c);
                    if abs(j[r][c]) > scale {
                        scale = abs(j[r][c]);
                    }
                    k += 1;
                }
                let mut k = 0;
                while k < 3 {
                    (j[k][3], j[3][k]) = (at(&b.h, k), at(&b.h, k));
                    if abs(j[k][3]) > scale {
                        scale = abs(j[k][3]);
                    }
                    k += 1;
                }
                j[3][3] = b.m;
                let mut k = 0;
                while k < 9 {
                    let (r, c) = (k / 3, k % 3);
                    if abs(m3(&b.I, r, c) - m3(&b.I, c, r)) > $tol_inertia * scale {
                        return false;
                    }
                    k += 1;
                }
                let shift = $tol_inertia * scale + <$t>::MIN_POSITIVE;
                // L D L^T in place: column c of L below the diagonal, D on the diagonal.
                let mut c = 0;
                while c < 4 {
                    let mut d = j[c][c] + shift;
                    let mut k = 0;
                    while k < c {
                        d -= j[c][k] * j[c][k] * j[k][k];
                        k += 1;
                    }
                    if !(d > 0.0) {
                        return false;
                    }
                    j[c][c] = d;
                    let mut r = c + 1;
                    while r < 4 {
                        let mut x = j[r][c];
                        let mut k = 0;
                        while k < c {
                            x -= j[r][k] * j[c][k] * j[k][k];
                            k += 1;
                        }
                        j[r][c] = x / d;
                        r += 1;
                    }
                    c += 1;
                }
                true
            }

            /// Joint `i`: its placement and axis, its body, and its limits and friction
            /// (`[viscous, q_min, q_max, qd_max, tau_max]`).
            pub(crate) const fn check_joint(
                i: usize,
                joint: &Joint<T>,
                body: &Inertia<T>,
                limits: [T; 5],
            ) -> Result<(), ModelError> {
                let [visc, lo, hi, qd, tau] = limits;
                let axis_finite = match &joint.axis {
                    Axis::General(a) => finite3(a),
                    _ => true,
                };
                if !(axis_finite
                    && finite_transform(&joint.placement)
                    && body.m.is_finite()
                    && finite3(&body.h)
                    && finite33(&body.I)
                    && visc.is_finite()
                    && lo.is_finite()
                    && hi.is_finite()
                    && qd.is_finite()
                    && tau.is_finite())
                {
                    return Err(ModelError::NonFinite(i));
                }
                if let Some(parent) = joint.parent {
                    if parent >= i {
                        return Err(ModelError::BadParent(i));
                    }
                }
                if let Axis::General(a) = &joint.axis {
                    let len2 = at(a, 0) * at(a, 0) + at(a, 1) * at(a, 1) + at(a, 2) * at(a, 2);
                    if !(abs(len2 - 1.0) < $tol_unit) {
                        return Err(ModelError::ZeroAxis(i));
                    }
                }
                if !is_rotation(&joint.placement.rot) {
                    return Err(ModelError::BadRotation(i));
                }
                if body.m < 0.0 {
                    return Err(ModelError::NegativeMass(i));
                }
                if !is_physical(body) {
                    return Err(ModelError::BadInertia(i));
                }
                if lo > hi || qd < 0.0 || tau < 0.0 || visc < 0.0 {
                    return Err(ModelError::BadLimits(i));
                }
                Ok(())
            }

            /// The end-effector frame of an `n`-joint chain, and gravity (errors name joint
            /// `n`).
            pub(crate) const fn check_frame(
                n: usize,
                ee_parent: usize,
                gravity: &Vec3<T>,
                ee_placement: &Transform<T>,
            ) -> Result<(), ModelError> {
                if ee_parent >= n {
                    return Err(ModelError::BadEndEffector);
                }
                if !finite3(gravity) || !finite_transform(ee_placement) {
                    return Err(ModelError::NonFinite(n));
                }
                if !is_rotation(&ee_placement.rot) {
                    return Err(ModelError::BadRotation(n));
                }
                Ok(())
            }

            const fn check<const N: usize>(p: &ModelParts<T, N>) -> Result<(), ModelError> {
                let mut i = 0;
                while i < N {
                    let limits = [
                        p.viscous.data.0[0][i],
                        p.q_min.data.0[0][i],
                        p.q_max.data.0[0][i],
                        p.qd_max.data.0[0][i],
                        p.tau_max.data.0[0][i],
                    ];
                    if let Err(e) = check_joint(i, &p.joints[i], &p.inertias[i], limits) {
                        return Err(e);
                    }
                    i += 1;
                }
                check_frame(N, p.ee_parent, &p.gravity, &p.ee_placement)
            }

            impl<const N: usize> Model<T, N> {
                /// Validates converted parts, in `const` context too: refuses what
                /// [`Model::new`] refuses, with tolerances for this scalar's rounding.
                /// Generated firmware models are written `static MODEL: Model<f32, N> =
                /// match Model::from_parts(..) { Ok(m) => m, Err(_) => panic!("..") };`: an
                /// invalid one fails to compile.
                pub const fn from_parts(p: ModelParts<T, N>) -> Result<Self, ModelError> {
                    if let Err(e) = check(&p) {
                        return Err(e);
                    }
                    Ok(Self {
                        joints: p.joints,
                        inertias: p.inertias,
                        viscous: p.viscous,
                        q_min: p.q_min,
                        q_max: p.q_max,
                        qd_max: p.qd_max,
                        tau_max: p.tau_max,
                        gravity: p.gravity,
                        ee_parent: p.ee_parent,
                        ee_placement: p.ee_placement,
                    })
                }

                /// The same model with the body inertias replaced (perturbation, payload),
                /// validated like a new one: `Err` names the first refused joint index. For
                /// a set that may be non-physical on purpose,
                /// [`Model::with_inertias_unchecked`].
                pub fn with_inertias(&self, inertias: [Inertia<T>; N]) -> Result<Self, ModelError> {
                    Self::from_parts(ModelParts { inertias, ..self.parts() })
                }

                /// The same model with other viscous friction coefficients, validated (a
                /// negative one is [`ModelError::BadLimits`] of its joint). Unchecked:
                /// [`Model::with_viscous_unchecked`].
                pub fn with_viscous(&self, viscous: SVector<T, N>) -> Result<Self, ModelError> {
                    Self::from_parts(ModelParts { viscous, ..self.parts() })
                }
            }
        }
    };
}

// Tolerances: for `f64` (also `Model::new`'s, which checks its spec converted to `f64`) 1e-6
// on rotations and 1e-9 of the scale on inertias;
// for `f32`, whose rounding of a unit entry alone is 6e-8, 1e-5 and 1e-6.
const_path!(checks_f64, f64, 1e-6, 1e-9);
const_path!(checks_f32, f32, 1e-5, 1e-6);
