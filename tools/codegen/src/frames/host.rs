//! The host's `f32` torques for the recorded frames: per controller and task dimension, a
//! fresh `ServoLoop` engaged on the first frame, its sensors and drives the `taskspace-hal`
//! test doubles the firmware's replay images use (`taskspace_hal::testing`), so both feed the
//! loop the same readings. The dynamics under the loop are the generic algorithms or
//! generated code (the firmware's torques must match those of the code it runs).
use super::record::Recording;
use nalgebra::SVector;
use rbd_dynamics::{Dynamics, Model};
use taskspace_control::{Config, ControllerKind, Desired, LoopTiming, Quat, TaskController};
use taskspace_hal::testing::{Capture, Replay};
use taskspace_servo::{ServoConfig, ServoLoop};

/// The host's torques of controller `kind` at task dimension `m` (3 or 6) on the frames,
/// through dynamics of one kind for `model`.
pub(super) type Host<const N: usize> =
    fn(&Recording<N>, &Model<f32, N>, ControllerKind, usize) -> Result<Vec<[f32; N]>, String>;

/// The controllers' configuration on some dynamics of the model: `Config::high` at `q_rest`.
pub(super) type Setup<const N: usize> =
    fn(&Model<f32, N>, &SVector<f32, N>, &LoopTiming<f32>) -> Config<f32, N>;

/// The controllers' configuration through the generic algorithms.
pub(super) fn generic_setup<const N: usize>(
    model: &Model<f32, N>,
    q_rest: &SVector<f32, N>,
    timing: &LoopTiming<f32>,
) -> Config<f32, N> {
    Config::high(model, q_rest, timing)
}

/// Through the generic algorithms ([`Model`]).
pub(super) fn generic_host<const N: usize>(
    rec: &Recording<N>,
    model: &Model<f32, N>,
    kind: ControllerKind,
    m: usize,
) -> Result<Vec<[f32; N]>, String> {
    match m {
        3 => torques::<N, 3, _>(rec, *model, kind),
        _ => torques::<N, 6, _>(rec, *model, kind),
    }
}

/// `f64` values as the firmware's `f32`.
pub(super) fn f32s<const K: usize>(a: &[f64; K]) -> [f32; K] {
    a.map(|x| x as f32)
}

fn desired(d: &[f32; 13]) -> Desired<f32> {
    let v = |i: usize| nalgebra::Vector3::new(d[i], d[i + 1], d[i + 2]);
    let quat = Quat::new(d[9], d[10], d[11], d[12]);
    Desired { p: v(0), p_dot: v(3), p_ddot: v(6), ..Desired::hold(v(0), quat) }
}

/// The host's `f32` torques of every frame for controller `kind` at task dimension `M`, the
/// servo loop running on `dynamics`.
pub(super) fn torques<const N: usize, const M: usize, D: Dynamics<f32, N>>(
    rec: &Recording<N>,
    dynamics: D,
    kind: ControllerKind,
) -> Result<Vec<[f32; N]>, String> {
    let model = *dynamics.model();
    let q_rest = SVector::from(f32s(&rec.q_rest));
    let law = TaskController::<f32, N, M>::new(kind, Config::high(&dynamics, &q_rest, &rec.timing))
        .map_err(|e| format!("{e:?}"))?;
    let config = ServoConfig {
        dt: rec.dt as f32,
        velocity_cutoff_hz: rec.cutoff_hz.map(|f| f as f32),
        tau_max: *model.tau_max(),
        limit_margin: rec.limit_margin as f32,
        max_missed: rec.max_missed,
    };
    let mut servo = ServoLoop::new(dynamics, law, config).map_err(|e| e.to_string())?;
    let q: Vec<[f32; N]> = rec.q.iter().map(f32s).collect();
    let mut sensors = Replay::new(&q);
    let mut act = Capture::default();
    let mut out = Vec::new();
    for d in &rec.desired {
        let report = servo.tick(&mut sensors, &mut act, &desired(&f32s(d)));
        if report.law.is_none_or(|s| s.is_safe_torque()) {
            return Err(format!(
                "controller {} M = {M}: no healthy tick ({report:?})",
                kind.number()
            ));
        }
        out.push(act.tau);
    }
    Ok(out)
}
