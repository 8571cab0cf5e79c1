//! With `TASKSPACE_FIRMWARE_ROBOT=1` (cfg `robot_code`, see `build.rs`): the arm's generated
//! kinematics and dynamics, `firmware/target/robot/arm.rs`, compiled in, so that the host's
//! torques and gains come from the code the images run; before they do, that code is
//! checked against the generic algorithms on [`AGREE_STATES`] seeded random states (`f64`,
//! every quantity of the `Dynamics` seam within [`AGREE_TOL`] relative).
use super::host::torques;
use super::record::Recording;
use super::source::{own, Source};
use nalgebra::SVector;
use rbd_dynamics::io::DynDescription;
use rbd_dynamics::{Data, Dynamics, Model, ModelSpec};
use spatial_algebra::Transform;
use taskspace_control::{Config, ControllerKind, LoopTiming};

/// The arm's generated code, as `cargo xtask firmware --robot` writes it.
#[rustfmt::skip]
#[path = "../../../../firmware/target/robot/arm.rs"]
mod robot_arm;

/// Joints of the arm's generated code.
#[cfg(robot_joints = "6")]
pub(super) const ROBOT_N: usize = 6;
/// Joints of the arm's generated code.
#[cfg(robot_joints = "7")]
pub(super) const ROBOT_N: usize = 7;

/// The arm's generated code as the images run it: gravity from `compute_all`.
type RobotCode<T> = rbd_dynamics::OnePass<robot_arm::RobotArm<T>>;

/// Random states of the check of the arm's generated code against the generic algorithms.
const AGREE_STATES: usize = 1000;
/// The largest relative error (`f64`, infinity norm of a quantity) the check accepts.
const AGREE_TOL: f64 = 1e-9;

/// The controllers' configuration through the arm's generated code.
fn robot_setup(
    model: &Model<f32, ROBOT_N>,
    q_rest: &SVector<f32, ROBOT_N>,
    timing: &LoopTiming<f32>,
) -> Config<f32, ROBOT_N> {
    Config::high(&RobotCode::from(*model), q_rest, timing)
}

/// Through the arm's generated code.
fn robot_host(
    rec: &Recording<ROBOT_N>,
    model: &Model<f32, ROBOT_N>,
    kind: ControllerKind,
    m: usize,
) -> Result<Vec<[f32; ROBOT_N]>, String> {
    let arm = RobotCode::from(*model);
    match m {
        3 => torques::<ROBOT_N, 3, _>(rec, arm, kind),
        _ => torques::<ROBOT_N, 6, _>(rec, arm, kind),
    }
}

/// Every quantity of the `Dynamics` seam at one state, flattened: (name, values).
fn quantities<const N: usize, D: Dynamics<f64, N>>(
    d: &D,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: &SVector<f64, N>,
    tau: &SVector<f64, N>,
) -> Vec<(&'static str, Vec<f64>)> {
    let pose = |x: &Transform<f64>| [x.rot.as_slice(), x.trans.as_slice()].concat();
    let mut data = Data::new();
    d.compute_all(&mut data, q, qd);
    let mut out = vec![
        ("compute_all oX_ee", pose(&data.oX_ee)),
        ("compute_all J", data.J.as_slice().to_vec()),
        ("compute_all ee_bias", data.ee_bias.as_slice().to_vec()),
        ("compute_all nle", data.nle.as_slice().to_vec()),
        ("compute_all M", data.M.as_slice().to_vec()),
        ("jacobian_dot", d.jacobian_dot(&mut data, q, qd).as_slice().to_vec()),
    ];
    let mut data = Data::new();
    d.forward_kinematics(&mut data, q);
    out.push((
        "forward_kinematics",
        data.oX_i.iter().chain([&data.oX_ee]).flat_map(pose).collect(),
    ));
    let mut data = Data::new();
    out.push(("jacobian", d.jacobian(&mut data, q).as_slice().to_vec()));
    out.push(("jacobian oX_ee", pose(&data.oX_ee)));
    let mut data = Data::new();
    out.push(("jacobian_bias", d.jacobian_bias(&mut data, q, qd).as_slice().to_vec()));
    out.push(("rnea", d.rnea(&mut data, q, qd, qdd).as_slice().to_vec()));
    out.push(("nle", d.nle(&mut data, q, qd).as_slice().to_vec()));
    out.push(("gravity", d.gravity(&mut data, q).as_slice().to_vec()));
    out.push(("crba", d.crba(&mut data, q).as_slice().to_vec()));
    out.push(("aba", d.aba(&mut data, q, qd, tau).as_slice().to_vec()));
    out
}

/// The arm's generated code against the generic algorithms on [`AGREE_STATES`] seeded random
/// states (`q` uniform within the joint limits, `qd`, `qdd` in +-2, `tau` in +-50 N m); the
/// worst relative error, or which quantity missed [`AGREE_TOL`] where.
fn agree(spec: &ModelSpec<ROBOT_N>) -> Result<f64, String> {
    let model = Model::<f64, ROBOT_N>::new(spec).map_err(|e| format!("{e:?}"))?;
    let code = RobotCode::from(model);
    let mut rng = taskspace_sim::emulator::noise::Rng::new(1);
    let mut worst = 0.0_f64;
    for k in 0..AGREE_STATES {
        let q = SVector::from_fn(|i, _| rng.uniform_in(model.q_min()[i], model.q_max()[i]));
        let qd = SVector::from_fn(|_, _| rng.uniform_in(-2.0, 2.0));
        let qdd = SVector::from_fn(|_, _| rng.uniform_in(-2.0, 2.0));
        let tau = SVector::from_fn(|_, _| rng.uniform_in(-50.0, 50.0));
        let generated = quantities(&code, &q, &qd, &qdd, &tau);
        let generic = quantities(&model, &q, &qd, &qdd, &tau);
        for ((name, a), (_, b)) in generated.iter().zip(&generic) {
            let scale = b.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            let diff = a.iter().zip(b).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
            let e = if scale > 0.0 { diff / scale } else { diff };
            // `!(e <= tol)`: a NaN fails too.
            if !(e <= AGREE_TOL) {
                return Err(format!(
                    "the generated code (firmware/target/robot/arm.rs) disagrees with the \
                     generic algorithms: {name} relative error {e:.1e} > {AGREE_TOL:.0e} at \
                     random state {k} (q = {:?})",
                    q.as_slice()
                ));
            }
            worst = worst.max(e);
        }
    }
    Ok(worst)
}

/// [`own`] with the arm's generated code, once it matches the generic algorithms.
pub(super) fn own_generated(desc: &DynDescription, flags: &str) -> Result<Source<ROBOT_N>, String> {
    let mut src = own::<ROBOT_N>(desc, flags)?;
    let worst = agree(&src.spec)?;
    println!(
        "generated code: worst relative error {worst:.1e} against the generic algorithms over \
         {AGREE_STATES} random states"
    );
    src.generated = Some((robot_host, robot_setup));
    Ok(src)
}
