//! One controller fixed at compile time, for the single-controller image.
//!
//! [`Only<C, M>`] wraps the `TaskController` of controller `C` (1-8) at task dimension `M`
//! and runs it through `tick_fixed::<C>`: the law's dispatch folds to one
//! arm and the other seven laws are not linked. Everything else (engaging, status, joint
//! damping) is the wrapped controller's, so its torques are bit for bit those of the
//! eight-controller images.
use crate::replay::{Arm, N};
use nalgebra::SVector;
use rbd_dynamics::Data;
use taskspace_control::{
    ControllerKind, Desired, Status, TaskController, TaskDetail, TickInput, TickOutput,
};
use taskspace_servo::{ControlLaw, SoftLimit};

/// Controller `C` alone (see the module docs).
pub struct Only<const C: u8, const M: usize>(pub TaskController<f32, N, M>);

impl<const C: u8, const M: usize> Only<C, M> {
    /// The controller of SPEC number `C`; an out-of-range `C` does not compile.
    pub const KIND: ControllerKind = ControllerKind::ALL[C as usize - 1];
}

impl<const C: u8, const M: usize> ControlLaw<f32, N, Arm> for Only<C, M> {
    type Reference = Desired<f32>;
    type Status = Status;
    type Detail = TaskDetail<f32, M>;

    fn engage(&mut self, q: &SVector<f32, N>, qd: &SVector<f32, N>) {
        self.0.engage(q, qd);
    }

    fn tick(
        &mut self,
        model: &Arm,
        data: &mut Data<f32, N>,
        input: &TickInput<f32, N>,
        dt: f32,
    ) -> TickOutput<f32, N, M> {
        self.0.tick_fixed::<C>(model, data, input, dt)
    }

    fn healthy(status: &Status) -> bool {
        <TaskController<f32, N, M> as ControlLaw<f32, N, Arm>>::healthy(status)
    }

    fn model_fault(status: &Status) -> bool {
        <TaskController<f32, N, M> as ControlLaw<f32, N, Arm>>::model_fault(status)
    }

    fn damped(status: &Status) -> bool {
        <TaskController<f32, N, M> as ControlLaw<f32, N, Arm>>::damped(status)
    }

    fn joint_damping(&self) -> SVector<f32, N> {
        ControlLaw::<f32, N, Arm>::joint_damping(&self.0)
    }

    fn soft_limit(&self) -> Option<SoftLimit<f32, N>> {
        ControlLaw::<f32, N, Arm>::soft_limit(&self.0)
    }
}
