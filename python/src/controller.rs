//! `taskspace.Controller`: one of the eight task-space controllers of `taskspace-control`
//! (`TaskController<T, N, M>`) for `N = 1..=7` joints and a task of `m = 3` (position) or
//! `m = 6` (position and orientation) rows, in `float64` or, as on the firmware, `float32`.
//!
//! `tick(model, q, qd, desired, dt)` runs one servo period on the model's workspace of the
//! controller's precision and returns the torques `(N,)` in that precision and the status
//! bits (`taskspace.Status`); a `float32` controller rounds its inputs to `f32` once. The
//! controller
//! engages itself at the state of its first tick (as `engage(q, qd)` would); non-finite
//! inputs are not an exception but the controller's own fault path: the safe torque with
//! `INPUT_FAULT`, exactly as on the firmware.
use crate::arm::AnyArm;
use crate::config::{from_py, to_dict};
use crate::desired::Desired;
use crate::dispatch;
use crate::errors::{value_error, vector, vector_any, ConfigError};
use crate::model::Model;
use numpy::{Element, PyArray1, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rbd_dynamics::{Data, Model as RsModel, Real};
use taskspace_control::{
    margins, Config, ControllerKind, LoopTiming, MarginError, Status, TaskController, TickInput,
};

/// A precision the controllers run in, with the model and workspace of that precision.
pub trait Precision: Real + Element {
    /// The arm's model and workspace in this precision.
    fn parts<const N: usize>(a: &mut crate::arm::Arm<N>)
        -> (&RsModel<Self, N>, &mut Data<Self, N>);
}

impl Precision for f64 {
    fn parts<const N: usize>(a: &mut crate::arm::Arm<N>) -> (&RsModel<f64, N>, &mut Data<f64, N>) {
        (&a.m64, &mut a.d64)
    }
}

impl Precision for f32 {
    fn parts<const N: usize>(a: &mut crate::arm::Arm<N>) -> (&RsModel<f32, N>, &mut Data<f32, N>) {
        (&a.m32, &mut a.d32)
    }
}

/// A controller with its flag "engage at the next tick".
pub struct Ctl<T: Real, const N: usize, const M: usize> {
    law: TaskController<T, N, M>,
    engage_next: bool,
}

macro_rules! any_controller {
    ($($v:ident => ($n:literal, $m:literal, $arm:ident)),* $(,)?) => {
        /// A controller of any supported `(N, M)` in precision `T`.
        pub enum AnyController<T: Real> { $($v(Box<Ctl<T, $n, $m>>)),* }

        impl<T: Precision> AnyController<T> {
            fn new(kind: ControllerKind, m: usize, config: &Bound<'_, PyAny>, n: usize) -> PyResult<Self> {
                match (n, m) {
                    $(($n, $m) => Ok(AnyController::$v(Box::new(Ctl {
                        law: TaskController::new(kind, from_py::<T, $n>(config)?)
                            .map_err(|_| ConfigError::new_err("configuration refused"))?,
                        engage_next: true,
                    })))),*,
                    _ => Err(value_error(format!("no controller for N = {n} joints and m = {m} (m is 3 or 6, N 1 to 7)"))),
                }
            }

            fn tick<'py>(
                &mut self,
                py: Python<'py>,
                arm: &mut AnyArm,
                q: &Bound<'py, PyAny>,
                qd: &Bound<'py, PyAny>,
                desired: &Desired,
                dt: f64,
            ) -> PyResult<(Bound<'py, PyArray1<T>>, u16)> {
                match (self, arm) {
                    $((AnyController::$v(c), AnyArm::$arm(a)) => {
                        let (model, data) = T::parts(a);
                        tick(py, c, model, data, q, qd, desired, dt)
                    }),*,
                    (c, a) => Err(value_error(format!(
                        "the controller has {} joints, the model {}", c.dof(), a.dof()
                    ))),
                }
            }

            fn dof(&self) -> usize {
                match self { $(AnyController::$v(_) => $n),* }
            }

            fn m(&self) -> usize {
                match self { $(AnyController::$v(_) => $m),* }
            }

            fn kind(&self) -> ControllerKind {
                match self { $(AnyController::$v(c) => c.law.kind()),* }
            }

            fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                match self { $(AnyController::$v(c) => to_dict(py, c.law.config())),* }
            }

            fn engage(&mut self, q: &Bound<'_, PyAny>, qd: &Bound<'_, PyAny>) -> PyResult<()> {
                match self {
                    $(AnyController::$v(c) => {
                        c.law.engage(&vector(q, "q")?, &vector(qd, "qd")?);
                        c.engage_next = false;
                    }),*
                }
                Ok(())
            }

            fn disengage(&mut self) {
                match self { $(AnyController::$v(c) => { c.law.disengage(); c.engage_next = false; }),* }
            }
        }
    };
}

any_controller! {
    N1M3 => (1, 3, N1), N1M6 => (1, 6, N1), N2M3 => (2, 3, N2), N2M6 => (2, 6, N2),
    N3M3 => (3, 3, N3), N3M6 => (3, 6, N3), N4M3 => (4, 3, N4), N4M6 => (4, 6, N4),
    N5M3 => (5, 3, N5), N5M6 => (5, 6, N5), N6M3 => (6, 3, N6), N6M6 => (6, 6, N6),
    N7M3 => (7, 3, N7), N7M6 => (7, 6, N7),
}

#[allow(clippy::too_many_arguments)]
fn tick<'py, T: Precision, const N: usize, const M: usize>(
    py: Python<'py>,
    c: &mut Ctl<T, N, M>,
    model: &RsModel<T, N>,
    data: &mut Data<T, N>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    desired: &Desired,
    dt: f64,
) -> PyResult<(Bound<'py, PyArray1<T>>, u16)> {
    let input =
        TickInput { q: vector_any(q, "q")?, qd: vector_any(qd, "qd")?, reference: desired.cast() };
    if c.engage_next {
        c.law.engage(&input.q, &input.qd);
        c.engage_next = false;
    }
    let out = c.law.tick(model, data, &input, T::c(dt));
    Ok((out.tau.as_slice().to_pyarray(py), out.status.bits()))
}

/// A controller in either precision.
enum Either {
    F64(AnyController<f64>),
    F32(AnyController<f32>),
}

/// `$body` with `$c` bound to the controller of either precision.
macro_rules! either {
    ($e:expr, $c:ident => $body:expr) => {
        match $e {
            Either::F64($c) => $body,
            Either::F32($c) => $body,
        }
    };
}

/// One task-space controller.
#[pyclass(module = "taskspace._native")]
pub struct Controller {
    inner: Either,
}

#[pymethods]
impl Controller {
    /// Controller `kind` (1-8, SPEC sec. 3) for a task of `m` rows (3 or 6) with the
    /// configuration `config` (a `taskspace.Config`, whose vectors give `N`), in `dtype`
    /// `"float64"` or `"float32"` (the firmware's precision).
    #[new]
    #[pyo3(signature = (kind, m, config, dtype="float64"))]
    fn new(kind: u8, m: usize, config: &Bound<'_, PyAny>, dtype: &str) -> PyResult<Self> {
        let kind = ControllerKind::from_number(kind)
            .ok_or_else(|| value_error(format!("controller kind {kind}: expected 1 to 8")))?;
        let n: usize = config.getattr("null")?.getattr("q_rest")?.len()?;
        let inner = match dtype {
            "float64" => Either::F64(AnyController::new(kind, m, config, n)?),
            "float32" => Either::F32(AnyController::new(kind, m, config, n)?),
            other => {
                return Err(value_error(format!(
                    "dtype `{other}`: expected `float64` or `float32`"
                )))
            }
        };
        Ok(Self { inner })
    }

    /// One servo period: `(tau (N,), status bits)`; `dt` is the period (s).
    #[pyo3(signature = (model, q, qd, desired, dt=0.002))]
    fn tick<'py>(
        &mut self,
        py: Python<'py>,
        model: &mut Model,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        desired: PyRef<'py, Desired>,
        dt: f64,
    ) -> PyResult<(Bound<'py, PyAny>, u16)> {
        either!(&mut self.inner, c => c
            .tick(py, &mut model.arm, q, qd, &desired, dt)
            .map(|(tau, status)| (tau.into_any(), status)))
    }

    /// Engages at the measured state (`q_r = q`, no derivative history).
    fn engage(&mut self, q: &Bound<'_, PyAny>, qd: &Bound<'_, PyAny>) -> PyResult<()> {
        either!(&mut self.inner, c => c.engage(q, qd))
    }

    /// Stops the law: ticks return the safe torque with `NOT_ENGAGED` until `engage`.
    fn disengage(&mut self) {
        either!(&mut self.inner, c => c.disengage())
    }

    /// Controller number 1-8.
    #[getter]
    fn kind(&self) -> u8 {
        either!(&self.inner, c => c.kind().number())
    }
    /// Controller name.
    #[getter]
    fn name(&self) -> &'static str {
        either!(&self.inner, c => c.kind().name())
    }
    /// Task rows (3 or 6).
    #[getter]
    fn m(&self) -> usize {
        either!(&self.inner, c => c.m())
    }
    /// Joints.
    #[getter]
    fn dof(&self) -> usize {
        either!(&self.inner, c => c.dof())
    }
    /// `"float64"` or `"float32"`.
    #[getter]
    fn dtype(&self) -> &'static str {
        match self.inner {
            Either::F64(_) => "float64",
            Either::F32(_) => "float32",
        }
    }
    /// The configuration as nested dicts (`taskspace.Config.from_dict` reads them).
    fn config_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        either!(&self.inner, c => c.config(py))
    }
}

/// The documented default configuration `gains` (`high` or `low`, SPEC sec. 7) of `model`
/// around the rest posture `q_rest`, as nested dicts, its model-dependent gains derived for
/// the loop (servo period `dt`, one tick of delay, torque loops of `actuator_hz` with
/// `zeta = 1/sqrt 2`, the velocity low-pass; defaults: the built-in arm's) and checked at
/// setup (`ValueError` outside the stability margin) for `controller` (1-8), or, without
/// one, for every controller but 6, whose null space's sag under gravity is judged only
/// when it is asked for.
#[pyfunction]
#[pyo3(signature = (model, q_rest, gains="high", dt=0.002, actuator_hz=60.0, velocity_cutoff_hz=Some(40.0), controller=None))]
#[allow(clippy::too_many_arguments)]
pub fn default_config<'py>(
    py: Python<'py>,
    model: &Model,
    q_rest: &Bound<'py, PyAny>,
    gains: &str,
    dt: f64,
    actuator_hz: f64,
    velocity_cutoff_hz: Option<f64>,
    controller: Option<u8>,
) -> PyResult<Bound<'py, PyDict>> {
    let kinds: Vec<ControllerKind> = match controller {
        Some(n) => vec![ControllerKind::from_number(n)
            .ok_or_else(|| value_error(format!("controller {n}: expected 1-8")))?],
        None => ControllerKind::ALL.into_iter().filter(|k| *k != ControllerKind::C6).collect(),
    };
    let timing = LoopTiming {
        dt,
        delay_ticks: 1.0,
        actuator_hz,
        actuator_damping: core::f64::consts::FRAC_1_SQRT_2,
        velocity_cutoff_hz,
    };
    dispatch!(&model.arm, a => {
        let q = vector(q_rest, "q_rest")?;
        let cfg = match gains {
            "high" => Config::high(&a.m64, &q, &timing),
            "low" => Config::low(&a.m64, &q, &timing),
            other => return Err(value_error(format!("gains `{other}`: expected `high` or `low`"))),
        };
        let refused = |e: MarginError<f64>| value_error(format!("controller setup refused: {e}"));
        let m = margins(&cfg, &a.m64, &q, &timing).map_err(refused)?;
        kinds.iter().try_for_each(|k| m.verdict(*k)).map_err(refused)?;
        to_dict(py, &cfg)
    })
}

/// The status flags of `taskspace_control::Status` by name.
pub fn status_bits(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for (name, s) in [
        ("DAMPED", Status::DAMPED),
        ("MODEL_FAULT", Status::MODEL_FAULT),
        ("INPUT_FAULT", Status::INPUT_FAULT),
        ("SATURATED", Status::SATURATED),
        ("NOT_ENGAGED", Status::NOT_ENGAGED),
        ("RESTARTED", Status::RESTARTED),
    ] {
        d.set_item(name, s.bits())?;
    }
    Ok(d)
}
