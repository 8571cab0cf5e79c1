//! The streaming normal equations against the batch (stacked-regressor) computation, and the
//! rank and regularised solve against an SVD of the stacked regressor.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
#![allow(non_snake_case)]

#[allow(dead_code)]
mod common;

use common::{accumulate, samples, truth, Sample, N, P};
use inertial_ident::{flatten, ols, unflatten, NormalEquations, Prior};
use nalgebra::{DMatrix, DVector};

/// The stacked regressor (7 S x 77) and torques of a sample set.
fn stack(s: &[Sample]) -> (DMatrix<f64>, DVector<f64>) {
    let mut Y = DMatrix::zeros(N * s.len(), P);
    let mut tau = DVector::zeros(N * s.len());
    for (n, sample) in s.iter().enumerate() {
        for i in 0..N {
            let row: [f64; P] = flatten(&sample.Y.Y[i]);
            for (p, y) in row.iter().enumerate() {
                Y[(N * n + i, p)] = *y;
            }
            tau[N * n + i] = sample.tau[i];
        }
    }
    (Y, tau)
}

fn max_abs(x: impl Iterator<Item = f64>) -> f64 {
    x.fold(0.0, |m, v| m.max(v.abs()))
}

#[test]
fn streaming_sums_equal_the_batch_products() {
    let s = samples(60, 1);
    let ne = accumulate(&s);
    let (Y, tau) = stack(&s);
    let A = Y.transpose() * &Y;
    let b = Y.transpose() * &tau;
    let scale = max_abs(A.iter().copied());
    let err_A = max_abs(
        (0..P).flat_map(|p| (0..P).map(move |q| (p, q))).map(|(p, q)| ne.A()[p][q] - A[(p, q)]),
    );
    let err_b = max_abs((0..P).map(|p| ne.b()[p] - b[p]));
    println!("|A - Y^T Y| = {err_A:.2e} of {scale:.2e}, |b - Y^T tau| = {err_b:.2e}");
    assert!(err_A <= 1e-13 * scale);
    assert!(err_b <= 1e-13 * max_abs(b.iter().copied()));
    assert!((ne.tau_sq() - tau.norm_squared()).abs() <= 1e-13 * ne.tau_sq());
    assert_eq!(ne.samples(), 60);
    // Merging two halves gives the same sums.
    let mut half = accumulate(&s[..25]);
    half.merge(&accumulate(&s[25..]));
    let err = max_abs(
        (0..P)
            .flat_map(|p| (0..P).map(move |q| (p, q)))
            .map(|(p, q)| half.A()[p][q] - ne.A()[p][q]),
    );
    assert!(err <= 1e-13 * scale);
}

#[test]
fn regularised_solve_equals_the_batch_least_squares_solution() {
    let s = samples(60, 2);
    let ne = accumulate(&s);
    let nominal = common::perturbed(3);
    let prior = Prior::ridge(&ne, &nominal, 1e-6);
    let mut work = [[0.0; P]; P];
    let theta = flatten::<N, P>(&ols::solve(&ne, &prior, &mut work).unwrap());
    // Batch: min |[Y; sqrt(w) 1] theta - [tau; sqrt(w) theta_nom]| by SVD.
    let (Y, tau) = stack(&s);
    let rows = Y.nrows();
    let mut Ya = DMatrix::zeros(rows + P, P);
    let mut ta = DVector::zeros(rows + P);
    Ya.rows_mut(0, rows).copy_from(&Y);
    ta.rows_mut(0, rows).copy_from(&tau);
    for p in 0..P {
        Ya[(rows + p, p)] = prior.w[p].sqrt();
        ta[rows + p] = prior.w[p].sqrt() * prior.nominal[p];
    }
    let batch = Ya.svd(true, true).solve(&ta, 0.0).unwrap();
    let err = max_abs((0..P).map(|p| theta[p] - batch[p]));
    let size = max_abs(batch.iter().copied());
    println!("|theta_stream - theta_batch| = {err:.2e} of {size:.2e}");
    assert!(err <= 1e-8 * size);
    // Plain OLS on this rank-deficient problem is refused, not returned as garbage.
    assert!(ols::solve(&ne, &Prior::none(), &mut work).is_err());
}

#[test]
fn rank_matches_the_svd_of_the_stacked_regressor() {
    let s = samples(80, 4);
    let ne = accumulate(&s);
    let mut work = [[0.0; P]; P];
    let e = ols::spectrum(&ne, true, &mut work);
    assert!(e.converged);
    // Reference: singular values of the column-equilibrated stacked regressor.
    let (mut Y, _) = stack(&s);
    for p in 0..P {
        let d = ne.A()[p][p];
        let scale = if d > 0.0 { 1.0 / d.sqrt() } else { 0.0 };
        Y.column_mut(p).scale_mut(scale);
    }
    let mut sv: Vec<f64> = Y.singular_values().iter().map(|s| s * s).collect();
    sv.sort_by(f64::total_cmp);
    let err = max_abs(e.values.iter().zip(&sv).map(|(a, b)| a - b));
    let rank = e.rank(1e-10);
    let reference = sv.iter().filter(|&&x| x > 1e-10 * sv[P - 1]).count();
    println!("rank {rank} of {P} (SVD: {reference}); eigenvalues {:.2e} .. {:.2e}; around the gap: {:.2e} | {:.2e}; error {err:.2e}",
        e.min(), e.max(), e.values[P - rank - 1], e.values[P - rank]);
    assert_eq!(rank, reference);
    assert!(rank < P && rank > 40, "rank {rank}");
    assert!(err <= 1e-12 * e.max());
    // A clear gap: the unidentifiable directions are at rounding level.
    assert!(e.values[P - rank - 1] < 1e-12 * e.max() && e.values[P - rank] > 1e-7 * e.max());
}

#[test]
fn refuses_bad_sizes_and_non_finite_samples() {
    assert!(NormalEquations::<7, 70>::new().is_err());
    let s = samples(3, 5);
    let mut ne = accumulate(&s);
    let before = ne.clone();
    let mut tau = s[0].tau;
    tau[3] = f64::NAN;
    assert!(ne.add(&s[0].Y, &tau).is_err());
    let mut Y = s[0].Y;
    Y.Y[2][4][1] = f64::INFINITY;
    assert!(ne.add(&Y, &s[0].tau).is_err());
    assert_eq!(ne, before);
    // residual_sq of the truth is zero up to the cancellation it documents.
    let r = ne.residual_sq(&flatten(&truth()));
    assert!(r.abs() <= 1e-12 * ne.tau_sq(), "{r}");
    let _ = unflatten::<N, P>(&[0.0; P]);
}
