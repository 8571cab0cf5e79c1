//! `compute_all`'s `M` at `qd = 0` ([`mass_matrix`]) is `crba`'s bit for bit, in `f32` and
//! `f64`, for the generic algorithms and the generated code of the three built-in arms: the
//! setup code of the controllers and the servo loop takes `M` from `mass_matrix` (so that
//! firmware links no CRBA of its own), and this keeps their gains those of `crba`.
#![allow(clippy::unwrap_used)]

use nalgebra::SVector;
use rbd_dynamics::generated::{Iiwa, Panda, SarcosMasterArm};
use rbd_dynamics::robots::{IIWA, PANDA, SARCOS_MASTER_ARM};
use rbd_dynamics::{mass_matrix, Data, Dynamics, Model, ModelSpec, OnePass};

const STATES: usize = 200;

/// How many of the seeded postures within the limits give a different bit in `M` (and, with
/// `gravity`, in `g`) between `compute_all` at `qd = 0` and the dedicated function.
fn differing<T: fpu_real::Real>(d: &impl Dynamics<T, 7>, gravity: bool) -> usize {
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
            let g = *d.gravity(&mut a, &q);
            // `mass_matrix` is `compute_all` at `qd = 0`, which leaves `C + g = g` in `nle`.
            let setup = *mass_matrix(d, &mut b, &q);
            // Widening to `f64` is exact, so equal bits of the `f64` values are equal bits.
            let bits = |x: &T| x.f64().to_bits();
            let same = |x: &[T], y: &[T]| x.iter().map(bits).eq(y.iter().map(bits));
            !same(crba.as_slice(), setup.as_slice())
                || (gravity && !same(g.as_slice(), b.nle.as_slice()))
        })
        .count()
}

/// `OnePass`'s `g` is `G`'s bit for bit at the same postures.
fn one_pass_is_the_generated_code<T: fpu_real::Real, G: Dynamics<T, 7> + Copy>(g: G) {
    let one = OnePass(g);
    let mut seed = 0x9E37_79B9_7F4A_7C15_u64;
    for _ in 0..STATES {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let m = g.model();
        let q = SVector::<T, 7>::from_fn(|i, _| {
            let u = ((seed >> (i * 8)) & 0xff) as f64 / 255.0;
            m.q_min()[i] + (m.q_max()[i] - m.q_min()[i]) * T::c(u)
        });
        let (mut a, mut b) = (Data::new(), Data::new());
        let bits = |x: &[T]| x.iter().map(|v| v.f64().to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(g.gravity(&mut a, &q).as_slice()),
            bits(one.gravity(&mut b, &q).as_slice())
        );
    }
}

fn both<T: fpu_real::Real, G: Dynamics<T, 7> + From<Model<T, 7>> + Copy>(spec: &ModelSpec<7>) {
    let model = Model::<T, 7>::new(spec).unwrap();
    assert_eq!(differing(&model, false), 0, "generic M");
    assert_eq!(differing(&G::from(model), true), 0, "generated M and g");
    one_pass_is_the_generated_code(G::from(model));
}

#[test]
fn compute_all_at_rest_is_crba_and_gravity_bit_for_bit() {
    both::<f64, SarcosMasterArm<f64>>(&SARCOS_MASTER_ARM);
    both::<f32, SarcosMasterArm<f32>>(&SARCOS_MASTER_ARM);
    both::<f64, Panda<f64>>(&PANDA);
    both::<f32, Panda<f32>>(&PANDA);
    both::<f64, Iiwa<f64>>(&IIWA);
    both::<f32, Iiwa<f32>>(&IIWA);
}
