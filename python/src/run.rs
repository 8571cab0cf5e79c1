//! The emulator's experiments from Python: one run (`simulate`) and the benchmark grid
//! (`paper`), on the built-in arm or on an arm of one's own.
//!
//! Both call `taskspace_sim::runner::run::run` and `runner::pool::run_all` (the code behind
//! `cargo xtask sim` and `cargo xtask paper`) with the GIL released, so Python threads run
//! experiments in parallel; the same arguments give bit-identical results. `robot` is
//! `"sarcos"` (the built-in arm) or the path of a URDF or JSON model with 6 or 7 joints,
//! made ready exactly as `--robot PATH --ee FRAME [--actuators ..] [--start ..]` does
//! (`taskspace_sim::arm::ready`). `model` takes the `--model` syntax of the command line; its
//! default is `identified` on the built-in arm (read from `out/identified/`, default the
//! repository's `results/`, or identified there first) and `true` on an arm of one's own.
use crate::errors::{value_error, LoadError};
use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use taskspace_sim::arm::file::load_robot;
use taskspace_sim::arm::ready::ready;
use taskspace_sim::arm::setup::Drives;
use taskspace_sim::cli::{default_out, parse_model};
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::experiments::models::{resolve, resolve_own, ControllerModel};
use taskspace_sim::experiments::paper::{grid, runs_csv, tables_md, PaperOptions};
use taskspace_sim::runner::pool::run_all;
use taskspace_sim::runner::run::{run, Record, RunResult, RunSpec, TickRow};

/// Where a call runs: the arm, its configuration and the controllers' model.
struct Setup<const N: usize> {
    cfg: SimConfig<N>,
    arm: Arm<N>,
    model: ControllerModel<N>,
}

/// The arm-of-one's-own arguments, as the command line's `--robot` flags.
pub struct RobotArgs {
    robot: String,
    ee: Option<String>,
    actuators: String,
    start: Option<String>,
    noiseless: bool,
    frictionless: bool,
}

/// What a call does once its arm is set up, for any DOF the arms take (6 or 7).
trait OnArm {
    type Out: Send;
    fn on<const N: usize>(self, s: &Setup<N>) -> Result<Self::Out, String>;
}

/// The `--model` text of a call: `model`, else the default of the module docs.
fn model_text<'a>(args: &RobotArgs, model: &'a Option<String>) -> &'a str {
    match model {
        Some(m) => m,
        None if args.robot == "sarcos" => "identified",
        None => "true",
    }
}

/// Sets up the arm of `args` for `tasks` and the model `model`, then runs `f` on it; loader
/// refusals become `LoadError`.
fn with_arm<F: OnArm>(
    args: &RobotArgs,
    model: &str,
    out: &Option<PathBuf>,
    tasks: &[u8],
    f: F,
) -> PyResult<F::Out> {
    if args.robot == "sarcos" {
        if args.ee.is_some() || args.start.is_some() {
            return Err(value_error("ee and start are for a robot file, not the built-in arm"));
        }
        let cfg = SimConfig::builtin().ideal(args.noiseless, args.frictionless);
        let arm = Arm::builtin(&cfg).map_err(value_error)?;
        let out = out.clone().unwrap_or_else(default_out);
        let choice = parse_model(model).map_err(value_error)?;
        let model = resolve(&choice, &arm, &out).map_err(value_error)?.0;
        return f.on(&Setup { cfg, arm, model }).map_err(value_error);
    }
    let path = PathBuf::from(&args.robot);
    let desc = load_robot(&path, args.ee.as_deref()).map_err(LoadError::new_err)?;
    let drives = Drives::parse(&args.actuators).map_err(value_error)?;
    let choice = parse_model(model).map_err(value_error)?;
    macro_rules! own {
        ($n:literal) => {{
            let robot = desc.to_fixed::<$n>().map_err(|e| LoadError::new_err(e.to_string()))?;
            let (start, (nl, fl)) = (args.start.as_deref(), (args.noiseless, args.frictionless));
            let r = ready(robot, start, drives, tasks, nl, fl).map_err(value_error)?;
            let model = resolve_own(&choice, &r.arm).map_err(value_error)?;
            f.on(&Setup { cfg: r.cfg, arm: r.arm, model }).map_err(value_error)
        }};
    }
    match desc.joints.len() {
        6 => own!(6),
        7 => own!(7),
        n => Err(LoadError::new_err(format!("{n} joints: robot needs 6 or 7"))),
    }
}

/// Controller number from an int or a `Controller` (its `kind`).
fn controller_number(c: &Bound<'_, PyAny>) -> PyResult<u8> {
    match c.extract::<u8>() {
        Ok(n) => Ok(n),
        Err(_) => c.getattr("kind")?.extract(),
    }
}

/// The robot file's path as text (`str` or `os.PathLike`).
fn robot_text(robot: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = robot.extract::<String>() {
        return Ok(s);
    }
    let p: PathBuf = robot
        .extract()
        .map_err(|_| value_error("robot: expected \"sarcos\" or the path of a URDF/JSON file"))?;
    Ok(p.display().to_string())
}

fn rows<const N: usize, const K: usize>(
    log: &[TickRow<N>],
    f: impl Fn(&TickRow<N>) -> [f64; K],
) -> Array2<f64> {
    Array2::from_shape_fn((log.len(), K), |(i, j)| f(&log[i])[j])
}

fn result_dict<'py, const N: usize>(
    py: Python<'py>,
    r: &RunResult<N>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("controller", r.spec.controller)?;
    d.set_item("task", r.spec.task)?;
    d.set_item("seed", r.spec.seed)?;
    d.set_item("rms_position", r.rms_position)?;
    d.set_item("rms_orientation", r.rms_orientation)?;
    d.set_item("peak_position", r.peak_position)?;
    d.set_item("diverged", r.diverged.clone())?;
    Ok(d)
}

/// A run's scalars and per-tick log, converted to Python objects under the GIL.
type Converted = Box<dyn for<'py> FnOnce(Python<'py>) -> PyResult<Bound<'py, PyDict>> + Send>;

struct Simulate {
    controller: u8,
    task: u8,
    seed: u64,
    payload: f64,
    max_time: Option<f64>,
}

impl OnArm for Simulate {
    type Out = Converted;
    fn on<const N: usize>(self, s: &Setup<N>) -> Result<Converted, String> {
        let spec = RunSpec {
            controller: self.controller,
            task: self.task,
            seed: self.seed,
            model: s.model.model,
            payload_kg: self.payload,
            push: None,
            record: Record { log: true, ..Record::default() },
            max_time: self.max_time,
        };
        let r = run(&spec, &s.cfg, &s.arm)?;
        Ok(Box::new(move |py| {
            let d = result_dict(py, &r)?;
            let log = &r.log;
            let col = |f: fn(&TickRow<N>) -> f64| -> Vec<f64> { log.iter().map(f).collect() };
            d.set_item("t", col(|x| x.t).into_pyarray(py))?;
            d.set_item("e_p", col(|x| x.e_p).into_pyarray(py))?;
            d.set_item("e_o", col(|x| x.e_o).into_pyarray(py))?;
            d.set_item("p_d", rows(log, |x| x.p_d).into_pyarray(py))?;
            d.set_item("p", rows(log, |x| x.p).into_pyarray(py))?;
            d.set_item("q", rows(log, |x| x.q).into_pyarray(py))?;
            d.set_item("q_meas", rows(log, |x| x.q_meas).into_pyarray(py))?;
            d.set_item("qd_est", rows(log, |x| x.qd_est).into_pyarray(py))?;
            d.set_item("tau_cmd", rows(log, |x| x.tau_cmd).into_pyarray(py))?;
            d.set_item("tau_act", rows(log, |x| x.tau_act).into_pyarray(py))?;
            d.set_item("tau_meas", rows(log, |x| x.tau_meas).into_pyarray(py))?;
            let state: Vec<u8> = log.iter().map(|x| x.state).collect();
            d.set_item("state", state.into_pyarray(py))?;
            let status: Vec<u16> = log.iter().map(|x| x.status).collect();
            d.set_item("status", status.into_pyarray(py))?;
            Ok(d)
        }))
    }
}

/// One run of the emulator: controller (1-8 or a `Controller`) on task 1-8 with noise `seed`
/// on `robot` (module docs); a dict with the per-tick log as arrays (`t`, `p_d`, `p`, `e_p`,
/// `e_o`, `q`, `q_meas`, `qd_est`, `tau_cmd`, `tau_act`, `tau_meas`, `state`, `status`) and
/// the run's `rms_position` (m), `rms_orientation`, `peak_position`, `diverged`.
#[pyfunction]
#[pyo3(signature = (controller, task, seed=1, robot=None, ee=None, actuators="electric",
                    start=None, model=None, out=None, payload=0.0, noiseless=false,
                    frictionless=false, max_time=None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    controller: &Bound<'py, PyAny>,
    task: u8,
    seed: u64,
    robot: Option<&Bound<'py, PyAny>>,
    ee: Option<String>,
    actuators: &str,
    start: Option<String>,
    model: Option<String>,
    out: Option<PathBuf>,
    payload: f64,
    noiseless: bool,
    frictionless: bool,
    max_time: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    if !(payload.is_finite() && payload >= 0.0) {
        return Err(value_error(format!("payload {payload} kg: expected a finite mass >= 0")));
    }
    if let Some(m) = max_time.filter(|m| !(m.is_finite() && *m >= 0.0)) {
        return Err(value_error(format!("max_time {m} s: expected a finite time >= 0")));
    }
    let robot = robot.map(robot_text).transpose()?.unwrap_or_else(|| "sarcos".into());
    let args = RobotArgs { robot, ee, actuators: actuators.into(), start, noiseless, frictionless };
    let run =
        Simulate { controller: controller_number(controller)?, task, seed, payload, max_time };
    let model = model_text(&args, &model);
    let convert = py.detach(|| with_arm(&args, model, &out, &[task], run))?;
    convert(py)
}

struct Paper {
    opts: PaperOptions,
}

impl OnArm for Paper {
    type Out = Converted;
    fn on<const N: usize>(self, s: &Setup<N>) -> Result<Converted, String> {
        let opts = self.opts;
        let results: Vec<RunResult<N>> =
            run_all(&grid(&opts, &s.model), &s.cfg, &s.arm, opts.jobs, false)
                .into_iter()
                .collect::<Result<_, _>>()?;
        let (tables, csv) =
            (tables_md(&results, &opts, &s.model, &s.cfg, &s.arm), runs_csv(&results));
        Ok(Box::new(move |py| {
            let d = PyDict::new(py);
            d.set_item("tables", tables)?;
            d.set_item("runs_csv", csv)?;
            let runs: PyResult<Vec<_>> = results.iter().map(|r| result_dict(py, r)).collect();
            d.set_item("runs", runs?)?;
            Ok(d)
        }))
    }
}

/// The benchmark grid of `cargo xtask paper` (default: all controllers and tasks, seeds
/// 1-3) on `robot` (module docs) on `jobs` threads, without writing files: a dict with
/// `tables` (the Markdown of `results/tables.md`), `runs_csv` (that of `results/runs.csv`)
/// and `runs` (one dict per run).
#[pyfunction]
#[pyo3(signature = (controllers=None, tasks=None, seeds=None, robot=None, ee=None,
                    actuators="electric", start=None, model=None, out=None, jobs=2,
                    noiseless=false, frictionless=false))]
#[allow(clippy::too_many_arguments)]
pub fn paper<'py>(
    py: Python<'py>,
    controllers: Option<Vec<u8>>,
    tasks: Option<Vec<u8>>,
    seeds: Option<Vec<u64>>,
    robot: Option<&Bound<'py, PyAny>>,
    ee: Option<String>,
    actuators: &str,
    start: Option<String>,
    model: Option<String>,
    out: Option<PathBuf>,
    jobs: usize,
    noiseless: bool,
    frictionless: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let robot = robot.map(robot_text).transpose()?.unwrap_or_else(|| "sarcos".into());
    let args = RobotArgs { robot, ee, actuators: actuators.into(), start, noiseless, frictionless };
    let model = model_text(&args, &model);
    let opts = PaperOptions {
        controllers: controllers.unwrap_or_else(|| (1..=8).collect()),
        tasks: tasks.unwrap_or_else(|| (1..=8).collect()),
        seeds: seeds.unwrap_or_else(|| vec![1, 2, 3]),
        model: parse_model(model).map_err(value_error)?,
        jobs,
        out: out.clone().unwrap_or_else(default_out),
        noiseless,
        frictionless,
        plots: false,
        progress: false,
    };
    if let Some(c) = opts.controllers.iter().find(|c| !(1..=8).contains(*c)) {
        return Err(value_error(format!("no controller {c}")));
    }
    let tasks = opts.tasks.clone();
    let convert = py.detach(|| with_arm(&args, model, &out, &tasks, Paper { opts }))?;
    convert(py)
}
