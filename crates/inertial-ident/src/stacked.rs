//! Stacked parameter vectors of a whole chain and their conversion to and from models.
//!
//! The stacked vector of an `N`-link chain has `P = 11 N` entries, link `j`'s parameter `k`
//! at `11 j + k` (the column order of [`rbd_dynamics::regressor::Regressor`] flattened).
//! Identified parameters are `f64` (see [`crate::normal`]); models may be `f32` or `f64`.
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::params::{inertia_from_params, params_from_inertia, LinkParams};
use rbd_dynamics::Model;

/// Per-link parameters of an `N`-link chain.
pub type ChainParams<const N: usize> = [LinkParams<f64>; N];

/// The stacked `P`-vector of per-link parameters (`P` should be `11 N`; extra entries are
/// left zero, missing ones dropped).
pub fn flatten<const N: usize, const P: usize>(links: &ChainParams<N>) -> [f64; P] {
    let mut x = [0.0; P];
    for (dst, src) in x.iter_mut().zip(links.iter().flatten()) {
        *dst = *src;
    }
    x
}

/// Per-link parameters of a stacked `P`-vector (inverse of [`flatten`]).
pub fn unflatten<const N: usize, const P: usize>(x: &[f64; P]) -> ChainParams<N> {
    let mut links = [[0.0; 11]; N];
    for (dst, src) in links.iter_mut().flatten().zip(x) {
        *dst = *src;
    }
    links
}

/// `theta` of every link of a model (inertias about the joint origins, viscous friction).
pub fn model_params<T: Real, const N: usize>(model: &Model<T, N>) -> ChainParams<N> {
    let mut out = [[0.0; 11]; N];
    for (o, (I, d)) in out.iter_mut().zip(model.inertias().iter().zip(model.viscous().iter())) {
        *o = params_from_inertia(I, *d).map(|x| x.f64());
    }
    out
}

/// The model with its inertias and viscous friction replaced by `theta` (kinematics and
/// limits kept). No consistency check: see [`crate::consistency`].
pub fn with_params<T: Real, const N: usize>(
    model: &Model<T, N>,
    theta: &ChainParams<N>,
) -> Model<T, N> {
    let mut inertias = *model.inertias();
    let mut viscous = SVector::<T, N>::zeros();
    for (j, th) in theta.iter().enumerate() {
        let (I, d) = inertia_from_params(&th.map(T::c));
        inertias[j] = I;
        viscous[j] = d;
    }
    model.with_inertias_unchecked(inertias).with_viscous_unchecked(viscous)
}
