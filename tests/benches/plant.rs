//! Timing of one emulator step, in the format of the MuJoCo anchor benchmark: one line
//! `<robot>.<name> <median ns per step>` each. Run: `cargo bench -p taskspace-tests --bench
//! plant` (or `cargo xtask bench plant`).
//!
//! - `plant_step`: what `taskspace-sim` does per plant substep: the actuators' torque loops,
//!   friction, end stops, ABA and semi-implicit Euler (`Plant::step`).
//! - `plant_rigid`: the rigid body alone, ABA and semi-implicit Euler at a given joint torque
//!   (`Plant::step_applied` without friction or stops): the work of MuJoCo's `step_euler` on
//!   a model without contacts, limits or actuator dynamics.
//! - `plant_step_gen`, `plant_rigid_gen`: the same with the robot's generated ABA
//!   (`rbd_dynamics::generated`) in the plant, when its true model is the built-in one.
//! - `sarcos.plant_step_hydraulic`: `plant_step` of the built-in arm on its physical drives
//!   (`--actuators hydraulic`: the hydraulic actuators' linearly implicit steps, one per
//!   torque-loop segment, and their torque loops at 5 kHz, in place of the reduced model);
//!   `sarcos.plant_step_hydraulic_gen` the same with the generated ABA
//!   (`Plant::generated_aba`), as the simulator's rig runs it.
//!
//! Arms: the built-in arm with its hydraulic drives, and the Panda of `tests/fixtures` with
//! the electric preset at its ready posture (0, -45, 0, -135, 0, 90, 45 deg). The command
//! is the torque that holds the start posture plus a ±2 N m sweep per joint, so the arm
//! moves as in an experiment; the step is the simulator's plant step (0.25 ms). As in the
//! anchor, the arm is put back at rest at the start posture every [`RESET_EVERY`] steps (1 s),
//! so that a long run cannot wind the free rigid body up to unbounded speeds. Timing
//! parameters and `BENCH_FILTER` in `harness`. Pin to a core from outside, as the anchor's
//! `run.sh` does.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod harness;

use harness::{Rng, Timer};
use nalgebra::SVector;
use rbd_dynamics::generated::{Panda, SarcosMasterArm};
use rbd_dynamics::{Data, Dynamics, Model};
use std::hint::black_box;
use std::path::Path;
use taskspace_sim::arm::file::load_robot;
use taskspace_sim::arm::setup::{build, Drives};
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::emulator::generated::generated_aba;
use taskspace_sim::emulator::hydraulic::drives::PhysicalDrives;
use taskspace_sim::emulator::plant::{FrictionParams, Plant};

const N: usize = 7;
const PANDA_READY_DEG: &str = "0,-45,0,-135,0,90,45";
/// Steps between resets to the start state (1 s of plant time).
const RESET_EVERY: usize = 4000;

/// The built-in arm's plant as the simulator builds it.
fn builtin() -> Plant<N> {
    let cfg = SimConfig::builtin();
    let arm = Arm::builtin(&cfg).expect("built-in arm");
    let mut plant = Plant::new(arm.truth, cfg.friction, cfg.actuators, cfg.plant_dt(), arm.q0);
    plant.stops = Some(arm.stops);
    plant
}

/// The built-in arm on its physical drives, as `--actuators hydraulic` builds it.
fn builtin_hydraulic() -> Plant<N> {
    let mut cfg = SimConfig::builtin();
    let arm = Arm::builtin(&cfg).expect("built-in arm").with_hydraulic(&mut cfg).expect("drives");
    let mut plant = Plant::new(arm.truth, cfg.friction, cfg.actuators, cfg.plant_dt(), arm.q0);
    plant.stops = Some(arm.stops);
    let tau_max: [f64; N] = (*arm.truth.tau_max()).into();
    let params = arm.hydraulic.expect("physical drives");
    let (q0, tau0) = (arm.q0.into(), plant.actuators.tau);
    plant.hydraulic = Some(
        PhysicalDrives::new(&params, &q0, &tau0, &tau_max, cfg.sensors.torque_noise, 1)
            .expect("drives"),
    );
    plant
}

/// The Panda with the electric preset, as `--robot panda.urdf --actuators electric` builds it.
fn panda() -> Plant<N> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/panda.urdf");
    let robot = load_robot(&path, Some("panda_hand_tcp")).expect("panda").to_fixed::<N>();
    let own = build(robot.expect("7 joints"), Some(PANDA_READY_DEG), Drives::Electric, &[], &[])
        .expect("panda arm");
    let mut cfg = SimConfig::for_arm(&own.robot.spec, own.q0.into());
    cfg.actuators = own.electric_actuators().expect("electric preset");
    cfg.friction = own.electric_friction().expect("electric preset");
    let arm = Arm::new(own.robot, &cfg).expect("panda arm");
    let mut plant = Plant::new(arm.truth, cfg.friction, cfg.actuators, cfg.plant_dt(), arm.q0);
    plant.stops = Some(arm.stops);
    plant
}

/// 1024 commands: the holding torque at the start posture plus a uniform ±2 N m per joint.
fn commands<D: Dynamics<f64, N>>(plant: &Plant<N, D>) -> Vec<[f64; N]> {
    let g = *plant.model.gravity(&mut Data::new(), &plant.q);
    let mut rng = Rng::new(7);
    (0..1024).map(|_| core::array::from_fn(|i| g[i] + rng.uniform(-2.0, 2.0))).collect()
}

/// `{robot}.plant_step{gen}` and `{robot}.plant_rigid{gen}`.
fn bench<D: Dynamics<f64, N> + Clone>(timer: &Timer, robot: &str, gen: &str, start: &Plant<N, D>) {
    let cmds = commands(start);
    let (mut plant, mut k) = (start.clone(), 0);
    timer.run(&format!("{robot}.plant_step{gen}"), &cmds, |c| {
        k += 1;
        if k % RESET_EVERY == 0 {
            plant.clone_from(start);
        }
        plant.step(c);
        black_box(&plant.q);
    });
    assert!(plant.q.iter().chain(&plant.qd).all(|x| x.is_finite()), "{robot}: state diverged");

    let mut bare = start.clone();
    bare.friction = [FrictionParams::none(); N];
    bare.stops = None;
    let (mut rigid, mut k) = (bare.clone(), 0);
    let taus: Vec<SVector<f64, N>> = cmds.iter().map(|c| SVector::from(*c)).collect();
    timer.run(&format!("{robot}.plant_rigid{gen}"), &taus, |t| {
        k += 1;
        if k % RESET_EVERY == 0 {
            rigid.clone_from(&bare);
        }
        rigid.step_applied(t);
        black_box(&rigid.q);
    });
    assert!(rigid.q.iter().chain(&rigid.qd).all(|x| x.is_finite()), "{robot}: state diverged");
}

/// Whether two models have the same joints, inertias, gravity and end-effector frame (what
/// generated code has compiled in; limits and friction may differ).
fn same_rigid_body(a: &Model<f64, N>, b: &Model<f64, N>) -> bool {
    a.joints() == b.joints()
        && a.inertias() == b.inertias()
        && a.gravity() == b.gravity()
        && a.ee_parent() == b.ee_parent()
        && a.ee_placement() == b.ee_placement()
}

fn main() {
    let timer = Timer::from_env();
    let arms = [("sarcos", builtin()), ("panda", panda())];
    println!(
        "# taskspace-sim plant, median ns per step of {} repeats x {} steps; dt {} s",
        timer.repeats, timer.iters, arms[0].1.dt
    );
    for (robot, plant) in &arms {
        bench(&timer, robot, "", plant);
    }
    let mut start = builtin_hydraulic();
    let cmds = commands(&start);
    for gen in ["", "_gen"] {
        start.generated_aba = if gen.is_empty() { None } else { generated_aba(&start.model) };
        let (mut plant, mut k) = (start.clone(), 0);
        timer.run(&format!("sarcos.plant_step_hydraulic{gen}"), &cmds, |c| {
            k += 1;
            if k % RESET_EVERY == 0 {
                plant.clone_from(&start);
            }
            plant.step(c);
            black_box(&plant.q);
        });
        let finite = plant.q.iter().chain(&plant.qd).all(|x| x.is_finite());
        assert!(finite, "hydraulic: state diverged");
    }
    // The same plants with the robots' generated dynamics, where the true model is the
    // built-in one the code was generated from (no payload or perturbation merged in).
    for (robot, plant) in &arms {
        let b = rbd_dynamics::robots::by_name(robot).expect("built-in");
        let m = plant.model;
        if !same_rigid_body(&m, &Model::new(b.spec).expect("built-in model")) {
            println!("# {robot}: true model differs from the built-in one; no generated rows");
            continue;
        }
        match *robot {
            "sarcos" => {
                bench(&timer, robot, "_gen", &plant.clone().with_dynamics(SarcosMasterArm::from(m)))
            }
            _ => bench(&timer, robot, "_gen", &plant.clone().with_dynamics(Panda::from(m))),
        }
    }
}
