//! Seeded random-input soak of the eight controllers: one million ticks on the built-in arm
//! with random, partly non-finite measured states, desired states and periods, in `f64`
//! (`M = 3` and `6`) and `f32`. Every tick must return finite torques within the model's
//! limits, and never panic. Deterministic: a fixed-seed SplitMix64 stream.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]
use fpu_real::Real;
use nalgebra::{SVector, Vector3};
use rbd_dynamics::{robots::SARCOS_MASTER_ARM, Data, Model};
use taskspace_control::{
    Config, ControllerKind, Desired, LoopTiming, Quat, TaskController, TickInput,
};

/// SplitMix64 (Steele, Lea, Flood 2014): small, seedable, good enough for test inputs.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[-1, 1)`.
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0
    }

    /// `scale * unit()` mostly; one in 64 draws a hostile value instead.
    fn real(&mut self, scale: f64) -> f64 {
        const HOSTILE: [f64; 8] =
            [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300, 1e-310, 0.0, 1e9];
        let r = self.next();
        if r.is_multiple_of(64) {
            HOSTILE[((r >> 8) % 8) as usize]
        } else {
            scale * self.unit()
        }
    }
}

fn v3<T: Real>(rng: &mut Rng, s: f64) -> Vector3<T> {
    Vector3::new(T::c(rng.real(s)), T::c(rng.real(s)), T::c(rng.real(s)))
}

/// A random tick input around the posture `q0`: mostly moderate, sometimes wild
/// (postures anywhere, fast velocities, targets out of reach), sometimes non-finite.
fn input<T: Real>(rng: &mut Rng, q0: &[f64; 7]) -> (TickInput<T, 7>, T) {
    let wild = rng.next().is_multiple_of(8);
    let (qs, vs, ps) = if wild { (4.0, 20.0, 3.0) } else { (0.3, 1.0, 0.3) };
    let q = SVector::<T, 7>::from_fn(|i, _| T::c(q0[i] + rng.real(qs)));
    let qd = SVector::<T, 7>::from_fn(|_, _| T::c(rng.real(vs)));
    let p = v3(rng, ps) + Vector3::new(T::c(0.3), T::c(0.2), T::c(-0.3));
    let (p_dot, p_ddot) = (v3(rng, 0.5), v3(rng, 2.0));
    let quat = Quat::new(
        T::c(rng.real(1.0)),
        T::c(rng.real(1.0)),
        T::c(rng.real(1.0)),
        T::c(rng.real(1.0)),
    );
    let (w, w_dot) = (v3(rng, 1.0), v3(rng, 5.0));
    let desired = Desired { p, p_dot, p_ddot, quat, w, w_dot };
    let dt = if rng.next().is_multiple_of(256) { T::c(rng.real(1.0)) } else { T::c(0.002) };
    (TickInput { q, qd, reference: desired }, dt)
}

/// `ticks` ticks spread over the eight controllers; returns how many were safe-torque
/// fallbacks (so the test can check that both paths ran).
fn soak<T: Real, const M: usize>(seed: u64, ticks: usize) -> (usize, usize) {
    let model = Model::<T, 7>::new(&SARCOS_MASTER_ARM).unwrap();
    let q0 = [0.52, 0.17, 0.0, 1.57, 0.0, 0.0, -0.09];
    let q_rest = SVector::from_fn(|i, _| T::c(q0[i]));
    let mut rng = Rng(seed);
    let mut data = Data::new();
    let (mut fallbacks, mut runs) = (0, 0);
    let per = ticks / 8;
    for kind in ControllerKind::ALL {
        let cfg = if rng.next().is_multiple_of(2) {
            Config::high(&model, &q_rest, &LoopTiming::builtin_hydraulic())
        } else {
            Config::low(&model, &q_rest, &LoopTiming::builtin_hydraulic())
        };
        let mut c = TaskController::<T, 7, M>::new(kind, cfg).unwrap();
        c.engage(&q_rest, &SVector::zeros());
        for k in 0..per {
            // Re-engage now and then, at whatever state comes (finite or not).
            let (inp, dt) = input::<T>(&mut rng, &q0);
            if k.is_multiple_of(997) {
                c.engage(&inp.q, &inp.qd);
            }
            let out = c.tick(&model, &mut data, &inp, dt);
            for i in 0..7 {
                let t = out.tau[i];
                assert!(t.finite(), "{kind:?} M={M} tick {k}: tau[{i}] = {t:?} for {inp:?}");
                assert!(t.abs() <= model.tau_max()[i], "{kind:?} tick {k}: |tau[{i}]| = {t:?}");
            }
            if out.status.is_safe_torque() {
                fallbacks += 1;
            } else {
                runs += 1;
            }
        }
    }
    (fallbacks, runs)
}

#[test]
fn one_million_random_ticks_give_finite_bounded_torques() {
    let (f1, r1) = soak::<f64, 3>(0x5eed_0001, 400_000);
    let (f2, r2) = soak::<f64, 6>(0x5eed_0002, 400_000);
    let (f3, r3) = soak::<f32, 3>(0x5eed_0003, 200_000);
    let (fallbacks, runs) = (f1 + f2 + f3, r1 + r2 + r3);
    assert_eq!(fallbacks + runs, 1_000_000);
    // Both the control law and the fallback were exercised substantially.
    assert!(runs > 500_000, "law ran on {runs} ticks");
    assert!(fallbacks > 50_000, "fallback on {fallbacks} ticks");
}
