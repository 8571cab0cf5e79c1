//! Plücker coordinate transforms in compact form (RBDA sec. 2.8, table 2.5).
//!
//! `X_a_b` maps b-coordinates to a-coordinates: `rot = a_R_b` (columns are b's axes in a) and
//! `trans` = b's origin in a-coordinates. Applying it costs two 3x3 rotations and a cross
//! product; no 6x6 matrix is ever formed outside [`Transform::motion_matrix`].
use crate::{skew, Force, Mat3, Mat6, Motion, Vec3};
use core::ops::Mul;
use fpu_real::Real;

/// A rigid transform `X_a_b` between two frames (rotation + translation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform<T: Real> {
    /// `a_R_b`: rotates b-coordinates into a-coordinates.
    pub rot: Mat3<T>,
    /// Origin of b expressed in a.
    pub trans: Vec3<T>,
}

impl<T: Real> Default for Transform<T> {
    fn default() -> Self {
        Self::identity()
    }
}

impl<T: Real> Transform<T> {
    /// Builds `X_a_b` from `a_R_b` and b's origin in a.
    #[inline]
    pub fn new(rot: Mat3<T>, trans: Vec3<T>) -> Self {
        Self { rot, trans }
    }

    /// The identity.
    #[inline]
    pub fn identity() -> Self {
        Self { rot: Mat3::identity(), trans: Vec3::zeros() }
    }

    /// A pure translation: b's origin at `p` in a, axes parallel.
    #[inline]
    pub fn translation(p: Vec3<T>) -> Self {
        Self { rot: Mat3::identity(), trans: p }
    }

    /// `X_b_a`.
    #[inline]
    pub fn inverse(&self) -> Self {
        let rt = self.rot.transpose();
        Self { trans: -(rt * self.trans), rot: rt }
    }

    /// A point given in b, expressed in a.
    #[inline]
    pub fn point(&self, p_b: &Vec3<T>) -> Vec3<T> {
        self.rot * p_b + self.trans
    }

    /// Motion in b to motion in a: `X_a_b m_b`.
    #[inline]
    pub fn apply_motion(&self, m: &Motion<T>) -> Motion<T> {
        let w = self.rot * m.w;
        Motion { v: self.rot * m.v + self.trans.cross(&w), w }
    }

    /// Motion in a to motion in b: `X_a_b^-1 m_a`.
    #[inline]
    pub fn inv_apply_motion(&self, m: &Motion<T>) -> Motion<T> {
        let rt = self.rot.transpose();
        Motion { w: rt * m.w, v: rt * (m.v - self.trans.cross(&m.w)) }
    }

    /// Force in b to force in a: `X_a_b^* f_b`.
    #[inline]
    pub fn apply_force(&self, f: &Force<T>) -> Force<T> {
        let lin = self.rot * f.f;
        Force { n: self.rot * f.n + self.trans.cross(&lin), f: lin }
    }

    /// Force in a to force in b: `(X_a_b^*)^-1 f_a`.
    #[inline]
    pub fn inv_apply_force(&self, f: &Force<T>) -> Force<T> {
        let rt = self.rot.transpose();
        Force { n: rt * (f.n - self.trans.cross(&f.f)), f: rt * f.f }
    }

    /// The dense 6x6 motion transform, angular-first; for tests and edges only.
    pub fn motion_matrix(&self) -> Mat6<T> {
        let mut x = Mat6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rot);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&(skew(&self.trans) * self.rot));
        x
    }

    /// The dense 6x6 force transform `X^* = X^-T`, angular-first; for tests and edges only.
    pub fn force_matrix(&self) -> Mat6<T> {
        let mut x = Mat6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rot);
        x.fixed_view_mut::<3, 3>(0, 3).copy_from(&(skew(&self.trans) * self.rot));
        x
    }

    /// Whether every entry is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.rot.iter().chain(self.trans.iter()).all(|x| x.finite())
    }
}

/// Composition: `X_a_b * X_b_c = X_a_c`.
impl<T: Real> Mul for Transform<T> {
    type Output = Transform<T>;
    #[inline]
    fn mul(self, o: Transform<T>) -> Transform<T> {
        Transform { rot: self.rot * o.rot, trans: self.rot * o.trans + self.trans }
    }
}

impl<T: Real> Mul for &Transform<T> {
    type Output = Transform<T>;
    #[inline]
    fn mul(self, o: &Transform<T>) -> Transform<T> {
        Transform { rot: self.rot * o.rot, trans: self.rot * o.trans + self.trans }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rotation by 90 degrees about z: x -> y, y -> -x.
    fn rz90() -> Mat3<f64> {
        Mat3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0)
    }

    #[test]
    fn spinning_frame_seen_from_a_translated_frame() {
        // b spins about its own z axis at 1 rad/s; b's origin is at (1,0,0) in a. The body
        // point at a's origin is at -1 x from the spin axis, so it moves with (0,-1,0).
        let X_a_b = Transform::translation(Vec3::new(1.0, 0.0, 0.0));
        let m_b = Motion::new(Vec3::z(), Vec3::zeros());
        assert_eq!(X_a_b.apply_motion(&m_b), Motion::new(Vec3::z(), Vec3::new(0.0, -1.0, 0.0)));
        // Seen from the other side (a's origin at -1 x in b) the point at the origin moves +y.
        let X_b_a = X_a_b.inverse();
        assert_eq!(X_b_a.apply_motion(&m_b), Motion::new(Vec3::z(), Vec3::new(0.0, 1.0, 0.0)));
    }

    #[test]
    fn inverse_apply_of_a_rotated_translated_frame() {
        let X = Transform::new(rz90(), Vec3::new(1.0, 2.0, 3.0));
        // In a: w = z, v(origin of a) = (1,0,0). At b's origin v = v + w x p = (-1,1,0) in a,
        // which is (1,1,0) in b's axes (R^T (-1,1,0)).
        let m_a = Motion::new(Vec3::z(), Vec3::x());
        let m_b = X.inv_apply_motion(&m_a);
        assert_eq!(m_b, Motion::new(Vec3::z(), Vec3::new(1.0, 1.0, 0.0)));
        assert_eq!(X.apply_motion(&m_b), m_a);
        // Inverse: rotation R^T, a's origin in b = -R^T p = (-2, 1, -3).
        let inv = X.inverse();
        assert_eq!(inv.rot, rz90().transpose());
        assert_eq!(inv.trans, Vec3::new(-2.0, 1.0, -3.0));
        assert_eq!(X.point(&Vec3::new(1.0, 0.0, 0.0)), Vec3::new(1.0, 3.0, 3.0));
    }

    #[test]
    fn force_moments_by_hand() {
        // A force (0,1,0) acting at b's origin (1,0,0) has moment (1,0,0) x (0,1,0) = z about
        // a's origin.
        let X = Transform::translation(Vec3::new(1.0, 0.0, 0.0));
        let f_b = Force::new(Vec3::zeros(), Vec3::y());
        let f_a = X.apply_force(&f_b);
        assert_eq!(f_a, Force::new(Vec3::z(), Vec3::y()));
        assert_eq!(X.inv_apply_force(&f_a), f_b);
    }

    #[test]
    #[allow(clippy::op_ref)] // exercises the by-reference impl on purpose
    fn composition_by_hand() {
        // c is 1 along b's x axis; b is a rotated by 90 degrees about z: c's origin is at
        // (0,1,0) in a.
        let X_a_b = Transform::new(rz90(), Vec3::zeros());
        let X_b_c = Transform::translation(Vec3::x());
        let X_a_c = X_a_b * X_b_c;
        assert_eq!(X_a_c.trans, Vec3::new(0.0, 1.0, 0.0));
        assert_eq!(X_a_c.rot, rz90());
        assert_eq!(&X_a_b * &X_b_c, X_a_c);
        assert_eq!(Transform::default(), Transform::<f64>::identity());
    }

    #[test]
    fn matrices_by_hand() {
        let X = Transform::translation(Vec3::new(0.0, 0.0, 2.0));
        let M = X.motion_matrix();
        // Lower-left block p x = [[0,-2,0],[2,0,0],[0,0,0]].
        assert_eq!(M[(3, 1)], -2.0);
        assert_eq!(M[(4, 0)], 2.0);
        assert_eq!(M[(0, 3)], 0.0);
        let F = X.force_matrix();
        assert_eq!(F[(0, 4)], -2.0);
        assert_eq!(F[(1, 3)], 2.0);
        assert_eq!(F, X.inverse().motion_matrix().transpose());
    }
}
