//! A sweep's runs on the experiment of `crate::experiment`, in parallel on one machine.
//!
//! Each grid cell becomes a configuration and a run spec: the axis values are applied to
//! a copy of the base configuration (sensor noise, actuator bandwidth, task gain scale) and
//! to the spec (payload, the controller's model perturbed from the base model with the
//! run's seed). The runs of a slice are handed to `jobs` worker threads from a shared
//! counter and their rows stored by position, so the rows depend only on the cells and
//! never on scheduling. A progress bar with an ETA goes to stderr (hidden when stderr is
//! not a terminal).
use super::axis::AxisKind;
use super::grid::Cell;
use super::row::Row;
use crate::config::SimConfig;
use crate::experiment::{run, Arm, Record, RunSpec};
use crate::models::ModelChoice;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The controller's model at model error `f` for `seed`, from `base`.
pub fn model_for(base: ModelChoice, f: f64, seed: u64) -> Result<ModelChoice, String> {
    if f == 0.0 {
        return Ok(base);
    }
    match base {
        ModelChoice::True => Ok(ModelChoice::Perturbed { fraction: f, seed }),
        ModelChoice::Given(g) => Ok(ModelChoice::PerturbedGiven { base: g, fraction: f, seed }),
        other => Err(format!(
            "the model-error axis perturbs `true`, an identified or a file model, not `{}`",
            other.label()
        )),
    }
}

/// The configuration and spec of `cell`.
pub fn setup(
    cell: &Cell,
    base_cfg: &SimConfig,
    base_model: ModelChoice,
    max_time: Option<f64>,
) -> Result<(SimConfig, RunSpec), String> {
    let mut cfg = *base_cfg;
    let noise = cell.value(AxisKind::NoiseScale);
    cfg.sensors.position_noise *= noise;
    cfg.sensors.torque_noise *= noise;
    for a in cfg.actuators.iter_mut() {
        a.bandwidth_hz = cell.value(AxisKind::Bandwidth);
    }
    cfg.task_gain_scale = cell.value(AxisKind::GainScale);
    let spec = RunSpec {
        controller: cell.controller,
        task: cell.task,
        seed: cell.seed,
        model: model_for(base_model, cell.value(AxisKind::ModelError), cell.seed)?,
        payload_kg: cell.value(AxisKind::Payload),
        push: None,
        record: Record::default(),
        max_time,
    };
    Ok((cfg, spec))
}

/// Runs `cell`.
pub fn run_cell(
    cell: &Cell,
    base_cfg: &SimConfig,
    arm: &Arm,
    base_model: ModelChoice,
    max_time: Option<f64>,
) -> Result<Row, String> {
    let (cfg, spec) = setup(cell, base_cfg, base_model, max_time)?;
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
pub fn run_cells(
    cells: &[Cell],
    cfg: &SimConfig,
    arm: &Arm,
    base_model: ModelChoice,
    max_time: Option<f64>,
    jobs: usize,
    progress: bool,
) -> Result<Vec<Row>, String> {
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<Result<Row, String>>>> =
        cells.iter().map(|_| Mutex::new(None)).collect();
    let pb = bar(cells.len(), progress);
    std::thread::scope(|s| {
        for _ in 0..jobs.max(1).min(cells.len().max(1)) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(cell) = cells.get(i) else { break };
                let r = run_cell(cell, cfg, arm, base_model, max_time);
                if let Ok(mut slot) = slots[i].lock() {
                    *slot = Some(r);
                }
                pb.inc(1);
            });
        }
    });
    pb.finish_and_clear();
    slots
        .into_iter()
        .map(|m| m.into_inner().ok().flatten().unwrap_or_else(|| Err("run did not finish".into())))
        .collect()
}
