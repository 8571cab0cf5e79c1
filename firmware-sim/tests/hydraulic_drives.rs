//! The physical drives in the plant (`--actuators hydraulic`): the torque loops track the
//! command on a blocked joint at their own rate, hold the arm at rest, the loops' equivalent
//! reduced model the setup check reads, and the command line's `--actuators` of the
//! built-in arm.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use taskspace_sim::arm::setup::Drives;
use taskspace_sim::cli::own_arm::builtin_drives;
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::emulator::hydraulic::defaults;
use taskspace_sim::emulator::hydraulic::drives::{equivalent_loop, PhysicalDrives, RATE_HZ};
use taskspace_sim::emulator::plant::Plant;

/// The built-in arm's actuators.
fn params() -> [taskspace_sim::emulator::hydraulic::HydraulicParams; 7] {
    let cfg = SimConfig::builtin();
    let arm = Arm::builtin(&cfg).unwrap();
    defaults::for_model(&arm.truth)
}

#[test]
fn blocked_joints_follow_a_torque_step_at_the_loop_rate() {
    let p = params();
    let tau_max = [150.0, 150.0, 80.0, 80.0, 30.0, 25.0, 25.0];
    let q = [0.5, 0.2, 0.0, 1.5, 0.0, 0.0, 0.0];
    let mut d = PhysicalDrives::new(&p, &q, &[0.0; 7], &tau_max, 0.0, 1).unwrap();
    let cmd: [f64; 7] = core::array::from_fn(|i| 0.2 * tau_max[i]);
    // 4 kHz plant steps against the 5 kHz loop: 0.25 s.
    let mut tau = [0.0; 7];
    for _ in 0..1000 {
        tau = d.step(&cmd, &q, &[0.0; 7], 2.5e-4);
    }
    for i in 0..7 {
        assert!((tau[i] - cmd[i]).abs() < 0.01 * cmd[i], "joint {i}: {} vs {}", tau[i], cmd[i]);
    }
    // The same with one 10 ms step: the loop still ticks at its rate inside it.
    let mut e = PhysicalDrives::new(&p, &q, &[0.0; 7], &tau_max, 0.0, 1).unwrap();
    for _ in 0..25 {
        tau = e.step(&cmd, &q, &[0.0; 7], 0.01);
    }
    assert!((tau[0] - cmd[0]).abs() < 0.01 * cmd[0], "{} vs {}", tau[0], cmd[0]);
    // Non-finite commands centre the torque reference at zero.
    let nan = [f64::NAN; 7];
    for _ in 0..1000 {
        tau = d.step(&nan, &q, &[0.0; 7], 2.5e-4);
    }
    assert!(tau.iter().zip(&tau_max).all(|(t, m)| t.abs() < 0.01 * m), "{tau:?}");
}

#[test]
fn the_arm_on_its_physical_drives_holds_its_start_posture() {
    let mut cfg = SimConfig::builtin();
    let arm = Arm::builtin(&cfg).unwrap().with_hydraulic(&mut cfg).unwrap();
    let mut plant = Plant::new(arm.truth, cfg.friction, cfg.actuators, cfg.plant_dt(), arm.q0);
    let (q0, tau0) = (arm.q0.into(), plant.actuators.tau);
    let tau_max: [f64; 7] = (*arm.truth.tau_max()).into();
    plant.hydraulic = Some(
        PhysicalDrives::new(arm.hydraulic.as_ref().unwrap(), &q0, &tau0, &tau_max, 0.05, 3)
            .unwrap(),
    );
    // Half a second of gravity compensation through the loops and the load cells' noise,
    // open loop in position (no controller): the torque errors let it creep, not fall.
    for _ in 0..2000 {
        plant.step(&tau0);
    }
    let drift = (plant.q - arm.q0).abs().max();
    assert!(drift < 1e-2, "drift {drift} rad");
    assert!(plant.actuators.tau.iter().all(|t| t.is_finite()));
}

#[test]
fn the_setup_check_sees_the_loops_equivalent() {
    let mut cfg = SimConfig::builtin();
    let reduced = cfg.actuators;
    let arm = Arm::builtin(&cfg).unwrap();
    let q0: [f64; 7] = arm.q0.into();
    let eq = equivalent_loop(&params(), &q0, &reduced).unwrap();
    // The crossover is a quarter of the 250 Hz valve: 62.5 Hz, the equivalent pair at 125 Hz.
    for (e, r) in eq.iter().zip(&reduced) {
        assert!((e.bandwidth_hz - 125.0).abs() < 1e-9 && e.damping == 1.0, "{e:?}");
        assert_eq!((e.tau_max, e.rate_max), (r.tau_max, r.rate_max));
    }
    let arm = arm.with_hydraulic(&mut cfg).unwrap();
    assert!(arm.hydraulic.is_some());
    let t = cfg.loop_timing();
    assert!((t.actuator_hz - 125.0).abs() < 1e-9 && t.actuator_damping == 1.0, "{t:?}");
    assert!(RATE_HZ > cfg.servo_rate_hz * f64::from(cfg.substeps), "the loop outruns the plant");
}

#[test]
fn the_builtin_arm_takes_reduced_or_hydraulic() {
    let args = |s: &str| s.split(' ').map(String::from).collect::<Vec<_>>();
    let (d, rest) = builtin_drives(args("paper --actuators hydraulic --tasks 1")).unwrap();
    assert_eq!((d, rest), (Drives::Hydraulic, args("paper --tasks 1")));
    let (d, rest) = builtin_drives(args("sim --actuators=reduced --task 1")).unwrap();
    assert_eq!((d, rest), (Drives::Reduced, args("sim --task 1")));
    assert_eq!(builtin_drives(args("paper")).unwrap().0, Drives::Reduced);
    let e = builtin_drives(args("paper --actuators electric")).unwrap_err();
    assert!(e.contains("needs --robot"), "{e}");
    let e = builtin_drives(args("faults --actuators hydraulic")).unwrap_err();
    assert!(e.contains("paper, sim, compliance"), "{e}");
    assert!(builtin_drives(args("paper --actuators steam")).unwrap_err().contains("want reduced"));
}
