//! `N` joints' torque loops side by side, each with its own model, gains and state.
use crate::joint::{JointTorqueLoop, TorqueInput};
use crate::status::Status;
use fpu_real::Real;

/// The loops of `N` joints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueLoops<T, const N: usize> {
    /// One loop per joint.
    pub joints: [JointTorqueLoop<T>; N],
}

impl<T: Real, const N: usize> TorqueLoops<T, N> {
    /// One tick of every joint: the currents (A) and the statuses.
    pub fn update(&mut self, inputs: &[TorqueInput<T>; N]) -> ([T; N], [Status; N]) {
        let mut currents = [T::zero(); N];
        let mut statuses = [Status::OK; N];
        for ((l, inp), (c, s)) in
            self.joints.iter_mut().zip(inputs).zip(currents.iter_mut().zip(statuses.iter_mut()))
        {
            (*c, *s) = l.update(inp);
        }
        (currents, statuses)
    }
}
