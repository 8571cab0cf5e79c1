//! Controller 3: acceleration-based control after Hsu, Hauser and Sastry (1989), SPEC sec. 3.
//!
//! In: `J` (M x N) and the factor of `A = J J^T`, `y = xdd_r - Jdot qd` (M), `M`, `C + g`
//! and the kinematics (in `data`), `q, qd`, the tick period. Out: joint torques (N).
//!
//! `tau = M (J+ y + phi_N) + C + g` with `e_N = (I - J+ J)(h - qd)` and, exactly as SPEC
//! sec. 3 writes it,
//!
//! `phi_N = (I - J+ J)(hdot + K_N e_N) - (J+ Jdot J+ + d/dt(J+)) J (h - qd)`.
//!
//! Why this second term: `(I - J+ J) J+ = 0` removes the `J+ Jdot J+` part from the null
//! space, so `(I - J+ J) phi_N` cancels exactly the `-(I - J+ J) d/dt(J+) J (h - qd)` that
//! `d/dt(I - J+ J) = -(d/dt(J+) J + J+ Jdot)` contributes to `d/dt e_N`, leaving
//! `(I - J+ J) d/dt e_N = -K_N e_N`. And `J J+ = I` gives `Jdot J+ + J d/dt(J+) = 0`, so
//! `J (J+ Jdot J+ + d/dt(J+)) = 0`: the `J+ Jdot J+` part is what keeps `phi_N` out of the
//! task (`J qdd = y`). The tests drop each part and watch the matching property fail.
//!
//! The matrices are applied to vectors, `u = J (h - qd)` and `a = A^-1 u` (one solve with
//! `A` gives `e_N = (h - qd) - J^T a` and both parts, which share `Jdot J+ u = Jdot J^T a`):
//! `J+ Jdot J+ u = J^T A^-1 Jdot J^T a` and, analytically,
//! `d/dt(J+) u = Jdot^T a - J^T A^-1 (Jdot J^T + J Jdot^T) a` (SPEC sec. 3, with the damped
//! `A` where damping is active); `Jdot` from [`rbd_dynamics::jacobian_dot`]. With
//! `Derivatives::Numerical` (feature `numerical-derivatives`), `Jdot` and `d/dt(J+)` are
//! causal differences of `J` and `J+` over one tick, as in the original experiments.
use crate::config::Derivatives;
use crate::joint;
use crate::law::LawInput;
use crate::nullspace::{h, h_dot, project};
#[cfg(feature = "numerical-derivatives")]
use crate::pinv::pinv;
use crate::pinv::pinv_mul;
use crate::task::top_rows;
#[cfg(feature = "numerical-derivatives")]
use fpu_real::Differentiator;
use fpu_real::Real;
use nalgebra::{SMatrix, SVector};
use rbd_dynamics::Dynamics;

/// The state of controller 3 (used with numerical derivatives only; empty without them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct HhsState<T: Real, const N: usize, const M: usize> {
    #[cfg(feature = "numerical-derivatives")]
    pub jac: Differentiator<T, M, N>,
    #[cfg(feature = "numerical-derivatives")]
    pub jpinv: Differentiator<T, N, M>,
    #[cfg(not(feature = "numerical-derivatives"))]
    none: core::marker::PhantomData<T>,
}

impl<T: Real, const N: usize, const M: usize> HhsState<T, N, M> {
    pub fn new() -> Self {
        Self {
            #[cfg(feature = "numerical-derivatives")]
            jac: Differentiator::new(),
            #[cfg(feature = "numerical-derivatives")]
            jpinv: Differentiator::new(),
            #[cfg(not(feature = "numerical-derivatives"))]
            none: core::marker::PhantomData,
        }
    }
}

/// Controller 3.
pub(crate) fn c3<T: Real, const N: usize, const M: usize, D: Dynamics<T, N>>(
    x: &mut LawInput<T, N, M, D>,
    y: &SVector<T, M>,
) -> SVector<T, N> {
    let (cfg, J, A, q, qd) = (x.cfg, x.J, x.A, x.q, x.qd);
    let r = h(&x.objective, q) - qd;
    // `a = A^-1 u` serves `e_N = r - J^T a` and both coupling terms: one solve for the three.
    let u = J * r;
    let a = A.solve(&u);
    let Jpinv_u = J.tr_mul(&a);
    let coupling = pinv_coupling(x, &u, &a, &Jpinv_u);
    let (o, kn) = (&x.objective, cfg.null.kn);
    let e_N = r - Jpinv_u;
    let phi_N = project(J, A, &(h_dot(o, q, qd) + e_N * kn)) - coupling;
    joint::torque(x.data, &(pinv_mul(J, A, y) + phi_N))
}

/// `(J+ Jdot J+ + d/dt(J+)) u` for `u = J (h - qd)` (M), given `a = A^-1 u` (M) and
/// `J+ u = J^T a` (N). Out of line so that `Jdot` (M x N) sits in this frame only: the
/// control law's frame, under which every controller's deepest call runs, does not carry it.
#[inline(never)]
#[cfg_attr(not(feature = "numerical-derivatives"), allow(unused_variables))]
fn pinv_coupling<T: Real, const N: usize, const M: usize, D: Dynamics<T, N>>(
    x: &mut LawInput<T, N, M, D>,
    u: &SVector<T, M>,
    a: &SVector<T, M>,
    Jpinv_u: &SVector<T, N>,
) -> SVector<T, N> {
    let (s, dynamics) = (&mut *x.hhs, x.dynamics);
    let (cfg, J, A, q, qd, dt) = (x.cfg, x.J, x.A, x.q, x.qd, x.dt);
    match cfg.hhs_derivatives {
        Derivatives::Analytic => {
            let Jdot: SMatrix<T, M, N> = top_rows(&dynamics.jacobian_dot(x.data, q, qd));
            // `Jdot J+ u` serves both terms. In this order the frame is smallest.
            let Jdot_T_a = Jdot.tr_mul(a);
            let Jdot_Jpinv_u = Jdot * Jpinv_u;
            let Adot_a = Jdot_Jpinv_u + J * Jdot_T_a;
            let dJpinv_u = Jdot_T_a - pinv_mul(J, A, &Adot_a);
            pinv_mul(J, A, &Jdot_Jpinv_u) + dJpinv_u
        }
        #[cfg(feature = "numerical-derivatives")]
        Derivatives::Numerical => {
            let Jdot = s.jac.update(J, dt, cfg.cutoff_hz);
            let dJpinv = s.jpinv.update(&pinv(J, A), dt, cfg.cutoff_hz);
            pinv_mul(J, A, &(Jdot * Jpinv_u)) + dJpinv * u
        }
    }
}
