//! Spherical linear interpolation between two orientations (Sola 2017, sec. 2.7).
//!
//! `slerp(a, b, t) = (sin((1-t) phi) a + sin(t phi) b) / sin(phi)`, where `b` is first moved
//! to `a`'s hemisphere (shortest path) and `phi` is half the rotation angle between them.
//! `phi` comes from `atan2(|vec(a^* b)|, a.b)` rather than `acos(a.b)`, which is accurate for
//! small angles too; when `sin(phi)` is too small to divide by, the normalised linear
//! interpolation is used (their difference is `O(phi^3)`, far below rounding there).
use crate::Quat;
use fpu_real::Real;

impl<T: Real> Quat<T> {
    /// The orientation a fraction `t` of the way from `self` (`t = 0`) to `other`
    /// (`t = 1`, returned as `+-other`, whichever is closer to `self`), along the shortest
    /// great arc at constant angular rate. Unit inputs expected; the output is normalised.
    pub fn slerp(&self, other: &Self, t: T) -> Self {
        let b = other.same_hemisphere(self);
        let cos_phi = self.dot(&b);
        let sin_phi = (self.conjugate() * b).vector().norm_squared().root();
        let (ka, kb) = if sin_phi < T::EPS.root() {
            (T::one() - t, t)
        } else {
            let phi = sin_phi.atan2(cos_phi);
            let (sa, _) = ((T::one() - t) * phi).sincos();
            let (sb, _) = (t * phi).sincos();
            (sa / sin_phi, sb / sin_phi)
        };
        Quat::new(
            self.w * ka + b.w * kb,
            self.x * ka + b.x * kb,
            self.y * ka + b.y * kb,
            self.z * ka + b.z * kb,
        )
        .normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec3;
    use core::f64::consts::FRAC_PI_2;

    #[test]
    fn halfway_to_a_quarter_turn_is_an_eighth_turn() {
        let a = Quat::identity();
        let b = Quat::exp(&Vec3::new(0.0, 0.0, FRAC_PI_2));
        let m = a.slerp(&b, 0.5);
        assert!((m.log() - Vec3::new(0.0, 0.0, FRAC_PI_2 / 2.0)).norm() < 1e-15);
        // Shortest path: -b gives the same midpoint.
        let m2 = a.slerp(&-b, 0.5);
        assert!((m2.log() - Vec3::new(0.0, 0.0, FRAC_PI_2 / 2.0)).norm() < 1e-15);
    }

    #[test]
    fn nearly_parallel_inputs_use_the_linear_fallback() {
        let a = Quat::exp(&Vec3::new(0.1_f64, 0.2, 0.3));
        let b = Quat::exp(&Vec3::new(1e-10, 0.0, 0.0)) * a;
        let m = a.slerp(&b, 0.25);
        assert!(m.is_finite());
        assert!(((m * a.conjugate()).log() - Vec3::new(0.25e-10, 0.0, 0.0)).norm() < 1e-15);
        let same = a.slerp(&a, 0.7);
        assert!((Vec3::new(same.x, same.y, same.z) - a.vector()).norm() < 1e-15);
        assert!((same.w - a.w).abs() < 1e-15);
    }
}
