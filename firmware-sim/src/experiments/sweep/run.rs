//! A sweep's runs: benchmark runs of [`crate::runner::run`] on the parallel runner
//! [`crate::runner::pool`], on one machine.
//!
//! Each grid cell becomes a configuration and a run spec: the axis values are applied to
//! a copy of the base configuration (sensor noise, actuator bandwidth, task gain scale) and
//! to the spec (payload, the controller's model perturbed from the base model with the
//! run's seed). The runner keeps the order of the cells, so the rows depend only on
//! the cells and never on scheduling. A progress bar with an ETA goes to stderr (hidden when stderr is
//! not a terminal).
use super::axis::AxisKind;
use super::grid::Cell;
use super::row::Row;
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use crate::emulator::perturb::perturb;
use crate::runner::pool::map;
use crate::runner::run::{run, Record, RunSpec};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rbd_dynamics::Model;

/// The controller's model at model error `f` for `seed`: `base` perturbed as
/// [`perturb`] perturbs a model; `f = 0` is `base` itself.
pub fn model_for<const N: usize>(base: &Model<f64, N>, f: f64, seed: u64) -> Model<f64, N> {
    if f == 0.0 {
        *base
    } else {
        perturb(base, f, seed)
    }
}

/// The configuration and spec of `cell`.
pub fn setup<const N: usize>(
    cell: &Cell,
    base_cfg: &SimConfig<N>,
    base_model: &Model<f64, N>,
    max_time: Option<f64>,
) -> (SimConfig<N>, RunSpec<N>) {
    let mut cfg = *base_cfg;
    let noise = cell.value(AxisKind::NoiseScale);
    cfg.sensors.position_noise *= noise;
    cfg.sensors.torque_noise *= noise;
    for a in cfg.actuators.iter_mut() {
        a.bandwidth_hz = cell.value(AxisKind::Bandwidth);
    }
    cfg.task_gain_scale = cell.value(AxisKind::GainScale);
    // The gain and bandwidth axes leave the stability margin on purpose: measured, not refused.
    cfg.refuse_outside_margin = false;
    let spec = RunSpec {
        controller: cell.controller,
        task: cell.task,
        seed: cell.seed,
        model: model_for(base_model, cell.value(AxisKind::ModelError), cell.seed),
        payload_kg: cell.value(AxisKind::Payload),
        push: None,
        record: Record::default(),
        max_time,
    };
    (cfg, spec)
}

/// Runs `cell`.
pub fn run_cell<const N: usize>(
    cell: &Cell,
    base_cfg: &SimConfig<N>,
    arm: &Arm<N>,
    base_model: &Model<f64, N>,
    max_time: Option<f64>,
) -> Result<Row, String> {
    let (cfg, spec) = setup(cell, base_cfg, base_model, max_time);
    let r = run(&spec, &cfg, arm).map_err(|e| format!("run {}: {e}", cell.index))?;
    Ok(Row {
        index: cell.index,
        values: cell.values,
        controller: cell.controller,
        task: cell.task,
        seed: cell.seed,
        rms_position: r.rms_position,
        rms_orientation: r.rms_orientation,
        diverged: r.diverged.is_some(),
        flag_ticks: r.flag_ticks,
    })
}

fn bar(n: usize, progress: bool) -> ProgressBar {
    if !progress {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::with_draw_target(Some(n as u64), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(
        "  [{elapsed_precise}] [{bar:40}] {pos}/{len} runs, {per_sec}, ETA {eta_precise}",
    ) {
        b.set_style(style.progress_chars("#>-"));
    }
    b
}

/// Runs `cells` on `jobs` threads; rows in the order of `cells`.
pub fn run_cells<const N: usize>(
    cells: &[Cell],
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
    base_model: &Model<f64, N>,
    max_time: Option<f64>,
    jobs: usize,
    progress: bool,
) -> Result<Vec<Row>, String> {
    let pb = bar(cells.len(), progress);
    let done = |_: usize| pb.inc(1);
    let rows = map(cells, jobs, &done, |cell| run_cell(cell, cfg, arm, base_model, max_time));
    pb.finish_and_clear();
    rows.into_iter().collect()
}
