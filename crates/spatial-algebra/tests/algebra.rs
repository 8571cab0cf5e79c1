//! Property tests of the spatial algebra: transform group laws, dense-matrix consistency,
//! cross products, power invariance, inertia transforms and joint-axis rotations.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
#![allow(non_snake_case)]

use nalgebra::{Rotation3, Unit, Vector6};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use spatial_algebra::{Axis, Force, Inertia, Mat3, Mat6, Motion, Transform, Vec3};

const TOL: f64 = 1e-12;

fn cfg() -> Config {
    Config {
        cases: 256,
        rng_seed: RngSeed::Fixed(12345),
        failure_persistence: None,
        ..Config::default()
    }
}

fn vec3(r: f64) -> impl Strategy<Value = Vec3<f64>> {
    prop::array::uniform3(-r..r).prop_map(|a| Vec3::new(a[0], a[1], a[2]))
}

fn unit_axis() -> impl Strategy<Value = Vec3<f64>> {
    vec3(1.0)
        .prop_filter("inside the ball, away from 0", |a| (0.01..=1.0).contains(&a.norm_squared()))
        .prop_map(|a| a.normalize())
}

/// A uniformly random rotation from a random unit quaternion (nalgebra, independent of the
/// code under test).
fn rotation() -> impl Strategy<Value = Mat3<f64>> {
    prop::array::uniform4(-1.0_f64..1.0)
        .prop_filter("inside the 4-ball", |a| {
            (0.01..=1.0).contains(&a.iter().map(|x| x * x).sum::<f64>())
        })
        .prop_map(|a| {
            let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                a[0], a[1], a[2], a[3],
            ));
            q.to_rotation_matrix().into_inner()
        })
}

fn transform() -> impl Strategy<Value = Transform<f64>> {
    (rotation(), vec3(2.0)).prop_map(|(R, p)| Transform::new(R, p))
}

fn motion() -> impl Strategy<Value = Motion<f64>> {
    (vec3(3.0), vec3(3.0)).prop_map(|(w, v)| Motion::new(w, v))
}

fn force() -> impl Strategy<Value = Force<f64>> {
    (vec3(3.0), vec3(3.0)).prop_map(|(n, f)| Force::new(n, f))
}

/// A physically consistent body: mass in [0.1, 10], centre of mass within 0.5 m, principal
/// moments satisfying the triangle inequality, random principal axes.
fn inertia() -> impl Strategy<Value = (f64, Vec3<f64>, Mat3<f64>)> {
    (0.1..10.0_f64, vec3(0.5), prop::array::uniform3(0.01..1.0_f64), rotation()).prop_map(
        |(m, c, d, R)| {
            // Principal moments of a mass distribution: Ixx = b + c etc. with b, c >= 0.
            let J = Vec3::new(d[1] + d[2], d[0] + d[2], d[0] + d[1]) * (0.1 * m);
            (m, c, R * Mat3::from_diagonal(&J) * R.transpose())
        },
    )
}

fn col(m: &Motion<f64>) -> Vector6<f64> {
    Vector6::from(m.ang_lin())
}

fn fcol(f: &Force<f64>) -> Vector6<f64> {
    Vector6::from(f.ang_lin())
}

fn close_m(a: &Motion<f64>, b: &Motion<f64>) -> bool {
    (col(a) - col(b)).norm() < TOL * (1.0 + col(a).norm())
}

fn close_f(a: &Force<f64>, b: &Force<f64>) -> bool {
    (fcol(a) - fcol(b)).norm() < TOL * (1.0 + fcol(a).norm())
}

fn close_x(a: &Transform<f64>, b: &Transform<f64>) -> bool {
    (a.rot - b.rot).norm() < TOL && (a.trans - b.trans).norm() < TOL
}

fn close6(a: &Mat6<f64>, b: &Mat6<f64>) -> bool {
    (a - b).norm() < TOL * (1.0 + a.norm())
}

proptest! {
    #![proptest_config(cfg())]

    #[test]
    #[allow(clippy::op_ref)] // exercises the by-reference impl on purpose
    fn inverse_and_associativity(A in transform(), B in transform(), C in transform()) {
        prop_assert!(close_x(&(A * A.inverse()), &Transform::identity()));
        prop_assert!(close_x(&(A.inverse() * A), &Transform::identity()));
        prop_assert!(close_x(&((A * B) * C), &(A * (B * C))));
        prop_assert!(close_x(&(A * B).inverse(), &(B.inverse() * A.inverse())));
        prop_assert_eq!(&A * &B, A * B);
    }

    #[test]
    fn composition_acts_like_successive_application(A in transform(), B in transform(), m in motion(), f in force(), p in vec3(2.0)) {
        let AB = A * B;
        prop_assert!(close_m(&AB.apply_motion(&m), &A.apply_motion(&B.apply_motion(&m))));
        prop_assert!(close_f(&AB.apply_force(&f), &A.apply_force(&B.apply_force(&f))));
        prop_assert!(close_m(&AB.inv_apply_motion(&m), &B.inv_apply_motion(&A.inv_apply_motion(&m))));
        prop_assert!((AB.point(&p) - A.point(&B.point(&p))).norm() < TOL);
        prop_assert!(close6(&AB.motion_matrix(), &(A.motion_matrix() * B.motion_matrix())));
        prop_assert!(close6(&AB.force_matrix(), &(A.force_matrix() * B.force_matrix())));
    }

    #[test]
    fn compact_and_dense_forms_agree(X in transform(), m in motion(), f in force()) {
        prop_assert!((col(&X.apply_motion(&m)) - X.motion_matrix() * col(&m)).norm() < TOL * 10.0);
        prop_assert!((fcol(&X.apply_force(&f)) - X.force_matrix() * fcol(&f)).norm() < TOL * 10.0);
        prop_assert!(close_m(&X.inv_apply_motion(&m), &X.inverse().apply_motion(&m)));
        prop_assert!(close_f(&X.inv_apply_force(&f), &X.inverse().apply_force(&f)));
        prop_assert!(close_m(&X.apply_motion(&X.inv_apply_motion(&m)), &m));
        prop_assert!(close_f(&X.apply_force(&X.inv_apply_force(&f)), &f));
        // X^* = X^-T.
        prop_assert!(close6(&(X.force_matrix().transpose() * X.motion_matrix()), &Mat6::identity()));
    }

    #[test]
    fn cross_products_match_their_matrices(a in motion(), m in motion(), f in force()) {
        prop_assert_eq!(a.crf(), -a.crm().transpose());
        prop_assert!((col(&a.cross_motion(&m)) - a.crm() * col(&m)).norm() < TOL * 10.0);
        prop_assert!((fcol(&a.cross_force(&f)) - a.crf() * fcol(&f)).norm() < TOL * 10.0);
        // a x a = 0, and crf is the dual of crm: (a x* f) . m = -f . (a x m).
        prop_assert!(col(&a.cross_motion(&a)).norm() < TOL * 10.0);
        prop_assert!((m.dot(&a.cross_force(&f)) + a.cross_motion(&m).dot(&f)).abs() < TOL * 100.0);
    }

    #[test]
    fn cross_products_are_covariant(X in transform(), a in motion(), m in motion(), f in force()) {
        // X (a x m) = (X a) x (X m), and likewise for forces.
        let (Xa, Xm) = (X.apply_motion(&a), X.apply_motion(&m));
        prop_assert!(close_m(&X.apply_motion(&a.cross_motion(&m)), &Xa.cross_motion(&Xm)));
        prop_assert!(close_f(&X.apply_force(&a.cross_force(&f)), &Xa.cross_force(&X.apply_force(&f))));
    }

    #[test]
    fn power_is_frame_invariant(X in transform(), m in motion(), f in force()) {
        let p = m.dot(&f);
        prop_assert!((X.apply_motion(&m).dot(&X.apply_force(&f)) - p).abs() < TOL * 100.0);
        prop_assert!((X.inv_apply_motion(&m).dot(&X.inv_apply_force(&f)) - p).abs() < TOL * 100.0);
    }

    #[test]
    fn inertia_transform_is_consistent(X in transform(), body in inertia(), m in motion()) {
        let (mass, c, I_c) = body;
        let I_b = Inertia::from_com(mass, c, I_c);
        let I_a = I_b.transformed(&X);
        // Momentum computed in b and moved to a equals momentum computed in a.
        let via_b = X.apply_force(&I_b.mul_motion(&X.inv_apply_motion(&m)));
        prop_assert!(close_f(&via_b, &I_a.mul_motion(&m)));
        let dense = X.force_matrix() * I_b.matrix() * X.inverse().motion_matrix();
        prop_assert!(close6(&I_a.matrix(), &dense));
        let back = I_a.inv_transformed(&X);
        prop_assert!(close6(&back.matrix(), &I_b.matrix()));
        // The body is the same: mass, centre of mass (as a point) and central inertia agree.
        prop_assert!((I_a.com().unwrap() - X.point(&c)).norm() < TOL);
        prop_assert!((I_a.inertia_about_com() - X.rot * I_c * X.rot.transpose()).norm() < TOL * 10.0);
        // Kinetic energy is a scalar.
        let ke = I_b.kinetic_energy(&m);
        prop_assert!((I_a.kinetic_energy(&X.apply_motion(&m)) - ke).abs() < TOL * (1.0 + ke));
        prop_assert!((I_b.matrix() * col(&m) - fcol(&I_b.mul_motion(&m))).norm() < TOL * 10.0);
    }

    #[test]
    fn from_com_round_trip(body in inertia(), other in inertia()) {
        let (m, c, I_c) = body;
        let I = Inertia::from_com(m, c, I_c);
        prop_assert!((I.com().unwrap() - c).norm() < TOL);
        prop_assert!((I.inertia_about_com() - I_c).norm() < TOL);
        prop_assert!(close6(&(I + Inertia::from_com(other.0, other.1, other.2)).matrix(),
            &(I.matrix() + Inertia::from_com(other.0, other.1, other.2).matrix())));
    }

    #[test]
    fn kinetic_energy_is_positive(body in inertia(), m in motion()) {
        prop_assume!(col(&m).norm() > 1e-3);
        let I = Inertia::from_com(body.0, body.1, body.2);
        prop_assert!(I.kinetic_energy(&m) > 0.0);
        prop_assert!(I.matrix().cholesky().is_some());
    }

    #[test]
    fn joint_rotations_match_rodrigues(u in unit_axis(), q in -4.0..4.0_f64) {
        let na = |v: Vec3<f64>| Rotation3::from_axis_angle(&Unit::new_normalize(v), q).into_inner();
        prop_assert!((Axis::General(u).rotation(q) - na(u)).norm() < TOL);
        for (a, v) in [(Axis::X, Vec3::x()), (Axis::Y, Vec3::y()), (Axis::Z, Vec3::z())] {
            prop_assert!((a.rotation(q) - na(v)).norm() < TOL);
            prop_assert!((a.rotation(q) - Axis::General(v).rotation(q)).norm() < TOL);
        }
    }

    #[test]
    fn power_is_frame_invariant_f32(X in transform(), m in motion(), f in force()) {
        let X32 = Transform::new(X.rot.cast::<f32>(), X.trans.cast::<f32>());
        let m32 = Motion::new(m.w.cast::<f32>(), m.v.cast::<f32>());
        let f32_ = Force::new(f.n.cast::<f32>(), f.f.cast::<f32>());
        let p = m32.dot(&f32_);
        prop_assert!((X32.apply_motion(&m32).dot(&X32.apply_force(&f32_)) - p).abs() < 1e-4);
    }
}
