//! Exponential and logarithm maps between rotation vectors and unit quaternions, and the
//! integration of angular velocity.
//!
//! - `exp(r) = [cos(|r|/2), sin(|r|/2) r/|r|]` for the **full** rotation vector `r = theta u`
//!   (Sola 2017, eq. 101 with `q = Exp(theta u)`), with the series
//!   `sin(theta/2)/theta = 1/2 - theta^2/48 + ...` near zero so there is no `0/0`.
//! - `log(q)` is its inverse on the hemisphere `w >= 0` (shortest path, `|r| <= pi`):
//!   `r = 2 atan2(|eps|, w) eps/|eps|`, with the series
//!   `2 asin(s)/s = 2 (1 + s^2/6 + ...)` for small `s = |eps|`, so there is no `0/0` at the
//!   identity and no loss to subnormal `s` near it (the tests check relative accuracy
//!   `1e-15` down to `|r| = 1e-14`).
//! - Integration over a step `dt` with constant angular velocity `w` is exact for that
//!   assumption: `q(t+dt) = exp(w dt) * q(t)` for a world-frame `w` (Sola 2017, eq. 220,
//!   global perturbation), `q(t) * exp(w dt)` for a body-frame `w`; the result is
//!   renormalised so the norm does not drift over millions of steps.
use crate::{Quat, Vec3};
use fpu_real::Real;

impl<T: Real> Quat<T> {
    /// `exp(r)`: the rotation by `|r|` radians about `r/|r|` (`r` is the full rotation
    /// vector, not half of it). The identity for a non-finite `r`.
    pub fn exp(r: &Vec3<T>) -> Self {
        let theta2 = r.norm_squared();
        if !theta2.finite() {
            return Self::identity();
        }
        let theta = theta2.root();
        let (s, c) = (theta * T::c(0.5)).sincos();
        // Below theta = EPS^(1/4) the dropped theta^4/3840 term is far below rounding.
        let k = if theta2 < T::EPS.root() { T::c(0.5) - theta2 / T::c(48.0) } else { s / theta };
        Self::from_parts(c, &(r * k))
    }

    /// `log(q)`: the rotation vector `r` (`|r|` in `[0, pi]`) with `exp(r) = +-q`.
    /// The input is normalised first (identity, hence zero, for a degenerate `q`).
    pub fn log(&self) -> Vec3<T> {
        let q = self.normalize().same_hemisphere(&Self::identity());
        let eps = q.vector();
        let s2 = eps.norm_squared();
        // On the unit sphere with w >= 0, atan2(s, w) = asin(s); its series avoids 0/0.
        let k = if s2 < T::EPS.root() {
            T::c(2.0) * (T::one() + s2 / T::c(6.0))
        } else {
            let s = s2.root();
            T::c(2.0) * s.atan2(q.w) / s
        };
        eps * k
    }

    /// One step of `q_dot = 1/2 (0, w) * q` with a constant **world-frame** angular velocity
    /// `w` over `dt`: `exp(w dt) * q`, renormalised. A non-finite `w dt` leaves `q` unchanged
    /// (normalised).
    pub fn integrate(&self, w: &Vec3<T>, dt: T) -> Self {
        (Self::exp(&(w * dt)) * *self).normalize()
    }

    /// As [`Quat::integrate`] for a **body-frame** angular velocity: `q * exp(w_b dt)`.
    pub fn integrate_body(&self, w_b: &Vec3<T>, dt: T) -> Self {
        (*self * Self::exp(&(w_b * dt))).normalize()
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use core::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI};

    #[test]
    fn exp_of_quarter_turn_about_z() {
        let q = Quat::exp(&Vec3::new(0.0, 0.0, FRAC_PI_2));
        assert!((q.w - FRAC_1_SQRT_2).abs() < 1e-15);
        assert!((q.z - FRAC_1_SQRT_2).abs() < 1e-15);
        assert!(q.x == 0.0 && q.y == 0.0);
        let r = q.log();
        assert!((r - Vec3::new(0.0, 0.0, FRAC_PI_2)).norm() < 1e-15);
    }

    #[test]
    fn small_angles_are_accurate() {
        for &a in &[1e-3_f64, 1e-5, 1e-8, 1e-12] {
            let q = Quat::exp(&Vec3::new(a, 0.0, 0.0));
            assert!((q.x - (a / 2.0).sin()).abs() <= 1e-15 * a);
            let r = q.log();
            assert!((r.x - a).abs() <= 1e-15 * a, "a = {a}, r = {}", r.x);
        }
        assert_eq!(Quat::<f64>::exp(&Vec3::zeros()), Quat::identity());
        assert_eq!(Quat::<f64>::identity().log(), Vec3::zeros());
    }

    #[test]
    fn log_takes_the_short_way() {
        // -q is the same rotation: log must not return a rotation near 2 pi.
        let q = Quat::exp(&Vec3::new(0.0, 0.3, 0.0));
        let r = (-q).log();
        assert!((r - Vec3::new(0.0, 0.3, 0.0)).norm() < 1e-15);
        // A rotation by 3pi/2 about +x is pi/2 about -x.
        let r = Quat::exp(&Vec3::new(1.5 * PI, 0.0, 0.0)).log();
        assert!((r - Vec3::new(-FRAC_PI_2, 0.0, 0.0)).norm() < 1e-14);
        // Exactly pi.
        let r = Quat::new(0.0, 0.0, 0.0, 1.0).log();
        assert!((r - Vec3::new(0.0, 0.0, PI)).norm() < 1e-15);
    }

    #[test]
    fn integrating_a_constant_rate_about_z() {
        // 100 steps of 0.01 s at pi/2 rad/s about z: a quarter turn, exactly.
        let mut q = Quat::identity();
        for _ in 0..100 {
            q = q.integrate(&Vec3::new(0.0, 0.0, FRAC_PI_2), 0.01);
        }
        assert!((q.rotate(&Vec3::x()) - Vec3::y()).norm() < 1e-14);
        assert_eq!(q.integrate(&Vec3::new(f64::NAN, 0.0, 0.0), 0.01), q);
    }

    #[test]
    fn f32_exp_log() {
        let r = Vec3::new(0.1_f32, -0.2, 0.3);
        assert!((Quat::exp(&r).log() - r).norm() < 1e-6);
        let r = Vec3::new(1e-4_f32, 0.0, 0.0);
        assert!((Quat::exp(&r).log() - r).norm() < 1e-10);
    }
}
