//! Task state, task error and reference signals (SPEC eqs. 3, 8 and sec. 4).
//!
//! In: the desired task state ([`Desired`]: position, velocity, acceleration; unit
//! quaternion `[w, x, y, z]`, angular velocity and acceleration, all world frame) and the
//! measured one ([`Measured`], from `data` after `compute_all`). Out: the errors
//! `e = p_d - p`, `edot = p_dot_d - p_dot`, `e_o` (SPEC eq. 37), `w_d - w`, and the reference
//! `xd_r` (velocity-based) or `xdd_r` (acceleration-based), `M` rows `[linear; angular]`:
//!
//! - `xd_r  = [p_dot_d + K_p e;  w_d - K_o e_o]`
//! - `xdd_r = [p_ddot_d + K_d edot + K_p e;  w_dot_d + K_w_o (w_d - w) - K_o e_o]`
//!
//! With `M = 3` only the linear rows exist. `e_o` is the vector part of `a a_d^*`, which for
//! small errors is half the rotation vector from the desired to the current orientation, so
//! the minus signs turn the end effector back towards `a_d`.
use crate::config::{AccelGains, VelocityGains};
use fpu_real::{all_finite, Real};
use hamilton_quat::{orientation_error, Quat};
use nalgebra::{SMatrix, SVector, Vector6};
use rbd_dynamics::Data;
use spatial_algebra::Vec3;

/// The desired end-effector state at one tick (world frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Desired<T: Real> {
    /// Position `p_d` (m).
    pub p: Vec3<T>,
    /// Velocity `p_dot_d` (m/s).
    pub p_dot: Vec3<T>,
    /// Acceleration `p_ddot_d` (m/s^2).
    pub p_ddot: Vec3<T>,
    /// Orientation `a_d` (`o_R_ee` as a unit quaternion; normalised by the controller).
    pub quat: Quat<T>,
    /// Angular velocity `w_d` (rad/s).
    pub w: Vec3<T>,
    /// Angular acceleration `w_dot_d` (rad/s^2).
    pub w_dot: Vec3<T>,
}

impl<T: Real> Desired<T> {
    /// Hold position `p` and orientation `quat` (zero velocities and accelerations).
    pub fn hold(p: Vec3<T>, quat: Quat<T>) -> Self {
        Self {
            p,
            p_dot: Vec3::zeros(),
            p_ddot: Vec3::zeros(),
            quat,
            w: Vec3::zeros(),
            w_dot: Vec3::zeros(),
        }
    }

    /// Every number finite and, if `orientation` (m = 6), every orientation number finite
    /// and the quaternion non-zero. With `orientation = false` only the position parts count.
    pub fn is_valid(&self, orientation: bool) -> bool {
        let v = |x: &Vec3<T>| all_finite(x.as_slice());
        let position = v(&self.p) && v(&self.p_dot) && v(&self.p_ddot);
        if !orientation {
            return position;
        }
        let n2 = self.quat.norm_squared();
        position && v(&self.w) && v(&self.w_dot) && n2.finite() && n2 > T::EPS
    }
}

/// The measured end-effector state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measured<T: Real> {
    /// Position `p`.
    pub p: Vec3<T>,
    /// Velocity `p_dot = J_lin qd`.
    pub p_dot: Vec3<T>,
    /// Orientation `a` (hemisphere `w >= 0`).
    pub quat: Quat<T>,
    /// Angular velocity `w = J_ang qd`.
    pub w: Vec3<T>,
}

impl<T: Real> Measured<T> {
    /// From `data` after `compute_all(q, qd)` with the same `qd`.
    pub fn from_data<const N: usize>(data: &Data<T, N>, qd: &SVector<T, N>) -> Self {
        let xd = data.J * qd;
        Self {
            p: data.oX_ee.trans,
            p_dot: Vec3::new(xd[0], xd[1], xd[2]),
            quat: Quat::from_rotation_matrix(&data.oX_ee.rot),
            w: Vec3::new(xd[3], xd[4], xd[5]),
        }
    }
}

/// Task-space errors.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TaskError<T: Real> {
    /// `e = p_d - p`.
    pub e_p: Vec3<T>,
    /// `edot = p_dot_d - p_dot`.
    pub edot_p: Vec3<T>,
    /// `e_o = eta_d eps - eta eps_d + eps_d x eps` (SPEC eq. 37).
    pub e_o: Vec3<T>,
    /// `w_d - w`.
    pub e_w: Vec3<T>,
}

impl<T: Real> TaskError<T> {
    /// Errors of `x` relative to `d`. With `shortest_path` the desired quaternion is first
    /// flipped into the current one's hemisphere (same rotation, error angle <= 180 deg).
    pub fn new(x: &Measured<T>, d: &Desired<T>, shortest_path: bool) -> Self {
        let a_d = d.quat.normalize();
        let a_d = if shortest_path { a_d.same_hemisphere(&x.quat) } else { a_d };
        Self {
            e_p: d.p - x.p,
            edot_p: d.p_dot - x.p_dot,
            e_o: orientation_error(&x.quat, &a_d),
            e_w: d.w - x.w,
        }
    }
}

/// The first `M` rows of `a` (the task rows of a `[linear; angular]` quantity), copied
/// element-wise so that no run-time length check is left in the code.
#[inline]
pub(crate) fn top_rows<T: Real, const R: usize, const M: usize, const C: usize>(
    a: &SMatrix<T, R, C>,
) -> SMatrix<T, M, C> {
    const { assert!(M <= R, "cannot take more rows than there are") };
    SMatrix::from_fn(|i, j| a[(i, j)])
}

/// The first `M` (3 or 6) rows of `[linear; angular]`.
#[inline]
fn rows<T: Real, const M: usize>(lin: Vec3<T>, ang: Vec3<T>) -> SVector<T, M> {
    const { assert!(M == 3 || M == 6, "task dimension M must be 3 or 6") };
    top_rows(&Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z))
}

/// `xd_r` (M) of the velocity-based controllers.
pub fn velocity_reference<T: Real, const M: usize>(
    d: &Desired<T>,
    e: &TaskError<T>,
    g: &VelocityGains<T>,
) -> SVector<T, M> {
    rows(d.p_dot + e.e_p * g.kp, d.w - e.e_o * g.ko)
}

/// `xdd_r` (M) of the acceleration-based controllers.
pub fn acceleration_reference<T: Real, const M: usize>(
    d: &Desired<T>,
    e: &TaskError<T>,
    g: &AccelGains<T>,
) -> SVector<T, M> {
    rows(d.p_ddot + e.edot_p * g.kd + e.e_p * g.kp, d.w_dot + e.e_w * g.kwo - e.e_o * g.ko)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_references() {
        // Desired a quarter turn about z from the current (identity): a_d = [c, 0, 0, s] with
        // c = s = 1/sqrt(2). e_o = -eta eps_d = (0, 0, -s): w_r = -K_o e_o turns +z, i.e.
        // towards a_d.
        let h = core::f64::consts::FRAC_1_SQRT_2;
        let x = Measured {
            p: Vec3::new(1.0, 0.0, 0.0),
            p_dot: Vec3::new(0.0, 1.0, 0.0),
            quat: Quat::identity(),
            w: Vec3::new(0.0, 0.0, 2.0),
        };
        let mut d = Desired::hold(Vec3::new(1.0, 0.5, 0.0), Quat::new(h, 0.0, 0.0, h));
        d.p_ddot = Vec3::new(0.0, 0.0, 1.0);
        let e = TaskError::new(&x, &d, true);
        assert!((e.e_o - Vec3::new(0.0, 0.0, -h)).norm() < 1e-15);
        let xd: SVector<f64, 6> = velocity_reference(&d, &e, &VelocityGains { kp: 2.0, ko: 3.0 });
        assert!((xd - SVector::<f64, 6>::from([0.0, 1.0, 0.0, 0.0, 0.0, 3.0 * h])).norm() < 1e-15);
        let g = AccelGains { kp: 2.0, kd: 3.0, ko: 4.0, kwo: 5.0 };
        let xdd: SVector<f64, 3> = acceleration_reference(&d, &e, &g);
        // p_ddot_d + K_d (0 - (0, 1, 0)) + K_p (0, 0.5, 0) = (0, -3 + 1, 1).
        assert!((xdd - Vec3::new(0.0, -2.0, 1.0)).norm() < 1e-15);
        let xdd: SVector<f64, 6> = acceleration_reference(&d, &e, &g);
        // w_dot_d + K_w_o (0 - 2) - K_o e_o = -10 + 4 h about z.
        assert!((xdd[5] - (-10.0 + 4.0 * h)).abs() < 1e-15);
    }

    #[test]
    fn shortest_path_flips_the_desired_hemisphere() {
        // a_d = -a (same rotation): zero error either way; a_d 170 deg away through -q is
        // reported as the short 10 deg error only with shortest_path.
        let x = Measured {
            p: Vec3::zeros(),
            p_dot: Vec3::zeros(),
            quat: Quat::identity(),
            w: Vec3::zeros(),
        };
        let far = Quat::from_axis_angle(&Vec3::new(1.0, 0.0, 0.0), 350f64.to_radians());
        let d = Desired::hold(Vec3::zeros(), far);
        let short = TaskError::new(&x, &d, true).e_o;
        let long = TaskError::new(&x, &d, false).e_o;
        assert!((short.norm() - 5f64.to_radians().sin()).abs() < 1e-12);
        assert!((short + long).norm() < 1e-12);
        // Current is the identity, desired -10 deg about x: e_o = +(sin 5 deg) x, the
        // rotation from desired to current.
        assert!(short.x > 0.0);
    }
}
