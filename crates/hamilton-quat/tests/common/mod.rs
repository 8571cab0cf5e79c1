//! Shared proptest configuration and strategies for the hamilton-quat integration tests.
use hamilton_quat::{Quat, Vec3};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// Deterministic: fixed seed, no persistence files.
pub fn cfg(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(12345),
        failure_persistence: None,
        ..Config::default()
    }
}

/// A unit vector, uniformly distributed (rejection from the unit ball).
pub fn axis() -> impl Strategy<Value = Vec3<f64>> {
    prop::array::uniform3(-1.0_f64..1.0)
        .prop_filter("inside the ball, away from 0", |a| {
            let n2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
            (0.01..=1.0).contains(&n2)
        })
        .prop_map(|a| Vec3::new(a[0], a[1], a[2]).normalize())
}

/// A unit quaternion, uniformly distributed on S^3 (rejection from the 4-ball).
pub fn unit_quat() -> impl Strategy<Value = Quat<f64>> {
    prop::array::uniform4(-1.0_f64..1.0)
        .prop_filter("inside the ball, away from 0", |a| {
            let n2 = a.iter().map(|x| x * x).sum::<f64>();
            (0.01..=1.0).contains(&n2)
        })
        .prop_map(|a| Quat::from_array(a).normalize())
}

/// A rotation vector with angle in `[0, max_angle)`.
pub fn rotation_vector(max_angle: f64) -> impl Strategy<Value = Vec3<f64>> {
    (axis(), 0.0..max_angle).prop_map(|(u, a)| u * a)
}

/// Any vector with components in `[-10, 10]`.
pub fn vector() -> impl Strategy<Value = Vec3<f64>> {
    prop::array::uniform3(-10.0_f64..10.0).prop_map(|a| Vec3::new(a[0], a[1], a[2]))
}

/// `min(|a - b|, |a + b|)`: distance between two quaternions as rotations.
pub fn dist(a: &Quat<f64>, b: &Quat<f64>) -> f64 {
    let d = |s: f64| {
        let v = [a.w - s * b.w, a.x - s * b.x, a.y - s * b.y, a.z - s * b.z];
        v.iter().map(|x| x * x).sum::<f64>().sqrt()
    };
    d(1.0).min(d(-1.0))
}

/// To f32, component-wise.
pub fn q32(q: &Quat<f64>) -> Quat<f32> {
    Quat::new(q.w as f32, q.x as f32, q.y as f32, q.z as f32)
}
