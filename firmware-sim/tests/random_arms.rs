//! Every model-dependent gain derived from the arm, checked on random arms: on 32
//! random arms (`taskspace_sim::arm::random`, seeds 1-32, odd ones 7 DOF, even ones 6), with
//! the reduced hydraulic (60 Hz torque loop) and the electric drive presets, all eight controllers in the ideal case
//! (true model, no noise, no friction) on tasks 1 and 7 either track within 10 mm RMS
//! (controllers 1-7) or 25 mm (controller 8), or are refused at setup (a run error starting
//! with [`REFUSED`]); no more than one arm in ten may be refused.
//!
//! Each run is the shortest that holds one full figure-8 period in its RMS window: the ramp
//! cycle and one measured cycle (`max_time` = 8 s of the 12 s pattern). The arms go through
//! the same loader and automatic setup as `taskspace-sim --robot PATH --ee tool`; an arm the
//! setup cannot use (no start posture, a task out of reach) is a generator bug and fails.
//!
//! Asserted for all eight controllers. With the former constant null-space inertia
//! controller 5 failed on 30 of the 32 arms, 6 on nearly all, 7 on 15 runs; with the
//! velocity reference's null-space rate at the constant `alpha = 50`, controller 1 diverged
//! on task 7 on 11 of the 16 7-DOF arms with the reduced drives, controller 2 on 4 (a 20 Hz
//! mode of the joint loop and the reference, [`taskspace_control::margin`]).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rbd_dynamics::io::DynDescription;
use std::path::PathBuf;
use taskspace_sim::arm::ready::ready;
use taskspace_sim::arm::setup::Drives;
use taskspace_sim::arm::{file, random};
use taskspace_sim::runner::pool;
use taskspace_sim::runner::run::{run, Record, RunSpec};
use taskspace_sim::runner::tasks::task;
use taskspace_sim::runner::trajectory::Pattern;

/// How a run error names a refusal at controller setup.
const REFUSED: &str = "controller setup refused";
/// Tasks run.
const TASKS: [u8; 2] = [1, 7];
/// Worker threads (the test machine's cores).
const JOBS: usize = 2;

/// RMS position error bound (m) of controller `c`.
fn bound(c: u8) -> f64 {
    if c == 8 {
        0.025
    } else {
        0.010
    }
}

/// What became of one run.
#[derive(Clone, Debug)]
enum Outcome {
    /// RMS position error (m) and the divergence note, if the run stopped.
    Tracked(f64, Option<String>),
    /// Refused at setup, with the criterion's message.
    Refused(String),
    /// Any other error.
    Failed(String),
}

/// One run's key and outcome.
struct Row {
    controller: u8,
    task: u8,
    outcome: Outcome,
}

fn arms() -> Vec<(u64, usize)> {
    (1..=32).map(|s| (s, if s % 2 == 1 { 7 } else { 6 })).collect()
}

fn preset_name(d: Drives) -> &'static str {
    match d {
        Drives::Reduced => "reduced hydraulic",
        Drives::Hydraulic => "physical hydraulic",
        Drives::Electric => "electric",
    }
}

/// Every controller on every task of [`TASKS`] on one arm with one preset.
fn runs<const N: usize>(desc: &DynDescription, drives: Drives) -> Result<Vec<Row>, String> {
    let robot = desc.to_fixed::<N>().map_err(|e| e.to_string())?;
    let r = ready(robot, None, drives, &TASKS, true, true)?;
    let mut rows = Vec::new();
    for number in TASKS {
        let t = task(number, &r.cfg).ok_or("no task")?;
        // The ramp cycle and one measured cycle.
        let max_time = match t.pattern {
            Pattern::Figure8(f) => f.window().0 + f.period,
            Pattern::Star(s) => s.duration(),
        };
        for controller in 1..=8 {
            let spec = RunSpec {
                controller,
                task: number,
                seed: 1,
                model: r.arm.truth,
                payload_kg: 0.0,
                push: None,
                record: Record::default(),
                max_time: Some(max_time),
            };
            let outcome = match run(&spec, &r.cfg, &r.arm) {
                Ok(res) => Outcome::Tracked(res.rms_position, res.diverged),
                Err(e) if e.starts_with(REFUSED) => Outcome::Refused(e),
                Err(e) => Outcome::Failed(e),
            };
            rows.push(Row { controller, task: number, outcome });
        }
    }
    Ok(rows)
}

#[test]
fn random_arms_track_or_are_refused() {
    let started = std::time::Instant::now();
    let dir: PathBuf = std::env::temp_dir().join(format!("random-arms-{}", std::process::id()));
    let mut jobs = Vec::new();
    for (seed, dof) in arms() {
        let (path, ee) = random::write_random_arm(&dir, seed, dof).unwrap();
        let desc = file::load_robot(&path, Some(ee)).unwrap();
        for drives in [Drives::Reduced, Drives::Electric] {
            jobs.push((seed, dof, drives, desc.clone()));
        }
    }
    let results = pool::map(&jobs, JOBS, &|_| {}, |(_, dof, drives, desc)| match dof {
        6 => runs::<6>(desc, *drives),
        _ => runs::<7>(desc, *drives),
    });

    let mut failures: Vec<String> = Vec::new();
    // Per (preset, task, controller): failed runs, of which diverged, and the worst RMS (m).
    let mut by_law: std::collections::BTreeMap<(&str, u8, u8), (usize, usize, f64)> =
        std::collections::BTreeMap::new();
    let mut refused_arms: Vec<u64> = Vec::new();
    println!(
        "| arm | dof | preset | worst controller (task) | worst RMS (mm) | failed runs | refused |"
    );
    println!("|---|---|---|---|---|---|---|");
    for ((seed, dof, drives, _), result) in jobs.iter().zip(&results) {
        let preset = preset_name(*drives);
        let label = format!("arm {seed} ({dof} DOF, {preset})");
        let rows = match result {
            Ok(rows) => rows,
            Err(e) => {
                println!("| {seed} | {dof} | {preset} | setup error | - | - | - |");
                failures.push(format!("{label}: setup error (a generator bug): {e}"));
                continue;
            }
        };
        // Worst by the ratio of RMS to its bound, so that controller 8's looser bound counts.
        let mut worst: Option<(f64, u8, u8, f64)> = None;
        let (mut failed, mut refused) = (0, 0);
        for row in rows {
            let what = format!("{label} c{} task {}", row.controller, row.task);
            match &row.outcome {
                Outcome::Tracked(rms, diverged) => {
                    let ratio = rms / bound(row.controller);
                    if worst.is_none_or(|w| ratio > w.0) {
                        worst = Some((ratio, row.controller, row.task, *rms));
                    }
                    let agg = by_law.entry((preset, row.task, row.controller)).or_default();
                    agg.2 = agg.2.max(*rms);
                    if ratio > 1.0 || diverged.is_some() {
                        failed += 1;
                        agg.0 += 1;
                        agg.1 += usize::from(diverged.is_some());
                        let note = diverged.as_deref().unwrap_or("");
                        let line = format!("{what}: RMS {:.1} mm {note}", rms * 1e3);
                        failures.push(line);
                    }
                }
                Outcome::Refused(e) => {
                    refused += 1;
                    println!("refused: {what}: {e}");
                }
                Outcome::Failed(e) => {
                    failed += 1;
                    failures.push(format!("{what}: error: {e}"));
                }
            }
        }
        if refused > 0 && !refused_arms.contains(seed) {
            refused_arms.push(*seed);
        }
        let (c, t, rms) = worst.map_or(("-".into(), 0, f64::NAN), |w| (w.1.to_string(), w.2, w.3));
        println!(
            "| {seed} | {dof} | {preset} | {c} ({t}) | {:.1} | {failed} | {refused} |",
            rms * 1e3
        );
    }
    let arms = arms().len();
    println!(
        "{} runs on {arms} arms in {:.0} s; {} failed; {} arms refused ({:?})",
        jobs.len() * TASKS.len() * 8,
        started.elapsed().as_secs_f64(),
        failures.len(),
        refused_arms.len(),
        refused_arms
    );
    println!("| preset | task | controller | failed arms | of which diverged | worst RMS (mm) |");
    println!("|---|---|---|---|---|---|");
    for ((preset, t, c), (failed, diverged, worst)) in &by_law {
        println!("| {preset} | {t} | {c} | {failed} | {diverged} | {:.1} |", worst * 1e3);
    }
    for f in &failures {
        println!("FAIL {f}");
    }
    assert!(
        refused_arms.len() * 10 <= arms,
        "{} of {arms} arms refused: more than one in ten",
        refused_arms.len()
    );
    assert!(failures.is_empty(), "{} runs failed (listed above)", failures.len());
}
