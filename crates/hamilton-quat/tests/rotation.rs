//! Property tests of the rotation operations: matrix and axis-angle conversions (including
//! half turns), vector rotation, products, exp/log, slerp and integration.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
#![allow(non_snake_case)]

#[allow(dead_code)]
mod common;

use common::{axis, cfg, dist, q32, rotation_vector, unit_quat, vector};
use core::f64::consts::PI;
use hamilton_quat::{Mat3, Quat, Vec3};
use nalgebra::{Unit, UnitQuaternion};
use proptest::prelude::*;

/// nalgebra's unit quaternion as an independent reference (also Hamilton, stored xyzw).
fn reference(q: &Quat<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z))
}

/// Orthonormal with determinant +1, to `tol`.
fn is_rotation(R: &Mat3<f64>, tol: f64) -> bool {
    (R.transpose() * R - Mat3::identity()).norm() < tol && (R.determinant() - 1.0).abs() < tol
}

#[test]
fn half_turns_about_the_coordinate_axes_round_trip() {
    for u in [Vec3::x(), Vec3::y(), Vec3::z(), -Vec3::x(), Vec3::new(1.0, 1.0, 0.0)] {
        for delta in [0.0, 1e-12, 1e-9, 1e-6, -1e-9, -1e-6] {
            let q = Quat::from_axis_angle(&u, PI - delta);
            let R = q.to_rotation_matrix();
            let back = Quat::from_rotation_matrix(&R);
            assert!(dist(&back, &q) < 1e-15, "u = {u:?}, delta = {delta}: {back:?} vs {q:?}");
            assert!((back.to_rotation_matrix() - R).norm() < 1e-15);
        }
    }
}

proptest! {
    #![proptest_config(cfg(512))]

    #[test]
    fn matrix_round_trip(q in unit_quat()) {
        let R = q.to_rotation_matrix();
        prop_assert!(is_rotation(&R, 1e-14));
        let back = Quat::from_rotation_matrix(&R);
        prop_assert!(back.w >= 0.0);
        prop_assert!(dist(&back, &q) < 1e-15 * 4.0, "{:?} vs {:?}", back, q);
    }

    #[test]
    fn matrix_round_trip_near_half_turn(u in axis(), delta in -1e-6..1e-6_f64) {
        let q = Quat::from_axis_angle(&u, PI - delta);
        let back = Quat::from_rotation_matrix(&q.to_rotation_matrix());
        prop_assert!(dist(&back, &q) < 1e-15 * 4.0, "{:?} vs {:?}", back, q);
        let (u2, a2) = back.to_axis_angle();
        prop_assert!((a2 - (PI - delta.abs())).abs() < 1e-14);
        // Past pi the same rotation is reported about the opposite axis.
        let s = if delta >= 0.0 { 1.0 } else { -1.0 };
        prop_assert!((u2 - u * s).norm() < 1e-8, "u = {:?}, got {:?}", u, u2);
    }

    #[test]
    fn matrix_round_trip_f32(q in unit_quat(), u in axis(), delta in -1e-6..1e-6_f64) {
        for q in [q32(&q), q32(&Quat::from_axis_angle(&u, PI - delta))] {
            let back = Quat::from_rotation_matrix(&q.to_rotation_matrix());
            let d = [back.w - q.w, back.x - q.x, back.y - q.y, back.z - q.z];
            let e = [back.w + q.w, back.x + q.x, back.y + q.y, back.z + q.z];
            let n = |v: [f32; 4]| v.iter().map(|x| x * x).sum::<f32>().sqrt();
            prop_assert!(n(d).min(n(e)) < 2e-6, "{:?} vs {:?}", back, q);
        }
    }

    #[test]
    fn matrix_matches_nalgebra(q in unit_quat()) {
        let R = q.to_rotation_matrix();
        prop_assert!((R - reference(&q).to_rotation_matrix().into_inner()).norm() < 1e-14);
        let from_na = Quat::from_rotation_matrix(reference(&q).to_rotation_matrix().matrix());
        prop_assert!(dist(&from_na, &q) < 1e-14);
    }

    #[test]
    fn antipodes_give_the_same_matrix(q in unit_quat()) {
        prop_assert_eq!(q.to_rotation_matrix(), (-q).to_rotation_matrix());
    }

    #[test]
    fn denormalised_quaternions_still_give_rotations(q in unit_quat(), s in 0.5..2.0_f64) {
        let scaled = Quat::new(q.w * s, q.x * s, q.y * s, q.z * s);
        prop_assert!((scaled.to_rotation_matrix() - q.to_rotation_matrix()).norm() < 1e-14);
    }

    #[test]
    fn rotate_equals_matrix_times_vector(q in unit_quat(), v in vector()) {
        let R = q.to_rotation_matrix();
        prop_assert!((q.rotate(&v) - R * v).norm() < 1e-14 * (1.0 + v.norm()));
        prop_assert!((q.inverse_rotate(&v) - R.transpose() * v).norm() < 1e-14 * (1.0 + v.norm()));
        prop_assert!((q.rotate(&v) - reference(&q) * v).norm() < 1e-14 * (1.0 + v.norm()));
        let v32 = Vec3::new(v.x as f32, v.y as f32, v.z as f32);
        let r32 = q32(&q).rotate(&v32);
        prop_assert!((r32 - q32(&q).to_rotation_matrix() * v32).norm() < 1e-5 * (1.0 + v.norm() as f32));
    }

    #[test]
    fn product_is_associative_and_matches_matrices(a in unit_quat(), b in unit_quat(), c in unit_quat()) {
        let l = (a * b) * c;
        let r = a * (b * c);
        prop_assert!(dist(&l, &r) < 1e-15 * 4.0);
        let Rab = (a * b).to_rotation_matrix();
        prop_assert!((Rab - a.to_rotation_matrix() * b.to_rotation_matrix()).norm() < 1e-14);
        prop_assert!(((a * a.conjugate()).to_array()[0] - 1.0).abs() < 1e-15);
        prop_assert!(((a * b).norm() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn exp_log_are_inverse(r in rotation_vector(PI - 1e-9), q in unit_quat()) {
        prop_assert!((Quat::exp(&r).log() - r).norm() < 1e-14 * (1.0 + r.norm()));
        prop_assert!((Quat::exp(&r).norm() - 1.0).abs() < 1e-15);
        let back = Quat::exp(&q.log());
        prop_assert!(dist(&back, &q) < 1e-15 * 4.0);
        prop_assert!(q.log().norm() <= PI + 1e-15);
        // exp(r) is the rotation about r by |r|, as nalgebra has it.
        let na = UnitQuaternion::from_scaled_axis(r);
        prop_assert!(dist(&Quat::exp(&r), &Quat::new(na.w, na.i, na.j, na.k)) < 1e-15 * 4.0);
    }

    #[test]
    fn exp_log_tiny_angles(u in axis(), e in -14.0..-4.0_f64) {
        let r = u * 10f64.powf(e);
        let q = Quat::exp(&r);
        prop_assert!((q.log() - r).norm() < 1e-15 * r.norm());
        let r32 = Vec3::new(r.x as f32, r.y as f32, r.z as f32);
        prop_assert!((Quat::exp(&r32).log() - r32).norm() < 1e-6 * r32.norm());
    }

    #[test]
    fn axis_angle_round_trip(u in axis(), angle in 0.0..PI) {
        let q = Quat::from_axis_angle(&u, angle);
        let (u2, a2) = q.to_axis_angle();
        prop_assert!((a2 - angle).abs() < 1e-14);
        if angle > 1e-6 {
            prop_assert!((u2 - u).norm() < 1e-12);
        }
        prop_assert!(dist(&q, &Quat::exp(&(u * angle))) < 1e-15 * 4.0);
        let na = UnitQuaternion::from_axis_angle(&Unit::new_normalize(u), angle);
        prop_assert!((q.to_rotation_matrix() - na.to_rotation_matrix().into_inner()).norm() < 1e-14);
    }

    #[test]
    fn slerp_endpoints_norm_and_rate(a in unit_quat(), b in unit_quat(), t in 0.0..1.0_f64) {
        prop_assert!(dist(&a.slerp(&b, 0.0), &a) < 1e-15 * 4.0);
        prop_assert!(dist(&a.slerp(&b, 1.0), &b) < 1e-15 * 4.0);
        let m = a.slerp(&b, t);
        prop_assert!((m.norm() - 1.0).abs() < 1e-15);
        // Constant rate along the shortest arc: angle(a, m) = t angle(a, b), and m lies on it.
        let total = a.angle_to(&b);
        prop_assert!((a.angle_to(&m) - t * total).abs() < 1e-12);
        prop_assert!((m.angle_to(&b) - (1.0 - t) * total).abs() < 1e-12);
        // Same as a * exp(t log(a^* b)).
        let geodesic = a * Quat::exp(&((a.conjugate() * b).log() * t));
        prop_assert!(dist(&m, &geodesic) < 1e-12);
        let m32 = q32(&a).slerp(&q32(&b), t as f32);
        prop_assert!((m32.norm() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn integration_agrees_with_the_exact_exponential(q0 in unit_quat(), w in vector()) {
        // Constant world-frame rate: n steps of dt equal one step of n dt.
        let (n, dt) = (1000, 1e-3);
        let mut q = q0;
        for _ in 0..n {
            q = q.integrate(&w, dt);
        }
        let exact = Quat::exp(&(w * (n as f64 * dt))) * q0;
        prop_assert!(dist(&q, &exact) < 1e-11, "{:?} vs {:?}", q, exact);
        prop_assert!((q.norm() - 1.0).abs() < 1e-15);
        // Body-frame rates: q exp(w_b dt) = exp(R w_b dt) q.
        let body = q0.integrate_body(&w, dt);
        let world = q0.integrate(&q0.rotate(&w), dt);
        prop_assert!(dist(&body, &world) < 1e-14);
    }

    #[test]
    fn integration_f32_stays_close(q0 in unit_quat(), w in vector()) {
        let (n, dt) = (1000, 1e-3_f32);
        let w32 = Vec3::new(w.x as f32, w.y as f32, w.z as f32);
        let mut q = q32(&q0);
        for _ in 0..n {
            q = q.integrate(&w32, dt);
        }
        let exact = q32(&(Quat::exp(&(w * (n as f64 * 1e-3))) * q0));
        prop_assert!((q.norm() - 1.0).abs() < 1e-6);
        prop_assert!(q.angle_to(&exact) < 1e-3, "{:?} vs {:?}", q, exact);
    }
}

#[test]
fn integration_keeps_unit_norm_over_many_steps() {
    // A tumbling body with a time-varying rate, 10^6 steps of 1 ms (about 17 minutes).
    let mut q = Quat::from_axis_angle(&Vec3::new(1.0, 2.0, 3.0), 0.7);
    let mut worst = 0.0_f64;
    for k in 0..1_000_000 {
        let t = k as f64 * 1e-3;
        let w = Vec3::new(3.0 * (0.5 * t).sin(), 2.0, -4.0 * (0.3 * t).cos());
        q = q.integrate(&w, 1e-3);
        worst = worst.max((q.norm() - 1.0).abs());
    }
    assert!(worst < 1e-12, "norm drift {worst}");
    let mut q = Quat::<f32>::identity();
    let mut worst = 0.0_f32;
    for _ in 0..100_000 {
        q = q.integrate(&Vec3::new(0.3, -2.0, 1.0), 1e-3);
        worst = worst.max((q.norm() - 1.0).abs());
    }
    assert!(worst < 1e-6, "f32 norm drift {worst}");
}
