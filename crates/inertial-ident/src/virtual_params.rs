//! The 11 virtual parameters of a link (SPEC section 5): `theta(v)`, its Jacobian and the
//! inverse map for initialisation.
//!
//! In: `v = [v1, ..., v11]` (stored 0-based, `v[0] = v1`). Out: `theta` (SPEC eq. 44):
//! `m = v1^2`, `c = (v2, v3, v4)` (so `m c = v1^2 c`), `I_com = L L^T` with
//! `L = [[v5, 0, 0], [v6, v8, 0], [v7, v9, v10]]`, `I = I_com + m (|c|^2 1 - c c^T)` (about
//! the joint origin), `d = v11^2`. Every real `v` gives `m >= 0`, `I_com >= 0` and `d >= 0`;
//! the triangle inequalities are not guaranteed (see [`crate::log_cholesky`] for that).
//! The Jacobian is analytic: `dI = dI_com + dm S(c) + m dS(c)`, `S(c) = |c|^2 1 - c c^T`,
//! `dI_com = dL L^T + L dL^T`.
use crate::fit::{LinkJacobian, LinkMap};
use crate::link::{com_quantities, parallel_axis, sym6, Inconsistent};
use fpu_real::Real;
use rbd_dynamics::params::{LinkParams, PARAMS_PER_LINK};
use spatial_algebra::{Mat3, Vec3};

/// `(row, col)` of `L` for `v[4..10]`.
const L_ENTRIES: [(usize, usize); 6] = [(0, 0), (1, 0), (2, 0), (1, 1), (2, 1), (2, 2)];

fn lower<T: Real>(v: &LinkParams<T>) -> Mat3<T> {
    let z = T::zero();
    Mat3::new(v[4], z, z, v[5], v[7], z, v[6], v[8], v[9])
}

/// `theta` of a virtual-parameter vector.
pub fn theta_from_virtual<T: Real>(v: &LinkParams<T>) -> LinkParams<T> {
    let m = v[0] * v[0];
    let c = Vec3::new(v[1], v[2], v[3]);
    let L = lower(v);
    let I = L * L.transpose() + parallel_axis(&c) * m;
    let i6 = sym6(&I);
    let d = v[10] * v[10];
    [m, m * c.x, m * c.y, m * c.z, i6[0], i6[1], i6[2], i6[3], i6[4], i6[5], d]
}

/// `d theta / d v`: `J[r][k] = d theta_r / d v_k`.
pub fn jacobian<T: Real>(v: &LinkParams<T>) -> LinkJacobian<T> {
    let mut J = [[T::zero(); PARAMS_PER_LINK]; PARAMS_PER_LINK];
    let two = T::c(2.0);
    let m = v[0] * v[0];
    let c = Vec3::new(v[1], v[2], v[3]);
    let L = lower(v);
    let mut set_col = |k: usize, dm: T, dh: Vec3<T>, dI: &Mat3<T>, dd: T| {
        let i6 = sym6(dI);
        let col = [dm, dh.x, dh.y, dh.z, i6[0], i6[1], i6[2], i6[3], i6[4], i6[5], dd];
        for (row, x) in J.iter_mut().zip(col) {
            row[k] = x;
        }
    };
    // v1: through m only.
    let dm = two * v[0];
    set_col(0, dm, c * dm, &(parallel_axis(&c) * dm), T::zero());
    // v2..v4: c_k; dS/dc_k = 2 c_k 1 - (e_k c^T + c e_k^T).
    for k in 0..3 {
        let e = Vec3::from_fn(|i, _| if i == k { T::one() } else { T::zero() });
        let dS = Mat3::identity() * (two * c[k]) - (e * c.transpose() + c * e.transpose());
        set_col(1 + k, T::zero(), e * m, &(dS * m), T::zero());
    }
    // v5..v10: entries of L.
    for (n, &(r, s)) in L_ENTRIES.iter().enumerate() {
        let mut E = Mat3::zeros();
        E[(r, s)] = T::one();
        let dI = E * L.transpose() + L * E.transpose();
        set_col(4 + n, T::zero(), Vec3::zeros(), &dI, T::zero());
    }
    // v11: friction.
    set_col(10, T::zero(), Vec3::zeros(), &Mat3::zeros(), two * v[10]);
    J
}

/// `sum_k r_k d^2 theta_k / dv^2` for a `theta` gradient `r`: with `R` the symmetric matrix
/// of `r[4..10]` (off-diagonal entries halved, since `r . theta` counts `I_xy` once),
/// `r . theta = v1^2 q(c) + tr(R L L^T) + r_11 v11^2` with
/// `q(c) = r_1 + r_h . c + |c|^2 tr R - c^T R c`.
pub fn curvature<T: Real>(v: &LinkParams<T>, r: &LinkParams<T>) -> LinkJacobian<T> {
    let mut C = [[T::zero(); PARAMS_PER_LINK]; PARAMS_PER_LINK];
    let (two, half) = (T::c(2.0), T::c(0.5));
    let R = Mat3::new(
        r[4],
        r[5] * half,
        r[6] * half,
        r[5] * half,
        r[7],
        r[8] * half,
        r[6] * half,
        r[8] * half,
        r[9],
    );
    let c = Vec3::new(v[1], v[2], v[3]);
    let r_h = Vec3::new(r[1], r[2], r[3]);
    let trR = R.trace();
    let q = r[0] + r_h.dot(&c) + c.norm_squared() * trR - (R * c).dot(&c);
    let dq = r_h + c * (two * trR) - R * c * two;
    let m = v[0] * v[0];
    C[0][0] = two * q;
    for i in 0..3 {
        C[0][1 + i] = two * v[0] * dq[i];
        C[1 + i][0] = C[0][1 + i];
        for j in 0..3 {
            let delta = if i == j { trR } else { T::zero() };
            C[1 + i][1 + j] = m * two * (delta - R[(i, j)]);
        }
    }
    // d^2 tr(R L L^T) / dL_ab dL_cd = 2 R_ac delta_bd.
    for (n, &(a, b)) in L_ENTRIES.iter().enumerate() {
        for (k, &(c, d)) in L_ENTRIES.iter().enumerate() {
            if b == d {
                C[4 + n][4 + k] = two * R[(a, c)];
            }
        }
    }
    C[10][10] = two * r[10];
    C
}

/// A virtual-parameter vector of a consistent `theta` (mass > 0, `I_com > 0`, `d >= 0`):
/// `v1 = sqrt m`, `c = h / m`, `L` the Cholesky factor of `I_com` (positive diagonal),
/// `v11 = sqrt d`. `theta_from_virtual` of the result reproduces `theta`.
pub fn virtual_from_theta<T: Real>(theta: &LinkParams<T>) -> Result<LinkParams<T>, Inconsistent> {
    if !theta.iter().all(|x| x.finite()) {
        return Err(Inconsistent::NonFinite);
    }
    let (m, c, Ic) = com_quantities(theta).ok_or(Inconsistent::NonPositiveMass)?;
    if theta[10] < T::zero() {
        return Err(Inconsistent::NegativeFriction);
    }
    let L = rbd_dynamics::Cholesky::factor(&Ic)
        .map_err(|_| Inconsistent::ComInertiaNotPositiveDefinite)?
        .L;
    let mut v = [T::zero(); PARAMS_PER_LINK];
    v[0] = m.root();
    v[1] = c.x;
    v[2] = c.y;
    v[3] = c.z;
    for (n, &(r, s)) in L_ENTRIES.iter().enumerate() {
        v[4 + n] = L[(r, s)];
    }
    v[10] = theta[10].root();
    Ok(v)
}

/// The virtual-parameter map of SPEC section 5 as a [`LinkMap`] for the fits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Virtual;

impl LinkMap for Virtual {
    fn theta(v: &LinkParams<f64>) -> LinkParams<f64> {
        theta_from_virtual(v)
    }
    fn jacobian(v: &LinkParams<f64>) -> LinkJacobian<f64> {
        jacobian(v)
    }
    fn free(theta: &LinkParams<f64>) -> Result<LinkParams<f64>, Inconsistent> {
        virtual_from_theta(theta)
    }
    fn curvature(v: &LinkParams<f64>, r: &LinkParams<f64>) -> Option<LinkJacobian<f64>> {
        Some(curvature(v, r))
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
    use super::*;
    use crate::consistency::check_link;
    use crate::test_util::{cfg, fd_error};
    use proptest::prelude::*;

    fn close(a: &[f64; 11], b: &[f64; 11], tol: f64) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol * (1.0 + y.abs()))
    }

    #[test]
    fn hand_computed_parallel_axis_signs() {
        // m = 4, c = (1, 2, 0), I_com = 1: S(c) = 5 1 - c c^T = [[4, -2, 0], [-2, 1, 0], [0, 0, 5]],
        // I = 1 + 4 S; d = 9. I_xy = -m c_x c_y = -8.
        let v = [2.0, 1.0, 2.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 3.0];
        let expected = [4.0, 4.0, 8.0, 0.0, 17.0, -8.0, 0.0, 5.0, 0.0, 21.0, 9.0];
        assert_eq!(theta_from_virtual(&v), expected);
        // c = 0, m = 1: I = L L^T with L = [[1, 0, 0], [0.5, 2, 0], [0, 0, 1]].
        let v = [1.0, 0.0, 0.0, 0.0, 1.0, 0.5, 0.0, 2.0, 0.0, 1.0, 0.0];
        let expected = [1.0, 0.0, 0.0, 0.0, 1.0, 0.5, 0.0, 4.25, 0.0, 1.0, 0.0];
        assert_eq!(theta_from_virtual(&v), expected);
        // The same in f32 (the maps are generic).
        let v32 = v.map(|x| x as f32);
        let t32 = theta_from_virtual(&v32);
        assert!(t32.iter().zip(&expected).all(|(a, b)| (*a as f64 - b).abs() < 1e-6));
        assert_eq!(virtual_from_theta(&t32).map(|v| theta_from_virtual(&v)), Ok(t32));
    }

    #[test]
    fn inverse_refuses_inconsistent_links() {
        let good = theta_from_virtual(&[1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0]);
        let mut t = good;
        t[0] = -1.0;
        assert_eq!(virtual_from_theta(&t), Err(Inconsistent::NonPositiveMass));
        let mut t = good;
        t[5] = 5.0; // |I_xy| far beyond sqrt(I_xx I_yy): indefinite
        assert_eq!(virtual_from_theta(&t), Err(Inconsistent::ComInertiaNotPositiveDefinite));
        let mut t = good;
        t[10] = -0.1;
        assert_eq!(virtual_from_theta(&t), Err(Inconsistent::NegativeFriction));
        let mut t = good;
        t[3] = f64::NAN;
        assert_eq!(virtual_from_theta(&t), Err(Inconsistent::NonFinite));
    }

    proptest! {
        #![proptest_config(cfg(512))]

        #[test]
        fn every_vector_maps_to_a_positive_link(v in prop::array::uniform11(-2.0..2.0_f64)) {
            let theta = theta_from_virtual(&v);
            let c = check_link(&theta);
            prop_assert!(c.mass >= 0.0 && c.friction >= 0.0);
            if v[0].abs() > 1e-3 {
                prop_assert!(c.mass > 0.0);
                let scale = 1.0 + c.com_inertia_max;
                prop_assert!(c.com_inertia_min >= -1e-12 * scale, "I_com min {}", c.com_inertia_min);
            }
        }

        #[test]
        fn jacobian_matches_finite_differences(v in prop::array::uniform11(-2.0..2.0_f64)) {
            let err = fd_error(theta_from_virtual, &jacobian(&v), &v);
            prop_assert!(err < 1e-7, "relative error {err}");
        }

        #[test]
        fn curvature_is_the_derivative_of_the_gradient(
            v in prop::array::uniform11(-2.0..2.0_f64),
            r in prop::array::uniform11(-2.0..2.0_f64),
        ) {
            // d/dv (J(v)^T r) = sum_k r_k d^2 theta_k / dv^2.
            let grad = |v: &[f64; 11]| {
                let J = jacobian(v);
                core::array::from_fn(|k| (0..11).map(|i| J[i][k] * r[i]).sum())
            };
            let err = fd_error(grad, &curvature(&v, &r), &v);
            prop_assert!(err < 1e-7, "relative error {err}");
        }

        #[test]
        fn inverse_reproduces_theta(v in prop::array::uniform11(-2.0..2.0_f64)) {
            prop_assume!(v[0].abs() > 0.1 && v[4].abs() > 0.1 && v[7].abs() > 0.1 && v[9].abs() > 0.1);
            let theta = theta_from_virtual(&v);
            let back = virtual_from_theta(&theta).unwrap();
            prop_assert!(close(&theta_from_virtual(&back), &theta, 1e-10));
            // The canonical representative: v1 > 0, diag L > 0, v11 >= 0.
            prop_assert!(back[0] > 0.0 && back[4] > 0.0 && back[7] > 0.0 && back[9] > 0.0);
        }
    }
}
