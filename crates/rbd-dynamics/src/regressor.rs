//! The joint-torque regressor `Y(q, qd, qdd)`: `tau = Y theta`, linear in the stacked link
//! parameters of [`crate::params`] (Atkeson, An & Hollerbach 1986; RBDA sec. 5.3 for the
//! recursion it reuses).
//!
//! In: `q, qd, qdd` (N). Out: [`Regressor`] with `Y[i][j][k] = d tau_i / d theta_{j,k}`
//! (row `i` a joint, `j` a link, `k` one of the 11 parameters), including gravity and the
//! viscous friction column `d_j qd_j`. The body force is linear in the inertia:
//! `f = I a + v x* I v`, so each parameter's column is that formula applied to a unit
//! inertia, carried to every supporting joint by `f[p] = X_p_i^* f[i]`.
use crate::joint::S_dot;
use crate::params::{LinkParams, PARAMS_PER_LINK};
use crate::rnea::forward_pass;
use crate::{Data, Model};
use fpu_real::Real;
use nalgebra::SVector;
use spatial_algebra::{Force, Inertia, Mat3, Vec3};

/// Number of inertial parameters per link (the 11th is friction).
const INERTIAL: usize = 10;

/// `Y(q, qd, qdd)` of an `N`-joint chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Regressor<T: Real, const N: usize> {
    /// `Y[i][j][k] = d tau_i / d theta_{j,k}`.
    pub Y: [[LinkParams<T>; N]; N],
}

impl<T: Real, const N: usize> Default for Regressor<T, N> {
    fn default() -> Self {
        Self { Y: [[[T::zero(); PARAMS_PER_LINK]; N]; N] }
    }
}

impl<T: Real, const N: usize> Regressor<T, N> {
    /// `Y theta` for stacked link parameters.
    pub fn times(&self, theta: &[LinkParams<T>; N]) -> SVector<T, N> {
        SVector::from_fn(|i, _| {
            let mut s = T::zero();
            for (row, th) in self.Y[i].iter().zip(theta) {
                for (y, t) in row.iter().zip(th) {
                    s += *y * *t;
                }
            }
            s
        })
    }
}

/// The unit inertia of parameter `k` (0..10), symmetric entries set in pairs.
fn unit_inertia<T: Real>(k: usize) -> Inertia<T> {
    let (o, z) = (T::one(), T::zero());
    let mut u = Inertia { m: z, h: Vec3::zeros(), I: Mat3::zeros() };
    let sym = |r: usize, c: usize| {
        let mut m = Mat3::zeros();
        m[(r, c)] = o;
        m[(c, r)] = o;
        m
    };
    match k {
        0 => u.m = o,
        1 => u.h.x = o,
        2 => u.h.y = o,
        3 => u.h.z = o,
        4 => u.I = sym(0, 0),
        5 => u.I = sym(0, 1),
        6 => u.I = sym(0, 2),
        7 => u.I = sym(1, 1),
        8 => u.I = sym(1, 2),
        _ => u.I = sym(2, 2),
    }
    u
}

/// Fills `out` with `Y(q, qd, qdd)`; `data` is used for the kinematics pass.
pub fn regressor<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    qdd: &SVector<T, N>,
    out: &mut Regressor<T, N>,
) {
    forward_pass(model, data, q, qd, Some(qdd));
    *out = Regressor::default();
    for j in 0..N {
        let (v, a) = (data.v[j], data.a[j]);
        let mut F = [Force::zero(); INERTIAL];
        for (k, f) in F.iter_mut().enumerate() {
            let U = unit_inertia::<T>(k);
            *f = U.mul_motion(&a) + v.cross_force(&U.mul_motion(&v));
        }
        out.Y[j][j][INERTIAL] = qd[j];
        let mut l = Some(j);
        // Parents are earlier joints: the walk to the base ends.
        while let Some(i) = l.filter(|&i| i < N) {
            let ji = &model.joints()[i];
            for (k, f) in F.iter_mut().enumerate() {
                out.Y[i][j][k] = S_dot(ji, f);
                *f = data.X_p_i[i].apply_force(f);
            }
            l = model.parent(i);
        }
    }
}
