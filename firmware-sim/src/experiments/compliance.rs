//! The compliance experiment: a scripted push at the end effector during the slow figure 8
//! (task 1), measured per controller.
//!
//! Each controller runs task 1 twice with the same seed, without and with a push of
//! `force` newtons along `-n` of the task plane (horizontally towards the body) for
//! `duration` seconds starting at pattern time `start`. Measures:
//! - peak deviation `d_max = max_t |p_push(t) - p_free(t)|` over the push and the
//!   `observe` seconds after it: the displacement the push caused, tracking error removed;
//! - effective stiffness `force / d_max` (N/m);
//! - recovery time: from the end of the push until the tracking error `|p_d - p|` of the
//!   pushed run is back within twice its pre-push RMS (the second before the push) for good
//!   (within the observation window; "none" if it never is).
//!
//! The original study judged compliance by hand; this measures it.
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use crate::experiments::models::{ControllerModel, ModelChoice};
use crate::runner::pool::run_all;
use crate::runner::run::{Push, Record, RunResult, RunSpec};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Options of `taskspace-sim compliance`.
#[derive(Clone, Debug, PartialEq)]
pub struct ComplianceOptions {
    /// Controllers (1-8).
    pub controllers: Vec<u8>,
    /// Noise seed.
    pub seed: u64,
    /// The controllers' model (resolved once before the runs).
    pub model: ModelChoice,
    /// Push force (N).
    pub force: f64,
    /// Push start, pattern time (s).
    pub start: f64,
    /// Push duration (s).
    pub duration: f64,
    /// Observation time after the push (s).
    pub observe: f64,
    /// Worker threads.
    pub jobs: usize,
    /// Output directory.
    pub out: PathBuf,
    /// Sensor noise and quantisation off.
    pub noiseless: bool,
    /// Joint friction off.
    pub frictionless: bool,
}

/// The measures of one controller.
#[derive(Clone, Debug, PartialEq)]
pub struct ComplianceRow {
    /// Controller 1-8.
    pub controller: u8,
    /// Tracking RMS before the push (m).
    pub pre_error: f64,
    /// Peak deviation caused by the push (m).
    pub peak_deviation: f64,
    /// Effective stiffness (N/m).
    pub stiffness: f64,
    /// Recovery time (s), `None` if not recovered in the observation window.
    pub recovery: Option<f64>,
    /// Divergence note of either run.
    pub note: Option<String>,
}

/// Measures of one controller from its free and pushed runs.
pub fn measure<const N: usize>(
    free: &RunResult<N>,
    pushed: &RunResult<N>,
    opts: &ComplianceOptions,
) -> ComplianceRow {
    let (t0, t1) = (opts.start, opts.start + opts.duration);
    let t_end = t1 + opts.observe;
    let pre: Vec<f64> = pushed
        .trace
        .iter()
        .filter(|(tp, _, _)| *tp >= t0 - 1.0 && *tp < t0)
        .map(|(_, pd, p)| (pd - p).norm())
        .collect();
    let pre_error = (pre.iter().map(|e| e * e).sum::<f64>() / pre.len().max(1) as f64).sqrt();
    let mut peak: f64 = 0.0;
    for ((tp, _, a), (_, _, b)) in pushed.trace.iter().zip(&free.trace) {
        if *tp >= t0 && *tp <= t_end {
            peak = peak.max((a - b).norm());
        }
    }
    let threshold = 2.0 * pre_error;
    let after: Vec<(f64, f64)> = pushed
        .trace
        .iter()
        .filter(|(tp, _, _)| *tp >= t1 && *tp <= t_end)
        .map(|(tp, pd, p)| (*tp, (pd - p).norm()))
        .collect();
    let recovery = match after.iter().rposition(|&(_, e)| e > threshold) {
        None => Some(0.0),
        Some(i) if i + 1 < after.len() => Some(after[i + 1].0 - t1),
        Some(_) => None,
    };
    let note = pushed.diverged.clone().or_else(|| free.diverged.clone());
    ComplianceRow {
        controller: pushed.spec.controller,
        pre_error,
        peak_deviation: peak,
        stiffness: if peak > 0.0 { opts.force / peak } else { f64::INFINITY },
        recovery,
        note,
    }
}

/// Runs the experiment on `arm` with the controllers' `model`; returns the rows and the
/// Markdown report.
pub fn compliance<const N: usize>(
    opts: &ComplianceOptions,
    model: &ControllerModel<N>,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
) -> Result<(Vec<ComplianceRow>, String), String> {
    let push = Push { force: opts.force, start: opts.start, duration: opts.duration };
    let mut specs = Vec::new();
    for &c in &opts.controllers {
        for p in [None, Some(push)] {
            specs.push(RunSpec {
                controller: c,
                task: 1,
                seed: opts.seed,
                model: model.model,
                payload_kg: 0.0,
                push: p,
                record: Record { trace: true, ..Record::default() },
                max_time: None,
            });
        }
    }
    let results: Vec<RunResult<N>> =
        run_all(&specs, cfg, arm, opts.jobs, false).into_iter().collect::<Result<_, _>>()?;
    let rows: Vec<ComplianceRow> = results
        .chunks(2)
        .filter_map(|p| match p {
            [free, pushed] => Some(measure(free, pushed, opts)),
            _ => None,
        })
        .collect();
    let mut s = String::new();
    let _ = writeln!(s, "# Compliance: push during the slow figure 8 (task 1)\n");
    let _ = writeln!(
        s,
        "Push {} N for {} s at pattern time {} s, horizontally towards the body; controller \
         model `{}`, seed {}. Peak deviation: largest displacement from the same run without \
         the push; stiffness = force / peak deviation; recovery: time after the push until \
         the tracking error stays within 2x its pre-push RMS ({} s observed).\n",
        opts.force, opts.duration, opts.start, model.label, opts.seed, opts.observe
    );
    let _ = writeln!(
        s,
        "| controller | pre-push RMS (mm) | peak deviation (mm) | stiffness (N/m) | recovery (s) |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|");
    for r in &rows {
        let rec = r.recovery.map_or("none".to_string(), |x| format!("{x:.3}"));
        let note = r.note.as_ref().map_or(String::new(), |n| format!(" ({n})"));
        let _ = writeln!(
            s,
            "| {}{note} | {:.2} | {:.2} | {:.0} | {rec} |",
            r.controller,
            r.pre_error * 1e3,
            r.peak_deviation * 1e3,
            r.stiffness
        );
    }
    Ok((rows, s))
}
