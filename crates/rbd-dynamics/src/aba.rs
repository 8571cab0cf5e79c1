//! Articulated-body algorithm: forward dynamics `qdd = M^-1 (tau - C - g)` in O(N)
//! (RBDA sec. 7.3, table 7.1).
//!
//! In: `q, qd, tau` (N). Out: `data.qdd` (N). Rigid body only (no friction). Articulated
//! inertias are kept as 6x6 angular-first matrices; `U = I_A S` is a column of one, and the
//! transform to the parent works on the three 3x3 blocks, never a dense 6x6 product.
//!
//! Pass 1: `v[i]`, `c[i] = v[i] x S qd`, `I_A = I[i]`, `p_A = v[i] x* I[i] v[i]`.
//! Pass 2 (backward): `U = I_A S`, `D = S^T U`, `u = tau_i - S^T p_A`, then with
//! `Ia = I_A - U U^T / D`, `pa = p_A + Ia c + U u / D`: `I_A[p] += X^* Ia X`, `p_A[p] += X^* pa`.
//! Pass 3: `a' = X_i_p a[p] + c`, `qdd_i = (u - U^T a') / D`, `a[i] = a' + S qdd_i`
//! (with `a_0 = -g`).
use crate::joint::{add_S, cross_S, mul_S6, S_dot, S_dot6, S_times, X_p_i};
use crate::{Data, Model};
use fpu_real::Real;
use nalgebra::{Matrix6, SVector, Vector6};
use spatial_algebra::{Force, Mat3, Motion, Transform, Vec3};

#[inline]
fn six<T: Real>(m: &Motion<T>) -> Vector6<T> {
    Vector6::new(m.w.x, m.w.y, m.w.z, m.v.x, m.v.y, m.v.z)
}

#[inline]
fn six_f<T: Real>(f: &Force<T>) -> Vector6<T> {
    Vector6::new(f.n.x, f.n.y, f.n.z, f.f.x, f.f.y, f.f.z)
}

#[inline]
fn force<T: Real>(x: &Vector6<T>) -> Force<T> {
    Force { n: Vec3::new(x[0], x[1], x[2]), f: Vec3::new(x[3], x[4], x[5]) }
}

/// `R A R^T` for a symmetric `A`, computed as the upper triangle and mirrored.
#[inline]
fn rotate_sym<T: Real>(R: &Mat3<T>, A: &Mat3<T>) -> Mat3<T> {
    let RA = R * A;
    let e = |r: usize, c: usize| {
        RA[(r, 0)] * R[(c, 0)] + RA[(r, 1)] * R[(c, 1)] + RA[(r, 2)] * R[(c, 2)]
    };
    let (xy, xz, yz) = (e(0, 1), e(0, 2), e(1, 2));
    Mat3::new(e(0, 0), xy, xz, xy, e(1, 1), yz, xz, yz, e(2, 2))
}

/// `M p x` (each row `m_r` becomes `m_r x p`).
#[inline]
fn mul_skew<T: Real>(M: &Mat3<T>, p: &Vec3<T>) -> Mat3<T> {
    let row = |r: usize| Vec3::new(M[(r, 0)], M[(r, 1)], M[(r, 2)]).cross(p);
    let (a, b, c) = (row(0), row(1), row(2));
    Mat3::new(a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z)
}

/// `X_p_i^* Ia X_i_p` for a symmetric angular-first `Ia = [[A, B], [B^T, C]]`: rotate the
/// blocks, then shift by the translation `p`: `C' = C`, `B' = B + p x C`,
/// `A' = A - (B p x) - (B p x)^T - (p x C) p x` (symmetric parts only).
fn transform_articulated<T: Real>(X_p_i: &Transform<T>, Ia: &Matrix6<T>) -> Matrix6<T> {
    let R = &X_p_i.rot;
    let p = &X_p_i.trans;
    let block = |r: usize, c: usize| -> Mat3<T> { Ia.fixed_view::<3, 3>(r, c).into() };
    let A = rotate_sym(R, &block(0, 0));
    let B = R * block(0, 3) * R.transpose();
    let C = rotate_sym(R, &block(3, 3));
    // p x C, column by column.
    let pC =
        Mat3::from_columns(&[p.cross(&C.column(0)), p.cross(&C.column(1)), p.cross(&C.column(2))]);
    let B2 = B + pC;
    let Z = mul_skew(&B, p);
    let W = mul_skew(&pC, p);
    let a = |r: usize, c: usize| A[(r, c)] - Z[(r, c)] - Z[(c, r)] - W[(r, c)];
    let (xy, xz, yz) = (a(0, 1), a(0, 2), a(1, 2));
    let A2 = Mat3::new(a(0, 0), xy, xz, xy, a(1, 1), yz, xz, yz, a(2, 2));
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&A2);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&B2);
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&B2.transpose());
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&C);
    out
}

/// `qdd = ABA(q, qd, tau)` into `data.qdd`. A non-physical model (`D_i <= 0`) yields
/// non-finite output, never a panic; callers on the control path check finiteness.
pub fn aba<'a, T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &'a mut Data<T, N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    tau: &SVector<T, N>,
) -> &'a SVector<T, N> {
    // Pass 1.
    for i in 0..N {
        let j = &model.joints()[i];
        let X = X_p_i(j, q[i]);
        let v = match model.parent(i) {
            Some(p) => add_S(&X.inv_apply_motion(&data.v[p]), j, qd[i]),
            None => S_times(j, qd[i]),
        };
        let I = &model.inertias()[i];
        data.c[i] = cross_S(&v, j, qd[i]);
        data.I_A[i] = I.matrix();
        data.pA[i] = v.cross_force(&I.mul_motion(&v));
        data.v[i] = v;
        data.X_p_i[i] = X;
    }
    // Pass 2.
    for i in (0..N).rev() {
        let j = &model.joints()[i];
        let U = mul_S6(&data.I_A[i], j);
        let D = S_dot6(j, &U);
        let u = tau[i] - S_dot(j, &data.pA[i]);
        data.U[i] = U;
        data.D[i] = D;
        data.u[i] = u;
        if let Some(p) = model.parent(i) {
            let U_D = U / D;
            let Ia = data.I_A[i] - U_D * U.transpose();
            let pa = force(&(six_f(&data.pA[i]) + Ia * six(&data.c[i]) + U_D * u));
            let X = &data.X_p_i[i];
            data.I_A[p] += transform_articulated(X, &Ia);
            data.pA[p] += X.apply_force(&pa);
        }
    }
    // Pass 3.
    let a_0 = Motion { w: Vec3::zeros(), v: -model.gravity() };
    for i in 0..N {
        let j = &model.joints()[i];
        let X = &data.X_p_i[i];
        let a_p = match model.parent(i) {
            Some(p) => X.inv_apply_motion(&data.a[p]),
            None => X.inv_apply_motion(&a_0),
        };
        let a1 = a_p + data.c[i];
        let qdd = (data.u[i] - data.U[i].dot(&six(&a1))) / data.D[i];
        data.qdd[i] = qdd;
        data.a[i] = add_S(&a1, j, qdd);
    }
    &data.qdd
}
