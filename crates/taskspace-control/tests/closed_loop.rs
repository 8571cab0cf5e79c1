//! Closed loop with the dynamics crate as a perfect plant (RK4 at 1 kHz, torque held over
//! the tick, no noise, no delay), on the built-in arm from the start posture of
//! `common::q0`, high gains (SPEC sec. 7): every controller tracks the SPEC's fast figure 8
//! (0.225 m, 2 s per cycle, entered through a one-cycle smooth ramp; error measured over
//! the following cycle) with a small error, converges from a position offset, and (m = 6)
//! from orientation errors of 100 to 179 degrees. Also in f32, and for controller 3 with
//! numerical derivatives.
//!
//! The residual errors of controllers 1-4 and 6-8 (a few 1e-4 m) are the zero-order hold:
//! the torque of a tick lags the reference's jerk by half a tick. Controller 5's are its
//! null-space torque leaking into the task (SPEC sec. 3), centimetres at these gains.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
mod common;

use common::*;
use nalgebra::SVector;
use rbd_dynamics::{Data, Model};
use spatial_algebra::Vec3;
use taskspace_control::{
    Config, ControllerKind, Derivatives, Desired, LoopTiming, Quat, Status, TaskController,
    TickInput,
};

/// Bounds on (RMS, max) of the position error and (m = 6) RMS orientation error.
fn bounds(kind: ControllerKind, m: usize) -> (f64, f64, f64) {
    match (kind, m) {
        (ControllerKind::C5, 3) => (3e-2, 5e-2, f64::INFINITY),
        (ControllerKind::C5, _) => (1.5e-2, 2.5e-2, 1.5e-2),
        _ => (1e-3, 2e-3, 5e-4),
    }
}

/// Run length (s) of the convergence tests: controller 1 follows its integrated `q_r`
/// through the joint loop (`K_qp = 100 m_i`, 10 rad/s), so it converges later than the
/// others from large errors and gets 2 s more; the bounds are the same.
fn settle_time(kind: ControllerKind) -> f64 {
    if kind == ControllerKind::C1 {
        5.0
    } else {
        3.0
    }
}

fn assert_clean(log: &[(f64, f64, f64, u16)], what: &str) {
    assert!(log.iter().skip(1).all(|r| r.3 == Status::OK.bits()), "{what}: status flags raised");
}

fn figure8_tracking<const M: usize>() {
    let plant = sarcos();
    let q = q0();
    let (p0, a0) = ee_pose(&plant, &q);
    let cfg = Config::high(&plant, &q, &LoopTiming::builtin_hydraulic());
    for kind in ControllerKind::ALL {
        let log = run::<M>(kind, cfg, &plant, &q, 4.0, |t| figure8(t, &p0, 0.225, 2.0, a0));
        assert_clean(&log, &format!("{kind:?}"));
        let (rms, max) = rms_max(&log, 2.0, 1);
        let (b_rms, b_max, b_o) = bounds(kind, M);
        assert!(rms < b_rms && max < b_max, "{kind:?} m{M}: rms {rms:.2e} max {max:.2e}");
        if M == 6 {
            let (o_rms, _) = rms_max(&log, 2.0, 2);
            assert!(o_rms < b_o, "{kind:?}: orientation rms {o_rms:.2e}");
        }
    }
}

#[test]
fn figure8_tracking_m3() {
    figure8_tracking::<3>();
}

#[test]
fn figure8_tracking_m6() {
    figure8_tracking::<6>();
}

#[test]
fn converges_from_a_position_offset() {
    let plant = sarcos();
    let q = q0();
    let (p0, a0) = ee_pose(&plant, &q);
    let cfg = Config::high(&plant, &q, &LoopTiming::builtin_hydraulic());
    let target = p0 + Vec3::new(0.05, -0.05, 0.05);
    for kind in ControllerKind::ALL {
        let t = settle_time(kind);
        let l3 = run::<3>(kind, cfg, &plant, &q, t, |_| Desired::hold(target, a0));
        let l6 = run::<6>(kind, cfg, &plant, &q, t, |_| Desired::hold(target, a0));
        for (log, m) in [(&l3, 3), (&l6, 6)] {
            assert!((log[0].1 - 0.05 * 3f64.sqrt()).abs() < 1e-9);
            let (_, late) = rms_max(log, t - 1.5, 1);
            let last = log.last().unwrap();
            assert!(
                late < 1e-3 && last.1 < 1e-4,
                "{kind:?} m{m}: after 1.5 s {late:.1e}, final {:.1e}",
                last.1
            );
            if m == 6 {
                assert!(rms_max(log, t - 1.5, 2).1 < 1e-3, "{kind:?}: orientation drifted");
            }
        }
    }
}

#[test]
fn orientation_converges_from_large_errors() {
    let plant = sarcos();
    let q = q0();
    let (p0, a0) = ee_pose(&plant, &q);
    let cfg = Config::high(&plant, &q, &LoopTiming::builtin_hydraulic());
    for deg in [100.0f64, 150.0, 179.0] {
        let target = Quat::from_axis_angle(&Vec3::new(1.0, 1.0, 0.0), deg.to_radians()) * a0;
        for kind in ControllerKind::ALL {
            let t = settle_time(kind);
            let log = run::<6>(kind, cfg, &plant, &q, t, |_| Desired::hold(p0, target));
            assert!((log[0].2 - (deg.to_radians() / 2.0).sin()).abs() < 1e-9);
            let last = log.last().unwrap();
            let (_, late) = rms_max(&log, t - 1.0, 2);
            assert!(
                late < 1e-3 && last.2 < 2e-4,
                "{kind:?} {deg} deg: late {late:.1e} final {:.1e}",
                last.2
            );
            assert!(last.1 < 1e-3, "{kind:?} {deg} deg: position {:.1e}", last.1);
        }
    }
}

#[test]
fn controller_3_with_numerical_derivatives_tracks() {
    let plant = sarcos();
    let q = q0();
    let (p0, a0) = ee_pose(&plant, &q);
    let mut cfg = Config::high(&plant, &q, &LoopTiming::builtin_hydraulic());
    cfg.hhs_derivatives = Derivatives::Numerical;
    let l3 =
        run::<3>(ControllerKind::C3, cfg, &plant, &q, 4.0, |t| figure8(t, &p0, 0.225, 2.0, a0));
    let l6 =
        run::<6>(ControllerKind::C3, cfg, &plant, &q, 4.0, |t| figure8(t, &p0, 0.225, 2.0, a0));
    for log in [&l3, &l6] {
        let (rms, max) = rms_max(log, 2.0, 1);
        assert!(rms < 1e-3 && max < 2e-3, "rms {rms:.2e} max {max:.2e}");
    }
}

/// The same loop with the controller (and its model) in f32, the plant in f64.
#[test]
fn figure8_tracking_f32() {
    let plant = sarcos();
    let model32 = Model::<f32, 7>::new(&rbd_dynamics::robots::SARCOS_MASTER_ARM).unwrap();
    let q = q0();
    let (p0, a0) = ee_pose(&plant, &q);
    let to32 = |v: &V7| SVector::<f32, 7>::from_fn(|i, _| v[i] as f32);
    let cfg = Config::<f32, 7>::high(&model32, &to32(&q), &LoopTiming::builtin_hydraulic());
    let v32 = |v: &Vec3<f64>| Vec3::new(v.x as f32, v.y as f32, v.z as f32);
    for kind in ControllerKind::ALL {
        let mut c = TaskController::<f32, 7, 6>::new(kind, cfg).unwrap();
        let (mut qs, mut qds) = (q, V7::zeros());
        let (mut data, mut pdata) = (Data::new(), Data::new());
        c.engage(&to32(&qs), &to32(&qds));
        let mut errs = Vec::new();
        for k in 0..4000 {
            let t = k as f64 * 1e-3;
            let d = figure8(t, &p0, 0.225, 2.0, a0);
            let dq = Quat::new(d.quat.w as f32, d.quat.x as f32, d.quat.y as f32, d.quat.z as f32);
            let d32 = Desired {
                p: v32(&d.p),
                p_dot: v32(&d.p_dot),
                p_ddot: v32(&d.p_ddot),
                quat: dq,
                w: v32(&d.w),
                w_dot: v32(&d.w_dot),
            };
            let out = c.tick(
                &model32,
                &mut data,
                &TickInput { q: to32(&qs), qd: to32(&qds), reference: d32 },
                1e-3,
            );
            assert!(k == 0 || out.status == Status::OK, "{kind:?}: {:?}", out.status);
            if t >= 2.0 {
                errs.push((d.p - ee_pose(&plant, &qs).0).norm());
            }
            let tau = V7::from_fn(|i, _| out.tau[i] as f64);
            rk4(&plant, &mut pdata, &mut qs, &mut qds, &tau, 1e-3);
        }
        let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
        assert!(rms < bounds(kind, 6).0, "{kind:?} f32: rms {rms:.2e}");
    }
}
