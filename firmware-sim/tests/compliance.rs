//! The compliance measures on synthetic traces with known answers.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::experiments::compliance::{measure, ComplianceOptions};
use taskspace_sim::experiments::models::ModelChoice;
use taskspace_sim::runner::run::{Record, RunResult, RunSpec};
use taskspace_sim::runner::trajectory::{Plane, Vec3};

fn result(trace: Vec<(f64, Vec3, Vec3)>) -> RunResult<7> {
    let arm = Arm::builtin(&SimConfig::builtin()).unwrap();
    RunResult {
        spec: RunSpec {
            controller: 4,
            task: 1,
            seed: 1,
            model: arm.truth,
            payload_kg: 0.0,
            push: None,
            record: Record::default(),
            max_time: None,
        },
        rms_position: 0.0,
        rms_orientation: None,
        peak_position: 0.0,
        diverged: None,
        flag_ticks: Default::default(),
        plane: Plane::facing(Vec3::zeros(), Vec3::x(), Vec3::z()),
        path_desired: vec![],
        path_actual: vec![],
        trace,
        log: vec![],
    }
}

#[test]
fn peak_deviation_stiffness_and_recovery() {
    // Tracking error 1 mm everywhere; the push adds a deviation of 20 mm that decays
    // linearly to zero 0.5 s after the push ends.
    let opts = ComplianceOptions {
        controllers: vec![4],
        seed: 1,
        model: ModelChoice::True,
        force: 30.0,
        start: 5.0,
        duration: 0.3,
        observe: 2.0,
        jobs: 1,
        out: ".".into(),
        noiseless: false,
        frictionless: false,
    };
    let dt = 0.002;
    let mut free = Vec::new();
    let mut pushed = Vec::new();
    for k in 0..5000 {
        let t = k as f64 * dt;
        let pd = Vec3::new(0.0, t, 0.0);
        let p = pd + Vec3::new(0.001, 0.0, 0.0);
        let extra = if (5.0..5.3).contains(&t) {
            0.02 * (t - 5.0) / 0.3
        } else if (5.3..5.8).contains(&t) {
            0.02 * (1.0 - (t - 5.3) / 0.5)
        } else {
            0.0
        };
        free.push((t, pd, p));
        pushed.push((t, pd, p + Vec3::new(0.0, 0.0, extra)));
    }
    let row = measure(&result(free), &result(pushed), &opts);
    assert!((row.pre_error - 0.001).abs() < 1e-12);
    assert!((row.peak_deviation - 0.02).abs() < 2e-4, "{}", row.peak_deviation);
    assert!((row.stiffness - 1500.0).abs() < 20.0, "{}", row.stiffness);
    // |e| = sqrt(1 + extra^2) mm is within 2 mm once extra < sqrt(3) mm, i.e. after
    // 0.5 (1 - sqrt(3) / 20) s = 0.4567 s.
    let rec = row.recovery.unwrap();
    assert!((rec - 0.4567).abs() < 0.005, "{rec}");
}
