//! `taskspace.Desired`: the desired end-effector state of one tick (world frame), the
//! Python face of `taskspace_control::Desired<f64>`.
//!
//! `p, p_dot, p_ddot` (m, m/s, m/s^2) and `w, w_dot` (rad/s, rad/s^2) are `(3,)`; `quat` is
//! the unit quaternion `[w, x, y, z]` of `o_R_ee` (the controller normalises it). The
//! orientation parts are ignored by controllers with `m = 3`. Entries are not checked here:
//! the controller answers a non-finite desired state with its safe torque and `INPUT_FAULT`.
use crate::errors::vector_any;
use hamilton_quat::Quat;
use nalgebra::Vector3;
use numpy::{PyArray1, ToPyArray};
use pyo3::prelude::*;
use rbd_dynamics::Real;
use taskspace_control::Desired as RsDesired;

/// The desired task state of one tick.
#[pyclass(module = "taskspace._native", from_py_object)]
#[derive(Clone, Copy)]
pub struct Desired {
    pub(crate) inner: RsDesired<f64>,
}

fn v3(x: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Vector3<f64>> {
    match x {
        Some(x) if !x.is_none() => vector_any::<f64, 3>(x, name),
        _ => Ok(Vector3::zeros()),
    }
}

#[pymethods]
impl Desired {
    /// `p` is required; the rates default to zero and `quat` to the identity.
    #[new]
    #[pyo3(signature = (p, p_dot=None, p_ddot=None, quat=None, w=None, w_dot=None))]
    fn new(
        p: &Bound<'_, PyAny>,
        p_dot: Option<&Bound<'_, PyAny>>,
        p_ddot: Option<&Bound<'_, PyAny>>,
        quat: Option<&Bound<'_, PyAny>>,
        w: Option<&Bound<'_, PyAny>>,
        w_dot: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let quat = match quat {
            Some(q) if !q.is_none() => Quat::from_array(vector_any::<f64, 4>(q, "quat")?.into()),
            _ => Quat::identity(),
        };
        Ok(Self {
            inner: RsDesired {
                p: vector_any::<f64, 3>(p, "p")?,
                p_dot: v3(p_dot, "p_dot")?,
                p_ddot: v3(p_ddot, "p_ddot")?,
                quat,
                w: v3(w, "w")?,
                w_dot: v3(w_dot, "w_dot")?,
            },
        })
    }

    /// Position (m).
    #[getter]
    fn p<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.p.as_slice().to_pyarray(py)
    }
    /// Velocity (m/s).
    #[getter]
    fn p_dot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.p_dot.as_slice().to_pyarray(py)
    }
    /// Acceleration (m/s^2).
    #[getter]
    fn p_ddot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.p_ddot.as_slice().to_pyarray(py)
    }
    /// Orientation `[w, x, y, z]`.
    #[getter]
    fn quat<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.quat.to_array().to_pyarray(py)
    }
    /// Angular velocity (rad/s).
    #[getter]
    fn w<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.w.as_slice().to_pyarray(py)
    }
    /// Angular acceleration (rad/s^2).
    #[getter]
    fn w_dot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.w_dot.as_slice().to_pyarray(py)
    }

    fn __repr__(&self) -> String {
        let d = &self.inner;
        format!(
            "Desired(p={:?}, p_dot={:?}, quat={:?})",
            d.p.as_slice(),
            d.p_dot.as_slice(),
            d.quat.to_array()
        )
    }
}

impl Desired {
    /// The desired state in `T` (each entry rounded once, for a `float32` controller).
    pub fn cast<T: Real>(&self) -> RsDesired<T> {
        let d = &self.inner;
        let v = |x: &Vector3<f64>| x.map(T::c);
        RsDesired {
            p: v(&d.p),
            p_dot: v(&d.p_dot),
            p_ddot: v(&d.p_ddot),
            quat: Quat::from_array(d.quat.to_array().map(T::c)),
            w: v(&d.w),
            w_dot: v(&d.w_dot),
        }
    }
}
