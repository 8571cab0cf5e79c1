//! Determinism and file schemas: the same seed gives byte-identical logs, a different seed
//! a different one; `runs.csv` has the exact header and one row per run; the ideal case
//! (true model, no noise, no friction) tracks with small error.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::emulator::perturb::perturb;
use taskspace_sim::experiments::paper::{runs_csv, RUNS_HEADER};
use taskspace_sim::runner::run::{log_csv, run, Record, RunResult, RunSpec};

/// A short run of `a` with the model perturbed by 20 % (seed 1).
fn short(a: &Arm<7>, controller: u8, task: u8, seed: u64, max_time: f64, log: bool) -> RunSpec<7> {
    RunSpec {
        controller,
        task,
        seed,
        model: perturb(&a.truth, 0.2, 1),
        payload_kg: 0.0,
        push: None,
        record: Record { log, ..Record::default() },
        max_time: Some(max_time),
    }
}

fn quick_cfg() -> SimConfig<7> {
    let mut cfg = SimConfig::builtin();
    cfg.settle_time = 0.1;
    cfg
}

#[test]
fn same_seed_same_bytes_other_seed_other_bytes() {
    let cfg = quick_cfg();
    let a = Arm::builtin(&cfg).unwrap();
    let log = |seed| log_csv(&run(&short(&a, 3, 4, seed, 0.3, true), &cfg, &a).unwrap().log);
    let (x, y, z) = (log(7), log(7), log(8));
    assert!(x.len() > 10_000, "a real log");
    assert_eq!(x.as_bytes(), y.as_bytes());
    assert_ne!(x, z);
    let header = x.lines().next().unwrap();
    assert!(header.starts_with("t,p_d_x,p_d_y,p_d_z,p_x,p_y,p_z,e_p,e_o,q1,"));
    assert!(header.ends_with(",tau_meas7,state,status"));
    let cols = header.split(',').count();
    assert_eq!(cols, 9 + 6 * 7 + 2);
    assert!(x.lines().skip(1).all(|l| l.split(',').count() == cols));
}

#[test]
fn runs_csv_has_the_exact_schema() {
    let cfg = quick_cfg();
    let a = Arm::builtin(&cfg).unwrap();
    let results: Vec<RunResult<7>> =
        // Task 8's window starts after its first 2 s period.
        [short(&a, 5, 3, 1, 0.2, false), short(&a, 6, 8, 2, 2.2, false)]
            .iter()
            .map(|s| run(s, &cfg, &a).unwrap())
            .collect();
    let csv = runs_csv(&results);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "controller,task,seed,rms_position_m,rms_orientation");
    assert_eq!(lines[0], RUNS_HEADER);
    assert_eq!(lines.len(), 3);
    // Each row carries its run's errors, and those are errors of a real run: an RMS above
    // zero and at most the peak.
    let (r1, r2) = (&results[0], &results[1]);
    for r in [r1, r2] {
        assert!(r.rms_position > 0.0 && r.rms_position <= r.peak_position, "{}", r.rms_position);
    }
    let f1: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(&f1[..3], &["5", "3", "1"]);
    assert_eq!(f1[3], format!("{:.9}", r1.rms_position));
    assert_eq!(f1[4], "", "no orientation for task 3");
    let f2: Vec<&str> = lines[2].split(',').collect();
    assert_eq!(&f2[..3], &["6", "8", "2"]);
    assert_eq!(f2[3], format!("{:.9}", r2.rms_position));
    let o2 = r2.rms_orientation.unwrap();
    assert!(o2 > 0.0, "orientation for task 8");
    assert_eq!(f2[4], format!("{o2:.9}"));
}

#[test]
fn ideal_case_tracks_with_small_error() {
    // True model, no noise, no friction: the acceleration- and force-based controllers
    // 3, 4, 6 and 7 follow the first stroke of the slow star within 1 mm (the stroke is
    // 112 mm long); what remains is the one-tick delay, the actuator lag and the plant
    // integration. Controllers 6 and 7 get 2 and 1.5 mm: they hold their null space with
    // the soft posture torque `d xi_2` (`d alpha = 1.5 N m/rad`, see `taskspace_control::config`),
    // which has not settled within this test's 0.1 s hold (6 also sags there, as it
    // compensates gravity only through the task space), and the delayed torque lets part
    // of that motion into the task.
    let cfg = quick_cfg().noiseless().frictionless();
    let a = Arm::builtin(&cfg).unwrap();
    for (c, bound) in [(3, 1e-3), (4, 1e-3), (6, 2e-3), (7, 1.5e-3)] {
        let spec = RunSpec { model: a.truth, ..short(&a, c, 3, 1, 0.8, false) };
        let r = run(&spec, &cfg, &a).unwrap();
        assert!(r.diverged.is_none(), "controller {c}: {:?}", r.diverged);
        assert!(r.peak_position < bound, "controller {c}: peak error {} m", r.peak_position);
    }
}
