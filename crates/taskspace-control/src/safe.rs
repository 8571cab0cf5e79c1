//! The safe torque of a fault (or of a controller not engaged) and torque saturation.
//!
//! Safe torque: `tau = sat(g(q) - K_safe qd)`: gravity compensation with the controller's
//! model plus joint damping, so an arm whose controller cannot run comes to rest where it
//! is instead of falling or being kicked ([`rbd_dynamics::safe::gravity_and_damping`]:
//! terms that cannot be computed are dropped). Saturation is
//! [`rbd_dynamics::safe::saturate`] to the model's `tau_max`: a limit that is not a positive
//! number gives zero torque on its joint; the output is finite for every input.
use nalgebra::SVector;
use rbd_dynamics::safe::gravity_and_damping;
use rbd_dynamics::{Data, Dynamics, Real};

/// `sat(g(q) - K_safe qd)`, always finite, `g` from `dynamics`; the flag says whether a limit
/// was hit.
pub fn safe_torque<T: Real, const N: usize>(
    dynamics: &impl Dynamics<T, N>,
    data: &mut Data<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    ksafe: &SVector<T, N>,
) -> (SVector<T, N>, bool) {
    let mut tau = gravity_and_damping(dynamics, data, q, qd, ksafe, true);
    let sat = saturate(&mut tau, dynamics.model().tau_max());
    (tau, sat)
}

/// Clamps `tau` to `+-tau_max` in place; whether any joint is at or was held to its limit.
pub fn saturate<T: Real, const N: usize>(tau: &mut SVector<T, N>, tau_max: &SVector<T, N>) -> bool {
    rbd_dynamics::safe::saturate(tau, tau_max).iter().any(|&a| a)
}
