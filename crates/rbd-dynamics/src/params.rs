//! The 11 parameters of a link (SPEC section 5, eq. 44) and their conversion to and from
//! spatial inertias.
//!
//! Order, pinned by tests: `theta = [m, m c_x, m c_y, m c_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz, d]`
//! with the rotational inertia `I` about the joint (link-frame) origin, `I_xy` etc. the matrix
//! entries (minus the products of inertia), and `d` the viscous friction coefficient.
use fpu_real::Real;
use spatial_algebra::{Inertia, Mat3, Vec3};

/// Number of parameters per link.
pub const PARAMS_PER_LINK: usize = 11;

/// One link's parameter vector.
pub type LinkParams<T> = [T; PARAMS_PER_LINK];

/// `theta` of a link from its spatial inertia (about the joint origin) and viscous friction.
pub fn params_from_inertia<T: Real>(I: &Inertia<T>, d: T) -> LinkParams<T> {
    let J = &I.I;
    [I.m, I.h.x, I.h.y, I.h.z, J[(0, 0)], J[(0, 1)], J[(0, 2)], J[(1, 1)], J[(1, 2)], J[(2, 2)], d]
}

/// The spatial inertia and viscous friction of a parameter vector (no consistency check:
/// see the identification crate for that).
pub fn inertia_from_params<T: Real>(p: &LinkParams<T>) -> (Inertia<T>, T) {
    let I = Mat3::new(p[4], p[5], p[6], p[5], p[7], p[8], p[6], p[8], p[9]);
    (Inertia { m: p[0], h: Vec3::new(p[1], p[2], p[3]), I }, p[10])
}
