//! How good and how physical an identified model is: held-out torque prediction, per-link
//! consistency, and `M(q)` over random postures.
//!
//! - Held-out RMS (N m, per joint): `sqrt(mean_k (Y(q_k, qd_k, qdd_k) theta - tau_k)^2)` over
//!   the test samples (a trajectory the fits never saw), and the relative figure
//!   `|Y theta - tau| / |tau|` over all joints and samples.
//! - Per link: `inertial_ident::check_link` (mass, smallest eigenvalue of the COM inertia,
//!   triangle-inequality margin, smallest eigenvalue of the 4 x 4 pseudo-inertia).
//! - `M(q)`: `inertial_ident::check_mass_matrix` over `count` postures drawn uniformly within the
//!   joint limits from a seeded stream (the same postures for every model).
use super::samples::Sample;
use crate::emulator::noise::Rng;
use inertial_ident::{
    check_link, check_mass_matrix, ChainParams, LinkConsistency, MassMatrixCheck,
};
use nalgebra::SVector;
use rbd_dynamics::regressor::{regressor, Regressor};
use rbd_dynamics::{Data, Model};

/// Held-out prediction error of one model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeldOut<const N: usize> {
    /// RMS error per joint (N m).
    pub rms: [f64; N],
    /// RMS of the measured torque per joint (N m), the scale of the errors.
    pub tau_rms: [f64; N],
    /// `|Y theta - tau| / |tau|` over all joints and samples.
    pub relative: f64,
}

/// The held-out errors of each of `thetas` on `samples` (kinematics of `model`).
pub fn held_out<const N: usize>(
    model: &Model<f64, N>,
    samples: &[Sample<N>],
    thetas: &[ChainParams<N>],
) -> Vec<HeldOut<N>> {
    let mut data = Data::new();
    let mut Y = Regressor::<f64, N>::default();
    let mut err2 = vec![[0.0; N]; thetas.len()];
    let mut tau2 = [0.0; N];
    for s in samples {
        regressor(model, &mut data, &s.q, &s.qd, &s.qdd, &mut Y);
        for (e, th) in err2.iter_mut().zip(thetas) {
            let r = Y.times(th) - s.tau;
            for j in 0..N {
                e[j] += r[j] * r[j];
            }
        }
        for j in 0..N {
            tau2[j] += s.tau[j] * s.tau[j];
        }
    }
    let n = samples.len().max(1) as f64;
    let tau_total: f64 = tau2.iter().sum();
    err2.iter()
        .map(|e| HeldOut {
            rms: e.map(|x| (x / n).sqrt()),
            tau_rms: tau2.map(|x| (x / n).sqrt()),
            relative: (e.iter().sum::<f64>() / tau_total).sqrt(),
        })
        .collect()
}

/// Per-link consistency figures.
pub fn links<const N: usize>(theta: &ChainParams<N>) -> [LinkConsistency; N] {
    theta.map(|t| check_link(&t))
}

/// Whether every link is fully consistent (`m > 0`, `I_com > 0`, triangle inequalities, up to
/// `1e-12` of the largest principal moment) with a positive-definite pseudo-inertia.
pub fn fully_consistent<const N: usize>(c: &[LinkConsistency; N]) -> bool {
    c.iter().all(|l| l.consistent(1e-12) && l.pseudo_inertia_min > 0.0)
}

/// Seeded postures uniform within the joint limits of `model`.
pub fn postures<const N: usize>(
    model: &Model<f64, N>,
    count: usize,
    seed: u64,
) -> Vec<SVector<f64, N>> {
    let mut rng = Rng::new(seed ^ 0x4D5F_5045_4F53);
    (0..count)
        .map(|_| SVector::from_fn(|i, _| rng.uniform_in(model.q_min()[i], model.q_max()[i])))
        .collect()
}

/// `M(q)` of `model` at every posture.
pub fn mass_matrix<const N: usize>(
    model: &Model<f64, N>,
    postures: &[SVector<f64, N>],
) -> MassMatrixCheck {
    let mut data = Data::new();
    check_mass_matrix(model, &mut data, postures.iter().copied())
}
