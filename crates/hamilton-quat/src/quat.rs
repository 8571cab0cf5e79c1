//! The quaternion type and its core operations: product, conjugate, norm, vector rotation.
//!
//! `q = [w, x, y, z] = [eta, eps]`, Hamilton product
//! `[a, u] * [b, v] = [a b - u.v, a v + b u + u x v]` (Sola 2017, eq. 13).
//! Vector rotation uses the two-cross-product form `v' = v + w t + eps x t`, `t = 2 eps x v`
//! (Sola 2017, sec. 2.4), 15 multiplications and no matrix.
use crate::Vec3;
use core::ops::{Mul, Neg};
use fpu_real::Real;

/// A Hamilton quaternion `w + x i + y j + z k`, stored scalar first (`[w, x, y, z]`).
///
/// Orientations are unit quaternions; `q` and `-q` denote the same rotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quat<T> {
    /// Scalar part `eta = cos(theta/2)`.
    pub w: T,
    /// `i` component of the vector part `eps = sin(theta/2) u`.
    pub x: T,
    /// `j` component of the vector part.
    pub y: T,
    /// `k` component of the vector part.
    pub z: T,
}

impl<T: Real> Default for Quat<T> {
    fn default() -> Self {
        Self::identity()
    }
}

impl<T: Real> Quat<T> {
    /// Builds from components in `w, x, y, z` order (not normalised).
    #[inline]
    pub fn new(w: T, x: T, y: T, z: T) -> Self {
        Self { w, x, y, z }
    }

    /// The identity rotation `[1, 0, 0, 0]`.
    #[inline]
    pub fn identity() -> Self {
        Self { w: T::one(), x: T::zero(), y: T::zero(), z: T::zero() }
    }

    /// From `[w, x, y, z]` (not normalised).
    #[inline]
    pub fn from_array(a: [T; 4]) -> Self {
        Self { w: a[0], x: a[1], y: a[2], z: a[3] }
    }

    /// As `[w, x, y, z]`.
    #[inline]
    pub fn to_array(&self) -> [T; 4] {
        [self.w, self.x, self.y, self.z]
    }

    /// From the scalar part `eta` and the vector part `eps` (not normalised).
    #[inline]
    pub fn from_parts(eta: T, eps: &Vec3<T>) -> Self {
        Self { w: eta, x: eps.x, y: eps.y, z: eps.z }
    }

    /// The vector part `eps = [x, y, z]`.
    #[inline]
    pub fn vector(&self) -> Vec3<T> {
        Vec3::new(self.x, self.y, self.z)
    }

    /// The conjugate `[w, -x, -y, -z]`: the inverse rotation for a unit quaternion.
    #[inline]
    pub fn conjugate(&self) -> Self {
        Self { w: self.w, x: -self.x, y: -self.y, z: -self.z }
    }

    /// The 4-D dot product; `|dot| = cos(angle/2)` between two unit quaternions.
    #[inline]
    pub fn dot(&self, o: &Self) -> T {
        self.w * o.w + self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// `|q|^2`.
    #[inline]
    pub fn norm_squared(&self) -> T {
        self.dot(self)
    }

    /// `|q|`.
    #[inline]
    pub fn norm(&self) -> T {
        self.norm_squared().root()
    }

    /// `q / |q|`; the identity if `|q|^2` is zero, subnormal-underflowed or not finite
    /// (a corrupted orientation must not propagate NaN into a controller).
    #[inline]
    pub fn normalize(&self) -> Self {
        let n2 = self.norm_squared();
        if n2.finite() && n2 > T::zero() {
            let inv = T::one() / n2.root();
            Self { w: self.w * inv, x: self.x * inv, y: self.y * inv, z: self.z * inv }
        } else {
            Self::identity()
        }
    }

    /// `q` or `-q`, whichever has a non-negative dot product with `reference`
    /// (same rotation, shortest path towards `reference`).
    #[inline]
    pub fn same_hemisphere(&self, reference: &Self) -> Self {
        if self.dot(reference) < T::zero() {
            -*self
        } else {
            *self
        }
    }

    /// Rotates `v` by this unit quaternion: `R(q) v = q (0, v) q^*`.
    ///
    /// Assumes `|q| = 1` (the result is scaled by `|q|^2` otherwise).
    #[inline]
    pub fn rotate(&self, v: &Vec3<T>) -> Vec3<T> {
        let eps = self.vector();
        let t = eps.cross(v) * T::c(2.0);
        v + t * self.w + eps.cross(&t)
    }

    /// Rotates `v` by the inverse rotation: `R(q)^T v`.
    #[inline]
    pub fn inverse_rotate(&self, v: &Vec3<T>) -> Vec3<T> {
        self.conjugate().rotate(v)
    }

    /// Rotation angle in `[0, pi]` between the orientations `self` and `o` (unit inputs).
    pub fn angle_to(&self, o: &Self) -> T {
        let d = self.conjugate() * *o;
        let s = d.vector().norm();
        T::c(2.0) * s.atan2(d.w.abs())
    }

    /// Whether every component is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.w.finite() && self.x.finite() && self.y.finite() && self.z.finite()
    }
}

/// The Hamilton product `self * o`: rotation `o` first, then `self`.
impl<T: Real> Mul for Quat<T> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self {
            w: self.w * o.w - self.x * o.x - self.y * o.y - self.z * o.z,
            x: self.w * o.x + self.x * o.w + self.y * o.z - self.z * o.y,
            y: self.w * o.y - self.x * o.z + self.y * o.w + self.z * o.x,
            z: self.w * o.z + self.x * o.y - self.y * o.x + self.z * o.w,
        }
    }
}

impl<T: Real> Neg for Quat<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self { w: -self.w, x: -self.x, y: -self.y, z: -self.z }
    }
}

impl<T: Real> From<[T; 4]> for Quat<T> {
    /// From `[w, x, y, z]`.
    #[inline]
    fn from(a: [T; 4]) -> Self {
        Self::from_array(a)
    }
}

impl<T: Real> From<Quat<T>> for [T; 4] {
    /// To `[w, x, y, z]`.
    #[inline]
    fn from(q: Quat<T>) -> Self {
        q.to_array()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_products_follow_hamilton() {
        let i = Quat::new(0.0, 1.0, 0.0, 0.0);
        let j = Quat::new(0.0, 0.0, 1.0, 0.0);
        let k = Quat::new(0.0, 0.0, 0.0, 1.0);
        let minus_one = Quat::new(-1.0, 0.0, 0.0, 0.0);
        assert_eq!(i * j, k);
        assert_eq!(j * k, i);
        assert_eq!(k * i, j);
        assert_eq!(j * i, -k);
        assert_eq!(i * i, minus_one);
        assert_eq!(i * j * k, minus_one);
    }

    #[test]
    fn quarter_turn_about_z_takes_x_to_y() {
        let h = core::f64::consts::FRAC_1_SQRT_2;
        let q = Quat::new(h, 0.0, 0.0, h);
        let v = q.rotate(&Vec3::new(1.0, 0.0, 0.0));
        assert!((v - Vec3::new(0.0, 1.0, 0.0)).norm() < 1e-15);
        let u = q.inverse_rotate(&Vec3::new(0.0, 1.0, 0.0));
        assert!((u - Vec3::new(1.0, 0.0, 0.0)).norm() < 1e-15);
        let q32 = Quat::new(h as f32, 0.0, 0.0, h as f32);
        let v32 = q32.rotate(&Vec3::new(1.0, 0.0, 0.0));
        assert!((v32 - Vec3::new(0.0, 1.0, 0.0)).norm() < 1e-6);
    }

    #[test]
    fn normalize_scales_and_falls_back() {
        let q = Quat::new(0.0, 3.0, 0.0, 4.0).normalize();
        assert!((q.x - 0.6_f64).abs() < 1e-15 && (q.z - 0.8).abs() < 1e-15);
        assert!(q.w == 0.0 && q.y == 0.0);
        assert_eq!(Quat::<f64>::new(0.0, 0.0, 0.0, 0.0).normalize(), Quat::identity());
        assert_eq!(Quat::new(f64::NAN, 0.0, 0.0, 1.0).normalize(), Quat::identity());
        assert_eq!(Quat::new(f32::INFINITY, 0.0, 0.0, 1.0).normalize(), Quat::identity());
    }

    #[test]
    fn array_order_is_wxyz() {
        let q = Quat::from_array([1.0, 2.0, 3.0, 4.0]);
        assert_eq!((q.w, q.x, q.y, q.z), (1.0, 2.0, 3.0, 4.0));
        let a: [f64; 4] = q.into();
        assert_eq!(a, [1.0, 2.0, 3.0, 4.0]);
        assert_eq!(Quat::from_parts(1.0, &Vec3::new(2.0, 3.0, 4.0)), q);
        assert_eq!(q.conjugate().to_array(), [1.0, -2.0, -3.0, -4.0]);
        assert_eq!(q.norm_squared(), 30.0);
    }

    #[test]
    fn hemisphere_and_angle() {
        let h = core::f64::consts::FRAC_1_SQRT_2;
        let q = Quat::new(h, 0.0, 0.0, h);
        assert_eq!((-q).same_hemisphere(&Quat::identity()), q);
        assert!((Quat::identity().angle_to(&q) - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((Quat::identity().angle_to(&-q) - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }
}
