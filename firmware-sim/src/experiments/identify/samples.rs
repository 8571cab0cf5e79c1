//! From a [`Recording`] to regression samples `(q, qd, qdd, tau)`.
//!
//! Measured samples (what a real identification has): the encoder positions, filtered by the
//! zero-phase low pass of [`super::filter`] and differentiated twice; the torque filtered
//! with the same filter. The torque is the load cell's by default: the cell sits between
//! actuator and link, so it measures what drives the link (rigid-body torque plus the joint
//! friction the link sees), and the actuator's own dynamics (torque-loop lag, slew limit)
//! do not enter the regression at all. Without load cells the commanded torque is the only
//! choice: the command written at tick `k - 1` is the one applied over `[t_k, t_k+1)`, and the
//! torque loop's lag (60 Hz bandwidth) then enters as an unmodelled effect.
//!
//! Exact samples (for the tests): the plant's true `q, qd`, its acceleration at the sample
//! instant and the actuator torque: `tau = ID(q, qd, qdd) + friction(qd)` exactly, so on a
//! frictionless plant they fit the model class with rounding error only.
//!
//! Only the Fourier part of the record is used (after the ramp), without its last
//! `trim_end` seconds (the backward filter pass starts there), every `decimate`-th tick.
use super::excitation::Recording;
use super::filter::{column, derivatives, Biquad};
use nalgebra::SVector;

/// One regression sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<const N: usize> {
    /// Joint positions (rad).
    pub q: SVector<f64, N>,
    /// Joint velocities (rad/s).
    pub qd: SVector<f64, N>,
    /// Joint accelerations (rad/s^2).
    pub qdd: SVector<f64, N>,
    /// Joint torques (N m).
    pub tau: SVector<f64, N>,
}

/// Which torque the regression uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TorqueSource {
    /// The load cells (default when the arm has them).
    LoadCell,
    /// The servo's command, one tick late (the one being applied).
    Command,
}

/// How measured samples are made.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Processing {
    /// Cut-off of the zero-phase low pass (Hz).
    pub cutoff_hz: f64,
    /// Seconds dropped at the end of the record.
    pub trim_end: f64,
    /// Use every `decimate`-th tick (at least 1).
    pub decimate: usize,
}

/// The ticks used: after the ramp, without the trimmed end.
fn window<const N: usize>(
    rec: &Recording<N>,
    trim_end: f64,
    decimate: usize,
) -> impl Iterator<Item = usize> {
    let trim = libm::round(trim_end.max(0.0) / rec.dt) as usize;
    let end = rec.q.len().saturating_sub(trim);
    (rec.start.min(end)..end).step_by(decimate.max(1))
}

/// Measured samples: filtered encoder positions and their derivatives, filtered torque.
pub fn measured<const N: usize>(
    rec: &Recording<N>,
    p: &Processing,
    source: TorqueSource,
) -> Result<Vec<Sample<N>>, String> {
    let lp = Biquad::butterworth(p.cutoff_hz, 1.0 / rec.dt)?;
    let tau_rows: Vec<[f64; N]> = match source {
        TorqueSource::LoadCell => rec.tau_meas.clone(),
        TorqueSource::Command => {
            let first = rec.tau_act.first().copied().unwrap_or([0.0; N]);
            core::iter::once(first)
                .chain(rec.tau_cmd.iter().copied())
                .take(rec.tau_cmd.len())
                .collect()
        }
    };
    let (mut q, mut qd, mut qdd, mut tau) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for j in 0..N {
        let mut x = column(&rec.q_meas, j);
        lp.filtfilt(&mut x);
        let (d1, d2) = derivatives(&x, rec.dt);
        let mut t = column(&tau_rows, j);
        lp.filtfilt(&mut t);
        q.push(x);
        qd.push(d1);
        qdd.push(d2);
        tau.push(t);
    }
    let at = |cols: &[Vec<f64>], k: usize| SVector::<f64, N>::from_fn(|j, _| cols[j][k]);
    Ok(window(rec, p.trim_end, p.decimate)
        .map(|k| Sample { q: at(&q, k), qd: at(&qd, k), qdd: at(&qdd, k), tau: at(&tau, k) })
        .collect())
}

/// Exact samples: the plant's own state, acceleration and actuator torque.
pub fn exact<const N: usize>(rec: &Recording<N>, decimate: usize) -> Vec<Sample<N>> {
    window(rec, 0.0, decimate)
        .map(|k| Sample {
            q: rec.q[k].into(),
            qd: rec.qd[k].into(),
            qdd: rec.qdd[k].into(),
            tau: rec.tau_act[k].into(),
        })
        .collect()
}
