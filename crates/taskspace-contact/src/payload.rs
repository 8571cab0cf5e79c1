//! Payload estimation: mass and centre of mass of an unknown load at the end effector, by
//! least squares on its gravity wrench at rest in several postures.
//!
//! In, per posture: the end-effector rotation `oR_ee` (end effector to world), gravity `g`
//! (m/s^2, world) and the wrench `w = [f; n]` (N, N m; world axes, moment about the
//! end-effector origin) that the load exerts, i.e. [`crate::wrench::ee_wrench`] of the
//! observer's residual once the arm is at rest and the residual has settled (at rest the
//! residual is `tau_ext + dg(q)`: the load's gravity and the model's own gravity error).
//! Out: [`Payload`]: mass `m` (kg), centre of mass `c` (m, end-effector frame) and the RMS
//! misfit of the wrenches (N and N m mixed, as the fit weights them).
//!
//! Model, linear in `theta = [m, m c]` (the gravity part of the inertial parameters of
//! C. G. Atkeson, C. H. An, J. M. Hollerbach, "Estimation of inertial parameters of
//! manipulator loads and links", IJRR 5(3), 1986):
//!
//! ```text
//! f = m g,   n = (oR_ee c) x m g = -[g]x oR_ee (m c),   w = B(oR_ee, g) theta,
//! B = [[g, 0], [0, -[g]x oR_ee]]  (6 x 4)
//! ```
//!
//! The normal equations `sum B^T B`, `sum B^T w` are accumulated posture by posture (4 x 4
//! and 4, no storage of samples) and solved by Cholesky. One posture sees only the part
//! of `c` across gravity; [`PayloadEstimator::estimate`] refuses the fit unless the
//! directions of gravity in the end-effector frame have spread enough: the smallest
//! eigenvalue of `I - mean(g_ee g_ee^T) / |g|^2` at least [`MIN_SPREAD`] (0.05: two
//! postures whose gravity directions differ by 26 degrees or more).
use crate::NonFinite;
use fpu_real::Real;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector6};
use rbd_dynamics::Cholesky;

/// Smallest accepted eigenvalue of `I - mean(g_ee g_ee^T) / |g|^2` (module docs).
pub const MIN_SPREAD: f64 = 0.05;

/// An estimated load.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Payload<T: Real> {
    /// Mass (kg).
    pub mass: T,
    /// Centre of mass in the end-effector frame (m).
    pub com: Vector3<T>,
    /// RMS misfit of the wrenches over the postures and the 6 rows.
    pub rms_misfit: T,
}

impl<T: Real> Payload<T> {
    /// The wrench `[f; n]` the load exerts under gravity `g` at the end-effector rotation
    /// `oR_ee` (the model of the module docs).
    pub fn gravity_wrench(&self, oR_ee: &Matrix3<T>, g: &Vector3<T>) -> Vector6<T> {
        let f = g * self.mass;
        let n = (oR_ee * self.com).cross(&f);
        Vector6::new(f.x, f.y, f.z, n.x, n.y, n.z)
    }
}

/// Why no payload was estimated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PayloadError {
    /// Fewer than two postures.
    TooFewPostures,
    /// Gravity did not change direction enough in the end-effector frame (module docs);
    /// the value is the smallest eigenvalue found.
    PoorlyExcited(f64),
    /// The estimated mass is below the given minimum (kg): no load, or not one the
    /// residual resolves; the value is the estimate.
    MassBelowMinimum(f64),
}

/// The accumulated normal equations of the fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PayloadEstimator<T: Real> {
    A: SMatrix<T, 4, 4>,
    b: SVector<T, 4>,
    ww: T,
    spread: Matrix3<T>,
    postures: u32,
}

impl<T: Real> Default for PayloadEstimator<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real> PayloadEstimator<T> {
    /// No postures yet.
    pub fn new() -> Self {
        let z = T::zero();
        Self {
            A: SMatrix::zeros(),
            b: SVector::zeros(),
            ww: z,
            spread: Matrix3::zeros(),
            postures: 0,
        }
    }

    /// Postures added.
    pub fn postures(&self) -> u32 {
        self.postures
    }

    /// Adds one posture's wrench `w` at the rotation `oR_ee` under gravity `g` (module
    /// docs); non-finite input (or a zero `g`) is refused and adds nothing.
    pub fn add(
        &mut self,
        oR_ee: &Matrix3<T>,
        g: &Vector3<T>,
        w: &Vector6<T>,
    ) -> Result<(), NonFinite> {
        let ok = oR_ee.iter().chain(g.iter()).chain(w.iter()).all(|x| x.finite());
        let g2 = g.norm_squared();
        if !ok || !g2.positive_finite() {
            return Err(NonFinite);
        }
        let mut B = SMatrix::<T, 6, 4>::zeros();
        B.fixed_view_mut::<3, 1>(0, 0).copy_from(g);
        let gx = spatial_algebra::skew(g);
        B.fixed_view_mut::<3, 3>(3, 1).copy_from(&(-(gx * oR_ee)));
        self.A += B.tr_mul(&B);
        self.b += B.tr_mul(w);
        self.ww += w.norm_squared();
        let g_ee = oR_ee.tr_mul(g);
        self.spread += g_ee * g_ee.transpose() / g2;
        self.postures = self.postures.saturating_add(1);
        Ok(())
    }

    /// The least-squares load, refused (see [`PayloadError`]) with fewer than two
    /// postures, a poor spread of gravity directions, or a mass below `min_mass` (kg).
    pub fn estimate(&self, min_mass: T) -> Result<Payload<T>, PayloadError> {
        if self.postures < 2 {
            return Err(PayloadError::TooFewPostures);
        }
        let k = T::from_count(self.postures);
        let G = Matrix3::identity() - self.spread / k;
        let lambda = G
            .try_symmetric_eigen(T::c(1e-12), 200)
            .map_or(T::zero(), |e| e.eigenvalues.iter().fold(T::one(), |m, &l| m.min(l)));
        if !(lambda >= T::c(MIN_SPREAD)) {
            return Err(PayloadError::PoorlyExcited(lambda.f64()));
        }
        let chol = Cholesky::factor(&self.A).map_err(|_| PayloadError::PoorlyExcited(0.0))?;
        let theta = chol.solve(&self.b);
        let mass = theta[0];
        if !(mass >= min_mass && mass.positive_finite()) {
            return Err(PayloadError::MassBelowMinimum(mass.f64()));
        }
        let com = Vector3::new(theta[1], theta[2], theta[3]) / mass;
        // |B theta - w|^2 summed = ww - 2 theta.b + theta^T A theta.
        let sse = self.ww - theta.dot(&self.b) * T::c(2.0) + theta.dot(&(self.A * theta));
        let rms_misfit = (sse.max(T::zero()) / (k * T::c(6.0))).root();
        Ok(Payload { mass, com, rms_misfit })
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    fn load() -> Payload<f64> {
        Payload { mass: 1.0, com: Vector3::new(0.03, -0.02, 0.08), rms_misfit: 0.0 }
    }

    fn rot(s: f64) -> Matrix3<f64> {
        *Rotation3::from_euler_angles(0.7 * s, -0.4 * s + 0.2, 1.1 * s).matrix()
    }

    #[test]
    fn exact_wrenches_give_the_load_back() {
        let g = Vector3::new(0.0, 0.0, -9.81);
        let mut e = PayloadEstimator::new();
        for s in 0..4 {
            let R = rot(s as f64);
            e.add(&R, &g, &load().gravity_wrench(&R, &g)).unwrap();
        }
        let p = e.estimate(0.05).unwrap();
        assert!((p.mass - 1.0).abs() < 1e-12);
        assert!((p.com - load().com).amax() < 1e-12);
        assert!(p.rms_misfit < 1e-9);
    }

    #[test]
    fn one_orientation_is_refused_and_so_is_no_load() {
        let g = Vector3::new(0.0, 0.0, -9.81);
        let mut e = PayloadEstimator::new();
        let R = rot(1.0);
        e.add(&R, &g, &load().gravity_wrench(&R, &g)).unwrap();
        assert_eq!(e.estimate(0.05), Err(PayloadError::TooFewPostures));
        // Same orientation, turned about gravity: still only the part across gravity.
        let R2 = Rotation3::from_axis_angle(&Vector3::z_axis(), 0.01).matrix() * R;
        e.add(&R2, &g, &load().gravity_wrench(&R2, &g)).unwrap();
        assert!(matches!(e.estimate(0.05), Err(PayloadError::PoorlyExcited(_))));
        let mut e = PayloadEstimator::new();
        for s in 0..3 {
            e.add(&rot(s as f64), &g, &Vector6::zeros()).unwrap();
        }
        assert!(matches!(e.estimate(0.05), Err(PayloadError::MassBelowMinimum(_))));
        assert_eq!(e.add(&R, &Vector3::zeros(), &Vector6::zeros()), Err(NonFinite));
    }
}
