//! Conversions between unit quaternions, rotation matrices and axis-angle pairs.
//!
//! - Quaternion to matrix: the homogeneous form with `s = 2 / |q|^2`, so a slightly
//!   denormalised quaternion still yields an (almost exactly) orthogonal matrix
//!   (Sola 2017, eq. 115).
//! - Matrix to quaternion: Shepperd's method (Shepperd 1978). Of the four quantities
//!   `4 w^2 = 1 + tr`, `4 x^2 = 1 + 2 R00 - tr`, `4 y^2`, `4 z^2`, the largest is at least 1
//!   for a rotation matrix; taking its square root and reading the other three components
//!   from the off-diagonal sums/differences divides by a number >= 1/2 and never suffers the
//!   cancellation of the naive `w = sqrt(1 + tr)/2` near 180 degrees.
//! - Axis-angle: `q = [cos(theta/2), sin(theta/2) u]`; the inverse returns `theta` in
//!   `[0, pi]` (hemisphere `w >= 0`).
use crate::{Mat3, Quat, Vec3};
use fpu_real::Real;

impl<T: Real> Quat<T> {
    /// The rotation matrix `R(q)` (`R v = q (0, v) q^*`); the identity for a zero,
    /// subnormal-norm or non-finite quaternion. Non-unit `q` is normalised implicitly.
    pub fn to_rotation_matrix(&self) -> Mat3<T> {
        let n2 = self.norm_squared();
        let s = T::c(2.0) / n2;
        // A subnormal |q|^2 would make s infinite and the entries inf * 0 = NaN.
        if !(n2.finite() && n2 > T::zero() && s.finite()) {
            return Mat3::identity();
        }
        let (w, x, y, z) = (self.w, self.x, self.y, self.z);
        let one = T::one();
        Mat3::new(
            one - s * (y * y + z * z),
            s * (x * y - w * z),
            s * (x * z + w * y),
            s * (x * y + w * z),
            one - s * (x * x + z * z),
            s * (y * z - w * x),
            s * (x * z - w * y),
            s * (y * z + w * x),
            one - s * (x * x + y * y),
        )
    }

    /// The unit quaternion of a rotation matrix (Shepperd's method), hemisphere `w >= 0`.
    ///
    /// A slightly non-orthogonal `R` still gives a unit quaternion (of a nearby rotation); a
    /// matrix with a non-finite entry gives the identity.
    pub fn from_rotation_matrix(R: &Mat3<T>) -> Self {
        let (r00, r11, r22) = (R[(0, 0)], R[(1, 1)], R[(2, 2)]);
        let tr = r00 + r11 + r22;
        let one = T::one();
        let quarter = T::c(0.25);
        let q = if tr >= r00 && tr >= r11 && tr >= r22 {
            let w = (one + tr).root() * T::c(0.5);
            let k = quarter / w;
            Quat::new(
                w,
                (R[(2, 1)] - R[(1, 2)]) * k,
                (R[(0, 2)] - R[(2, 0)]) * k,
                (R[(1, 0)] - R[(0, 1)]) * k,
            )
        } else if r00 >= r11 && r00 >= r22 {
            let x = (one + r00 + r00 - tr).root() * T::c(0.5);
            let k = quarter / x;
            Quat::new(
                (R[(2, 1)] - R[(1, 2)]) * k,
                x,
                (R[(0, 1)] + R[(1, 0)]) * k,
                (R[(0, 2)] + R[(2, 0)]) * k,
            )
        } else if r11 >= r22 {
            let y = (one + r11 + r11 - tr).root() * T::c(0.5);
            let k = quarter / y;
            Quat::new(
                (R[(0, 2)] - R[(2, 0)]) * k,
                (R[(0, 1)] + R[(1, 0)]) * k,
                y,
                (R[(1, 2)] + R[(2, 1)]) * k,
            )
        } else {
            let z = (one + r22 + r22 - tr).root() * T::c(0.5);
            let k = quarter / z;
            Quat::new(
                (R[(1, 0)] - R[(0, 1)]) * k,
                (R[(0, 2)] + R[(2, 0)]) * k,
                (R[(1, 2)] + R[(2, 1)]) * k,
                z,
            )
        };
        // A NaN entry reaches a component (every branch reads tr or the off-diagonals) and
        // normalize() turns the NaN quaternion into the identity.
        q.normalize().same_hemisphere(&Quat::identity())
    }

    /// Rotation by `angle` (radians) about `axis` (normalised here); the identity for a
    /// zero or non-finite axis or angle.
    pub fn from_axis_angle(axis: &Vec3<T>, angle: T) -> Self {
        let n = axis.norm_squared().root();
        if !(n.finite() && n > T::zero() && angle.finite()) {
            return Self::identity();
        }
        let (s, c) = (angle * T::c(0.5)).sincos();
        Self::from_parts(c, &(axis * (s / n)))
    }

    /// `(u, theta)` with `|u| = 1` and `theta` in `[0, pi]`; the axis is `+x` for the
    /// identity (any axis is correct there). The input is normalised first.
    pub fn to_axis_angle(&self) -> (Vec3<T>, T) {
        let q = self.normalize().same_hemisphere(&Self::identity());
        let eps = q.vector();
        let s = eps.norm_squared().root();
        let angle = T::c(2.0) * s.atan2(q.w);
        if s > T::zero() {
            (eps / s, angle)
        } else {
            (Vec3::x(), T::zero())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI};

    #[test]
    fn matrix_of_the_axis_permutation() {
        // 120 degrees about (1,1,1)/sqrt(3) maps x -> y -> z -> x.
        let q = Quat::new(0.5_f64, 0.5, 0.5, 0.5);
        let R = q.to_rotation_matrix();
        let expected = Mat3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
        assert!((R - expected).norm() < 1e-15);
        let back = Quat::from_rotation_matrix(&expected);
        assert!((back.to_array()[0] - 0.5).abs() < 1e-15);
        assert!((Vec3::new(back.x, back.y, back.z) - Vec3::new(0.5, 0.5, 0.5)).norm() < 1e-15);
    }

    #[test]
    fn quarter_turn_about_x_matrix() {
        let q = Quat::new(FRAC_1_SQRT_2, FRAC_1_SQRT_2, 0.0, 0.0);
        let R = q.to_rotation_matrix();
        let expected = Mat3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
        assert!((R - expected).norm() < 1e-15);
    }

    #[test]
    fn half_turns_use_the_diagonal_branches() {
        let diag = |a: f64, b: f64, c: f64| Mat3::from_diagonal(&Vec3::new(a, b, c));
        assert_eq!(
            Quat::from_rotation_matrix(&diag(1.0, -1.0, -1.0)),
            Quat::new(0.0, 1.0, 0.0, 0.0)
        );
        assert_eq!(
            Quat::from_rotation_matrix(&diag(-1.0, 1.0, -1.0)),
            Quat::new(0.0, 0.0, 1.0, 0.0)
        );
        assert_eq!(
            Quat::from_rotation_matrix(&diag(-1.0, -1.0, 1.0)),
            Quat::new(0.0, 0.0, 0.0, 1.0)
        );
        assert_eq!(Quat::from_rotation_matrix(&Mat3::<f64>::identity()), Quat::identity());
    }

    #[test]
    fn bad_matrices_give_identity() {
        let mut R = Mat3::<f64>::identity();
        R[(1, 2)] = f64::NAN;
        assert_eq!(Quat::from_rotation_matrix(&R), Quat::identity());
        assert_eq!(
            Quat::from_rotation_matrix(&Mat3::<f32>::from_element(f32::NAN)),
            Quat::identity()
        );
        assert_eq!(Quat::<f64>::new(0.0, 0.0, 0.0, 0.0).to_rotation_matrix(), Mat3::identity());
        assert_eq!(Quat::new(1e-160_f64, 0.0, 0.0, 0.0).to_rotation_matrix(), Mat3::identity());
        assert_eq!(Quat::new(f32::INFINITY, 0.0, 0.0, 0.0).to_rotation_matrix(), Mat3::identity());
        // Tiny but normal: still the exact rotation (quarter turn about z).
        let R = Quat::new(1e-150_f64, 0.0, 0.0, 1e-150).to_rotation_matrix();
        assert!((R * Vec3::x() - Vec3::y()).norm() < 1e-15);
    }

    #[test]
    fn axis_angle_hand_cases() {
        let q = Quat::from_axis_angle(&Vec3::new(0.0, 0.0, 2.0), FRAC_PI_2);
        assert!((q.w - FRAC_1_SQRT_2).abs() < 1e-15 && (q.z - FRAC_1_SQRT_2).abs() < 1e-15);
        let (u, a) = q.to_axis_angle();
        assert!((u - Vec3::z()).norm() < 1e-15 && (a - FRAC_PI_2).abs() < 1e-15);
        // -q: same rotation, same (u, theta).
        let (u, a) = (-q).to_axis_angle();
        assert!((u - Vec3::z()).norm() < 1e-15 && (a - FRAC_PI_2).abs() < 1e-15);
        // A rotation of 3pi/2 about +z is pi/2 about -z.
        let (u, a) = Quat::from_axis_angle(&Vec3::z(), 1.5 * PI).to_axis_angle();
        assert!((u + Vec3::z()).norm() < 1e-15 && (a - FRAC_PI_2).abs() < 1e-15);
        assert_eq!(Quat::from_axis_angle(&Vec3::zeros(), 1.0), Quat::identity());
        assert_eq!(Quat::from_axis_angle(&Vec3::x(), f64::NAN), Quat::identity());
        assert_eq!(Quat::<f64>::identity().to_axis_angle(), (Vec3::x(), 0.0));
    }
}
