//! The quaternion orientation error of SPEC section 4, eq. (37) (Siciliano et al. 2009,
//! sec. 3.7.3, eq. 3.91).
//!
//! `e_o = eta_d eps - eta eps_d + eps_d x eps` for the current orientation
//! `a = [eta, eps]` and the desired one `a_d = [eta_d, eps_d]`, both world-frame unit
//! quaternions (`o_R_ee`). It is the vector part of `a * a_d^*`: writing
//! `a = exp(theta u) * a_d` (the rotation by `theta` about the world-frame axis `u` that takes
//! the desired orientation to the current one), `e_o = sin(theta/2) u`. Hence
//! - `e_o = 0` exactly when `a = +-a_d`,
//! - for small errors `e_o = +r/2` with `r = theta u`: it points from desired to current, so
//!   the feedback `w_r = w_d - K_o e_o` turns the end effector back towards `a_d`.
//!
//! Under `w = -K e_o` the error quaternion `a * a_d^*` has `d/dt eta_e = K/2 |e_o|^2 >= 0`:
//! it converges to `+1` from anywhere except the equilibrium `eta_e = -1` (the same
//! rotation). When `eta_e = a . a_d < 0` that path is the long way round (more than 180
//! degrees); a caller that wants the shortest rotation passes
//! `desired.same_hemisphere(current)` instead of `desired`.
use crate::{Quat, Vec3};
use fpu_real::Real;

/// `e_o = eta_d eps - eta eps_d + eps_d x eps` (SPEC eq. 37): the orientation error of
/// `current` relative to `desired`, world frame; `+r/2` for `current = exp(r) * desired`,
/// `r` small.
#[inline]
pub fn orientation_error<T: Real>(current: &Quat<T>, desired: &Quat<T>) -> Vec3<T> {
    let (eta, eps) = (current.w, current.vector());
    let (eta_d, eps_d) = (desired.w, desired.vector());
    eps * eta_d - eps_d * eta + eps_d.cross(&eps)
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::FRAC_1_SQRT_2 as H;

    #[test]
    fn quarter_turn_about_z_from_identity() {
        let current = Quat::new(H, 0.0, 0.0, H);
        let e = orientation_error(&current, &Quat::identity());
        assert!((e - Vec3::new(0.0, 0.0, H)).norm() < 1e-15);
        // Swapping the roles flips the sign.
        let e = orientation_error(&Quat::identity(), &current);
        assert!((e - Vec3::new(0.0, 0.0, -H)).norm() < 1e-15);
    }

    #[test]
    fn composed_pair() {
        // current = Rz(90) * Rx(90) = [1/2, 1/2, 1/2, 1/2], desired = Rx(90):
        // eta_d eps = (H/2, H/2, H/2), eta eps_d = (H/2, 0, 0), eps_d x eps = (0, -H/2, H/2),
        // so e_o = (0, 0, H): the world-z quarter turn that takes desired to current.
        let current = Quat::new(0.5, 0.5, 0.5, 0.5);
        let desired = Quat::new(H, H, 0.0, 0.0);
        let e = orientation_error(&current, &desired);
        assert!((e - Vec3::new(0.0, 0.0, H)).norm() < 1e-15);
        assert!(((current * desired.conjugate()).vector() - e).norm() < 1e-15);
    }

    #[test]
    fn antipodal_quaternions_have_zero_error() {
        let q = Quat::new(0.5, -0.5, 0.5, 0.5_f32);
        assert_eq!(orientation_error(&q, &q), Vec3::zeros());
        assert_eq!(orientation_error(&-q, &q), Vec3::zeros());
    }
}
