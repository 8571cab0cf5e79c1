//! The common interface of the eight controllers: one [`TaskController::tick`] per servo
//! period, the signature of [`taskspace_law::ControlLaw::tick`] (which the controller
//! implements with it, [`crate::control_law`]).
//!
//! In per tick ([`TickInput`]): measured `q, qd` (N), the desired task state
//! ([`Desired`], world frame) as the reference, the controller's model and workspace, the
//! period `dt`. Out ([`TickOutput`]): joint torques (N), a [`Status`] and the
//! [`TaskDetail`]: the task error and the task reference (`xd_r` for controllers 1-2,
//! `xdd_r` for 3-8; M rows).
//!
//! One tick: check the inputs; `compute_all` at the measured state (poses, `J`, `Jdot qd`,
//! `M`, `C + g` in one pass); factor `M` (a fault if it is not positive definite, see
//! [`MassCheck`]); check the rest of the model output (`C + g`, `Jdot qd` and the
//! end-effector pose by one finiteness sum; `J` through the factor of `J J^T`, whose pivots
//! a non-finite entry makes non-finite); task error and reference (SPEC secs. 3-4); the
//! damped factor of `J J^T` and, for 6-8, of `J M^-1 J^T`; the control law; a final
//! finiteness check and saturation to the model's torque limits. The factors live in the
//! controller (a workspace of fixed size, set by `N` and `M`) and are overwritten in place
//! each tick.
//!
//! Faults (non-finite input, `M` not positive definite, any non-finite intermediate) give
//! the safe torque of [`crate::safe`] and make the controller restart at the next healthy
//! tick: its state (`q_r`, differentiators) is re-initialised from the measured state
//! there, as on [`TaskController::engage`], so it resumes without a jump. The tick never
//! allocates and never panics.
use crate::config::{Config, ConfigError, MassCheck};
use crate::decoupling::{c7, c8};
use crate::hhs::{c3, HhsState};
use crate::kind::ControllerKind;
use crate::law::{LawInput, LawOutput};
use crate::limits_objective::{JointLimits, NullObjective};
use crate::nullspace::Objective;
use crate::osc::c6;
use crate::pinv::{gram_into, DampedCholesky, WeightedInverse};
use crate::safe::{safe_torque, saturate};
use crate::simplified::{c4, c5};
use crate::status::Status;
use crate::task::{
    acceleration_reference, top_rows, velocity_reference, Desired, Measured, TaskError,
};
use crate::velocity::{c1, c2, VelocityState};
use fpu_real::{all_finite, Real};
use nalgebra::{SMatrix, SVector};
use rbd_dynamics::{Cholesky, Data, Dynamics};

/// What a tick reads besides the model: measured `q`, `qd` and the desired task state as
/// the reference (its orientation parts are ignored, not even checked, when `M = 3`).
pub type TickInput<T, const N: usize> = taskspace_law::TickInput<T, N, Desired<T>>;

/// What a tick returns: joint torques, always finite and within the model's limits, how
/// they were obtained ([`Status`]), and the [`TaskDetail`].
pub type TickOutput<T, const N: usize, const M: usize> =
    taskspace_law::TickOutput<T, N, Status, TaskDetail<T, M>>;

/// What a tick reports besides torques and status (zero when the controller did not run:
/// fault, not engaged).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskDetail<T: Real, const M: usize> {
    /// Task errors.
    pub error: TaskError<T>,
    /// `xd_r` (controllers 1-2) or `xdd_r` (3-8), rows `[linear; angular]`.
    pub reference: SVector<T, M>,
}

/// One task-space controller with its configuration and state.
///
/// `N` joints, task dimension `M`: 3 (position) or 6 (position and orientation); any
/// other `M` is a compile-time error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskController<T: Real, const N: usize, const M: usize> {
    kind: ControllerKind,
    config: Config<T, N>,
    objective: NullObjective,
    limits: JointLimits<T, N>,
    engaged: bool,
    restart: bool,
    vel: VelocityState<T, N>,
    hhs: HhsState<T, N, M>,
    ws: Workspace<T, N, M>,
}

/// The factors of one tick, kept in the controller so that they are written in place
/// rather than returned and moved (each move is a copy of up to 200 bytes on the target).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Workspace<T: Real, const N: usize, const M: usize> {
    /// The task rows of the end-effector Jacobian.
    J: SMatrix<T, M, N>,
    /// `J J^T`.
    gram: SMatrix<T, M, M>,
    /// Factor of `M`.
    mass: Cholesky<T, N>,
    /// Damped factor of `J J^T`.
    A: DampedCholesky<T, M>,
    /// `M^-1 J^T` and the factor of `J M^-1 J^T` (controllers 6-8).
    W: WeightedInverse<T, N, M>,
}

impl<T: Real, const N: usize, const M: usize> Default for Workspace<T, N, M> {
    /// All zeros, the factors included: a tick writes each factor before it reads it, and
    /// zeros are one `memset` in firmware where the identity is a store per diagonal entry.
    fn default() -> Self {
        let damped =
            || DampedCholesky { chol: zero_factor(), lambda2: T::zero(), sigma_min: T::zero() };
        Self {
            J: SMatrix::zeros(),
            gram: SMatrix::zeros(),
            mass: zero_factor(),
            A: damped(),
            W: WeightedInverse { X: SMatrix::zeros(), B: damped() },
        }
    }
}

/// A factor of zeros (not a factorisation: a placeholder until the first `refactor`).
fn zero_factor<T: Real, const K: usize>() -> Cholesky<T, K> {
    Cholesky { L: SMatrix::zeros(), inv_diag: SVector::zeros() }
}

impl<T: Real, const N: usize, const M: usize> TaskController<T, N, M> {
    /// A controller of `kind`, not engaged; `Err` if the configuration is invalid.
    pub fn new(kind: ControllerKind, config: Config<T, N>) -> Result<Self, ConfigError> {
        const { assert!(M == 3 || M == 6, "task dimension M must be 3 or 6") };
        config.validate()?;
        let z = SVector::zeros();
        Ok(Self {
            kind,
            config,
            objective: NullObjective::Posture,
            limits: JointLimits::none(),
            engaged: false,
            restart: true,
            vel: VelocityState::new(&z, &z),
            hhs: HhsState::new(),
            ws: Workspace::default(),
        })
    }

    /// Which controller this is.
    pub fn kind(&self) -> ControllerKind {
        self.kind
    }

    /// The configuration.
    pub fn config(&self) -> &Config<T, N> {
        &self.config
    }

    /// Replaces the configuration (gains may change between ticks; the state is kept).
    pub fn set_config(&mut self, config: Config<T, N>) -> Result<(), ConfigError> {
        config.validate()?;
        self.config = config;
        Ok(())
    }

    /// What the redundancy is spent on: the rest posture of [`Config::null`] (the default),
    /// avoiding the joint limits `limits` ([`crate::limits_objective`]), or both; through the
    /// same projection as the posture in every controller. `Err` (nothing changed) if
    /// `limits` is invalid.
    pub fn set_null_objective(
        &mut self,
        objective: NullObjective,
        limits: &JointLimits<T, N>,
    ) -> Result<(), ConfigError> {
        limits.validate()?;
        self.objective = objective;
        self.limits = *limits;
        Ok(())
    }

    /// The null-space criterion ([`Self::set_null_objective`]).
    pub fn null_objective(&self) -> NullObjective {
        self.objective
    }

    /// Engages the controller at the measured state: `q_r = q`, `qd_r = qd`, no
    /// derivative history (the first derivative is zero). A non-finite state defers the
    /// initialisation to the first tick with a healthy one.
    pub fn engage(&mut self, q: &SVector<T, N>, qd: &SVector<T, N>) {
        self.engaged = true;
        if all_finite(q.as_slice()) && all_finite(qd.as_slice()) {
            self.reset_state(q, qd);
        } else {
            self.restart = true;
        }
    }

    /// Stops the control law: ticks return the safe torque with [`Status::NOT_ENGAGED`].
    pub fn disengage(&mut self) {
        self.engaged = false;
    }

    /// Whether [`Self::engage`] was called (and not undone).
    pub fn is_engaged(&self) -> bool {
        self.engaged
    }

    /// The integrated joint reference `q_r` of controller 1 (the measured `q` of the last
    /// tick for controller 2; not kept by 3-8).
    pub fn q_r(&self) -> &SVector<T, N> {
        &self.vel.q_r
    }

    /// The joint velocity reference `qd_r` of the last tick (controllers 1-2).
    pub fn qd_r(&self) -> &SVector<T, N> {
        &self.vel.qd_r
    }

    fn reset_state(&mut self, q: &SVector<T, N>, qd: &SVector<T, N>) {
        // Only controllers 1-2 read the velocity state (an engaging tick of the others
        // saves its hundred bytes of stores).
        if self.kind.is_velocity_based() {
            self.vel = VelocityState::new(q, qd);
        }
        self.hhs = HhsState::new();
        self.restart = false;
    }

    fn fallback(
        &mut self,
        dynamics: &impl Dynamics<T, N>,
        data: &mut Data<T, N>,
        input: &TickInput<T, N>,
        mut status: Status,
    ) -> TickOutput<T, N, M> {
        if !status.contains(Status::NOT_ENGAGED) {
            self.restart = true;
        }
        let (tau, sat) = safe_torque(dynamics, data, &input.q, &input.qd, &self.config.joint.ksafe);
        if sat {
            status |= Status::SATURATED;
        }
        let detail = TaskDetail { error: TaskError::default(), reference: SVector::zeros() };
        TickOutput { tau, status, detail }
    }

    /// One control period: torques for the measured state and the desired task state.
    /// `dynamics` gives the kinematics and dynamics at the measured state (a [`rbd_dynamics::Model`]: the
    /// generic algorithms; or a robot's generated code, see [`Dynamics`]); `data` is its
    /// workspace, overwritten: afterwards it holds intermediate results (for controller 1
    /// the kinematics of `q_r`), nothing to rely on.
    pub fn tick<D: Dynamics<T, N>>(
        &mut self,
        dynamics: &D,
        data: &mut Data<T, N>,
        input: &TickInput<T, N>,
        dt: T,
    ) -> TickOutput<T, N, M> {
        self.tick_of::<0, D>(dynamics, data, input, dt)
    }

    /// [`Self::tick`] of controller `C` (SPEC number 1-8) fixed at compile time: firmware
    /// that runs one controller calls this, so the compiler drops the other seven laws.
    /// A controller of another kind gets an input fault (safe torque).
    pub fn tick_fixed<const C: u8>(
        &mut self,
        dynamics: &impl Dynamics<T, N>,
        data: &mut Data<T, N>,
        input: &TickInput<T, N>,
        dt: T,
    ) -> TickOutput<T, N, M> {
        const { assert!(C >= 1 && C <= 8, "controller number C must be 1-8") };
        self.tick_of::<C, _>(dynamics, data, input, dt)
    }

    /// The tick of controller `C`, or of [`Self::kind`] for `C = 0`.
    fn tick_of<const C: u8, D: Dynamics<T, N>>(
        &mut self,
        dynamics: &D,
        data: &mut Data<T, N>,
        input: &TickInput<T, N>,
        dt: T,
    ) -> TickOutput<T, N, M> {
        let model = dynamics.model();
        if C != 0 && C != self.kind.number() {
            return self.fallback(dynamics, data, input, Status::INPUT_FAULT);
        }
        let (q, qd) = (&input.q, &input.qd);
        let finite = |v: &SVector<T, N>| all_finite(v.as_slice());
        if !(dt.finite()
            && dt > T::zero()
            && finite(q)
            && finite(qd)
            && input.reference.is_valid(M == 6))
        {
            return self.fallback(dynamics, data, input, Status::INPUT_FAULT);
        }
        if !self.engaged {
            return self.fallback(dynamics, data, input, Status::NOT_ENGAGED);
        }
        let mut status = Status::OK;
        if self.restart {
            self.reset_state(q, qd);
            status |= Status::RESTARTED;
        }
        // Here rather than in `law`: the law's frame (the temporaries of every controller it
        // holds) is then not on the stack under `compute_all`, on an arm's generated code the
        // deepest call of a tick.
        dynamics.compute_all(data, q, qd);
        match self.law::<C, D>(dynamics, data, input, dt) {
            Some(LawOutput { mut tau, error, reference, damped }) if finite(&tau) => {
                if damped {
                    status |= Status::DAMPED;
                }
                if saturate(&mut tau, model.tau_max()) {
                    status |= Status::SATURATED;
                }
                TickOutput { tau, status, detail: TaskDetail { error, reference } }
            }
            _ => self.fallback(dynamics, data, input, status | Status::MODEL_FAULT),
        }
    }

    /// The control law of controller `C` (`C = 0`: [`Self::kind`]) on `data` holding the
    /// `compute_all` of the measured state; `None` on a model fault.
    fn law<const C: u8, D: Dynamics<T, N>>(
        &mut self,
        dynamics: &D,
        data: &mut Data<T, N>,
        input: &TickInput<T, N>,
        dt: T,
    ) -> Option<LawOutput<T, N, M>> {
        let (q, qd) = (&input.q, &input.qd);
        let kind = ControllerKind::from_number(C).unwrap_or(self.kind);
        let ws = &mut self.ws;
        let factor_mass = kind.inverts_mass() || self.config.mass_check == MassCheck::Always;
        if factor_mass && ws.mass.refactor(&data.M).is_err() {
            return None;
        }
        // `x * 0` is zero for finite `x` and NaN otherwise: one check of the sum. `J` is
        // checked by the factorisation of `J J^T` below (a non-finite entry makes a pivot
        // non-finite), `M` by its own when it was factored.
        let zero = |s: T, x: &T| s + *x * T::zero();
        let mass = if factor_mass { T::zero() } else { data.M.iter().fold(T::zero(), zero) };
        let sum = mass
            + data.nle.iter().fold(T::zero(), zero)
            + data.ee_bias.iter().fold(T::zero(), zero)
            + data.oX_ee.rot.iter().fold(T::zero(), zero)
            + data.oX_ee.trans.iter().fold(T::zero(), zero);
        if !sum.finite() {
            return None;
        }
        let cfg = &self.config;
        ws.J = top_rows(&data.J);
        gram_into(&ws.J, &mut ws.gram);
        if !ws.A.refactor(&ws.gram, &cfg.damping) {
            return None;
        }
        if kind.inverts_mass() && !ws.W.update(&ws.mass, &ws.J, &ws.A, &cfg.damping) {
            return None;
        }
        let error =
            TaskError::new(&Measured::from_data(data, qd), &input.reference, cfg.shortest_path);
        let d = &input.reference;
        use ControllerKind as K;
        let reference: SVector<T, M> = match kind {
            K::C1 | K::C2 => velocity_reference(d, &error, &cfg.vel),
            K::C3 => acceleration_reference(d, &error, &cfg.hhs),
            K::C4 | K::C5 | K::C6 | K::C7 | K::C8 => acceleration_reference(d, &error, &cfg.acc),
        };
        // `y = xdd_r - Jdot qd` of controllers 3-8.
        let y = reference - top_rows::<T, 6, M, 1>(&data.ee_bias);
        let ws = &self.ws;
        let damped = if kind.inverts_mass() { ws.W.B.is_damped() } else { ws.A.is_damped() };
        let mut x = LawInput {
            cfg,
            objective: Objective { null: &cfg.null, kind: self.objective, limits: &self.limits },
            dynamics,
            data,
            J: &ws.J,
            A: &ws.A,
            mass: &ws.mass,
            W: &ws.W,
            q,
            qd,
            dt,
            vel: &mut self.vel,
            hhs: &mut self.hhs,
        };
        // One shape for all eight: the law's input and its task reference (`xd_r` for 1-2,
        // `y` for 3-8).
        let tau = match kind {
            K::C1 => c1(&mut x, &reference),
            K::C2 => c2(&mut x, &reference),
            K::C3 => c3(&mut x, &y),
            K::C4 => c4(&mut x, &y),
            K::C5 => c5(&mut x, &y),
            K::C6 => c6(&mut x, &y),
            K::C7 => c7(&mut x, &y),
            K::C8 => c8(&mut x, &y),
        };
        Some(LawOutput { tau, error, reference, damped })
    }
}
