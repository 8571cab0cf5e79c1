//! Controllers 1 and 2: velocity-based task control (SPEC sec. 3, eqs. 3-4).
//!
//! In: `J` (M x N) and the factor of `J J^T` at the measured `q`, `xd_r` (M, eq. 3), the
//! measured `q, qd`. Out: joint torques (N).
//!
//! `qd_r = J+ xd_r - alpha_v (I - J+ J) grad G`, computed as
//! `J^T A^-1 (xd_r + alpha_v J grad G) - alpha_v grad G` (one solve), with the derived
//! `alpha_v` ([`crate::config::NullSpace::alpha_velocity`]). `qdd_r` is the causal
//! numerical derivative of `qd_r` ([`fpu_real::deriv`]).
//!
//! 1. With joint velocity integration: `q_r += qd_r dt` (`q_r` starts at the measured `q`),
//!    `tau = M(q_r) qdd_r + C(q_r, qd_r) + g(q_r) + K_qd (qd_r - qd) + K_qp (q_r - q)`, the
//!    first three terms by one RNEA call at `(q_r, qd_r, qdd_r)`.
//! 2. Without: `tau = M(q) qdd_r + C(q, qd) + g(q) + K_qd (qd_r - qd)`.
//!
//! `J`, `x` and `grad G` are evaluated at the measured `q` in both (the feedback acts on the
//! measured task error; `q_r` only carries the integrated reference). With both null-space
//! objectives, `grad G` is their sum scaled so that it is never stiffer than either alone
//! ([`crate::nullspace::grad_velocity`]): here the null space is a first-order loop of rate
//! `alpha_v` times the objective's stiffness, carried by the joint loop, and the posture's
//! stiffness is what `alpha_v` was derived for.
use crate::joint;
use crate::law::LawInput;
use crate::nullspace::{grad_velocity, Objective};
use crate::pinv::{pinv_mul, DampedCholesky};
use fpu_real::Differentiator;
use fpu_real::Real;
use nalgebra::{SMatrix, SVector};
use rbd_dynamics::Dynamics;

/// The state of controllers 1 and 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct VelocityState<T: Real, const N: usize> {
    pub q_r: SVector<T, N>,
    pub qd_r: SVector<T, N>,
    pub qdd_r: Differentiator<T, N, 1>,
}

impl<T: Real, const N: usize> VelocityState<T, N> {
    pub fn new(q: &SVector<T, N>, qd: &SVector<T, N>) -> Self {
        Self { q_r: *q, qd_r: *qd, qdd_r: Differentiator::new() }
    }
}

/// `qd_r` of eq. (4).
pub(crate) fn joint_velocity_reference<T: Real, const N: usize, const M: usize>(
    o: &Objective<'_, T, N>,
    J: &SMatrix<T, M, N>,
    A: &DampedCholesky<T, M>,
    xd_r: &SVector<T, M>,
    q: &SVector<T, N>,
) -> SVector<T, N> {
    let g = grad_velocity(o, q) * o.null.alpha_velocity;
    pinv_mul(J, A, &(xd_r + J * g)) - g
}

/// Controller 1; advances `x.vel` (`q_r`, `qd_r`, the differentiator).
pub(crate) fn c1<T: Real, const N: usize, const M: usize, D: Dynamics<T, N>>(
    x: &mut LawInput<T, N, M, D>,
    xd_r: &SVector<T, M>,
) -> SVector<T, N> {
    let (s, dynamics) = (&mut *x.vel, x.dynamics);
    let (cfg, J, A, q, qd, dt) = (x.cfg, x.J, x.A, x.q, x.qd, x.dt);
    s.qd_r = joint_velocity_reference(&x.objective, J, A, xd_r, q);
    let qdd_r = s.qdd_r.update(&s.qd_r, dt, cfg.cutoff_hz);
    s.q_r += s.qd_r * dt;
    let tau_ff = *dynamics.rnea(x.data, &s.q_r, &s.qd_r, &qdd_r);
    tau_ff + cfg.joint.kqd.component_mul(&(s.qd_r - qd)) + cfg.joint.kqp.component_mul(&(s.q_r - q))
}

/// Controller 2; advances `x.vel` (`qd_r`, the differentiator). `data` holds `M(q)` and
/// `C + g` of the measured state.
pub(crate) fn c2<T: Real, const N: usize, const M: usize, D>(
    x: &mut LawInput<T, N, M, D>,
    xd_r: &SVector<T, M>,
) -> SVector<T, N> {
    let s = &mut *x.vel;
    let (cfg, J, A, q, qd, dt) = (x.cfg, x.J, x.A, x.q, x.qd, x.dt);
    s.qd_r = joint_velocity_reference(&x.objective, J, A, xd_r, q);
    let qdd_r = s.qdd_r.update(&s.qd_r, dt, cfg.cutoff_hz);
    // Element by element: `s` and `q` both come through `x`, which the optimiser cannot
    // tell apart, so a vector assignment links a `memmove` (1.5 KB of firmware flash).
    s.q_r.copy_from(q);
    joint::torque(x.data, &qdd_r) + cfg.joint.kqd.component_mul(&(s.qd_r - qd))
}
