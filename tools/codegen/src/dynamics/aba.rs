//! Generated articulated-body algorithm (RBDA sec. 7.3): `qdd = M^-1 (tau - C - g)`.
//!
//! Three sweeps as in the generic `aba`: velocities `v{i}` and velocity products
//! `c{i} = v_i x S_i qd_i`; backward, the articulated inertias `IA{i}_rc` (6x6, angular
//! first, upper triangle) and bias forces `pA{i}*`, `U{i}_k = (IA S)_k`, `D{i} = S^T U`,
//! `u{i} = tau_i - S^T pA`, and the parent's share `X^* (IA - U U^T / D) X^-1`; forward, the
//! accelerations `a{i}` and `qdd{i}`. The leaf body's articulated inertia is a constant, so
//! its share folds to numbers until the first rotation.
use super::emit::Emitter;
use super::joint::{joint_pose, GenRobot};
use super::kinematics::velocity;
use super::rnea::{base_acceleration, momentum};
use super::spatial::{mm, mm_t, skew, Fo, Mo, Xf, M3};
use super::sym::{dot, Sym};
use spatial_algebra::JointType;

type M6 = [[Sym; 6]; 6];

fn block(A: &M6, r: usize, c: usize) -> M3 {
    core::array::from_fn(|i| core::array::from_fn(|j| A[r + i][c + j].clone()))
}

/// Binds the upper triangle of a symmetric 6x6 as `name_rc` and mirrors it.
fn bind_sym6(em: &mut Emitter, name: &str, A: &M6) -> M6 {
    let mut out = A.clone();
    for r in 0..6 {
        for c in r..6 {
            out[r][c] = em.bind(&format!("{name}_{r}{c}"), A[r][c].clone());
            out[c][r] = out[r][c].clone();
        }
    }
    out
}

/// `X^* A X^-1` for a symmetric angular-first 6x6 `A = [A B; B^T C]` in frame b,
/// `X = X_a_b = (R, p)`, `P = [p]x`, primes rotated by `R`: `C'' = C'`, `B'' = B' + P C'`,
/// `A'' = A' + P B'^T - B' P - P C' P`.
fn transform_articulated(em: &mut Emitter, i: usize, X: &Xf, Ia: &M6) -> M6 {
    let R = &X.R;
    let rot = |em: &mut Emitter, name: &str, A: &M3| -> M3 {
        let RA = em.bind33(&format!("R{name}{i}"), mm(R, A));
        em.bind33(&format!("{name}r{i}"), mm_t(&RA, R))
    };
    let (A, B, C) = (block(Ia, 0, 0), block(Ia, 0, 3), block(Ia, 3, 3));
    let (A1, B1, C1) = (rot(em, "A", &A), rot(em, "B", &B), rot(em, "C", &C));
    let P = skew(&X.p);
    let PC = em.bind33(&format!("PC{i}"), mm(&P, &C1));
    let (PBt, BP, PCP) = (mm_t(&P, &B1), mm(&B1, &P), mm(&PC, &P));
    let mut out: M6 = core::array::from_fn(|_| core::array::from_fn(|_| Sym::K(0.0)));
    for r in 0..3 {
        for c in 0..3 {
            out[r][c] = A1[r][c].clone() + PBt[r][c].clone() - BP[r][c].clone() - PCP[r][c].clone();
            out[r][c + 3] = B1[r][c].clone() + PC[r][c].clone();
            out[c + 3][r] = out[r][c + 3].clone();
            out[r + 3][c + 3] = C1[r][c].clone();
        }
    }
    out
}

/// The rigid-body inertia as a 6x6 `[I, [h]x; [h]x^T, m 1]`.
fn rigid(r: &GenRobot, i: usize) -> M6 {
    let I = r.joints[i].inertia();
    let H = skew(&I.h);
    core::array::from_fn(|row| {
        core::array::from_fn(|col| match (row < 3, col < 3) {
            (true, true) => I.I[row][col].clone(),
            (true, false) => H[row][col - 3].clone(),
            (false, true) => H[col][row - 3].clone(),
            (false, false) => Sym::K(if row == col { r.joints[i].mass } else { 0.0 }),
        })
    })
}

fn six_m(m: &Mo) -> [Sym; 6] {
    let [a, b, c] = m.w.clone();
    let [d, e, f] = m.v.clone();
    [a, b, c, d, e, f]
}

fn six_f(f: &Fo) -> [Sym; 6] {
    let [a, b, c] = f.n.clone();
    let [d, e, g] = f.f.clone();
    [a, b, c, d, e, g]
}

/// The joint's `S` as an angular-first 6-vector.
fn s6(r: &GenRobot, i: usize) -> [Sym; 6] {
    let j = &r.joints[i];
    let o = if j.kind == JointType::Revolute { 0 } else { 3 };
    core::array::from_fn(|k| Sym::K(if k >= o && k < o + 3 { j.axis[k - o] } else { 0.0 }))
}

/// `qdd` for `tau`, entry by entry.
pub(crate) fn aba(em: &mut Emitter, r: &GenRobot) -> Vec<Sym> {
    let n = r.n();
    let (mut X, mut v, mut c, mut IA, mut pA) =
        (Vec::new(), Vec::<Mo>::new(), Vec::new(), Vec::new(), Vec::new());
    for (i, j) in r.joints.iter().enumerate() {
        em.heading(&j.describe(i));
        let Xi = joint_pose(em, i, j);
        let qd = Sym::var(&format!("qd[{i}]"), None);
        let vi = velocity(em, i, j, &Xi, j.parent.map(|p| &v[p]), &qd);
        let ci = vi.cross_motion(&j.S_times(&qd));
        c.push(Mo { w: em.bind3(&format!("c{i}w"), ci.w), v: em.bind3(&format!("c{i}v"), ci.v) });
        let I = j.inertia();
        let p = vi.cross_force(&momentum(em, &I, i, &vi));
        pA.push(six_f(&p));
        IA.push(rigid(r, i));
        X.push(Xi);
        v.push(vi);
    }
    let (mut U, mut D, mut u) = (Vec::new(), Vec::new(), Vec::new());
    U.resize(n, core::array::from_fn::<Sym, 6, _>(|_| Sym::K(0.0)));
    D.resize(n, Sym::K(0.0));
    u.resize(n, Sym::K(0.0));
    for i in (0..n).rev() {
        em.comment(&format!("body {i}: articulated inertia and bias force"));
        let Ia = bind_sym6(em, &format!("IA{i}"), &IA[i]);
        let pa: [Sym; 6] =
            core::array::from_fn(|k| em.bind(&format!("pA{i}_{k}"), pA[i][k].clone()));
        let s = s6(r, i);
        let Ui: [Sym; 6] = core::array::from_fn(|k| {
            em.bind(&format!("U{i}_{k}"), dot((0..6).map(|l| (Ia[k][l].clone(), s[l].clone()))))
        });
        let Di = em.bind(&format!("D{i}"), dot((0..6).map(|k| (s[k].clone(), Ui[k].clone()))));
        let tau = Sym::var(&format!("tau[{i}]"), None);
        let ui =
            em.bind(&format!("u{i}"), tau - dot((0..6).map(|k| (s[k].clone(), pa[k].clone()))));
        if let Some(p) = r.joints[i].parent {
            let UD: [Sym; 6] = core::array::from_fn(|k| {
                em.bind(&format!("UD{i}_{k}"), Ui[k].clone() / Di.clone())
            });
            let Ib: M6 = core::array::from_fn(|a| {
                core::array::from_fn(|b| Ia[a][b].clone() - UD[a].clone() * Ui[b].clone())
            });
            let Ib = bind_sym6(em, &format!("Ib{i}"), &Ib);
            let ci = six_m(&c[i]);
            let pb: [Sym; 6] = core::array::from_fn(|k| {
                em.bind(
                    &format!("pb{i}_{k}"),
                    pa[k].clone()
                        + dot((0..6).map(|l| (Ib[k][l].clone(), ci[l].clone())))
                        + UD[k].clone() * ui.clone(),
                )
            });
            let share = transform_articulated(em, i, &X[i], &Ib);
            IA[p] = core::array::from_fn(|a| {
                core::array::from_fn(|b| IA[p][a][b].clone() + share[a][b].clone())
            });
            let f = Fo {
                n: [pb[0].clone(), pb[1].clone(), pb[2].clone()],
                f: [pb[3].clone(), pb[4].clone(), pb[5].clone()],
            };
            let moved = six_f(&X[i].apply_force(&f));
            pA[p] = core::array::from_fn(|k| pA[p][k].clone() + moved[k].clone());
        }
        U[i] = Ui;
        D[i] = Di;
        u[i] = ui;
    }
    let a_0 = base_acceleration(r);
    let mut a: Vec<Mo> = Vec::new();
    let mut qdd = Vec::new();
    for i in 0..n {
        em.comment(&format!("body {i}: acceleration"));
        let j = &r.joints[i];
        let a_p = X[i].inv_apply_motion(j.parent.map_or(&a_0, |p| &a[p]));
        let a1 = a_p.add(&c[i]);
        let a1 =
            Mo { w: em.bind3(&format!("ac{i}w"), a1.w), v: em.bind3(&format!("ac{i}v"), a1.v) };
        let a6 = six_m(&a1);
        let num = u[i].clone() - dot((0..6).map(|k| (U[i][k].clone(), a6[k].clone())));
        let x = em.bind(&format!("qdd{i}"), num / D[i].clone());
        let ai = a1.add(&j.S_times(&x));
        a.push(Mo { w: em.bind3(&format!("a{i}w"), ai.w), v: em.bind3(&format!("a{i}v"), ai.v) });
        qdd.push(x);
    }
    qdd
}
