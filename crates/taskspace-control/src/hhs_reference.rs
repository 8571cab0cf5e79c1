//! Test: controller 3 against the version it replaced, torques compared bit by bit.
//!
//! In: the built-in arm (generic model and generated code), seeded random states (7 joints,
//! rad, rad/s) and task references `y` (M). Out: pass if [`c3`] and the reference below (two
//! solves with `A = J J^T` per tick and `J+ u` formed twice, where [`c3`] shares one) give
//! the same `to_bits` of every torque, `f64` and `f32`, `M = 3` and `6`, analytic and
//! numerical derivatives, damped and undamped postures, posture and combined objectives.
//! No reference: the reference is this project's earlier code (SPEC sec. 3).
#![allow(clippy::unwrap_used)]
use crate::config::{Config, Derivatives};
use crate::hhs::{c3, HhsState};
use crate::joint;
use crate::law::LawInput;
use crate::limits_objective::{JointLimits, NullObjective};
use crate::margin::LoopTiming;
use crate::nullspace::{h, h_dot, project, Objective};
use crate::pinv::{gram, pinv, pinv_mul, DampedCholesky, WeightedInverse};
use crate::task::top_rows;
use crate::velocity::VelocityState;
use fpu_real::Real;
use nalgebra::{SMatrix, SVector};
use rbd_dynamics::generated::SarcosMasterArm;
use rbd_dynamics::robots::SARCOS_MASTER_ARM;
use rbd_dynamics::{Cholesky, Data, Dynamics, Model};

/// Controller 3 before one solve was shared: `pinv_mul(J, A, u)` solves again.
fn c3_reference<T: Real, const N: usize, const M: usize, D: Dynamics<T, N>>(
    x: &mut LawInput<T, N, M, D>,
    y: &SVector<T, M>,
) -> SVector<T, N> {
    let (cfg, J, A, q, qd, dt) = (x.cfg, x.J, x.A, x.q, x.qd, x.dt);
    let r = h(&x.objective, q) - qd;
    let u = J * r;
    let (Jdot, dJpinv_u) = match cfg.hhs_derivatives {
        Derivatives::Analytic => {
            let Jdot: SMatrix<T, M, N> = top_rows(&x.dynamics.jacobian_dot(x.data, q, qd));
            let a = A.solve(&u);
            let Jdot_T_a = Jdot.tr_mul(&a);
            let Adot_a = Jdot * J.tr_mul(&a) + J * Jdot_T_a;
            (Jdot, Jdot_T_a - pinv_mul(J, A, &Adot_a))
        }
        Derivatives::Numerical => {
            let Jdot = x.hhs.jac.update(J, dt, cfg.cutoff_hz);
            let dJpinv = x.hhs.jpinv.update(&pinv(J, A), dt, cfg.cutoff_hz);
            (Jdot, dJpinv * u)
        }
    };
    let coupling = pinv_mul(J, A, &(Jdot * pinv_mul(J, A, &u))) + dJpinv_u;
    let e_N = project(J, A, &r);
    let phi_N = project(J, A, &(h_dot(&x.objective, q, qd) + e_N * cfg.null.kn)) - coupling;
    joint::torque(x.data, &(pinv_mul(J, A, y) + phi_N))
}

/// Ticks along a seeded random walk (every third posture with the elbow straight, where
/// `J J^T` is damped); the two laws' torques compared bit by bit. Returns how many
/// ticks were damped and how many not.
fn compare<T: Real, const M: usize, D: Dynamics<T, 7>>(
    dynamics: &D,
    derivatives: Derivatives,
    kind: NullObjective,
) -> (usize, usize) {
    let c = |x: f64| T::c(x);
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut uniform = |lo: f64, hi: f64| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        c(lo + (hi - lo) * (seed >> 11) as f64 / (1u64 << 53) as f64)
    };
    let q0 = SVector::<T, 7>::from_fn(|i, _| c([0.6, 0.3, 0.0, 1.6, 0.0, 0.2, 0.0][i]));
    let mut cfg = Config::high(dynamics.model(), &q0, &LoopTiming::builtin_hydraulic());
    cfg.hhs_derivatives = derivatives;
    let lo = q0.map(|v| v - c(1.0));
    let limits = JointLimits::from_limits(&lo, &q0.map(|v| v + c(1.0)), &cfg.null.kw).unwrap();
    let objective = Objective { null: &cfg.null, kind, limits: &limits };
    let (mut s_new, mut s_ref) = (HhsState::new(), HhsState::new());
    let (mut vel, mass, W) =
        (VelocityState::new(&q0, &q0), Cholesky::default(), WeightedInverse::default());
    let mut q = q0;
    let mut counts = (0, 0);
    for k in 0..60 {
        q += SVector::<T, 7>::from_fn(|_, _| uniform(-0.05, 0.05));
        let mut qs = q;
        if k % 3 == 0 {
            qs[3] = T::zero();
        }
        let qd = SVector::<T, 7>::from_fn(|_, _| uniform(-1.5, 1.5));
        let y = SVector::<T, M>::from_fn(|_, _| uniform(-3.0, 3.0));
        let mut data = Data::new();
        dynamics.compute_all(&mut data, &qs, &qd);
        let J: SMatrix<T, M, 7> = top_rows(&data.J);
        let A = DampedCholesky::factor(&gram(&J), &cfg.damping).unwrap();
        if A.is_damped() {
            counts.0 += 1
        } else {
            counts.1 += 1
        }
        let mut tau = [SVector::<T, 7>::zeros(); 2];
        for (i, hhs) in [&mut s_new, &mut s_ref].into_iter().enumerate() {
            let mut d = data.clone();
            let (J, A, q, qd, dt) = (&J, &A, &qs, &qd, c(2e-3));
            let mut x = LawInput {
                cfg: &cfg,
                objective,
                dynamics,
                data: &mut d,
                J,
                A,
                mass: &mass,
                W: &W,
                q,
                qd,
                dt,
                vel: &mut vel,
                hhs,
            };
            tau[i] = if i == 0 { c3(&mut x, &y) } else { c3_reference(&mut x, &y) };
        }
        for (a, b) in tau[0].iter().zip(tau[1].iter()) {
            assert!(a.finite(), "tick {k}: {a}");
            assert_eq!(a.f64().to_bits(), b.f64().to_bits(), "tick {k}: {a} vs {b}");
        }
    }
    counts
}

fn every_case<T: Real, D: Dynamics<T, 7>>(dynamics: &D) {
    for derivatives in [Derivatives::Analytic, Derivatives::Numerical] {
        for kind in [NullObjective::Posture, NullObjective::Both] {
            for (damped, undamped) in [
                compare::<T, 3, D>(dynamics, derivatives, kind),
                compare::<T, 6, D>(dynamics, derivatives, kind),
            ] {
                assert!(damped > 0 && undamped > 0, "{damped} damped, {undamped} undamped");
            }
        }
    }
}

#[test]
fn one_solve_gives_the_torques_of_two_f64() {
    let model = Model::<f64, 7>::new(&SARCOS_MASTER_ARM).unwrap();
    every_case(&model);
    every_case(&SarcosMasterArm::from(model));
}

#[test]
fn one_solve_gives_the_torques_of_two_f32() {
    let model = Model::<f32, 7>::new(&SARCOS_MASTER_ARM).unwrap();
    every_case(&model);
    every_case(&SarcosMasterArm::from(model));
}
