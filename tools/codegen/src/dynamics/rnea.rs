//! Generated recursive Newton-Euler algorithm (RBDA sec. 5.3): `tau = M qdd + C + g`, and
//! with `qdd = 0` (`C + g`) or also `qd = 0` (`g`), where the zero inputs fold away.
//!
//! Bindings: `h{i}n*`, `h{i}f*` (body momentum), `f{i}n*`, `f{i}f*` (the force body i needs, body frame), `ft{i}n*`, `ft{i}f*`
//! (the force its joint transmits: its own plus its children's), `tau{i}`.
use super::emit::Emitter;
use super::joint::{joint_pose, GenRobot};
use super::kinematics::{acceleration, velocity};
use super::spatial::{k3, Fo, In, Mo, Xf};
use super::sym::Sym;

/// The state inputs of one RNEA variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Inputs {
    /// `q, qd, qdd`.
    Full,
    /// `q, qd` (`qdd = 0`).
    Nle,
    /// `q` (`qd = qdd = 0`).
    Gravity,
}

/// `f_i = I_i a_i + v_i x* h_i` with the momentum `h_i = I_i v_i` (bound as `h{i}n`,
/// `h{i}f`), bound as `f{i}n`, `f{i}f`.
pub(crate) fn body_force(em: &mut Emitter, r: &GenRobot, i: usize, v: &Mo, a: &Mo) -> Fo {
    let I = r.joints[i].inertia();
    let h = momentum(em, &I, i, v);
    let f = I.mul_motion(a).add(&v.cross_force(&h));
    Fo { n: em.bind3(&format!("f{i}n"), f.n), f: em.bind3(&format!("f{i}f"), f.f) }
}

/// The momentum `h_i = I_i v_i`, bound as `h{i}n`, `h{i}f`.
pub(crate) fn momentum(em: &mut Emitter, I: &In, i: usize, v: &Mo) -> Fo {
    let h = I.mul_motion(v);
    Fo { n: em.bind3(&format!("h{i}n"), h.n), f: em.bind3(&format!("h{i}f"), h.f) }
}

/// The base acceleration `(0, -g)` of the recursions (gravity as a fictitious acceleration).
pub(crate) fn base_acceleration(r: &GenRobot) -> Mo {
    Mo { w: k3([0.0; 3]), v: k3(r.gravity.map(|g| -g)) }
}

/// The backward sweep: `ft_i = f_i + sum over children X^* ft_c`, `tau_i = S_i^T ft_i`.
pub(crate) fn backward(em: &mut Emitter, r: &GenRobot, X: &[Xf], f: Vec<Fo>) -> Vec<Sym> {
    let n = r.n();
    let mut ft = f;
    let mut tau = vec![Sym::K(0.0); n];
    for i in (0..n).rev() {
        em.comment(&format!("body {i}: the force of joint {i}"));
        let t = Fo { n: em.bind3(&format!("ft{i}n"), ft[i].n.clone()), f: ft[i].f.clone() };
        let t = Fo { n: t.n, f: em.bind3(&format!("ft{i}f"), t.f) };
        tau[i] = em.bind(&format!("tau{i}"), r.joints[i].S_dot(&t.n, &t.f));
        if let Some(p) = r.joints[i].parent {
            ft[p] = ft[p].add(&X[i].apply_force(&t));
        }
        ft[i] = t;
    }
    tau
}

/// The forward sweep of every body: poses, velocities, accelerations, forces.
pub(crate) fn forward(em: &mut Emitter, r: &GenRobot, inputs: Inputs) -> (Vec<Xf>, Vec<Fo>) {
    let a_0 = base_acceleration(r);
    let (mut X, mut v, mut a, mut f): (Vec<Xf>, Vec<Mo>, Vec<Mo>, Vec<Fo>) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (i, j) in r.joints.iter().enumerate() {
        em.heading(&j.describe(i));
        let Xi = joint_pose(em, i, j);
        let qd = match inputs {
            Inputs::Gravity => Sym::K(0.0),
            _ => Sym::var(&format!("qd[{i}]"), None),
        };
        let qdd = Sym::var(&format!("qdd[{i}]"), None);
        let qdd = (inputs == Inputs::Full).then_some(&qdd);
        let vi = velocity(em, i, j, &Xi, j.parent.map(|p| &v[p]), &qd);
        let ai = acceleration(em, i, j, &Xi, &vi, j.parent.map(|p| &a[p]), &a_0, &qd, qdd);
        f.push(body_force(em, r, i, &vi, &ai));
        X.push(Xi);
        v.push(vi);
        a.push(ai);
    }
    (X, f)
}
