//! Spatial inertia of a rigid body (RBDA sec. 2.13, 2.16).
//!
//! Stored about the frame origin as mass `m`, first moment `h = m c` and rotational inertia
//! `I` (about the origin, not the centre of mass). Angular-first 6x6 form:
//! `[[I, h×], [h×^T, m 1]]`.
use crate::{skew, Force, Mat3, Mat6, Motion, Transform, Vec3};
use core::ops::{Add, AddAssign};
use fpu_real::Real;

/// A rigid body's spatial inertia about its frame origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia<T: Real> {
    /// Mass.
    pub m: T,
    /// First moment of mass `m c` (c = centre of mass in this frame).
    pub h: Vec3<T>,
    /// Rotational inertia about the frame origin, this frame's axes (symmetric).
    pub I: Mat3<T>,
}

impl<T: Real> Default for Inertia<T> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<T: Real> Inertia<T> {
    /// The zero inertia (a massless body).
    #[inline]
    pub fn zero() -> Self {
        Self { m: T::zero(), h: Vec3::zeros(), I: Mat3::zeros() }
    }

    /// From mass, centre of mass `c` and inertia `I_c` about the centre of mass
    /// (parallel-axis theorem, RBDA eq. 2.63).
    pub fn from_com(m: T, c: Vec3<T>, I_c: Mat3<T>) -> Self {
        let cx = skew(&c);
        Self { m, h: c * m, I: I_c - cx * cx * m }
    }

    /// The centre of mass, or `None` for a massless body.
    pub fn com(&self) -> Option<Vec3<T>> {
        if self.m > T::zero() {
            Some(self.h / self.m)
        } else {
            None
        }
    }

    /// Rotational inertia about the centre of mass (zero for a massless body).
    pub fn inertia_about_com(&self) -> Mat3<T> {
        match self.com() {
            Some(c) => {
                let cx = skew(&c);
                self.I + cx * cx * self.m
            }
            None => self.I,
        }
    }

    /// The momentum `I m` of a body moving with `v` (RBDA eq. 2.64).
    #[inline]
    pub fn mul_motion(&self, v: &Motion<T>) -> Force<T> {
        Force { n: self.I * v.w + self.h.cross(&v.v), f: v.v * self.m - self.h.cross(&v.w) }
    }

    /// Kinetic energy `1/2 v · I v`.
    #[inline]
    pub fn kinetic_energy(&self, v: &Motion<T>) -> T {
        v.dot(&self.mul_motion(v)) * T::c(0.5)
    }

    /// `X_a_b^* I_b X_b_a`: an inertia given in b, expressed in a (RBDA eq. 2.66).
    ///
    /// With `h_r = R h` and `k = h_r + m p / 2`, the shift terms
    /// `-(h_r x)(p x) - (p x)(h_r x) - m (p x)^2` collapse to `2 (p . k) 1 - (p k^T + k p^T)`
    /// (from `(a x)(b x) = b a^T - (a . b) 1`): a symmetric rank-2 update instead of three
    /// skew-matrix products. Of `R I R^T` only five entries are formed; the sixth follows
    /// from the invariant trace.
    #[inline]
    pub fn transformed(&self, X_a_b: &Transform<T>) -> Inertia<T> {
        let (R, p) = (&X_a_b.rot, &X_a_b.trans);
        let h_r = R * self.h;
        let k = h_r + p * (self.m * T::c(0.5));
        let d = p.dot(&k) * T::c(2.0);
        let row = |r: usize| Vec3::new(R[(r, 0)], R[(r, 1)], R[(r, 2)]);
        let (r0, r1, r2) = (row(0), row(1), row(2));
        let (Ir0, Ir1) = (self.I * r0, self.I * r1);
        let (xx, xy, xz) = (r0.dot(&Ir0), r1.dot(&Ir0), r2.dot(&Ir0));
        let (yy, yz) = (r1.dot(&Ir1), r2.dot(&Ir1));
        let zz = self.I.trace() - xx - yy;
        let two = T::c(2.0);
        let xy = xy - (p.x * k.y + k.x * p.y);
        let xz = xz - (p.x * k.z + k.x * p.z);
        let yz = yz - (p.y * k.z + k.y * p.z);
        let (xx, yy, zz) =
            (xx + d - two * p.x * k.x, yy + d - two * p.y * k.y, zz + d - two * p.z * k.z);
        let I = Mat3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
        Inertia { m: self.m, h: h_r + p * self.m, I }
    }

    /// `X_a_b^T I_a X_a_b`: an inertia given in a, expressed in b.
    pub fn inv_transformed(&self, X_a_b: &Transform<T>) -> Inertia<T> {
        self.transformed(&X_a_b.inverse())
    }

    /// The dense 6x6 matrix, angular-first; for tests and edges only.
    pub fn matrix(&self) -> Mat6<T> {
        let mut x = Mat6::zeros();
        let hx = skew(&self.h);
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.I);
        x.fixed_view_mut::<3, 3>(0, 3).copy_from(&hx);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx.transpose());
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&(Mat3::identity() * self.m));
        x
    }

    /// Whether every entry is finite.
    pub fn is_finite(&self) -> bool {
        self.m.finite() && self.h.iter().chain(self.I.iter()).all(|x| x.finite())
    }
}

impl<T: Real> Add for Inertia<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self { m: self.m + o.m, h: self.h + o.h, I: self.I + o.I }
    }
}

impl<T: Real> AddAssign for Inertia<T> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        self.m += o.m;
        self.h += o.h;
        self.I += o.I;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_mass_above_the_origin() {
        // m = 2 at (0,0,1): h = (0,0,2), I = m (|c|^2 1 - c c^T) = diag(2, 2, 0).
        let I = Inertia::from_com(2.0, Vec3::new(0.0, 0.0, 1.0), Mat3::zeros());
        assert_eq!(I.h, Vec3::new(0.0, 0.0, 2.0));
        assert_eq!(I.I, Mat3::from_diagonal(&Vec3::new(2.0, 2.0, 0.0)));
        assert_eq!(I.com(), Some(Vec3::new(0.0, 0.0, 1.0)));
        assert_eq!(I.inertia_about_com(), Mat3::zeros());
        // Spinning about x through the origin: the mass moves with w x c = (0,-1,0), so its
        // momentum is (0,-2,0), its angular momentum (2,0,0) and its kinetic energy 1.
        let v = Motion::new(Vec3::x(), Vec3::zeros());
        let h = I.mul_motion(&v);
        assert_eq!(h, Force::new(Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, -2.0, 0.0)));
        assert_eq!(I.kinetic_energy(&v), 1.0);
        // The same body as a point mass at b's origin, b one unit up the z axis of a.
        let at_origin = Inertia::from_com(2.0, Vec3::zeros(), Mat3::zeros());
        let X_a_b = Transform::translation(Vec3::new(0.0, 0.0, 1.0));
        assert_eq!(at_origin.transformed(&X_a_b), I);
        assert_eq!(I.inv_transformed(&X_a_b), at_origin);
    }

    #[test]
    fn matrix_layout_and_sums() {
        let I = Inertia::from_com(2.0, Vec3::new(0.0, 0.0, 1.0), Mat3::identity());
        let M = I.matrix();
        // Upper-right h x with h = (0,0,2): entry (0,1) = -2, (1,0) = 2; lower-left its
        // transpose; lower-right m 1.
        assert_eq!(M[(0, 4)], -2.0);
        assert_eq!(M[(1, 3)], 2.0);
        assert_eq!(M[(4, 0)], -2.0);
        assert_eq!(M[(5, 5)], 2.0);
        assert_eq!(M, M.transpose());
        let mut J = I;
        J += I;
        assert_eq!(J, I + I);
        assert_eq!(J.matrix(), M * 2.0);
        assert_eq!(Inertia::<f64>::default(), Inertia::zero());
    }

    #[test]
    fn massless_body() {
        let I = Inertia::<f64>::zero();
        assert_eq!(I.com(), None);
        assert_eq!(I.inertia_about_com(), Mat3::zeros());
        assert!(I.is_finite());
        assert!(!Inertia { m: f64::NAN, ..I }.is_finite());
    }
}
