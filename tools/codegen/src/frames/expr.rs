//! Values of the test vector as Rust expressions of `frames.rs`: `f32` arrays, nalgebra
//! vectors and matrices (column-major `ArrayStorage`, as nalgebra stores them), the model
//! as its parts validated in const evaluation, the controllers' configuration with every
//! field named. Numbers print with `{:?}`, the shortest text that parses back to the same
//! `f32` bits, so the firmware compiles exactly the host's values.
use nalgebra::SVector;
use rbd_dynamics::Model;
use spatial_algebra::{Axis, Inertia, Mat3, Transform, Vec3};
use std::fmt::Write as _;
use taskspace_control::config::{AccelGains, Derivatives};
use taskspace_control::Config;

/// `[a, b, ...]`.
pub(super) fn array<const K: usize>(a: &[f32; K]) -> String {
    let items: Vec<String> = a.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

/// A 3-vector.
fn vec3(v: &Vec3<f32>) -> String {
    format!("Matrix::from_array_storage(ArrayStorage([{}]))", array(&[v.x, v.y, v.z]))
}

/// An `N`-vector.
fn svec<const N: usize>(v: &SVector<f32, N>) -> String {
    let a: [f32; N] = (*v).into();
    format!("Matrix::from_array_storage(ArrayStorage([{}]))", array(&a))
}

/// Column-major, as `ArrayStorage` stores it.
fn mat3(m: &Mat3<f32>) -> String {
    let cols: Vec<String> = (0..3).map(|c| array(&[m[(0, c)], m[(1, c)], m[(2, c)]])).collect();
    format!("Matrix::from_array_storage(ArrayStorage([{}]))", cols.join(", "))
}

/// A rigid transform: rotation, translation.
fn transform(x: &Transform<f32>) -> String {
    format!("Transform {{ rot: {}, trans: {} }}", mat3(&x.rot), vec3(&x.trans))
}

/// A spatial inertia: mass, first moment, rotational inertia about the origin.
fn inertia(i: &Inertia<f32>) -> String {
    format!("Inertia {{ m: {:?}, h: {}, I: {} }}", i.m, vec3(&i.h), mat3(&i.I))
}

/// `model` as a Rust expression: its parts, validated by `Model::from_parts` in const
/// evaluation, so an invalid model fails to compile the firmware.
pub(super) fn model_expr<const N: usize>(model: &Model<f32, N>) -> String {
    let mut s = String::from("match Model::<f32, N>::from_parts(ModelParts {\n    joints: [\n");
    for j in model.joints() {
        let axis = match j.axis() {
            Axis::X => "Axis::X".to_string(),
            Axis::Y => "Axis::Y".to_string(),
            Axis::Z => "Axis::Z".to_string(),
            Axis::General(v) => format!("Axis::General({})", vec3(v)),
        };
        let _ = writeln!(
            s,
            "        Joint::new(\n            JointType::{:?},\n            {axis},\n            \
             {:?},\n            {},\n        ),",
            j.kind(),
            j.parent(),
            transform(j.placement())
        );
    }
    s.push_str("    ],\n    inertias: [\n");
    for i in model.inertias() {
        let _ = writeln!(s, "        {},", inertia(i));
    }
    s.push_str("    ],\n");
    for (name, v) in [
        ("viscous", model.viscous()),
        ("q_min", model.q_min()),
        ("q_max", model.q_max()),
        ("qd_max", model.qd_max()),
        ("tau_max", model.tau_max()),
    ] {
        let _ = writeln!(s, "    {name}: {},", svec(v));
    }
    let _ = writeln!(s, "    gravity: {},", vec3(model.gravity()));
    let _ = writeln!(s, "    ee_parent: {},", model.ee_parent());
    let _ = writeln!(s, "    ee_placement: {},", transform(model.ee_placement()));
    s.push_str(
        "}) {\n    Ok(m) => m,\n    Err(_) => panic!(\"the generated model is invalid\"),\n}",
    );
    s
}

/// `config` as a Rust expression (every field named: a new one fails to compile the
/// firmware until it is written here).
pub(super) fn config_expr<const N: usize>(c: &Config<f32, N>) -> String {
    let acc = |g: &AccelGains<f32>| {
        format!("AccelGains {{ kp: {:?}, kd: {:?}, ko: {:?}, kwo: {:?} }}", g.kp, g.kd, g.ko, g.kwo)
    };
    let (j, n) = (&c.joint, &c.null);
    let derivatives = match c.hhs_derivatives {
        Derivatives::Analytic => "Analytic",
        #[allow(unreachable_patterns)]
        _ => "Numerical",
    };
    format!(
        "Config {{\n    vel: VelocityGains {{ kp: {:?}, ko: {:?} }},\n    acc: {},\n    hhs: {},\n    \
         joint: JointGains {{\n        kqp: {},\n        kqd: {},\n        ksafe: {},\n        \
         klimit: {},\n        dlimit: {},\n    }},\n    \
         null: NullSpace {{\n        alpha: {:?},\n        alpha_velocity: {:?},\n        kw: {},\n        q_rest: {},\n        \
         kn: {:?},\n        kqd: {},\n        inertia: {},\n        osc_inertia: {},\n        \
         kinematic_inertia: {:?},\n    }},\n    \
         damping: Damping {{ eps: {:?}, lambda_max: {:?} }},\n    cutoff_hz: {:?},\n    \
         hhs_derivatives: Derivatives::{derivatives},\n    mass_check: MassCheck::{:?},\n    \
         shortest_path: {},\n}}",
        c.vel.kp,
        c.vel.ko,
        acc(&c.acc),
        acc(&c.hhs),
        svec(&j.kqp),
        svec(&j.kqd),
        svec(&j.ksafe),
        svec(&j.klimit),
        svec(&j.dlimit),
        n.alpha,
        n.alpha_velocity,
        svec(&n.kw),
        svec(&n.q_rest),
        n.kn,
        svec(&n.kqd),
        svec(&n.inertia),
        svec(&n.osc_inertia),
        n.kinematic_inertia,
        c.damping.eps,
        c.damping.lambda_max,
        c.cutoff_hz,
        c.mass_check,
        c.shortest_path,
    )
}
