//! Throughput of `cargo xtask sweep --preset robustness`: runs per second of one fixed
//! slice of its grid (shard `1/SWEEP_SHARDS`, default 1/8: 400 of its 3,200 runs) on
//! `SWEEP_JOBS` worker threads (default 2), measured end to end like the sweep itself
//! (configuration, model perturbation, the run, its row). Run:
//! `cargo bench -p taskspace-tests --bench sweep` (or `cargo xtask bench sweep`).
//!
//! Prints `sweep.robustness runs=R jobs=J wall_s=W runs_per_s=R/W cpu_s=C runs_per_cpu_s=R/C`.
//! `cpu_s` is the process's user + system time from `/proc/self/stat` (Linux, in the
//! kernel's fixed 100 Hz user ticks; omitted elsewhere). On a machine shared with other
//! work `wall_s` is pessimistic; `runs_per_cpu_s` times the number of free cores bounds
//! what an idle machine does.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]
use std::time::Instant;
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::experiments::identify::Estimator;
use taskspace_sim::experiments::models::{resolve, ModelChoice};
use taskspace_sim::experiments::sweep::grid::Grid;
use taskspace_sim::experiments::sweep::preset::preset;
use taskspace_sim::experiments::sweep::run::run_cells;
use taskspace_sim::experiments::sweep::shard::Shard;

fn env(name: &str, default: usize) -> usize {
    std::env::var(name).ok().and_then(|s| s.parse().ok()).filter(|&n| n > 0).unwrap_or(default)
}

/// User + system CPU seconds of this process, if `/proc` has them.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let (utime, stime): (f64, f64) = (f.get(11)?.parse().ok()?, f.get(12)?.parse().ok()?);
    Some((utime + stime) / 100.0)
}

fn main() {
    let (n, jobs) = (env("SWEEP_SHARDS", 8), env("SWEEP_JOBS", 2));
    let p = preset("robustness").unwrap();
    let grid = Grid {
        name: p.name.into(),
        axes: p.axes,
        controllers: p.controllers,
        tasks: p.tasks,
        seeds: p.seeds,
        settings: vec![],
    };
    let cells: Vec<_> =
        Shard { k: 1, n }.indices(grid.len()).filter_map(|i| grid.cell(i)).collect();
    let cfg = SimConfig::builtin();
    let a = Arm::builtin(&cfg).unwrap();
    // Identified into a scratch folder (same seed, same model as results/identified/).
    let scratch =
        std::env::temp_dir().join(format!("taskspace-bench-sweep-{}", std::process::id()));
    let (model, _) = resolve(&ModelChoice::Identified(Estimator::Virtual), &a, &scratch).unwrap();
    let _ = std::fs::remove_dir_all(&scratch);
    let (t0, c0) = (Instant::now(), cpu_seconds());
    let rows = run_cells(&cells, &cfg, &a, &model.model, None, jobs, false).unwrap();
    let wall = t0.elapsed().as_secs_f64();
    let r = rows.len() as f64;
    let mut line = format!(
        "sweep.robustness runs={} jobs={jobs} wall_s={wall:.2} runs_per_s={:.1}",
        rows.len(),
        r / wall
    );
    if let (Some(c0), Some(c1)) = (c0, cpu_seconds()) {
        let cpu = c1 - c0;
        line.push_str(&format!(" cpu_s={cpu:.2} runs_per_cpu_s={:.1}", r / cpu.max(1e-9)));
    }
    println!("{line}");
}
