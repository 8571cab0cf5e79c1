//! The momentum observer of `taskspace-contact` on the emulated arm (`taskspace-sim`'s
//! plant, the built-in arm): no contact under controller 5's motion, a known wrench at the
//! end effector, joint friction, collision detection latency, a 1 kg payload with an offset
//! centre of mass, and the gain rule on random arms.
//!
//! The loop: controller 5 ticks at 2 ms on the exact state, its torque is held for the
//! plant's 8 semi-implicit Euler steps of 0.25 ms (the actuators bypassed, so the applied
//! torque is the command: what a load cell would read), and the observer updates at each
//! tick with the torque of the period just ended. The wrench acts on the plant as `J^T w`:
//! the force through the plant's own push (`f_ext`, as the compliance experiment applies
//! it), the moment added to the joint torques. The wrench and payload tests hold the arm
//! with a stiff joint PD instead (controller 5's compliant hold lets the wrist turn away
//! under a moment of 1 N m). The detection test and the second payload run give the
//! observer the emulator's sensor noise (`Rig::noisy`); the rest is noiseless. An `f32`
//! observer runs alongside every run.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]

use nalgebra::{Matrix3, SVector, Vector3, Vector6};
use rbd_dynamics::io::urdf;
use rbd_dynamics::{crba, jacobian, kinematics, rnea, Data, Model};
use spatial_algebra::{Inertia, Mat3};
use taskspace_contact::{
    ee_wrench, holding_margin, DetectorConfig, DetectorState, Margin, NoContactPeak, ObserverGains,
    ObserverState, PayloadEstimator, Viscous,
};
use taskspace_control::{
    Config, ControllerKind, Damping, Desired, LoopTiming, Quat, TaskController, TickInput,
};
use taskspace_sim::arm::random::random_arm_urdf;
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::emulator::noise::Rng;
use taskspace_sim::emulator::plant::{FrictionParams, Plant};

type V7 = SVector<f64, 7>;
const DT: f64 = 0.002;
const SUB: usize = 8;
const DAMPING: Damping<f64> = Damping { eps: 0.02, lambda_max: 0.05 };

/// The emulator's start posture with the wrist turned out of its singularity (at the
/// start posture joints 5 and 7 are aligned, `q_6 = 0`, and `J` has rank 5: a wrench along
/// the lost direction moves no joint and no observer can see it).
fn start() -> V7 {
    let arm = Arm::builtin(&SimConfig::builtin()).unwrap();
    arm.q0 + V7::from([0.0, 0.0, 0.3, 0.0, 0.4, 0.6, 0.3])
}

/// Plant, controller (on the arm's model without payload) and observer.
struct Rig {
    plant: Plant<7>,
    model: Model<f64, 7>,
    ctl: TaskController<f64, 7, 6>,
    /// Instead of the controller, a stiff joint PD about `q0` with the model's gravity
    /// (`(q0, Kp, Kd)`): the hold of the wrench and payload tests.
    hold: Option<(V7, V7, V7)>,
    data: Data<f64, 7>,
    gains: ObserverGains<f64, 7>,
    obs: ObserverState<f64, 7>,
    /// The same observer in `f32` (the firmware's precision), on the `f32` model.
    obs32: (ObserverGains<f32, 7>, ObserverState<f32, 7>, Model<f32, 7>, Data<f32, 7>),
    /// Largest `|r_f32 - r_f64|` so far (N m).
    f32_diff: f64,
    /// Sensor noise on what the observer sees (not the controller): the generator, the
    /// last noisy `q` and the low-passed velocity from its differences.
    noise: Option<(Rng, V7, V7)>,
    viscous: Viscous,
    /// The torque held over the current period.
    tau: V7,
    /// The end-effector pose at the start.
    start: Desired<f64>,
}

impl Rig {
    /// The built-in arm at `q0` (default: [`start`]), its plant the model `truth`
    /// (default: the arm's), with or without the emulator's friction.
    fn new(friction: bool, truth: Option<Model<f64, 7>>, q0: Option<V7>) -> Self {
        let cfg = SimConfig::builtin();
        let cfg = if friction { cfg } else { cfg.frictionless() };
        let arm = Arm::builtin(&cfg).unwrap();
        let q0 = q0.unwrap_or_else(start);
        let model = arm.truth;
        let truth = truth.unwrap_or(arm.truth);
        let plant = Plant::new(truth, cfg.friction, cfg.actuators, DT / SUB as f64, q0);
        let ccfg = Config::high(&model, &q0, &LoopTiming::builtin_hydraulic());
        let mut ctl = TaskController::new(ControllerKind::C5, ccfg).unwrap();
        ctl.engage(&q0, &V7::zeros());
        let mut data = Data::new();
        kinematics::forward_kinematics(&model, &mut data, &q0);
        let start = Desired {
            p: data.oX_ee.trans,
            p_dot: Vector3::zeros(),
            p_ddot: Vector3::zeros(),
            quat: Quat::from_rotation_matrix(&data.oX_ee.rot),
            w: Vector3::zeros(),
            w_dot: Vector3::zeros(),
        };
        let gains = ObserverGains::rule(DT).unwrap();
        let (obs, viscous, tau) = (ObserverState::new(), Viscous::Ignore, V7::zeros());
        let m32 = Model::new(&arm.desc.spec).unwrap();
        let obs32 =
            (ObserverGains::rule(DT as f32).unwrap(), ObserverState::new(), m32, Data::new());
        let f32_diff = 0.0;
        Rig {
            plant,
            model,
            ctl,
            hold: None,
            data,
            gains,
            obs,
            obs32,
            f32_diff,
            noise: None,
            viscous,
            tau,
            start,
        }
    }

    /// The emulator's sensor noise on the observer's inputs: `q` with 5e-5 rad, the load
    /// cells' torque with 0.05 N m (Gaussian, seeded), `qd` the difference of the noisy `q`
    /// through the servo's 40 Hz first-order low-pass.
    fn noisy(mut self, seed: u64) -> Self {
        self.noise = Some((Rng::new(seed), self.plant.q, V7::zeros()));
        self
    }

    /// What the observer is given: exact, or through [`Self::noisy`].
    fn measure(&mut self) -> (V7, V7, V7) {
        let (q, qd, tau) = (self.plant.q, self.plant.qd, self.tau);
        let Some((rng, q_last, qd_f)) = &mut self.noise else { return (q, qd, tau) };
        let q_m = q.map(|x| x + 5e-5 * rng.gaussian());
        let a = (-2.0 * std::f64::consts::PI * 40.0 * DT).exp();
        *qd_f = *qd_f * a + (q_m - *q_last) / DT * (1.0 - a);
        *q_last = q_m;
        (q_m, *qd_f, tau.map(|x| x + 0.05 * rng.gaussian()))
    }

    /// The joint PD hold instead of the controller: full torque at 0.2 rad, damping ratio
    /// 0.7 on the diagonal of `M(q0)`.
    fn holding(mut self) -> Self {
        let q0 = self.plant.q;
        let kp = self.model.tau_max() / 0.2;
        let m = crba::crba(&self.model, &mut self.data, &q0).diagonal();
        let kd = (kp.component_mul(&m)).map(|x| 1.4 * x.sqrt());
        self.hold = Some((q0, kp, kd));
        self
    }

    /// The start pose moved along a smooth loop of 5 cm starting at rest (`moving`), or
    /// held.
    fn reference(&self, t: f64, moving: bool) -> Desired<f64> {
        let mut d = self.start;
        if moving {
            let (a, w) = (0.05, 2.0);
            let dir = Vector3::new(0.6, 0.5, -0.6);
            d.p += dir * (a * (1.0 - (w * t).cos()));
            d.p_dot = dir * (a * w * (w * t).sin());
            d.p_ddot = dir * (a * w * w * (w * t).cos());
        }
        d
    }

    /// One period: observer update (with the torque of the period just ended), controller
    /// tick, plant steps under the wrench `w` at the end effector. Returns the residual.
    fn tick(&mut self, t: f64, moving: bool, w: &Vector6<f64>) -> V7 {
        let (qm, qdm, taum) = self.measure();
        let r = *self
            .obs
            .update(&self.gains, self.viscous, &self.model, &mut self.data, &qm, &qdm, &taum)
            .unwrap();
        let (g32, s32, m32, d32) = &mut self.obs32;
        let r32 =
            s32.update(g32, self.viscous, m32, d32, &qm.cast(), &qdm.cast(), &taum.cast()).unwrap();
        let (q, qd) = (self.plant.q, self.plant.qd);
        self.f32_diff = self.f32_diff.max((r32.cast::<f64>() - r).amax());
        self.tau = match &self.hold {
            Some((q0, kp, kd)) => {
                *rnea::gravity(&self.model, &mut self.data, &q) + kp.component_mul(&(q0 - q))
                    - kd.component_mul(&qd)
            }
            None => {
                let input = TickInput { q, qd, reference: self.reference(t, moving) };
                self.ctl.tick(&self.model, &mut self.data, &input, DT).tau
            }
        };
        self.plant.f_ext = Vector3::new(w[0], w[1], w[2]);
        for _ in 0..SUB {
            let J = *rbd_dynamics::Dynamics::jacobian(&self.model, &mut self.data, &self.plant.q);
            let moment = J.fixed_rows::<3>(3).transpose() * Vector3::new(w[3], w[4], w[5]);
            self.plant.step_applied(&(self.tau + moment));
        }
        r
    }

    fn wrench(&mut self, r: &V7) -> Vector6<f64> {
        let est = ee_wrench(&self.model, &mut self.data, &self.plant.q, r, &DAMPING).unwrap();
        assert!(!est.damped, "near-singular posture");
        est.w
    }
}

#[test]
fn no_contact_residual_is_near_zero_under_the_controllers_motion() {
    let mut rig = Rig::new(false, None, None);
    let (mut peak, mut qd_max) = (0.0f64, 0.0f64);
    for k in 0..2000 {
        let r = rig.tick(k as f64 * DT, true, &Vector6::zeros());
        peak = peak.max(r.amax());
        qd_max = qd_max.max(rig.plant.qd.amax());
    }
    println!("[report] f32 observer: max |r_f32 - r_f64| {:.2e} N m", rig.f32_diff);
    assert!(rig.f32_diff < 0.02, "{}", rig.f32_diff);
    println!("[report] no contact, 4 s of controller 5's motion (qd up to {qd_max:.2} rad/s): max |r| {peak:.2e} N m");
    assert!(qd_max > 0.1, "the arm must move");
    assert!(peak < 0.02, "{peak}");
}

/// The largest relative errors of force and moment over the hold after settling.
fn wrench_errors(w: &Vector6<f64>) -> (f64, f64, f64) {
    let mut rig = Rig::new(false, None, None).holding();
    let settle = rig.gains.settling_time(0.01);
    let (t_on, t_end) = (0.5, 1.5);
    let (mut ef, mut en) = (0.0f64, 0.0f64);
    for k in 0..(t_end / DT) as usize {
        let t = k as f64 * DT;
        let on = if t >= t_on { *w } else { Vector6::zeros() };
        let r = rig.tick(t, false, &on);
        if t >= t_on + settle + DT {
            let e = rig.wrench(&r) - w;
            ef = ef.max(e.fixed_rows::<3>(0).norm() / w.fixed_rows::<3>(0).norm());
            en = en.max(e.fixed_rows::<3>(3).norm() / w.fixed_rows::<3>(3).norm());
        }
    }
    (ef, en, rig.f32_diff)
}

#[test]
fn known_wrenches_are_estimated_within_5_percent_after_settling() {
    let cases = [
        Vector6::new(5.0, 0.0, 0.0, 0.0, 1.0, 0.0),
        Vector6::new(0.0, -12.0, 8.0, 2.0, 0.0, -1.0),
        Vector6::new(20.0, 10.0, -15.0, -3.0, 2.5, 1.0),
        Vector6::new(-7.0, 25.0, 10.0, 1.0, -4.0, 2.0),
    ];
    for w in &cases {
        let (ef, en, f32_diff) = wrench_errors(w);
        println!(
            "[report] wrench {:?}: worst force error {:.3} %, moment {:.3} %",
            w.as_slice(),
            100.0 * ef,
            100.0 * en
        );
        println!("[report]   the f32 observer's residual differs by up to {f32_diff:.2e} N m");
        assert!(ef < 0.05 && en < 0.05, "{ef} {en}");
        assert!(f32_diff < 0.02 * w.norm() / 7.0, "{f32_diff}");
    }
}

#[test]
fn friction_shows_in_the_residual_as_minus_the_friction_torque() {
    for viscous in [Viscous::Ignore, Viscous::Model] {
        let mut rig = Rig::new(true, None, None);
        rig.viscous = viscous;
        let friction: [FrictionParams; 7] = rig.plant.friction;
        let pole = rig.gains.pole()[0];
        // The friction torque at each tick, low-passed like the residual; what the model's
        // viscous term removes is subtracted for `Viscous::Model`.
        let mut filtered = V7::zeros();
        let (mut peak, mut miss) = (0.0f64, 0.0f64);
        for k in 0..2000 {
            let qd = rig.plant.qd;
            let mut tf = V7::from_fn(|i, _| friction[i].torque(qd[i]));
            if viscous == Viscous::Model {
                tf -= rig.model.viscous().component_mul(&qd);
            }
            let r = rig.tick(k as f64 * DT, true, &Vector6::zeros());
            filtered = filtered * pole + tf * (1.0 - pole);
            if k > 100 {
                peak = peak.max(r.amax());
                miss = miss.max((r + filtered).amax());
            }
        }
        println!("[report] friction, {viscous:?}: max |r| {peak:.3} N m, max |r + lowpass(tau_f)| {miss:.3} N m");
        assert!(peak > 0.05, "friction must show");
        assert!(miss < 0.25 * peak, "{miss} {peak}");
    }
}

#[test]
fn a_collision_is_detected_within_20_ms_and_free_motion_is_not() {
    // Thresholds from a no-contact run with friction and sensor noise, the default margin,
    // 3 periods.
    let mut rig = Rig::new(true, None, None).noisy(3);
    let mut peak = NoContactPeak::<f64, 7>::new();
    for k in 0..2500 {
        let r = rig.tick(k as f64 * DT, true, &Vector6::zeros());
        if k > 0 {
            peak.add(&r).unwrap();
        }
    }
    let th = peak.thresholds(&Margin::rule()).unwrap();
    let cfg = DetectorConfig::checked(&th, 3, peak.peak()).unwrap();
    assert!(DetectorConfig::checked(&(peak.peak() * 0.9), 3, peak.peak()).is_err());
    // The same motion, other noise, with a 29 N push from t = 2 s on.
    let mut rig = Rig::new(true, None, None).noisy(4);
    let mut st = DetectorState::new();
    let t_hit = 2.0;
    let push = Vector6::new(-20.0, 15.0, -15.0, 0.0, 0.0, 0.0);
    let mut latency = None;
    for k in 0..1500 {
        let t = k as f64 * DT;
        let w = if t >= t_hit { push } else { Vector6::zeros() };
        let r = rig.tick(t, true, &w);
        if let Some(e) = st.update(&cfg, &r) {
            assert!(t >= t_hit, "false alarm at {t} s (joints {:b})", e.joints);
            latency = Some((t - t_hit, e.joints));
            break;
        }
    }
    let (latency, joints) = latency.expect("the push was not detected");
    println!("[report] detection of a {:.0} N push: latency {:.0} ms (the residual of tick k covers the period before it), joints {joints:07b}, thresholds {:.2?} N m", push.norm(), latency * 1e3, th.as_slice());
    assert!(latency < 0.02, "{latency}");
}

/// The arm with a load of `kg` at `com_ee` (end-effector frame) merged into its last body.
fn with_load(model: &Model<f64, 7>, kg: f64, com_ee: &Vector3<f64>) -> Model<f64, 7> {
    let mut inertias = *model.inertias();
    let X = model.ee_placement();
    let c_body = X.trans + X.rot * com_ee;
    let I_c = Mat3::identity() * (0.4 * kg * 0.03 * 0.03);
    inertias[model.ee_parent()] += Inertia::from_com(kg, c_body, I_c);
    model.with_inertias_unchecked(inertias)
}

/// The payload estimate from `postures` rest postures; with sensor noise the residual is
/// averaged over the last 0.5 s of each 3 s hold.
fn payload(noise: bool) -> (taskspace_contact::Payload<f64>, Vector3<f64>, Vec<V7>) {
    let arm = Arm::builtin(&SimConfig::builtin().frictionless()).unwrap();
    let com = Vector3::new(0.03, -0.02, 0.06);
    let truth = with_load(&arm.truth, 1.0, &com);
    let mut est = PayloadEstimator::new();
    let mut postures = Vec::new();
    for s in 0..5 {
        let mut q0 = start();
        q0[3] += 0.25 * s as f64 - 0.5;
        q0[4] += 0.5 * (1.3 * s as f64).sin();
        q0[5] += 0.6 * (0.9 * s as f64 + 0.5).cos();
        let mut rig = Rig::new(false, Some(truth), Some(q0)).holding();
        if noise {
            rig = rig.noisy(17 + s);
        }
        let (mut sum, mut n) = (V7::zeros(), 0.0);
        for k in 0..1500 {
            let r = rig.tick(k as f64 * DT, false, &Vector6::zeros());
            if k >= 1250 {
                sum += r;
                n += 1.0;
            }
        }
        assert!(rig.plant.qd.amax() < 1e-3, "not at rest: {}", rig.plant.qd.amax());
        let w = rig.wrench(&(sum / n));
        kinematics::forward_kinematics(&rig.model, &mut rig.data, &rig.plant.q);
        est.add(&rig.data.oX_ee.rot, rig.model.gravity(), &w).unwrap();
        postures.push(rig.plant.q);
    }
    (est.estimate(0.05).unwrap(), com, postures)
}

#[test]
fn a_1_kg_payload_with_offset_com_is_estimated_within_5_percent_and_5_mm() {
    let arm = Arm::builtin(&SimConfig::builtin()).unwrap();
    for noise in [false, true] {
        let (p, com, postures) = payload(noise);
        let dm = (p.mass - 1.0).abs();
        let dc = (p.com - com).norm();
        println!(
            "[report] payload 1 kg at {:?} m, sensor noise {noise}: estimated {:.4} kg at \
             [{:.4}, {:.4}, {:.4}] m (error {:.2} %, {:.2} mm), rms misfit {:.2e}",
            com.as_slice(),
            p.mass,
            p.com.x,
            p.com.y,
            p.com.z,
            100.0 * dm,
            1e3 * dc,
            p.rms_misfit
        );
        assert!(dm < 0.05 && dc < 5e-3, "{dm} {dc}");
        let margin = holding_margin(&arm.truth, &mut Data::new(), &p, &postures).unwrap();
        assert!(margin > 0.0 && margin < 1.0, "{margin}");
    }
}

/// On random arms with gravity compensation and joint damping, a step of external torque
/// gives the residual `(1 - a^k) tau_ext` on every joint, whatever the arm's inertia: the
/// gain rule needs no model quantity.
#[test]
fn the_residual_is_the_first_order_lowpass_on_random_arms() {
    for seed in 1..=4u64 {
        let text = random_arm_urdf(seed, 7).unwrap();
        let model =
            Model::<f64, 7>::new(&urdf::parse::<7>(&text, "tool", &[]).unwrap().spec).unwrap();
        let gains = ObserverGains::rule(DT).unwrap();
        let mut obs = ObserverState::new();
        let (mut d, mut od) = (Data::new(), Data::new());
        let q0 = V7::from_fn(|i, _| 0.4 + 0.2 * i as f64);
        let m_diag = crba::crba(&model, &mut d, &q0).diagonal();
        let (mut q, mut qd) = (q0, V7::zeros());
        let tau_ext = V7::from_fn(|i, _| {
            0.5 * model.tau_max()[i] * 0.02 * if i % 2 == 0 { 1.0 } else { -1.0 }
        });
        let mut tau = V7::zeros();
        let h = DT / SUB as f64;
        let mut worst = 0.0f64;
        for k in 0..200 {
            let r = *obs.update(&gains, Viscous::Ignore, &model, &mut od, &q, &qd, &tau).unwrap();
            // The step acts from the first period on; its residual after k periods.
            let expect = tau_ext * (1.0 - gains.pole()[0].powi(k));
            worst = worst.max((r - expect).amax() / tau_ext.amax());
            tau = *rnea::gravity(&model, &mut d, &q) - m_diag.component_mul(&(qd * 10.0));
            for _ in 0..SUB {
                let qdd = *rbd_dynamics::aba::aba(&model, &mut d, &q, &qd, &(tau + tau_ext));
                qd += qdd * h;
                q += qd * h;
            }
        }
        println!(
            "[report] random arm {seed}: worst |r - (1 - a^k) tau_ext| / |tau_ext| = {worst:.2e}"
        );
        assert!(worst < 0.02, "{seed}: {worst}");
    }
}

#[test]
fn the_holding_check_uses_the_right_sign() {
    // At rest, holding torque g - J^T w equals the gravity torque of the arm with the load.
    let arm = Arm::builtin(&SimConfig::builtin()).unwrap();
    let com = Vector3::new(0.02, 0.01, 0.05);
    let loaded = with_load(&arm.truth, 2.0, &com);
    let mut d = Data::new();
    let q = arm.q0;
    let g_loaded = *rnea::gravity(&loaded, &mut d, &q);
    kinematics::forward_kinematics(&arm.truth, &mut d, &q);
    jacobian::ee_jacobian(&arm.truth, &mut d);
    let p = taskspace_contact::Payload { mass: 2.0, com, rms_misfit: 0.0 };
    let R: Matrix3<f64> = d.oX_ee.rot;
    let w = p.gravity_wrench(&R, arm.truth.gravity());
    let hold = *rnea::gravity(&arm.truth, &mut d, &q) - d.J.transpose() * w;
    assert!((hold - g_loaded).amax() < 1e-9, "{}", hold - g_loaded);
}
