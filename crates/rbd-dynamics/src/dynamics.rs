//! The seam between the algorithms and their users: [`Dynamics`] gives the quantities a
//! control tick, the servo loop and the emulator need, from the generic algorithms of this
//! crate (implemented by [`Model`] itself) or from robot-specialised generated code (the
//! types in [`crate::generated`], made by `cargo xtask codegen-model --dynamics`).
//!
//! Each method fills fields of a [`Data`] and names them; what it leaves in the other fields
//! is unspecified (the generic algorithms leave their intermediates, generated code writes
//! only the outputs). The generated functions compute the same quantities as the generic
//! ones, to rounding (tests: 1e-12 relative in `f64`).
use crate::{jacobian, jacobian_dot, kinematics, state, Data, Model};
use fpu_real::Real;
use nalgebra::{SMatrix, SVector, Vector6};

/// Kinematics and dynamics of one `N`-joint robot (see the module docs). Every method but
/// [`Dynamics::model`] has the generic algorithm as its default, inlined: through the trait a
/// [`Model`] costs exactly what the direct call costs.
pub trait Dynamics<T: Real, const N: usize> {
    /// The model: limits, friction, gravity, and the numbers the generic algorithms use.
    fn model(&self) -> &Model<T, N>;

    /// Everything a control tick needs at `(q, qd)`: `oX_ee`, `J`, `ee_bias` (`Jdot qd`),
    /// `nle` (`C + g`) and `M`.
    #[inline(always)]
    fn compute_all(&self, data: &mut Data<T, N>, q: &SVector<T, N>, qd: &SVector<T, N>) {
        state::compute_all(self.model(), data, q, qd);
    }

    /// Body poses `oX_i` and the end-effector pose `oX_ee` at `q`.
    #[inline(always)]
    fn forward_kinematics(&self, data: &mut Data<T, N>, q: &SVector<T, N>) {
        kinematics::forward_kinematics(self.model(), data, q);
    }

    /// The end-effector Jacobian `J` (and `oX_ee`) at `q`.
    #[inline(always)]
    fn jacobian<'a>(&self, data: &'a mut Data<T, N>, q: &SVector<T, N>) -> &'a SMatrix<T, 6, N> {
        kinematics::forward_kinematics(self.model(), data, q);
        jacobian::ee_jacobian(self.model(), data);
        &data.J
    }

    /// The end-effector's classical `Jdot qd` (`ee_bias`) at `(q, qd)`.
    #[inline(always)]
    fn jacobian_bias<'a>(
        &self,
        data: &'a mut Data<T, N>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
    ) -> &'a Vector6<T> {
        kinematics::forward_kinematics_vel(self.model(), data, q, qd);
        jacobian::ee_acc_bias(self.model(), data, qd);
        &data.ee_bias
    }

    /// `tau = M qdd + C + g` (`tau`).
    #[inline(always)]
    fn rnea<'a>(
        &self,
        data: &'a mut Data<T, N>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        qdd: &SVector<T, N>,
    ) -> &'a SVector<T, N> {
        crate::rnea::rnea(self.model(), data, q, qd, qdd)
    }

    /// The end-effector's `Jdot` (6 x N, the layout of `J`) at `(q, qd)`, with `data` after
    /// [`Dynamics::compute_all`] at the same state. The default computes it from `data.J`
    /// and `qd` alone ([`jacobian_dot::from_jacobian`]: generated code keeps no body poses
    /// or velocities); [`Model`] uses the spatial algorithm on the body poses and velocities
    /// its `compute_all` leaves.
    #[inline(always)]
    fn jacobian_dot(
        &self,
        data: &mut Data<T, N>,
        _q: &SVector<T, N>,
        qd: &SVector<T, N>,
    ) -> SMatrix<T, 6, N> {
        jacobian_dot::from_jacobian(&data.J, qd)
    }

    /// `C + g` (`nle`).
    #[inline(always)]
    fn nle<'a>(
        &self,
        data: &'a mut Data<T, N>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
    ) -> &'a SVector<T, N> {
        crate::rnea::nle(self.model(), data, q, qd)
    }

    /// `g` (`grav`).
    #[inline(always)]
    fn gravity<'a>(&self, data: &'a mut Data<T, N>, q: &SVector<T, N>) -> &'a SVector<T, N> {
        crate::rnea::gravity(self.model(), data, q)
    }

    /// `M(q)` (`M`).
    #[inline(always)]
    fn crba<'a>(&self, data: &'a mut Data<T, N>, q: &SVector<T, N>) -> &'a SMatrix<T, N, N> {
        crate::crba::crba(self.model(), data, q)
    }

    /// `qdd = M^-1 (tau - C - g)` (`qdd`).
    #[inline(always)]
    fn aba<'a>(
        &self,
        data: &'a mut Data<T, N>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        tau: &SVector<T, N>,
    ) -> &'a SVector<T, N> {
        crate::aba::aba(self.model(), data, q, qd, tau)
    }
}

/// `M(q)` for setup code (the servo loop's joint inertias, the controllers' gain scales):
/// [`Dynamics::compute_all`] at `qd = 0`, whose `M` is [`Dynamics::crba`]'s bit for bit
/// (tested for the built-in robots), so that firmware links no CRBA besides the tick's
/// `compute_all`.
pub fn mass_matrix<'a, T: Real, const N: usize>(
    model: &impl Dynamics<T, N>,
    data: &'a mut Data<T, N>,
    q: &SVector<T, N>,
) -> &'a SMatrix<T, N, N> {
    model.compute_all(data, q, &SVector::zeros());
    &data.M
}

/// The generic algorithms.
impl<T: Real, const N: usize> Dynamics<T, N> for Model<T, N> {
    #[inline(always)]
    fn model(&self) -> &Model<T, N> {
        self
    }

    #[inline(always)]
    fn jacobian_dot(
        &self,
        data: &mut Data<T, N>,
        _q: &SVector<T, N>,
        _qd: &SVector<T, N>,
    ) -> SMatrix<T, 6, N> {
        jacobian_dot::ee_jacobian_dot(self, data)
    }
}
