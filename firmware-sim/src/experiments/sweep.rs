//! `taskspace-sim sweep`: the benchmark over a grid of model errors, payloads, sensor noise,
//! gains and actuator bandwidths, with many seeds, sharded for array-job schedulers.
//!
//! Pipeline: the grid ([`grid`], axes in [`axis`]) is enumerated; a slice of it
//! ([`shard`]) is run in parallel by the runner (benchmark runs of [`crate::runner::run`], [`run`]); the
//! rows ([`row`]) go to `OUT/runs.csv`, or for a shard to `OUT/part-K-of-N.csv`
//! ([`part`]), which `--merge DIR` joins back. The report ([`report`]: [`figures`] from
//! [`stats`] and [`plots`], [`divergence`], bootstrap [`intervals`]) is built from the rows
//! alone, so a merged sweep and an unsharded one write the same bytes. Every run depends
//! only on its cell and seed. Examples for Slurm and Kubernetes: `docs/sweep.md`.
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use crate::experiments::models::{ControllerModel, ModelChoice};
use crate::runner::tasks::task;
use std::path::{Path, PathBuf};

pub mod axis;
pub mod bootstrap;
pub mod divergence;
pub mod figures;
pub mod grid;
pub mod intervals;
pub mod part;
pub mod plots;
pub mod preset;
pub mod report;
pub mod row;
pub mod run;
pub mod shard;
pub mod slice;
pub mod stats;

use grid::Grid;
use row::Row;
use shard::Shard;

/// Options of `taskspace-sim sweep` (a run; the merge is [`merge_into`]).
#[derive(Clone, Debug, PartialEq)]
pub struct SweepOptions {
    /// The grid (its `settings` are filled from the options by [`settings`]).
    pub grid: Grid,
    /// The model that model error 0 stands for.
    pub model: ModelChoice,
    /// A slice to run, `None`: the whole grid with its report.
    pub shard: Option<Shard>,
    /// Worker threads.
    pub jobs: usize,
    /// Output folder.
    pub out: PathBuf,
    /// Sensor noise and quantisation off.
    pub noiseless: bool,
    /// Joint friction off.
    pub frictionless: bool,
    /// Stop each run after this much pattern time (s).
    pub max_time: Option<f64>,
    /// Write the figures.
    pub plots: bool,
    /// Progress bar on stderr.
    pub progress: bool,
}

/// The settings that change results besides the axes, for the part files.
pub fn settings(o: &SweepOptions) -> Vec<String> {
    let mut s = vec![format!("model={}", o.model.label())];
    if o.noiseless {
        s.push("noiseless".into());
    }
    if o.frictionless {
        s.push("no-friction".into());
    }
    if let Some(t) = o.max_time {
        s.push(format!("max-time={t}"));
    }
    s
}

/// What a sweep or a merge wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepOutput {
    /// Rows written.
    pub rows: Vec<Row>,
    /// Files written.
    pub files: Vec<PathBuf>,
}

fn write(path: &Path, text: &str) -> Result<PathBuf, String> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(path.to_path_buf())
}

fn create(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))
}

/// Task names for the report.
fn task_name(t: u8) -> String {
    task(t, &SimConfig::builtin()).map_or_else(String::new, |x| x.name.to_string())
}

/// Writes `runs.csv`, `report.md` and (with `plots`) the figures of a whole grid into `out`.
pub fn write_outputs(
    grid: &Grid,
    rows: &[Row],
    out: &Path,
    plots: bool,
) -> Result<Vec<PathBuf>, String> {
    create(out)?;
    let mut files = vec![write(&out.join("runs.csv"), &part::runs_csv(rows))?];
    if plots {
        files.extend(figures::write_all(grid, rows, &task_name, out)?);
    }
    files.push(write(&out.join("report.md"), &report::markdown(grid, rows, &task_name, plots))?);
    Ok(files)
}

/// Runs the sweep (or its slice) with the base configuration `cfg` on `arm`, model error 0
/// being `model` (`o.model` resolved).
pub fn sweep<const N: usize>(
    o: &SweepOptions,
    model: &ControllerModel<N>,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
) -> Result<SweepOutput, String> {
    let mut grid = o.grid.clone();
    grid.settings = settings(o);
    grid.validate()?;
    let shard = o.shard.unwrap_or(Shard::ALL);
    let cells: Vec<grid::Cell> = shard.indices(grid.len()).filter_map(|i| grid.cell(i)).collect();
    let rows = run::run_cells(&cells, cfg, arm, &model.model, o.max_time, o.jobs, o.progress)?;
    let files = match o.shard {
        Some(s) => {
            create(&o.out)?;
            vec![write(&o.out.join(s.file_name()), &part::part_text(&grid, s, &rows))?]
        }
        None => write_outputs(&grid, &rows, &o.out, o.plots)?,
    };
    Ok(SweepOutput { rows, files })
}

/// Joins the part files of `dir` into `out` (`runs.csv`, report, figures).
pub fn merge_into(dir: &Path, out: &Path, plots: bool) -> Result<SweepOutput, String> {
    let (grid, rows) = part::merge(dir)?;
    let files = write_outputs(&grid, &rows, out, plots)?;
    Ok(SweepOutput { rows, files })
}
