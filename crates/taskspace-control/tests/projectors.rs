//! Projector identities of the rank-M forms in [`taskspace_control::nullspace`] and the solves of
//! [`taskspace_control::pinv`], on the built-in arm's `J` and `M` at random postures: the
//! matrices are assembled by applying the functions to unit vectors and compared with
//! dense explicit-inverse formulas.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]
mod common;

use common::*;
use nalgebra::{SMatrix, SVector};
use proptest::prelude::*;
use rbd_dynamics::Cholesky;
use taskspace_control::nullspace::{project, project_dyn, project_dyn_transpose};
use taskspace_control::pinv::{gram, pinv, pinv_mul, DampedCholesky, WeightedInverse};
use taskspace_control::Damping;

type M7 = SMatrix<f64, 7, 7>;

fn assemble(f: impl Fn(&V7) -> V7) -> M7 {
    let mut P = M7::zeros();
    for i in 0..7 {
        P.set_column(i, &f(&V7::from_fn(|k, _| if k == i { 1.0 } else { 0.0 })));
    }
    P
}

fn check<const M: usize>(q: &V7) -> Result<(), TestCaseError> {
    let model = sarcos();
    let D = Dense::<M>::at(&model, q, &V7::zeros());
    let damping = Damping { eps: 0.05, lambda_max: 0.05 };
    let A = DampedCholesky::factor(&gram(&D.J), &damping).unwrap();
    prop_assume!(!A.is_damped());
    let J = D.J;
    let tol = 1e-9;
    // Kinematic projector N = I - J+ J: N N = N, J N = 0, N = N^T, N = dense formula.
    let N = assemble(|x| project(&J, &A, x));
    prop_assert!((N * N - N).norm() < tol);
    prop_assert!((J * N).norm() < tol);
    prop_assert!((N - N.transpose()).norm() < tol);
    prop_assert!((N - D.P()).norm() < tol);
    let Jp = pinv(&J, &A);
    prop_assert!((Jp - D.pinv()).norm() < tol * D.pinv().norm());
    let x = SVector::<f64, M>::from_fn(|i, _| (i as f64) - 1.5);
    prop_assert!((pinv_mul(&J, &A, &x) - Jp * x).norm() < tol * x.norm());
    prop_assert!((J * Jp - SMatrix::<f64, M, M>::identity()).norm() < tol);

    // Dynamically consistent projectors: J (I - Jbar J) = 0, idempotent, the transpose
    // form is the transpose, J Jbar = I, and M-orthogonality (I - Jbar J)^T M Jbar = 0.
    let Mchol = Cholesky::factor(&D.M).unwrap();
    let W = WeightedInverse::new(&Mchol, &J, &A, &damping).unwrap();
    let Nd = assemble(|x| project_dyn(&J, &W.X, &W.B, x));
    let NdT = assemble(|t| project_dyn_transpose(&J, &W.X, &W.B, t));
    prop_assert!((J * Nd).norm() < tol);
    prop_assert!((Nd * Nd - Nd).norm() < tol);
    prop_assert!((NdT - Nd.transpose()).norm() < tol);
    let Jbar = D.jbar();
    prop_assert!((Nd - (M7::identity() - Jbar * J)).norm() < tol);
    let Jbar_x = W.jbar_mul(&x);
    prop_assert!((Jbar_x - Jbar * x).norm() < tol * (Jbar * x).norm().max(1.0));
    prop_assert!((J * Jbar_x - x).norm() < tol * x.norm());
    prop_assert!((Nd.transpose() * D.M * Jbar).norm() < tol * D.M.norm() * Jbar.norm());
    Ok(())
}

proptest! {
    #![proptest_config(prop_cfg(128))]

    #[test]
    fn projector_identities_m3(q in prop::array::uniform7(-2.5..2.5f64)) { check::<3>(&V7::from(q))?; }

    #[test]
    fn projector_identities_m6(q in prop::array::uniform7(-2.5..2.5f64)) { check::<6>(&V7::from(q))?; }
}
