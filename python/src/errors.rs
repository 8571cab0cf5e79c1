//! The exceptions of the package and the conversion of Python inputs to fixed-size vectors.
//!
//! Every error that crosses into Python is a `ValueError` or a subclass carrying the Rust
//! message: `LoadError` (a robot description the loaders refuse), `ConfigError` (a
//! controller configuration `Config::validate` refuses), plain `ValueError` for a wrong
//! shape or a non-finite entry. Inputs: a 1-D NumPy array of the right dtype is copied
//! directly; anything else (lists, tuples, arrays of other dtypes) goes through the
//! sequence protocol as `float`.
use nalgebra::SVector;
use numpy::{Element, PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rbd_dynamics::Real;

pyo3::create_exception!(taskspace, LoadError, PyValueError, "A robot description was refused.");
pyo3::create_exception!(taskspace, ConfigError, PyValueError, "A configuration was refused.");

/// A `ValueError` with `msg`.
pub fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// `x` as an `N`-vector of `T`, every entry finite; `name` is used in the messages.
pub fn vector<T: Real + Element, const N: usize>(
    x: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<SVector<T, N>> {
    let out = vector_any::<T, N>(x, name)?;
    match out.iter().position(|v| !v.finite()) {
        None => Ok(out),
        Some(i) => Err(value_error(format!("{name}[{i}] is not finite"))),
    }
}

/// `x` as an `N`-vector of `T`, non-finite entries kept (for the controller tick, which
/// answers them with its safe torque and `INPUT_FAULT`).
pub fn vector_any<T: Real + Element, const N: usize>(
    x: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<SVector<T, N>> {
    let mut out = SVector::<T, N>::zeros();
    if let Ok(a) = x.cast::<PyArray1<T>>() {
        if a.len() != N {
            return Err(shape(name, N, &format!("({},)", a.len())));
        }
        let r = a.readonly();
        for (o, v) in out.iter_mut().zip(r.as_array().iter()) {
            *o = *v;
        }
    } else {
        let v: Vec<f64> = x.extract().map_err(|_| {
            value_error(format!("{name}: expected a 1-D array of {N} numbers, got {}", kind(x)))
        })?;
        if v.len() != N {
            return Err(shape(name, N, &format!("({},)", v.len())));
        }
        for (o, v) in out.iter_mut().zip(v) {
            *o = T::c(v);
        }
    }
    Ok(out)
}

fn shape(name: &str, n: usize, got: &str) -> PyErr {
    value_error(format!("{name}: expected shape ({n},), got {got}"))
}

fn kind(x: &Bound<'_, PyAny>) -> String {
    x.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "an object".into())
}
