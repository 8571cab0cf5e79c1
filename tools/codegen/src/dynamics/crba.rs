//! Generated composite-rigid-body algorithm (RBDA sec. 6.2): `M(q)`, symmetric, each entry
//! formed once.
//!
//! Backward over the bodies: the composite inertia `Ic_i` (bound as `Ic{i}m`, `Ic{i}h*`,
//! `Ic{i}_rc`, upper triangle), the momentum of joint i's unit motion `F = Ic_i S_i`, moved
//! up the ancestors (`F{i}b{k}n*`, `F{i}b{k}f*`: column i's force in body k's frame) with
//! `M_ki = S_k^T F` (`m{k}_{i}`); then `Ic_p += X_p_i^* Ic_i X_i_p`. Only the components a
//! later entry reads survive the dead-binding pass (at the base, one moment component).
use super::emit::Emitter;
use super::joint::GenRobot;
use super::spatial::{add, mm, mm_t, mul, scale, skew, Fo, In, Xf, M3};
use super::sym::Sym;

/// Binds a symmetric matrix's upper triangle as `name_rc` and mirrors it.
pub(crate) fn bind_sym(em: &mut Emitter, name: &str, A: M3) -> M3 {
    let mut out = A.clone();
    for r in 0..3 {
        for c in r..3 {
            out[r][c] = em.bind(&format!("{name}_{r}{c}"), A[r][c].clone());
            out[c][r] = out[r][c].clone();
        }
    }
    out
}

/// `X^* I X^-1` of a body inertia given in frame b, `X = X_a_b = (R, p)`:
/// `h_a = R h + m p`, `I_a = R I R^T - [R h]x [p]x - [p]x [h_a]x`.
pub(crate) fn transformed(em: &mut Emitter, i: usize, I: &In, X: &Xf) -> In {
    let Rh = em.bind3(&format!("Rh{i}"), mul(&X.R, &I.h));
    let h = add(&Rh, &scale(&X.p, &I.m));
    let RI = em.bind33(&format!("RI{i}"), mm(&X.R, &I.I));
    let RIRt = bind_sym(em, &format!("RIRt{i}"), mm_t(&RI, &X.R));
    let (P, H, Hr) = (skew(&X.p), skew(&h), skew(&Rh));
    let (A, B) = (mm(&Hr, &P), mm(&P, &H));
    let I_a = core::array::from_fn(|r| {
        core::array::from_fn(|c| RIRt[r][c].clone() - A[r][c].clone() - B[r][c].clone())
    });
    In { m: I.m.clone(), h, I: I_a }
}

/// `M(q)` from the joint poses `X_p_i`, row by row (`M[r][c]`).
pub(crate) fn crba(em: &mut Emitter, r: &GenRobot, X: &[Xf]) -> Vec<Vec<Sym>> {
    let n = r.n();
    let mut M = vec![vec![Sym::K(0.0); n]; n];
    let mut Ic: Vec<In> = r.joints.iter().map(|j| j.inertia()).collect();
    for i in (0..n).rev() {
        let j = &r.joints[i];
        em.comment(&format!("body {i}: composite inertia, column {i} of M"));
        let I = In {
            m: em.bind(&format!("Ic{i}m"), Ic[i].m.clone()),
            h: em.bind3(&format!("Ic{i}h"), Ic[i].h.clone()),
            I: bind_sym(em, &format!("Ic{i}"), Ic[i].I.clone()),
        };
        let F = I.mul_motion(&j.S_times(&Sym::K(1.0)));
        let mut F =
            Fo { n: em.bind3(&format!("F{i}b{i}n"), F.n), f: em.bind3(&format!("F{i}b{i}f"), F.f) };
        M[i][i] = em.bind(&format!("m{i}_{i}"), j.S_dot(&F.n, &F.f));
        let mut k = i;
        while let Some(p) = r.joints[k].parent {
            let G = X[k].apply_force(&F);
            F = Fo {
                n: em.bind3(&format!("F{i}b{p}n"), G.n),
                f: em.bind3(&format!("F{i}b{p}f"), G.f),
            };
            let m = em.bind(&format!("m{p}_{i}"), r.joints[p].S_dot(&F.n, &F.f));
            M[p][i] = m.clone();
            M[i][p] = m;
            k = p;
        }
        if let Some(p) = j.parent {
            let moved = transformed(em, i, &I, &X[i]);
            Ic[p] = Ic[p].add(&moved);
        }
        Ic[i] = I;
    }
    M
}
