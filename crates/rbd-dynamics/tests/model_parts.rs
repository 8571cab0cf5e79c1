//! `Model::from_parts`, the const path for generated models: it accepts what `Model::new`
//! builds and refuses hand-made invalid parts with the error `Model::new` would give.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use nalgebra::SVector;
use rbd_dynamics::robots::BUILTIN;
use rbd_dynamics::{Joint, Model, ModelError, ModelParts};
use spatial_algebra::{Axis, Inertia, Mat3, Transform, Vec3};

fn sarcos32() -> ModelParts<f32, 7> {
    Model::<f32, 7>::new(BUILTIN[0].spec).unwrap().parts()
}

#[test]
fn accepts_every_builtin_model_in_both_scalars() {
    for b in &BUILTIN {
        let m64 = Model::<f64, 7>::new(b.spec).unwrap();
        assert_eq!(Model::<f64, 7>::from_parts(m64.parts()), Ok(m64), "{}", b.name);
        let m32 = Model::<f32, 7>::new(b.spec).unwrap();
        assert_eq!(Model::<f32, 7>::from_parts(m32.parts()), Ok(m32), "{}", b.name);
    }
}

#[test]
fn accepts_point_masses_and_massless_bodies() {
    // I_c = 0 puts the pseudo-inertia on the boundary of the positive semidefinite cone.
    let mut p = sarcos32();
    p.inertias[3] = Inertia::from_com(1.5, Vec3::new(0.01, -0.2, 0.3), Mat3::zeros());
    p.inertias[6] = Inertia::zero();
    assert!(Model::<f32, 7>::from_parts(p).is_ok());
}

fn refused(change: impl Fn(&mut ModelParts<f32, 7>)) -> ModelError {
    let mut p = sarcos32();
    change(&mut p);
    Model::<f32, 7>::from_parts(p).expect_err("invalid parts accepted")
}

fn with_joint(p: &mut ModelParts<f32, 7>, i: usize, axis: Axis<f32>, parent: Option<usize>) {
    let j = p.joints[i];
    p.joints[i] = Joint::new(j.kind(), axis, parent, *j.placement());
}

#[test]
fn refuses_invalid_parts_with_the_reason() {
    use ModelError::*;
    assert_eq!(refused(|p| p.inertias[2].m = f32::NAN), NonFinite(2));
    assert_eq!(refused(|p| p.gravity.z = f32::INFINITY), NonFinite(7));
    assert_eq!(refused(|p| with_joint(p, 3, Axis::Z, Some(3))), BadParent(3));
    assert_eq!(refused(|p| with_joint(p, 4, Axis::Z, Some(5))), BadParent(4));
    let long = Axis::General(Vec3::new(0.6, 0.8, 0.1));
    assert_eq!(refused(|p| with_joint(p, 1, long, Some(0))), ZeroAxis(1));
    let sheared =
        Transform::new(Mat3::new(1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0), Vec3::zeros());
    assert_eq!(
        refused(|p| p.joints[2] = Joint::new(p.joints[2].kind(), Axis::Z, Some(1), sheared)),
        BadRotation(2)
    );
    let mirrored = Transform::new(Mat3::from_diagonal(&Vec3::new(1.0, 1.0, -1.0)), Vec3::zeros());
    assert_eq!(refused(|p| p.ee_placement = mirrored), BadRotation(7));
    assert_eq!(refused(|p| p.inertias[5].m = -1.0), NegativeMass(5));
    // Principal moments 1, 1, 3 break the triangle inequality although I_c is positive
    // definite; an asymmetric I and a first moment without mass are not bodies either.
    let thin = Inertia::from_com(
        2.0,
        Vec3::new(0.0, 0.0, 0.1),
        Mat3::from_diagonal(&Vec3::new(1.0, 1.0, 3.0)),
    );
    assert_eq!(refused(|p| p.inertias[4] = thin), BadInertia(4));
    assert_eq!(refused(|p| p.inertias[0].I[(0, 1)] = 1e-3), BadInertia(0));
    assert_eq!(refused(|p| p.inertias[6] = Inertia { m: 0.0, ..p.inertias[6] }), BadInertia(6));
    assert_eq!(refused(|p| p.q_min[3] = p.q_max[3] + 0.1), BadLimits(3));
    assert_eq!(refused(|p| p.tau_max[1] = -1.0), BadLimits(1));
    assert_eq!(refused(|p| p.viscous = SVector::repeat(-0.1)), BadLimits(0));
    assert_eq!(refused(|p| p.ee_parent = 7), BadEndEffector);
}

#[test]
fn agrees_with_new_on_an_invalid_spec() {
    // A spec refused by `Model::new` for its inertia is refused by `from_parts` after the
    // same conversion (done by hand here, since `new` builds nothing from it).
    let mut spec = *BUILTIN[0].spec;
    spec.joints[2].inertia_com = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.5]];
    assert_eq!(Model::<f64, 7>::new(&spec), Err(ModelError::BadInertia(2)));
    let js = &spec.joints[2];
    let body =
        Inertia::from_com(js.mass, Vec3::from(js.com), Mat3::from_fn(|r, c| js.inertia_com[r][c]));
    let mut p = Model::<f64, 7>::new(BUILTIN[0].spec).unwrap().parts();
    p.inertias[2] = body;
    assert_eq!(Model::<f64, 7>::from_parts(p), Err(ModelError::BadInertia(2)));
}

#[test]
fn with_inertias_and_viscous_are_checked_unless_named_unchecked() {
    let m = Model::<f64, 7>::new(BUILTIN[0].spec).unwrap();
    let mut inertias = *m.inertias();
    assert_eq!(m.with_inertias(inertias), Ok(m));
    inertias[3].I = -inertias[3].I;
    assert_eq!(m.with_inertias(inertias), Err(ModelError::BadInertia(3)));
    inertias[5].m = -1.0;
    assert_eq!(m.with_inertias(inertias), Err(ModelError::BadInertia(3)));
    assert_eq!(m.with_inertias_unchecked(inertias).inertias(), &inertias);
    let mut viscous = *m.viscous();
    viscous[6] = -0.1;
    assert_eq!(m.with_viscous(viscous), Err(ModelError::BadLimits(6)));
    assert_eq!(m.with_viscous_unchecked(viscous).viscous(), &viscous);
    let m32 = Model::<f32, 7>::new(BUILTIN[0].spec).unwrap();
    let mut inertias = *m32.inertias();
    inertias[1].m = -2.0;
    assert_eq!(m32.with_inertias(inertias), Err(ModelError::NegativeMass(1)));
}
