//! Changes to an arm's inertias: the seeded perturbation of a model (a controller's imperfect
//! model, the identification's nominal "CAD" model) and a payload on the plant.
//!
//! Perturbation by `F`: every link's mass and rotational inertia about its centre of mass
//! scaled by independent factors drawn uniformly from `[1 - F, 1 + F]`, and its centre of
//! mass shifted by up to `F` times its radius of gyration per axis (seeded stream
//! [`Stream::Model`]). Physical consistency: `m' = a m > 0` for `F < 1`; `I_c' = b I_c` with
//! `b > 0` keeps the COM inertia positive semidefinite and its principal moments inside the
//! triangle inequalities (both are invariant under positive scaling); the spatial inertia
//! about the joint origin is then rebuilt from `(m', c', I_c')` by the parallel-axis theorem,
//! so it is the inertia of a real body.
//!
//! A payload is a point mass at the end-effector origin, merged into the last body of the
//! plant's model only: the controller does not know about it, as with the cup of water of
//! the original experiment.
use crate::emulator::noise::{Rng, Stream};
use rbd_dynamics::Model;
use spatial_algebra::{Inertia, Mat3, Vec3};

/// Scales each link's mass and COM inertia by seeded factors in `[1 - f, 1 + f]` and shifts
/// its COM by up to `f` radii of gyration per axis (see the module docs).
pub fn perturb<const N: usize>(truth: &Model<f64, N>, f: f64, seed: u64) -> Model<f64, N> {
    let mut rng = Rng::stream(seed, Stream::Model);
    let mut inertias = *truth.inertias();
    for body in inertias.iter_mut() {
        let a = rng.uniform_in(1.0 - f, 1.0 + f);
        let b = rng.uniform_in(1.0 - f, 1.0 + f);
        let shift = [rng.uniform_in(-f, f), rng.uniform_in(-f, f), rng.uniform_in(-f, f)];
        let Some(c) = body.com() else { continue };
        let I_c = body.inertia_about_com();
        let r_g = (I_c.trace() / (2.0 * body.m)).max(0.0).sqrt();
        let c2 = c + Vec3::new(shift[0], shift[1], shift[2]) * r_g;
        *body = Inertia::from_com(body.m * a, c2, I_c * b);
    }
    truth.with_inertias_unchecked(inertias)
}

/// The plant model with a point mass `kg` at the end-effector origin.
pub fn with_payload<const N: usize>(truth: &Model<f64, N>, kg: f64) -> Model<f64, N> {
    let mut inertias = *truth.inertias();
    if kg > 0.0 {
        if let Some(body) = inertias.get_mut(truth.ee_parent()) {
            *body += Inertia::from_com(kg, truth.ee_placement().trans, Mat3::zeros());
        }
    }
    truth.with_inertias_unchecked(inertias)
}
