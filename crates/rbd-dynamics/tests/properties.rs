//! Property tests of the dynamics algorithms on random chains and trees, plus hand-computed
//! cases where a sign error could hide.
//!
//! Random models: 3 or 7 joints, mostly revolute, some prismatic, coordinate and general
//! axes, random placements (rotation + 0.1-0.5 m translation), physical inertias (mass
//! 0.5-5 kg, COM offsets, principal moments satisfying the triangle inequalities), random
//! gravity and end-effector placement. The identities checked tie the algorithms to each
//! other (ABA inverts RNEA, CRBA columns are RNEA differences, ...), and the hand cases tie
//! RNEA to textbook closed forms, so together they pin every algorithm.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]
#![allow(non_snake_case)]

use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector6};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use rbd_dynamics::params::{inertia_from_params, params_from_inertia, LinkParams};
use rbd_dynamics::regressor::{regressor, Regressor};
use rbd_dynamics::{
    aba, crba, jacobian, jacobian_dot, kinematics, rnea, state, Cholesky, Data, JointSpec, Model,
    ModelSpec, NotPositiveDefinite, Real,
};
use spatial_algebra::{Inertia, JointType, Mat3, Vec3};

fn cfg() -> Config {
    Config {
        cases: 256,
        rng_seed: RngSeed::Fixed(12345),
        failure_persistence: None,
        ..Config::default()
    }
}

// ---------------------------------------------------------------- random models

const I3: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// A rotation matrix from a (not necessarily unit) quaternion; identity if degenerate.
fn rot_from_quat(q: [f64; 4]) -> [[f64; 3]; 3] {
    let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    if n < 0.1 {
        return I3;
    }
    let [w, x, y, z] = q.map(|c| c / n);
    [
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
        [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
        [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
    ]
}

fn rotation() -> impl Strategy<Value = [[f64; 3]; 3]> {
    prop::array::uniform::<_, 4>(-1.0..1.0f64).prop_map(rot_from_quat)
}

fn unit_axis() -> impl Strategy<Value = [f64; 3]> {
    let general = prop::array::uniform::<_, 3>(-1.0..1.0f64).prop_map(|a| {
        let n = a.iter().map(|x| x * x).sum::<f64>().sqrt();
        if n < 0.1 {
            [0.0, 0.0, -1.0]
        } else {
            a.map(|x| x / n)
        }
    });
    prop_oneof![
        2 => Just([1.0, 0.0, 0.0]),
        2 => Just([0.0, 1.0, 0.0]),
        3 => Just([0.0, 0.0, 1.0]),
        3 => general,
    ]
}

/// Translation of length 0.1-0.5 m in a random direction.
fn translation() -> impl Strategy<Value = [f64; 3]> {
    (unit_axis(), 0.1..0.5f64).prop_map(|(d, l)| d.map(|x| x * l))
}

/// `R diag(a, b, c) R^T` with the principal moments satisfying the triangle inequalities.
fn inertia_com() -> impl Strategy<Value = [[f64; 3]; 3]> {
    (0.01..0.1f64, 0.01..0.1f64, 0.05..0.95f64, rotation()).prop_map(|(a, b, t, r)| {
        let lo = (a - b).abs();
        let c = lo + t * (a + b - lo);
        let R = Matrix3::from_fn(|i, j| r[i][j]);
        let I = R * Matrix3::from_diagonal(&Vector3::new(a, b, c)) * R.transpose();
        let S = (I + I.transpose()) * 0.5;
        [0, 1, 2].map(|i| [0, 1, 2].map(|j| S[(i, j)]))
    })
}

fn joint() -> impl Strategy<Value = JointSpec> {
    let kind = prop_oneof![4 => Just(JointType::Revolute), 1 => Just(JointType::Prismatic)];
    let com = prop::array::uniform::<_, 3>(-0.1..0.1f64);
    (kind, unit_axis(), translation(), rotation(), 0.5..5.0f64, com, inertia_com(), 0.0..2.0f64)
        .prop_map(|(kind, axis, xyz, rot, mass, com, inertia_com, viscous)| JointSpec {
            kind,
            axis,
            parent: None,
            xyz,
            rot,
            mass,
            com,
            inertia_com,
            q_min: -3.0,
            q_max: 3.0,
            qd_max: 10.0,
            tau_max: 100.0,
            viscous,
        })
}

/// A chain (`parent = i - 1`) or, one time in four, a random tree.
fn model<const N: usize>() -> impl Strategy<Value = ModelSpec<N>> {
    let topology =
        prop_oneof![3 => Just(None), 1 => prop::array::uniform::<_, N>(0..64usize).prop_map(Some)];
    let gravity = (unit_axis(), 5.0..15.0f64).prop_map(|(d, g)| d.map(|x| x * g));
    (prop::array::uniform::<_, N>(joint()), topology, gravity, translation(), rotation()).prop_map(
        |(mut joints, tree, gravity, ee_xyz, ee_rot)| {
            for (i, j) in joints.iter_mut().enumerate() {
                j.parent = match (i, &tree) {
                    (0, _) => None,
                    (_, None) => Some(i - 1),
                    (_, Some(r)) => Some(r[i] % i),
                };
            }
            ModelSpec { joints, gravity, ee_parent: N - 1, ee_xyz, ee_rot }
        },
    )
}

fn state<const N: usize>() -> impl Strategy<Value = [SVector<f64, N>; 3]> {
    let v = || prop::array::uniform::<_, N>(-2.0..2.0f64).prop_map(SVector::<f64, N>::from);
    (v(), v(), v()).prop_map(|(q, qd, qdd)| [q, qd, qdd])
}

fn cast<T: Real, const N: usize>(x: &SVector<f64, N>) -> SVector<T, N> {
    x.map(T::c)
}

fn max_abs<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> f64 {
    m.abs().max()
}

fn unit<const N: usize>(j: usize) -> SVector<f64, N> {
    SVector::from_fn(|i, _| if i == j { 1.0 } else { 0.0 })
}

// ---------------------------------------------------------------- identities, f64

fn aba_inverts_rnea<const N: usize>(spec: &ModelSpec<N>, [q, qd, qdd]: &[SVector<f64, N>; 3]) {
    let m = Model::<f64, N>::new(spec).unwrap();
    let mut d = Data::new();
    let tau = *rnea::rnea(&m, &mut d, q, qd, qdd);
    let back = *aba::aba(&m, &mut d, q, qd, &tau);
    let err = max_abs(&(back - qdd));
    assert!(err < 1e-9 * (1.0 + max_abs(qdd)), "ABA(RNEA(qdd)) - qdd = {err:e}");
}

fn crba_matches_rnea<const N: usize>(spec: &ModelSpec<N>, [q, ..]: &[SVector<f64, N>; 3]) {
    let m = Model::<f64, N>::new(spec).unwrap();
    let mut d = Data::new();
    let zero = SVector::<f64, N>::zeros();
    let M = *crba::crba(&m, &mut d, q);
    let g = *rnea::rnea(&m, &mut d, q, &zero, &zero);
    assert!(max_abs(&(g - *rnea::gravity(&m, &mut d, q))) < 1e-12 * (1.0 + max_abs(&g)));
    for j in 0..N {
        let col = *rnea::rnea(&m, &mut d, q, &zero, &unit(j)) - g;
        let err = max_abs(&(col - M.column(j)));
        assert!(err < 1e-10 * (1.0 + max_abs(&M)), "column {j}: {err:e}");
    }
    assert_eq!(M, M.transpose(), "M not symmetric");
    let chol = Cholesky::factor(&M).expect("M positive definite");
    assert!(chol.min_diag() > 0.0);
}

fn compute_all_matches_parts<const N: usize>(
    spec: &ModelSpec<N>,
    [q, qd, _]: &[SVector<f64, N>; 3],
) {
    let m = Model::<f64, N>::new(spec).unwrap();
    let (mut all, mut d) = (Data::new(), Data::new());
    state::compute_all(&m, &mut all, q, qd);
    let M = *crba::crba(&m, &mut d, q);
    let nle = *rnea::nle(&m, &mut d, q, qd);
    kinematics::forward_kinematics_vel(&m, &mut d, q, qd);
    jacobian::ee_jacobian(&m, &mut d);
    jacobian::ee_acc_bias(&m, &mut d, qd);
    let tol = |x: f64| 1e-11 * (1.0 + x);
    assert!(max_abs(&(all.M - M)) < tol(max_abs(&M)), "M");
    assert!(max_abs(&(all.nle - nle)) < tol(max_abs(&nle)), "nle");
    assert!(max_abs(&(all.J - d.J)) < tol(1.0), "J");
    assert!(max_abs(&(all.ee_bias - d.ee_bias)) < tol(max_abs(&d.ee_bias)), "ee_bias");
    assert!(max_abs(&(all.oX_ee.trans - d.oX_ee.trans)) < tol(1.0), "EE position");
    assert!(max_abs(&(all.oX_ee.rot - d.oX_ee.rot)) < tol(1.0), "EE rotation");
    // `nle` is also RNEA at qdd = 0.
    let r = *rnea::rnea(&m, &mut d, q, qd, &SVector::zeros());
    assert!(max_abs(&(r - nle)) < tol(max_abs(&nle)), "nle vs rnea");
}

fn regressor_reproduces_rnea<const N: usize>(
    spec: &ModelSpec<N>,
    [q, qd, qdd]: &[SVector<f64, N>; 3],
) {
    let m = Model::<f64, N>::new(spec).unwrap();
    let mut d = Data::new();
    let theta: [LinkParams<f64>; N] =
        core::array::from_fn(|i| params_from_inertia(&m.inertias()[i], m.viscous()[i]));
    let mut Y = Regressor::default();
    regressor(&m, &mut d, q, qd, qdd, &mut Y);
    let want = *rnea::rnea(&m, &mut d, q, qd, qdd) + m.viscous().component_mul(qd);
    let err = max_abs(&(Y.times(&theta) - want));
    assert!(err < 1e-10 * (1.0 + max_abs(&want)), "Y theta - tau = {err:e}");
}

/// EE pose along `q + qd t`.
fn ee_pose<const N: usize>(m: &Model<f64, N>, q: &SVector<f64, N>) -> (Vec3<f64>, Mat3<f64>) {
    let mut d = Data::new();
    kinematics::forward_kinematics(m, &mut d, q);
    (d.oX_ee.trans, d.oX_ee.rot)
}

/// `[linear; angular]` EE velocity by central differences of the pose along `q + qd t`.
fn fd_velocity<const N: usize>(
    m: &Model<f64, N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    h: f64,
) -> Vector6<f64> {
    let (p1, R1) = ee_pose(m, &(q + qd * h));
    let (p0, R0) = ee_pose(m, &(q - qd * h));
    let (_, R) = ee_pose(m, q);
    let lin = (p1 - p0) / (2.0 * h);
    let W = (R1 - R0) / (2.0 * h) * R.transpose();
    let ang = Vec3::new(W[(2, 1)] - W[(1, 2)], W[(0, 2)] - W[(2, 0)], W[(1, 0)] - W[(0, 1)]) * 0.5;
    Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
}

fn jacobian_matches_velocity<const N: usize>(
    spec: &ModelSpec<N>,
    [q, qd, _]: &[SVector<f64, N>; 3],
) {
    let m = Model::<f64, N>::new(spec).unwrap();
    let mut d = Data::new();
    kinematics::forward_kinematics_vel(&m, &mut d, q, qd);
    jacobian::ee_jacobian(&m, &mut d);
    let Jqd = d.J * qd;
    let v = Vector6::from(kinematics::ee_velocity(&m, &d).lin_ang());
    let scale = 1.0 + max_abs(&Jqd);
    assert!(max_abs(&(Jqd - v)) < 1e-12 * scale, "J qd vs ee_velocity");
    let fd = fd_velocity(&m, q, qd, 1e-6);
    assert!(
        max_abs(&(Jqd - fd)) < 1e-7 * scale,
        "J qd vs finite difference: {:e}",
        max_abs(&(Jqd - fd))
    );
}

fn bias_matches_finite_difference<const N: usize>(
    spec: &ModelSpec<N>,
    [q, qd, _]: &[SVector<f64, N>; 3],
) {
    let m = Model::<f64, N>::new(spec).unwrap();
    let mut d = Data::new();
    kinematics::forward_kinematics_vel(&m, &mut d, q, qd);
    jacobian::ee_acc_bias(&m, &mut d, qd);
    let bias = d.ee_bias;
    // d/dt (J(q + qd t) qd) at t = 0: the classical EE acceleration at qdd = 0.
    let h = 1e-5;
    let Jqd_at = |t: f64| {
        let mut d = Data::new();
        kinematics::forward_kinematics(&m, &mut d, &(q + qd * t));
        jacobian::ee_jacobian(&m, &mut d);
        d.J * qd
    };
    let fd = (Jqd_at(h) - Jqd_at(-h)) / (2.0 * h);
    let err = max_abs(&(bias - fd));
    assert!(err < 1e-6 * (1.0 + max_abs(&bias)), "Jdot qd vs finite difference: {err:e}");
}

fn jdot_from_jacobian_matches_spatial<const N: usize>(
    spec: &ModelSpec<N>,
    [q, qd, _]: &[SVector<f64, N>; 3],
) {
    let m = Model::<f64, N>::new(spec).unwrap();
    let mut d = Data::new();
    state::compute_all(&m, &mut d, q, qd);
    let spatial = jacobian_dot::ee_jacobian_dot(&m, &d);
    let hessian = jacobian_dot::from_jacobian(&d.J, qd);
    let err = max_abs(&(hessian - spatial));
    assert!(err < 1e-12 * (1.0 + max_abs(&spatial)), "Jdot from J vs spatial: {err:e}");
    assert!(max_abs(&(hessian * qd - d.ee_bias)) < 1e-12 * (1.0 + max_abs(&d.ee_bias)), "Jdot qd");
}

fn kinetic_energy_matches<const N: usize>(spec: &ModelSpec<N>, [q, qd, _]: &[SVector<f64, N>; 3]) {
    let m = Model::<f64, N>::new(spec).unwrap();
    let mut d = Data::new();
    let M = *crba::crba(&m, &mut d, q);
    kinematics::forward_kinematics_vel(&m, &mut d, q, qd);
    let bodies: f64 = (0..N).map(|i| m.inertias()[i].kinetic_energy(&d.v[i])).sum();
    let joint = 0.5 * (qd.transpose() * M * qd)[0];
    assert!((bodies - joint).abs() < 1e-11 * (1.0 + joint), "{bodies} vs {joint}");
}

proptest! {
    #![proptest_config(cfg())]

    #[test]
    fn aba_inverts_rnea_7(spec in model::<7>(), s in state::<7>()) { aba_inverts_rnea(&spec, &s) }
    #[test]
    fn aba_inverts_rnea_3(spec in model::<3>(), s in state::<3>()) { aba_inverts_rnea(&spec, &s) }
    #[test]
    fn crba_matches_rnea_7(spec in model::<7>(), s in state::<7>()) { crba_matches_rnea(&spec, &s) }
    #[test]
    fn crba_matches_rnea_3(spec in model::<3>(), s in state::<3>()) { crba_matches_rnea(&spec, &s) }
    #[test]
    fn compute_all_matches_parts_7(spec in model::<7>(), s in state::<7>()) { compute_all_matches_parts(&spec, &s) }
    #[test]
    fn regressor_reproduces_rnea_7(spec in model::<7>(), s in state::<7>()) { regressor_reproduces_rnea(&spec, &s) }
    #[test]
    fn regressor_reproduces_rnea_3(spec in model::<3>(), s in state::<3>()) { regressor_reproduces_rnea(&spec, &s) }
    #[test]
    fn jacobian_matches_velocity_7(spec in model::<7>(), s in state::<7>()) { jacobian_matches_velocity(&spec, &s) }
    #[test]
    fn bias_matches_finite_difference_7(spec in model::<7>(), s in state::<7>()) { bias_matches_finite_difference(&spec, &s) }
    #[test]
    fn bias_matches_finite_difference_3(spec in model::<3>(), s in state::<3>()) { bias_matches_finite_difference(&spec, &s) }
    #[test]
    fn jdot_from_jacobian_matches_spatial_7(spec in model::<7>(), s in state::<7>()) { jdot_from_jacobian_matches_spatial(&spec, &s) }
    #[test]
    fn jdot_from_jacobian_matches_spatial_3(spec in model::<3>(), s in state::<3>()) { jdot_from_jacobian_matches_spatial(&spec, &s) }
    #[test]
    fn kinetic_energy_matches_7(spec in model::<7>(), s in state::<7>()) { kinetic_energy_matches(&spec, &s) }

    #[test]
    fn f32_agrees_with_f64(spec in model::<7>(), s in state::<7>()) {
        f32_agrees_with_f64_impl(&spec, &s)
    }

    #[test]
    fn cholesky_solves(b in prop::array::uniform::<_, 49>(-1.0..1.0f64), x in prop::array::uniform::<_, 7>(-1.0..1.0f64)) {
        let B = SMatrix::<f64, 7, 7>::from_row_slice(&b);
        let A = B * B.transpose() + SMatrix::identity() * 0.1;
        let chol = Cholesky::factor(&A).unwrap();
        let L = chol.L;
        assert!(max_abs(&(L * L.transpose() - A)) < 1e-12 * max_abs(&A));
        assert!((0..7).all(|i| (i + 1..7).all(|j| L[(i, j)] == 0.0)), "L not lower triangular");
        let x = SVector::<f64, 7>::from(x);
        let sol = chol.solve(&(A * x));
        assert!(max_abs(&(sol - x)) < 1e-10, "solve: {:e}", max_abs(&(sol - x)));
        let X = SMatrix::<f64, 7, 3>::from_fn(|i, j| x[i] * (j as f64 + 1.0) - j as f64);
        assert!(max_abs(&(chol.solve_mat(&(A * X)) - X)) < 1e-9);
    }

    #[test]
    fn cholesky_rejects_indefinite(b in prop::array::uniform::<_, 25>(-1.0..1.0f64), k in 0..5usize, neg in 0.01..1.0f64) {
        // Q diag(..., -neg, ...) Q^T with an orthogonal Q has exactly one negative eigenvalue.
        let Q = SMatrix::<f64, 5, 5>::from_row_slice(&b).qr().q();
        let D = SMatrix::<f64, 5, 5>::from_diagonal(&SVector::from_fn(|i, _| if i == k { -neg } else { 1.0 + i as f64 }));
        let A = Q * D * Q.transpose();
        assert!(Cholesky::factor(&A).is_err());
    }

    #[test]
    fn params_round_trip(m in 0.0..5.0f64, h in prop::array::uniform::<_, 3>(-1.0..1.0f64), I in inertia_com(), d in 0.0..3.0f64) {
        let In = Inertia { m, h: Vec3::from(h), I: Matrix3::from_fn(|i, j| I[i][j]) };
        let (back, d2) = inertia_from_params(&params_from_inertia(&In, d));
        assert_eq!(back, In);
        assert_eq!(d2, d);
    }
}

// ---------------------------------------------------------------- f32

fn f32_agrees_with_f64_impl<const N: usize>(
    spec: &ModelSpec<N>,
    [q, qd, qdd]: &[SVector<f64, N>; 3],
) {
    let (m64, m32) = (Model::<f64, N>::new(spec).unwrap(), Model::<f32, N>::new(spec).unwrap());
    let (mut d64, mut d32) = (Data::<f64, N>::new(), Data::<f32, N>::new());
    let (q32, qd32, qdd32) = (cast::<f32, N>(q), cast::<f32, N>(qd), cast::<f32, N>(qdd));
    let wide = |x: &SMatrix<f32, N, 1>| x.map(f64::from);
    // ABA inverts RNEA in f32 too.
    let tau32 = *rnea::rnea(&m32, &mut d32, &q32, &qd32, &qdd32);
    let back = *aba::aba(&m32, &mut d32, &q32, &qd32, &tau32);
    assert!(max_abs(&(wide(&back) - qdd)) < 1e-2 * (1.0 + max_abs(qdd)), "f32 ABA(RNEA)");
    // RNEA and CRBA agree with f64.
    let tau64 = *rnea::rnea(&m64, &mut d64, q, qd, qdd);
    assert!(max_abs(&(wide(&tau32) - tau64)) < 1e-4 * (1.0 + max_abs(&tau64)), "f32 RNEA");
    let M64 = *crba::crba(&m64, &mut d64, q);
    let M32 = crba::crba(&m32, &mut d32, &q32).map(f64::from);
    assert!(max_abs(&(M32 - M64)) < 1e-4 * (1.0 + max_abs(&M64)), "f32 CRBA");
    assert!(Cholesky::factor(&crba::crba(&m32, &mut d32, &q32).clone_owned()).is_ok());
    // Jacobian and bias agree with f64.
    state::compute_all(&m64, &mut d64, q, qd);
    state::compute_all(&m32, &mut d32, &q32, &qd32);
    assert!(max_abs(&(d32.J.map(f64::from) - d64.J)) < 1e-4, "f32 J");
    let b64 = d64.ee_bias;
    assert!(
        max_abs(&(d32.ee_bias.map(f64::from) - b64)) < 1e-3 * (1.0 + max_abs(&b64)),
        "f32 Jdot qd"
    );
    assert!(
        max_abs(&(d32.nle.map(f64::from) - d64.nle)) < 1e-4 * (1.0 + max_abs(&d64.nle)),
        "f32 nle"
    );
    // J qd is the EE velocity.
    kinematics::forward_kinematics_vel(&m32, &mut d32, &q32, &qd32);
    jacobian::ee_jacobian(&m32, &mut d32);
    let v = kinematics::ee_velocity(&m32, &d32).lin_ang();
    let Jqd = d32.J * qd32;
    assert!((0..6).all(|r| (Jqd[r] - v[r]).abs() < 1e-4 * (1.0 + Jqd.abs().max())), "f32 J qd");
}

// ---------------------------------------------------------------- Cholesky edge cases

#[test]
fn cholesky_rejects_bad_matrices_without_panicking() {
    let ok = SMatrix::<f64, 3, 3>::new(4.0, 2.0, 0.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0);
    assert!(Cholesky::factor(&ok).is_ok());
    let indefinite = SMatrix::<f64, 3, 3>::new(1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0);
    assert_eq!(Cholesky::factor(&indefinite), Err(NotPositiveDefinite { pivot: 1 }));
    assert_eq!(Cholesky::factor(&-ok), Err(NotPositiveDefinite { pivot: 0 }));
    assert_eq!(
        Cholesky::factor(&SMatrix::<f64, 3, 3>::zeros()),
        Err(NotPositiveDefinite { pivot: 0 })
    );
    let mut nan = ok;
    nan[(2, 2)] = f64::NAN;
    assert_eq!(Cholesky::factor(&nan), Err(NotPositiveDefinite { pivot: 2 }));
    let mut nan_off = ok;
    nan_off[(2, 0)] = f64::NAN;
    assert!(Cholesky::factor(&nan_off).is_err());
    let mut inf = ok;
    inf[(0, 0)] = f64::INFINITY;
    assert!(Cholesky::factor(&inf).is_err());
    // Semidefinite (singular) is not definite.
    let singular = SMatrix::<f64, 2, 2>::new(1.0, 1.0, 1.0, 1.0);
    assert_eq!(Cholesky::factor(&singular), Err(NotPositiveDefinite { pivot: 1 }));
    let f = SMatrix::<f32, 2, 2>::new(f32::NAN, 0.0, 0.0, 1.0);
    assert!(Cholesky::factor(&f).is_err());
}

#[test]
fn cholesky_hand_case() {
    // [[4, 2], [2, 3]] = L L^T with L = [[2, 0], [1, sqrt 2]].
    let A = SMatrix::<f64, 2, 2>::new(4.0, 2.0, 2.0, 3.0);
    let c = Cholesky::factor(&A).unwrap();
    assert!((c.L - SMatrix::<f64, 2, 2>::new(2.0, 0.0, 1.0, 2f64.sqrt())).abs().max() < 1e-15);
    let x = c.solve(&SVector::<f64, 2>::new(2.0, 1.0));
    // A^-1 = [[3, -2], [-2, 4]] / 8.
    assert!((x - SVector::<f64, 2>::new(0.5, 0.0)).abs().max() < 1e-15);
    let c32 = Cholesky::factor(&A.map(|x| x as f32)).unwrap();
    assert!(
        (c32.solve(&SVector::<f32, 2>::new(2.0, 1.0)) - SVector::<f32, 2>::new(0.5, 0.0))
            .abs()
            .max()
            < 1e-6
    );
}

// ---------------------------------------------------------------- parameters

#[test]
fn params_order_is_pinned() {
    // A point mass m at (0, 0, 1): h = m e_z, I about the origin = m diag(1, 1, 0).
    let m = 2.5;
    let In = Inertia::from_com(m, Vec3::new(0.0, 0.0, 1.0), Matrix3::zeros());
    let th = params_from_inertia(&In, 0.7);
    assert_eq!(th, [m, 0.0, 0.0, m, m, 0.0, 0.0, m, 0.0, 0.0, 0.7]);
    // Off-diagonals are the matrix entries (minus products of inertia): c = (1, 2, 0).
    let In = Inertia::from_com(1.0, Vec3::new(1.0, 2.0, 0.0), Matrix3::zeros());
    let th = params_from_inertia(&In, 0.0);
    assert_eq!(th, [1.0, 1.0, 2.0, 0.0, 4.0, -2.0, 0.0, 1.0, 0.0, 5.0, 0.0]);
}

// ---------------------------------------------------------------- hand-computed cases

const G: f64 = 9.81;

fn link(
    kind: JointType,
    axis: [f64; 3],
    parent: Option<usize>,
    xyz: [f64; 3],
    mass: f64,
    com: [f64; 3],
    izz: f64,
) -> JointSpec {
    JointSpec {
        kind,
        axis,
        parent,
        xyz,
        rot: I3,
        mass,
        com,
        inertia_com: [[izz, 0.0, 0.0], [0.0, izz, 0.0], [0.0, 0.0, izz]],
        q_min: -10.0,
        q_max: 10.0,
        qd_max: 10.0,
        tau_max: 100.0,
        viscous: 0.0,
    }
}

fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() < 1e-12 * (1.0 + b.abs()), "{what}: {a} vs {b}");
}

#[test]
fn pendulum_about_z_with_gravity_along_minus_y() {
    let (m, l, Ic, L) = (2.0, 0.3, 0.05, 0.5);
    let spec = ModelSpec {
        joints: [link(JointType::Revolute, [0.0, 0.0, 1.0], None, [0.0; 3], m, [l, 0.0, 0.0], Ic)],
        gravity: [0.0, -G, 0.0],
        ee_parent: 0,
        ee_xyz: [L, 0.0, 0.0],
        ee_rot: I3,
    };
    let model = Model::<f64, 1>::new(&spec).unwrap();
    let mut d = Data::new();
    for &(q, qd, qdd) in &[(0.3f64, 1.5f64, -0.7f64), (-2.0, -0.4, 2.0), (1.2, 0.0, 0.0)] {
        let (q, qd, qdd) = (SVector::from([q]), SVector::from([qd]), SVector::from([qdd]));
        let (s, c) = q[0].sin_cos();
        // Torque holding the COM at (l cos q, l sin q) against gravity -y: m g l cos q.
        let M = Ic + m * l * l;
        let g = m * G * l * c;
        close(crba::crba(&model, &mut d, &q)[(0, 0)], M, "M");
        close(rnea::gravity(&model, &mut d, &q)[0], g, "g");
        close(rnea::nle(&model, &mut d, &q, &qd)[0], g, "nle (no Coriolis with one joint)");
        close(rnea::rnea(&model, &mut d, &q, &qd, &qdd)[0], M * qdd[0] + g, "tau");
        close(aba::aba(&model, &mut d, &q, &qd, &SVector::from([1.0]))[0], (1.0 - g) / M, "qdd");
        state::compute_all(&model, &mut d, &q, &qd);
        let (J, b) = (d.J, d.ee_bias);
        let want_J = [-L * s, L * c, 0.0, 0.0, 0.0, 1.0];
        let want_b = [-L * c * qd[0] * qd[0], -L * s * qd[0] * qd[0], 0.0, 0.0, 0.0, 0.0];
        for r in 0..6 {
            close(J[(r, 0)], want_J[r], "J");
            close(b[r], want_b[r], "Jdot qd");
        }
        close(d.oX_ee.trans.x, L * c, "EE x");
        close(d.oX_ee.trans.y, L * s, "EE y");
    }
}

#[test]
fn pendulum_about_y_with_gravity_along_minus_z() {
    // Rotating about +y by q takes the COM at (l, 0, 0) to (l cos q, 0, -l sin q).
    let (m, l, Ic) = (1.5, 0.4, 0.02);
    let spec = ModelSpec {
        joints: [link(
            JointType::Revolute,
            [0.0, 1.0, 0.0],
            None,
            [0.0, 0.0, 0.2],
            m,
            [l, 0.0, 0.0],
            Ic,
        )],
        gravity: [0.0, 0.0, -G],
        ee_parent: 0,
        ee_xyz: [0.0; 3],
        ee_rot: I3,
    };
    let model = Model::<f64, 1>::new(&spec).unwrap();
    let mut d = Data::new();
    let q = SVector::from([0.7]);
    // V = -m g l sin q, so g(q) = -m g l cos q.
    close(rnea::gravity(&model, &mut d, &q)[0], -m * G * l * 0.7f64.cos(), "g");
    close(crba::crba(&model, &mut d, &q)[(0, 0)], Ic + m * l * l, "M");
}

#[test]
fn two_link_planar_arm_matches_textbook() {
    // Spong, Hutchinson & Vidyasagar, *Robot Modeling and Control*, sec. 7.4 (planar elbow).
    let (m1, m2, l1, lc1, lc2, I1, I2) = (1.3, 0.9, 0.6, 0.25, 0.2, 0.04, 0.03);
    let z = [0.0, 0.0, 1.0];
    let spec = ModelSpec {
        joints: [
            link(JointType::Revolute, z, None, [0.0; 3], m1, [lc1, 0.0, 0.0], I1),
            link(JointType::Revolute, z, Some(0), [l1, 0.0, 0.0], m2, [lc2, 0.0, 0.0], I2),
        ],
        gravity: [0.0, -G, 0.0],
        ee_parent: 1,
        ee_xyz: [0.5, 0.0, 0.0],
        ee_rot: I3,
    };
    let model = Model::<f64, 2>::new(&spec).unwrap();
    let mut d = Data::new();
    for &(q1, q2, qd1, qd2) in &[(0.3f64, -0.8f64, 1.1, -0.6), (2.0, 1.4, -0.3, 1.7)] {
        let (q, qd) = (SVector::from([q1, q2]), SVector::from([qd1, qd2]));
        let c2 = q2.cos();
        let M11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + I1 + I2;
        let M12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2;
        let M22 = m2 * lc2 * lc2 + I2;
        let h = -m2 * l1 * lc2 * q2.sin();
        let C = [h * (2.0 * qd1 * qd2 + qd2 * qd2), -h * qd1 * qd1];
        let g = [
            (m1 * lc1 + m2 * l1) * G * q1.cos() + m2 * lc2 * G * (q1 + q2).cos(),
            m2 * lc2 * G * (q1 + q2).cos(),
        ];
        let M = *crba::crba(&model, &mut d, &q);
        close(M[(0, 0)], M11, "M11");
        close(M[(0, 1)], M12, "M12");
        close(M[(1, 0)], M12, "M21");
        close(M[(1, 1)], M22, "M22");
        let gr = *rnea::gravity(&model, &mut d, &q);
        let nle = *rnea::nle(&model, &mut d, &q, &qd);
        for i in 0..2 {
            close(gr[i], g[i], "g");
            close(nle[i], C[i] + g[i], "C + g");
        }
    }
}

#[test]
fn prismatic_joint_lifts_a_mass() {
    let m = 3.0;
    let spec = ModelSpec {
        joints: [link(
            JointType::Prismatic,
            [0.0, 0.0, 1.0],
            None,
            [0.1, 0.2, 0.0],
            m,
            [0.05, 0.0, 0.1],
            0.01,
        )],
        gravity: [0.0, 0.0, -G],
        ee_parent: 0,
        ee_xyz: [0.0; 3],
        ee_rot: I3,
    };
    let model = Model::<f64, 1>::new(&spec).unwrap();
    let mut d = Data::new();
    let (q, qd, qdd) = (SVector::from([0.4]), SVector::from([0.8]), SVector::from([-1.3]));
    close(rnea::rnea(&model, &mut d, &q, &qd, &qdd)[0], m * (qdd[0] + G), "tau");
    close(crba::crba(&model, &mut d, &q)[(0, 0)], m, "M");
    close(rnea::gravity(&model, &mut d, &q)[0], m * G, "g");
    close(aba::aba(&model, &mut d, &q, &qd, &SVector::from([m * G]))[0], 0.0, "hover");
    // A prismatic axis pointing down: the same force lowers it.
    let mut down = spec;
    down.joints[0].axis = [0.0, 0.0, -1.0];
    let model = Model::<f64, 1>::new(&down).unwrap();
    close(rnea::rnea(&model, &mut d, &q, &qd, &qdd)[0], m * (qdd[0] - G), "tau, axis -z");
}
