//! The static null-space sag of controller 6 under gravity: how far its posture spring lets
//! the null space sink at the start posture.
//!
//! Controller 6 compensates `C + g` only through the task space (SPEC sec. 3), so at rest
//! its null space settles where the posture spring `alpha K_w D_n (q - q_rest)` balances the
//! null-space part of gravity. To first order about `q_rest`, with the task position held
//! (`dq` in the null space of the position rows `J_p`, projector `P = I - J_p^+ J_p`):
//!
//! ```text
//! P (alpha K_w D_n + G) P dq = -P g(q_rest),   (I - P) dq = 0,   G = dg/dq
//! ```
//!
//! (the task force `J^T F` and the projected null-space torque have the same components
//! along the null space as `tau_null` itself, since `J P = 0`). `G` is the gravity
//! stiffness, by central differences of 1e-3 rad (`O(h^2)`); gravity is conservative, so
//! `G` is symmetric, and where it is negative enough (an arm balanced above its joints) it
//! can outweigh the spring: the null space then has no equilibrium near `q_rest`. Solved
//! as `(P K P + c (I - P)) dq = -P g` with `K = alpha K_w D_n + G` and any `c > 0` (here
//! the largest diagonal entry of `alpha K_w D_n`): the added term only fixes the components
//! outside the null space at zero, and the matrix is positive definite exactly when `K` is
//! on the null space.
//!
//! In: the model, `q_rest` (N, rad), `J_p` (3 x N, world frame) at `q_rest`, `alpha`,
//! `K_w` (N), `D_n` (N, kg m^2). Out: `dq` (N, rad), or `None` where the null space has no
//! stable equilibrium (or the posture is singular); [`Sag`] summarises it by its largest
//! joint.
use fpu_real::Real;
use nalgebra::{SMatrix, SVector};
use rbd_dynamics::{Cholesky, Data, Dynamics};

/// The sag of one configuration at its joint nearest to a limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sag<T> {
    /// `|dq_i|` (rad) of the joint whose sag takes the largest share of the room to its
    /// limit; `None`: no stable equilibrium near `q_rest`.
    pub sag: Option<T>,
    /// That joint (0-based; 0 without an equilibrium).
    pub joint: usize,
    /// Its room (rad): from `q_rest` to the limit the sag points at (infinite without one).
    pub room: T,
}

impl<T: Real> Sag<T> {
    /// The joint of `dq` (`None`: no equilibrium) whose sag takes the largest share of the
    /// room between `q` and the limits `[q_min, q_max]`.
    pub fn of<const N: usize>(
        dq: &Option<SVector<T, N>>,
        q: &SVector<T, N>,
        q_min: &SVector<T, N>,
        q_max: &SVector<T, N>,
    ) -> Self {
        let Some(dq) = dq else { return Self { sag: None, joint: 0, room: T::zero() } };
        let mut worst = Self { sag: Some(T::zero()), joint: 0, room: T::c(f64::INFINITY) };
        let mut share = T::zero();
        for i in 0..N {
            let room = if dq[i] < T::zero() { q[i] - q_min[i] } else { q_max[i] - q[i] };
            let room = if room > T::zero() { room } else { T::zero() };
            let s = dq[i].abs() / room;
            if !(s <= share) {
                share = s;
                worst = Self { sag: Some(dq[i].abs()), joint: i, room };
            }
        }
        worst
    }

    /// Whether the sag is predicted to stay short of its joint's limit.
    pub fn holds(&self) -> bool {
        self.sag.is_some_and(|s| s < self.room)
    }
}

/// `g(q)` and `G = dg/dq` at `q` (central differences of 1e-3 rad).
fn gravity_and_stiffness<T: Real, const N: usize>(
    model: &impl Dynamics<T, N>,
    data: &mut Data<T, N>,
    q: &SVector<T, N>,
) -> (SVector<T, N>, SMatrix<T, N, N>) {
    let g = *model.gravity(data, q);
    let h = T::c(1e-3);
    let mut G = SMatrix::<T, N, N>::zeros();
    for j in 0..N {
        let (mut qp, mut qm) = (*q, *q);
        qp[j] += h;
        qm[j] -= h;
        let gp = *model.gravity(data, &qp);
        let column = (gp - model.gravity(data, &qm)) / (h + h);
        G.set_column(j, &column);
    }
    (g, G)
}

/// The null-space sag `dq` (N, rad) of controller 6 with the posture gains `alpha K_w` and
/// the null-space inertia `d` (module docs); `None`: no stable equilibrium near `q_rest`,
/// or a singular or non-finite posture.
pub fn null_sag<T: Real, const N: usize>(
    model: &impl Dynamics<T, N>,
    q_rest: &SVector<T, N>,
    Jp: &SMatrix<T, 3, N>,
    alpha: T,
    kw: &SVector<T, N>,
    d: &SVector<T, N>,
) -> Option<SVector<T, N>> {
    let mut data = Data::new();
    let (g, G) = gravity_and_stiffness(model, &mut data, q_rest);
    let A = Cholesky::factor(&(Jp * Jp.transpose())).ok()?;
    // P = I - J_p^T (J_p J_p^T)^-1 J_p, symmetric.
    let I = SMatrix::<T, N, N>::identity();
    let P = I - Jp.transpose() * A.solve_mat(Jp);
    let spring = kw.component_mul(d) * alpha;
    let c = spring.max();
    if !(c > T::zero()) {
        return None;
    }
    let K = SMatrix::<T, N, N>::from_diagonal(&spring) + (G + G.transpose()) * T::c(0.5);
    let chol = Cholesky::factor(&(P * K * P + (I - P) * c)).ok()?;
    let dq = -chol.solve(&(P * g));
    dq.iter().all(|x| x.finite()).then_some(dq)
}
