//! Controller configurations between Python and `taskspace_control::Config<T, N>`
//! (`T` = `f64` or `f32`).
//!
//! Python holds a configuration as nested dataclasses (`taskspace.Config` and its parts,
//! `python/taskspace/config.py`); Rust reads them by attribute name ([`from_py`]) and
//! writes the documented defaults (`Config::high` / `Config::low`) as nested dicts of the
//! same names ([`to_dict`]). Field names and units are those of the Rust structs.
use crate::errors::{vector, ConfigError};
use numpy::{Element, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rbd_dynamics::Real;
use taskspace_control::config::{AccelGains, Damping, JointGains, NullSpace, VelocityGains};
use taskspace_control::{Config, Derivatives, MassCheck};

fn f<T: Real>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<T> {
    obj.getattr(name)?
        .extract()
        .map(T::c)
        .map_err(|_| ConfigError::new_err(format!("config field `{name}` is not a number")))
}

fn v<T: Real + Element, const N: usize>(
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<nalgebra::SVector<T, N>> {
    vector(&obj.getattr(name)?, name).map_err(|e| ConfigError::new_err(e.to_string()))
}

fn accel<T: Real>(obj: &Bound<'_, PyAny>) -> PyResult<AccelGains<T>> {
    Ok(AccelGains { kp: f(obj, "kp")?, kd: f(obj, "kd")?, ko: f(obj, "ko")?, kwo: f(obj, "kwo")? })
}

/// The configuration of `N` joints described by the Python object `c`, in `T`, validated.
pub fn from_py<T: Real + Element, const N: usize>(c: &Bound<'_, PyAny>) -> PyResult<Config<T, N>> {
    let vel = c.getattr("vel")?;
    let joint = c.getattr("joint")?;
    let null = c.getattr("null")?;
    let damping = c.getattr("damping")?;
    let cutoff = c.getattr("cutoff_hz")?;
    let mass_check = match c.getattr("mass_check")?.extract::<String>()?.as_str() {
        "always" => MassCheck::Always,
        "when_inverted" => MassCheck::WhenInverted,
        other => {
            return Err(ConfigError::new_err(format!(
                "mass_check `{other}`: expected `always` or `when_inverted`"
            )))
        }
    };
    match c.getattr("hhs_derivatives")?.extract::<String>()?.as_str() {
        "analytic" => {}
        other => {
            return Err(ConfigError::new_err(format!(
                "hhs_derivatives `{other}`: this build has only `analytic`"
            )))
        }
    }
    let cfg = Config {
        vel: VelocityGains { kp: f(&vel, "kp")?, ko: f(&vel, "ko")? },
        acc: accel(&c.getattr("acc")?)?,
        hhs: accel(&c.getattr("hhs")?)?,
        joint: JointGains {
            kqp: v(&joint, "kqp")?,
            kqd: v(&joint, "kqd")?,
            ksafe: v(&joint, "ksafe")?,
            klimit: v(&joint, "klimit")?,
            dlimit: v(&joint, "dlimit")?,
        },
        null: NullSpace {
            alpha: f(&null, "alpha")?,
            alpha_velocity: f(&null, "alpha_velocity")?,
            kw: v(&null, "kw")?,
            q_rest: v(&null, "q_rest")?,
            kn: f(&null, "kn")?,
            kqd: v(&null, "kqd")?,
            inertia: v(&null, "inertia")?,
            osc_inertia: v(&null, "osc_inertia")?,
            kinematic_inertia: f(&null, "kinematic_inertia")?,
        },
        damping: Damping { eps: f(&damping, "eps")?, lambda_max: f(&damping, "lambda_max")? },
        cutoff_hz: if cutoff.is_none() { None } else { Some(f(c, "cutoff_hz")?) },
        hhs_derivatives: Derivatives::Analytic,
        mass_check,
        shortest_path: c.getattr("shortest_path")?.is_truthy()?,
    };
    cfg.validate().map_err(|_| {
        ConfigError::new_err("configuration refused: a value is not finite, a gain is negative or eps is not positive")
    })?;
    Ok(cfg)
}

/// `cfg` as nested dicts with the field names of `from_py` (numbers as `float`, vectors as
/// arrays of `T`).
pub fn to_dict<'py, T: Real + Element, const N: usize>(
    py: Python<'py>,
    cfg: &Config<T, N>,
) -> PyResult<Bound<'py, PyDict>> {
    let dict = |items: &[(&str, Py<PyAny>)]| -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in items {
            d.set_item(*k, v)?;
        }
        Ok(d)
    };
    let num = |x: T| -> PyResult<Py<PyAny>> { Ok(x.f64().into_pyobject(py)?.into_any().unbind()) };
    let arr = |x: &nalgebra::SVector<T, N>| -> Py<PyAny> {
        x.as_slice().to_pyarray(py).into_any().unbind()
    };
    let acc = |g: &AccelGains<T>| -> PyResult<Py<PyAny>> {
        Ok(dict(&[
            ("kp", num(g.kp)?),
            ("kd", num(g.kd)?),
            ("ko", num(g.ko)?),
            ("kwo", num(g.kwo)?),
        ])?
        .into_any()
        .unbind())
    };
    let n = &cfg.null;
    let out = PyDict::new(py);
    out.set_item("vel", dict(&[("kp", num(cfg.vel.kp)?), ("ko", num(cfg.vel.ko)?)])?)?;
    out.set_item("acc", acc(&cfg.acc)?)?;
    out.set_item("hhs", acc(&cfg.hhs)?)?;
    let j = &cfg.joint;
    out.set_item(
        "joint",
        dict(&[
            ("kqp", arr(&j.kqp)),
            ("kqd", arr(&j.kqd)),
            ("ksafe", arr(&j.ksafe)),
            ("klimit", arr(&j.klimit)),
            ("dlimit", arr(&j.dlimit)),
        ])?,
    )?;
    out.set_item(
        "null",
        dict(&[
            ("alpha", num(n.alpha)?),
            ("alpha_velocity", num(n.alpha_velocity)?),
            ("kw", arr(&n.kw)),
            ("q_rest", arr(&n.q_rest)),
            ("kn", num(n.kn)?),
            ("kqd", arr(&n.kqd)),
            ("inertia", arr(&n.inertia)),
            ("osc_inertia", arr(&n.osc_inertia)),
            ("kinematic_inertia", num(n.kinematic_inertia)?),
        ])?,
    )?;
    out.set_item(
        "damping",
        dict(&[("eps", num(cfg.damping.eps)?), ("lambda_max", num(cfg.damping.lambda_max)?)])?,
    )?;
    out.set_item("cutoff_hz", cfg.cutoff_hz.map(Real::f64))?;
    out.set_item("hhs_derivatives", "analytic")?;
    let mc = match cfg.mass_check {
        MassCheck::Always => "always",
        MassCheck::WhenInverted => "when_inverted",
    };
    out.set_item("mass_check", mc)?;
    out.set_item("shortest_path", cfg.shortest_path)?;
    Ok(out)
}
