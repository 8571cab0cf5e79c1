//! Levenberg-Marquardt fit of free per-link parameters (virtual parameters or log-Cholesky)
//! to the normal equations (Madsen, Nielsen & Tingleff 2004, *Methods for non-linear least
//! squares problems*, alg. 3.16, with Marquardt's diagonal scaling).
//!
//! In: [`NormalEquations`], a [`FitPrior`] ([`crate::prior::free_ridge`] or
//! [`crate::prior::entropic_prior`]), a start `v0` (e.g. [`crate::fit::chain_free`] of a
//! nominal model), [`FitOptions`], a [`Workspace`]. Out: [`Fit`]. Usually called through
//! [`crate::path::fit_path`]. Each iteration solves `(H + mu D) dv = -g` (`H`, `g` of the
//! objective, see `objective.rs`, plus the map's second-order term if enabled; `D` the
//! diagonal of the Gauss-Newton part, floored at `1e-12` of its largest entry), accepts the
//! step when the
//! gain ratio `rho = (F(v) - F(v + dv)) / (L(0) - L(dv))` is positive, and updates the
//! damping by Nielsen's rule: `mu *= max(1/3, 1 - (2 rho - 1)^3)` on success,
//! `mu *= nu, nu *= 2` on failure (including a failed factorisation: with the second-order
//! term `H` may be indefinite, and more damping is then exactly what is needed). The
//! parameters are physically consistent after every step by construction of the map.
use crate::chol::{factor_in_place, mat_vec, solve_in_place, Square};
use crate::fit::{jacobians, stacked_theta, Fit, FitOptions, LinkMap, Stop, Workspace};
use crate::normal::NormalEquations;
use crate::objective::Objective;
use crate::prior::FitPrior;
use crate::stacked::{unflatten, ChainParams};
use crate::start::{start, Start};
use rbd_dynamics::params::PARAMS_PER_LINK;

/// Damping beyond which no decrease is to be expected any more.
const MU_MAX: f64 = 1e30;

fn inf_norm(x: &[f64]) -> f64 {
    x.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// The local model at `v`: gradient, Hessian (into `H`) and the damping scale `D`.
fn local_model<M: LinkMap, const N: usize, const P: usize>(
    obj: &Objective<'_, N, P>,
    v: &[f64; P],
    theta: &[f64; P],
    r: &[f64; P],
    second_order: bool,
    H: &mut Square<P>,
) -> ([f64; P], [f64; P]) {
    const K: usize = PARAMS_PER_LINK;
    let jac = jacobians::<M, N, P>(v);
    let g = obj.gradient(&jac, r, v);
    obj.hessian(&jac, theta, H);
    let h_max = (0..P).fold(0.0_f64, |m, p| m.max(H[p][p]));
    let mut D = [0.0; P];
    for (p, d) in D.iter_mut().enumerate() {
        *d = H[p][p].max(1e-12 * h_max).max(f64::MIN_POSITIVE);
    }
    if second_order {
        let (v_links, r_links) = (unflatten::<N, P>(v), unflatten::<N, P>(r));
        for (a, (v_a, r_a)) in v_links.iter().zip(&r_links).enumerate() {
            if let Some(C) = M::curvature(v_a, r_a) {
                for (k, row) in C.iter().enumerate() {
                    for (l, c) in row.iter().enumerate() {
                        H[K * a + k][K * a + l] += c;
                    }
                }
            }
        }
    }
    (g, D)
}

/// Fits `v` by Levenberg-Marquardt.
pub fn levenberg_marquardt<M: LinkMap, const N: usize, const P: usize>(
    ne: &NormalEquations<N, P>,
    prior: &FitPrior<N, P>,
    v0: &ChainParams<N>,
    opts: &FitOptions,
    ws: &mut Workspace<P>,
) -> Fit<N> {
    let obj = Objective { ne, prior };
    let Start { mut v, mut theta, mut r_data, r, mut report } = match start::<M, N, P>(&obj, v0) {
        Ok(s) => s,
        Err(fit) => return fit,
    };
    let (mut g, mut D) = local_model::<M, N, P>(&obj, &v, &theta, &r, opts.second_order, &mut ws.H);
    let (mut mu, mut nu) = (opts.damping.abs(), 2.0);
    let energy = obj.energy();
    while report.iterations < opts.max_iterations {
        report.iterations += 1;
        if g.iter().all(|&x| x == 0.0) {
            report.stop = Stop::Gradient;
            break;
        }
        ws.F = ws.H;
        for p in 0..P {
            ws.F[p][p] += mu * D[p];
        }
        let mut dv = g.map(|x| -x);
        let accepted = match factor_in_place(&mut ws.F) {
            Ok(()) => {
                solve_in_place(&ws.F, &mut dv);
                if inf_norm(&dv) <= opts.tol_step * (inf_norm(&v) + opts.tol_step) {
                    report.stop = Stop::Step;
                    break;
                }
                // L(0) - L(dv) = -g^T dv - 1/2 dv^T H dv.
                let Hdv = mat_vec(&ws.H, &dv);
                let predicted: f64 = (0..P).map(|p| -dv[p] * (g[p] + 0.5 * Hdv[p])).sum();
                let mut v_new = v;
                for (x, d) in v_new.iter_mut().zip(&dv) {
                    *x += d;
                }
                let theta_new = stacked_theta::<M, N, P>(&v_new);
                let change = obj.change(&theta, &r_data, &theta_new, &v, &dv);
                let rho = -change / predicted;
                // `rho > 0` is false for NaN (an overflowing exp, say): the step is refused.
                let finite = theta_new.iter().all(|x| x.is_finite());
                let r_data_new = obj.data_residual(&theta_new);
                let r_new = obj.residual(&theta_new, &r_data_new);
                match r_new {
                    Some(r_new) if rho > 0.0 && predicted > 0.0 && finite => {
                        Some((v_new, theta_new, r_data_new, r_new, change, rho))
                    }
                    _ => None,
                }
            }
            Err(_) => None,
        };
        match accepted {
            Some((v_new, theta_new, r_data_new, r_new, change, rho)) => {
                v = v_new;
                theta = theta_new;
                r_data = r_data_new;
                (g, D) =
                    local_model::<M, N, P>(&obj, &v, &theta, &r_new, opts.second_order, &mut ws.H);
                report.accepted += 1;
                let s = 2.0 * rho - 1.0;
                mu *= (1.0 / 3.0_f64).max(1.0 - s * s * s);
                nu = 2.0;
                if -change <= opts.tol_cost * energy {
                    report.stop = Stop::CostChange;
                    break;
                }
            }
            None => {
                mu *= nu;
                nu *= 2.0;
                if mu.is_nan() || mu >= MU_MAX {
                    report.stop = Stop::Stalled;
                    break;
                }
            }
        }
    }
    report.cost = obj.value(&theta, &v);
    Fit { v: unflatten(&v), theta: unflatten(&theta), report }
}
