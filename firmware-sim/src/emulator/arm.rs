//! The emulated arm as a value ([`Arm`]): its description (names, kinematics, limits, true
//! inertias), the plant's rigid-body model, its start posture and the end stops of the plant.
//!
//! Built once from a [`RobotDescription`] and the emulator configuration; every layer above
//! takes it by reference, so any `N`-joint arm runs through the same emulator, rig and
//! experiments. The plant's viscous friction is the configuration's (the residual the torque
//! loop leaves), not the description's actuator damping; the end stops sit at the joint
//! limits with stiffness `tau_max / stop_penetration` and damping ratio
//! `stop_damping_ratio` on the diagonal of `M(q0)`.
use crate::emulator::config::{SimConfig, BUILTIN_N};
use crate::emulator::hydraulic::defaults;
use crate::emulator::hydraulic::drives::equivalent_loop;
use crate::emulator::hydraulic::HydraulicParams;
use crate::emulator::plant::StopParams;
use nalgebra::{Matrix3, SVector, Vector3};
use rbd_dynamics::io::RobotDescription;
use rbd_dynamics::robots::{
    SARCOS_MASTER_ARM, SARCOS_MASTER_ARM_EE_NAME, SARCOS_MASTER_ARM_JOINT_NAMES,
};
use rbd_dynamics::{crba, kinematics, Data, Model};

/// An arm at its start posture.
#[derive(Clone, Debug, PartialEq)]
pub struct Arm<const N: usize> {
    /// The description the arm was built from, with the plant's viscous friction.
    pub desc: RobotDescription<N>,
    /// The true rigid-body model (no payload).
    pub truth: Model<f64, N>,
    /// Start posture (rad).
    pub q0: SVector<f64, N>,
    /// End-effector position at `q0`, world frame (m).
    pub o_p0: Vector3<f64>,
    /// End-effector rotation at `q0` (end-effector to world).
    pub oR_ee0: Matrix3<f64>,
    /// Origin of the first joint, world frame (m): the shoulder of an anthropomorphic arm.
    pub o_shoulder: Vector3<f64>,
    /// Joint end stops of the plant.
    pub stops: [StopParams; N],
    /// Physical hydraulic actuators of the plant's drives (`None`: the reduced model of the
    /// configuration; see [`Arm::with_hydraulic`]).
    pub hydraulic: Option<[HydraulicParams; N]>,
}

/// The built-in arm's description (`SARCOS_MASTER_ARM`, named `sarcos_master_arm`).
pub fn builtin_description() -> RobotDescription<BUILTIN_N> {
    RobotDescription {
        name: "sarcos_master_arm".to_string(),
        joint_names: SARCOS_MASTER_ARM_JOINT_NAMES.iter().map(|s| s.to_string()).collect(),
        ee_name: SARCOS_MASTER_ARM_EE_NAME.to_string(),
        spec: SARCOS_MASTER_ARM,
    }
}

impl Arm<BUILTIN_N> {
    /// The built-in arm at the start posture of `cfg`.
    pub fn builtin(cfg: &SimConfig<BUILTIN_N>) -> Result<Self, String> {
        Self::new(builtin_description(), cfg)
    }
}

impl<const N: usize> Arm<N> {
    /// The arm of `desc` with the friction and start posture of `cfg` (module docs).
    pub fn new(mut desc: RobotDescription<N>, cfg: &SimConfig<N>) -> Result<Self, String> {
        for (j, f) in desc.spec.joints.iter_mut().zip(&cfg.friction) {
            j.viscous = f.viscous;
        }
        let truth =
            Model::new(&desc.spec).map_err(|e| format!("arm `{}` rejected: {e:?}", desc.name))?;
        let q0 = SVector::from(cfg.start_posture);
        let mut data = Data::new();
        kinematics::forward_kinematics(&truth, &mut data, &q0);
        let (o_p0, oR_ee0) = (data.oX_ee.trans, data.oX_ee.rot);
        let o_shoulder = data.oX_i.first().map_or_else(Vector3::zeros, |x| x.trans);
        let M = *crba::crba(&truth, &mut data, &q0);
        let stops = core::array::from_fn(|i| {
            let k = truth.tau_max()[i] / cfg.stop_penetration;
            StopParams {
                q_min: truth.q_min()[i],
                q_max: truth.q_max()[i],
                stiffness: k,
                damping: 2.0 * cfg.stop_damping_ratio * (k * M[(i, i)]).sqrt(),
            }
        });
        Ok(Arm { desc, truth, q0, o_p0, oR_ee0, o_shoulder, stops, hydraulic: None })
    }

    /// `--actuators hydraulic`: the arm driven by the physical actuators of
    /// `hydraulic::defaults::for_model` (sized from its limits) under their torque loops,
    /// and `cfg` with the reduced model replaced by those loops' equivalent
    /// ([`equivalent_loop`]), which the gain derivation and the setup check read.
    pub fn with_hydraulic(mut self, cfg: &mut SimConfig<N>) -> Result<Self, String> {
        let params = defaults::for_model(&self.truth);
        let q0: [f64; N] = self.q0.into();
        cfg.actuators = equivalent_loop(&params, &q0, &cfg.actuators)?;
        self.hydraulic = Some(params);
        Ok(self)
    }
}
