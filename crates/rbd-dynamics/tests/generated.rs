//! The generated robot-specialised code (`rbd_dynamics::generated`) equals the generic
//! algorithms to 1e-12 relative (`f64`) on 1,000 seeded random states per arm, for every
//! quantity of the [`Dynamics`] seam (that it is up to date with its generator, byte for byte,
//! is a test of `taskspace-codegen`).
//!
//! Error of a quantity: `max_k |gen_k - generic_k| / max_k |generic_k|` (the infinity norm
//! of the difference relative to that of the value). States: `q` uniform within the joint
//! limits, `qd`, `qdd` uniform in [-2, 2] rad/s (rad/s^2), `tau` uniform in +-50 N m.
//! Run with `--nocapture` for the worst error per quantity and arm.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::SVector;
use rbd_dynamics::generated::{Iiwa, Panda, SarcosMasterArm};
use rbd_dynamics::robots::{IIWA, PANDA, SARCOS_MASTER_ARM};
use rbd_dynamics::{Data, Dynamics, Model, ModelSpec};

const STATES: usize = 1000;
const TOL: f64 = 1e-12;

/// splitmix64: a seeded, portable stream of uniform numbers.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn rel(gen: &[f64], reference: &[f64]) -> f64 {
    let scale = reference.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let diff = gen.iter().zip(reference).fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    if scale > 0.0 {
        diff / scale
    } else {
        diff
    }
}

/// Every quantity of the seam at one state, flattened: (name, values).
fn quantities<D: Dynamics<f64, 7>>(
    d: &D,
    q: &SVector<f64, 7>,
    qd: &SVector<f64, 7>,
    qdd: &SVector<f64, 7>,
    tau: &SVector<f64, 7>,
) -> Vec<(&'static str, Vec<f64>)> {
    let mut data = Data::new();
    let v = |x: &[f64]| x.to_vec();
    let mut out = Vec::new();
    d.compute_all(&mut data, q, qd);
    out.push((
        "compute_all oX_ee",
        [data.oX_ee.rot.as_slice(), data.oX_ee.trans.as_slice()].concat(),
    ));
    out.push(("compute_all J", v(data.J.as_slice())));
    out.push(("compute_all ee_bias", v(data.ee_bias.as_slice())));
    out.push(("compute_all nle", v(data.nle.as_slice())));
    out.push(("compute_all M", v(data.M.as_slice())));
    out.push(("jacobian_dot", v(d.jacobian_dot(&mut data, q, qd).as_slice())));
    let mut data = Data::new();
    d.forward_kinematics(&mut data, q);
    let poses: Vec<f64> = data
        .oX_i
        .iter()
        .chain([&data.oX_ee])
        .flat_map(|x| x.rot.iter().chain(x.trans.iter()).copied().collect::<Vec<_>>())
        .collect();
    out.push(("forward_kinematics", poses));
    let mut data = Data::new();
    out.push(("jacobian", v(d.jacobian(&mut data, q).as_slice())));
    out.push(("jacobian oX_ee", [data.oX_ee.rot.as_slice(), data.oX_ee.trans.as_slice()].concat()));
    let mut data = Data::new();
    out.push(("jacobian_bias", v(d.jacobian_bias(&mut data, q, qd).as_slice())));
    out.push(("rnea", v(d.rnea(&mut data, q, qd, qdd).as_slice())));
    out.push(("nle", v(d.nle(&mut data, q, qd).as_slice())));
    out.push(("gravity", v(d.gravity(&mut data, q).as_slice())));
    out.push(("crba", v(d.crba(&mut data, q).as_slice())));
    out.push(("aba", v(d.aba(&mut data, q, qd, tau).as_slice())));
    out
}

/// Worst error per quantity of the generated `G` against the generic model over the states.
fn compare<G: Dynamics<f64, 7> + From<Model<f64, 7>>>(label: &str, spec: &ModelSpec<7>, seed: u64) {
    let model = Model::<f64, 7>::new(spec).unwrap();
    let gen = G::from(model);
    let mut rng = Rng(seed);
    let mut worst: Vec<(&str, f64)> = Vec::new();
    for _ in 0..STATES {
        let q = SVector::from_fn(|i, _| rng.uniform(model.q_min()[i], model.q_max()[i]));
        let qd = SVector::from_fn(|_, _| rng.uniform(-2.0, 2.0));
        let qdd = SVector::from_fn(|_, _| rng.uniform(-2.0, 2.0));
        let tau = SVector::from_fn(|_, _| rng.uniform(-50.0, 50.0));
        let a = quantities(&gen, &q, &qd, &qdd, &tau);
        let b = quantities(&model, &q, &qd, &qdd, &tau);
        for ((name, x), (_, y)) in a.iter().zip(&b) {
            let e = rel(x, y);
            assert!(
                e <= TOL,
                "{label} {name}: relative error {e:e} > {TOL:e} at q {q:?} qd {qd:?}"
            );
            match worst.iter_mut().find(|(n, _)| n == name) {
                Some((_, w)) => *w = w.max(e),
                None => worst.push((name, e)),
            }
        }
    }
    let all = worst.iter().fold(0.0_f64, |m, (_, e)| m.max(*e));
    println!("{label}: worst relative error {all:.2e} over {STATES} states");
    for (name, e) in &worst {
        println!("  {name:22} {e:.2e}");
    }
}

#[test]
fn generated_sarcos_equals_generic() {
    compare::<SarcosMasterArm<f64>>("sarcos", &SARCOS_MASTER_ARM, 1);
}

#[test]
fn generated_panda_equals_generic() {
    compare::<Panda<f64>>("panda", &PANDA, 2);
}

#[test]
fn generated_iiwa_equals_generic() {
    compare::<Iiwa<f64>>("iiwa", &IIWA, 3);
}
