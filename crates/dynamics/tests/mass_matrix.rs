//! `compute_all`'s `M` at `qd = 0` is `crba`'s bit for bit, in `f32` and `f64`, for the
//! generic algorithms and the generated code of the three built-in arms: the setup code of
//! the controllers and the servo loop takes `M` from `compute_all` (so that firmware links
//! no CRBA of its own), and this keeps their gains those of `crba`.
#![allow(clippy::unwrap_used)]

use nalgebra::SVector;
use rbd_dynamics::generated::{Iiwa, Panda, SarcosMasterArm};
use rbd_dynamics::robots::{IIWA, PANDA, SARCOS_MASTER_ARM};
use rbd_dynamics::{Data, Dynamics, Model, ModelSpec};

const STATES: usize = 200;

/// How many of the seeded postures within the limits give a different bit in `M`.
fn differing<T: fpu_real::Real>(d: &impl Dynamics<T, 7>) -> usize {
    let m = d.model();
    let mut seed = 0x2545_F491_4F6C_DD1D_u64;
    let mut uniform = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..STATES)
        .filter(|_| {
            let q = SVector::<T, 7>::from_fn(|i, _| {
                m.q_min()[i] + (m.q_max()[i] - m.q_min()[i]) * T::c(uniform())
            });
            let (mut a, mut b) = (Data::new(), Data::new());
            let crba = *d.crba(&mut a, &q);
            d.compute_all(&mut b, &q, &SVector::zeros());
            // Widening to `f64` is exact, so equal bits of the `f64` values are equal bits.
            crba.iter().zip(b.M.iter()).any(|(x, y)| x.f64().to_bits() != y.f64().to_bits())
        })
        .count()
}

fn both<T: fpu_real::Real, G: Dynamics<T, 7> + From<Model<T, 7>>>(spec: &ModelSpec<7>) {
    let model = Model::<T, 7>::new(spec).unwrap();
    assert_eq!(differing(&model), 0, "generic");
    assert_eq!(differing(&G::from(model)), 0, "generated");
}

#[test]
fn compute_all_mass_matrix_is_crba_bit_for_bit() {
    both::<f64, SarcosMasterArm<f64>>(&SARCOS_MASTER_ARM);
    both::<f32, SarcosMasterArm<f32>>(&SARCOS_MASTER_ARM);
    both::<f64, Panda<f64>>(&PANDA);
    both::<f32, Panda<f32>>(&PANDA);
    both::<f64, Iiwa<f64>>(&IIWA);
    both::<f32, Iiwa<f32>>(&IIWA);
}
