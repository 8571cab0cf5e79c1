//! Shared test fixtures: a 7-DOF anthropomorphic test arm, a deterministic random number
//! generator, noise-free samples `tau = RNEA(q, qd, qdd) + d qd` and helpers.
//!
//! The arm is made up for these tests (shoulder flexion/abduction/rotation, elbow, wrist
//! rotation/flexion/abduction, hanging down at `q = 0`); its inertias have off-diagonal
//! terms so that no parameter is zero by symmetry.
#![allow(non_snake_case)]
use inertial_ident::{model_params, ChainParams, Fourier, NormalEquations};
use nalgebra::SVector;
use proptest::test_runner::{Config, RngSeed};
use rbd_dynamics::regressor::{regressor, Regressor};
use rbd_dynamics::{rnea::rnea, Data, JointSpec, Model, ModelSpec};
use spatial_algebra::JointType;

/// Joints.
pub const N: usize = 7;
/// Stacked parameters.
pub const P: usize = 77;

/// Fixed seed, no persistence files.
pub fn cfg(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(12345),
        failure_persistence: None,
        ..Config::default()
    }
}

const I3: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

const fn joint(
    axis: [f64; 3],
    xyz: [f64; 3],
    mass: f64,
    com: [f64; 3],
    d: [f64; 3],
    viscous: f64,
) -> JointSpec {
    // Off-diagonal terms of 10 % of the smallest moment keep I_com positive definite and
    // the triangle inequalities strict for the moments used below.
    let e = 0.1
        * if d[0] < d[1] {
            if d[0] < d[2] {
                d[0]
            } else {
                d[2]
            }
        } else if d[1] < d[2] {
            d[1]
        } else {
            d[2]
        };
    JointSpec {
        kind: JointType::Revolute,
        axis,
        parent: None,
        xyz,
        rot: I3,
        mass,
        com,
        inertia_com: [[d[0], e, -e], [e, d[1], 0.5 * e], [-e, 0.5 * e, d[2]]],
        q_min: -2.5,
        q_max: 2.5,
        qd_max: 3.0,
        tau_max: 300.0,
        viscous,
    }
}

const fn with_parent(mut j: JointSpec, p: usize) -> JointSpec {
    j.parent = Some(p);
    j
}

const AX: [f64; 3] = [1.0, 0.0, 0.0];
const AY: [f64; 3] = [0.0, 1.0, 0.0];
const AZ: [f64; 3] = [0.0, 0.0, 1.0];

/// The test arm.
pub const ARM: ModelSpec<N> = ModelSpec {
    joints: [
        joint(AY, [0.0, 0.0, 0.0], 3.0, [0.01, 0.02, -0.03], [0.02, 0.015, 0.01], 2.0),
        with_parent(
            joint(AX, [0.0, 0.05, 0.0], 2.5, [0.0, 0.01, -0.05], [0.012, 0.011, 0.008], 1.8),
            0,
        ),
        with_parent(
            joint(AZ, [0.0, 0.0, -0.1], 2.0, [0.005, 0.0, -0.12], [0.02, 0.02, 0.004], 1.2),
            1,
        ),
        with_parent(
            joint(AY, [0.0, 0.0, -0.28], 1.5, [0.0, 0.01, -0.1], [0.01, 0.01, 0.002], 1.0),
            2,
        ),
        with_parent(
            joint(AZ, [0.0, 0.0, -0.12], 1.0, [0.0, 0.0, -0.08], [0.004, 0.004, 0.001], 0.5),
            3,
        ),
        with_parent(
            joint(AY, [0.0, 0.0, -0.15], 0.6, [0.01, 0.0, -0.02], [0.001, 0.0012, 0.0008], 0.3),
            4,
        ),
        with_parent(
            joint(AX, [0.0, 0.0, -0.04], 0.4, [0.0, 0.005, -0.05], [0.0008, 0.0007, 0.0004], 0.2),
            5,
        ),
    ],
    gravity: [0.0, 0.0, -9.81],
    ee_parent: 6,
    ee_xyz: [0.0, 0.0, -0.1],
    ee_rot: I3,
};

/// The test arm as a model.
pub fn model() -> Model<f64, N> {
    Model::new(&ARM).unwrap()
}

/// The true parameters of the test arm.
pub fn truth() -> ChainParams<N> {
    model_params(&model())
}

/// SplitMix64 (Steele, Lea & Flood 2014): deterministic and good enough for test data.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// A vector uniform in [-a, a]^N.
    pub fn vector(&mut self, a: f64) -> SVector<f64, N> {
        SVector::from_fn(|_, _| self.range(-a, a))
    }
}

/// One sample: state, regressor, torque.
pub struct Sample {
    /// Joint positions.
    pub q: SVector<f64, N>,
    /// Regressor at the sample.
    pub Y: Regressor<f64, N>,
    /// `tau = RNEA + d qd` of the true model.
    pub tau: SVector<f64, N>,
}

/// `count` noise-free samples with random `q` (within the limits), `qd`, `qdd`.
pub fn samples(count: usize, seed: u64) -> Vec<Sample> {
    let model = model();
    let mut data = Data::<f64, N>::default();
    let mut rng = Rng(seed);
    (0..count)
        .map(|_| {
            let q = rng.vector(2.5);
            let qd = rng.vector(2.0);
            let qdd = rng.vector(5.0);
            let mut Y = Regressor::default();
            regressor(&model, &mut data, &q, &qd, &qdd, &mut Y);
            let tau = rnea(&model, &mut data, &q, &qd, &qdd) + model.viscous().component_mul(&qd);
            Sample { q, Y, tau }
        })
        .collect()
}

/// `count` noise-free samples over one period of a random 5-harmonic Fourier trajectory
/// (period 10 s) scaled into the limits, accelerations within 10 rad/s^2.
pub fn fourier_samples(count: usize, seed: u64) -> Vec<Sample> {
    let model = model();
    let mut rng = Rng(seed);
    let mut f = Fourier::<f64, N, 5> {
        omega: 2.0 * core::f64::consts::PI / 10.0,
        q0: rng.vector(0.5),
        a: core::array::from_fn(|_| core::array::from_fn(|_| rng.range(-1.0, 1.0))),
        b: core::array::from_fn(|_| core::array::from_fn(|_| rng.range(-1.0, 1.0))),
    };
    let qdd_max = SVector::repeat(10.0);
    f.scale_into(model.q_min(), model.q_max(), model.qd_max(), &qdd_max, 0.05);
    let mut data = Data::<f64, N>::default();
    (0..count)
        .map(|k| {
            let (q, qd, qdd) = f.eval(10.0 * k as f64 / count as f64);
            let mut Y = Regressor::default();
            regressor(&model, &mut data, &q, &qd, &qdd, &mut Y);
            let tau = rnea(&model, &mut data, &q, &qd, &qdd) + model.viscous().component_mul(&qd);
            Sample { q, Y, tau }
        })
        .collect()
}

/// The normal equations of a set of samples.
pub fn accumulate(samples: &[Sample]) -> NormalEquations<N, P> {
    let mut ne = NormalEquations::new().unwrap();
    for s in samples {
        ne.add(&s.Y, &s.tau).unwrap();
    }
    ne
}

/// `sqrt(sum |Y theta - tau|^2 / sum |tau|^2)` over samples.
pub fn relative_rms(samples: &[Sample], theta: &ChainParams<N>) -> f64 {
    let (mut err, mut all) = (0.0, 0.0);
    for s in samples {
        err += (s.Y.times(theta) - s.tau).norm_squared();
        all += s.tau.norm_squared();
    }
    (err / all).sqrt()
}

/// A physically consistent model perturbed per link by up to 50 %: mass and friction scaled
/// by [0.5, 1.5], each COM coordinate by [0.5, 1.5] plus up to 2 cm, `I_com` scaled by
/// [0.5, 1.5] plus an isotropic term of up to half its mean moment (keeps it consistent).
pub fn perturbed(seed: u64) -> ChainParams<N> {
    let mut rng = Rng(seed);
    let mut spec = ARM;
    for j in spec.joints.iter_mut() {
        j.mass *= rng.range(0.5, 1.5);
        for c in j.com.iter_mut() {
            *c = *c * rng.range(0.5, 1.5) + rng.range(-0.02, 0.02);
        }
        let (s, iso) = (rng.range(0.5, 1.5), rng.range(0.0, 0.5));
        let mean = (j.inertia_com[0][0] + j.inertia_com[1][1] + j.inertia_com[2][2]) / 3.0;
        for (r, row) in j.inertia_com.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x = *x * s + if r == c { iso * mean } else { 0.0 };
            }
        }
        j.viscous *= rng.range(0.5, 1.5);
    }
    model_params(&Model::<f64, N>::new(&spec).unwrap())
}
