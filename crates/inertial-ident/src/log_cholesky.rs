//! The log-Cholesky parametrisation of a link's pseudo-inertia (Rucker & Wensing 2022,
//! "Smooth parameterization of rigid-body inertia", IEEE RA-L 7(2)), plus friction.
//!
//! In: `phi = [alpha, d1, d2, d3, s12, s23, s13, t1, t2, t3, delta]`. Out: `theta` (SPEC
//! eq. 44) through the pseudo-inertia `J = U U^T`,
//!
//! ```text
//! U = e^alpha [[e^d1, s12, s13, t1],
//!              [0,    e^d2, s23, t2],
//!              [0,    0,    e^d3, t3],
//!              [0,    0,    0,    1 ]]
//! ```
//!
//! so `m = e^(2 alpha)`, `h = m t` (`t` is the centre of mass), `Sigma = m (Ub Ub^T + t t^T)`
//! with `Ub` the upper-left 3 x 3 block of `U / e^alpha`, and `I = tr(Sigma) 1 - Sigma` (the
//! inverse of `Sigma = 1/2 tr(I) 1 - I`). Every real `phi` gives `J > 0`, i.e. a physically
//! realisable link: `m > 0`, `I_com > 0` and strict triangle inequalities; the map is a
//! diffeomorphism onto that set. Friction is `d = delta^2` (as in the virtual parameters:
//! `d = 0` stays reachable; `exp` would push `delta` to `-inf` for a frictionless joint).
//! Jacobian: `d/d alpha = 2 theta` (inertial part, all linear in `m`); for the entries of
//! `Ub` and `t`, `dSigma` by the product rule and `dI = tr(dSigma) 1 - dSigma`.
use crate::fit::{LinkJacobian, LinkMap};
use crate::link::{com_quantities, inertia_of_second_moment, sym6, Inconsistent};
use fpu_real::Real;
use rbd_dynamics::params::{LinkParams, PARAMS_PER_LINK};
use spatial_algebra::{Mat3, Vec3};

/// `(row, col)` of `Ub` for `phi[1..7]`: `d1, d2, d3` (log of the diagonal), `s12, s23, s13`.
const U_ENTRIES: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2)];

fn upper<T: Real>(phi: &LinkParams<T>) -> Mat3<T> {
    let z = T::zero();
    Mat3::new(phi[1].exp(), phi[4], phi[6], z, phi[2].exp(), phi[5], z, z, phi[3].exp())
}

fn theta_of<T: Real>(m: T, t: &Vec3<T>, Sigma: &Mat3<T>, d: T) -> LinkParams<T> {
    let i6 = sym6(&inertia_of_second_moment(Sigma));
    [m, m * t.x, m * t.y, m * t.z, i6[0], i6[1], i6[2], i6[3], i6[4], i6[5], d]
}

/// `theta` of a log-Cholesky vector.
pub fn theta_from_log_cholesky<T: Real>(phi: &LinkParams<T>) -> LinkParams<T> {
    let m = (phi[0] * T::c(2.0)).exp();
    let t = Vec3::new(phi[7], phi[8], phi[9]);
    let U = upper(phi);
    let Sigma = (U * U.transpose() + t * t.transpose()) * m;
    theta_of(m, &t, &Sigma, phi[10] * phi[10])
}

/// `d theta / d phi`: `J[r][k] = d theta_r / d phi_k`.
pub fn jacobian<T: Real>(phi: &LinkParams<T>) -> LinkJacobian<T> {
    let mut J = [[T::zero(); PARAMS_PER_LINK]; PARAMS_PER_LINK];
    let two = T::c(2.0);
    let theta = theta_from_log_cholesky(phi);
    let m = theta[0];
    let t = Vec3::new(phi[7], phi[8], phi[9]);
    let U = upper(phi);
    let mut set_col = |k: usize, col: LinkParams<T>| {
        for (row, x) in J.iter_mut().zip(col) {
            row[k] = x;
        }
    };
    // alpha scales every inertial parameter by m = e^(2 alpha).
    let mut col = theta.map(|x| x * two);
    col[10] = T::zero();
    set_col(0, col);
    // Entries of Ub: dSigma = m (dU U^T + U dU^T); the diagonal ones carry e^d.
    for (n, &(r, s)) in U_ENTRIES.iter().enumerate() {
        let mut dU = Mat3::zeros();
        dU[(r, s)] = if r == s { U[(r, r)] } else { T::one() };
        let dSigma = (dU * U.transpose() + U * dU.transpose()) * m;
        set_col(1 + n, theta_of(T::zero(), &Vec3::zeros(), &dSigma, T::zero()));
    }
    // t: dh = m e_k, dSigma = m (e_k t^T + t e_k^T).
    for k in 0..3 {
        let e = Vec3::from_fn(|i, _| if i == k { T::one() } else { T::zero() });
        let dSigma = (e * t.transpose() + t * e.transpose()) * m;
        let mut col = theta_of(T::zero(), &Vec3::zeros(), &dSigma, T::zero());
        col[1 + k] = m;
        set_col(7 + k, col);
    }
    let mut col = [T::zero(); PARAMS_PER_LINK];
    col[10] = two * phi[10];
    set_col(10, col);
    J
}

/// The log-Cholesky vector of a fully consistent `theta` (`J > 0`, `d >= 0`): `alpha =
/// 1/2 ln m`, `t = h / m`, and `Ub` the upper-triangular factor of `Sigma_com / m =
/// Ub Ub^T` (a Cholesky factorisation taken from the last row up), `Sigma_com = 1/2
/// tr(I_com) 1 - I_com`; `delta = sqrt d`.
pub fn log_cholesky_from_theta<T: Real>(
    theta: &LinkParams<T>,
) -> Result<LinkParams<T>, Inconsistent> {
    if !theta.iter().all(|x| x.finite()) {
        return Err(Inconsistent::NonFinite);
    }
    let (m, t, Ic) = com_quantities(theta).ok_or(Inconsistent::NonPositiveMass)?;
    if theta[10] < T::zero() {
        return Err(Inconsistent::NegativeFriction);
    }
    let S = (Mat3::identity() * (Ic.trace() * T::c(0.5)) - Ic) / m;
    let pivot = |x: T| if x > T::zero() && x.finite() { Ok(x.root()) } else { Err(()) };
    let factor = || -> Result<Mat3<T>, ()> {
        let u33 = pivot(S[(2, 2)])?;
        let (u13, u23) = (S[(0, 2)] / u33, S[(1, 2)] / u33);
        let u22 = pivot(S[(1, 1)] - u23 * u23)?;
        let u12 = (S[(0, 1)] - u13 * u23) / u22;
        let u11 = pivot(S[(0, 0)] - u12 * u12 - u13 * u13)?;
        let z = T::zero();
        Ok(Mat3::new(u11, u12, u13, z, u22, u23, z, z, u33))
    };
    let U = factor().map_err(|_| classify(&Ic))?;
    let mut phi = [T::zero(); PARAMS_PER_LINK];
    phi[0] = m.ln() * T::c(0.5);
    for (n, &(r, s)) in U_ENTRIES.iter().enumerate() {
        phi[1 + n] = if r == s { U[(r, r)].ln() } else { U[(r, s)] };
    }
    phi[7] = t.x;
    phi[8] = t.y;
    phi[9] = t.z;
    phi[10] = theta[10].root();
    Ok(phi)
}

/// Why `Sigma_com` is not positive definite: `I_com` itself, or only the triangle inequality.
fn classify<T: Real>(Ic: &Mat3<T>) -> Inconsistent {
    match rbd_dynamics::Cholesky::factor(Ic) {
        Ok(_) => Inconsistent::TriangleInequality,
        Err(_) => Inconsistent::ComInertiaNotPositiveDefinite,
    }
}

/// The log-Cholesky map as a [`LinkMap`] for the fits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LogCholesky;

impl LinkMap for LogCholesky {
    fn theta(phi: &LinkParams<f64>) -> LinkParams<f64> {
        theta_from_log_cholesky(phi)
    }
    fn jacobian(phi: &LinkParams<f64>) -> LinkJacobian<f64> {
        jacobian(phi)
    }
    fn free(theta: &LinkParams<f64>) -> Result<LinkParams<f64>, Inconsistent> {
        log_cholesky_from_theta(theta)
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
    fn hand_computed_cases() {
        // m = 1, Ub = 1, t = (1, 0, 0): Sigma = diag(2, 1, 1), I = tr(Sigma) 1 - Sigma =
        // diag(2, 3, 3) = I_com (2 1) + parallel axis (0, 1, 1); d = 2^2.
        let phi = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 2.0];
        let expected = [1.0, 1.0, 0.0, 0.0, 2.0, 0.0, 0.0, 3.0, 0.0, 3.0, 4.0];
        assert!(close(&theta_from_log_cholesky(&phi), &expected, 1e-15));
        // alpha = ln(2)/2 doubles every inertial parameter.
        let mut phi2 = phi;
        phi2[0] = 0.5 * 2.0_f64.ln();
        let doubled = [2.0, 2.0, 0.0, 0.0, 4.0, 0.0, 0.0, 6.0, 0.0, 6.0, 4.0];
        assert!(close(&theta_from_log_cholesky(&phi2), &doubled, 1e-15));
        // s12 = 1, t = 0: Ub Ub^T = [[2, 1, 0], [1, 1, 0], [0, 0, 1]], I = 4 1 - that.
        let phi = [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let expected = [1.0, 0.0, 0.0, 0.0, 2.0, -1.0, 0.0, 3.0, 0.0, 3.0, 0.0];
        assert!(close(&theta_from_log_cholesky(&phi), &expected, 1e-15));
    }

    #[test]
    fn inverse_classifies_inconsistent_links() {
        // A rod-like body violating the triangle inequality: I_com = diag(1, 1, 3).
        let theta = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 3.0, 0.0];
        assert_eq!(log_cholesky_from_theta(&theta), Err(Inconsistent::TriangleInequality));
        let c = check_link(&theta);
        assert!(c.positive() && !c.consistent(1e-9));
        assert!((c.triangle_margin + 0.5).abs() < 1e-14, "margin {}", c.triangle_margin);
        assert!(c.pseudo_inertia_min < 0.0);
        // The virtual parameters accept it: they do not enforce the triangle inequalities.
        assert!(crate::virtual_params::virtual_from_theta(&theta).is_ok());
        let indefinite = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0];
        assert_eq!(
            log_cholesky_from_theta(&indefinite),
            Err(Inconsistent::ComInertiaNotPositiveDefinite)
        );
    }

    proptest! {
        #![proptest_config(cfg(512))]

        #[test]
        fn every_vector_maps_to_a_fully_consistent_link(phi in prop::array::uniform11(-1.5..1.5_f64)) {
            let c = check_link(&theta_from_log_cholesky(&phi));
            prop_assert!(c.consistent(0.0), "{c:?}");
            prop_assert!(c.triangle_margin > 0.0 && c.pseudo_inertia_min > 0.0, "{c:?}");
        }

        #[test]
        fn jacobian_matches_finite_differences(phi in prop::array::uniform11(-1.5..1.5_f64)) {
            let err = fd_error(theta_from_log_cholesky, &jacobian(&phi), &phi);
            prop_assert!(err < 1e-7, "relative error {err}");
        }

        #[test]
        fn inverse_is_exact(phi in prop::array::uniform11(-1.5..1.5_f64)) {
            // A diffeomorphism: the parameters themselves come back (friction up to sign).
            let mut phi = phi;
            phi[10] = phi[10].abs();
            let back = log_cholesky_from_theta(&theta_from_log_cholesky(&phi)).unwrap();
            prop_assert!(close(&back, &phi, 1e-9), "{back:?} vs {phi:?}");
        }
    }
}
