//! Timing of one controller tick, all eight controllers of SPEC sec. 3, position-only
//! (`m = 3`) and position + orientation (`m = 6`), f64 and f32, on the Panda (fixture arm)
//! and the built-in arm (`sarcos`). One line `<robot>.c<N>_m<M>[_f32] <median ns per tick>`
//! each, measured like the Pinocchio anchor (see `harness`). Run:
//! `cargo bench -p taskspace-tests --bench controllers` (or `cargo xtask bench controllers`).
//!
//! A tick is everything the controller computes from the measured `q, qd` and the desired
//! task state to the saturated torques: input checks, `compute_all` (kinematics, `J`,
//! `Jdot qd`, `M`, `C + g`), the Cholesky factor of `M`, task error and reference with
//! quaternion feedback, the damped factor of `J J^T` (and `J M^-1 J^T`), the control law,
//! the final checks. Compare `c5_m6` with the anchor's `controller_tick` (kinematics, `J`,
//! `Jdot qd` and one RNEA, no `M`). `<robot>.compute_all[_f32]` is the dynamics part alone.
//! Labels with `_gen` are the same ticks with the robot's generated kinematics and dynamics
//! (`rbd_dynamics::generated`) in place of the generic algorithms, through the `Dynamics`
//! seam; the rest of the tick is the same code.
//!
//! Inputs: 1024 states, `q` uniform within the joint limits, `qd` uniform in [-1, 1], the
//! desired pose 5 cm and about 0.2 rad from the current one, desired velocities and
//! accelerations uniform in [-0.5, 0.5] and [-2, 2]. Postures near a singularity are
//! included (the damped path costs one more small factorisation); their share is printed.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]
#![allow(non_snake_case)]

mod harness;

use harness::{fixture, Rng, Timer};
use nalgebra::SVector;
use rbd_dynamics::generated::{Panda, SarcosMasterArm};
use rbd_dynamics::{
    robots::SARCOS_MASTER_ARM, state::compute_all, Data, Dynamics, Model, ModelSpec, Real,
};
use spatial_algebra::Vec3;
use std::hint::black_box;
use taskspace_control::{
    Config, ControllerKind, Desired, LoopTiming, Quat, Status, TaskController, TickInput,
};

const N: usize = 7;

fn inputs<T: Real>(spec: &ModelSpec<N>, model: &Model<T, N>) -> Vec<TickInput<T, N>> {
    let mut rng = Rng::new(4242);
    let mut data = Data::<T, N>::new();
    (0..1024)
        .map(|_| {
            let q = SVector::from_fn(|i, _| {
                T::c(rng.uniform(spec.joints[i].q_min, spec.joints[i].q_max))
            });
            let qd = SVector::from_fn(|_, _| T::c(rng.uniform(-1.0, 1.0)));
            compute_all(model, &mut data, &q, &qd);
            let mut v3 = |r: f64| {
                Vec3::new(
                    T::c(rng.uniform(-r, r)),
                    T::c(rng.uniform(-r, r)),
                    T::c(rng.uniform(-r, r)),
                )
            };
            let dp = v3(1.0).normalize() * T::c(0.05);
            let rot = Quat::from_axis_angle(&v3(1.0), T::c(0.2));
            let quat = rot * Quat::from_rotation_matrix(&data.oX_ee.rot);
            let desired = Desired {
                p: data.oX_ee.trans + dp,
                p_dot: v3(0.5),
                p_ddot: v3(2.0),
                quat,
                w: v3(0.5),
                w_dot: v3(2.0),
            };
            TickInput { q, qd, reference: desired }
        })
        .collect()
}

/// The ticks of all eight controllers with the dynamics `D` (`gen`: `_gen` for generated code).
fn bench<T: Real, const M: usize, D: Dynamics<T, N> + From<Model<T, N>>>(
    timer: &Timer,
    robot: &str,
    gen: &str,
    suffix: &str,
    spec: &ModelSpec<N>,
) {
    let model = Model::<T, N>::new(spec).expect("model");
    let dynamics = D::from(model);
    let s = inputs(spec, &model);
    let q_rest = SVector::from_fn(|i, _| T::c(0.5 * (spec.joints[i].q_min + spec.joints[i].q_max)));
    let cfg = Config::high(&model, &q_rest, &LoopTiming::builtin_hydraulic());
    let dt = T::c(1e-3);
    let mut data = Data::<T, N>::new();
    for kind in ControllerKind::ALL {
        let label = format!("{robot}.c{}_m{M}{gen}{suffix}", kind.number());
        if !timer.selects(&label) {
            continue;
        }
        let mut c = TaskController::<T, N, M>::new(kind, cfg).unwrap();
        c.engage(&s[0].q, &s[0].qd);
        let damped = s
            .iter()
            .filter(|x| c.tick(&dynamics, &mut data, x, dt).status.contains(Status::DAMPED))
            .count();
        assert!(
            s.iter().all(|x| !c.tick(&dynamics, &mut data, x, dt).status.is_safe_torque()),
            "{label}: fault"
        );
        if kind == ControllerKind::C1 || kind == ControllerKind::C6 {
            println!("# {label}: {damped} of {} states damped", s.len());
        }
        timer.run(&label, &s, |x| {
            black_box(c.tick(&dynamics, &mut data, x, dt));
        });
    }
}

/// The dynamics part of every tick alone, for reference.
fn compute_all_only<T: Real, D: Dynamics<T, N> + From<Model<T, N>>>(
    timer: &Timer,
    robot: &str,
    gen: &str,
    suffix: &str,
    spec: &ModelSpec<N>,
) {
    let model = Model::<T, N>::new(spec).expect("model");
    let dynamics = D::from(model);
    let s = inputs(spec, &model);
    let mut data = Data::<T, N>::new();
    timer.run(&format!("{robot}.compute_all{gen}{suffix}"), &s, |x| {
        dynamics.compute_all(&mut data, &x.q, &x.qd);
        black_box(&data);
    });
}

/// Every label of one arm, generic (`Model`) and generated (`G`).
fn arm<T: Real, G: Dynamics<T, N> + From<Model<T, N>>>(
    timer: &Timer,
    suffix: &str,
    robot: &str,
    spec: &ModelSpec<N>,
) {
    compute_all_only::<T, Model<T, N>>(timer, robot, "", suffix, spec);
    bench::<T, 3, Model<T, N>>(timer, robot, "", suffix, spec);
    bench::<T, 6, Model<T, N>>(timer, robot, "", suffix, spec);
    compute_all_only::<T, G>(timer, robot, "_gen", suffix, spec);
    bench::<T, 3, G>(timer, robot, "_gen", suffix, spec);
    bench::<T, 6, G>(timer, robot, "_gen", suffix, spec);
}

fn all<T: Real>(timer: &Timer, suffix: &str, panda: &ModelSpec<N>) {
    arm::<T, Panda<T>>(timer, suffix, "panda", panda);
    arm::<T, SarcosMasterArm<T>>(timer, suffix, "sarcos", &SARCOS_MASTER_ARM);
}

fn main() {
    let timer = Timer::from_env();
    println!(
        "# taskspace-control (release, lto), median ns per tick of {} repeats x {} ticks",
        timer.repeats, timer.iters
    );
    let panda = fixture::load("panda").0;
    all::<f64>(&timer, "", &panda);
    all::<f32>(&timer, "_f32", &panda);
}
