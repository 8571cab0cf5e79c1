//! The emulator from Python: one run (`simulate`), the benchmark grid (`paper`), the
//! benchmark tasks as reference generators (`Task`, `TaskPath`) and the rigid-body step of
//! the emulated plant on any model (`rollout`).
//!
//! `simulate` and `paper` call `taskspace_sim::runner::run::run` and `runner::pool::run_all` (the
//! code behind `cargo xtask sim` and `cargo xtask paper`) with the GIL released, so Python
//! threads run experiments in parallel; the same arguments give bit-identical results.
//! `model` takes the `--model` syntax of the command line; identified models are read from
//! `out/identified/` (default: the repository's `results/`), or identified there first.
use crate::desired::Desired;
use crate::dispatch;
use crate::errors::{value_error, vector};
use crate::model::Model;
use hamilton_quat::Quat;
use nalgebra::SVector;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rbd_dynamics::{kinematics, Data};
use std::path::PathBuf;
use taskspace_sim::cli::{default_out, parse_model};
use taskspace_sim::emulator::actuator::ActuatorParams;
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::{SimConfig, BUILTIN_N};
use taskspace_sim::emulator::plant::{FrictionParams, Plant};
use taskspace_sim::experiments::models::{resolve, ControllerModel};
use taskspace_sim::experiments::paper::{grid, runs_csv, tables_md, PaperOptions};
use taskspace_sim::runner::pool::run_all;
use taskspace_sim::runner::run::{run, Record, RunResult, RunSpec, TickRow};
use taskspace_sim::runner::tasks::{task, Gains, Task as RsTask};
use taskspace_sim::runner::trajectory::Plane;

fn resolved(
    model: &str,
    arm: &Arm<BUILTIN_N>,
    out: &Option<PathBuf>,
) -> Result<ControllerModel<BUILTIN_N>, String> {
    let out = out.clone().unwrap_or_else(default_out);
    Ok(resolve(&parse_model(model)?, arm, &out)?.0)
}

fn robot_check(robot: &str) -> PyResult<()> {
    match robot {
        "sarcos" => Ok(()),
        other => Err(value_error(format!("robot `{other}`: the emulator has `sarcos`"))),
    }
}

/// Controller number from an int or a `Controller` (its `kind`).
fn controller_number(c: &Bound<'_, PyAny>) -> PyResult<u8> {
    match c.extract::<u8>() {
        Ok(n) => Ok(n),
        Err(_) => c.getattr("kind")?.extract(),
    }
}

fn rows<const K: usize>(
    py: Python<'_>,
    log: &[TickRow<BUILTIN_N>],
    f: impl Fn(&TickRow<BUILTIN_N>) -> [f64; K],
) -> Py<PyAny> {
    let a = Array2::from_shape_fn((log.len(), K), |(i, j)| f(&log[i])[j]);
    a.into_pyarray(py).into_any().unbind()
}

fn result_dict<'py>(py: Python<'py>, r: &RunResult<BUILTIN_N>) -> PyResult<Bound<'py, PyDict>> {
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

/// One run of the emulator: controller (1-8 or a `Controller`) on task 1-8 with noise `seed`;
/// a dict with the per-tick log as arrays (`t`, `p_d`, `p`, `e_p`, `e_o`, `q`, `q_meas`,
/// `qd_est`, `tau_cmd`, `tau_act`, `tau_meas`, `state`, `status`) and the run's
/// `rms_position` (m), `rms_orientation`, `peak_position`, `diverged`.
#[pyfunction]
#[pyo3(signature = (controller, task, seed=1, robot="sarcos", model="identified", out=None,
                    payload=0.0, noiseless=false, frictionless=false, max_time=None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    controller: &Bound<'py, PyAny>,
    task: u8,
    seed: u64,
    robot: &str,
    model: &str,
    out: Option<PathBuf>,
    payload: f64,
    noiseless: bool,
    frictionless: bool,
    max_time: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    robot_check(robot)?;
    if !(payload.is_finite() && payload >= 0.0) {
        return Err(value_error(format!("payload {payload} kg: expected a finite mass >= 0")));
    }
    if let Some(m) = max_time.filter(|m| !(m.is_finite() && *m >= 0.0)) {
        return Err(value_error(format!("max_time {m} s: expected a finite time >= 0")));
    }
    let controller = controller_number(controller)?;
    let r = py
        .detach(|| {
            let cfg = SimConfig::builtin().ideal(noiseless, frictionless);
            let arm = Arm::builtin(&cfg)?;
            let spec = RunSpec {
                controller,
                task,
                seed,
                model: resolved(model, &arm, &out)?.model,
                payload_kg: payload,
                push: None,
                record: Record { log: true, ..Record::default() },
                max_time,
            };
            run(&spec, &cfg, &arm)
        })
        .map_err(value_error)?;
    let d = result_dict(py, &r)?;
    let log = &r.log;
    let col = |f: fn(&TickRow<BUILTIN_N>) -> f64| -> Vec<f64> { log.iter().map(f).collect() };
    d.set_item("t", col(|x| x.t).into_pyarray(py))?;
    d.set_item("e_p", col(|x| x.e_p).into_pyarray(py))?;
    d.set_item("e_o", col(|x| x.e_o).into_pyarray(py))?;
    d.set_item("p_d", rows(py, log, |x| x.p_d))?;
    d.set_item("p", rows(py, log, |x| x.p))?;
    d.set_item("q", rows(py, log, |x| x.q))?;
    d.set_item("q_meas", rows(py, log, |x| x.q_meas))?;
    d.set_item("qd_est", rows(py, log, |x| x.qd_est))?;
    d.set_item("tau_cmd", rows(py, log, |x| x.tau_cmd))?;
    d.set_item("tau_act", rows(py, log, |x| x.tau_act))?;
    d.set_item("tau_meas", rows(py, log, |x| x.tau_meas))?;
    d.set_item("state", log.iter().map(|x| x.state).collect::<Vec<u8>>().into_pyarray(py))?;
    d.set_item("status", log.iter().map(|x| x.status).collect::<Vec<u16>>().into_pyarray(py))?;
    Ok(d)
}

/// The benchmark grid of `cargo xtask paper` (default: all controllers and tasks, seeds
/// 1-3) on `jobs` threads, without writing files: a dict with `tables` (the Markdown of
/// `results/tables.md`), `runs_csv` (that of `results/runs.csv`) and `runs` (one dict per
/// run).
#[pyfunction]
#[pyo3(signature = (controllers=None, tasks=None, seeds=None, model="identified", out=None,
                    jobs=2, noiseless=false, frictionless=false))]
#[allow(clippy::too_many_arguments)]
pub fn paper<'py>(
    py: Python<'py>,
    controllers: Option<Vec<u8>>,
    tasks: Option<Vec<u8>>,
    seeds: Option<Vec<u64>>,
    model: &str,
    out: Option<PathBuf>,
    jobs: usize,
    noiseless: bool,
    frictionless: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (tables, csv, results) = py
        .detach(|| -> Result<_, String> {
            let cfg = SimConfig::builtin().ideal(noiseless, frictionless);
            let arm = Arm::builtin(&cfg)?;
            let choice = parse_model(model)?;
            let resolved_model = resolved(model, &arm, &out)?;
            let opts = PaperOptions {
                controllers: controllers.unwrap_or_else(|| (1..=8).collect()),
                tasks: tasks.unwrap_or_else(|| (1..=8).collect()),
                seeds: seeds.unwrap_or_else(|| vec![1, 2, 3]),
                model: choice,
                jobs,
                out: out.clone().unwrap_or_else(default_out),
                noiseless,
                frictionless,
                plots: false,
                progress: false,
            };
            if let Some(c) = opts.controllers.iter().find(|c| !(1..=8).contains(*c)) {
                return Err(format!("no controller {c}"));
            }
            let results: Vec<RunResult<BUILTIN_N>> =
                run_all(&grid(&opts, &resolved_model), &cfg, &arm, jobs, false)
                    .into_iter()
                    .collect::<Result<_, _>>()?;
            Ok((tables_md(&results, &opts, &resolved_model, &cfg), runs_csv(&results), results))
        })
        .map_err(value_error)?;
    let d = PyDict::new(py);
    d.set_item("tables", tables)?;
    d.set_item("runs_csv", csv)?;
    let runs: PyResult<Vec<_>> = results.iter().map(|r| result_dict(py, r)).collect();
    d.set_item("runs", runs?)?;
    Ok(d)
}

/// Benchmark task 1-8 (SPEC sec. 7) with the emulator's sizes.
#[pyclass(module = "taskspace._native", frozen)]
pub struct Task {
    task: RsTask,
    settle_time: f64,
}

#[pymethods]
impl Task {
    #[new]
    fn new(number: u8) -> PyResult<Self> {
        let cfg = SimConfig::builtin();
        let t = task(number, &cfg).ok_or_else(|| value_error(format!("no task {number} (1-8)")))?;
        Ok(Self { task: t, settle_time: cfg.settle_time })
    }
    /// Task number.
    #[getter]
    fn number(&self) -> u8 {
        self.task.number
    }
    /// Description.
    #[getter]
    fn name(&self) -> &'static str {
        self.task.name
    }
    /// Whether the orientation is controlled too (task dimension 6, else 3).
    #[getter]
    fn m(&self) -> usize {
        if self.task.orientation {
            6
        } else {
            3
        }
    }
    /// Gain setting, `high` or `low`.
    #[getter]
    fn gains(&self) -> &'static str {
        match self.task.gains {
            Gains::High => "high",
            Gains::Low => "low",
        }
    }
    /// Pattern duration (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.task.pattern.duration()
    }
    /// Pattern time window over which the RMS errors count (s).
    #[getter]
    fn window(&self) -> (f64, f64) {
        self.task.pattern.window()
    }
    /// Time the emulator holds the start point before the pattern (s).
    #[getter]
    fn settle_time(&self) -> f64 {
        self.settle_time
    }
    /// The pattern placed for `model` at the start posture `q0`, as in the emulator: in the
    /// vertical plane through the end effector, facing away from the first joint's origin;
    /// orientation held at that of `q0`.
    fn path(&self, model: &Model, q0: &Bound<'_, PyAny>) -> PyResult<TaskPath> {
        let (p0, R0, base) = dispatch!(&model.arm, a => {
            let q = vector(q0, "q0")?;
            let mut d = Data::new();
            kinematics::forward_kinematics(&a.m64, &mut d, &q);
            (d.oX_ee.trans, d.oX_ee.rot, d.oX_i[0].trans)
        });
        let up = -dispatch!(&model.arm, a => a.m64.gravity);
        Ok(TaskPath {
            task: self.task,
            plane: Plane::facing(p0, p0 - base, up),
            quat: Quat::from_rotation_matrix(&R0),
        })
    }
}

/// A task's reference in the world (`Task.path`).
#[pyclass(module = "taskspace._native", frozen)]
pub struct TaskPath {
    task: RsTask,
    plane: Plane,
    quat: Quat<f64>,
}

#[pymethods]
impl TaskPath {
    /// The desired state at pattern time `tp` (s; at rest at the start point for `tp <= 0`).
    fn desired(&self, tp: f64) -> Desired {
        let r = self.plane.to_world(&self.task.pattern.at(tp));
        let mut d = taskspace_control::Desired::hold(r.p, self.quat);
        d.p_dot = r.v;
        d.p_ddot = r.a;
        Desired { inner: d }
    }
    /// The pattern centre (m), `(3,)`.
    #[getter]
    fn center<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.plane.center.as_slice().to_pyarray(py)
    }
}

/// The emulated plant's rigid-body step on `model`, actuators and friction off: from
/// `(q0, qd0)`, semi-implicit Euler with step `dt` under the joint torques `tau` `(K, N)`.
/// Returns `(q, qd)`, each `(K + 1, N)`, the initial state first.
#[pyfunction]
#[allow(clippy::type_complexity)]
pub fn rollout<'py>(
    py: Python<'py>,
    model: &Model,
    q0: &Bound<'py, PyAny>,
    qd0: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    dt: f64,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>)> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(value_error(format!("dt = {dt}: expected a positive step")));
    }
    let tau = tau
        .extract::<numpy::PyReadonlyArray2<f64>>()
        .map_err(|_| value_error("tau: expected a 2-D float64 array (K, N)"))?;
    let tau = tau.as_array();
    dispatch!(&model.arm, a => rollout_n(py, a, q0, qd0, &tau, dt))
}

#[allow(clippy::type_complexity)]
fn rollout_n<'py, const N: usize>(
    py: Python<'py>,
    a: &crate::arm::Arm<N>,
    q0: &Bound<'py, PyAny>,
    qd0: &Bound<'py, PyAny>,
    tau: &numpy::ndarray::ArrayView2<'_, f64>,
    dt: f64,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>)> {
    let (q0, qd0) = (vector::<f64, N>(q0, "q0")?, vector::<f64, N>(qd0, "qd0")?);
    if tau.ncols() != N {
        return Err(value_error(format!("tau: expected shape (K, {N}), got {:?}", tau.shape())));
    }
    let taus: Vec<SVector<f64, N>> =
        tau.rows().into_iter().map(|r| SVector::from_fn(|i, _| r[i])).collect();
    if taus.iter().any(|t| t.iter().any(|x| !x.is_finite())) {
        return Err(value_error("tau: non-finite entry"));
    }
    let model = a.m64;
    let (qs, qds) = py.detach(|| {
        // The actuators are bypassed (`step_applied`); their parameters are never used.
        let act = ActuatorParams { bandwidth_hz: 1.0, damping: 0.5, tau_max: 0.0, rate_max: 0.0 };
        let mut plant = Plant::new(model, [FrictionParams::none(); N], [act; N], dt, q0);
        plant.qd = qd0;
        let (mut qs, mut qds) = (vec![plant.q], vec![plant.qd]);
        for t in &taus {
            plant.step_applied(t);
            qs.push(plant.q);
            qds.push(plant.qd);
        }
        (qs, qds)
    });
    let table = |x: &[SVector<f64, N>]| Array2::from_shape_fn((x.len(), N), |(i, j)| x[i][j]);
    Ok((table(&qs).into_pyarray(py), table(&qds).into_pyarray(py)))
}
