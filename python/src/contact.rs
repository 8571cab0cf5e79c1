//! `taskspace.Observer`: the generalised-momentum observer of `taskspace-contact` in
//! `float64` for `N = 1..=7` joints, and the end-effector wrench from its residual.
//!
//! `Observer(model, dt, bandwidth_hz=None, viscous=False)`: gains by the crate's rule
//! (`K_O = 0.1 / dt`) or from a bandwidth (Hz, one number or one per joint);
//! `update(model, q, qd, tau)` once per period with the torque that acted over the period
//! just ended returns the residual `(N,)` (N m); `wrench(model, q)` returns `[f; n]` `(6,)`
//! (N, N m about the end-effector origin, world axes) that explains it. Refusals (bad
//! gains, wrong shapes, non-finite input) are `ValueError`s.
use crate::arm::AnyArm;
use crate::errors::{value_error, vector};
use crate::model::Model;
use numpy::{PyArray1, ToPyArray};
use pyo3::prelude::*;
use taskspace_contact::{ee_wrench, ObserverGains, ObserverState, Viscous};
use taskspace_control::Damping;

/// Gains and state of one `N`-joint observer.
pub struct Obs<const N: usize> {
    gains: ObserverGains<f64, N>,
    state: ObserverState<f64, N>,
}

impl<const N: usize> Obs<N> {
    fn new(dt: f64, hz: Option<Vec<f64>>) -> PyResult<Box<Self>> {
        let gains = match hz.as_deref() {
            None => ObserverGains::rule(dt),
            Some([f]) => ObserverGains::uniform(dt, *f),
            Some(v) => {
                let a: [f64; N] = v.try_into().map_err(|_| {
                    value_error(format!("bandwidth_hz: expected 1 or {N} values, got {}", v.len()))
                })?;
                ObserverGains::from_bandwidth(dt, &a)
            }
        }
        .map_err(|e| value_error(format!("observer gains refused: {e:?}")))?;
        Ok(Box::new(Self { gains, state: ObserverState::new() }))
    }
}

macro_rules! any_observer {
    ($($v:ident => $n:literal),*) => {
        /// An observer of any supported `N`.
        enum AnyObs { $($v(Box<Obs<$n>>)),* }

        /// `$body` with `$o` bound to the `Obs<N>` and `$a` to the `Arm<N>` of the same `N`.
        macro_rules! with_arm {
            ($obs:expr, $arm:expr, $o:ident, $a:ident => $body:expr) => {
                match ($obs, $arm) {
                    $((AnyObs::$v($o), AnyArm::$v($a)) => $body,)*
                    _ => Err(value_error("the observer and the model have different numbers of joints")),
                }
            };
        }

        /// `$body` with `$o` bound to the `Obs<N>`.
        macro_rules! with_obs {
            ($obs:expr, $o:ident => $body:expr) => {
                match $obs { $(AnyObs::$v($o) => $body,)* }
            };
        }

        impl AnyObs {
            fn new(n: usize, dt: f64, hz: Option<Vec<f64>>) -> PyResult<Self> {
                match n {
                    $($n => Ok(AnyObs::$v(Obs::<$n>::new(dt, hz)?)),)*
                    _ => Err(value_error(format!("no observer for {n} joints"))),
                }
            }
        }
    };
}

any_observer!(N1 => 1, N2 => 2, N3 => 3, N4 => 4, N5 => 5, N6 => 6, N7 => 7);

/// A generalised-momentum observer of the external joint torques.
#[pyclass(module = "taskspace._native")]
pub struct Observer {
    inner: AnyObs,
    viscous: Viscous,
}

#[pymethods]
impl Observer {
    /// The observer of `model` at the control period `dt` (s): gains by the rule
    /// `K_O = 0.1 / dt`, or `K_O = 2 pi bandwidth_hz` (one value or one per joint);
    /// `viscous=True` subtracts the model's viscous friction from the applied torque.
    #[new]
    #[pyo3(signature = (model, dt=0.002, bandwidth_hz=None, viscous=false))]
    fn new(
        model: &Model,
        dt: f64,
        bandwidth_hz: Option<&Bound<'_, PyAny>>,
        viscous: bool,
    ) -> PyResult<Self> {
        let hz = match bandwidth_hz.filter(|b| !b.is_none()) {
            None => None,
            Some(b) => Some(match b.extract::<f64>() {
                Ok(f) => vec![f],
                Err(_) => b.extract::<Vec<f64>>().map_err(|_| {
                    value_error("bandwidth_hz: expected a number or a sequence of numbers")
                })?,
            }),
        };
        let viscous = if viscous { Viscous::Model } else { Viscous::Ignore };
        Ok(Self { inner: AnyObs::new(model.arm.dof(), dt, hz)?, viscous })
    }

    /// One period: the residual `(N,)` (N m) after the measured `q`, `qd` and the torque
    /// `tau` that acted over the period just ended. The first call records `p0`, returns 0.
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        model: &mut Model,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let viscous = self.viscous;
        with_arm!(&mut self.inner, &mut model.arm, o, a => {
            let (q, qd, tau) = (vector(q, "q")?, vector(qd, "qd")?, vector(tau, "tau")?);
            let r = o
                .state
                .update(&o.gains, viscous, &a.m64, &mut a.d64, &q, &qd, &tau)
                .map_err(|_| value_error("observer: the model's terms are not finite here"))?;
            Ok(r.as_slice().to_pyarray(py))
        })
    }

    /// The end-effector wrench `[f; n]` `(6,)` (N, N m about the end-effector origin, world
    /// axes) explaining the current residual at `q`, damped near singular postures (the
    /// controllers' rule, `eps`, `lambda_max`).
    #[pyo3(signature = (model, q, eps=0.02, lambda_max=0.05))]
    fn wrench<'py>(
        &self,
        py: Python<'py>,
        model: &mut Model,
        q: &Bound<'py, PyAny>,
        eps: f64,
        lambda_max: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let damping = Damping { eps, lambda_max };
        with_arm!(&self.inner, &mut model.arm, o, a => {
            let q = vector(q, "q")?;
            let est = ee_wrench(&a.m64, &mut a.d64, &q, o.state.residual(), &damping)
                .ok_or_else(|| value_error("wrench: the damped Gram matrix does not factor"))?;
            Ok(est.w.as_slice().to_pyarray(py))
        })
    }

    /// Forgets the history: the next update records `p0` again.
    fn reset(&mut self) {
        with_obs!(&mut self.inner, o => o.state.reset())
    }

    /// The current residual `(N,)` (N m).
    #[getter]
    fn residual<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        with_obs!(&self.inner, o => o.state.residual().as_slice().to_pyarray(py))
    }

    /// `K_O` per joint (1/s).
    #[getter]
    fn gain<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        with_obs!(&self.inner, o => o.gains.gain().as_slice().to_pyarray(py))
    }

    /// Time (s) for the residual of a step to come within `fraction` of it.
    #[pyo3(signature = (fraction=0.01))]
    fn settling_time(&self, fraction: f64) -> f64 {
        with_obs!(&self.inner, o => o.gains.settling_time(fraction))
    }
}
