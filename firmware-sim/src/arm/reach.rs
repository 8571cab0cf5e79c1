//! Whether a task stays inside the arm's reachable workspace and its joint limits, checked
//! before a run by following the task's path with inverse kinematics.
//!
//! In: the model, the start posture `q0` (also the rest posture), the task plane, the
//! pattern, whether the orientation `R0` of the start posture is held, the names of the
//! joints. Out: `Ok` or the first point of the path that the arm cannot reach with its joints
//! inside their limits, with the pattern time, the world point, the residual and the joint
//! that stopped at its limit, if one did.
//!
//! Method: the path is sampled every [`STEP`] seconds of pattern time; at each sample,
//! damped least-squares steps `dq = J^T (J J^T + lambda^2 I)^-1 e` (Wampler 1986) from the
//! previous sample's solution, plus a pull `0.1 (q0 - q)` towards the start posture in the
//! null space of `J` (redundant arms), each step's `q` clipped to the joint limits; `e` is the
//! position error and, when the orientation is held, the orientation error (SPEC eq. 37 on
//! quaternions). A sample fails when [`MAX_ITER`] steps leave more than [`TOL_P`] (m) or
//! [`TOL_O`] of error. A path the check accepts is one the joints can follow; the
//! controllers' own motion may differ, but not by leaving what is reachable.
use crate::runner::trajectory::{Pattern, Plane, Vec3};
use core::fmt;
use hamilton_quat::{orientation_error, Quat};
use nalgebra::{Matrix3, SMatrix, SVector};
use rbd_dynamics::{jacobian, kinematics, Data, Model};

/// Sampling step of the path (s of pattern time).
pub const STEP: f64 = 0.02;
/// Inverse-kinematics steps per sample.
pub const MAX_ITER: usize = 200;
/// Position tolerance (m).
pub const TOL_P: f64 = 1e-4;
/// Orientation tolerance (`|e_o|`).
pub const TOL_O: f64 = 1e-4;
const LAMBDA: f64 = 1e-2;

/// Where and why a task leaves what the arm can reach.
#[derive(Clone, Debug, PartialEq)]
pub struct OutOfReach {
    /// Pattern time of the first failing sample (s).
    pub time: f64,
    /// The point the arm cannot reach (world, m).
    pub point: Vec3,
    /// Position error left (m).
    pub residual_m: f64,
    /// Orientation error left (`|e_o|`).
    pub residual_o: f64,
    /// A joint stopped at a limit: name and `"lower"` / `"upper"`.
    pub limit: Option<(String, &'static str)>,
}

impl fmt::Display for OutOfReach {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = self.point;
        write!(
            f,
            "at pattern time {:.2} s, point ({:.3}, {:.3}, {:.3}) m: ",
            self.time, p.x, p.y, p.z
        )?;
        match &self.limit {
            Some((joint, side)) => write!(f, "joint `{joint}` stops at its {side} limit")?,
            None => write!(f, "outside the reachable workspace")?,
        }
        write!(f, " ({:.1} mm", self.residual_m * 1e3)?;
        if self.residual_o > TOL_O {
            write!(f, ", |e_o| {:.3}", self.residual_o)?;
        }
        write!(f, " left)")
    }
}

/// One damped least-squares step for an `M`-row task, with the null-space pull `pull`.
fn dls<const M: usize, const N: usize>(
    J: &SMatrix<f64, M, N>,
    e: &SVector<f64, M>,
    pull: &SVector<f64, N>,
) -> SVector<f64, N> {
    let A = J * J.transpose() + SMatrix::<f64, M, M>::identity() * (LAMBDA * LAMBDA);
    let Some(chol) = A.cholesky() else { return SVector::zeros() };
    let Jpinv = J.transpose() * chol.inverse();
    Jpinv * e + (SMatrix::<f64, N, N>::identity() - Jpinv * J) * pull
}

/// Solves for the target from `q`; returns the residuals and whether a joint sits at a limit.
fn solve<const N: usize>(
    model: &Model<f64, N>,
    d: &mut Data<f64, N>,
    q: &mut SVector<f64, N>,
    q0: &SVector<f64, N>,
    target: &Vec3,
    R0: Option<&Matrix3<f64>>,
) -> (f64, f64) {
    let quat0 = R0.map(Quat::from_rotation_matrix);
    let mut res = (f64::INFINITY, 0.0);
    for _ in 0..MAX_ITER {
        kinematics::forward_kinematics(model, d, q);
        jacobian::ee_jacobian(model, d);
        let e_p = target - d.oX_ee.trans;
        let pull = (q0 - *q) * 0.1;
        let dq = match &quat0 {
            Some(qd) => {
                // e_o of the current orientation against the held one; drive it to zero.
                let e_o = -orientation_error(&Quat::from_rotation_matrix(&d.oX_ee.rot), qd);
                res = (e_p.norm(), e_o.norm());
                let e = SVector::<f64, 6>::from_fn(
                    |i, _| if i < 3 { e_p[i] } else { 2.0 * e_o[i - 3] },
                );
                dls(&d.J, &e, &pull)
            }
            None => {
                res = (e_p.norm(), 0.0);
                dls(&d.J.fixed_rows::<3>(0).into_owned(), &e_p, &pull)
            }
        };
        if res.0 < TOL_P && res.1 < TOL_O {
            break;
        }
        *q += dq;
        for i in 0..N {
            q[i] = q[i].clamp(model.q_min()[i], model.q_max()[i]);
        }
    }
    res
}

/// Follows `pattern` in `plane` from `q0`; see the module docs.
pub fn check<const N: usize>(
    model: &Model<f64, N>,
    q0: &SVector<f64, N>,
    plane: &Plane,
    pattern: &Pattern,
    hold_orientation: bool,
    joint_names: &[String],
) -> Result<(), OutOfReach> {
    let mut d = Data::new();
    kinematics::forward_kinematics(model, &mut d, q0);
    let R0 = d.oX_ee.rot;
    let mut q = *q0;
    let samples = (pattern.duration() / STEP).ceil() as usize;
    for k in 0..=samples {
        let t = (k as f64 * STEP).min(pattern.duration());
        let point = plane.to_world(&pattern.at(t)).p;
        let held = hold_orientation.then_some(&R0);
        let (residual_m, residual_o) = solve(model, &mut d, &mut q, q0, &point, held);
        if !(residual_m < TOL_P && residual_o < TOL_O) {
            let at = |i: usize| {
                let name = joint_names.get(i).cloned().unwrap_or_else(|| format!("{}", i + 1));
                if q[i] <= model.q_min()[i] {
                    Some((name, "lower"))
                } else if q[i] >= model.q_max()[i] {
                    Some((name, "upper"))
                } else {
                    None
                }
            };
            let limit = (0..N).find_map(at);
            return Err(OutOfReach { time: t, point, residual_m, residual_o, limit });
        }
    }
    Ok(())
}
