//! Timing of the dynamics algorithms on the two fixture arms, in the format of the Pinocchio
//! anchor benchmark: one line `<robot>.<algorithm>[_f32] <median ns per call>` each, so the
//! two outputs compare line by line. Run: `cargo bench -p taskspace-tests --bench dynamics`.
//!
//! Each algorithm does the same work as the Pinocchio call it is named after: `jacobian` is
//! forward kinematics plus the end-effector Jacobian (Pinocchio: `computeJointJacobians` +
//! `getFrameJacobian`), `fk_ee` forward kinematics plus the end-effector pose,
//! `controller_tick` kinematics with velocity, EE pose, Jacobian, classical `Jdot qd` and RNEA.
//! `compute_all` (ours only) is the combined tick of `state::compute_all` (adds `M`).
//! Inputs: 1024 random states like the anchor's; timing parameters and `BENCH_FILTER` in
//! `harness`. Pin to a core from outside (`taskset -c 1`), as the anchor's `run.sh` does.
//!
//! Labels with `_gen` time the robot's generated kinematics and dynamics
//! (`rbd_dynamics::generated`, through the `Dynamics` seam) doing the same work; its
//! `controller_tick_gen` is three generated functions (Jacobian, `Jdot qd`, RNEA), each with
//! its own kinematics pass.
//!
//! Before timing, every field of the 10 fixture states is checked in f64 and f32; the one
//! `#` header line reports the worst absolute error, and an f64 error above 1e-9 aborts.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]
#![allow(non_snake_case)]

mod harness;

use harness::{fixture, Rng, Timer};
use nalgebra::SVector;
use rbd_dynamics::generated::{Iiwa, Panda};
use rbd_dynamics::io::json::FixtureState;
use rbd_dynamics::{aba, crba, jacobian, kinematics, rnea, state};
use rbd_dynamics::{Data, Dynamics, Model, ModelSpec, Real};
use std::hint::black_box;

const N: usize = 7;

struct Input<T: Real> {
    q: SVector<T, N>,
    v: SVector<T, N>,
    a: SVector<T, N>,
    tau: SVector<T, N>,
}

/// 1024 states like the anchor's: q uniform within the limits, v, a, tau uniform in [-2, 2].
fn inputs<T: Real>(spec: &ModelSpec<N>) -> Vec<Input<T>> {
    let mut rng = Rng::new(12345);
    (0..1024)
        .map(|_| {
            let q = SVector::from_fn(|i, _| {
                let j = &spec.joints[i];
                T::c(rng.uniform(j.q_min, j.q_max))
            });
            let mut u = || SVector::from_fn(|_, _| T::c(rng.uniform(-2.0, 2.0)));
            let (v, a, tau) = (u(), u(), u());
            Input { q, v, a, tau }
        })
        .collect()
}

fn vec<T: Real>(x: &[f64]) -> SVector<T, N> {
    SVector::from_fn(|i, _| T::c(x.get(i).copied().unwrap_or(f64::NAN)))
}

/// Largest absolute deviation from the Pinocchio fixtures over all states and fields.
fn check<T: Real>(model: &Model<T, N>, states: &[FixtureState]) -> f64 {
    let mut d = Data::<T, N>::new();
    let mut e = 0.0f64;
    let mut upd = |got: T, want: &f64| e = e.max((got.f64() - want).abs());
    for s in states {
        let (q, v, a) = (vec::<T>(&s.q), vec::<T>(&s.v), vec::<T>(&s.a));
        let tau = *rnea::rnea(model, &mut d, &q, &v, &a);
        let nle = *rnea::nle(model, &mut d, &q, &v);
        let g = *rnea::gravity(model, &mut d, &q);
        let qdd = *aba::aba(model, &mut d, &q, &v, &vec(&s.tau_rand));
        let M = *crba::crba(model, &mut d, &q);
        for i in 0..N {
            upd(tau[i], &s.tau[i]);
            upd(nle[i], &s.nle[i]);
            upd(g[i], &s.g[i]);
            upd(qdd[i], &s.qdd[i]);
            for k in 0..N {
                upd(M[(i, k)], &s.M[i][k]);
            }
        }
        kinematics::forward_kinematics_vel(model, &mut d, &q, &v);
        jacobian::ee_jacobian(model, &mut d);
        jacobian::ee_acc_bias(model, &mut d, &v);
        let vel = kinematics::ee_velocity(model, &d).lin_ang();
        for r in 0..3 {
            upd(d.oX_ee.trans[r], &s.ee_translation[r]);
            for c in 0..3 {
                upd(d.oX_ee.rot[(r, c)], &s.ee_rotation[r][c]);
            }
        }
        for r in 0..6 {
            upd(d.ee_bias[r], &s.ee_acc_bias_lwa[r]);
            upd(vel[r], &s.ee_vel_lwa[r]);
            for c in 0..N {
                upd(d.J[(r, c)], &s.J_ee_lwa[r][c]);
            }
        }
        // The combined pass must agree with the separate calls.
        state::compute_all(model, &mut d, &q, &v);
        for i in 0..N {
            upd(d.nle[i], &s.nle[i]);
            for k in 0..N {
                upd(d.M[(i, k)], &s.M[i][k]);
            }
        }
        for r in 0..6 {
            upd(d.ee_bias[r], &s.ee_acc_bias_lwa[r]);
            for c in 0..N {
                upd(d.J[(r, c)], &s.J_ee_lwa[r][c]);
            }
        }
    }
    e
}

fn bench<T: Real>(
    timer: &Timer,
    robot: &str,
    suffix: &str,
    model: &Model<T, N>,
    spec: &ModelSpec<N>,
) {
    let s = inputs::<T>(spec);
    let mut d = Data::<T, N>::new();
    let name = |alg: &str| format!("{robot}.{alg}{suffix}");
    timer.run(&name("rnea"), &s, |x| {
        black_box(rnea::rnea(model, &mut d, &x.q, &x.v, &x.a));
    });
    timer.run(&name("crba"), &s, |x| {
        black_box(crba::crba(model, &mut d, &x.q));
    });
    timer.run(&name("aba"), &s, |x| {
        black_box(aba::aba(model, &mut d, &x.q, &x.v, &x.tau));
    });
    timer.run(&name("jacobian"), &s, |x| {
        kinematics::forward_kinematics(model, &mut d, &x.q);
        jacobian::ee_jacobian(model, &mut d);
        black_box(&d.J);
    });
    timer.run(&name("fk_ee"), &s, |x| {
        kinematics::forward_kinematics(model, &mut d, &x.q);
        black_box(&d.oX_ee);
    });
    timer.run(&name("gravity"), &s, |x| {
        black_box(rnea::gravity(model, &mut d, &x.q));
    });
    timer.run(&name("controller_tick"), &s, |x| {
        kinematics::forward_kinematics_vel(model, &mut d, &x.q, &x.v);
        jacobian::ee_jacobian(model, &mut d);
        jacobian::ee_acc_bias(model, &mut d, &x.v);
        rnea::rnea(model, &mut d, &x.q, &x.v, &x.a);
        black_box(&d.oX_ee);
        black_box(&d.J);
        black_box(&d.ee_bias);
        black_box(&d.tau);
    });
    timer.run(&name("compute_all"), &s, |x| {
        state::compute_all(model, &mut d, &x.q, &x.v);
        black_box(&d.oX_ee);
        black_box(&d.J);
        black_box(&d.ee_bias);
        black_box(&d.M);
        black_box(&d.nle);
    });
}

/// The generated variants, through the seam: `{robot}.{alg}_gen{suffix}`.
fn bench_gen<T: Real, D: Dynamics<T, N>>(
    timer: &Timer,
    robot: &str,
    suffix: &str,
    dynamics: &D,
    spec: &ModelSpec<N>,
) {
    let s = inputs::<T>(spec);
    let mut d = Data::<T, N>::new();
    let name = |alg: &str| format!("{robot}.{alg}_gen{suffix}");
    timer.run(&name("rnea"), &s, |x| {
        black_box(dynamics.rnea(&mut d, &x.q, &x.v, &x.a));
    });
    timer.run(&name("crba"), &s, |x| {
        black_box(dynamics.crba(&mut d, &x.q));
    });
    timer.run(&name("aba"), &s, |x| {
        black_box(dynamics.aba(&mut d, &x.q, &x.v, &x.tau));
    });
    timer.run(&name("jacobian"), &s, |x| {
        black_box(dynamics.jacobian(&mut d, &x.q));
    });
    timer.run(&name("fk_ee"), &s, |x| {
        dynamics.forward_kinematics(&mut d, &x.q);
        black_box(&d.oX_ee);
    });
    timer.run(&name("gravity"), &s, |x| {
        black_box(dynamics.gravity(&mut d, &x.q));
    });
    timer.run(&name("controller_tick"), &s, |x| {
        dynamics.jacobian(&mut d, &x.q);
        dynamics.jacobian_bias(&mut d, &x.q, &x.v);
        dynamics.rnea(&mut d, &x.q, &x.v, &x.a);
        black_box(&d.oX_ee);
        black_box(&d.J);
        black_box(&d.ee_bias);
        black_box(&d.tau);
    });
    timer.run(&name("compute_all"), &s, |x| {
        dynamics.compute_all(&mut d, &x.q, &x.v);
        black_box(&d.oX_ee);
        black_box(&d.J);
        black_box(&d.ee_bias);
        black_box(&d.M);
        black_box(&d.nle);
    });
}

/// Largest absolute deviation of the generated code from the fixtures (through the seam).
fn check_gen<T: Real, D: Dynamics<T, N>>(dynamics: &D, states: &[FixtureState]) -> f64 {
    let mut d = Data::<T, N>::new();
    let mut e = 0.0f64;
    let mut upd = |got: T, want: &f64| e = e.max((got.f64() - want).abs());
    for s in states {
        let (q, v, a) = (vec::<T>(&s.q), vec::<T>(&s.v), vec::<T>(&s.a));
        let tau = *dynamics.rnea(&mut d, &q, &v, &a);
        let g = *dynamics.gravity(&mut d, &q);
        let qdd = *dynamics.aba(&mut d, &q, &v, &vec(&s.tau_rand));
        let M = *dynamics.crba(&mut d, &q);
        let J = *dynamics.jacobian(&mut d, &q);
        let bias = *dynamics.jacobian_bias(&mut d, &q, &v);
        for i in 0..N {
            upd(tau[i], &s.tau[i]);
            upd(g[i], &s.g[i]);
            upd(qdd[i], &s.qdd[i]);
            for k in 0..N {
                upd(M[(i, k)], &s.M[i][k]);
            }
        }
        for r in 0..6 {
            upd(bias[r], &s.ee_acc_bias_lwa[r]);
            for c in 0..N {
                upd(J[(r, c)], &s.J_ee_lwa[r][c]);
            }
        }
    }
    e
}

fn main() {
    let timer = Timer::from_env();
    let robots: Vec<_> = ["panda", "iiwa"].iter().map(|r| (*r, fixture::load(r))).collect();
    let mut checks = Vec::new();
    for (robot, (spec, states)) in &robots {
        let m64 = Model::<f64, N>::new(spec).expect("fixture model");
        let m32 = Model::<f32, N>::new(spec).expect("fixture model");
        let (e64, e32) = (check(&m64, states), check(&m32, states));
        assert!(states.len() == 10 && e64 < 1e-9, "{robot}: CHECK FAILED (max abs err {e64:e})");
        let g64 = match *robot {
            "panda" => check_gen(&Panda::from(m64), states),
            _ => check_gen(&Iiwa::from(m64), states),
        };
        assert!(g64 < 1e-9, "{robot}: CHECK FAILED, generated (max abs err {g64:e})");
        checks.push(format!("{robot} {e64:.1e} (f32 {e32:.1e}, generated {g64:.1e})"));
    }
    println!(
        "# rbd-dynamics, median ns per call of {} repeats x {} calls; max abs err vs the 10 \
         fixture states: {}",
        timer.repeats,
        timer.iters,
        checks.join(", ")
    );
    for (robot, (spec, _)) in &robots {
        bench(&timer, robot, "", &Model::<f64, N>::new(spec).expect("fixture model"), spec);
    }
    for (robot, (spec, _)) in &robots {
        bench(&timer, robot, "_f32", &Model::<f32, N>::new(spec).expect("fixture model"), spec);
    }
    for (robot, (spec, _)) in &robots {
        gen::<f64>(&timer, robot, "", spec);
    }
    for (robot, (spec, _)) in &robots {
        gen::<f32>(&timer, robot, "_f32", spec);
    }
}

/// The generated variants of one fixture arm.
fn gen<T: Real>(timer: &Timer, robot: &str, suffix: &str, spec: &ModelSpec<N>) {
    let model = Model::<T, N>::new(spec).expect("fixture model");
    match robot {
        "panda" => bench_gen(timer, robot, suffix, &Panda::from(model), spec),
        _ => bench_gen(timer, robot, suffix, &Iiwa::from(model), spec),
    }
}
