//! Per-link quantities shared by the parametrisations and the checks: the rotational inertia
//! `I` (about the joint origin), centre-of-mass quantities, and the 4 x 4 pseudo-inertia.
//!
//! In: one link's `theta = [m, m c_x, m c_y, m c_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz, d]`
//! (SPEC eq. 44). Out: 3 x 3 and 4 x 4 matrices in the link frame. The pseudo-inertia is
//! `J = [[Sigma, h], [h^T, m]]` with `Sigma = int x x^T dm = 1/2 tr(I) 1 - I` (Wensing,
//! Kim & Slotine 2017, "Linear matrix inequalities for physically consistent inertial
//! parameter identification", IEEE RA-L): `J > 0` iff the link is physically realisable with
//! the triangle inequalities strict.
use fpu_real::Real;
use nalgebra::{Matrix4, SMatrix};
use rbd_dynamics::params::LinkParams;
use spatial_algebra::{Mat3, Vec3};

/// Why a parameter vector has no free-parameter representation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Inconsistent {
    /// A number is NaN or infinite.
    NonFinite,
    /// Mass not strictly positive.
    NonPositiveMass,
    /// The inertia about the centre of mass is not positive definite.
    ComInertiaNotPositiveDefinite,
    /// The principal moments violate the triangle inequalities (or meet them with equality).
    TriangleInequality,
    /// Negative viscous friction.
    NegativeFriction,
}

/// The symmetric rotational inertia about the joint origin.
pub fn inertia<T: Real>(theta: &LinkParams<T>) -> Mat3<T> {
    let p = theta;
    Mat3::new(p[4], p[5], p[6], p[5], p[7], p[8], p[6], p[8], p[9])
}

/// The six independent entries `[xx, xy, xz, yy, yz, zz]` of a symmetric 3 x 3 matrix.
pub fn sym6<T: Real>(S: &Mat3<T>) -> [T; 6] {
    [S[(0, 0)], S[(0, 1)], S[(0, 2)], S[(1, 1)], S[(1, 2)], S[(2, 2)]]
}

/// `|c|^2 1 - c c^T`: the parallel-axis term per unit mass.
pub fn parallel_axis<T: Real>(c: &Vec3<T>) -> Mat3<T> {
    Mat3::identity() * c.norm_squared() - c * c.transpose()
}

/// `tr(S) 1 - S`: the rotational inertia of a second moment `S = int x x^T dm` (also its
/// inverse map up to the factor: `Sigma = 1/2 tr(I) 1 - I`).
pub fn inertia_of_second_moment<T: Real>(S: &Mat3<T>) -> Mat3<T> {
    Mat3::identity() * S.trace() - S
}

/// Mass, centre of mass and inertia about the centre of mass; `None` unless `m > 0`.
pub fn com_quantities<T: Real>(theta: &LinkParams<T>) -> Option<(T, Vec3<T>, Mat3<T>)> {
    let m = theta[0];
    if m <= T::zero() || !m.finite() {
        return None;
    }
    let c = Vec3::new(theta[1], theta[2], theta[3]) / m;
    Some((m, c, inertia(theta) - parallel_axis(&c) * m))
}

/// The pseudo-inertia `J = [[1/2 tr(I) 1 - I, h], [h^T, m]]`.
pub fn pseudo_inertia<T: Real>(theta: &LinkParams<T>) -> Matrix4<T> {
    let I = inertia(theta);
    let Sigma = Mat3::identity() * (I.trace() * T::c(0.5)) - I;
    let mut J = Matrix4::zeros();
    J.fixed_view_mut::<3, 3>(0, 0).copy_from(&Sigma);
    for k in 0..3 {
        J[(k, 3)] = theta[1 + k];
        J[(3, k)] = theta[1 + k];
    }
    J[(3, 3)] = theta[0];
    J
}

/// A small nalgebra matrix as a plain `f64` array (for [`crate::jacobi`]).
pub fn to_square<T: Real, const K: usize>(M: &SMatrix<T, K, K>) -> [[f64; K]; K] {
    let mut a = [[0.0; K]; K];
    for (i, row) in a.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = M[(i, j)].f64();
        }
    }
    a
}
