//! Whether the arm can hold an estimated load within its torque limits.
//!
//! In: the model (its `tau_max`, N m), a [`Payload`] (kg, m in the end-effector frame) and
//! postures `q` (N each, rad). Out: the smallest relative torque margin
//! `min_(posture, i) (1 - |tau_i| / tau_max_i)` over the postures, where
//! `tau = g(q) - J(q)^T w_load` is the static torque that holds the arm and the load
//! ([`Payload::gravity_wrench`]); refused with the first posture and joint where
//! `|tau_i| > tau_max_i`.
//!
//! An estimate is validated against the arm before it is used: a load the arm cannot hold
//! in the postures it will take is either a bad estimate (a contact during the estimation,
//! an unsettled residual) or a task the arm must refuse. The margin is that of the static
//! torque only; the motions need their own share of `tau_max`.
use crate::payload::Payload;
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::{jacobian, kinematics, rnea, Data, Model};

/// Why a load cannot be held.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HoldingError {
    /// At posture `posture`, joint `joint` would need `torque` (N m), beyond its limit.
    TorqueLimit {
        /// Index of the posture.
        posture: usize,
        /// The joint.
        joint: usize,
        /// The static torque needed (N m).
        torque: f64,
    },
    /// No postures, or a non-finite posture or torque.
    Invalid,
}

/// The smallest relative margin to `tau_max` of the static holding torque (module docs).
pub fn holding_margin<T: Real, const N: usize>(
    model: &Model<T, N>,
    data: &mut Data<T, N>,
    payload: &Payload<T>,
    postures: &[SVector<T, N>],
) -> Result<T, HoldingError> {
    if postures.is_empty() {
        return Err(HoldingError::Invalid);
    }
    let mut margin = T::one();
    for (k, q) in postures.iter().enumerate() {
        kinematics::forward_kinematics(model, data, q);
        jacobian::ee_jacobian(model, data);
        let w = payload.gravity_wrench(&data.oX_ee.rot, model.gravity());
        let tau = *rnea::gravity(model, data, q) - data.J.tr_mul(&w);
        for i in 0..N {
            let (t, lim) = (tau[i].abs(), model.tau_max()[i]);
            if !t.finite() {
                return Err(HoldingError::Invalid);
            }
            if t > lim {
                return Err(HoldingError::TorqueLimit {
                    posture: k,
                    joint: i,
                    torque: tau[i].f64(),
                });
            }
            margin = margin.min(T::one() - t / lim);
        }
    }
    Ok(margin)
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;
    use crate::test_util::{arm, posture};
    use nalgebra::Vector3;

    #[test]
    fn a_light_load_is_held_and_a_heavy_one_refused() {
        let model = arm::<f64>();
        let mut d = Data::new();
        let qs = [posture::<f64>(0.0), posture(1.0), posture(2.0)];
        let light = Payload { mass: 1.0, com: Vector3::new(0.0, 0.0, 0.05), rms_misfit: 0.0 };
        let none = Payload { mass: 0.0, ..light };
        let m1 = holding_margin(&model, &mut d, &light, &qs).unwrap();
        let m0 = holding_margin(&model, &mut d, &none, &qs).unwrap();
        assert!(m1 > 0.0 && m1 < m0, "{m1} {m0}");
        let heavy = Payload { mass: 500.0, ..light };
        assert!(matches!(
            holding_margin(&model, &mut d, &heavy, &qs),
            Err(HoldingError::TorqueLimit { .. })
        ));
        assert_eq!(holding_margin(&model, &mut d, &light, &[]), Err(HoldingError::Invalid));
    }
}
