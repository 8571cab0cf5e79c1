//! Spatial force vectors (RBDA sec. 2.3): `{ n, f }`, moment then force.
use crate::Vec3;
use core::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};
use fpu_real::Real;

/// A spatial force: moment `n` about the frame origin and force `f`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Force<T: Real> {
    /// Moment about the origin.
    pub n: Vec3<T>,
    /// Linear force.
    pub f: Vec3<T>,
}

impl<T: Real> Force<T> {
    /// Builds from moment and force.
    #[inline]
    pub fn new(n: Vec3<T>, f: Vec3<T>) -> Self {
        Self { n, f }
    }

    /// The zero force.
    #[inline]
    pub fn zero() -> Self {
        Self { n: Vec3::zeros(), f: Vec3::zeros() }
    }

    /// From a linear-first 6-array `[f; n]` (Pinocchio's order).
    #[inline]
    pub fn from_lin_ang(x: &[T; 6]) -> Self {
        Self { f: Vec3::new(x[0], x[1], x[2]), n: Vec3::new(x[3], x[4], x[5]) }
    }

    /// As an angular-first 6-array `[n; f]` (RBDA's order).
    #[inline]
    pub fn ang_lin(&self) -> [T; 6] {
        [self.n.x, self.n.y, self.n.z, self.f.x, self.f.y, self.f.z]
    }

    /// Whether every component is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.n.iter().chain(self.f.iter()).all(|x| x.finite())
    }
}

impl<T: Real> Add for Force<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self { n: self.n + o.n, f: self.f + o.f }
    }
}

impl<T: Real> Sub for Force<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self { n: self.n - o.n, f: self.f - o.f }
    }
}

impl<T: Real> AddAssign for Force<T> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        self.n += o.n;
        self.f += o.f;
    }
}

impl<T: Real> SubAssign for Force<T> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        self.n -= o.n;
        self.f -= o.f;
    }
}

impl<T: Real> Neg for Force<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self { n: -self.n, f: -self.f }
    }
}

impl<T: Real> Mul<T> for Force<T> {
    type Output = Self;
    #[inline]
    fn mul(self, s: T) -> Self {
        Self { n: self.n * s, f: self.f * s }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn array_orders_and_arithmetic() {
        let f = Force::from_lin_ang(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(f.f, Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(f.n, Vec3::new(4.0, 5.0, 6.0));
        assert_eq!(f.ang_lin(), [4.0, 5.0, 6.0, 1.0, 2.0, 3.0]);
        let mut g = f;
        g += f;
        assert_eq!(g, f * 2.0);
        g -= f;
        assert_eq!(g, f);
        assert_eq!(f - f, Force::zero());
        assert_eq!(-f + f, Force::zero());
        assert!(f.is_finite() && !Force::new(Vec3::zeros(), Vec3::y() * f64::INFINITY).is_finite());
    }
}
