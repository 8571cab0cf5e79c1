//! One tick of the servo loop: read the sensors, check the frame, estimate the velocity, run
//! the control law, add the soft-limit torque, saturate, write the torques; keep the fault
//! state ([`crate::fault`] has the rules, as tables).
//!
//! In: a [`Sensors`] frame (`q`, N), the law's reference, optionally a [`Clock`]
//! ([`ServoLoop::tick_timed`]: overrun and frame-age checks). Out: torques (N, N m) written
//! to [`Actuators`], always finite and within `+-tau_max` of the law's model, and a
//! [`TickReport`]. The loop owns the controller's model and workspace, the law and the
//! velocity filter ([`fpu_real::Differentiator`]); it owns no hardware and allocates
//! nothing. The bookkeeping of a tick has its own types, in their own modules: its timing
//! (`timing`: late starts, the compute budget, the run of overruns) and the acceptance of
//! its frame (`accept`: the checks, dropped frames, the time since the last accepted one).
//! The stages are `#[inline(always)]`, so that the tick stays one function in firmware: out
//! of line, the stages' results pass through memory (measured: some 15 instructions and
//! 60 bytes of stack more per tick).
use crate::accept::{Accepted, Frame, FrameGate};
use crate::collision::Reaction;
use crate::config::{FaultConfig, ServoConfig, ServoConfigError};
use crate::contact::{ContactMonitor, NoContact};
use crate::fault::{next, Action, Event, Fault, ServoState};
use crate::flags::Flags;
use crate::limits::soft_limit_torque;
use crate::link::LinkMonitor;
use crate::rate::rate_limit;
use crate::timing::Timing;
use fpu_real::{all_finite, clamp, Differentiator, Real};
use nalgebra::SVector;
use rbd_dynamics::safe::{gravity_and_damping, saturate};
use rbd_dynamics::{mass_matrix, Data, Dynamics, Model};
use taskspace_hal::{ActuatorError, Actuators, Clock, Sensors};
use taskspace_law::{ControlLaw, TickInput};

/// Which torque the loop wrote in a tick.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Output {
    /// Zero (before the first frame, after a sensor or actuator fault, after the hold).
    #[default]
    Off,
    /// The law's torque of this tick (plus the soft-limit torque), saturated.
    Law,
    /// The last command, repeated over a rejected frame.
    Repeat,
    /// The fault hold: joint damping, with gravity compensation unless the model failed.
    Hold,
}

/// What one tick did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickReport<S, const N: usize> {
    /// The loop's state after the tick.
    pub state: ServoState,
    /// The law's status, when it ran this tick.
    pub law: Option<S>,
    /// Joints whose command was at or clipped to the saturation limit.
    pub saturated: [bool; N],
    /// What was detected this tick.
    pub flags: Flags,
    /// Which torque was written.
    pub output: Output,
}

/// The clock of [`ServoLoop::tick`]: none.
struct NoClock;

impl Clock for NoClock {
    fn now_us(&self) -> u64 {
        0
    }
}

/// The servo loop around a control law `L`, whose kinematics and dynamics come from `D`: the
/// generic algorithms on a [`Model`] (the default), or a robot's generated code (see
/// [`Dynamics`]); collision detection by the monitor `K` ([`crate::contact`]; the default,
/// [`NoContact`], has none).
pub struct ServoLoop<
    T: Real,
    const N: usize,
    L: ControlLaw<T, N, D>,
    D: Dynamics<T, N> = Model<T, N>,
    K: ContactMonitor<T, N> = NoContact,
> {
    /// The controller's model (identified, perturbed or true).
    model: D,
    /// The controller's workspace.
    data: Data<T, N>,
    law: L,
    config: ServoConfig<T, N>,
    /// Fault-model parameters (defaults from [`FaultConfig::new`] with the law's damping).
    faults: FaultConfig<T, N>,
    /// The joint velocity estimate (SPEC sec. 6), at [`ServoConfig::velocity_cutoff_hz`].
    estimator: Differentiator<T, N, 1>,
    state: ServoState,
    last_tau: SVector<T, N>,
    /// Frame acceptance: sequence, timestamp, ticks since the last accepted frame, the
    /// stuck-encoder counts.
    gate: FrameGate<T, N>,
    /// The last tick start and the run of late or long ticks.
    timing: Timing,
    /// Ticks spent in `Faulted`.
    fault_ticks: u32,
    /// The last accepted posture (the watchdog's hold without a frame).
    last_good_q: Option<SVector<T, N>>,
    /// Ticks spent in `Watchdog`.
    watch_ticks: u32,
    /// Whether a command was written since `new` or `reset` (else engaging starts the
    /// torque-rate limit from the measured torque).
    commanded: bool,
    /// The link-quality monitor's window ([`FaultConfig::link_quality`]).
    link: LinkMonitor,
    /// Collision detection and the posture its reaction holds.
    contact: K,
}

impl<T: Real, const N: usize, L: ControlLaw<T, N, D>, D: Dynamics<T, N>> ServoLoop<T, N, L, D> {
    /// A loop in [`ServoState::Init`], or the error of [`ServoConfig::validate`] against the
    /// law's model: an invalid configuration builds no loop. No collision monitor
    /// ([`Self::with_contact`] adds one).
    pub fn new(model: D, law: L, config: ServoConfig<T, N>) -> Result<Self, ServoConfigError> {
        config.validate(model.model())?;
        let mut data = Data::new();
        // Joint inertias at the posture nearest zero within the limits.
        let m = model.model();
        let q_mid = SVector::<T, N>::from_fn(|i, _| clamp(T::zero(), m.q_min()[i], m.q_max()[i]));
        let m = mass_matrix(&model, &mut data, &q_mid).diagonal();
        let faults = FaultConfig::new(config.dt, &m, &law.joint_damping());
        let faults = match law.soft_limit() {
            Some(limit) => faults.with_soft_limit(&limit),
            None => faults,
        };
        Ok(Self {
            model,
            data,
            law,
            estimator: Differentiator::new(),
            config,
            faults,
            state: ServoState::Init,
            last_tau: SVector::zeros(),
            gate: FrameGate::new(),
            timing: Timing::default(),
            fault_ticks: 0,
            last_good_q: None,
            watch_ticks: 0,
            commanded: false,
            link: LinkMonitor::default(),
            contact: NoContact,
        })
    }

    /// The same loop with the collision monitor `contact` ([`Self::set_contact`]'s check).
    pub fn with_contact<K: ContactMonitor<T, N>>(
        self,
        contact: K,
    ) -> Result<ServoLoop<T, N, L, D, K>, ServoConfigError> {
        if contact.period().is_some_and(|p| p != self.config.dt) {
            return Err(ServoConfigError::CollisionPeriod);
        }
        Ok(ServoLoop {
            model: self.model,
            data: self.data,
            law: self.law,
            config: self.config,
            faults: self.faults,
            estimator: self.estimator,
            state: self.state,
            last_tau: self.last_tau,
            gate: self.gate,
            timing: self.timing,
            fault_ticks: self.fault_ticks,
            last_good_q: self.last_good_q,
            watch_ticks: self.watch_ticks,
            commanded: self.commanded,
            link: self.link,
            contact,
        })
    }
}

impl<
        T: Real,
        const N: usize,
        L: ControlLaw<T, N, D>,
        D: Dynamics<T, N>,
        K: ContactMonitor<T, N>,
    > ServoLoop<T, N, L, D, K>
{
    /// The collision monitor.
    pub fn contact(&self) -> &K {
        &self.contact
    }

    /// Replaces the collision monitor (between ticks; it starts when the law next engages,
    /// or at once on a running loop), refused if its period is not the loop's.
    pub fn set_contact(&mut self, contact: K) -> Result<(), ServoConfigError> {
        if contact.period().is_some_and(|p| p != self.config.dt) {
            return Err(ServoConfigError::CollisionPeriod);
        }
        self.contact = contact;
        Ok(())
    }

    /// The current state.
    pub fn state(&self) -> ServoState {
        self.state
    }

    /// The current velocity estimate.
    pub fn velocity(&self) -> SVector<T, N> {
        *self.estimator.value()
    }

    /// The controller's model.
    pub fn model(&self) -> &Model<T, N> {
        self.model.model()
    }

    /// The controller's kinematics and dynamics.
    pub fn dynamics(&self) -> &D {
        &self.model
    }

    /// Replaces the controller's model (e.g. a re-identified one, or a fault injection);
    /// the law keeps its state. The loop saturates to the new model's torque limits, the
    /// ones the law saturates to.
    pub fn set_model(&mut self, model: D) {
        self.model = model;
    }

    /// The dynamics with the loop's workspace, for computations between ticks that should
    /// not need a second workspace (firmware RAM); the workspace is overwritten.
    pub fn model_and_workspace(&mut self) -> (&D, &mut Data<T, N>) {
        (&self.model, &mut self.data)
    }

    /// The control law.
    pub fn law(&self) -> &L {
        &self.law
    }

    /// The control law, to change its settings between ticks.
    pub fn law_mut(&mut self) -> &mut L {
        &mut self.law
    }

    /// The loop's configuration.
    pub fn config(&self) -> &ServoConfig<T, N> {
        &self.config
    }

    /// The fault-model parameters.
    pub fn faults(&self) -> &FaultConfig<T, N> {
        &self.faults
    }

    /// Replaces the fault-model parameters.
    pub fn set_faults(&mut self, faults: FaultConfig<T, N>) {
        self.faults = faults;
    }

    /// The torque the drives report applying (N m), for this tick's torque-rate limit: it
    /// steps from this torque instead of the last command, so a command the drives lost or
    /// refused does not make the next one a larger step at the actuator, and engaging
    /// starts from it (not from the measured torque). Non-finite entries keep the last
    /// command.
    pub fn set_applied(&mut self, tau: &[T; N]) {
        for (last, t) in self.last_tau.iter_mut().zip(tau.iter()) {
            if t.finite() {
                *last = *t;
            }
        }
        self.commanded = true;
    }

    /// Clears a latched fault (the event `Reset` of [`crate::fault`]): the next valid frame
    /// re-engages the law from scratch.
    pub fn reset(&mut self) {
        self.on(Event::Reset);
        self.last_tau = SVector::zeros();
        self.gate.reset();
        self.timing.reset();
        self.fault_ticks = 0;
        self.last_good_q = None;
        self.watch_ticks = 0;
        self.commanded = false;
        self.link = LinkMonitor::default();
    }

    /// Feeds `event` to the state machine; the action to take. Entering a fault (or
    /// another one) restarts the hold clock.
    fn on(&mut self, event: Event) -> Action {
        let (state, action) = next(self.state, event);
        if matches!(state, ServoState::Faulted(_)) && state != self.state {
            self.fault_ticks = 0;
        }
        let watching = |s: ServoState| matches!(s, ServoState::Watchdog { .. });
        if watching(state) && !watching(self.state) {
            self.watch_ticks = 0;
        }
        self.state = state;
        action
    }

    /// One servo tick without a clock (no overrun or frame-age checks).
    pub fn tick<S: Sensors<T, N>, A: Actuators<T, N>>(
        &mut self,
        sensors: &mut S,
        actuators: &mut A,
        reference: &L::Reference,
    ) -> TickReport<L::Status, N> {
        self.step(sensors, actuators, None::<&NoClock>, reference)
    }

    /// One servo tick timed by `clock`: read at the start (lateness since the previous
    /// tick, frame age) and after the write (compute time).
    pub fn tick_timed<S: Sensors<T, N>, A: Actuators<T, N>, C: Clock>(
        &mut self,
        sensors: &mut S,
        actuators: &mut A,
        clock: &C,
        reference: &L::Reference,
    ) -> TickReport<L::Status, N> {
        self.step(sensors, actuators, Some(clock), reference)
    }

    /// The stages of a tick: timing of the start, frame acceptance, the state machine's
    /// action and its torque, the written command, timing of the end.
    fn step<S: Sensors<T, N>, A: Actuators<T, N>, C: Clock>(
        &mut self,
        sensors: &mut S,
        actuators: &mut A,
        clock: Option<&C>,
        reference: &L::Reference,
    ) -> TickReport<L::Status, N> {
        let mut report = TickReport {
            state: self.state,
            law: None,
            saturated: [false; N],
            flags: Flags::NONE,
            output: Output::Off,
        };
        let (dt, tolerance) = (self.config.dt, self.faults.overrun_tolerance);
        let start = self.timing.start(clock.map(|c| c.now_us()), dt, tolerance);
        if start.late.is_some() {
            report.flags.insert(Flags::OVERRUN);
        }
        let (model, margin) = (self.model.model(), self.config.limit_margin);
        let frame = self.gate.accept(
            sensors.read(),
            &start,
            model,
            margin,
            &self.faults,
            dt,
            &mut report.flags,
        );
        self.count_state_ticks();
        let poor = self.link_poor(frame.accepted.is_ok(), &mut report.flags);
        let event = match (poor, self.frame_event(&frame.accepted)) {
            (true, Event::Recovered) => Event::Frame,
            (true, Event::Frame) if !matches!(self.state, ServoState::Watchdog { .. }) => {
                Event::Silent
            }
            (_, e) => e,
        };
        let action = self.on(event);
        let tau = self.dispatch(action, frame, reference, &mut report);
        let written = self.write(&tau, actuators, &mut report);
        let end = clock.map(|c| c.now_us());
        if Timing::over_budget(&start, end, self.faults.budget) {
            report.flags.insert(Flags::OVERRUN);
        }
        if self.timing.count(report.flags.contains(Flags::OVERRUN), self.faults.max_overruns) {
            self.on(Event::Overruns);
        }
        if let Err(e) = written {
            report.flags.insert(Flags::ACTUATOR);
            self.on(Event::WriteFailed(e));
            self.last_tau = SVector::zeros();
            report.output = Output::Off;
            let _ = actuators.write(&[T::zero(); N]);
        }
        report.state = self.state;
        report
    }

    /// The link-quality monitor's verdict on this tick's frame (off without a watchdog);
    /// while poor, an accepted frame restarts the hold time.
    #[inline(always)]
    fn link_poor(&mut self, good: bool, flags: &mut Flags) -> bool {
        let (Some(q), Some(_)) = (self.faults.link_quality, self.faults.watchdog) else {
            return false;
        };
        let poor = self.link.record(good, &q);
        if poor {
            flags.insert(Flags::LINK_POOR);
            if good {
                self.watch_ticks = 0;
            }
        }
        poor
    }

    /// Counts the tick into the time spent in `Faulted` (the hold time) and in `Watchdog`.
    #[inline(always)]
    fn count_state_ticks(&mut self) {
        if let ServoState::Faulted(_) = self.state {
            self.fault_ticks = self.fault_ticks.saturating_add(1);
        }
        if let ServoState::Watchdog { .. } = self.state {
            self.watch_ticks = self.watch_ticks.saturating_add(1);
        }
    }

    /// The torque of the state machine's `action` on the tick's frame: the law's (engaging
    /// it first), the hold's, the last command repeated, or zero.
    #[inline(always)]
    fn dispatch(
        &mut self,
        action: Action,
        frame: Frame<T, N>,
        reference: &L::Reference,
        report: &mut TickReport<L::Status, N>,
    ) -> SVector<T, N> {
        if K::ENABLED && !matches!(action, Action::Engage | Action::Control) {
            self.contact.gap();
        }
        match (action, frame.accepted) {
            (Action::Engage | Action::Control, Ok((q, h))) => {
                if action == Action::Engage {
                    // Engaged at rest: the estimate restarts at `q` with zero velocity (a
                    // constant, so a law's checks of it fold away).
                    self.estimator.reset_at_rest(&q);
                    self.law.engage(&q, &SVector::zeros());
                    if let (false, Some(m)) = (self.commanded, frame.measured) {
                        self.last_tau = finite_or_zero(m);
                    }
                }
                self.last_good_q = Some(q);
                let qd = self.estimator.update(&q, h, self.config.velocity_cutoff_hz);
                if let Some(tau) = self.watch(action, &q, &qd, h, frame.measured, report) {
                    return tau;
                }
                self.control(&TickInput { q, qd, reference: *reference }, report)
            }
            (Action::Hold, good) => {
                let state = match good {
                    Ok((q, h)) => {
                        self.last_good_q = Some(q);
                        Some((q, self.estimator.update(&q, h, self.config.velocity_cutoff_hz)))
                    }
                    // The watchdog's hold without a frame: the last posture, no velocity.
                    Err(_) => self.last_good_q.map(|q| (q, SVector::zeros())),
                };
                self.hold(state.as_ref(), report)
            }
            (Action::Repeat, _) => {
                report.output = Output::Repeat;
                self.last_tau
            }
            _ => SVector::zeros(),
        }
    }

    /// Writes `tau` (non-finite entries zeroed), limited in rate; the write's result.
    #[inline(always)]
    fn write<A: Actuators<T, N>>(
        &mut self,
        tau: &SVector<T, N>,
        actuators: &mut A,
        report: &mut TickReport<L::Status, N>,
    ) -> Result<(), ActuatorError> {
        let tau = self.reaction_rate(&finite_or_zero(*tau), report);
        self.last_tau = match self.faults.torque_rate {
            Some(rate) => {
                let (limited, any) = rate_limit(&tau, &self.last_tau, &(rate * self.config.dt));
                if any {
                    report.flags.insert(Flags::RATE_LIMITED);
                }
                limited
            }
            None => tau,
        };
        if let ServoState::Watchdog { .. } = self.state {
            report.flags.insert(Flags::WATCHDOG);
        }
        self.commanded = true;
        actuators.write(&self.last_tau.into())
    }

    /// The frame's event (module docs of [`crate::fault`]): the `max_missed` rule, or with
    /// the watchdog its time, run and hold limit.
    fn frame_event(&self, accepted: &Accepted<T, N>) -> Event {
        let watching = matches!(self.state, ServoState::Watchdog { .. });
        let since_good = self.gate.since_good();
        let Some(w) = self.faults.watchdog else {
            return match accepted {
                Ok(_) => Event::Frame,
                Err(r) if since_good > self.config.max_missed => Event::Lost(*r),
                Err(r) => Event::Rejected(*r),
            };
        };
        let dt = self.config.dt;
        match (accepted, self.state) {
            (Ok(_), ServoState::Watchdog { good })
                if good.saturating_add(1) >= w.recovery_frames =>
            {
                Event::Recovered
            }
            (Ok(_), _) => Event::Frame,
            (Err(r), _)
                if watching && !(dt * T::from_count(self.watch_ticks) < self.faults.hold_time) =>
            {
                Event::Lost(*r)
            }
            (Err(_), _) if !(dt * T::from_count(since_good) < w.time) => Event::Silent,
            (Err(r), _) => Event::Rejected(*r),
        }
    }

    /// Runs the law on an accepted frame; the torque to write.
    fn control(
        &mut self,
        input: &TickInput<T, N, L::Reference>,
        report: &mut TickReport<L::Status, N>,
    ) -> SVector<T, N> {
        let out = self.law.tick(&self.model, &mut self.data, input, self.config.dt);
        let (q, qd) = (&input.q, &input.qd);
        let (raw, status) = (out.tau, out.status);
        report.law = Some(status);
        if L::damped(&status) {
            report.flags.insert(Flags::DAMPED);
        }
        let event = if L::healthy(&status) && all_finite(raw.as_slice()) {
            Event::Healthy
        } else if L::model_fault(&status) {
            report.flags.insert(Flags::MODEL_FAULT);
            Event::ModelFault
        } else {
            report.flags.insert(Flags::LAW_FAULT);
            Event::LawFault
        };
        match self.on(event) {
            Action::Apply => {}
            Action::Hold => return self.hold(Some(&(*q, *qd)), report),
            _ => return SVector::zeros(),
        }
        let f = &self.faults;
        let (limit, inside) = soft_limit_torque(
            q,
            qd,
            self.model.model().q_min(),
            self.model.model().q_max(),
            f.limit_zone,
            &f.limit_stiffness,
            &f.limit_damping,
        );
        if inside {
            report.flags.insert(Flags::JOINT_LIMIT);
        }
        report.output = Output::Law;
        self.saturate(&(raw + limit), report)
    }

    /// The fault hold of the current state (module table of [`crate::fault`]): on a good
    /// frame within the hold time, zero otherwise.
    fn hold(
        &mut self,
        state: Option<&(SVector<T, N>, SVector<T, N>)>,
        report: &mut TickReport<L::Status, N>,
    ) -> SVector<T, N> {
        let (gravity, ticks) = match self.state {
            ServoState::Faulted(Fault::Model) => (false, self.fault_ticks),
            ServoState::Faulted(Fault::Controller | Fault::Overrun) => (true, self.fault_ticks),
            ServoState::Faulted(Fault::Collision) if K::ENABLED => {
                return self.react(state, report)
            }
            // The watchdog ends its own hold (`Lost`).
            ServoState::Watchdog { .. } => (true, 0),
            _ => return SVector::zeros(),
        };
        let elapsed = self.config.dt * T::from_count(ticks);
        let D = self.faults.damping;
        let (Some((q, qd)), true) = (state, elapsed < self.faults.hold_time) else {
            return SVector::zeros();
        };
        if D.iter().all(|d| *d == T::zero()) {
            return SVector::zeros();
        }
        let tau = gravity_and_damping(&self.model, &mut self.data, q, qd, &D, gravity);
        report.output = Output::Hold;
        self.saturate(&tau, report)
    }

    /// The collision monitor's period on an accepted frame (engaging restarts it, and it
    /// starts on the next one): on a
    /// detection the flag, the event `Collision` and, when the machine holds, the reaction's
    /// torque instead of the law's. `tau` of the period just ended: the frame's load-cell
    /// torques, else the last command.
    #[inline(always)]
    fn watch(
        &mut self,
        action: Action,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        h: T,
        measured: Option<SVector<T, N>>,
        report: &mut TickReport<L::Status, N>,
    ) -> Option<SVector<T, N>> {
        if !K::ENABLED {
            return None;
        }
        if action == Action::Engage {
            // The estimate restarts at rest whatever the arm does: its momentum is known
            // from the next tick's velocity on.
            self.contact.engage();
            return None;
        }
        let tau = measured.map_or(self.last_tau, finite_or_zero);
        self.contact.update(self.model.model(), &mut self.data, q, qd, &tau, h)?;
        report.flags.insert(Flags::COLLISION);
        match self.on(Event::Collision) {
            Action::Hold => Some(self.react(Some(&(*q, *qd)), report)),
            _ => None,
        }
    }

    /// The collision reaction ([`crate::collision`]), saturated; zero without a posture.
    fn react(
        &mut self,
        state: Option<&(SVector<T, N>, SVector<T, N>)>,
        report: &mut TickReport<L::Status, N>,
    ) -> SVector<T, N> {
        let (Some((q, qd)), Some((reaction, q_hit, _))) = (state, self.contact.reaction()) else {
            return SVector::zeros();
        };
        let (reaction, q_hit, f) = (reaction, *q_hit, &self.faults);
        let tau = match reaction {
            Reaction::Compliant => {
                gravity_and_damping(&self.model, &mut self.data, q, qd, &f.damping, true)
            }
            Reaction::Stop => {
                let hold = f.limit_stiffness.component_mul(&(q_hit - q));
                gravity_and_damping(&self.model, &mut self.data, q, qd, &f.limit_damping, true)
                    + hold
            }
        };
        report.output = Output::Hold;
        self.saturate(&tau, report)
    }

    /// `tau` limited to the collision reaction's torque rate while it reacts.
    #[inline(always)]
    fn reaction_rate(
        &self,
        tau: &SVector<T, N>,
        report: &mut TickReport<L::Status, N>,
    ) -> SVector<T, N> {
        if !K::ENABLED {
            return *tau;
        }
        let reacting = self.state == ServoState::Faulted(Fault::Collision);
        match self.contact.reaction() {
            Some((_, _, rate)) if reacting => {
                let (limited, any) = rate_limit(tau, &self.last_tau, &(rate * self.config.dt));
                if any {
                    report.flags.insert(Flags::RATE_LIMITED);
                }
                limited
            }
            _ => *tau,
        }
    }

    /// Clamps to `+-tau_max` of the law's model ([`rbd_dynamics::safe::saturate`]; the
    /// limits the law saturates to, which [`ServoConfig::tau_max`] was checked against),
    /// marking the joints at or clipped to their limit.
    fn saturate(
        &self,
        raw: &SVector<T, N>,
        report: &mut TickReport<L::Status, N>,
    ) -> SVector<T, N> {
        let mut tau = *raw;
        report.saturated = saturate(&mut tau, self.model.model().tau_max());
        if report.saturated.iter().any(|&s| s) {
            report.flags.insert(Flags::SATURATED);
        }
        tau
    }
}

/// `tau` with every non-finite entry replaced by zero.
fn finite_or_zero<T: Real, const N: usize>(tau: SVector<T, N>) -> SVector<T, N> {
    tau.map(|x| if x.finite() { x } else { T::zero() })
}
