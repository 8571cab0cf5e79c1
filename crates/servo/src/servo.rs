//! One tick of the servo loop: read the sensors, check the frame, estimate the velocity, run
//! the control law, add the soft-limit torque, saturate, write the torques; keep the fault
//! state ([`crate::fault`] has the rules, as tables).
//!
//! In: a [`Sensors`] frame (`q`, N), the law's reference, optionally a [`Clock`]
//! ([`ServoLoop::tick_timed`]: overrun and frame-age checks). Out: torques (N, N m) written
//! to [`Actuators`], always finite and within `+-tau_max`, and a [`TickReport`]. The loop
//! owns the controller's model and workspace, the law and the velocity filter
//! ([`taskspace_control::Differentiator`]); it owns no hardware and allocates nothing.
use crate::config::{FaultConfig, ServoConfig, ServoConfigError};
use crate::fault::{next, Action, Event, Fault, FrameFault, ServoState};
use crate::flags::Flags;
use crate::law::ControlLaw;
use crate::limits::soft_limit_torque;
use crate::rate::rate_limit;
use fpu_real::{all_finite, clamp, Real};
use nalgebra::SVector;
use rbd_dynamics::safe::{gravity_and_damping, saturate};
use rbd_dynamics::{Data, Dynamics, Model};
use taskspace_control::{mass_matrix, Differentiator};
use taskspace_hal::{Actuators, Clock, SensorReading, Sensors};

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
/// [`Dynamics`]).
pub struct ServoLoop<
    T: Real,
    const N: usize,
    L: ControlLaw<T, N, D>,
    D: Dynamics<T, N> = Model<T, N>,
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
    last_sequence: Option<u32>,
    last_timestamp: Option<u64>,
    last_start: Option<u64>,
    /// Ticks since the last accepted frame (0: the previous tick's frame was accepted).
    since_good: u32,
    /// Late or long ticks in a row.
    overruns: u32,
    /// Ticks spent in `Faulted`.
    fault_ticks: u32,
    /// The last fresh reading per joint and how many fresh frames in a row repeated it.
    last_q: SVector<T, N>,
    repeats: [u32; N],
    /// The last accepted posture (the watchdog's hold without a frame).
    last_good_q: Option<SVector<T, N>>,
    /// Ticks spent in `Watchdog`.
    watch_ticks: u32,
    /// Whether a command was written since `new` or `reset` (else engaging starts the
    /// torque-rate limit from the measured torque).
    commanded: bool,
}

impl<T: Real, const N: usize, L: ControlLaw<T, N, D>, D: Dynamics<T, N>> ServoLoop<T, N, L, D> {
    /// A loop in [`ServoState::Init`], or the error of [`ServoConfig::validate`]: an invalid
    /// configuration builds no loop.
    pub fn new(model: D, law: L, config: ServoConfig<T, N>) -> Result<Self, ServoConfigError> {
        config.validate()?;
        let mut data = Data::new();
        // Joint inertias at the posture nearest zero within the limits.
        let m = model.model();
        let q_mid = SVector::<T, N>::from_fn(|i, _| clamp(T::zero(), m.q_min()[i], m.q_max()[i]));
        let m = mass_matrix(&model, &mut data, &q_mid).diagonal();
        let faults = FaultConfig::new(config.dt, &m, &law.joint_damping());
        Ok(Self {
            model,
            data,
            law,
            estimator: Differentiator::new(),
            config,
            faults,
            state: ServoState::Init,
            last_tau: SVector::zeros(),
            last_sequence: None,
            last_timestamp: None,
            last_start: None,
            since_good: 0,
            overruns: 0,
            fault_ticks: 0,
            last_q: SVector::zeros(),
            repeats: [0; N],
            last_good_q: None,
            watch_ticks: 0,
            commanded: false,
        })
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
    /// the law keeps its state.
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

    /// Clears a latched fault (the event `Reset` of [`crate::fault`]): the next valid frame
    /// re-engages the law from scratch.
    pub fn reset(&mut self) {
        self.on(Event::Reset);
        self.last_tau = SVector::zeros();
        self.last_sequence = None;
        self.last_timestamp = None;
        self.since_good = 0;
        self.overruns = 0;
        self.fault_ticks = 0;
        self.repeats = [0; N];
        self.last_good_q = None;
        self.watch_ticks = 0;
        self.commanded = false;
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

    /// Checks a frame; `Ok(q)` when it may be used. `now`: the tick start, with a clock.
    fn check(
        &mut self,
        frame: &SensorReading<T, N>,
        now: Option<u64>,
    ) -> Result<SVector<T, N>, FrameFault> {
        if self.last_sequence == Some(frame.sequence)
            || self.last_timestamp.is_some_and(|t| frame.timestamp_us < t)
        {
            return Err(FrameFault::Stale);
        }
        if let Some(now) = now {
            let age = seconds::<T>(now.saturating_sub(frame.timestamp_us));
            if age > self.faults.max_age {
                return Err(FrameFault::Stale);
            }
        }
        let m = self.model.model();
        let margin = self.config.limit_margin;
        for i in 0..N {
            let q = frame.q[i];
            if !frame.valid[i] {
                return Err(FrameFault::Invalid(i));
            }
            if !q.finite() {
                return Err(FrameFault::NonFinite(i));
            }
            if !(q >= m.q_min()[i] - margin && q <= m.q_max()[i] + margin) {
                return Err(FrameFault::OutOfRange(i));
            }
        }
        let q = SVector::from(frame.q);
        if self.faults.stuck_frames > 0 {
            let mut stuck = None;
            let limit = self.faults.stuck_frames - 1;
            for i in 0..N {
                if repeated(q[i], self.last_q[i], &mut self.repeats[i], limit) && stuck.is_none() {
                    stuck = Some(i);
                }
            }
            self.last_q = q;
            if let Some(i) = stuck {
                return Err(FrameFault::Stuck(i));
            }
        }
        Ok(q)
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
        let dt = self.config.dt;
        let start = clock.map(|c| c.now_us());
        let mut interval = None;
        if let (Some(s), Some(p)) = (start, self.last_start) {
            let period = seconds::<T>(s.saturating_sub(p));
            if !(period <= dt + self.faults.overrun_tolerance) {
                report.flags.insert(Flags::OVERRUN);
            }
            interval = Some(period);
        }
        self.last_start = start.or(self.last_start);
        let checked = match sensors.read() {
            Ok(frame) => self.check(&frame, start).map(|q| (q, frame)),
            Err(e) => Err(FrameFault::Read(e)),
        };
        let measured = match &checked {
            Ok((_, f)) if f.has_torque => Some(SVector::from(f.tau_measured)),
            _ => None,
        };
        let accepted = match checked {
            Ok((q, frame)) => {
                let advance = self.last_sequence.map_or(1, |s| frame.sequence.wrapping_sub(s));
                if advance > self.since_good.saturating_add(1) {
                    report.flags.insert(Flags::DROPPED);
                }
                // Time since the last accepted frame: from the timestamps with a clock,
                // else the gap in ticks (a degraded spell included).
                let gap = dt * T::from_count(self.since_good.saturating_add(1));
                let h = match (start, self.last_timestamp) {
                    (Some(_), Some(t)) if frame.timestamp_us > t => seconds(frame.timestamp_us - t),
                    _ if report.flags.contains(Flags::OVERRUN) => interval.unwrap_or(gap),
                    _ => gap,
                };
                self.last_sequence = Some(frame.sequence);
                self.last_timestamp = Some(frame.timestamp_us);
                self.since_good = 0;
                Ok((q, h))
            }
            Err(reason) => {
                report.flags.insert(reason.flag());
                self.since_good = self.since_good.saturating_add(1);
                Err(reason)
            }
        };
        if let ServoState::Faulted(_) = self.state {
            self.fault_ticks = self.fault_ticks.saturating_add(1);
        }
        if let ServoState::Watchdog { .. } = self.state {
            self.watch_ticks = self.watch_ticks.saturating_add(1);
        }
        let event = self.frame_event(&accepted);
        let tau = match (self.on(event), accepted) {
            (action @ (Action::Engage | Action::Control), Ok((q, h))) => {
                if action == Action::Engage {
                    self.estimator.reset_at_rest(&q);
                    self.law.engage(&self.model, &mut self.data, &q);
                    if let (false, Some(m)) = (self.commanded, measured) {
                        self.last_tau = finite_or_zero(m);
                    }
                }
                self.last_good_q = Some(q);
                let qd = self.estimator.update(&q, h, self.config.velocity_cutoff_hz);
                self.control(&q, &qd, reference, &mut report)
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
                self.hold(state.as_ref(), &mut report)
            }
            (Action::Repeat, _) => {
                report.output = Output::Repeat;
                self.last_tau
            }
            _ => SVector::zeros(),
        };
        let tau = finite_or_zero(tau);
        self.last_tau = match self.faults.torque_rate {
            Some(rate) => {
                let (limited, any) = rate_limit(&tau, &self.last_tau, &(rate * dt));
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
        let written = actuators.write(&self.last_tau.into());
        if let Some(c) = clock {
            let end = c.now_us();
            if let Some(s) = start {
                if !(seconds::<T>(end.saturating_sub(s)) <= self.faults.budget) {
                    report.flags.insert(Flags::OVERRUN);
                }
            }
        }
        if report.flags.contains(Flags::OVERRUN) {
            self.overruns = self.overruns.saturating_add(1);
            if self.overruns > self.faults.max_overruns {
                self.on(Event::Overruns);
            }
        } else {
            self.overruns = 0;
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

    /// The frame's event (module docs of [`crate::fault`]): the `max_missed` rule, or with
    /// the watchdog its time, run and hold limit.
    fn frame_event(&self, accepted: &Result<(SVector<T, N>, T), FrameFault>) -> Event {
        let watching = matches!(self.state, ServoState::Watchdog { .. });
        let Some(w) = self.faults.watchdog else {
            return match accepted {
                Ok(_) => Event::Frame,
                Err(r) if self.since_good > self.config.max_missed => Event::Lost(*r),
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
            (Err(_), _) if !(dt * T::from_count(self.since_good) < w.time) => Event::Silent,
            (Err(r), _) => Event::Rejected(*r),
        }
    }

    /// Runs the law on an accepted frame; the torque to write.
    fn control(
        &mut self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        reference: &L::Reference,
        report: &mut TickReport<L::Status, N>,
    ) -> SVector<T, N> {
        let dt = self.config.dt;
        let (raw, status) = self.law.tick(&self.model, &mut self.data, q, qd, reference, dt);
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

    /// Clamps to `+-tau_max` ([`rbd_dynamics::safe::saturate`]), marking the joints at or
    /// clipped to their limit.
    fn saturate(
        &self,
        raw: &SVector<T, N>,
        report: &mut TickReport<L::Status, N>,
    ) -> SVector<T, N> {
        let mut tau = *raw;
        report.saturated = saturate(&mut tau, &self.config.tau_max);
        if report.saturated.iter().any(|&s| s) {
            report.flags.insert(Flags::SATURATED);
        }
        tau
    }
}
/// Microseconds as seconds.
fn seconds<T: Real>(us: u64) -> T {
    // Saturated at u32::MAX us (71 min), far beyond every limit it is compared with, so the
    // conversion stays a single FPU instruction.
    T::from_count(u32::try_from(us).unwrap_or(u32::MAX)) * T::c(1e-6)
}

/// Counts a fresh reading `q` of a joint into `repeats` (the readings in a row bit-identical
/// to the previous `last`); whether the count reached `limit`. Out of line: one copy for all
/// joints in firmware (flash), a call per joint, and only with the stuck-encoder check on.
#[inline(never)]
fn repeated<T: Real>(q: T, last: T, repeats: &mut u32, limit: u32) -> bool {
    *repeats = if q == last { repeats.saturating_add(1) } else { 0 };
    *repeats >= limit
}

/// `tau` with every non-finite entry replaced by zero.
fn finite_or_zero<T: Real, const N: usize>(tau: SVector<T, N>) -> SVector<T, N> {
    tau.map(|x| if x.finite() { x } else { T::zero() })
}
