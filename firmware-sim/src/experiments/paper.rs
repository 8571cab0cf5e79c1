//! The benchmark grid of SPEC section 7: controllers x tasks x seeds on the built-in arm,
//! run in parallel, written as `runs.csv`, Markdown tables of the means and PNG plots.
//!
//! Determinism: each run depends only on its own spec and the configuration, and the runner
//! ([`crate::runner::pool`]) keeps the grid order, so the files are the same bit for bit
//! whatever the number of threads or their timing.
//!
//! `runs.csv` has the header `controller,task,seed,rms_position_m,rms_orientation` (numbers
//! 1-8 of SPEC sections 3 and 7; `rms_orientation` empty for tasks 1-6). A diverged run is
//! kept: its error is recorded as described in [`crate::runner::run`] and its note is listed
//! under the tables (`tables.md`) and in `runs_notes.csv`.
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use crate::experiments::identify::plant;
use crate::experiments::models::{ControllerModel, ModelChoice};
use crate::experiments::plot::{write_panels, Panel};
use crate::runner::pool::run_all;
use crate::runner::run::{Record, RunResult, RunSpec};
use crate::runner::tasks::task;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use taskspace_control::ControllerKind;

/// The exact header of `runs.csv`.
pub const RUNS_HEADER: &str = "controller,task,seed,rms_position_m,rms_orientation";

/// Tasks whose tracking is plotted.
pub const PLOT_TASKS: [u8; 3] = [1, 4, 6];

/// Options of `taskspace-sim paper`.
#[derive(Clone, Debug, PartialEq)]
pub struct PaperOptions {
    /// Controllers (1-8).
    pub controllers: Vec<u8>,
    /// Tasks (1-8).
    pub tasks: Vec<u8>,
    /// Noise seeds.
    pub seeds: Vec<u64>,
    /// The controllers' model (resolved once before the runs).
    pub model: ModelChoice,
    /// Worker threads.
    pub jobs: usize,
    /// Output directory.
    pub out: PathBuf,
    /// Sensor noise and quantisation off.
    pub noiseless: bool,
    /// Joint friction off.
    pub frictionless: bool,
    /// Write the PNG plots.
    pub plots: bool,
    /// Show a progress bar on stderr.
    pub progress: bool,
}

/// `runs.csv`.
pub fn runs_csv<const N: usize>(results: &[RunResult<N>]) -> String {
    let mut s = String::from(RUNS_HEADER);
    s.push('\n');
    for r in results {
        let o = r.rms_orientation.map(|x| format!("{x:.9}")).unwrap_or_default();
        let _ = writeln!(
            s,
            "{},{},{},{:.9},{o}",
            r.spec.controller, r.spec.task, r.spec.seed, r.rms_position
        );
    }
    s
}

/// `runs_notes.csv`: the diverged runs with their notes.
pub fn notes_csv<const N: usize>(results: &[RunResult<N>]) -> String {
    let mut s = String::from("controller,task,seed,note\n");
    for r in results {
        if let Some(n) = &r.diverged {
            let _ = writeln!(
                s,
                "{},{},{},\"{}\"",
                r.spec.controller,
                r.spec.task,
                r.spec.seed,
                n.replace('"', "'")
            );
        }
    }
    s
}

/// Mean of the runs of one (controller, task) cell, and how many of them diverged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    /// Mean RMS position error (m).
    pub position: f64,
    /// Mean RMS orientation error (tasks 7-8).
    pub orientation: Option<f64>,
    /// Runs in the cell.
    pub runs: usize,
    /// Diverged runs in the cell.
    pub diverged: usize,
}

/// The cell of controller `c`, task `t`.
pub fn cell<const N: usize>(results: &[RunResult<N>], c: u8, t: u8) -> Option<Cell> {
    let rs: Vec<&RunResult<N>> =
        results.iter().filter(|r| r.spec.controller == c && r.spec.task == t).collect();
    if rs.is_empty() {
        return None;
    }
    let n = rs.len() as f64;
    let position = rs.iter().map(|r| r.rms_position).sum::<f64>() / n;
    let orientation = rs.iter().map(|r| r.rms_orientation).sum::<Option<f64>>().map(|s| s / n);
    let diverged = rs.iter().filter(|r| r.diverged.is_some()).count();
    Some(Cell { position, orientation, runs: rs.len(), diverged })
}

/// Marks best (**bold**) and second best (_italic_) of `values` (smaller is better).
fn marked(values: &[Option<(f64, String)>]) -> Vec<String> {
    let mut order: Vec<(usize, f64)> =
        values.iter().enumerate().filter_map(|(i, v)| v.as_ref().map(|(x, _)| (i, *x))).collect();
    order.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    values
        .iter()
        .enumerate()
        .map(|(i, v)| match v {
            None => "-".to_string(),
            Some((_, text)) => match order.iter().position(|&(j, _)| j == i) {
                Some(0) => format!("**{text}**"),
                Some(1) => format!("_{text}_"),
                _ => text.clone(),
            },
        })
        .collect()
}

fn table<const N: usize>(
    out: &mut String,
    results: &[RunResult<N>],
    controllers: &[u8],
    task_list: &[u8],
    cfg: &SimConfig<N>,
    value: impl Fn(&Cell) -> Option<f64>,
) {
    let _ = write!(out, "| task |");
    for c in controllers {
        let _ = write!(out, " {c} |");
    }
    let _ = write!(out, "\n|---|");
    for _ in controllers {
        let _ = write!(out, "---:|");
    }
    out.push('\n');
    for &t in task_list {
        let name = task(t, cfg).map_or("", |x| x.name);
        let vals: Vec<Option<(f64, String)>> = controllers
            .iter()
            .map(|&c| {
                let cl = cell(results, c, t)?;
                let v = value(&cl)?;
                let dagger =
                    if cl.diverged > 0 { format!(" †{}", cl.diverged) } else { String::new() };
                Some((v, format!("{:.2}{dagger}", v * 1e3)))
            })
            .collect();
        let _ = write!(out, "| {t} {name} |");
        for v in marked(&vals) {
            let _ = write!(out, " {v} |");
        }
        out.push('\n');
    }
}

/// The tables' title: the built-in arm is "the emulated hydraulic arm"; another arm is named,
/// with its drive preset.
fn title<const N: usize>(arm: &Arm<N>, cfg: &SimConfig<N>) -> String {
    if plant::is_builtin(arm) {
        return "Task-space controllers on the emulated hydraulic arm".into();
    }
    let drives = if plant::hydraulic(arm, cfg) { "hydraulic" } else { "electric" };
    format!("Task-space controllers on the emulated arm `{}` ({drives} drives)", arm.desc.name)
}

/// The Markdown tables of the means on `arm`.
pub fn tables_md<const N: usize>(
    results: &[RunResult<N>],
    opts: &PaperOptions,
    model: &ControllerModel<N>,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
) -> String {
    let mut s = String::new();
    let seeds: Vec<String> = opts.seeds.iter().map(u64::to_string).collect();
    let _ = writeln!(s, "# {}\n", title(arm, cfg));
    let _ = writeln!(
        s,
        "Controller model `{}`; noise seeds {}; servo {} Hz, plant {} Hz{}. Each cell: mean \
         over the seeds. Best per task in **bold**, second best in _italic_; † n: n runs \
         diverged (see the notes).\n",
        model.label,
        seeds.join(", "),
        cfg.servo_rate_hz,
        cfg.servo_rate_hz * f64::from(cfg.substeps),
        match (opts.noiseless, opts.frictionless) {
            (false, false) => "",
            (true, false) => ", no sensor noise",
            (false, true) => ", no joint friction",
            (true, true) => ", no sensor noise, no joint friction",
        }
    );
    let _ = writeln!(s, "## RMS position error (mm)\n");
    table(&mut s, results, &opts.controllers, &opts.tasks, cfg, |c| Some(c.position));
    let orient: Vec<u8> = opts.tasks.iter().copied().filter(|&t| t >= 7).collect();
    if !orient.is_empty() {
        let _ = writeln!(s, "\n## RMS orientation error |e_o| (x 10^-3)\n");
        table(&mut s, results, &opts.controllers, &orient, cfg, |c| c.orientation);
    }
    let legend: Vec<String> =
        ControllerKind::ALL.iter().map(|k| format!("{} {}", k.number(), k.description())).collect();
    let _ = writeln!(s, "\nControllers: {}.", legend.join(", "));
    let notes: Vec<&RunResult<N>> = results.iter().filter(|r| r.diverged.is_some()).collect();
    if !notes.is_empty() {
        let _ = writeln!(s, "\n## Notes: diverged runs\n");
        for r in notes {
            let _ = writeln!(
                s,
                "- controller {}, task {}, seed {}: {}",
                r.spec.controller,
                r.spec.task,
                r.spec.seed,
                r.diverged.as_deref().unwrap_or("")
            );
        }
    }
    s
}

/// The specs of the grid, controller-major.
pub fn grid<const N: usize>(opts: &PaperOptions, model: &ControllerModel<N>) -> Vec<RunSpec<N>> {
    let mut specs = Vec::new();
    for &c in &opts.controllers {
        for &t in &opts.tasks {
            for (i, &seed) in opts.seeds.iter().enumerate() {
                let path = opts.plots && i == 0 && PLOT_TASKS.contains(&t);
                specs.push(RunSpec {
                    controller: c,
                    task: t,
                    seed,
                    model: model.model,
                    payload_kg: 0.0,
                    push: None,
                    record: Record { path, ..Record::default() },
                    max_time: None,
                });
            }
        }
    }
    specs
}

fn write(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// What `paper` produced.
#[derive(Clone, Debug, PartialEq)]
pub struct PaperOutput<const N: usize> {
    /// The tables (also in `tables.md`).
    pub tables: String,
    /// Files written.
    pub files: Vec<PathBuf>,
    /// All run results, in grid order.
    pub results: Vec<RunResult<N>>,
}

/// Runs the grid on `arm` with the controllers' `model` and writes `runs.csv`,
/// `runs_notes.csv`, `tables.md` and the plots.
pub fn paper<const N: usize>(
    opts: &PaperOptions,
    model: &ControllerModel<N>,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
) -> Result<PaperOutput<N>, String> {
    let specs = grid(opts, model);
    let results: Vec<RunResult<N>> = run_all(&specs, cfg, arm, opts.jobs, opts.progress)
        .into_iter()
        .collect::<Result<_, _>>()?;
    std::fs::create_dir_all(&opts.out)
        .map_err(|e| format!("cannot create {}: {e}", opts.out.display()))?;
    let mut files = Vec::new();
    let tables = tables_md(&results, opts, model, cfg, arm);
    for (name, text) in [
        ("runs.csv", runs_csv(&results)),
        ("runs_notes.csv", notes_csv(&results)),
        ("tables.md", tables.clone()),
    ] {
        let p = opts.out.join(name);
        write(&p, &text)?;
        files.push(p);
    }
    if opts.plots {
        for &t in PLOT_TASKS.iter().filter(|t| opts.tasks.contains(t)) {
            let panels: Vec<Panel> = results
                .iter()
                .filter(|r| r.spec.task == t && !r.path_actual.is_empty())
                .map(|r| Panel {
                    title: format!(
                        "controller {}{}",
                        r.spec.controller,
                        if r.diverged.is_some() { " (diverged)" } else { "" }
                    ),
                    desired: r.path_desired.clone(),
                    actual: r.path_actual.clone(),
                })
                .collect();
            if panels.is_empty() {
                continue;
            }
            let name = task(t, cfg).map_or("", |x| x.name);
            let p = opts.out.join(format!("tracking_task{t}.png"));
            write_panels(
                &p,
                &format!("Task {t}: {name}, desired (black) vs actual (red)"),
                &panels,
                4,
            )?;
            files.push(p);
        }
    }
    Ok(PaperOutput { tables, files, results })
}
