//! [`Node`]: one bus cycle in, one servo tick, one command frame out (see the crate docs).
use crate::delay::delay_margin;
use nalgebra::{SVector, Vector3};
use rbd_dynamics::Model;
use taskspace_control::{
    derive, margins, Config, ControllerKind, Desired, LoopTiming, Margins, Quat, TaskController,
};
use taskspace_hal::{self as hal, ActuatorError, Actuators, SensorError, Sensors};
use taskspace_servo::{LinkQuality, Output, ServoConfig, ServoLoop, ServoState, Watchdog};
use taskspace_wire::{
    encode_frame, CommandFrame, Deframer, FrameError, LinkStats, SensorFrame, SetpointFrame,
    MAX_PAYLOAD, MAX_WIRE,
};

/// Bytes of one bus cycle (a setpoint and a sensor frame on the wire), the buffer a
/// receiver collects before calling [`Node::cycle`].
pub const CYCLE_BYTES: usize = 2 * MAX_WIRE;

/// What the node is built with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeConfig<const N: usize> {
    /// The controller's model.
    pub model: Model<f32, N>,
    /// Null-space rest posture (rad).
    pub q_rest: [f32; N],
    /// Servo loop settings.
    pub servo: ServoConfig<f32, N>,
    /// Encoder resolution (rad per count).
    pub rad_per_count: f32,
    /// The servo loop's command watchdog.
    pub watchdog: Watchdog<f32>,
    /// Torque-rate limit of every joint (N m/s).
    pub torque_rate: f32,
    /// -3 dB bandwidth of the slowest joint's torque loop (Hz), for the gain derivation and
    /// the setup check ([`taskspace_control::check()`]).
    pub actuator_hz: f32,
    /// Damping ratio of that torque loop.
    pub actuator_damping: f32,
    /// Whether the servo loop runs the link-quality monitor (thresholds from the gains'
    /// delay margin, [`crate::delay`]).
    pub link_monitor: bool,
}

impl<const N: usize> NodeConfig<N> {
    /// The controller's loop: the servo's period and velocity low-pass, one tick of delay,
    /// the torque loop.
    pub fn timing(&self) -> LoopTiming<f32> {
        LoopTiming {
            dt: self.servo.dt,
            delay_ticks: 1.0,
            actuator_hz: self.actuator_hz,
            actuator_damping: self.actuator_damping,
            velocity_cutoff_hz: self.servo.velocity_cutoff_hz,
        }
    }
}

type Servo<const N: usize, const M: usize> = ServoLoop<f32, N, TaskController<f32, N, M>>;

/// The joint controller's end of the link, at task dimension `M`.
pub struct Node<const N: usize, const M: usize> {
    config: NodeConfig<N>,
    /// The high gains, their loops' margins and the link monitor's thresholds (from the
    /// delay margin), derived and measured once, at construction, so that no servo tick
    /// runs the derivation (`None`: the timing is not usable).
    high: Option<(Config<f32, N>, Margins<f32>, LinkQuality)>,
    /// The low gains, as `high`.
    low: Option<(Config<f32, N>, Margins<f32>, LinkQuality)>,
    servo: Option<(u8, Servo<N, M>)>,
    desired: Option<Desired<f32>>,
    rx: Deframer<MAX_WIRE>,
    sequence: u32,
    /// What arrived in setpoint slots.
    pub setpoints: LinkStats,
    /// What arrived in sensor slots.
    pub sensors: LinkStats,
    /// Valid setpoints whose content was refused (unknown mode, non-finite values), and
    /// every setpoint while the servo settings fail [`ServoConfig::validate`].
    pub refused_setpoints: u32,
    finished: bool,
    /// The applied torque of the last valid sensor frame (N m).
    applied: Option<[f32; N]>,
}

/// The servo loop's sensor bus for one tick: the cycle's decoded frame or why there is none.
struct Slot<const N: usize>(Result<hal::SensorReading<f32, N>, SensorError>);

impl<const N: usize> Sensors<f32, N> for Slot<N> {
    fn read(&mut self) -> Result<hal::SensorReading<f32, N>, SensorError> {
        self.0
    }
}

/// The servo loop's actuators for one tick: the command goes into the reply.
struct Reply<const N: usize>([f32; N]);

impl<const N: usize> Actuators<f32, N> for Reply<N> {
    fn write(&mut self, tau: &[f32; N]) -> Result<(), ActuatorError> {
        self.0 = *tau;
        Ok(())
    }
}

fn desired(s: &SetpointFrame) -> Option<Desired<f32>> {
    let all = [&s.p[..], &s.quat, &s.p_dot, &s.w, &s.p_ddot, &s.w_dot];
    if !all.iter().all(|v| v.iter().all(|x| x.is_finite())) {
        return None;
    }
    let v = |a: [f32; 3]| Vector3::new(a[0], a[1], a[2]);
    let [w, x, y, z] = s.quat;
    Some(Desired {
        p: v(s.p),
        p_dot: v(s.p_dot),
        p_ddot: v(s.p_ddot),
        quat: Quat::new(w, x, y, z),
        w: v(s.w),
        w_dot: v(s.w_dot),
    })
}

impl<const N: usize, const M: usize> Node<N, M> {
    /// A node with no controller yet (the first valid setpoint selects it). Derives both
    /// gain settings for the model at `q_rest` and measures their loops
    /// ([`taskspace_control::margins`]): the one setup of the node, here and not at the first
    /// setpoint, which arrives inside a servo cycle; the setpoint's controller is then
    /// judged on these ([`Margins::verdict`]).
    pub fn new(config: NodeConfig<N>) -> Self {
        let q_rest = SVector::from(config.q_rest);
        let timing = config.timing();
        let derived = derive(&config.model, &q_rest, &timing);
        let monitor = config.link_monitor;
        let measured = |gains: Config<f32, N>| {
            let m = margins(&gains, &config.model, &q_rest, &timing).ok()?;
            let d =
                if monitor { delay_margin(&gains, &config.model, &q_rest, &timing) } else { 0.0 };
            Some((gains, m, LinkQuality::from_delay_margin(d)))
        };
        Self {
            config,
            high: measured(Config::high_from(&derived, &q_rest)),
            low: measured(Config::low_from(&derived, &q_rest)),
            servo: None,
            desired: None,
            rx: Deframer::new(),
            sequence: 0,
            setpoints: LinkStats::default(),
            sensors: LinkStats::default(),
            refused_setpoints: 0,
            finished: false,
            applied: None,
        }
    }

    /// Whether a valid setpoint with mode [`SetpointFrame::END`] has arrived.
    pub fn finished(&self) -> bool {
        self.finished
    }

    /// The servo loop, once a setpoint has selected the controller.
    pub fn servo(&self) -> Option<&Servo<N, M>> {
        self.servo.as_ref().map(|(_, s)| s)
    }

    /// Runs one bus cycle: `bytes` are everything received since the last cycle (two
    /// delimiters expected; missing slots count as empty frames). Writes the command frame's
    /// wire bytes into `out`; their length (0 if `out` is too small, and for the end-of-run
    /// cycle, which is not answered, ticks nothing and is not counted).
    pub fn cycle(&mut self, bytes: &[u8], out: &mut [u8]) -> usize {
        let mut sensor = Err(FrameError::Empty);
        let mut slot = 0usize;
        for &b in bytes {
            let Some(r) = self.rx.push(b) else { continue };
            match slot {
                0 => {
                    let r = r.and_then(SetpointFrame::decode);
                    if r.is_ok_and(|s| s.controller() == SetpointFrame::END) {
                        self.finished = true;
                        return 0;
                    }
                    self.setpoints.record(&r);
                    if let Ok(s) = r {
                        self.setpoint(&s);
                    }
                }
                1 => sensor = r.and_then(SensorFrame::<N>::decode),
                _ => {}
            }
            slot += 1;
        }
        if slot == 0 {
            self.setpoints.record::<()>(&Err(FrameError::Empty));
        }
        self.sensors.record(&sensor);
        let applied = sensor.ok().map(|f| f.tau_applied);
        if applied.is_some() {
            self.applied = applied;
        }
        let (ack, read) = match sensor {
            Ok(f) => (f.sequence, Ok(self.reading(&f))),
            Err(FrameError::Empty) => (0, Err(SensorError::Timeout)),
            Err(_) => (0, Err(SensorError::Bus)),
        };
        let mut cmd = CommandFrame::<N> {
            sequence: self.sequence,
            ack,
            tau: [0.0; N],
            bits: 0,
            state: ServoState::CODE_INIT,
            flags: 0,
        };
        self.sequence = self.sequence.wrapping_add(1);
        if let (Some((_, servo)), Some(d)) = (self.servo.as_mut(), self.desired.as_ref()) {
            if let Some(applied) = applied.as_ref() {
                servo.set_applied(applied);
            }
            let mut reply = Reply([0.0; N]);
            let report = servo.tick(&mut Slot(read), &mut reply, d);
            cmd.tau = reply.0;
            cmd.state = report.state.code();
            cmd.flags = report.flags.0;
            let mut bits = 0;
            if report.output != Output::Off {
                bits |= CommandFrame::<N>::ENABLE;
            }
            if report.output == Output::Hold {
                bits |= CommandFrame::<N>::HOLD;
            }
            if matches!(report.state, ServoState::Faulted(_)) {
                bits |= CommandFrame::<N>::FAULT;
            }
            if matches!(report.state, ServoState::Watchdog { .. }) {
                bits |= CommandFrame::<N>::WATCHDOG;
            }
            cmd.bits = bits;
        }
        // Not engaged yet (no controller, or no good frame since it was built): keep what
        // the drives apply rather than zero, which from a held arm would ramp the torque
        // off and drop it while the link is too poor to engage.
        if let (ServoState::CODE_INIT, Some(applied)) = (cmd.state, self.applied) {
            if applied.iter().all(|x| x.is_finite()) {
                cmd.tau = applied;
                cmd.bits = CommandFrame::<N>::ENABLE | CommandFrame::<N>::HOLD;
            }
        }
        let mut payload = [0u8; MAX_PAYLOAD];
        match cmd.encode(&mut payload) {
            Ok(n) => payload.get(..n).and_then(|p| encode_frame(p, out).ok()).unwrap_or(0),
            Err(_) => 0,
        }
    }

    /// A valid setpoint: the reference, and the controller its mode selects.
    fn setpoint(&mut self, s: &SetpointFrame) {
        let kind = ControllerKind::from_number(s.controller());
        let (Some(kind), Some(d)) = (kind, desired(s)) else {
            self.refused_setpoints = self.refused_setpoints.saturating_add(1);
            return;
        };
        self.desired = Some(d);
        if self.servo.as_ref().is_some_and(|(mode, _)| *mode == s.mode) {
            return;
        }
        let c = &self.config;
        let gains = if s.mode & SetpointFrame::LOW_GAINS != 0 { &self.low } else { &self.high };
        // A controller outside the stability margin is refused like an invalid one.
        let servo = gains
            .as_ref()
            .filter(|(_, margins, _)| margins.verdict(kind).is_ok())
            .and_then(|(gains, _, q)| {
                let law = TaskController::<f32, N, M>::new(kind, *gains).ok()?;
                ServoLoop::new(c.model, law, c.servo).ok().map(|s| (s, *q))
            });
        self.servo = match servo {
            Some((mut servo, quality)) => {
                let mut faults = *servo.faults();
                faults.watchdog = Some(c.watchdog);
                faults.torque_rate = Some(SVector::repeat(c.torque_rate));
                faults.link_quality = c.link_monitor.then_some(quality);
                servo.set_faults(faults);
                Some((s.mode, servo))
            }
            None => {
                self.refused_setpoints = self.refused_setpoints.saturating_add(1);
                None
            }
        };
    }

    /// The servo loop's reading of a valid sensor frame.
    fn reading(&self, f: &SensorFrame<N>) -> hal::SensorReading<f32, N> {
        let k = self.config.rad_per_count;
        hal::SensorReading {
            q: core::array::from_fn(|i| f.counts[i] as f32 * k),
            tau_measured: f.tau,
            has_torque: f.status & SensorFrame::<N>::TORQUE_VALID != 0,
            sequence: f.sequence,
            timestamp_us: 0,
            valid: core::array::from_fn(|i| f.valid(i)),
        }
    }
}
