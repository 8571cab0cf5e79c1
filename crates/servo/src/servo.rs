//! One tick of the servo loop: read the sensors, check the frame, estimate the velocity, run
//! the control law, add the soft-limit torque, saturate, write the torques; keep the fault
//! state ([`crate::fault`] has the rules, as tables).
//!
//! In: a [`Sensors`] frame (`q`, N), the law's reference, optionally a [`Clock`]
//! ([`ServoLoop::tick_timed`]: overrun and frame-age checks). Out: torques (N, N m) written
//! to [`Actuators`], always finite and within `+-tau_max`, and a [`TickReport`]. The loop
//! owns the controller's model and workspace, the law and the estimator; it owns no
//! hardware and allocates nothing.
use crate::estimator::VelocityEstimator;
use crate::fault::{Fault, FaultConfig, Flags, FrameFault, Output, ServoState};
use crate::law::ControlLaw;
use crate::limits::soft_limit_torque;
use fpu_real::{clamp, Real};
use nalgebra::SVector;
use rbd_dynamics::{crba, Data, Model};
use taskspace_control::safe::gravity_and_damping;
use taskspace_hal::{Actuators, Clock, SensorFrame, Sensors};

/// Configuration of the loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoConfig<T: Real, const N: usize> {
    /// Servo period (s).
    pub dt: T,
    /// Cut-off of the velocity low-pass (Hz); `<= 0` disables it.
    pub velocity_cutoff_hz: T,
    /// Torque saturation per joint (N m), applied after the law; a limit that is not a
    /// positive finite number gives zero torque on that joint.
    pub tau_max: SVector<T, N>,
    /// How far past its limits a measured position may be before the frame is rejected
    /// (rad); a sensor reading far outside the mechanical range is a sensor fault.
    pub limit_margin: T,
    /// Bad frames tolerated in a row before the loop faults.
    pub max_missed: u32,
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

/// The servo loop around a control law `L`.
pub struct ServoLoop<T: Real, const N: usize, L: ControlLaw<T, N>> {
    /// The controller's model (identified, perturbed or true).
    pub model: Model<T, N>,
    /// The controller's workspace.
    pub data: Data<T, N>,
    /// The control law.
    pub law: L,
    /// Configuration.
    pub config: ServoConfig<T, N>,
    /// Fault-model parameters (defaults from [`FaultConfig::new`] with the law's damping).
    pub faults: FaultConfig<T, N>,
    estimator: VelocityEstimator<T, N>,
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
}

impl<T: Real, const N: usize, L: ControlLaw<T, N>> ServoLoop<T, N, L> {
    /// A loop in [`ServoState::Init`].
    pub fn new(model: Model<T, N>, law: L, config: ServoConfig<T, N>) -> Self {
        let mut data = Data::new();
        // Joint inertias at the posture nearest zero within the limits.
        let q_mid =
            SVector::<T, N>::from_fn(|i, _| clamp(T::zero(), model.q_min[i], model.q_max[i]));
        let m = crba::crba(&model, &mut data, &q_mid).diagonal();
        let faults = FaultConfig::new(config.dt, &m, &law.joint_damping());
        Self {
            model,
            data,
            law,
            estimator: VelocityEstimator::new(config.velocity_cutoff_hz),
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
        }
    }

    /// The current state.
    pub fn state(&self) -> ServoState {
        self.state
    }

    /// The current velocity estimate.
    pub fn velocity(&self) -> SVector<T, N> {
        self.estimator.velocity()
    }

    /// Clears a latched fault: the next valid frame re-engages the law from scratch.
    pub fn reset(&mut self) {
        self.state = ServoState::Init;
        self.last_tau = SVector::zeros();
        self.last_sequence = None;
        self.last_timestamp = None;
        self.since_good = 0;
        self.overruns = 0;
        self.fault_ticks = 0;
    }

    /// Checks a frame; `Ok(q)` when it may be used. `now`: the tick start, with a clock.
    fn check(
        &self,
        frame: &SensorFrame<T, N>,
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
        let m = &self.model;
        let margin = self.config.limit_margin;
        for i in 0..N {
            let q = frame.q[i];
            if !frame.valid[i] {
                return Err(FrameFault::Invalid(i));
            }
            if !q.finite() {
                return Err(FrameFault::NonFinite(i));
            }
            if !(q >= m.q_min[i] - margin && q <= m.q_max[i] + margin) {
                return Err(FrameFault::OutOfRange(i));
            }
        }
        Ok(SVector::from(frame.q))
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
        let tau = match (self.state, accepted) {
            (ServoState::Faulted(f), good) => {
                self.fault_ticks = self.fault_ticks.saturating_add(1);
                let state = good.ok().map(|(q, h)| (q, self.estimator.update(&q, h)));
                self.hold(f, state.as_ref(), &mut report)
            }
            (ServoState::Init, Err(_)) => SVector::zeros(),
            (ServoState::Running, Err(reason)) => self.missed(0, reason, &mut report),
            (ServoState::Degraded { missed, .. }, Err(reason)) => {
                self.missed(missed, reason, &mut report)
            }
            (state, Ok((q, h))) => {
                if state == ServoState::Init {
                    self.estimator.reset(&q);
                    self.law.engage(&self.model, &mut self.data, &q);
                }
                let qd = self.estimator.update(&q, h);
                self.control(&q, &qd, reference, &mut report)
            }
        };
        self.last_tau = finite_or_zero(tau);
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
            if self.overruns > self.faults.max_overruns && self.state.is_active() {
                self.enter(Fault::Overrun);
            }
        } else {
            self.overruns = 0;
        }
        if let Err(e) = written {
            report.flags.insert(Flags::ACTUATOR);
            self.enter(Fault::Actuator(e));
            self.last_tau = SVector::zeros();
            report.output = Output::Off;
            let _ = actuators.write(&[T::zero(); N]);
        }
        report.state = self.state;
        report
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
        if L::singular(&status) {
            report.flags.insert(Flags::SINGULAR);
        }
        if !L::healthy(&status) || raw.iter().any(|x| !x.finite()) {
            let (fault, flag) = if L::model_fault(&status) {
                (Fault::Model, Flags::MODEL_FAULT)
            } else {
                (Fault::Controller, Flags::LAW_FAULT)
            };
            report.flags.insert(flag);
            self.enter(fault);
            return self.hold(fault, Some(&(*q, *qd)), report);
        }
        let f = &self.faults;
        let (limit, inside) = soft_limit_torque(
            q,
            qd,
            &self.model.q_min,
            &self.model.q_max,
            f.limit_zone,
            &f.limit_stiffness,
            &f.limit_damping,
        );
        if inside {
            report.flags.insert(Flags::JOINT_LIMIT);
        }
        self.state = ServoState::Running;
        report.output = Output::Law;
        self.saturate(&(raw + limit), report)
    }

    /// Latches `fault` (restarting the hold clock).
    fn enter(&mut self, fault: Fault) {
        self.state = ServoState::Faulted(fault);
        self.fault_ticks = 0;
    }

    /// The output of [`ServoState::Faulted`] (module table): the hold on a good frame
    /// within the hold time, zero otherwise.
    fn hold(
        &mut self,
        fault: Fault,
        state: Option<&(SVector<T, N>, SVector<T, N>)>,
        report: &mut TickReport<L::Status, N>,
    ) -> SVector<T, N> {
        let gravity = match fault {
            Fault::Sensor(_) | Fault::Actuator(_) => return SVector::zeros(),
            Fault::Model => false,
            Fault::Controller | Fault::Overrun => true,
        };
        let elapsed = self.config.dt * T::from_count(self.fault_ticks);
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

    /// A rejected frame while controlling: hold the last command, or latch a sensor fault.
    fn missed(
        &mut self,
        missed: u32,
        reason: FrameFault,
        report: &mut TickReport<L::Status, N>,
    ) -> SVector<T, N> {
        self.state = self.miss(missed, reason);
        if let ServoState::Faulted(f) = self.state {
            self.fault_ticks = 0;
            return self.hold(f, None, report);
        }
        report.output = Output::Held;
        self.last_tau
    }

    /// The state after one more bad frame.
    fn miss(&self, missed: u32, reason: FrameFault) -> ServoState {
        let missed = missed.saturating_add(1);
        if missed > self.config.max_missed {
            ServoState::Faulted(Fault::Sensor(reason))
        } else {
            ServoState::Degraded { missed, reason }
        }
    }

    /// Clamps to `+-tau_max`, marking the joints at or clipped to their limit.
    fn saturate(
        &self,
        raw: &SVector<T, N>,
        report: &mut TickReport<L::Status, N>,
    ) -> SVector<T, N> {
        let tau = SVector::from_fn(|i, _| {
            let lim = self.config.tau_max[i];
            if !(lim > T::zero() && lim.finite()) {
                report.saturated[i] = true;
                return T::zero();
            }
            let t = clamp(raw[i], -lim, lim);
            report.saturated[i] = t != raw[i] || t.abs() >= lim;
            t
        });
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

/// `tau` with every non-finite entry replaced by zero.
fn finite_or_zero<T: Real, const N: usize>(tau: SVector<T, N>) -> SVector<T, N> {
    tau.map(|x| if x.finite() { x } else { T::zero() })
}
