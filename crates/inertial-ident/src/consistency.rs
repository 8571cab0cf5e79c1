//! Physical-consistency checks of identified parameters: per link, and of the joint-space
//! inertia matrix `M(q)` over postures.
//!
//! Per link (in: `theta`, SPEC eq. 44; out: [`LinkConsistency`]): mass, the smallest
//! eigenvalue of the inertia about the centre of mass, the triangle-inequality margin
//! `min_k (lambda_i + lambda_j - lambda_k) / 2` of its principal moments (the smallest
//! eigenvalue of `Sigma_com = 1/2 tr(I_com) 1 - I_com`), the smallest eigenvalue of the 4 x 4
//! pseudo-inertia (positive iff all of the above hold strictly; Wensing, Kim & Slotine 2017)
//! and the friction. Eigenvalues by [`crate::jacobi`].
//!
//! Chain (in: a model and postures `q`; out: [`MassMatrixCheck`]): `M(q)` by CRBA
//! (RBDA sec. 6.2), its Cholesky factorisation (the test the controllers apply) and its
//! smallest eigenvalue; the minimum over all postures and where it occurred. A model with
//! consistent links has `M(q) > 0` everywhere; an OLS model need not.
use crate::jacobi::eigenvalues;
use crate::link::{com_quantities, pseudo_inertia, to_square};
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::params::LinkParams;
use rbd_dynamics::{crba::crba, Cholesky, Data, Model};
use spatial_algebra::Mat3;

/// Consistency figures of one link (`-inf` for the centre-of-mass quantities when `m <= 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkConsistency {
    /// Mass.
    pub mass: f64,
    /// Smallest eigenvalue of the inertia about the centre of mass.
    pub com_inertia_min: f64,
    /// Largest eigenvalue of the inertia about the centre of mass (scale for tolerances).
    pub com_inertia_max: f64,
    /// Triangle-inequality margin: `min (lambda_i + lambda_j - lambda_k) / 2`.
    pub triangle_margin: f64,
    /// Smallest eigenvalue of the pseudo-inertia.
    pub pseudo_inertia_min: f64,
    /// Viscous friction.
    pub friction: f64,
}

impl LinkConsistency {
    /// `m > 0`, `I_com > 0`, `d >= 0`: what the virtual parameters guarantee (up to the
    /// measure-zero boundary).
    pub fn positive(&self) -> bool {
        self.mass > 0.0 && self.com_inertia_min > 0.0 && self.friction >= 0.0
    }

    /// `m > 0`, `I_com >= 0` up to `rel_tol` times its largest eigenvalue, `d >= 0`: what the
    /// virtual parameters guarantee everywhere (their optimum on noisy data often has a
    /// singular `I_com`, at the boundary of the set they can represent).
    pub fn semidefinite(&self, rel_tol: f64) -> bool {
        let psd = self.com_inertia_min >= -rel_tol * self.com_inertia_max.abs();
        self.mass > 0.0 && psd && self.friction >= 0.0
    }

    /// [`Self::positive`] and the triangle inequalities, up to `rel_tol` times the largest
    /// principal moment (a thin rod meets them with equality, so rounding must be allowed).
    pub fn consistent(&self, rel_tol: f64) -> bool {
        self.positive() && self.triangle_margin >= -rel_tol * self.com_inertia_max
    }
}

/// The figures of one link.
pub fn check_link<T: Real>(theta: &LinkParams<T>) -> LinkConsistency {
    let theta = theta.map(|x| x.f64());
    let J = eigenvalues(&to_square(&pseudo_inertia(&theta)));
    let (com_inertia_min, com_inertia_max, triangle_margin) = match com_quantities(&theta) {
        Some((_, _, Ic)) => {
            let e = eigenvalues(&to_square(&Ic));
            let Sigma = Mat3::identity() * (0.5 * Ic.trace()) - Ic;
            (e.min(), e.max(), eigenvalues(&to_square(&Sigma)).min())
        }
        None => (f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY),
    };
    LinkConsistency {
        mass: theta[0],
        com_inertia_min,
        com_inertia_max,
        triangle_margin,
        pseudo_inertia_min: J.min(),
        friction: theta[10],
    }
}

/// `M(q)` over a set of postures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassMatrixCheck {
    /// Postures tested.
    pub postures: usize,
    /// Smallest eigenvalue of `M(q)` over them (`+inf` if none, `NaN` if one was non-finite).
    pub min_eigenvalue: f64,
    /// Index of the posture where it occurred.
    pub argmin: usize,
    /// Postures where the Cholesky factorisation of `M(q)` failed.
    pub not_positive_definite: usize,
}

/// Checks `M(q)` at every posture of `postures` (an iterator, so that e.g. 10,000 random
/// postures need no storage); `data` is the algorithms' workspace.
pub fn check_mass_matrix<T: Real, const N: usize, I>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    postures: I,
) -> MassMatrixCheck
where
    I: IntoIterator<Item = SVector<T, N>>,
{
    let mut out = MassMatrixCheck {
        postures: 0,
        min_eigenvalue: f64::INFINITY,
        argmin: 0,
        not_positive_definite: 0,
    };
    for (k, q) in postures.into_iter().enumerate() {
        let M = *crba(model, data, &q);
        if Cholesky::factor(&M).is_err() {
            out.not_positive_definite += 1;
        }
        let e = eigenvalues(&to_square(&M)).min();
        // A NaN is recorded and then sticks.
        let worse = e.is_nan() || e < out.min_eigenvalue;
        if worse && !out.min_eigenvalue.is_nan() {
            out.min_eigenvalue = e;
            out.argmin = k;
        }
        out.postures += 1;
    }
    out
}
