//! The jerk-limited motion generator of `taskspace-motion` from Python: `motion_plan`.
//!
//! `motion_plan(start, target, limits, samples=1001)`: per axis (1 to 8 axes) a start and a
//! target `[p, v, a]` and the symmetric limits `[v_max, a_max, j_max]`; returns a dict with
//! `duration` (s), `synchronised` (bool), `t` (the `samples` times, evenly from 0 to the
//! duration, both included), `samples` (`samples x axes x 4`: `p, v, a, j`) and, per axis,
//! `phases` (`axes x 9 x 2`: jerk and duration of the brake's two and the profile's seven
//! phases). A refused input is a `ValueError` with the generator's message.
use crate::errors::value_error;
use numpy::ndarray::{Array1, Array3};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use taskspace_motion::{Limits, Motion, State};

type Rows = Vec<[f64; 3]>;

/// A plan as returned: duration, synchronised, times, samples, phases.
type Planned = (f64, bool, Array1<f64>, Array3<f64>, Array3<f64>);

/// The plan of `N` axes as (duration, synchronised, t, samples, phases).
fn plan<const N: usize>(
    start: &Rows,
    target: &Rows,
    limits: &Rows,
    samples: usize,
) -> Result<Planned, String> {
    let state = |r: &[f64; 3]| State::new(r[0], r[1], r[2]);
    let lim: [Limits<f64>; N] =
        core::array::from_fn(|i| Limits::new(limits[i][0], limits[i][1], limits[i][2]));
    let mut m = Motion::new(lim).map_err(|e| e.to_string())?;
    let s: [State<f64>; N] = core::array::from_fn(|i| state(&start[i]));
    let g: [State<f64>; N] = core::array::from_fn(|i| state(&target[i]));
    let p = m.plan(&s, &g).map_err(|e| e.to_string())?;
    let k = samples.max(2);
    // The last time is the duration itself (not a product that may round below it).
    let t = Array1::from_shape_fn(k, |i| {
        if i + 1 == k {
            p.duration
        } else {
            p.duration * i as f64 / (k - 1) as f64
        }
    });
    let mut out = Array3::zeros((k, N, 4));
    for (i, &ti) in t.iter().enumerate() {
        for (a, x) in m.sample(ti).iter().enumerate() {
            for (c, v) in [x.p, x.v, x.a, x.j].into_iter().enumerate() {
                out[[i, a, c]] = v;
            }
        }
    }
    let mut phases = Array3::zeros((N, 9, 2));
    for (a, prof) in m.profiles().iter().enumerate() {
        for (q, (j, d)) in prof.jerks().into_iter().zip(prof.durations()).enumerate() {
            phases[[a, q, 0]] = j;
            phases[[a, q, 1]] = d;
        }
    }
    Ok((p.duration, p.synchronised, t, out, phases))
}

/// Plans a synchronised jerk-limited motion and samples it (see the module docs).
#[pyfunction]
#[pyo3(signature = (start, target, limits, samples = 1001))]
pub fn motion_plan<'py>(
    py: Python<'py>,
    start: Rows,
    target: Rows,
    limits: Rows,
    samples: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let n = start.len();
    if target.len() != n || limits.len() != n {
        return Err(value_error("start, target and limits need one row per axis"));
    }
    let r = match n {
        1 => plan::<1>(&start, &target, &limits, samples),
        2 => plan::<2>(&start, &target, &limits, samples),
        3 => plan::<3>(&start, &target, &limits, samples),
        4 => plan::<4>(&start, &target, &limits, samples),
        5 => plan::<5>(&start, &target, &limits, samples),
        6 => plan::<6>(&start, &target, &limits, samples),
        7 => plan::<7>(&start, &target, &limits, samples),
        8 => plan::<8>(&start, &target, &limits, samples),
        _ => return Err(value_error(format!("1 to 8 axes, not {n}"))),
    };
    let (duration, synchronised, t, s, ph) = r.map_err(value_error)?;
    let d = PyDict::new(py);
    d.set_item("duration", duration)?;
    d.set_item("synchronised", synchronised)?;
    d.set_item("t", t.into_pyarray(py))?;
    d.set_item("samples", s.into_pyarray(py))?;
    d.set_item("phases", ph.into_pyarray(py))?;
    Ok(d)
}
