//! The immutable robot model (Pinocchio's `Model`): joints, placements, inertias, limits.
//!
//! A model is built once and validated: from a [`ModelSpec`] (plain `f64` arrays,
//! `const`-constructible) by [`Model::new`], or from parts already converted to `f32`/`f64`
//! by [`Model::from_parts`], a `const fn`, so that a model generated into firmware is checked
//! at compile time. Both run the same checks (see [`ModelParts`]'s module), as do the loaders
//! and [`Model::with_inertias`] / [`Model::with_viscous`]. Its fields are private, and the
//! only way around the physical checks is by name: [`Model::with_inertias_unchecked`] and
//! [`Model::with_viscous_unchecked`], for parameter sets that may be non-physical on purpose;
//! the chain's structure, what the algorithms rely on, is always checked. The algorithms read
//! the model through the accessors. Bodies are numbered like their joints,
//! parents before children (`parent(i) < i`), so every recursion is a forward or backward
//! sweep over `0..N`.
//!
//! Frames: joint i's frame is body i's frame. `placement` is `X_parent_i` at `q_i = 0`, and
//! `X_parent_i(q) = placement * X_J(q_i)` (the same convention as Pinocchio and URDF).
use fpu_real::Real;
use nalgebra::SVector;
use spatial_algebra::{Axis, Inertia, JointType, Mat3, Transform, Vec3};

mod parts;
pub(crate) use parts::checks_f64;
pub use parts::ModelParts;

/// One joint as plain `f64` data (`const`-constructible).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointSpec {
    /// Revolute or prismatic.
    pub kind: JointType,
    /// Unit axis in the joint's own frame (normalised by [`Model::new`]).
    pub axis: [f64; 3],
    /// Index of the parent joint, `None` for the base.
    pub parent: Option<usize>,
    /// Translation of the placement (joint origin in the parent frame at q = 0).
    pub xyz: [f64; 3],
    /// Rotation of the placement, row-major, `parent_R_joint`.
    pub rot: [[f64; 3]; 3],
    /// Link mass (kg).
    pub mass: f64,
    /// Centre of mass in the joint frame (m).
    pub com: [f64; 3],
    /// Rotational inertia about the centre of mass, joint-frame axes (kg m^2), row-major.
    pub inertia_com: [[f64; 3]; 3],
    /// Lower position limit.
    pub q_min: f64,
    /// Upper position limit.
    pub q_max: f64,
    /// Velocity limit (magnitude).
    pub qd_max: f64,
    /// Torque (or force) limit (magnitude); 0 means the joint is not driven (see
    /// [`crate::safe`]), so "no limit" is a large number.
    pub tau_max: f64,
    /// Viscous friction coefficient (N m s / rad).
    pub viscous: f64,
}

/// A whole chain as plain `f64` data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelSpec<const N: usize> {
    /// The joints, parents first.
    pub joints: [JointSpec; N],
    /// Gravity acceleration in the world frame (m/s^2), e.g. `[0, 0, -9.81]`.
    pub gravity: [f64; 3],
    /// Joint the end-effector frame is fixed to.
    pub ee_parent: usize,
    /// End-effector frame origin in that joint's frame.
    pub ee_xyz: [f64; 3],
    /// End-effector frame rotation in that joint's frame, row-major.
    pub ee_rot: [[f64; 3]; 3],
}

/// Why a [`ModelSpec`] was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelError {
    /// A number is NaN or infinite (joint index).
    NonFinite(usize),
    /// `parent[i]` is not an earlier joint (joint index).
    BadParent(usize),
    /// The joint axis has zero length (joint index).
    ZeroAxis(usize),
    /// A rotation is not orthonormal with determinant 1 (joint index; `N` = end effector).
    BadRotation(usize),
    /// Negative mass (joint index).
    NegativeMass(usize),
    /// Inertia about the COM not symmetric, not positive semidefinite, or violating the
    /// triangle inequalities (joint index).
    BadInertia(usize),
    /// Lower limit above upper limit, or negative velocity/torque limit (joint index).
    BadLimits(usize),
    /// The end-effector parent is not a joint.
    BadEndEffector,
}

/// One validated joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint<T: Real> {
    kind: JointType,
    axis: Axis<T>,
    parent: Option<usize>,
    placement: Transform<T>,
}

impl<T: Real> Joint<T> {
    /// A joint from its parts; checked when the model is assembled ([`Model::from_parts`]).
    #[inline]
    pub const fn new(
        kind: JointType,
        axis: Axis<T>,
        parent: Option<usize>,
        placement: Transform<T>,
    ) -> Self {
        Self { kind, axis, parent, placement }
    }

    /// Revolute or prismatic.
    #[inline]
    pub fn kind(&self) -> JointType {
        self.kind
    }

    /// Unit axis in the joint frame, coordinate axes singled out.
    #[inline]
    pub fn axis(&self) -> &Axis<T> {
        &self.axis
    }

    /// Parent joint, `None` for the base; in a [`Model`] always an earlier joint.
    #[inline]
    pub fn parent(&self) -> Option<usize> {
        self.parent
    }

    /// `X_parent_i` at `q_i = 0`.
    #[inline]
    pub fn placement(&self) -> &Transform<T> {
        &self.placement
    }
}

/// The validated, immutable model of an `N`-joint chain.
///
/// Built by [`Model::new`] (from a [`ModelSpec`]) or, in `const` context for firmware,
/// [`Model::from_parts`]; both refuse what is not a chain of physical bodies, so the
/// algorithms rely on `parent(i) < i` and `ee_parent < N`. Read through the accessors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model<T: Real, const N: usize> {
    joints: [Joint<T>; N],
    inertias: [Inertia<T>; N],
    viscous: SVector<T, N>,
    q_min: SVector<T, N>,
    q_max: SVector<T, N>,
    qd_max: SVector<T, N>,
    tau_max: SVector<T, N>,
    gravity: Vec3<T>,
    ee_parent: usize,
    ee_placement: Transform<T>,
}

fn mat3<T: Real>(r: &[[f64; 3]; 3]) -> Mat3<T> {
    Mat3::from_fn(|i, j| T::c(r[i][j]))
}

/// A placement rotation with entries below 1e-15 set to exactly 0. Such entries are rounding
/// residues (URDF rpy at multiples of pi/2 give 2e-16, 1e-24, 1e-29), below the rounding
/// error of the unit rows themselves, so zeroing them changes nothing physical; kept, their
/// products underflow to `f32` denormals, which are slow on x86 (2x on the iiwa's CRBA).
/// Entries like the iiwa's 2e-13 come from its 11-digit pi/2 in the URDF and are kept.
fn rot3<T: Real>(r: &[[f64; 3]; 3]) -> Mat3<T> {
    Mat3::from_fn(|i, j| T::c(if r[i][j].abs() < 1e-15 { 0.0 } else { r[i][j] }))
}

fn vec3<T: Real>(v: &[f64; 3]) -> Vec3<T> {
    Vec3::new(T::c(v[0]), T::c(v[1]), T::c(v[2]))
}

/// Joint `js` in `T`: axis normalised and classified, placement rounding residues zeroed.
fn joint_of<T: Real>(js: &JointSpec) -> Joint<T> {
    let a = vec3::<f64>(&js.axis);
    let unit = a / a.norm();
    Joint {
        kind: js.kind,
        axis: Axis::classify(Vec3::new(T::c(unit.x), T::c(unit.y), T::c(unit.z))),
        parent: js.parent,
        placement: Transform::new(rot3(&js.rot), vec3(&js.xyz)),
    }
}

/// Body `js` in `T`, about the joint frame's origin.
fn inertia_of<T: Real>(js: &JointSpec) -> Inertia<T> {
    Inertia::from_com(T::c(js.mass), vec3(&js.com), mat3(&js.inertia_com))
}

/// Joint `i` of a spec: converted to `f64` and checked like parts ([`checks_f64`]). A zero
/// axis is refused first, since normalising it would turn it into NaNs.
pub(crate) fn check_joint_spec(i: usize, js: &JointSpec) -> Result<(), ModelError> {
    if vec3::<f64>(&js.axis).norm() < 1e-12 {
        return Err(ModelError::ZeroAxis(i));
    }
    let limits = [js.viscous, js.q_min, js.q_max, js.qd_max, js.tau_max];
    checks_f64::check_joint(i, &joint_of(js), &inertia_of(js), limits)
}

/// The end-effector frame and gravity of an `n`-joint spec, checked like parts.
pub(crate) fn check_frame_spec(
    n: usize,
    gravity: &[f64; 3],
    ee_parent: usize,
    ee_xyz: &[f64; 3],
    ee_rot: &[[f64; 3]; 3],
) -> Result<(), ModelError> {
    let ee = Transform::new(rot3(ee_rot), vec3(ee_xyz));
    checks_f64::check_frame(n, ee_parent, &vec3(gravity), &ee)
}

impl<T: Real, const N: usize> Model<T, N> {
    /// Validates a spec and converts it to `T`.
    pub fn new(spec: &ModelSpec<N>) -> Result<Self, ModelError> {
        let mut joints = [Joint {
            kind: JointType::Revolute,
            axis: Axis::Z,
            parent: None,
            placement: Transform::identity(),
        }; N];
        let mut inertias = [Inertia::zero(); N];
        let mut viscous = SVector::<T, N>::zeros();
        let (mut q_min, mut q_max) = (SVector::<T, N>::zeros(), SVector::<T, N>::zeros());
        let (mut qd_max, mut tau_max) = (SVector::<T, N>::zeros(), SVector::<T, N>::zeros());
        for (i, js) in spec.joints.iter().enumerate() {
            check_joint_spec(i, js)?;
            joints[i] = joint_of(js);
            inertias[i] = inertia_of(js);
            viscous[i] = T::c(js.viscous);
            q_min[i] = T::c(js.q_min);
            q_max[i] = T::c(js.q_max);
            qd_max[i] = T::c(js.qd_max);
            tau_max[i] = T::c(js.tau_max);
        }
        check_frame_spec(N, &spec.gravity, spec.ee_parent, &spec.ee_xyz, &spec.ee_rot)?;
        Ok(Self {
            joints,
            inertias,
            viscous,
            q_min,
            q_max,
            qd_max,
            tau_max,
            gravity: vec3(&spec.gravity),
            ee_parent: spec.ee_parent,
            ee_placement: Transform::new(rot3(&spec.ee_rot), vec3(&spec.ee_xyz)),
        })
    }

    /// The parent joint of joint `i`: an earlier joint (`< i`, guaranteed by construction),
    /// `None` for a base joint or an `i` out of range. The filter restates the invariant
    /// for the optimiser: with it, the sweeps' `data[p]` is provably in bounds and no panic
    /// path is linked (the firmware links against `panic-never`).
    #[inline]
    pub fn parent(&self, i: usize) -> Option<usize> {
        self.joints.get(i).and_then(|j| j.parent).filter(|&p| p < i)
    }

    /// Joints, parents first.
    #[inline]
    pub fn joints(&self) -> &[Joint<T>; N] {
        &self.joints
    }

    /// Spatial inertia of body i about joint frame i's origin, in that frame.
    #[inline]
    pub fn inertias(&self) -> &[Inertia<T>; N] {
        &self.inertias
    }

    /// Viscous friction coefficients (N m s / rad).
    #[inline]
    pub fn viscous(&self) -> &SVector<T, N> {
        &self.viscous
    }

    /// Lower position limits.
    #[inline]
    pub fn q_min(&self) -> &SVector<T, N> {
        &self.q_min
    }

    /// Upper position limits.
    #[inline]
    pub fn q_max(&self) -> &SVector<T, N> {
        &self.q_max
    }

    /// Velocity limits (magnitudes).
    #[inline]
    pub fn qd_max(&self) -> &SVector<T, N> {
        &self.qd_max
    }

    /// Torque limits (magnitudes; 0: not driven, see [`crate::safe`]).
    #[inline]
    pub fn tau_max(&self) -> &SVector<T, N> {
        &self.tau_max
    }

    /// Gravity in the world frame (m/s^2).
    #[inline]
    pub fn gravity(&self) -> &Vec3<T> {
        &self.gravity
    }

    /// Body carrying the end-effector frame (`< N`).
    #[inline]
    pub fn ee_parent(&self) -> usize {
        self.ee_parent
    }

    /// `X_parent_ee`: the end-effector frame in its body's frame.
    #[inline]
    pub fn ee_placement(&self) -> &Transform<T> {
        &self.ee_placement
    }

    /// The model's parts (to print a generated model, or to change one and re-validate it
    /// with [`Model::from_parts`]).
    pub fn parts(&self) -> ModelParts<T, N> {
        ModelParts {
            joints: self.joints,
            inertias: self.inertias,
            viscous: self.viscous,
            q_min: self.q_min,
            q_max: self.q_max,
            qd_max: self.qd_max,
            tau_max: self.tau_max,
            gravity: self.gravity,
            ee_parent: self.ee_parent,
            ee_placement: self.ee_placement,
        }
    }

    /// The same model with the body inertias replaced, not checked for physical consistency:
    /// for sets that may be non-physical on purpose (identified parameters, injected
    /// faults). The checked form is [`Model::with_inertias`].
    pub fn with_inertias_unchecked(&self, inertias: [Inertia<T>; N]) -> Self {
        Self { inertias, ..*self }
    }

    /// The same model with other viscous friction coefficients, not checked (identified ones
    /// may be negative). The checked form is [`Model::with_viscous`].
    pub fn with_viscous_unchecked(&self, viscous: SVector<T, N>) -> Self {
        Self { viscous, ..*self }
    }
}
