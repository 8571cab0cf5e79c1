//! A control law observed from inside the servo loop: [`Probe`] runs a law unchanged and
//! remembers whether it ever returned a non-finite torque.
//!
//! The servo loop replaces a non-finite torque (it faults with the safe torque and writes
//! only finite values), so a check on the written command cannot see one; the probe looks at
//! the law's output before the servo does. Every method delegates to the law, so a probed
//! run is the same run bit for bit.
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::{Data, Model};
use taskspace_servo::{ControlLaw, SoftLimit, TickInput, TickOutput};

/// `law` and whether any of its ticks returned a non-finite torque.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe<L> {
    /// The law.
    pub law: L,
    /// Whether a tick returned a NaN or infinite torque.
    pub non_finite: bool,
}

impl<L> Probe<L> {
    /// `law`, nothing seen yet.
    pub fn new(law: L) -> Self {
        Self { law, non_finite: false }
    }
}

impl<T: Real, const N: usize, L: ControlLaw<T, N>> ControlLaw<T, N> for Probe<L> {
    type Reference = L::Reference;
    type Status = L::Status;
    type Detail = L::Detail;

    fn engage(&mut self, q: &SVector<T, N>, qd: &SVector<T, N>) {
        self.law.engage(q, qd);
    }

    fn tick(
        &mut self,
        model: &Model<T, N>,
        data: &mut Data<T, N>,
        input: &TickInput<T, N, L::Reference>,
        dt: T,
    ) -> TickOutput<T, N, L::Status, L::Detail> {
        let out = self.law.tick(model, data, input, dt);
        self.non_finite |= out.tau.iter().any(|x| !x.finite());
        out
    }

    fn healthy(status: &L::Status) -> bool {
        L::healthy(status)
    }

    fn model_fault(status: &L::Status) -> bool {
        L::model_fault(status)
    }

    fn damped(status: &L::Status) -> bool {
        L::damped(status)
    }

    fn joint_damping(&self) -> SVector<T, N> {
        self.law.joint_damping()
    }

    fn soft_limit(&self) -> Option<SoftLimit<T, N>> {
        self.law.soft_limit()
    }
}
