//! Stub control laws for tests of the loop and of what runs it (feature `testing`): a
//! joint-space PD law, a law that commands one constant torque (zero, or NaN).
//!
//! Each is a [`ControlLaw`] for every scalar `T`, joint count `N` and dynamics `D`, with
//! the status and reference its tests need; none of them is a controller to run an arm
//! with (the task-space controllers of `taskspace-control` are).
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::{Data, Dynamics};
use taskspace_law::{ControlLaw, TickInput, TickOutput};

/// `tau = g(q) + kp (q_d - q) - kd qd`: joint-space PD with gravity compensation. Reference:
/// the desired posture `q_d` (N). Status: whether the tick is healthy, false while `fail` is
/// set. Declares `damping` (N m s / rad, every joint) as its joint damping for the loop's
/// soft limits and hold; counts its engagements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pd<T> {
    /// Stiffness (N m / rad).
    pub kp: T,
    /// Damping of the measured velocity (N m s / rad).
    pub kd: T,
    /// The joint damping it declares (N m s / rad; zero: none).
    pub damping: T,
    /// Report every tick unhealthy.
    pub fail: bool,
    /// How often the loop engaged it.
    pub engaged: u32,
}

impl<T: Real> Pd<T> {
    /// Gains `kp`, `kd`, no joint damping declared, healthy, not engaged yet.
    pub fn new(kp: T, kd: T) -> Self {
        Self { kp, kd, damping: T::zero(), fail: false, engaged: 0 }
    }

    /// The same law declaring joint damping `damping` on every joint.
    pub fn with_damping(self, damping: T) -> Self {
        Self { damping, ..self }
    }
}

impl<T: Real, const N: usize, D: Dynamics<T, N>> ControlLaw<T, N, D> for Pd<T> {
    type Reference = SVector<T, N>;
    type Status = bool;
    type Detail = ();

    fn engage(&mut self, _q: &SVector<T, N>, _qd: &SVector<T, N>) {
        self.engaged = self.engaged.saturating_add(1);
    }

    fn tick(
        &mut self,
        model: &D,
        data: &mut Data<T, N>,
        input: &TickInput<T, N, SVector<T, N>>,
        _dt: T,
    ) -> TickOutput<T, N, bool> {
        let (q, qd) = (&input.q, &input.qd);
        let g = *model.gravity(data, q);
        let tau = g + (input.reference - q) * self.kp - qd * self.kd;
        TickOutput { tau, status: !self.fail, detail: () }
    }

    fn healthy(status: &bool) -> bool {
        *status
    }

    fn joint_damping(&self) -> SVector<T, N> {
        SVector::repeat(self.damping)
    }
}

/// Commands the same torque on every joint while reporting a healthy status; no reference.
/// `Constant(0.0)` holds nothing (the arm falls); `Constant(f64::NAN)` is a law with a
/// numerical bug, whose torques the loop must never write.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Constant<T>(pub T);

impl<T: Real, const N: usize, D: Dynamics<T, N>> ControlLaw<T, N, D> for Constant<T> {
    type Reference = ();
    type Status = ();
    type Detail = ();

    fn engage(&mut self, _q: &SVector<T, N>, _qd: &SVector<T, N>) {}

    fn tick(
        &mut self,
        _model: &D,
        _data: &mut Data<T, N>,
        _input: &TickInput<T, N, ()>,
        _dt: T,
    ) -> TickOutput<T, N, ()> {
        TickOutput { tau: SVector::repeat(self.0), status: (), detail: () }
    }

    fn healthy(_status: &()) -> bool {
        true
    }
}
