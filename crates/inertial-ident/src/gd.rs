//! Plain gradient (steepest) descent on the same objective, as in the original work, kept
//! for comparison with [`crate::lm`].
//!
//! In/out as [`crate::lm::levenberg_marquardt`], without a workspace (no P x P matrix). Each
//! iteration steps along `-g` (see `objective.rs`) with the step length of the exact line
//! minimum of the Gauss-Newton model without the entropic term, `eta = g^T g / (g^T H g)`
//! (needs only `u = J g`: `g^T H g = u^T A u + sum w g^2`, so no Hessian is formed), halved until the actual
//! decrease is at least a quarter of the predicted one (Armijo-type backtracking, Nocedal &
//! Wright 2006, sec. 3.1). On the ill-conditioned identification problem it converges
//! linearly at a rate near `1 - 1/cond(H)`: thousands of iterations where
//! Levenberg-Marquardt needs tens, which is the point of the comparison.
use crate::fit::{jacobians, stacked_theta, Fit, FitOptions, LinkMap, Stop};
use crate::normal::NormalEquations;
use crate::objective::Objective;
use crate::prior::FitPrior;
use crate::stacked::{unflatten, ChainParams};
use crate::start::{start, Start};
use rbd_dynamics::params::PARAMS_PER_LINK;

/// Halvings of the step before giving up.
const MAX_HALVINGS: usize = 60;

/// Fits `v` by steepest descent.
pub fn gradient_descent<M: LinkMap, const N: usize, const P: usize>(
    ne: &NormalEquations<N, P>,
    prior: &FitPrior<N, P>,
    v0: &ChainParams<N>,
    opts: &FitOptions,
) -> Fit<N> {
    let obj = Objective { ne, prior };
    let Start { mut v, mut theta, mut r_data, mut r, mut report } = match start::<M, N, P>(&obj, v0)
    {
        Ok(s) => s,
        Err(fit) => return fit,
    };
    let energy = obj.energy();
    while report.iterations < opts.max_iterations {
        report.iterations += 1;
        let jac = jacobians::<M, N, P>(&v);
        let g = obj.gradient(&jac, &r, &v);
        let gg: f64 = g.iter().map(|x| x * x).sum();
        if gg == 0.0 {
            report.stop = Stop::Gradient;
            break;
        }
        // u = J g (block by block), then g^T H g = u^T A u + sum w g^2.
        let mut u = [0.0; P];
        for (j, Jj) in jac.iter().enumerate() {
            let g_j = &g[PARAMS_PER_LINK * j..PARAMS_PER_LINK * (j + 1)];
            let u_j = u.iter_mut().skip(PARAMS_PER_LINK * j).take(PARAMS_PER_LINK);
            for (u, row) in u_j.zip(Jj) {
                *u = row.iter().zip(g_j).map(|(J, g)| J * g).sum();
            }
        }
        let prior_curvature: f64 = g.iter().zip(&prior.ridge.w).map(|(g, w)| w * g * g).sum();
        let curvature = 2.0 * obj.quadratic(&u, &[0.0; P]) + prior_curvature;
        let mut eta = if curvature > 0.0 { gg / curvature } else { 1.0 };
        let mut accepted = None;
        for _ in 0..MAX_HALVINGS {
            let dv = g.map(|g| -eta * g);
            let mut v_new = v;
            for (x, d) in v_new.iter_mut().zip(&dv) {
                *x += d;
            }
            let theta_new = stacked_theta::<M, N, P>(&v_new);
            let change = obj.change(&theta, &r_data, &theta_new, &v, &dv);
            let predicted = eta * gg - 0.5 * eta * eta * curvature.max(0.0);
            let r_data_new = obj.data_residual(&theta_new);
            let r_new = obj.residual(&theta_new, &r_data_new);
            if let Some(r_new) = r_new {
                if change <= -0.25 * predicted && theta_new.iter().all(|x| x.is_finite()) {
                    accepted = Some((v_new, theta_new, r_data_new, r_new, change));
                    break;
                }
            }
            eta *= 0.5;
        }
        let Some((v_new, theta_new, r_data_new, r_new, change)) = accepted else {
            report.stop = Stop::Stalled;
            break;
        };
        v = v_new;
        theta = theta_new;
        r_data = r_data_new;
        r = r_new;
        report.accepted += 1;
        if -change <= opts.tol_cost * energy {
            report.stop = Stop::CostChange;
            break;
        }
    }
    report.cost = obj.value(&theta, &v);
    Fit { v: unflatten(&v), theta: unflatten(&theta), report }
}
