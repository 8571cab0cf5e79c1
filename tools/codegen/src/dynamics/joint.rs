//! One joint of the robot being generated, with its numbers as the generic algorithms see
//! them (taken from a validated [`Model`]), and the joint-level operations over [`Sym`]:
//! the pose in the parent `X_p_i(q)`, `S x`, `S^T f`.
use super::emit::Emitter;
use super::spatial::{k3, In, Mo, Xf, M3, V3};
use super::sym::Sym;
use rbd_dynamics::Model;
use spatial_algebra::{Axis, JointType};

/// One joint: kind, unit axis, parent, placement `X_p_i(0)`, body inertia about its origin.
#[derive(Clone, Debug)]
pub(crate) struct GenJoint {
    pub(crate) name: String,
    pub(crate) kind: JointType,
    pub(crate) axis: [f64; 3],
    pub(crate) parent: Option<usize>,
    pub(crate) rot: [[f64; 3]; 3],
    pub(crate) trans: [f64; 3],
    pub(crate) mass: f64,
    pub(crate) h: [f64; 3],
    pub(crate) I: [[f64; 3]; 3],
}

/// The whole robot: joints, gravity, end-effector frame.
#[derive(Clone, Debug)]
pub(crate) struct GenRobot {
    pub(crate) joints: Vec<GenJoint>,
    pub(crate) gravity: [f64; 3],
    pub(crate) ee_parent: usize,
    pub(crate) ee_rot: [[f64; 3]; 3],
    pub(crate) ee_trans: [f64; 3],
}

impl GenRobot {
    /// The numbers of a validated model (so the constants equal the generic path's).
    pub(crate) fn from_model<const N: usize>(m: &Model<f64, N>, names: &[String]) -> Self {
        let r3 = |R: &nalgebra::Matrix3<f64>| -> [[f64; 3]; 3] {
            core::array::from_fn(|r| core::array::from_fn(|c| R[(r, c)]))
        };
        let v3 = |v: &nalgebra::Vector3<f64>| [v.x, v.y, v.z];
        let joints = (0..N)
            .map(|i| {
                let (j, I) = (&m.joints()[i], &m.inertias()[i]);
                GenJoint {
                    name: names.get(i).cloned().unwrap_or_default(),
                    kind: j.kind(),
                    axis: v3(&j.axis().vector()),
                    parent: m.parent(i),
                    rot: r3(&j.placement().rot),
                    trans: v3(&j.placement().trans),
                    mass: I.m,
                    h: v3(&I.h),
                    I: r3(&I.I),
                }
            })
            .collect();
        GenRobot {
            joints,
            gravity: v3(m.gravity()),
            ee_parent: m.ee_parent(),
            ee_rot: r3(&m.ee_placement().rot),
            ee_trans: v3(&m.ee_placement().trans),
        }
    }

    /// Number of joints.
    pub(crate) fn n(&self) -> usize {
        self.joints.len()
    }

    /// The constant end-effector placement in its body.
    pub(crate) fn ee_placement(&self) -> Xf {
        Xf { R: self.ee_rot.map(|r| r.map(Sym::K)), p: k3(self.ee_trans) }
    }
}

impl GenJoint {
    /// `S x`.
    pub(crate) fn S_times(&self, x: &Sym) -> Mo {
        let a = self.axis.map(|k| Sym::K(k) * x.clone());
        match self.kind {
            JointType::Revolute => Mo { w: a, v: k3([0.0; 3]) },
            JointType::Prismatic => Mo { w: k3([0.0; 3]), v: a },
        }
    }

    /// `S^T f`.
    pub(crate) fn S_dot(&self, n: &V3, f: &V3) -> Sym {
        let half = match self.kind {
            JointType::Revolute => n,
            JointType::Prismatic => f,
        };
        super::sym::dot((0..3).map(|k| (Sym::K(self.axis[k]), half[k].clone())))
    }

    /// The spatial inertia of the body (constants).
    pub(crate) fn inertia(&self) -> In {
        In { m: Sym::K(self.mass), h: k3(self.h), I: self.I.map(|r| r.map(Sym::K)) }
    }

    /// One line describing the joint, for the comment that heads its code.
    pub(crate) fn describe(&self, i: usize) -> String {
        let kind = match self.kind {
            JointType::Revolute => "revolute",
            JointType::Prismatic => "prismatic",
        };
        let axis = match Axis::classify(nalgebra::Vector3::from(self.axis)) {
            Axis::X => String::from("x"),
            Axis::Y => String::from("y"),
            Axis::Z => String::from("z"),
            Axis::General(a) => format!("({:?}, {:?}, {:?})", a.x, a.y, a.z),
        };
        let parent = self.parent.map_or(String::from("the base"), |p| format!("body {p}"));
        format!("joint {i} `{}`: {kind} about {axis}, on {parent}", self.name)
    }
}

/// `Rot(axis, q)` from `(s, c) = sin/cos q`: coordinate axes (either sign) as the matrix of
/// sines and cosines, others by Rodrigues' formula `c 1 + s [a]x + (1 - c) a a^T`.
fn joint_rotation(em: &mut Emitter, i: usize, a: [f64; 3], s: &Sym, c: &Sym) -> M3 {
    let (o, z) = (|| Sym::K(1.0), || Sym::K(0.0));
    let k = (0..3).find(|&k| a[k].abs() == 1.0 && a.iter().filter(|x| **x == 0.0).count() == 2);
    match k {
        Some(k) => {
            let s = if a[k] < 0.0 { -s.clone() } else { s.clone() };
            let c = c.clone();
            match k {
                0 => [[o(), z(), z()], [z(), c.clone(), -s.clone()], [z(), s, c]],
                1 => [[c.clone(), z(), s.clone()], [z(), o(), z()], [-s, z(), c]],
                _ => [[c.clone(), -s.clone(), z()], [s, c, z()], [z(), z(), o()]],
            }
        }
        None => {
            let t = em.bind(&format!("t{i}"), Sym::K(1.0) - c.clone());
            core::array::from_fn(|r| {
                core::array::from_fn(|col| {
                    let diag = if r == col { c.clone() } else { Sym::K(0.0) };
                    let skew = match (r, col) {
                        (0, 1) => -a[2],
                        (0, 2) => a[1],
                        (1, 0) => a[2],
                        (1, 2) => -a[0],
                        (2, 0) => -a[1],
                        (2, 1) => a[0],
                        _ => 0.0,
                    };
                    diag + Sym::K(skew) * s.clone() + Sym::K(a[r] * a[col]) * t.clone()
                })
            })
        }
    }
}

/// `X_p_i(q_i)` of joint `i`, bound as `R{i}_rc` (and `p{i}` for a prismatic joint).
pub(crate) fn joint_pose(em: &mut Emitter, i: usize, j: &GenJoint) -> Xf {
    let P: M3 = j.rot.map(|r| r.map(Sym::K));
    let q = Sym::var(&format!("q[{i}]"), None);
    match j.kind {
        JointType::Revolute => {
            let sc = em.bind_tuple(
                &[&format!("s{i}"), &format!("c{i}")],
                format!("q[{i}].sincos()"),
                vec![],
            );
            let R_J = joint_rotation(em, i, j.axis, &sc[0], &sc[1]);
            let R = em.bind33(&format!("R{i}"), super::spatial::mm(&P, &R_J));
            Xf { R, p: k3(j.trans) }
        }
        JointType::Prismatic => {
            let d = super::spatial::mul(&P, &j.axis.map(|k| Sym::K(k) * q.clone()));
            let p = em.bind3(&format!("p{i}"), super::spatial::add(&k3(j.trans), &d));
            Xf { R: P, p }
        }
    }
}
