//! Assembles the generated module of one robot: the type implementing [`crate::Dynamics`]
//! and one function per quantity, each body from the algorithm files of this folder.
use super::emit::Emitter;
use super::joint::{joint_pose, GenRobot};
use super::kinematics::{
    acceleration, classical_bias, ee_pose, jacobian, store_transform, velocity, world_pose,
};
use super::rnea::{backward, base_acceleration, body_force, forward, Inputs};
use super::spatial::{Mo, Xf};
use super::sym::Sym;
use core::fmt::Write;
use std::string::String;
use std::vec::Vec;
use std::{format, vec};

const IN: &str = "    ";

/// How the module is named and documented.
pub(crate) struct Header<'a> {
    /// Robot name in the description.
    pub(crate) robot: &'a str,
    /// End-effector frame name.
    pub(crate) ee: &'a str,
    /// Where the description came from.
    pub(crate) source: &'a str,
    /// The command that regenerates the file.
    pub(crate) command: &'a str,
    /// Name of the generated type (UpperCamelCase).
    pub(crate) type_name: &'a str,
    /// Path of rbd-dynamics as seen from the module.
    pub(crate) crate_path: &'a str,
}

struct Kin {
    X: Vec<Xf>,
    oX: Vec<Xf>,
    v: Vec<Mo>,
    a: Vec<Mo>,
}

/// The forward sweep shared by the kinematic functions: poses, world poses, and with
/// `vel` velocities and accelerations at `qdd = 0` from the base acceleration `a_0`.
fn sweep(
    em: &mut Emitter,
    r: &GenRobot,
    vel: bool,
    a_0: &Mo,
    forces: bool,
) -> (Kin, Vec<super::spatial::Fo>) {
    let mut k = Kin { X: vec![], oX: vec![], v: vec![], a: vec![] };
    let mut f = vec![];
    for (i, j) in r.joints.iter().enumerate() {
        em.heading(&j.describe(i));
        let X = joint_pose(em, i, j);
        let oX = world_pose(em, i, j.parent.map(|p| &k.oX[p]), &X);
        if vel {
            let qd = Sym::var(&format!("qd[{i}]"), None);
            let v = velocity(em, i, j, &X, j.parent.map(|p| &k.v[p]), &qd);
            let a = acceleration(em, i, j, &X, &v, j.parent.map(|p| &k.a[p]), a_0, &qd, None);
            if forces {
                f.push(body_force(em, r, i, &v, &a));
            }
            k.v.push(v);
            k.a.push(a);
        }
        k.X.push(X);
        k.oX.push(oX);
    }
    (k, f)
}

fn store_vec(em: &mut Emitter, target: &str, xs: &[Sym]) {
    for (i, x) in xs.iter().enumerate() {
        em.store(&format!("{target}[{i}]"), x);
    }
}

fn store_mat(em: &mut Emitter, target: &str, rows: &[Vec<Sym>]) {
    for (r, row) in rows.iter().enumerate() {
        for (c, x) in row.iter().enumerate() {
            em.store(&format!("{target}[({r}, {c})]"), x);
        }
    }
}

fn columns_to_rows(cols: &[[Sym; 6]]) -> Vec<Vec<Sym>> {
    (0..6).map(|r| cols.iter().map(|c| c[r].clone()).collect()).collect()
}

/// One generated function: doc, signature, body.
fn function(out: &mut String, doc: &str, sig: &str, em: Emitter, tail: &str) {
    for line in doc.lines() {
        let _ = writeln!(out, "/// {line}");
    }
    let _ = writeln!(out, "#[inline(never)]");
    let _ = writeln!(out, "pub fn {sig} {{");
    out.push_str(&em.finish(IN));
    if !tail.is_empty() {
        let _ = writeln!(out, "{IN}{tail}");
    }
    let _ = writeln!(out, "}}");
    let _ = writeln!(out);
}

fn body_compute_all(r: &GenRobot) -> Emitter {
    let mut em = Emitter::default();
    let a_0 = base_acceleration(r);
    let (k, f) = sweep(&mut em, r, true, &a_0, true);
    let b = r.ee_parent;
    em.comment("the end-effector frame: pose, Jacobian, `Jdot qd`");
    let oX_ee = ee_pose(&mut em, r, &k.oX[b]);
    let bias = classical_bias(&mut em, &k.oX[b], &oX_ee.p, &k.v[b], &k.a[b], &a_0.v);
    let J = jacobian(&mut em, r, &k.oX, &oX_ee.p);
    let nle = backward(&mut em, r, &k.X, f);
    let M = super::crba::crba(&mut em, r, &k.X);
    em.comment("outputs");
    store_transform(&mut em, "data.oX_ee", &oX_ee);
    store_mat(&mut em, "data.J", &columns_to_rows(&J));
    store_vec(&mut em, "data.ee_bias", &bias);
    store_vec(&mut em, "data.nle", &nle);
    store_mat(&mut em, "data.M", &M);
    em
}

fn body_forward_kinematics(r: &GenRobot) -> Emitter {
    let mut em = Emitter::default();
    let (k, _) = sweep(&mut em, r, false, &Mo::zero(), false);
    let oX_ee = ee_pose(&mut em, r, &k.oX[r.ee_parent]);
    em.comment("outputs");
    for (i, oX) in k.oX.iter().enumerate() {
        store_transform(&mut em, &format!("data.oX_i[{i}]"), oX);
    }
    store_transform(&mut em, "data.oX_ee", &oX_ee);
    em
}

fn body_jacobian(r: &GenRobot) -> Emitter {
    let mut em = Emitter::default();
    let (k, _) = sweep(&mut em, r, false, &Mo::zero(), false);
    em.comment("the end-effector frame");
    let oX_ee = ee_pose(&mut em, r, &k.oX[r.ee_parent]);
    let J = jacobian(&mut em, r, &k.oX, &oX_ee.p);
    em.comment("outputs");
    store_transform(&mut em, "data.oX_ee", &oX_ee);
    store_mat(&mut em, "data.J", &columns_to_rows(&J));
    em
}

fn body_jacobian_bias(r: &GenRobot) -> Emitter {
    let mut em = Emitter::default();
    let (k, _) = sweep(&mut em, r, true, &Mo::zero(), false);
    let b = r.ee_parent;
    em.comment("the end-effector frame");
    let oX_ee = ee_pose(&mut em, r, &k.oX[b]);
    let bias = classical_bias(&mut em, &k.oX[b], &oX_ee.p, &k.v[b], &k.a[b], &Mo::zero().v);
    em.comment("outputs");
    store_vec(&mut em, "data.ee_bias", &bias);
    em
}

fn body_rnea(r: &GenRobot, inputs: Inputs, target: &str) -> Emitter {
    let mut em = Emitter::default();
    let (X, f) = forward(&mut em, r, inputs);
    let tau = backward(&mut em, r, &X, f);
    em.comment("outputs");
    store_vec(&mut em, target, &tau);
    em
}

fn body_crba(r: &GenRobot) -> Emitter {
    let mut em = Emitter::default();
    let X: Vec<Xf> = r
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            em.heading(&j.describe(i));
            joint_pose(&mut em, i, j)
        })
        .collect();
    let M = super::crba::crba(&mut em, r, &X);
    em.comment("outputs");
    store_mat(&mut em, "data.M", &M);
    em
}

fn body_aba(r: &GenRobot) -> Emitter {
    let mut em = Emitter::default();
    let qdd = super::aba::aba(&mut em, r);
    em.comment("outputs");
    store_vec(&mut em, "data.qdd", &qdd);
    em
}

/// The whole module's source.
pub(crate) fn module(r: &GenRobot, h: &Header<'_>) -> String {
    let (n, ty, cr) = (r.n(), h.type_name, h.crate_path);
    let mut o = String::new();
    let _ = writeln!(
        o,
        "//! Robot-specialised kinematics and dynamics of {:?} (`{}`), end-effector frame {:?}, \
         {n} joints.",
        h.robot, h.source, h.ee
    );
    let _ = writeln!(o, "//!");
    let _ = writeln!(o, "//! Generated by `{}`.", h.command);
    let _ =
        writeln!(o, "//! Do not edit: a test regenerates this file and compares it byte for byte.");
    let _ = writeln!(o, "//!");
    let _ = writeln!(
        o,
        "//! The generic algorithms of this crate unrolled for this robot: its joint placements, \
         inertias"
    );
    let _ = writeln!(
        o,
        "//! and gravity are numbers in the code, products with the 0 and +-1 entries of its \
         rotations"
    );
    let _ = writeln!(
        o,
        "//! are selections and sign changes, and only values an output needs are computed. \
         [`{ty}`]"
    );
    let _ = writeln!(
        o,
        "//! offers them through [`{cr}::Dynamics`]; each function's doc says which `Data` fields \
         it writes"
    );
    let _ = writeln!(o, "//! (it reads none). Names: `R{{i}}_rc` = `X_p_i` rotation, `oR{{i}}`/`op{{i}}` = body i in the world,");
    let _ = writeln!(o, "//! `v{{i}}`/`a{{i}}` = body velocity/acceleration (body frame), `f{{i}}` = body force, `ft{{i}}` = joint force,");
    let _ = writeln!(o, "//! `Ic{{i}}` = composite inertia, `m{{r}}_{{c}}` = `M[(r, c)]`, `IA{{i}}` = articulated inertia.");
    let _ = writeln!(o, "#![allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]");
    let _ = writeln!(o, "#![allow(unused_parens, non_snake_case)]");
    let _ = writeln!(o, "use {cr}::{{Data, Dynamics, Model}};");
    let _ = writeln!(o, "use fpu_real::Real;");
    let _ = writeln!(o, "use nalgebra::{{SMatrix, SVector, Vector6}};");
    let _ = writeln!(o, "use spatial_algebra::{{Mat3, Transform, Vec3}};");
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "/// {:?} with its generated kinematics and dynamics; the [`Model`] it wraps (the same robot) serves\n\
         /// everything else (limits, friction, the generic algorithms).",
        h.robot
    );
    let _ = writeln!(o, "#[derive(Clone, Copy, Debug, PartialEq)]");
    let _ = writeln!(o, "pub struct {ty}<T: Real> {{");
    let _ = writeln!(o, "    model: Model<T, {n}>,");
    let _ = writeln!(o, "}}");
    let _ = writeln!(o);
    let _ = writeln!(o, "impl<T: Real> From<Model<T, {n}>> for {ty}<T> {{");
    let _ = writeln!(
        o,
        "    /// `model` must describe this robot (its numbers are compiled into the functions)."
    );
    let _ = writeln!(o, "    fn from(model: Model<T, {n}>) -> Self {{");
    let _ = writeln!(o, "        Self {{ model }}");
    let _ = writeln!(o, "    }}");
    let _ = writeln!(o, "}}");
    let _ = writeln!(o);
    let st = format!("SVector<T, {n}>");
    let _ = writeln!(o, "impl<T: Real> Dynamics<T, {n}> for {ty}<T> {{");
    let _ = writeln!(o, "    fn model(&self) -> &Model<T, {n}> {{\n        &self.model\n    }}");
    let _ = writeln!(o, "    fn compute_all(&self, data: &mut Data<T, {n}>, q: &{st}, qd: &{st}) {{\n        compute_all(data, q, qd)\n    }}");
    let _ = writeln!(o, "    fn forward_kinematics(&self, data: &mut Data<T, {n}>, q: &{st}) {{\n        forward_kinematics(data, q)\n    }}");
    let _ = writeln!(o, "    fn jacobian<'a>(&self, data: &'a mut Data<T, {n}>, q: &{st}) -> &'a SMatrix<T, 6, {n}> {{\n        jacobian(data, q);\n        &data.J\n    }}");
    let _ = writeln!(o, "    fn jacobian_bias<'a>(&self, data: &'a mut Data<T, {n}>, q: &{st}, qd: &{st}) -> &'a Vector6<T> {{\n        jacobian_bias(data, q, qd);\n        &data.ee_bias\n    }}");
    let _ = writeln!(o, "    fn rnea<'a>(&self, data: &'a mut Data<T, {n}>, q: &{st}, qd: &{st}, qdd: &{st}) -> &'a {st} {{\n        rnea(data, q, qd, qdd);\n        &data.tau\n    }}");
    let _ = writeln!(o, "    fn nle<'a>(&self, data: &'a mut Data<T, {n}>, q: &{st}, qd: &{st}) -> &'a {st} {{\n        nle(data, q, qd);\n        &data.nle\n    }}");
    let _ = writeln!(o, "    fn gravity<'a>(&self, data: &'a mut Data<T, {n}>, q: &{st}) -> &'a {st} {{\n        gravity(data, q);\n        &data.grav\n    }}");
    let _ = writeln!(o, "    fn crba<'a>(&self, data: &'a mut Data<T, {n}>, q: &{st}) -> &'a SMatrix<T, {n}, {n}> {{\n        crba(data, q);\n        &data.M\n    }}");
    let _ = writeln!(o, "    fn aba<'a>(&self, data: &'a mut Data<T, {n}>, q: &{st}, qd: &{st}, tau: &{st}) -> &'a {st} {{\n        aba(data, q, qd, tau);\n        &data.qdd\n    }}");
    let _ = writeln!(o, "}}");
    let _ = writeln!(o);
    let d = format!("data: &mut Data<T, {n}>");
    function(&mut o, "Everything a control tick needs at `(q, qd)`: writes `oX_ee`, `J`, `ee_bias`, `nle` and `M`.", &format!("compute_all<T: Real>({d}, q: &{st}, qd: &{st})"), body_compute_all(r), "");
    function(
        &mut o,
        "Body poses and the end-effector pose at `q`: writes `oX_i` and `oX_ee`.",
        &format!("forward_kinematics<T: Real>({d}, q: &{st})"),
        body_forward_kinematics(r),
        "",
    );
    function(&mut o, "The end-effector Jacobian at `q` (world-aligned, `[linear; angular]`): writes `oX_ee` and `J`.", &format!("jacobian<T: Real>({d}, q: &{st})"), body_jacobian(r), "");
    function(
        &mut o,
        "The end-effector's classical `Jdot qd` at `(q, qd)`: writes `ee_bias`.",
        &format!("jacobian_bias<T: Real>({d}, q: &{st}, qd: &{st})"),
        body_jacobian_bias(r),
        "",
    );
    function(
        &mut o,
        "`tau = M qdd + C + g`: writes `tau`.",
        &format!("rnea<T: Real>({d}, q: &{st}, qd: &{st}, qdd: &{st})"),
        body_rnea(r, Inputs::Full, "data.tau"),
        "",
    );
    function(
        &mut o,
        "`C + g` (RNEA at `qdd = 0`): writes `nle`.",
        &format!("nle<T: Real>({d}, q: &{st}, qd: &{st})"),
        body_rnea(r, Inputs::Nle, "data.nle"),
        "",
    );
    function(
        &mut o,
        "`g` (RNEA at `qd = qdd = 0`): writes `grav`.",
        &format!("gravity<T: Real>({d}, q: &{st})"),
        body_rnea(r, Inputs::Gravity, "data.grav"),
        "",
    );
    function(
        &mut o,
        "`M(q)` (CRBA): writes `M`.",
        &format!("crba<T: Real>({d}, q: &{st})"),
        body_crba(r),
        "",
    );
    function(
        &mut o,
        "`qdd = M^-1 (tau - C - g)` (ABA): writes `qdd`.",
        &format!("aba<T: Real>({d}, q: &{st}, qd: &{st}, tau: &{st})"),
        body_aba(r),
        "",
    );
    while o.ends_with("\n\n") {
        o.pop();
    }
    o
}
