//! The preallocated workspace of the algorithms (Pinocchio's `Data`).
//!
//! One `Data` per model and thread of control; every algorithm writes its intermediate and
//! final results here, so no call allocates. Fields are public so that tests and callers can
//! read intermediate quantities; what an algorithm leaves valid is said in its docs.
use fpu_real::Real;
use nalgebra::{Matrix6, SMatrix, SVector, Vector6};
use spatial_algebra::{Force, Inertia, Motion, Transform};

/// Workspace for an `N`-joint model.
#[derive(Clone, Debug)]
pub struct Data<T: Real, const N: usize> {
    /// `X_parent_i(q)` (Pinocchio `liMi`): body i coordinates to its parent's.
    pub X_p_i: [Transform<T>; N],
    /// `X_o_i(q)` (Pinocchio `oMi`): pose of body i in the world.
    pub oX_i: [Transform<T>; N],
    /// `X_o_ee(q)`: pose of the end-effector frame in the world.
    pub oX_ee: Transform<T>,
    /// Body velocities, body frame.
    pub v: [Motion<T>; N],
    /// Body spatial accelerations, body frame, of the last algorithm's `qdd`, propagated
    /// from its base acceleration (`-g` in RNEA, ABA and `compute_all`, which so account
    /// for gravity; zero in the `Jdot qd` pass of [`crate::jacobian::ee_acc_bias`]).
    pub a: [Motion<T>; N],
    /// Body forces of the RNEA sweeps: after the backward pass, the force that body i's
    /// joint transmits from its parent, body frame.
    pub f: [Force<T>; N],
    /// Velocity-product accelerations `c_i = v_i x S_i qd_i` (ABA), body frame.
    pub c: [Motion<T>; N],
    /// Articulated bias forces `p_A` (ABA), body frame.
    pub pA: [Force<T>; N],
    /// Composite inertias (CRBA), body frame.
    pub Ic: [Inertia<T>; N],
    /// Articulated-body inertias (ABA), body frame, angular-first.
    pub I_A: [Matrix6<T>; N],
    /// `U_i = I_A S_i` (ABA), angular-first.
    pub U: [Vector6<T>; N],
    /// `D_i = S_i^T U_i` (ABA).
    pub D: [T; N],
    /// `u_i = tau_i - S_i^T p_A` (ABA).
    pub u: [T; N],
    /// Joint torques from RNEA.
    pub tau: SVector<T, N>,
    /// `C(q, qd) + g(q)` from [`crate::rnea::nle`] or [`crate::state::compute_all`].
    pub nle: SVector<T, N>,
    /// `g(q)` from [`crate::rnea::gravity`].
    pub grav: SVector<T, N>,
    /// Joint accelerations from ABA.
    pub qdd: SVector<T, N>,
    /// Joint-space inertia matrix from CRBA (full, symmetric).
    pub M: SMatrix<T, N, N>,
    /// End-effector Jacobian, world-aligned axes at the frame origin, rows `[linear; angular]`.
    pub J: SMatrix<T, 6, N>,
    /// End-effector classical acceleration bias `Jdot qd`, `[linear; angular]`, world axes.
    pub ee_bias: Vector6<T>,
}

impl<T: Real, const N: usize> Default for Data<T, N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real, const N: usize> Data<T, N> {
    /// A zeroed workspace, the poses the identity.
    pub fn new() -> Self {
        // Every field zero (one `memset`), then the identity rotations in one loop: written
        // field by field, with the identities in the initialiser, it compiles to a store per
        // entry on a Cortex-M4F.
        let none = Transform { rot: SMatrix::zeros(), trans: SVector::zeros() };
        let mut data = Self {
            X_p_i: [none; N],
            oX_i: [none; N],
            oX_ee: none,
            v: [Motion::zero(); N],
            a: [Motion::zero(); N],
            f: [Force::zero(); N],
            c: [Motion::zero(); N],
            pA: [Force::zero(); N],
            Ic: [Inertia::zero(); N],
            I_A: [Matrix6::zeros(); N],
            U: [Vector6::zeros(); N],
            D: [T::zero(); N],
            u: [T::zero(); N],
            tau: SVector::zeros(),
            nle: SVector::zeros(),
            grav: SVector::zeros(),
            qdd: SVector::zeros(),
            M: SMatrix::zeros(),
            J: SMatrix::zeros(),
            ee_bias: Vector6::zeros(),
        };
        for X in data.X_p_i.iter_mut().chain(&mut data.oX_i).chain([&mut data.oX_ee]) {
            X.rot.fill_diagonal(T::one());
        }
        data
    }
}
