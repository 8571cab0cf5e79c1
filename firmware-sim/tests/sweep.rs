//! `sweep`: the merged shards of a small grid are byte-identical to the unsharded sweep; a
//! missing, duplicated, truncated or foreign part is an error naming it; bad axis specs are
//! one clear error line each (through the binary).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use std::path::{Path, PathBuf};
use std::process::Command;
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::experiments::models::{ControllerModel, ModelChoice};
use taskspace_sim::experiments::sweep::axis::parse_axis;
use taskspace_sim::experiments::sweep::grid::Grid;
use taskspace_sim::experiments::sweep::shard::Shard;
use taskspace_sim::experiments::sweep::{merge_into, sweep, SweepOptions};

fn tmp(name: &str) -> PathBuf {
    let d =
        std::env::temp_dir().join(format!("taskspace-sweep-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn quick_cfg() -> SimConfig<7> {
    let mut cfg = SimConfig::builtin();
    cfg.settle_time = 0.1;
    cfg
}

/// 2 x 2 x 2 controllers x 1 task x 2 seeds = 16 short runs, with a model error large
/// enough that some runs differ a lot.
fn options(out: &Path, shard: Option<Shard>, jobs: usize) -> SweepOptions {
    SweepOptions {
        grid: Grid {
            name: "small".into(),
            axes: vec![
                parse_axis("model-error=0,0.6").unwrap(),
                parse_axis("payload=0,1").unwrap(),
            ],
            controllers: vec![2, 7],
            tasks: vec![4],
            seeds: vec![1, 2],
            settings: vec![],
        },
        model: ModelChoice::True,
        shard,
        jobs,
        out: out.to_path_buf(),
        noiseless: false,
        frictionless: false,
        max_time: Some(0.4),
        plots: true,
        progress: false,
    }
}

fn read(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

fn shards(dir: &Path) {
    let (cfg, a) = (quick_cfg(), Arm::builtin(&quick_cfg()).unwrap());
    for k in 1..=3 {
        sweep(&options(dir, Some(Shard { k, n: 3 }), 1), &ControllerModel::truth(&a), &cfg, &a)
            .unwrap();
    }
}

#[test]
fn merged_shards_are_byte_identical_to_the_whole_sweep() {
    let cfg = quick_cfg();
    let a = Arm::builtin(&cfg).unwrap();
    let whole = tmp("whole");
    let out = sweep(&options(&whole, None, 2), &ControllerModel::truth(&a), &cfg, &a).unwrap();
    assert_eq!(out.rows.len(), 16);
    let parts = tmp("parts");
    shards(&parts);
    let merged = tmp("merged");
    let m = merge_into(&parts, &merged, true).unwrap();
    assert_eq!(m.rows, out.rows);
    let csv = read(&whole, "runs.csv");
    assert_eq!(csv.iter().filter(|&&b| b == b'\n').count(), 1 + 16, "header and 16 rows");
    for f in ["runs.csv", "report.md", "task4_model_error.png", "task4_payload_kg.png"] {
        assert_eq!(read(&whole, f), read(&merged, f), "{f} differs");
    }
    // The runs really depend on the axes: the model error changes the errors.
    let rows = &out.rows;
    assert!(rows.iter().any(|r| r.values[0] == 0.6));
    let e0: Vec<f64> = rows.iter().filter(|r| r.values[0] == 0.0).map(|r| r.rms_position).collect();
    let e6: Vec<f64> = rows.iter().filter(|r| r.values[0] == 0.6).map(|r| r.rms_position).collect();
    assert!(e0.iter().zip(&e6).all(|(x, y)| x != y));
    let report = String::from_utf8(read(&whole, "report.md")).unwrap();
    assert!(report.contains("## Confidence intervals at model error 0"));
    assert!(report.contains("first diverges"));
    for d in [whole, parts, merged] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn missing_duplicated_truncated_and_foreign_parts_are_named() {
    let parts = tmp("bad-parts");
    shards(&parts);
    let out = tmp("bad-out");
    assert!(merge_into(&parts, &out, false).is_ok());

    std::fs::copy(parts.join("part-1-of-3.csv"), parts.join("copy.csv")).unwrap();
    let e = merge_into(&parts, &out, false).unwrap_err();
    assert!(e.contains("1/3") && e.contains("copy.csv") && e.contains("part-1-of-3.csv"), "{e}");
    std::fs::remove_file(parts.join("copy.csv")).unwrap();

    let two = parts.join("part-2-of-3.csv");
    let text = std::fs::read_to_string(&two).unwrap();
    std::fs::remove_file(&two).unwrap();
    let e = merge_into(&parts, &out, false).unwrap_err();
    assert!(e.contains("missing") && e.contains("2/3") && e.contains("part-2-of-3.csv"), "{e}");

    let cut: Vec<&str> = text.lines().collect();
    std::fs::write(&two, cut[..cut.len() - 1].join("\n") + "\n").unwrap();
    let e = merge_into(&parts, &out, false).unwrap_err();
    assert!(e.contains("1 of 16 runs missing") && e.contains("part 2/3"), "{e}");

    std::fs::write(&two, text.replace("# seeds: 1,2", "# seeds: 1,3")).unwrap();
    let e = merge_into(&parts, &out, false).unwrap_err();
    assert!(e.contains("part-2-of-3.csv") && e.contains("grids differ"), "{e}");

    std::fs::write(&two, &text).unwrap();
    assert!(merge_into(&parts, &out, false).is_ok());
    assert!(merge_into(&out, &out, false).unwrap_err().contains("no part files"));
    let _ = std::fs::remove_dir_all(parts);
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn bad_sweep_flags_are_one_clear_line() {
    let cases: &[(&[&str], &str)] = &[
        (&["sweep", "--axis", "model-error=0:0.5:0"], "--axis model-error: empty range `0:0.5:0`"),
        (&["sweep", "--axis", "payload=1:0:3"], "empty range"),
        (&["sweep", "--axis", "stiffness=1,2"], "--axis: unknown axis `stiffness`"),
        (&["sweep", "--axis", "noise-scale=-0.5,1"], "-0.5 is a negative noise scale"),
        (&["sweep", "--axis", "payload=0,1", "--axis", "payload=2"], "given twice"),
        (&["sweep", "--preset", "fast"], "unknown preset `fast`"),
        (&["sweep", "--shard", "4/3"], "--shard: `4/3` is not K/N"),
        (&["sweep", "--seeds", "5-1"], "--seeds: empty or too long range `5-1`"),
        (&["sweep", "--merge", "x", "--seeds", "1"], "does not apply to a merge"),
        (&["sweep", "--model", "perturbed:0.1", "--axis", "model-error=0,0.1"], "perturbs"),
    ];
    for (args, msg) in cases {
        let out = Command::new(env!("CARGO_BIN_EXE_taskspace-sim")).args(*args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: one line: {err}");
        assert!(err.starts_with("error: ") && err.contains(msg), "{args:?}: {err}");
    }
    let dir = tmp("merge-none");
    let out = Command::new(env!("CARGO_BIN_EXE_taskspace-sim"))
        .args(["sweep", "--merge", dir.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(err.lines().count() == 1 && err.contains("no part files"), "{err}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn neutral_axes_are_the_plain_experiment() {
    use taskspace_sim::experiments::sweep::axis::{AxisKind, ALL_AXES, NEUTRAL_BANDWIDTH_HZ};
    use taskspace_sim::experiments::sweep::run::run_cell;
    use taskspace_sim::runner::run::{run, Record, RunSpec};
    let cfg = quick_cfg();
    assert!(cfg.actuators.iter().all(|a| a.bandwidth_hz == NEUTRAL_BANDWIDTH_HZ));
    let a = Arm::builtin(&cfg).unwrap();
    let grid = Grid {
        name: "n".into(),
        axes: vec![],
        controllers: vec![6],
        tasks: vec![3],
        seeds: vec![5],
        settings: vec![],
    };
    let cell = grid.cell(0).unwrap();
    assert_eq!(cell.values, ALL_AXES.map(AxisKind::neutral));
    let row = run_cell(&cell, &cfg, &a, &a.truth, Some(0.5)).unwrap();
    let spec = RunSpec {
        controller: 6,
        task: 3,
        seed: 5,
        model: a.truth,
        payload_kg: 0.0,
        push: None,
        record: Record::default(),
        max_time: Some(0.5),
    };
    let plain = run(&spec, &cfg, &a).unwrap();
    assert_eq!(row.rms_position.to_bits(), plain.rms_position.to_bits());
    assert!(row.rms_position > 0.0);
    // A gain scale changes the run; so does a bandwidth.
    let mut other = cell;
    other.values[AxisKind::GainScale as usize] = 2.0;
    let scaled = run_cell(&other, &cfg, &a, &a.truth, Some(0.5)).unwrap();
    assert_ne!(scaled.rms_position, row.rms_position);
    let mut other = cell;
    other.values[AxisKind::Bandwidth as usize] = 20.0;
    let slow = run_cell(&other, &cfg, &a, &a.truth, Some(0.5)).unwrap();
    assert_ne!(slow.rms_position, row.rms_position);
    // Noise scale 0 is the noiseless configuration's noise (quantisation kept).
    let mut other = cell;
    other.values[AxisKind::NoiseScale as usize] = 0.0;
    let quiet = run_cell(&other, &cfg, &a, &a.truth, Some(0.5)).unwrap();
    let mut silent = cfg;
    silent.sensors.position_noise = 0.0;
    silent.sensors.torque_noise = 0.0;
    let plain_quiet = run(&spec, &silent, &a).unwrap();
    assert_eq!(quiet.rms_position.to_bits(), plain_quiet.rms_position.to_bits());
    assert_ne!(quiet.rms_position, row.rms_position);
    // Model error 0 is the base model itself; above it, the run's seed draws the error.
    let mut other = cell;
    other.values[AxisKind::ModelError as usize] = 0.3;
    let off = run_cell(&other, &cfg, &a, &a.truth, Some(0.5)).unwrap();
    let model = taskspace_sim::emulator::perturb::perturb(&a.truth, 0.3, 5);
    let perturbed = RunSpec { model, ..spec };
    assert_eq!(
        off.rms_position.to_bits(),
        run(&perturbed, &cfg, &a).unwrap().rms_position.to_bits()
    );
}
