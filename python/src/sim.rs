//! The emulator's pieces from Python: the benchmark tasks as reference generators (`Task`,
//! `TaskPath`) and the rigid-body step of the emulated plant on any model (`rollout`).
use crate::desired::Desired;
use crate::dispatch;
use crate::errors::{value_error, vector};
use crate::model::Model;
use hamilton_quat::Quat;
use nalgebra::SVector;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, ToPyArray};
use pyo3::prelude::*;
use rbd_dynamics::{kinematics, Data};
use taskspace_sim::emulator::actuator::ActuatorParams;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::emulator::plant::{FrictionParams, Plant};
use taskspace_sim::runner::tasks::{task, Gains, Task as RsTask};
use taskspace_sim::runner::trajectory::Plane;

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
        let up = -dispatch!(&model.arm, a => a.m64.gravity());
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
