//! `taskspace.Model`: a robot loaded from URDF, JSON or the built-in list, and the
//! `rbd-dynamics` algorithms on it with NumPy arrays in and out.
//!
//! Inputs `q, qd, qdd, tau`: `(N,)`; outputs: `rnea, nle, gravity, aba` `(N,)`, `crba`
//! `(N, N)`, `jacobian` `(6, N)` rows `[linear; angular]` (world axes at the end-effector
//! origin), `fk` the end-effector position `(3,)` and rotation `o_R_ee` `(3, 3)` in the world,
//! `jdot_qd` `(6,)` (classical `Jdot qd`, same frame). Every method exists in `float64` and,
//! suffixed `_f32`, in `float32` (the algorithms are generic over the scalar). Each model
//! owns one workspace per precision, so a `Model` is used by one thread at a time.
use crate::algorithms;
use crate::arm::AnyArm;
use crate::dispatch;
use crate::errors::{value_error, LoadError};
use numpy::{PyArray1, PyArray2, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rbd_dynamics::io::{json, urdf};
use rbd_dynamics::robots;
use std::path::PathBuf;

/// A robot model (see the module docs of the package for the conventions).
#[pyclass(module = "taskspace._native")]
pub struct Model {
    pub(crate) arm: AnyArm,
    name: String,
    joint_names: Vec<String>,
    ee_name: String,
}

/// The locked joints as `(name, q)`: a mapping name -> value, or names locked at 0.
fn locked_joints(locked: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<(String, f64)>> {
    let Some(l) = locked.filter(|l| !l.is_none()) else { return Ok(Vec::new()) };
    if let Ok(d) = l.cast::<PyDict>() {
        return d.iter().map(|(k, v)| Ok((k.extract()?, v.extract()?))).collect();
    }
    let names: Vec<String> = l.extract().map_err(|_| {
        value_error("locked: expected a dict {joint: position} or a list of joint names")
    })?;
    Ok(names.into_iter().map(|n| (n, 0.0)).collect())
}

type Vec1<'py, T> = Bound<'py, PyArray1<T>>;
type Mat<'py, T> = Bound<'py, PyArray2<T>>;
type Tuple<'py, T> = (Bound<'py, PyArray1<T>>, Bound<'py, PyArray2<T>>);

#[pymethods]
impl Model {
    /// Loads a URDF: the chain from the root to the link `ee`; moving joints off that chain
    /// (or named in `locked`) are fixed, at the given value or 0. A file beyond the loaders'
    /// limits (size, nesting, value sizes, link and joint counts, a DTD) is a `LoadError`.
    #[staticmethod]
    #[pyo3(signature = (path, ee, locked=None))]
    fn from_urdf(path: PathBuf, ee: &str, locked: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let locked = locked_joints(locked)?;
        let pairs: Vec<(&str, f64)> = locked.iter().map(|(n, q)| (n.as_str(), *q)).collect();
        let desc = urdf::load_dyn(&path, ee, &pairs)
            .map_err(|e| LoadError::new_err(format!("{}: {e}", path.display())))?;
        Self::from_description(&desc)
    }

    /// Loads a model in the project's JSON format (that of `tests/fixtures/*_public.json`),
    /// within the loaders' limits (size, joint count, name sizes).
    #[staticmethod]
    fn from_json(path: PathBuf) -> PyResult<Self> {
        let desc = json::load_dyn(&path)
            .map_err(|e| LoadError::new_err(format!("{}: {e}", path.display())))?;
        Self::from_description(&desc)
    }

    /// A built-in robot: `sarcos` (the emulated arm), `panda` or `iiwa`.
    #[staticmethod]
    #[pyo3(signature = (name="sarcos"))]
    fn builtin(name: &str) -> PyResult<Self> {
        let b = robots::by_name(name).ok_or_else(|| {
            let known: Vec<&str> = robots::BUILTIN.iter().map(|b| b.name).collect();
            LoadError::new_err(format!("no built-in robot `{name}` (known: {})", known.join(", ")))
        })?;
        Ok(Self {
            arm: AnyArm::from_spec7(*b.spec)?,
            name: b.name.to_string(),
            joint_names: b.joint_names.iter().map(|s| s.to_string()).collect(),
            ee_name: b.ee_name.to_string(),
        })
    }

    /// Number of joints `N`.
    #[getter]
    fn dof(&self) -> usize {
        self.arm.dof()
    }
    /// Robot name.
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }
    /// Joint names, base first.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.joint_names.clone()
    }
    /// End-effector frame name.
    #[getter]
    fn ee_name(&self) -> &str {
        &self.ee_name
    }
    /// Gravity in the world frame (m/s^2), `(3,)`.
    #[getter]
    fn gravity_world<'py>(&self, py: Python<'py>) -> Vec1<'py, f64> {
        dispatch!(&self.arm, a => a.spec.gravity.to_pyarray(py))
    }
    /// Joint limits and friction, each `(N,)`: `q_min, q_max, qd_max, tau_max, viscous`.
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        dispatch!(&self.arm, a => {
            let col = |f: fn(&rbd_dynamics::JointSpec) -> f64| -> Vec<f64> {
                a.spec.joints.iter().map(f).collect()
            };
            d.set_item("q_min", col(|j| j.q_min).to_pyarray(py))?;
            d.set_item("q_max", col(|j| j.q_max).to_pyarray(py))?;
            d.set_item("qd_max", col(|j| j.qd_max).to_pyarray(py))?;
            d.set_item("tau_max", col(|j| j.tau_max).to_pyarray(py))?;
            d.set_item("viscous", col(|j| j.viscous).to_pyarray(py))?;
        });
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!("Model(name={:?}, dof={}, ee={:?})", self.name, self.arm.dof(), self.ee_name)
    }

    /// Inverse dynamics (RNEA): `tau = M(q) qdd + C(q, qd) qd + g(q)`, `(N,)`.
    fn rnea<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Vec1<'py, f64>> {
        dispatch!(&mut self.arm, a => algorithms::rnea_t(py, &a.m64, &mut a.d64, q, qd, qdd))
    }

    /// `float32` version of `rnea`.
    fn rnea_f32<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Vec1<'py, f32>> {
        dispatch!(&mut self.arm, a => algorithms::rnea_t(py, &a.m32, &mut a.d32, q, qd, qdd))
    }

    /// Nonlinear effects `C(q, qd) qd + g(q)` (RNEA at `qdd = 0`), `(N,)`.
    fn nle<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Vec1<'py, f64>> {
        dispatch!(&mut self.arm, a => algorithms::nle_t(py, &a.m64, &mut a.d64, q, qd))
    }

    /// `float32` version of `nle`.
    fn nle_f32<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Vec1<'py, f32>> {
        dispatch!(&mut self.arm, a => algorithms::nle_t(py, &a.m32, &mut a.d32, q, qd))
    }

    /// Gravity torques `g(q)`, `(N,)`.
    fn gravity<'py>(&mut self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Vec1<'py, f64>> {
        dispatch!(&mut self.arm, a => algorithms::gravity_t(py, &a.m64, &mut a.d64, q))
    }

    /// `float32` version of `gravity`.
    fn gravity_f32<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Vec1<'py, f32>> {
        dispatch!(&mut self.arm, a => algorithms::gravity_t(py, &a.m32, &mut a.d32, q))
    }

    /// Joint-space inertia matrix `M(q)` (CRBA), `(N, N)`.
    fn crba<'py>(&mut self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Mat<'py, f64>> {
        dispatch!(&mut self.arm, a => algorithms::crba_t(py, &a.m64, &mut a.d64, q))
    }

    /// `float32` version of `crba`.
    fn crba_f32<'py>(&mut self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Mat<'py, f32>> {
        dispatch!(&mut self.arm, a => algorithms::crba_t(py, &a.m32, &mut a.d32, q))
    }

    /// Forward dynamics (ABA): `qdd = M^-1 (tau - C qd - g)`, `(N,)`.
    fn aba<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Vec1<'py, f64>> {
        dispatch!(&mut self.arm, a => algorithms::aba_t(py, &a.m64, &mut a.d64, q, qd, tau))
    }

    /// `float32` version of `aba`.
    fn aba_f32<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Vec1<'py, f32>> {
        dispatch!(&mut self.arm, a => algorithms::aba_t(py, &a.m32, &mut a.d32, q, qd, tau))
    }

    /// End-effector Jacobian `(6, N)`, rows `[linear; angular]`, world axes at the end-effector origin.
    fn jacobian<'py>(&mut self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Mat<'py, f64>> {
        dispatch!(&mut self.arm, a => algorithms::jacobian_t(py, &a.m64, &mut a.d64, q))
    }

    /// `float32` version of `jacobian`.
    fn jacobian_f32<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Mat<'py, f32>> {
        dispatch!(&mut self.arm, a => algorithms::jacobian_t(py, &a.m32, &mut a.d32, q))
    }

    /// Classical end-effector acceleration bias `Jdot(q, qd) qd`, `(6,)`, `[linear; angular]`.
    fn jdot_qd<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Vec1<'py, f64>> {
        dispatch!(&mut self.arm, a => algorithms::jdot_qd_t(py, &a.m64, &mut a.d64, q, qd))
    }

    /// `float32` version of `jdot_qd`.
    fn jdot_qd_f32<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Vec1<'py, f32>> {
        dispatch!(&mut self.arm, a => algorithms::jdot_qd_t(py, &a.m32, &mut a.d32, q, qd))
    }

    /// End-effector pose in the world: position `(3,)` and rotation `o_R_ee` `(3, 3)`.
    fn fk<'py>(&mut self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Tuple<'py, f64>> {
        dispatch!(&mut self.arm, a => algorithms::fk_t(py, &a.m64, &mut a.d64, q))
    }

    /// `float32` version of `fk`.
    fn fk_f32<'py>(&mut self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Tuple<'py, f32>> {
        dispatch!(&mut self.arm, a => algorithms::fk_t(py, &a.m32, &mut a.d32, q))
    }

    /// Everything a control tick needs in one pass (`rbd_dynamics::state::compute_all`): a
    /// dict with `M` `(N, N)`, `nle` `(N,)`, `J` `(6, N)`, `jdot_qd` `(6,)`, `p` `(3,)`, `R`
    /// `(3, 3)`.
    fn compute_all<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        dispatch!(&mut self.arm, a => algorithms::compute_all_t(py, &a.m64, &mut a.d64, q, qd))
    }

    /// `float32` version of `compute_all`.
    fn compute_all_f32<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        dispatch!(&mut self.arm, a => algorithms::compute_all_t(py, &a.m32, &mut a.d32, q, qd))
    }
}

impl Model {
    fn from_description(desc: &rbd_dynamics::io::DynDescription) -> PyResult<Self> {
        Ok(Self {
            arm: AnyArm::from_description(desc)?,
            name: desc.name.clone(),
            joint_names: desc.joint_names.clone(),
            ee_name: desc.ee_name.clone(),
        })
    }
}
