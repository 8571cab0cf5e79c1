//! Composite-rigid-body algorithm: the joint-space inertia matrix `M(q)` (RBDA sec. 6.2,
//! table 6.2).
//!
//! In: `q` (N). Out: `data.M` (N x N, full symmetric) and `data.Ic` (composite inertias in
//! body frames, of every body with a parent: of a chain's base only `S^T Ic S` is needed,
//! and formed straight into `M_00`). Needs no velocities; `data.X_p_i` is refreshed by a
//! kinematics pass first (skipped by [`crba_from_kinematics`], for callers that already ran
//! one at this `q`).
//!
//! Backward: `Ic[p] += X_p_i^* Ic[i] X_i_p`; column `i`: `F = Ic[i] S_i`, `M_ii = S_i^T F`,
//! then `F = X_p_j^* F`, `M_ij = M_ji = S_j^T F` up the chain. The last step into a base
//! joint forms only `S_0^T X^* F`. On an unbranched chain all columns of a subtree move up
//! together (Pinocchio's order), which keeps independent work adjacent; a tree walks each
//! column on its own.
use crate::joint::{S_I_S_moved, S_dot, S_dot_moved, X_p_i, I_S};
use crate::{Data, Model};
use fpu_real::Real;
use nalgebra::{SMatrix, SVector};
use spatial_algebra::Force;

/// `M(q)` into `data.M`.
pub fn crba<'a, T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &'a mut Data<T, N>,
    q: &SVector<T, N>,
) -> &'a SMatrix<T, N, N> {
    for i in 0..N {
        data.X_p_i[i] = X_p_i(&model.joints()[i], q[i]);
    }
    crba_from_kinematics(model, data)
}

/// `M(q)` from the transforms already in `data.X_p_i`.
#[inline(never)]
pub fn crba_from_kinematics<'a, T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &'a mut Data<T, N>,
) -> &'a SMatrix<T, N, N> {
    if (0..N).all(|i| model.parent(i) == i.checked_sub(1)) {
        chain(model, data);
    } else {
        tree(model, data);
    }
    &data.M
}

/// `parent[i] = i - 1`: after step `i`, columns `i..N` are held in frame `i - 1`. Every entry
/// of `M` is written.
fn chain<T: Real, const N: usize>(model: &Model<T, N>, data: &mut Data<T, N>) {
    let mut F = [Force::zero(); N];
    for i in (0..N).rev() {
        let ji = &model.joints()[i];
        if i + 1 == N {
            data.Ic[i] = model.inertias()[i];
        }
        F[i] = I_S(&data.Ic[i], ji);
        for c in i..N {
            let m = S_dot(ji, &F[c]);
            data.M[(i, c)] = m;
            data.M[(c, i)] = m;
        }
        let Some(p) = i.checked_sub(1) else { break };
        let (jp, X) = (&model.joints()[p], &data.X_p_i[i]);
        if p == 0 {
            // The base's row needs one component of each moved column, and its composite
            // inertia only `S_0^T Ic[0] S_0`.
            for c in i..N {
                let m = S_dot_moved(jp, X, &F[c]);
                data.M[(p, c)] = m;
                data.M[(c, p)] = m;
            }
            let I = &model.inertias()[p];
            data.M[(p, p)] = S_dot(jp, &I_S(I, jp)) + S_I_S_moved(jp, X, &data.Ic[i]);
            data.Ic[p] = *I;
            break;
        }
        for Fc in &mut F[i..] {
            *Fc = X.apply_force(Fc);
        }
        data.Ic[p] = model.inertias()[p] + data.Ic[i].transformed(X);
    }
}

/// Any tree with `parent[i] < i`: each column walks to its base on its own; entries of joints
/// on different branches stay zero.
fn tree<T: Real, const N: usize>(model: &Model<T, N>, data: &mut Data<T, N>) {
    data.M = SMatrix::zeros();
    // `Ic[i]` is seeded with `I[i]` by its first child (or here, for a leaf).
    let mut seeded = [false; N];
    for i in (0..N).rev() {
        let ji = &model.joints()[i];
        if !seeded[i] {
            data.Ic[i] = model.inertias()[i];
        }
        let mut F = I_S(&data.Ic[i], ji);
        data.M[(i, i)] = S_dot(ji, &F);
        let mut k = i;
        // `parent(k) < k`: the walk ends.
        while let Some(p) = model.parent(k) {
            let jp = &model.joints()[p];
            let m = match model.parent(p) {
                Some(_) => {
                    F = data.X_p_i[k].apply_force(&F);
                    S_dot(jp, &F)
                }
                None => S_dot_moved(jp, &data.X_p_i[k], &F),
            };
            data.M[(i, p)] = m;
            data.M[(p, i)] = m;
            k = p;
        }
        if let Some(p) = model.parent(i) {
            let Ic_p = data.Ic[i].transformed(&data.X_p_i[i]);
            data.Ic[p] = if seeded[p] { data.Ic[p] + Ic_p } else { model.inertias()[p] + Ic_p };
            seeded[p] = true;
        }
    }
}
