//! Properties of the orientation error `e_o` (SPEC eq. 37) and of the closed loop
//! `w = -K e_o` integrated with `Quat::integrate`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[allow(dead_code)]
mod common;

use common::{cfg, dist, q32, rotation_vector, unit_quat};
use core::f64::consts::PI;
use hamilton_quat::{orientation_error, Quat, Vec3};
use proptest::prelude::*;

/// Integrates `w = -k e_o(q, target(q))` for `steps` steps of `dt`, returning the final `q`
/// and whether the rotation angle to `desired` never increased.
fn regulate(
    q0: Quat<f64>,
    desired: Quat<f64>,
    k: f64,
    steps: usize,
    shortest: bool,
) -> (Quat<f64>, bool) {
    let dt = 1e-3;
    let mut q = q0;
    let mut monotone = true;
    let mut last = q.angle_to(&desired);
    for _ in 0..steps {
        let target = if shortest { desired.same_hemisphere(&q) } else { desired };
        let w = -orientation_error(&q, &target) * k;
        q = q.integrate(&w, dt);
        let now = q.angle_to(&desired);
        monotone &= now <= last + 1e-12;
        last = now;
    }
    (q, monotone)
}

proptest! {
    #![proptest_config(cfg(512))]

    #[test]
    fn zero_for_equal_and_antipodal(q in unit_quat()) {
        prop_assert_eq!(orientation_error(&q, &q), Vec3::zeros());
        prop_assert_eq!(orientation_error(&-q, &q), Vec3::zeros());
        prop_assert_eq!(orientation_error(&q, &-q), Vec3::zeros());
    }

    #[test]
    fn magnitude_is_sine_of_half_the_angle(a in unit_quat(), d in unit_quat()) {
        // |e_o| = sin(theta/2) with theta the rotation angle between a and a_d, so e_o = 0
        // exactly when theta = 0, i.e. a = +-a_d.
        let e = orientation_error(&a, &d);
        let theta = a.angle_to(&d);
        prop_assert!((e.norm() - (theta / 2.0).sin()).abs() < 1e-15 * 4.0);
        prop_assert!((e.norm_squared() + a.dot(&d).powi(2) - 1.0).abs() < 1e-15 * 4.0);
        // It is the vector part of a * a_d^*, hence invariant under a -> -a, a_d -> -a_d.
        prop_assert!((e - (a * d.conjugate()).vector()).norm() < 1e-15 * 4.0);
        prop_assert!((orientation_error(&-a, &-d) - e).norm() < 1e-15);
        // f32 agrees.
        let e32 = orientation_error(&q32(&a), &q32(&d));
        prop_assert!((Vec3::new(e32.x as f64, e32.y as f64, e32.z as f64) - e).norm() < 1e-6);
    }

    #[test]
    fn nonzero_away_from_the_target(d in unit_quat(), r in rotation_vector(2.0 * PI - 1e-3)) {
        // current = exp(r) * d with 1e-3 < |r| < 2 pi - 1e-3 is a different rotation, and
        // |e_o| = |sin(|r|/2)| >= sin(5e-4) > 4e-4.
        prop_assume!(r.norm() > 1e-3);
        let a = Quat::exp(&r) * d;
        prop_assert!(orientation_error(&a, &d).norm() > 4e-4);
    }

    #[test]
    fn small_errors_are_half_the_world_rotation_vector(
        d in unit_quat(),
        r in rotation_vector(1e-3),
    ) {
        let current = Quat::exp(&r) * d;
        let e = orientation_error(&current, &d);
        // sin(|r|/2) r/|r| = r/2 - |r|^2 r / 48 + ...
        let tol = r.norm().powi(3) / 48.0 + 1e-16;
        prop_assert!((e - r / 2.0).norm() <= tol * 1.01, "e = {:?}, r/2 = {:?}", e, r / 2.0);
        prop_assert!((orientation_error(&d, &current) + r / 2.0).norm() <= tol * 1.01);
        // A body-frame perturbation (d * exp(r)) gives R_d r / 2 instead: the error is a
        // world-frame quantity.
        let body = d * Quat::exp(&r);
        prop_assert!((orientation_error(&body, &d) - d.rotate(&r) / 2.0).norm() <= tol * 1.01);
    }

    #[test]
    fn feedback_converges_from_any_orientation(a0 in unit_quat(), d in unit_quat()) {
        // Stay clear of the unstable equilibrium a = -a_d, where |e_o| ~ 0 and escape is slow.
        prop_assume!(a0.dot(&d) > -0.99);
        let (q, _) = regulate(a0, d, 10.0, 5000, false);
        prop_assert!(q.angle_to(&d) < 1e-6, "angle left {}", q.angle_to(&d));
        // The error quaternion a a_d^* goes to +1: the loop ends at +a_d, even when it
        // started in the other hemisphere (a . a_d < 0: the long way round).
        prop_assert!((q.dot(&d) - 1.0).abs() < 1e-12);
        prop_assert!(orientation_error(&q, &d).norm() < 1e-6);
    }

    #[test]
    fn shortest_path_feedback_converges_monotonically(a0 in unit_quat(), d in unit_quat()) {
        let (q, monotone) = regulate(a0, d, 10.0, 5000, true);
        prop_assert!(monotone);
        prop_assert!(dist(&q, &d) < 1e-6);
    }
}

#[test]
fn converges_from_beyond_a_half_turn_the_long_way() {
    // a = -exp(36 deg u) a_d, a . a_d = -cos(18 deg): as a rotation a is 36 degrees from a_d,
    // but e_o = -sin(18 deg) u points the "wrong" way, so w = -K e_o keeps turning about +u,
    // through 324 degrees, to reach +a_d.
    let d = Quat::exp(&Vec3::new(0.2, -0.4, 0.1));
    let a0 = -(Quat::from_axis_angle(&Vec3::new(1.0, 1.0, 0.0), 0.2 * PI) * d);
    assert!((a0.dot(&d) + (0.1 * PI).cos()).abs() < 1e-15);
    let (q, monotone) = regulate(a0, d, 10.0, 6000, false);
    assert!(!monotone, "expected unwinding");
    assert!(q.angle_to(&d) < 1e-6 && q.dot(&d) > 0.0);
    // With the hemisphere chosen per step it turns straight back through 36 degrees.
    let (q, monotone) = regulate(a0, d, 10.0, 6000, true);
    assert!(monotone);
    assert!(q.angle_to(&d) < 1e-6);
}

#[test]
fn converges_from_a_170_degree_error_f32() {
    let d = Quat::<f32>::exp(&Vec3::new(0.3, 0.0, -0.2));
    let mut q = Quat::from_axis_angle(&Vec3::new(0.0, 1.0, 1.0), 170f32.to_radians()) * d;
    assert!(q.angle_to(&d) > 2.9);
    for _ in 0..5000 {
        q = q.integrate(&(-orientation_error(&q, &d) * 10.0), 1e-3);
    }
    assert!(q.angle_to(&d) < 1e-3, "angle left {}", q.angle_to(&d));
}
