//! The controller's model: perturbation stays physical and is reproducible; payload; the
//! `--model` syntax; tasks and sensors.
#![allow(non_snake_case)]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use taskspace_hal::Sensors;
use taskspace_sim::cli::parse_model;
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::emulator::noise::Rng;
use taskspace_sim::emulator::perturb::{perturb, with_payload};
use taskspace_sim::emulator::sensors::{quantise, SensorParams, SimSensors};
use taskspace_sim::experiments::models::ModelChoice;
use taskspace_sim::runner::tasks::{task, Gains};

#[test]
fn perturbation_is_physical_bounded_and_seeded() {
    let cfg = SimConfig::builtin();
    let truth = Arm::builtin(&cfg).unwrap().truth;
    let p = perturb(&truth, 0.2, 1);
    assert_eq!(p, perturb(&truth, 0.2, 1));
    assert_ne!(p, perturb(&truth, 0.2, 2));
    for (a, b) in truth.inertias().iter().zip(p.inertias()) {
        let r = b.m / a.m;
        assert!((0.8..=1.2).contains(&r), "mass ratio {r}");
        let I = b.inertia_about_com();
        let e = I.symmetric_eigenvalues();
        assert!(e.iter().all(|&x| x > 0.0), "COM inertia positive definite");
        assert!(
            e[0] + e[1] >= e[2] - 1e-12
                && e[1] + e[2] >= e[0] - 1e-12
                && e[0] + e[2] >= e[1] - 1e-12
        );
        let ri = I.trace() / a.inertia_about_com().trace();
        assert!((0.8 - 1e-9..=1.2 + 1e-9).contains(&ri), "inertia ratio {ri}");
    }
    let same = perturb(&truth, 0.0, 5);
    for (a, b) in truth.inertias().iter().zip(same.inertias()) {
        assert!(
            (a.m - b.m).abs() < 1e-12 && (a.h - b.h).norm() < 1e-12 && (a.I - b.I).norm() < 1e-12
        );
    }
    let heavy = with_payload(&truth, 0.5);
    assert!((heavy.inertias()[6].m - truth.inertias()[6].m - 0.5).abs() < 1e-12);
    assert_eq!(heavy.inertias()[5], truth.inertias()[5]);
}

#[test]
fn model_syntax() {
    assert_eq!(parse_model("true").unwrap(), ModelChoice::True);
    assert_eq!(
        parse_model("perturbed:0.1").unwrap(),
        ModelChoice::Perturbed { fraction: 0.1, seed: 1 }
    );
    assert_eq!(
        parse_model("perturbed:0.3:9").unwrap(),
        ModelChoice::Perturbed { fraction: 0.3, seed: 9 }
    );
    for bad in [
        "",
        "perturbed",
        "perturbed:",
        "perturbed:1",
        "perturbed:-0.1",
        "perturbed:0.1:x",
        "perturbed:0.1:1:2",
        "ideal",
    ] {
        assert!(parse_model(bad).is_err(), "{bad}");
    }
}

#[test]
fn the_eight_tasks() {
    let cfg = SimConfig::builtin();
    assert!(task(0, &cfg).is_none() && task(9, &cfg).is_none());
    let gains: Vec<Gains> = (1..=8).map(|t| task(t, &cfg).unwrap().gains).collect();
    assert_eq!(gains[4], Gains::Low);
    assert_eq!(gains[5], Gains::Low);
    assert_eq!(gains.iter().filter(|g| **g == Gains::High).count(), 6);
    let orient: Vec<u8> = (1..=8).filter(|&t| task(t, &cfg).unwrap().orientation).collect();
    assert_eq!(orient, vec![7, 8]);
    assert_eq!(task(1, &cfg).unwrap().pattern.duration(), 12.0);
    assert_eq!(task(4, &cfg).unwrap().pattern.duration(), 8.0);
}

#[test]
fn sensors_quantise_and_add_seeded_noise() {
    assert_eq!(quantise(0.26, 0.1), 0.30000000000000004);
    assert_eq!(quantise(-0.24, 0.1), -0.2);
    assert_eq!(quantise(0.123, 0.0), 0.123);
    let params =
        SensorParams { resolution: 0.0, position_noise: 1e-3, load_cells: true, torque_noise: 0.0 };
    let mut s = SimSensors::<7>::new(params, 4);
    assert!(s.read().is_err(), "no frame before the first sample");
    let mut sum2 = 0.0;
    for k in 0..2000 {
        s.sample(&[0.5; 7], &[2.0; 7], k);
        let f = s.read().unwrap();
        assert_eq!(f.sequence, k as u32 + 1);
        assert_eq!(f.tau_measured, [2.0; 7]);
        sum2 += f.q.iter().map(|q| (q - 0.5) * (q - 0.5)).sum::<f64>();
    }
    let sd = (sum2 / 14_000.0).sqrt();
    assert!((sd - 1e-3).abs() < 5e-5, "noise sd {sd}");
    let _ = Rng::new(0);
}
