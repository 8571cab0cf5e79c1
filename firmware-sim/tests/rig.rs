//! The rig's one stepping loop: the plant runs one tick behind the servo's command (compute
//! delay), a hook's external force reaches the plant, and a stop ends the run before the
//! plant steps.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use taskspace_servo::testing::Constant;
use taskspace_servo::TickReport;
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::emulator::plant::Plant;
use taskspace_sim::rig::{Flow, Hook, Rig};
use taskspace_sim::runner::run::{run, Push, Record, RunSpec};

/// Runs every tick; stops after tick `stop_after` if given.
struct Ticks {
    stop_after: Option<u64>,
    observed: u64,
}

impl Hook<7, Constant<f64>> for Ticks {
    fn reference(&mut self, _: u64, _: &mut Rig<7, Constant<f64>>) -> Result<(), String> {
        Ok(())
    }

    fn observe(
        &mut self,
        k: u64,
        _: &Rig<7, Constant<f64>>,
        _: &TickReport<(), 7>,
    ) -> Result<Flow, String> {
        self.observed += 1;
        Ok(if self.stop_after == Some(k) { Flow::Stop } else { Flow::Continue })
    }
}

#[test]
fn the_plant_runs_one_tick_behind_the_command_and_a_stop_skips_the_step() {
    let cfg = SimConfig::builtin();
    let arm = Arm::builtin(&cfg).unwrap();
    let rig = || Rig::new(&cfg, &arm, arm.truth, arm.q0, arm.truth, Constant(0.0), 1).unwrap();
    // The same plant stepped by hand under the initial holding torque, then under zero.
    let mut plant = Plant::new(arm.truth, cfg.friction, cfg.actuators, cfg.plant_dt(), arm.q0);
    plant.stops = Some(arm.stops);
    let hold = plant.actuators.tau;
    assert!(hold.iter().any(|t| t.abs() > 1.0), "the actuators hold the arm against gravity");
    let steps = |p: &mut Plant<7>, cmd: &[f64; 7]| (0..cfg.substeps).for_each(|_| p.step(cmd));

    let mut one = rig();
    one.run(1, &mut Ticks { stop_after: None, observed: 0 }).unwrap();
    steps(&mut plant, &hold);
    assert_eq!((one.plant.q, one.plant.qd), (plant.q, plant.qd), "tick 0 runs under the hold");
    assert_eq!(one.actuators.command, [0.0; 7], "the law's zero is written");

    let mut two = rig();
    two.run(2, &mut Ticks { stop_after: None, observed: 0 }).unwrap();
    steps(&mut plant, &[0.0; 7]);
    assert_eq!((two.plant.q, two.plant.qd), (plant.q, plant.qd), "tick 1 runs under tick 0's");

    // Stopping at tick 1: observed twice, stepped once.
    let mut stopped = rig();
    let mut hook = Ticks { stop_after: Some(1), observed: 0 };
    stopped.run(10, &mut hook).unwrap();
    assert_eq!(hook.observed, 2);
    assert_eq!((stopped.plant.q, stopped.plant.qd), (one.plant.q, one.plant.qd));
}

#[test]
fn a_push_moves_the_hand_only_while_and_after_it_acts() {
    let mut cfg = SimConfig::builtin();
    cfg.settle_time = 0.1;
    let arm = Arm::builtin(&cfg).unwrap();
    let spec = |push| RunSpec {
        controller: 5,
        task: 1,
        seed: 1,
        model: arm.truth,
        payload_kg: 0.0,
        push,
        record: Record { trace: true, ..Record::default() },
        max_time: Some(0.4),
    };
    let free = run(&spec(None), &cfg, &arm).unwrap();
    let push = Push { force: 30.0, start: 0.1, duration: 0.1 };
    let pushed = run(&spec(Some(push)), &cfg, &arm).unwrap();
    let mut deviation: f64 = 0.0;
    for ((tp, _, a), (_, _, b)) in pushed.trace.iter().zip(&free.trace) {
        if *tp <= push.start {
            assert_eq!(a, b, "t = {tp}: no push yet");
        } else {
            deviation = deviation.max((a - b).norm());
        }
    }
    assert!(deviation > 1e-3, "the push displaced the hand by {deviation} m");
}
