//! Generated forward kinematics with velocity, the end-effector Jacobian and its classical
//! bias `Jdot qd` (the generic `kinematics` and `jacobian` modules, RBDA secs. 4.3-4.4).
//!
//! Bindings: `oR{i}_rc`, `op{i}{x,y,z}` (body i in the world), `v{i}w*`, `v{i}v*` (body
//! velocity, body frame), `a{i}w*`, `a{i}v*` (body acceleration at `qdd = 0`, body frame),
//! `oR_ee_rc`, `op_ee*`, and `J{i}` for the Jacobian columns.
use super::emit::Emitter;
use super::joint::{GenJoint, GenRobot};
use super::spatial::{add, cross, mm, mul, sub, zero3, Mo, Xf};
use super::sym::Sym;

/// `oX_i = oX_p X_p_i`, bound as `oR{i}`, `op{i}`.
pub(crate) fn world_pose(em: &mut Emitter, i: usize, oX_p: Option<&Xf>, X: &Xf) -> Xf {
    match oX_p {
        None => X.clone(),
        Some(oX_p) => {
            let R = em.bind33(&format!("oR{i}"), mm(&oX_p.R, &X.R));
            let p = em.bind3(&format!("op{i}"), add(&mul(&oX_p.R, &X.p), &oX_p.p));
            Xf { R, p }
        }
    }
}

/// `v_i = X_i_p v_p + S_i qd_i`, bound as `v{i}w`, `v{i}v`.
pub(crate) fn velocity(
    em: &mut Emitter,
    i: usize,
    j: &GenJoint,
    X: &Xf,
    v_p: Option<&Mo>,
    qd: &Sym,
) -> Mo {
    let v = match v_p {
        Some(v_p) => X.inv_apply_motion(v_p).add(&j.S_times(qd)),
        None => j.S_times(qd),
    };
    Mo { w: em.bind3(&format!("v{i}w"), v.w), v: em.bind3(&format!("v{i}v"), v.v) }
}

/// `a_i = X_i_p a_p + v_i x S_i qd_i (+ S_i qdd_i)`, with `a_0` the base acceleration
/// (world coordinates) for a base body; bound as `{name}{i}w`, `{name}{i}v`.
pub(crate) fn acceleration(
    em: &mut Emitter,
    i: usize,
    j: &GenJoint,
    X: &Xf,
    v: &Mo,
    a_p: Option<&Mo>,
    a_0: &Mo,
    qd: &Sym,
    qdd: Option<&Sym>,
) -> Mo {
    let a_p = X.inv_apply_motion(a_p.unwrap_or(a_0));
    let mut a = a_p.add(&v.cross_motion(&j.S_times(qd)));
    if let Some(qdd) = qdd {
        a = a.add(&j.S_times(qdd));
    }
    Mo { w: em.bind3(&format!("a{i}w"), a.w), v: em.bind3(&format!("a{i}v"), a.v) }
}

/// `oX_ee = oX_b X_b_ee`, bound as `oR_ee`, `op_ee`.
pub(crate) fn ee_pose(em: &mut Emitter, r: &GenRobot, oX_b: &Xf) -> Xf {
    let X = r.ee_placement();
    let R = em.bind33("oR_ee", mm(&oX_b.R, &X.R));
    let p = em.bind3("op_ee", add(&mul(&oX_b.R, &X.p), &oX_b.p));
    Xf { R, p }
}

/// Whether joint i supports the end effector (its Jacobian column is not zero).
pub(crate) fn support(r: &GenRobot) -> Vec<bool> {
    let mut on = vec![false; r.n()];
    let mut k = Some(r.ee_parent);
    while let Some(i) = k.filter(|&i| i < r.n()) {
        on[i] = true;
        k = r.joints[i].parent;
    }
    on
}

/// The Jacobian columns `[linear; angular]`, world axes at the end effector.
pub(crate) fn jacobian(
    em: &mut Emitter,
    r: &GenRobot,
    oX: &[Xf],
    op_ee: &[Sym; 3],
) -> Vec<[Sym; 6]> {
    let on = support(r);
    (0..r.n())
        .map(|i| {
            let z = zero3();
            let (lin, ang) = if on[i] {
                let o_axis = mul(&oX[i].R, &r.joints[i].axis.map(Sym::K));
                match r.joints[i].kind {
                    spatial_algebra::JointType::Revolute => {
                        let o_axis = em.bind3(&format!("oa{i}"), o_axis);
                        let d = em.bind3(&format!("d{i}"), sub(op_ee, &oX[i].p));
                        (cross(&o_axis, &d), o_axis)
                    }
                    spatial_algebra::JointType::Prismatic => (o_axis, z),
                }
            } else {
                (zero3(), z)
            };
            let [a, b, c] = lin;
            let [d, e, f] = ang;
            [a, b, c, d, e, f]
        })
        .collect()
}

/// The classical acceleration `[linear; angular]` of the end-effector origin, world axes,
/// from body `b`'s velocity and acceleration (propagated from the linear base acceleration
/// `a_0`, which is taken back out).
pub(crate) fn classical_bias(
    em: &mut Emitter,
    oX_b: &Xf,
    op_ee: &[Sym; 3],
    v_b: &Mo,
    a_b: &Mo,
    a_0: &[Sym; 3],
) -> [Sym; 6] {
    let r = em.bind3("r_b", sub(&oX_b.p, op_ee));
    let X_lwa_b = Xf { R: oX_b.R.clone(), p: r };
    let v = X_lwa_b.apply_motion(v_b);
    let v = Mo { w: em.bind3("ow_ee", v.w), v: em.bind3("ov_ee", v.v) };
    let a = X_lwa_b.apply_motion(a_b);
    let lin = sub(&add(&a.v, &cross(&v.w, &v.v)), a_0);
    let [x, y, z] = lin;
    let [wx, wy, wz] = a.w;
    [x, y, z, wx, wy, wz]
}

/// `target = Transform::new(..)` of a symbolic transform.
pub(crate) fn store_transform(em: &mut Emitter, target: &str, X: &Xf) {
    let rot: Vec<String> = X.R.iter().flatten().map(Sym::code).collect();
    let p: Vec<String> = X.p.iter().map(Sym::code).collect();
    let deps = super::sym::deps_of(X.R.iter().flatten().chain(&X.p));
    em.raw(
        format!(
            "{target} = Transform::new(Mat3::new({}), Vec3::new({}));",
            rot.join(", "),
            p.join(", ")
        ),
        deps,
    );
}
