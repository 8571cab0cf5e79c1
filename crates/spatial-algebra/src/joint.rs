//! The vocabulary of a one-DOF joint: its kind and its axis (RBDA sec. 4.4, table 4.1).
//!
//! Revolute joints rotate about, prismatic joints translate along, a unit axis given in the
//! child frame. The axis is classified once ([`Axis::classify`]) so that the coordinate-axis
//! cases, by far the most common in URDFs, cost a sine and a cosine and no matrix products.
//! The joint model built on these (`X_parent_child(q)`, the motion subspace `S` and its
//! products) is `rbd-dynamics`' joint module, the one the recursions and the URDF loader use.
use crate::{Mat3, Vec3};
use fpu_real::Real;

/// A joint axis, with the coordinate axes singled out for speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Axis<T: Real> {
    /// `+x`.
    X,
    /// `+y`.
    Y,
    /// `+z`.
    Z,
    /// Any other unit vector.
    General(Vec3<T>),
}

/// The kind of a one-degree-of-freedom joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    /// Rotation about the axis; `q` in radians.
    Revolute,
    /// Translation along the axis; `q` in metres.
    Prismatic,
}

impl<T: Real> Axis<T> {
    /// Classifies a unit vector; exact coordinate axes become `X`, `Y` or `Z`.
    pub fn classify(a: Vec3<T>) -> Self {
        let (o, z) = (T::one(), T::zero());
        if a == Vec3::new(o, z, z) {
            Axis::X
        } else if a == Vec3::new(z, o, z) {
            Axis::Y
        } else if a == Vec3::new(z, z, o) {
            Axis::Z
        } else {
            Axis::General(a)
        }
    }

    /// The unit vector.
    #[inline]
    pub fn vector(&self) -> Vec3<T> {
        let (o, z) = (T::one(), T::zero());
        match self {
            Axis::X => Vec3::new(o, z, z),
            Axis::Y => Vec3::new(z, o, z),
            Axis::Z => Vec3::new(z, z, o),
            Axis::General(a) => *a,
        }
    }

    /// Rotation by angle `q` about this axis (Rodrigues' formula for a general axis).
    #[inline]
    pub fn rotation(&self, q: T) -> Mat3<T> {
        let (s, c) = q.sincos();
        let (o, z) = (T::one(), T::zero());
        match self {
            Axis::X => Mat3::new(o, z, z, z, c, -s, z, s, c),
            Axis::Y => Mat3::new(c, z, s, z, o, z, -s, z, c),
            Axis::Z => Mat3::new(c, -s, z, s, c, z, z, z, o),
            Axis::General(a) => {
                let k = crate::skew(a);
                Mat3::identity() + k * s + k * k * (o - c)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::FRAC_PI_2;

    fn close(a: &Mat3<f64>, b: &Mat3<f64>) -> bool {
        (a - b).norm() < 1e-15
    }

    #[test]
    fn quarter_turns_about_coordinate_axes() {
        let R = Axis::<f64>::Z.rotation(FRAC_PI_2);
        assert!((R * Vec3::x() - Vec3::y()).norm() < 1e-15);
        let R = Axis::<f64>::X.rotation(FRAC_PI_2);
        assert!((R * Vec3::y() - Vec3::z()).norm() < 1e-15);
        let R = Axis::<f64>::Y.rotation(FRAC_PI_2);
        assert!((R * Vec3::z() - Vec3::x()).norm() < 1e-15);
    }

    #[test]
    fn coordinate_axes_match_rodrigues() {
        for (fast, v) in [(Axis::X, Vec3::x()), (Axis::Y, Vec3::y()), (Axis::Z, Vec3::z())] {
            for q in [-2.0, -0.3, 0.0, 0.7, 3.0] {
                assert!(close(&fast.rotation(q), &Axis::General(v).rotation(q)));
            }
            assert_eq!(Axis::classify(v), fast);
            assert_eq!(fast.vector(), v);
        }
        let g = Vec3::new(0.6, 0.0, 0.8);
        assert_eq!(Axis::classify(g), Axis::General(g));
        // Rodrigues about k = (0.6, 0, 0.8) by pi/2: x -> k x x + k (k . x) = (0.36, 0.8, 0.48).
        let R = Axis::General(g).rotation(FRAC_PI_2);
        assert!((R * Vec3::x() - Vec3::new(0.36, 0.8, 0.48)).norm() < 1e-15);
    }
}
