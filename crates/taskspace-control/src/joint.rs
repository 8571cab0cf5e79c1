//! The joint torque of a joint acceleration, `tau = M(q) qdd + C(q, qd) qd + g(q)`
//! (RBDA, Featherstone 2008, eq. 1.7 read as inverse dynamics).
//!
//! In: `data` after `compute_all(q, qd)` (`M`, N x N, and `nle = C qd + g`, N), `qdd` (N).
//! Out: `tau` (N). Five of the eight control laws end with this product; it is kept out of
//! line so that the firmware carries one unrolled N x N product instead of five.
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::Data;

/// `M qdd + C + g`.
#[inline(never)]
pub(crate) fn torque<T: Real, const N: usize>(
    data: &Data<T, N>,
    qdd: &SVector<T, N>,
) -> SVector<T, N> {
    data.M * qdd + data.nle
}
