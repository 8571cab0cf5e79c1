//! The bodies of the generated functions, one per quantity: the algorithm files' sweeps
//! composed (kinematics with velocity, then the end-effector frame, the backward sweep, CRBA
//! for `compute_all`) and the stores into `Data`. Each returns the function's statements.
use super::emit::Emitter;
use super::joint::{joint_pose, GenRobot};
use super::kinematics::{
    acceleration, classical_bias, ee_pose, jacobian, store_transform, velocity, world_pose,
};
use super::rnea::{backward, base_acceleration, body_force, forward, Inputs};
use super::spatial::{Fo, Mo, Xf};
use super::sym::Sym;

struct Kin {
    X: Vec<Xf>,
    oX: Vec<Xf>,
    v: Vec<Mo>,
    a: Vec<Mo>,
}

/// The forward sweep shared by the kinematic functions: poses, world poses, and with
/// `vel` velocities and accelerations at `qdd = 0` from the base acceleration `a_0`.
fn sweep(em: &mut Emitter, r: &GenRobot, vel: bool, a_0: &Mo, forces: bool) -> (Kin, Vec<Fo>) {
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

pub(crate) fn body_compute_all(r: &GenRobot) -> Emitter {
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

pub(crate) fn body_forward_kinematics(r: &GenRobot) -> Emitter {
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

pub(crate) fn body_jacobian(r: &GenRobot) -> Emitter {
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

pub(crate) fn body_jacobian_bias(r: &GenRobot) -> Emitter {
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

pub(crate) fn body_rnea(r: &GenRobot, inputs: Inputs, target: &str) -> Emitter {
    let mut em = Emitter::default();
    let (X, f) = forward(&mut em, r, inputs);
    let tau = backward(&mut em, r, &X, f);
    em.comment("outputs");
    store_vec(&mut em, target, &tau);
    em
}

pub(crate) fn body_crba(r: &GenRobot) -> Emitter {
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

pub(crate) fn body_aba(r: &GenRobot) -> Emitter {
    let mut em = Emitter::default();
    let qdd = super::aba::aba(&mut em, r);
    em.comment("outputs");
    store_vec(&mut em, "data.qdd", &qdd);
    em
}
