//! End to end on noise-free data from a known 7-DOF model: every estimator reproduces the
//! held-out torques to near machine precision, and the consistent ones return consistent
//! parameters from starts perturbed by up to 50 %.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
#![allow(non_snake_case)]

#[allow(dead_code)]
mod common;

use common::{
    accumulate, cfg, fourier_samples, model, perturbed, relative_rms, samples, truth, Rng, N, P,
};
use inertial_ident::{
    chain_free, check_link, check_mass_matrix, fit_path, free_ridge, gradient_descent,
    levenberg_marquardt, model_params, ols, with_params, ChainParams, Fit, FitOptions, LinkMap,
    LogCholesky, Method, NormalEquations, Path, Prior, PriorKind, Stop, Virtual, Workspace,
};
use proptest::prelude::*;
use rbd_dynamics::Data;

/// Relative ridge weight of the OLS prior toward the nominal model.
const RIDGE: f64 = 1e-10;

/// Every link positive (`m > 0`, `I_com > 0`, `d >= 0`), and with `full` the triangle
/// inequalities too.
fn consistent(theta: &ChainParams<N>, full: bool) -> bool {
    theta.iter().all(|t| {
        let c = check_link(t);
        if full {
            // A computed eigenvalue is exact only to rounding of the largest one: a fit that
            // ends on the boundary (weak prior, noisy data) may show -1e-20 for an exact zero.
            c.consistent(0.0) && c.pseudo_inertia_min >= -1e-12 * c.com_inertia_max
        } else {
            c.positive()
        }
    })
}

fn fit<M: LinkMap>(
    ne: &NormalEquations<N, P>,
    nominal: &ChainParams<N>,
    kind: PriorKind,
) -> Fit<N> {
    let v_nom = chain_free::<M, N>(nominal).unwrap();
    let mut ws = Workspace::<P>::new();
    let opts = FitOptions::default();
    let method = Method::LevenbergMarquardt;
    fit_path::<M, N, P>(ne, &v_nom, kind, &Path::default(), method, &opts, &mut ws).unwrap()
}

#[test]
fn ols_recovers_the_torques_and_fixes_the_rest_at_the_nominal() {
    let train = samples(80, 10);
    let test = samples(50, 11);
    let ne = accumulate(&train);
    let nominal = perturbed(12);
    let mut work = [[0.0; P]; P];
    let theta = ols::solve(&ne, &Prior::ridge(&ne, &nominal, RIDGE), &mut work).unwrap();
    let rms = relative_rms(&test, &theta);
    let rms_nominal = relative_rms(&test, &nominal);
    println!("OLS: held-out relative torque RMS {rms:.2e} (nominal {rms_nominal:.2e})");
    assert!(rms < 1e-8, "{rms}");
    assert!(rms_nominal > 1e-2);
    // The first link's mass is invisible (its joint cannot lift it): it stays nominal.
    assert!((theta[0][0] - nominal[0][0]).abs() < 1e-6 * nominal[0][0]);
    assert!((theta[0][0] - truth()[0][0]).abs() > 1e-3);
    // ... and the combination with the nominal's invisible parts is not consistent here,
    // which is why the fits do not use this prior.
    assert!(!consistent(&theta, true));
}

#[test]
fn virtual_parameter_fit_recovers_the_torques() {
    let (train, test) = (samples(80, 21), samples(50, 22));
    let f = fit::<Virtual>(&accumulate(&train), &perturbed(20), PriorKind::Ridge);
    let rms = relative_rms(&test, &f.theta);
    println!("virtual LM: held-out relative RMS {rms:.2e}, {:?}", f.report);
    assert!(rms < 1e-8, "{rms}");
    assert!(consistent(&f.theta, false));
    assert_eq!(f.report.stop, Stop::CostChange);
}

#[test]
fn log_cholesky_fit_recovers_the_torques() {
    let (train, test) = (samples(80, 31), samples(50, 32));
    let f = fit::<LogCholesky>(&accumulate(&train), &perturbed(30), PriorKind::Entropic);
    let rms = relative_rms(&test, &f.theta);
    println!("log-Cholesky LM: held-out relative RMS {rms:.2e}, {:?}", f.report);
    assert!(rms < 1e-8, "{rms}");
    assert!(consistent(&f.theta, true));
    assert_eq!(f.report.stop, Stop::CostChange);
}

#[test]
fn a_fourier_trajectory_excites_every_identifiable_combination() {
    let ne = accumulate(&fourier_samples(100, 50));
    let test = samples(50, 51);
    let mut work = [[0.0; P]; P];
    let rank = ols::spectrum(&ne, true, &mut work).rank(1e-10);
    let theta = ols::solve(&ne, &Prior::ridge(&ne, &perturbed(52), RIDGE), &mut work).unwrap();
    let lc = fit::<LogCholesky>(&ne, &perturbed(52), PriorKind::Entropic);
    let (rms_ols, rms_lc) = (relative_rms(&test, &theta), relative_rms(&test, &lc.theta));
    println!("Fourier excitation: rank {rank}, held-out (random states) RMS OLS {rms_ols:.2e}, log-Cholesky {rms_lc:.2e}");
    assert_eq!(rank, 52);
    assert!(rms_ols < 1e-8 && rms_lc < 1e-8);
    assert!(consistent(&lc.theta, true));
}

#[test]
fn gradient_descent_descends_but_slowly() {
    let (train, test) = (samples(80, 41), samples(50, 42));
    let ne = accumulate(&train);
    let v_nom = chain_free::<Virtual, N>(&perturbed(40)).unwrap();
    let prior = free_ridge::<Virtual, N, P>(&ne, &v_nom, 1e-10);
    let opts = FitOptions { max_iterations: 100, ..FitOptions::default() };
    let gd = gradient_descent::<Virtual, N, P>(&ne, &prior, &v_nom, &opts);
    let mut ws = Workspace::<P>::new();
    let lm = levenberg_marquardt::<Virtual, N, P>(&ne, &prior, &v_nom, &opts, &mut ws);
    let (rms_gd, rms_lm) = (relative_rms(&test, &gd.theta), relative_rms(&test, &lm.theta));
    let rms_nominal = relative_rms(&test, &chain_theta_of(&v_nom));
    println!(
        "100 iterations: gradient descent {rms_gd:.2e}, LM {rms_lm:.2e}, start {rms_nominal:.2e}"
    );
    assert_eq!(gd.report.accepted, gd.report.iterations, "every step must descend");
    assert!(gd.report.cost < 0.1 * gd.report.initial_cost);
    assert!(consistent(&gd.theta, false));
    assert!(rms_gd < rms_nominal && rms_gd > 1e3 * rms_lm);
}

fn chain_theta_of(v: &ChainParams<N>) -> ChainParams<N> {
    inertial_ident::chain_theta::<Virtual, N>(v)
}

#[test]
fn mass_matrix_check_tells_consistent_from_inconsistent_models() {
    let m = model();
    let mut data = Data::<f64, N>::default();
    let mut rng = Rng(7);
    let postures: Vec<_> = (0..500).map(|_| rng.vector(2.5)).collect();
    let good = check_mass_matrix(&m, &mut data, postures.iter().copied());
    assert_eq!((good.postures, good.not_positive_definite), (500, 0));
    assert!(good.min_eigenvalue > 0.0);
    // Round trip through the stacked parameters leaves the model's dynamics unchanged.
    let same = with_params(&m, &model_params(&m));
    assert_eq!(check_mass_matrix(&same, &mut data, postures.iter().copied()), good);
    // A wrist link with negative mass and inertia makes M(q) indefinite somewhere.
    let mut theta = truth();
    theta[6] = theta[6].map(|x| -20.0 * x);
    let bad = check_mass_matrix(&with_params(&m, &theta), &mut data, postures.iter().copied());
    println!("M(q): true model min eigenvalue {:.3e}; broken model {bad:?}", good.min_eigenvalue);
    assert!(bad.not_positive_definite > 0 && bad.min_eigenvalue < 0.0);
    assert!(!consistent(&theta, false));
}

#[test]
fn with_noise_ols_goes_indefinite_and_the_consistent_fits_do_not() {
    // Torque noise of about 0.5 N m (sum of 12 uniforms): OLS fits the noise into the
    // weakly excited directions.
    let mut train = samples(120, 60);
    let mut rng = Rng(61);
    for s in train.iter_mut() {
        for t in s.tau.iter_mut() {
            *t += 0.5 * ((0..12).map(|_| rng.uniform()).sum::<f64>() - 6.0);
        }
    }
    let test = samples(50, 62);
    let ne = accumulate(&train);
    let nominal = perturbed(63);
    let mut work = [[0.0; P]; P];
    let theta_ols = ols::solve(&ne, &Prior::ridge(&ne, &nominal, RIDGE), &mut work).unwrap();
    // A short budget (30 iterations per stage) keeps the test fast; consistency holds at
    // every iterate anyway.
    let opts = FitOptions { max_iterations: 30, ..FitOptions::default() };
    let mut ws = Workspace::<P>::new();
    let (lm, path) = (Method::LevenbergMarquardt, Path::default());
    let v_nom = chain_free::<Virtual, N>(&nominal).unwrap();
    let v = fit_path::<Virtual, N, P>(&ne, &v_nom, PriorKind::Ridge, &path, lm, &opts, &mut ws);
    let l_nom = chain_free::<LogCholesky, N>(&nominal).unwrap();
    let lc =
        fit_path::<LogCholesky, N, P>(&ne, &l_nom, PriorKind::Entropic, &path, lm, &opts, &mut ws);
    let (v, lc) = (v.unwrap().theta, lc.unwrap().theta);
    let m = model();
    let mut data = Data::<f64, N>::default();
    let mut rng = Rng(64);
    let postures: Vec<_> = (0..300).map(|_| rng.vector(2.5)).collect();
    let mut check = |t: &ChainParams<N>| {
        check_mass_matrix(&with_params(&m, t), &mut data, postures.iter().copied())
    };
    let (m_ols, m_v, m_lc) = (check(&theta_ols), check(&v), check(&lc));
    let rms = [&theta_ols, &v, &lc].map(|t| relative_rms(&test, t));
    println!(
        "noisy data: held-out RMS OLS {:.3e}, virtual {:.3e}, log-Cholesky {:.3e}",
        rms[0], rms[1], rms[2]
    );
    println!(
        "min eig M(q): OLS {:.2e} ({} of 300 indefinite), virtual {:.2e}, log-Cholesky {:.2e}",
        m_ols.min_eigenvalue, m_ols.not_positive_definite, m_v.min_eigenvalue, m_lc.min_eigenvalue
    );
    assert!(m_ols.not_positive_definite > 0, "the failure the identification is about");
    assert!(v.iter().all(|t| check_link(t).semidefinite(1e-12)));
    assert!(consistent(&lc, true));
    assert_eq!((m_v.not_positive_definite, m_lc.not_positive_definite), (0, 0));
    assert!(rms[1] < 1.1 * rms[0] && rms[2] < 1.1 * rms[0]);
}

proptest! {
    #![proptest_config(cfg(2))]

    #[test]
    fn consistent_fits_converge_from_perturbed_starts(seed in 100_u64..1_000_000) {
        let (train, test) = (samples(80, seed), samples(50, seed + 1));
        let ne = accumulate(&train);
        let nominal = perturbed(seed + 2);
        let v = fit::<Virtual>(&ne, &nominal, PriorKind::Ridge);
        let lc = fit::<LogCholesky>(&ne, &nominal, PriorKind::Entropic);
        let (rms_v, rms_lc) = (relative_rms(&test, &v.theta), relative_rms(&test, &lc.theta));
        println!("seed {seed}: virtual {rms_v:.2e} ({} it), log-Cholesky {rms_lc:.2e} ({} it)",
            v.report.iterations, lc.report.iterations);
        prop_assert!(rms_v < 1e-8 && rms_lc < 1e-8);
        prop_assert!(consistent(&v.theta, false) && consistent(&lc.theta, true));
    }
}
