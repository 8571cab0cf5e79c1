//! [`OnePass`]: a [`Dynamics`] whose gravity comes from its `compute_all`, so that firmware
//! carries one generated pass for the tick and the safe torque.
//!
//! A control tick needs `compute_all` (poses, `J`, `Jdot qd`, `C + g`, `M`) every period;
//! the safe torque needs `g(q)` only on a fault. Through `OnePass`, `gravity` is the `nle`
//! of `compute_all` at `qd = 0`. For the generated code of the built-in robots that is the
//! generated gravity pass bit for bit (`tests/at_rest.rs`, `f32` and `f64`: a zero velocity
//! only adds exact zeros), so nothing changes but the flash (one generated pass fewer) and
//! the time of that call (a `compute_all`). Everything else is
//! the wrapped `D`'s; the setup's `M` comes from `compute_all` for every model already
//! ([`crate::mass_matrix`]). Not for the generic [`crate::Model`]: its
//! `compute_all` sums in another order than its RNEA, so its `nle` at rest differs from
//! `gravity` in the last bits.
use crate::{Data, Dynamics, Model};
use fpu_real::Real;
use nalgebra::{SMatrix, SVector, Vector6};

/// `D` with `gravity` taken from `D::compute_all` at `qd = 0` (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnePass<D>(pub D);

impl<T: Real, const N: usize, D: From<Model<T, N>>> From<Model<T, N>> for OnePass<D> {
    fn from(model: Model<T, N>) -> Self {
        Self(D::from(model))
    }
}

impl<T: Real, const N: usize, D: Dynamics<T, N>> Dynamics<T, N> for OnePass<D> {
    fn model(&self) -> &Model<T, N> {
        self.0.model()
    }

    #[inline(always)]
    fn compute_all(&self, data: &mut Data<T, N>, q: &SVector<T, N>, qd: &SVector<T, N>) {
        self.0.compute_all(data, q, qd);
    }

    #[inline(always)]
    fn forward_kinematics(&self, data: &mut Data<T, N>, q: &SVector<T, N>) {
        self.0.forward_kinematics(data, q);
    }

    #[inline(always)]
    fn jacobian<'a>(&self, data: &'a mut Data<T, N>, q: &SVector<T, N>) -> &'a SMatrix<T, 6, N> {
        self.0.jacobian(data, q)
    }

    #[inline(always)]
    fn jacobian_bias<'a>(
        &self,
        data: &'a mut Data<T, N>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
    ) -> &'a Vector6<T> {
        self.0.jacobian_bias(data, q, qd)
    }

    #[inline(always)]
    fn rnea<'a>(
        &self,
        data: &'a mut Data<T, N>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        qdd: &SVector<T, N>,
    ) -> &'a SVector<T, N> {
        self.0.rnea(data, q, qd, qdd)
    }

    #[inline(always)]
    fn jacobian_dot(
        &self,
        data: &mut Data<T, N>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
    ) -> SMatrix<T, 6, N> {
        self.0.jacobian_dot(data, q, qd)
    }

    #[inline(always)]
    fn nle<'a>(
        &self,
        data: &'a mut Data<T, N>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
    ) -> &'a SVector<T, N> {
        self.0.nle(data, q, qd)
    }

    /// `nle` of `compute_all(q, 0)`, copied to `grav`.
    fn gravity<'a>(&self, data: &'a mut Data<T, N>, q: &SVector<T, N>) -> &'a SVector<T, N> {
        self.0.compute_all(data, q, &SVector::zeros());
        data.grav = data.nle;
        &data.grav
    }

    #[inline(always)]
    fn crba<'a>(&self, data: &'a mut Data<T, N>, q: &SVector<T, N>) -> &'a SMatrix<T, N, N> {
        self.0.crba(data, q)
    }

    #[inline(always)]
    fn aba<'a>(
        &self,
        data: &'a mut Data<T, N>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        tau: &SVector<T, N>,
    ) -> &'a SVector<T, N> {
        self.0.aba(data, q, qd, tau)
    }
}
