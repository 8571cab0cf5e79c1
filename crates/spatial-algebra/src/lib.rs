#![doc = include_str!("../README.md")]
//!
//! # Conventions
//!
//! Reference: R. Featherstone, *Rigid Body Dynamics Algorithms* (RBDA), Springer, 2008, ch. 2.
//!
//! Pinned by the tests of this crate:
//! - A spatial vector is two named 3-vectors, never a bare 6-array: [`Motion`] `{ w, v }`
//!   (angular velocity, linear velocity of the body point at the frame origin) and [`Force`]
//!   `{ n, f }` (moment about the origin, force). Where a 6-array is needed the order is
//!   **angular first** (`[w; v]`, RBDA); the loaders and Jacobian views that talk to
//!   Pinocchio-style data (linear first) convert with [`Motion::from_lin_ang`] /
//!   [`Motion::lin_ang`].
//! - A [`Transform`] named `X_a_b` maps b-coordinates to a-coordinates. It is stored as the
//!   rotation `rot = a_R_b` and the translation `trans` = position of b's origin in a, never
//!   as a dense 6x6 matrix (RBDA sec. 2.8, "compact representation").
//! - A spatial [`Inertia`] is stored as mass, first moment `h = m c` and rotational inertia
//!   about the frame origin (not the centre of mass).
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]
#![allow(non_snake_case)]

mod force;
mod inertia;
mod joint;
mod motion;
mod transform;

pub use force::Force;
pub use inertia::Inertia;
pub use joint::{Axis, JointType};
pub use motion::Motion;
pub use transform::Transform;

/// 3-vector of the workspace scalar.
pub type Vec3<T> = nalgebra::Vector3<T>;
/// 3x3 matrix of the workspace scalar.
pub type Mat3<T> = nalgebra::Matrix3<T>;
/// Dense 6x6 matrix, angular-first blocks; for tests and edges, never in hot code.
pub type Mat6<T> = nalgebra::Matrix6<T>;

/// The skew-symmetric matrix `a×` with `a× b = a × b`.
#[inline]
pub fn skew<T: fpu_real::Real>(a: &Vec3<T>) -> Mat3<T> {
    let z = T::zero();
    Mat3::new(z, -a.z, a.y, a.z, z, -a.x, -a.y, a.x, z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn skew_by_hand() {
        let a = Vec3::new(1.0, 2.0, 3.0);
        let expected = Mat3::new(0.0, -3.0, 2.0, 3.0, 0.0, -1.0, -2.0, 1.0, 0.0);
        assert_eq!(skew(&a), expected);
        let b = Vec3::new(-4.0, 0.5, 2.0);
        assert_eq!(skew(&a) * b, a.cross(&b));
        assert_eq!(skew(&a).transpose(), -skew(&a));
    }
}
