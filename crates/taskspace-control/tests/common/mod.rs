//! Shared test support: the built-in arm as a perfect plant, a start posture, an RK4 plant
//! step, the SPEC's figure 8 with a smooth entry, and independent (dense, explicit-inverse)
//! versions of the task-space quantities the controllers compute with solves.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]

use nalgebra::{SMatrix, SVector, Vector6};
use proptest::test_runner::{Config as ProptestConfig, RngSeed};
use rbd_dynamics::{
    aba::aba, kinematics::forward_kinematics, robots::SARCOS_MASTER_ARM, state::compute_all, Data,
    Model,
};
use spatial_algebra::Vec3;
use taskspace_control::{
    Config, ControllerKind, Desired, Quat, TaskController, TickInput, TickOutput,
};

pub type V7 = SVector<f64, 7>;

/// Deterministic proptest configuration.
pub fn prop_cfg(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(12345),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// The built-in arm with its torque limits.
pub fn sarcos_limited() -> Model<f64, 7> {
    Model::new(&SARCOS_MASTER_ARM).unwrap()
}

/// The built-in arm with torque limits no command reaches (identities must not be clipped).
pub fn sarcos() -> Model<f64, 7> {
    let mut spec = SARCOS_MASTER_ARM;
    for j in spec.joints.iter_mut() {
        j.tau_max = f64::MAX;
    }
    Model::new(&spec).unwrap()
}

/// Start posture: upper arm 0.6 rad forward and 0.3 rad out, elbow bent 1.6 rad, wrist
/// slightly flexed: the hand in front of the shoulder, away from singularities.
pub fn q0() -> V7 {
    V7::from([0.6, 0.3, 0.0, 1.6, 0.0, 0.2, 0.0])
}

/// End-effector position and orientation at `q`.
pub fn ee_pose(model: &Model<f64, 7>, q: &V7) -> (Vec3<f64>, Quat<f64>) {
    let mut data = Data::new();
    forward_kinematics(model, &mut data, q);
    (data.oX_ee.trans, Quat::from_rotation_matrix(&data.oX_ee.rot))
}

/// `qdd = M^-1 (tau - C - g)` of the perfect plant.
pub fn qdd_of(model: &Model<f64, 7>, q: &V7, qd: &V7, tau: &V7) -> V7 {
    let mut data = Data::new();
    *aba(model, &mut data, q, qd, tau)
}

/// One RK4 step of the rigid-body plant with the torque held constant.
pub fn rk4(
    model: &Model<f64, 7>,
    data: &mut Data<f64, 7>,
    q: &mut V7,
    qd: &mut V7,
    tau: &V7,
    h: f64,
) {
    let mut f = |q: &V7, qd: &V7| *aba(model, data, q, qd, tau);
    let k1v = *qd;
    let k1a = f(q, qd);
    let k2v = *qd + k1a * (h / 2.0);
    let k2a = f(&(*q + k1v * (h / 2.0)), &k2v);
    let k3v = *qd + k2a * (h / 2.0);
    let k3a = f(&(*q + k2v * (h / 2.0)), &k3v);
    let k4v = *qd + k3a * h;
    let k4a = f(&(*q + k3v * h), &k4v);
    *q += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
    *qd += (k1a + k2a * 2.0 + k3a * 2.0 + k4a) * (h / 6.0);
}

/// SPEC sec. 7 figure 8 of size `s` centred at `c` in the vertical y-z plane (horizontal
/// `(s/2) sin 2phi`, vertical `(s/2) sin phi`), entered smoothly: the phase rate rises from
/// 0 to `w = 2 pi / period` with a minimum-jerk profile over the first period.
pub fn figure8(t: f64, c: &Vec3<f64>, s: f64, period: f64, quat: Quat<f64>) -> Desired<f64> {
    let w = 2.0 * core::f64::consts::PI / period;
    let (phi, phid, phidd) = if t < period {
        let r = t / period;
        let ramp = 10.0 * r.powi(3) - 15.0 * r.powi(4) + 6.0 * r.powi(5);
        let ramp_d = (30.0 * r.powi(2) - 60.0 * r.powi(3) + 30.0 * r.powi(4)) / period;
        let integral = period * (2.5 * r.powi(4) - 3.0 * r.powi(5) + r.powi(6));
        (w * integral, w * ramp, w * ramp_d)
    } else {
        (w * (period / 2.0 + (t - period)), w, 0.0)
    };
    let a = s / 2.0;
    let (s1, c1) = phi.sin_cos();
    let (s2, c2) = (2.0 * phi).sin_cos();
    let mut d = Desired::hold(c + Vec3::new(0.0, a * s2, a * s1), quat);
    d.p_dot = Vec3::new(0.0, 2.0 * a * c2 * phid, a * c1 * phid);
    d.p_ddot = Vec3::new(
        0.0,
        -4.0 * a * s2 * phid * phid + 2.0 * a * c2 * phidd,
        -a * s1 * phid * phid + a * c1 * phidd,
    );
    d
}

/// A closed-loop run: controller at 1 kHz, RK4 plant at the same rate, from rest at `q_start`.
/// Returns per-tick (time, |p_d - p|, |e_o|, status bits) of the plant's true state.
pub fn run<const M: usize>(
    kind: ControllerKind,
    cfg: Config<f64, 7>,
    plant: &Model<f64, 7>,
    q_start: &V7,
    t_end: f64,
    desired: impl Fn(f64) -> Desired<f64>,
) -> Vec<(f64, f64, f64, u16)> {
    let dt = 1e-3;
    let mut ctrl = TaskController::<f64, 7, M>::new(kind, cfg).unwrap();
    let (mut q, mut qd) = (*q_start, V7::zeros());
    let (mut data, mut pdata) = (Data::new(), Data::new());
    ctrl.engage(&q, &qd);
    let steps = (t_end / dt).round() as usize;
    let mut log = Vec::with_capacity(steps);
    for k in 0..steps {
        let t = k as f64 * dt;
        let d = desired(t);
        let out: TickOutput<f64, 7, M> =
            ctrl.tick(plant, &mut data, &TickInput { q, qd, reference: d }, dt);
        assert!(out.tau.iter().all(|x| x.is_finite()));
        let (p, a) = ee_pose(plant, &q);
        let e_o = hamilton_quat::orientation_error(&a, &d.quat.same_hemisphere(&a)).norm();
        log.push((t, (d.p - p).norm(), e_o, out.status.bits()));
        rk4(plant, &mut pdata, &mut q, &mut qd, &out.tau, dt);
    }
    log
}

/// RMS and max of column `col` (1: position error, 2: orientation error) over `t >= t0`.
pub fn rms_max(log: &[(f64, f64, f64, u16)], t0: f64, col: usize) -> (f64, f64) {
    let xs: Vec<f64> =
        log.iter().filter(|r| r.0 >= t0).map(|r| if col == 1 { r.1 } else { r.2 }).collect();
    let rms = (xs.iter().map(|x| x * x).sum::<f64>() / xs.len() as f64).sqrt();
    (rms, xs.iter().cloned().fold(0.0, f64::max))
}

/// Dense references for the identities: `J` (M rows), `Jdot qd`, `M`, `C + g`.
pub struct Dense<const M: usize> {
    pub J: SMatrix<f64, M, 7>,
    pub Jdot_qd: SVector<f64, M>,
    pub M: SMatrix<f64, 7, 7>,
    pub Minv: SMatrix<f64, 7, 7>,
    pub nle: V7,
    pub p: Vec3<f64>,
    pub quat: Quat<f64>,
    pub xd: Vector6<f64>,
}

impl<const M: usize> Dense<M> {
    pub fn at(model: &Model<f64, 7>, q: &V7, qd: &V7) -> Self {
        let mut d = Data::new();
        compute_all(model, &mut d, q, qd);
        Self {
            J: d.J.fixed_rows::<M>(0).into_owned(),
            Jdot_qd: d.ee_bias.fixed_rows::<M>(0).into_owned(),
            M: d.M,
            Minv: d.M.try_inverse().unwrap(),
            nle: d.nle,
            p: d.oX_ee.trans,
            quat: Quat::from_rotation_matrix(&d.oX_ee.rot),
            xd: d.J * qd,
        }
    }

    /// `J+ = J^T (J J^T)^-1` with an explicit inverse.
    pub fn pinv(&self) -> SMatrix<f64, 7, M> {
        self.J.transpose() * (self.J * self.J.transpose()).try_inverse().unwrap()
    }

    /// `I - J+ J`.
    pub fn P(&self) -> SMatrix<f64, 7, 7> {
        SMatrix::identity() - self.pinv() * self.J
    }

    /// `Jbar = M^-1 J^T (J M^-1 J^T)^-1`.
    pub fn jbar(&self) -> SMatrix<f64, 7, M> {
        let X = self.Minv * self.J.transpose();
        X * (self.J * X).try_inverse().unwrap()
    }

    /// `xdd_r` of SPEC eq. (8) and sec. 4, from scratch.
    pub fn xdd_r(&self, d: &Desired<f64>, kp: f64, kd: f64, ko: f64, kwo: f64) -> SVector<f64, M> {
        let lin = d.p_ddot + (d.p_dot - self.xd.fixed_rows::<3>(0)) * kd + (d.p - self.p) * kp;
        let a_d = d.quat.normalize().same_hemisphere(&self.quat);
        let e_o = hamilton_quat::orientation_error(&self.quat, &a_d);
        let ang = d.w_dot + (d.w - self.xd.fixed_rows::<3>(3)) * kwo - e_o * ko;
        let v = Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z);
        v.fixed_rows::<M>(0).into_owned()
    }

    /// `xd_r` of SPEC eq. (3) and sec. 4, from scratch.
    pub fn xd_r(&self, d: &Desired<f64>, kp: f64, ko: f64) -> SVector<f64, M> {
        let lin = d.p_dot + (d.p - self.p) * kp;
        let a_d = d.quat.normalize().same_hemisphere(&self.quat);
        let ang = d.w - hamilton_quat::orientation_error(&self.quat, &a_d) * ko;
        let v = Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z);
        v.fixed_rows::<M>(0).into_owned()
    }
}
