//! The `rbd-dynamics` calls behind `Model`'s methods, generic over the scalar `T` and the
//! DOF `N`: convert the inputs, call the algorithm on the model's workspace, copy the result
//! into a new NumPy array. Shapes and frames are those of `model.rs`.
use crate::errors::vector;
use numpy::{Element, PyArray1, PyArray2, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rbd_dynamics::{aba, crba, jacobian, kinematics, rnea, state, Data, Model, Real};

type In<'a, 'py> = &'a Bound<'py, PyAny>;

/// `rnea(q, qd, qdd)`.
pub fn rnea_t<'py, T: Real + Element, const N: usize>(
    py: Python<'py>,
    m: &Model<T, N>,
    d: &mut Data<T, N>,
    q: In<'_, 'py>,
    qd: In<'_, 'py>,
    qdd: In<'_, 'py>,
) -> PyResult<Bound<'py, PyArray1<T>>> {
    let (q, qd, qdd) = (vector(q, "q")?, vector(qd, "qd")?, vector(qdd, "qdd")?);
    Ok(rnea::rnea(m, d, &q, &qd, &qdd).as_slice().to_pyarray(py))
}

/// `nle(q, qd)`.
pub fn nle_t<'py, T: Real + Element, const N: usize>(
    py: Python<'py>,
    m: &Model<T, N>,
    d: &mut Data<T, N>,
    q: In<'_, 'py>,
    qd: In<'_, 'py>,
) -> PyResult<Bound<'py, PyArray1<T>>> {
    let (q, qd) = (vector(q, "q")?, vector(qd, "qd")?);
    Ok(rnea::nle(m, d, &q, &qd).as_slice().to_pyarray(py))
}

/// `gravity(q)`.
pub fn gravity_t<'py, T: Real + Element, const N: usize>(
    py: Python<'py>,
    m: &Model<T, N>,
    d: &mut Data<T, N>,
    q: In<'_, 'py>,
) -> PyResult<Bound<'py, PyArray1<T>>> {
    let q = vector(q, "q")?;
    Ok(rnea::gravity(m, d, &q).as_slice().to_pyarray(py))
}

/// `crba(q)`.
pub fn crba_t<'py, T: Real + Element, const N: usize>(
    py: Python<'py>,
    m: &Model<T, N>,
    d: &mut Data<T, N>,
    q: In<'_, 'py>,
) -> PyResult<Bound<'py, PyArray2<T>>> {
    let q = vector(q, "q")?;
    Ok(crba::crba(m, d, &q).to_pyarray(py))
}

/// `aba(q, qd, tau)`.
pub fn aba_t<'py, T: Real + Element, const N: usize>(
    py: Python<'py>,
    m: &Model<T, N>,
    d: &mut Data<T, N>,
    q: In<'_, 'py>,
    qd: In<'_, 'py>,
    tau: In<'_, 'py>,
) -> PyResult<Bound<'py, PyArray1<T>>> {
    let (q, qd, tau) = (vector(q, "q")?, vector(qd, "qd")?, vector(tau, "tau")?);
    Ok(aba::aba(m, d, &q, &qd, &tau).as_slice().to_pyarray(py))
}

/// `jacobian(q)`: kinematics, then the end-effector Jacobian.
pub fn jacobian_t<'py, T: Real + Element, const N: usize>(
    py: Python<'py>,
    m: &Model<T, N>,
    d: &mut Data<T, N>,
    q: In<'_, 'py>,
) -> PyResult<Bound<'py, PyArray2<T>>> {
    let q = vector(q, "q")?;
    kinematics::forward_kinematics(m, d, &q);
    jacobian::ee_jacobian(m, d);
    Ok(d.J.to_pyarray(py))
}

/// `jdot_qd(q, qd)`: kinematics with velocities, then the classical bias.
pub fn jdot_qd_t<'py, T: Real + Element, const N: usize>(
    py: Python<'py>,
    m: &Model<T, N>,
    d: &mut Data<T, N>,
    q: In<'_, 'py>,
    qd: In<'_, 'py>,
) -> PyResult<Bound<'py, PyArray1<T>>> {
    let (q, qd) = (vector(q, "q")?, vector(qd, "qd")?);
    kinematics::forward_kinematics_vel(m, d, &q, &qd);
    jacobian::ee_acc_bias(m, d, &qd);
    Ok(d.ee_bias.as_slice().to_pyarray(py))
}

/// `fk(q)`: end-effector position and rotation.
#[allow(clippy::type_complexity)]
pub fn fk_t<'py, T: Real + Element, const N: usize>(
    py: Python<'py>,
    m: &Model<T, N>,
    d: &mut Data<T, N>,
    q: In<'_, 'py>,
) -> PyResult<(Bound<'py, PyArray1<T>>, Bound<'py, PyArray2<T>>)> {
    let q = vector(q, "q")?;
    kinematics::forward_kinematics(m, d, &q);
    Ok((d.oX_ee.trans.as_slice().to_pyarray(py), d.oX_ee.rot.to_pyarray(py)))
}

/// `compute_all(q, qd)`.
pub fn compute_all_t<'py, T: Real + Element, const N: usize>(
    py: Python<'py>,
    m: &Model<T, N>,
    d: &mut Data<T, N>,
    q: In<'_, 'py>,
    qd: In<'_, 'py>,
) -> PyResult<Bound<'py, PyDict>> {
    let (q, qd) = (vector(q, "q")?, vector(qd, "qd")?);
    state::compute_all(m, d, &q, &qd);
    let out = PyDict::new(py);
    out.set_item("M", d.M.to_pyarray(py))?;
    out.set_item("nle", d.nle.as_slice().to_pyarray(py))?;
    out.set_item("J", d.J.to_pyarray(py))?;
    out.set_item("jdot_qd", d.ee_bias.as_slice().to_pyarray(py))?;
    out.set_item("p", d.oX_ee.trans.as_slice().to_pyarray(py))?;
    out.set_item("R", d.oX_ee.rot.to_pyarray(py))?;
    Ok(out)
}
