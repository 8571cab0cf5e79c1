//! The task-space controllers as servo-loop laws: [`TaskController`] implements
//! [`ControlLaw`] with its own signature.
//!
//! The reference is the desired task state ([`Desired`], world frame), the status the
//! controller's flag set ([`Status`]), the detail the task error and reference
//! ([`TaskDetail`]). A tick whose torque is the controller's own fallback (a model or input
//! fault) is unhealthy, so a servo loop latches; a model fault blames the model; the joint
//! damping of the loop's safe behaviours is the controller's safe-torque damping `K_safe`, and
//! its soft joint limits the derived ones.
use crate::controller::{TaskController, TaskDetail, TickInput, TickOutput};
use crate::status::Status;
use crate::task::Desired;
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::{Data, Dynamics};
use taskspace_law::{ControlLaw, SoftLimit};

impl<T: Real, const N: usize, const M: usize, D: Dynamics<T, N>> ControlLaw<T, N, D>
    for TaskController<T, N, M>
{
    type Reference = Desired<T>;
    type Status = Status;
    type Detail = TaskDetail<T, M>;

    fn engage(&mut self, q: &SVector<T, N>, qd: &SVector<T, N>) {
        TaskController::engage(self, q, qd);
    }

    fn tick(
        &mut self,
        model: &D,
        data: &mut Data<T, N>,
        input: &TickInput<T, N>,
        dt: T,
    ) -> TickOutput<T, N, M> {
        TaskController::tick(self, model, data, input, dt)
    }

    fn healthy(status: &Status) -> bool {
        !status.is_safe_torque()
    }

    fn model_fault(status: &Status) -> bool {
        status.contains(Status::MODEL_FAULT)
    }

    fn damped(status: &Status) -> bool {
        status.contains(Status::DAMPED)
    }

    /// The controller's safe-torque damping `K_safe`.
    fn joint_damping(&self) -> SVector<T, N> {
        self.config().joint.ksafe
    }

    /// The soft limit derived with the joint gains ([`crate::derive()`]).
    fn soft_limit(&self) -> Option<SoftLimit<T, N>> {
        let j = &self.config().joint;
        Some(SoftLimit { stiffness: j.klimit, damping: j.dlimit })
    }
}
