//! The estimators, all on the streaming normal equations of the training samples
//! (`inertial_ident`, SPEC section 5).
//!
//! In: training [`Sample`]s, the arm's kinematics (known: only the 11 parameters per link
//! are identified) and the nominal parameters. Out: [`Estimates`].
//!
//! | estimator | call | prior toward the nominal model |
//! |---|---|---|
//! | OLS | `inertial_ident::ols::solve` | ridge on `theta`, `w = rel tr(A) / P` (rank deficiency only) |
//! | virtual parameters | `levenberg_marquardt::<Virtual>`, Gauss-Newton then full Newton; also full Newton from the log-Cholesky solution (below) | MAP: entropic, `gamma = sigma^2 / rho^2` |
//! | log-Cholesky | `levenberg_marquardt::<LogCholesky>` | the same MAP prior |
//! | gradient descent (comparison) | `gradient_descent::<Virtual>` | the same MAP prior |
//!
//! How many combinations are identifiable is reported: the numerical rank of the
//! column-equilibrated `Y^T Y` (`inertial_ident::ols::spectrum`).
//!
//! The prior of the consistent estimators is a MAP prior toward the nominal model (the
//! entropic divergence with per-link weight `gamma = sigma^2 / rho^2`, `sigma^2` the OLS
//! residual variance per torque sample, `rho` chosen on a validation trajectory from
//! [`Settings::prior_stds`]); the virtual-parameter fit has two starts (the nominal model and
//! the log-Cholesky solution, the lower objective wins: [`VirtualStart`]). Why the prior is
//! not a tiny regulariser and why the second start is needed: `firmware-sim/DESIGN.md`.
use super::samples::Sample;
use inertial_ident::chol::Square;
use inertial_ident::{
    chain_free, entropic_prior, flatten, gradient_descent, levenberg_marquardt, ols, ChainParams,
    Fit, FitOptions, FitPrior, FitReport, Inconsistent, LinkMap, LogCholesky, NormalEquations,
    Prior, Virtual, Workspace,
};
use rbd_dynamics::regressor::{regressor, Regressor};
use rbd_dynamics::{Data, Model};

/// Relative eigenvalue tolerance of the rank.
pub const RANK_TOL: f64 = 1e-10;

/// Weights and budgets of the estimators.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Relative prior weight: the OLS ridge, and the floor of the MAP prior's per-link weight.
    pub rel: f64,
    /// Start of the continuation path of the nonlinear fits.
    pub path_start: f64,
    /// Ratio between stages of the path.
    pub path_factor: f64,
    /// Options of each stage of the paths (Gauss-Newton: `second_order: false`).
    pub opts: FitOptions,
    /// Iterations of the full-Newton stage after the virtual-parameter path (0: none).
    pub newton_iterations: usize,
    /// Gradient-descent iterations (0: skip it).
    pub gd_iterations: usize,
    /// Candidate relative standard deviations `rho` of the nominal model, the MAP prior's
    /// width (the validation set picks one; without validation data, or with an empty grid or
    /// `rho = 0`, only `rel`).
    pub prior_stds: [f64; 4],
}

/// The normal equations of `samples`, and how many samples were refused as non-finite.
pub fn accumulate<const N: usize, const P: usize>(
    model: &Model<f64, N>,
    samples: &[Sample<N>],
) -> Result<(Box<NormalEquations<N, P>>, usize), String> {
    let mut ne = Box::new(NormalEquations::<N, P>::new().map_err(|e| format!("{e:?}"))?);
    let mut data = Data::new();
    let mut Y = Box::<Regressor<f64, N>>::default();
    let mut refused = 0;
    for s in samples {
        regressor(model, &mut data, &s.q, &s.qd, &s.qdd, &mut Y);
        if ne.add(&Y, &s.tau).is_err() {
            refused += 1;
        }
    }
    Ok((ne, refused))
}

/// Where the winning virtual-parameter fit started.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VirtualStart {
    /// The nominal model (Gauss-Newton path, then full Newton).
    Nominal,
    /// The log-Cholesky solution (full Newton).
    LogCholesky,
}

/// What the estimators returned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimates<const N: usize> {
    /// Regularised least squares.
    pub ols: ChainParams<N>,
    /// Virtual parameters: the better of [`Estimates::virt_nominal`] and the fit started at
    /// the log-Cholesky solution.
    pub virt: Fit<N>,
    /// Which start won.
    pub virt_start: VirtualStart,
    /// Virtual parameters started at the nominal model.
    pub virt_nominal: Fit<N>,
    /// Log-Cholesky, Levenberg-Marquardt along the path.
    pub log_chol: Fit<N>,
    /// Virtual parameters, gradient descent (if run).
    pub gd: Option<Fit<N>>,
    /// Identifiable combinations (of `P`).
    pub rank: usize,
    /// Condition number of the identifiable part of the equilibrated `Y^T Y`.
    pub condition: f64,
    /// Torque noise variance per sample and joint estimated from the OLS residual (N^2 m^2).
    pub noise_var: f64,
    /// The chosen `rho` (0: no validation data, `rel` only).
    pub prior_std: f64,
    /// Per candidate `rho`: the validation torque RMS (N m, over joints and samples) of the
    /// log-Cholesky MAP fit (NaN without validation data).
    pub validation: [(f64, f64); 4],
}

/// `sigma^2 = |Y theta_ols - tau|^2 / (n N - rank)`: the residual variance of the
/// least-squares fit, the noise level the MAP prior's weight is set against.
fn noise_variance<const N: usize, const P: usize>(
    ne: &NormalEquations<N, P>,
    theta_ols: &[f64; P],
    rank: usize,
) -> f64 {
    let dof = (ne.samples() * N).saturating_sub(rank).max(1);
    ne.residual_sq(theta_ols).max(0.0) / dof as f64
}

/// The MAP prior: the entropic divergence with per-link weight
/// `gamma_j = max(sigma^2 / rho^2, gamma_rel_j)` (module docs; `gamma_rel_j` the
/// data-relative weight `floor` of `inertial_ident::entropic_prior`), ridge on friction at `floor`.
fn map_prior<M: LinkMap, const N: usize, const P: usize>(
    ne: &NormalEquations<N, P>,
    v_nom: &ChainParams<N>,
    floor: f64,
    noise_var: f64,
    rho: f64,
) -> Result<FitPrior<N, P>, (usize, Inconsistent)> {
    let mut prior = entropic_prior::<M, N, P>(ne, v_nom, floor)?;
    let gamma_map = if rho > 0.0 { noise_var / (rho * rho) } else { 0.0 };
    if let Some(e) = prior.entropic.as_mut() {
        for g in e.gamma.iter_mut() {
            *g = g.max(gamma_map);
        }
    }
    Ok(prior)
}

/// Levenberg-Marquardt (Gauss-Newton model) from `v_nom` on the data plus the MAP prior,
/// along the continuation path of `inertial_ident::path` in the floor (`path_start` down to
/// `rel`): where the data is weak the MAP weight takes over and the later stages change
/// nothing; on noise-free data (`sigma ~ 0`) it is the plain path. Returns the fit and the
/// final prior.
fn map_fit<M: LinkMap, const N: usize, const P: usize>(
    ne: &NormalEquations<N, P>,
    v_nom: &ChainParams<N>,
    s: &Settings,
    noise_var: f64,
    rho: f64,
    ws: &mut Workspace<P>,
) -> Result<(Fit<N>, FitPrior<N, P>), (usize, Inconsistent)> {
    let valid = s.path_factor > 0.0 && s.path_factor < 1.0;
    let mut floor = if valid { s.path_start.max(s.rel) } else { s.rel };
    let mut prior = map_prior::<M, N, P>(ne, v_nom, floor, noise_var, rho)?;
    let mut fit = levenberg_marquardt::<M, N, P>(ne, &prior, v_nom, &s.opts, ws);
    while floor > s.rel {
        floor = (floor * s.path_factor).max(s.rel);
        prior = map_prior::<M, N, P>(ne, v_nom, floor, noise_var, rho)?;
        let mut next = levenberg_marquardt::<M, N, P>(ne, &prior, &fit.v, &s.opts, ws);
        next.report.iterations += fit.report.iterations;
        next.report.accepted += fit.report.accepted;
        next.report.initial_cost = fit.report.initial_cost;
        fit = next;
    }
    Ok((fit, prior))
}

/// Torque RMS of `theta` on `val` (over joints and samples).
fn rms<const N: usize, const P: usize>(val: &NormalEquations<N, P>, theta: &ChainParams<N>) -> f64 {
    (val.residual_sq(&flatten(theta)).max(0.0) / (val.samples() * N).max(1) as f64).sqrt()
}

/// Runs every estimator on `ne` with the prior centred at `nominal`; `val` (validation
/// samples' normal equations) selects the MAP prior's width.
pub fn estimate<const N: usize, const P: usize>(
    ne: &NormalEquations<N, P>,
    val: Option<&NormalEquations<N, P>>,
    nominal: &ChainParams<N>,
    s: &Settings,
) -> Result<Estimates<N>, String> {
    let mut work: Box<Square<P>> = Box::new([[0.0; P]; P]);
    let spectrum = ols::spectrum(ne, true, &mut work);
    let rank = spectrum.rank(RANK_TOL);
    let smallest = spectrum.values.get(P - rank.max(1)).copied().unwrap_or(f64::NAN);
    let condition = spectrum.max() / smallest;
    let ols = ols::solve(ne, &Prior::ridge(ne, nominal, s.rel), &mut work)
        .map_err(|e| format!("OLS: regularised normal equations not positive definite ({e:?})"))?;
    let noise_var = noise_variance(ne, &flatten(&ols), rank);
    let mut ws: Box<Workspace<P>> = Box::default();
    let failed = |what: &'static str| {
        move |(j, e): (usize, Inconsistent)| {
            format!("{what}: nominal link {} unusable: {e:?}", j + 1)
        }
    };
    let v_nom = chain_free::<Virtual, N>(nominal).map_err(failed("virtual parameters"))?;
    let l_nom = chain_free::<LogCholesky, N>(nominal).map_err(failed("log-Cholesky"))?;
    let mut validation = s.prior_stds.map(|rho| (rho, f64::NAN));
    let mut chosen: Option<(f64, Fit<N>)> = None;
    if let Some(val) = val.filter(|v| v.samples() > 0) {
        for (rho, score) in validation.iter_mut() {
            let (fit, _) = map_fit::<LogCholesky, N, P>(ne, &l_nom, s, noise_var, *rho, &mut ws)
                .map_err(failed("log-Cholesky"))?;
            *score = rms(val, &fit.theta);
            let best = chosen.as_ref().map_or(f64::INFINITY, |c| rms(val, &c.1.theta));
            if *score < best {
                chosen = Some((*rho, fit));
            }
        }
    }
    let prior_std = chosen.as_ref().map_or(0.0, |c| c.0);
    let (mut virt, virt_prior) =
        map_fit::<Virtual, N, P>(ne, &v_nom, s, noise_var, prior_std, &mut ws)
            .map_err(failed("virtual parameters"))?;
    if s.newton_iterations > 0 {
        let opts = FitOptions { max_iterations: s.newton_iterations, second_order: true, ..s.opts };
        let newton = levenberg_marquardt::<Virtual, N, P>(ne, &virt_prior, &virt.v, &opts, &mut ws);
        let report = FitReport {
            iterations: virt.report.iterations + newton.report.iterations,
            accepted: virt.report.accepted + newton.report.accepted,
            initial_cost: virt.report.initial_cost,
            ..newton.report
        };
        virt = Fit { report, ..newton };
    }
    let log_chol = match chosen {
        Some((_, fit)) => fit,
        None => {
            map_fit::<LogCholesky, N, P>(ne, &l_nom, s, noise_var, prior_std, &mut ws)
                .map_err(failed("log-Cholesky"))?
                .0
        }
    };
    let mut best = (virt, VirtualStart::Nominal);
    if let Ok(v_lc) = chain_free::<Virtual, N>(&log_chol.theta) {
        let budget = s.newton_iterations.max(s.opts.max_iterations);
        let opts = FitOptions { max_iterations: budget, second_order: true, ..s.opts };
        let from_lc = levenberg_marquardt::<Virtual, N, P>(ne, &virt_prior, &v_lc, &opts, &mut ws);
        if from_lc.report.cost < virt.report.cost {
            best = (from_lc, VirtualStart::LogCholesky);
        }
    }
    let gd = (s.gd_iterations > 0).then(|| {
        let opts = FitOptions { max_iterations: s.gd_iterations, ..s.opts };
        gradient_descent::<Virtual, N, P>(ne, &virt_prior, &v_nom, &opts)
    });
    let (virt_nominal, (virt, virt_start)) = (virt, best);
    Ok(Estimates {
        ols,
        virt,
        virt_start,
        virt_nominal,
        log_chol,
        gd,
        rank,
        condition,
        noise_var,
        prior_std,
        validation,
    })
}
