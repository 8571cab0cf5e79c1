//! Spatial motion vectors (RBDA sec. 2.2): `{ w, v }`, angular then linear.
//!
//! Also the motion cross products `crm(m) x` and `crf(m) f` (RBDA sec. 2.9, eqs. 2.31-2.33).
use crate::{Force, Mat6, Vec3};
use core::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};
use fpu_real::Real;

/// A spatial motion vector: angular velocity `w` and the linear velocity `v` of the body-fixed
/// point at the frame origin.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Motion<T: Real> {
    /// Angular part.
    pub w: Vec3<T>,
    /// Linear part (velocity of the point at the origin).
    pub v: Vec3<T>,
}

impl<T: Real> Motion<T> {
    /// Builds from angular and linear parts.
    #[inline]
    pub fn new(w: Vec3<T>, v: Vec3<T>) -> Self {
        Self { w, v }
    }

    /// The zero motion.
    #[inline]
    pub fn zero() -> Self {
        Self { w: Vec3::zeros(), v: Vec3::zeros() }
    }

    /// From a linear-first 6-array `[v; w]` (Pinocchio's order).
    #[inline]
    pub fn from_lin_ang(x: &[T; 6]) -> Self {
        Self { v: Vec3::new(x[0], x[1], x[2]), w: Vec3::new(x[3], x[4], x[5]) }
    }

    /// As a linear-first 6-array `[v; w]` (Pinocchio's order).
    #[inline]
    pub fn lin_ang(&self) -> [T; 6] {
        [self.v.x, self.v.y, self.v.z, self.w.x, self.w.y, self.w.z]
    }

    /// As an angular-first 6-array `[w; v]` (RBDA's order).
    #[inline]
    pub fn ang_lin(&self) -> [T; 6] {
        [self.w.x, self.w.y, self.w.z, self.v.x, self.v.y, self.v.z]
    }

    /// The power `f · m` (scalar product of a force with this motion).
    #[inline]
    pub fn dot(&self, f: &Force<T>) -> T {
        self.w.dot(&f.n) + self.v.dot(&f.f)
    }

    /// `crm(self) m = self ×m m` (RBDA eq. 2.31).
    #[inline]
    pub fn cross_motion(&self, m: &Motion<T>) -> Motion<T> {
        Motion { w: self.w.cross(&m.w), v: self.w.cross(&m.v) + self.v.cross(&m.w) }
    }

    /// `crf(self) f = self ×* f` (RBDA eq. 2.32).
    #[inline]
    pub fn cross_force(&self, f: &Force<T>) -> Force<T> {
        Force { n: self.w.cross(&f.n) + self.v.cross(&f.f), f: self.w.cross(&f.f) }
    }

    /// The 6x6 matrix `crm(self)`, angular-first; for tests and edges.
    pub fn crm(&self) -> Mat6<T> {
        let mut x = Mat6::zeros();
        let w = crate::skew(&self.w);
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&crate::skew(&self.v));
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        x
    }

    /// The 6x6 matrix `crf(self) = -crm(self)^T`, angular-first; for tests and edges.
    pub fn crf(&self) -> Mat6<T> {
        -self.crm().transpose()
    }

    /// Whether every component is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.w.iter().chain(self.v.iter()).all(|x| x.finite())
    }
}

impl<T: Real> Add for Motion<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self { w: self.w + o.w, v: self.v + o.v }
    }
}

impl<T: Real> Sub for Motion<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self { w: self.w - o.w, v: self.v - o.v }
    }
}

impl<T: Real> AddAssign for Motion<T> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        self.w += o.w;
        self.v += o.v;
    }
}

impl<T: Real> SubAssign for Motion<T> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        self.w -= o.w;
        self.v -= o.v;
    }
}

impl<T: Real> Neg for Motion<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self { w: -self.w, v: -self.v }
    }
}

impl<T: Real> Mul<T> for Motion<T> {
    type Output = Self;
    #[inline]
    fn mul(self, s: T) -> Self {
        Self { w: self.w * s, v: self.v * s }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn array_orders() {
        let m = Motion::from_lin_ang(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(m.v, Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(m.w, Vec3::new(4.0, 5.0, 6.0));
        assert_eq!(m.lin_ang(), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(m.ang_lin(), [4.0, 5.0, 6.0, 1.0, 2.0, 3.0]);
    }

    #[test]
    fn cross_products_by_hand() {
        // A frame spinning about z at 1 rad/s sees a fixed linear velocity (1,0,0) turn
        // towards +y: crm(m1) m2 = (0, w x v) = (0, (0,1,0)).
        let m1 = Motion::new(Vec3::z(), Vec3::zeros());
        let m2 = Motion::new(Vec3::zeros(), Vec3::x());
        assert_eq!(m1.cross_motion(&m2), Motion::new(Vec3::zeros(), Vec3::y()));
        // The linear part of the spinning motion also feeds the moment: crf([0; v]) [0; f]
        // = [v x f; 0].
        let f = Force::new(Vec3::zeros(), Vec3::x());
        assert_eq!(m1.cross_force(&f), Force::new(Vec3::zeros(), Vec3::y()));
        let m3 = Motion::new(Vec3::zeros(), Vec3::y());
        assert_eq!(m3.cross_force(&f), Force::new(-Vec3::z(), Vec3::zeros()));
        assert_eq!(m1.dot(&Force::new(Vec3::new(0.0, 0.0, 2.0), Vec3::x())), 2.0);
    }

    #[test]
    fn arithmetic() {
        let a = Motion::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(4.0, 5.0, 6.0));
        let b = Motion::new(Vec3::new(0.5, 0.5, 0.5), Vec3::new(-1.0, 0.0, 1.0));
        let mut c = a;
        c += b;
        assert_eq!(c, a + b);
        c -= b;
        assert_eq!(c, a);
        assert_eq!(a - a, Motion::zero());
        assert_eq!(-a + a * 2.0, a);
        assert!(a.is_finite() && !Motion::new(Vec3::x() * f64::NAN, Vec3::zeros()).is_finite());
    }
}
