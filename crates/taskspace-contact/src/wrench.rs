//! The external wrench at the end effector from the residual, `w = (J^T)^+ r`, damped near
//! singular postures.
//!
//! In: the model, `q` (N, rad) and the residual `r` (N, N m) of [`crate::observer`]; the
//! damping (`taskspace_control::Damping`). Out: [`WrenchEstimate`] with
//! `w = [f; n]` (6), the force (N) and the moment about the end-effector origin (N m) that
//! the environment exerts on the end effector, world axes (the rows of
//! [`rbd_dynamics::jacobian`]), and whether damping was active.
//!
//! `r = J^T w` is solved in the least-squares sense,
//! `w = argmin |J^T w - r|^2 + lambda^2 |w|^2 = (J J^T + lambda^2 I)^-1 J r`, with the
//! damping rule of the controllers' pseudo-inverses (`taskspace_control::pinv`: Nakamura
//! and Hanafusa 1986): `lambda^2 = (1 - (s / eps)^2) lambda_max^2` below the estimate `s`
//! of `sigma_min(J)` reaching `eps`, zero above. On a redundant arm (`N > 6`) the part of
//! `r` in the null space of `J^T`, which no end-effector wrench produces (friction, model
//! error, a contact on an earlier link), is dropped; with `N < 6` some wrench directions
//! are unobservable and the damping keeps their estimate at zero. `None` if even the
//! damped Gram matrix does not factor (non-finite input, or `lambda_max = 0` at an exactly
//! singular posture).
use fpu_real::Real;
use nalgebra::{SVector, Vector6};
use rbd_dynamics::{jacobian, kinematics, Data, Model};
use taskspace_control::pinv::{gram, DampedCholesky};
use taskspace_control::Damping;

/// An end-effector wrench estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrenchEstimate<T: Real> {
    /// `[f; n]`: force (N) and moment about the end-effector origin (N m), world axes.
    pub w: Vector6<T>,
    /// Whether the posture was near-singular and the estimate damped.
    pub damped: bool,
}

/// The wrench at `q` that explains `r` (module docs). Leaves `data.J` and the poses.
pub fn ee_wrench<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    q: &SVector<T, N>,
    r: &SVector<T, N>,
    damping: &Damping<T>,
) -> Option<WrenchEstimate<T>> {
    kinematics::forward_kinematics(model, data, q);
    jacobian::ee_jacobian(model, data);
    let A = gram(&data.J);
    let f = DampedCholesky::factor(&A, damping)?;
    let w = f.solve(&(data.J * r));
    w.iter().all(|x| x.finite()).then_some(WrenchEstimate { w, damped: f.is_damped() })
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;
    use crate::test_util::{arm, posture};

    fn damping() -> Damping<f64> {
        Damping { eps: 0.02, lambda_max: 0.05 }
    }

    #[test]
    fn a_wrench_through_j_transpose_comes_back() {
        let model = arm::<f64>();
        let mut d = Data::new();
        for s in 0..5 {
            let q = posture::<f64>(s as f64);
            let w = Vector6::new(10.0, -5.0, 8.0, 1.0, -2.0, 0.5);
            let r = model_jt(&model, &q) * w;
            let est = ee_wrench(&model, &mut d, &q, &r, &damping()).unwrap();
            assert!(!est.damped);
            assert!((est.w - w).amax() < 1e-9, "{}", est.w - w);
        }
    }

    fn model_jt(model: &Model<f64, 7>, q: &SVector<f64, 7>) -> nalgebra::SMatrix<f64, 7, 6> {
        let mut d = Data::new();
        kinematics::forward_kinematics(model, &mut d, q);
        jacobian::ee_jacobian(model, &mut d);
        d.J.transpose()
    }

    #[test]
    fn a_singular_posture_is_damped_not_blown_up() {
        // Straight up: every joint's axis through the vertical line, J loses rank.
        let model = arm::<f64>();
        let q = SVector::<f64, 7>::zeros();
        let r = SVector::<f64, 7>::from_fn(|i, _| 0.1 * i as f64);
        let est = ee_wrench(&model, &mut Data::new(), &q, &r, &damping()).unwrap();
        assert!(est.damped);
        assert!(est.w.amax() < 1e4, "{}", est.w);
    }

    #[test]
    fn non_finite_residual_gives_none() {
        let model = arm::<f32>();
        let mut r = SVector::<f32, 7>::zeros();
        r[0] = f32::INFINITY;
        let d = Damping { eps: 0.02, lambda_max: 0.05 };
        assert!(ee_wrench(&model, &mut Data::new(), &posture(0.0), &r, &d).is_none());
    }
}
