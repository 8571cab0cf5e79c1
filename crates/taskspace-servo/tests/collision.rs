//! Collision detection in the loop, on the built-in arm integrated under the loop's torques:
//! a monitor that detects nothing changes no torque (bit for bit, against the loop without
//! one), a step of external torque is detected within the observer's rise plus the tick
//! filter, the reaction latches with no torque step above its rate, stop holds the posture
//! and compliant yields, a reset re-engages the law; bad configurations are refused.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, non_snake_case)]
use nalgebra::SVector;
use rbd_dynamics::robots::SARCOS_MASTER_ARM;
use rbd_dynamics::{aba, crba, rnea, Data, Dynamics, Model};
use taskspace_contact::{ConfigError, Margin, NoContactPeak};
use taskspace_hal::{ActuatorError, Actuators, SensorError, SensorReading, Sensors};
use taskspace_law::{ControlLaw, TickInput, TickOutput};
use taskspace_servo::{
    CollisionConfig, CollisionConfigError, CollisionMonitor, ContactMonitor, Fault, Flags,
    Reaction, ServoConfig, ServoConfigError, ServoLoop, ServoState,
};

type V7 = SVector<f64, 7>;
const DT: f64 = 0.002;
const RATE: f64 = 500.0;

/// `tau = g(q) + m_i (w^2 (q_r - q) - 2 w qd)`, `w = 10` rad/s on each joint's inertia `m_i`
/// at the start; declares 2 N m s / rad of joint damping.
#[derive(Clone, Copy)]
struct JointPd(V7);

impl<D: Dynamics<f64, 7>> ControlLaw<f64, 7, D> for JointPd {
    type Reference = V7;
    type Status = ();
    type Detail = ();

    fn engage(&mut self, _: &V7, _: &V7) {}

    fn tick(
        &mut self,
        model: &D,
        data: &mut Data<f64, 7>,
        input: &TickInput<f64, 7, V7>,
        _: f64,
    ) -> TickOutput<f64, 7, ()> {
        let g = *model.gravity(data, &input.q);
        let pd = (input.reference - input.q) * 100.0 - input.qd * 20.0;
        TickOutput { tau: g + self.0.component_mul(&pd), status: (), detail: () }
    }

    fn healthy(_: &()) -> bool {
        true
    }

    fn joint_damping(&self) -> V7 {
        V7::repeat(2.0)
    }
}

/// The arm, its exact encoders and the actuator bus.
struct Arm {
    model: Model<f64, 7>,
    data: Data<f64, 7>,
    q: V7,
    qd: V7,
    seq: u32,
    tau: [f64; 7],
}

impl Sensors<f64, 7> for Arm {
    fn read(&mut self) -> Result<SensorReading<f64, 7>, SensorError> {
        self.seq += 1;
        Ok(SensorReading {
            q: self.q.into(),
            valid: [true; 7],
            sequence: self.seq,
            ..Default::default()
        })
    }
}

struct Bus([f64; 7]);

impl Actuators<f64, 7> for Bus {
    fn write(&mut self, tau: &[f64; 7]) -> Result<(), ActuatorError> {
        self.0 = *tau;
        Ok(())
    }
}

fn q0() -> V7 {
    V7::from([0.5, 0.2, 0.0, 1.5, 0.0, 0.2, 0.0])
}

impl Arm {
    fn new() -> Self {
        let model = Model::new(&SARCOS_MASTER_ARM).unwrap();
        let mut data = Data::new();
        let tau = (*rnea::gravity(&model, &mut data, &q0())).into();
        Arm { model, data, q: q0(), qd: V7::zeros(), seq: 0, tau }
    }

    /// One period under the last command and `tau_ext`, semi-implicit Euler at `DT / 20`.
    fn step(&mut self, tau_ext: &V7) {
        let tau = V7::from(self.tau) + tau_ext;
        for _ in 0..20 {
            let qdd = *aba::aba(&self.model, &mut self.data, &self.q, &self.qd, &tau);
            self.qd += qdd * (DT / 20.0);
            self.q += self.qd * (DT / 20.0);
        }
    }
}

type Monitored = ServoLoop<f64, 7, JointPd, Model<f64, 7>, Option<CollisionMonitor<f64, 7>>>;

fn loop_with(monitor: Option<CollisionMonitor<f64, 7>>) -> Monitored {
    let model = Model::new(&SARCOS_MASTER_ARM).unwrap();
    let m = crba::crba(&model, &mut Data::new(), &q0()).diagonal();
    let cfg = ServoConfig {
        dt: DT,
        velocity_cutoff_hz: None,
        tau_max: *model.tau_max(),
        limit_margin: 0.1,
        max_missed: 2,
    };
    ServoLoop::new(model, JointPd(m), cfg).unwrap().with_contact(monitor).unwrap()
}

/// The reference: a sway of 0.2 rad about the start on every joint.
fn reference(k: usize) -> V7 {
    let t = k as f64 * DT;
    q0() + V7::from_fn(|i, _| 0.2 * (3.0 * t + i as f64).sin())
}

fn config(th: &V7, peak: &V7, reaction: Reaction) -> CollisionConfig<f64, 7> {
    CollisionConfig::new(DT, &[8.0; 7], th, 3, peak, reaction, &V7::repeat(RATE)).unwrap()
}

/// The thresholds of the default margin over the peak.
fn thresholds(peak: &V7) -> V7 {
    let m = Margin::<f64>::rule();
    peak.map(|p| m.factor * p + m.offset)
}

/// Runs `ticks` ticks with `tau_ext` over the ticks `from..from + PUSH`; the written torques
/// and reports' flags and states per tick.
fn run<K: ContactMonitor<f64, 7>>(
    servo: &mut ServoLoop<f64, 7, JointPd, Model<f64, 7>, K>,
    arm: &mut Arm,
    ticks: usize,
    from: usize,
    tau_ext: &V7,
) -> Vec<([f64; 7], Flags, ServoState)> {
    const PUSH: usize = 100;
    let mut out = Vec::new();
    for k in 0..ticks {
        let mut bus = Bus([0.0; 7]);
        let rep = servo.tick(arm, &mut bus, &reference(k));
        arm.tau = bus.0;
        out.push((bus.0, rep.flags, rep.state));
        let pushed = k >= from && k - from < PUSH;
        arm.step(&if pushed { *tau_ext } else { V7::zeros() });
    }
    out
}

/// The residual's peak over 1 s of the sway without contact.
fn no_contact_peak() -> V7 {
    let mut servo = loop_with(Some(CollisionMonitor::new(config(
        &V7::repeat(1e9),
        &V7::zeros(),
        Reaction::Stop,
    ))));
    let mut arm = Arm::new();
    let mut peak = NoContactPeak::<f64, 7>::new();
    for k in 0..500 {
        let mut bus = Bus([0.0; 7]);
        servo.tick(&mut arm, &mut bus, &reference(k));
        arm.tau = bus.0;
        peak.add(servo.contact().as_ref().unwrap().residual()).unwrap();
        arm.step(&V7::zeros());
    }
    *peak.peak()
}

#[test]
fn a_monitor_that_detects_nothing_changes_no_torque() {
    let peak = no_contact_peak();
    // The backward-difference velocity lags half a period: some 0.5 N m on the shoulder.
    assert!(peak.amax() < 1.0, "{peak}");
    let (mut plain, mut a1) = (loop_with(None), Arm::new());
    let (mut watched, mut a2) = (
        loop_with(Some(CollisionMonitor::new(config(&thresholds(&peak), &peak, Reaction::Stop)))),
        Arm::new(),
    );
    let x = run(&mut plain, &mut a1, 500, usize::MAX, &V7::zeros());
    let y = run(&mut watched, &mut a2, 500, usize::MAX, &V7::zeros());
    for (k, (a, b)) in x.iter().zip(&y).enumerate() {
        assert_eq!(a.0.map(f64::to_bits), b.0.map(f64::to_bits), "tick {k}");
        assert!(!b.1.contains(Flags::COLLISION) && b.2 == ServoState::Running, "tick {k}");
    }
}

#[test]
fn a_torque_step_is_detected_in_time_and_the_reaction_is_rate_limited() {
    let peak = no_contact_peak();
    let th = thresholds(&peak);
    let tau_ext = V7::from([0.0, 8.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    for reaction in [Reaction::Stop, Reaction::Compliant] {
        let mut servo = loop_with(Some(CollisionMonitor::new(config(&th, &peak, reaction))));
        let mut arm = Arm::new();
        let from = 300;
        let rows = run(&mut servo, &mut arm, 800, from, &tau_ext);
        let hit = rows.iter().position(|r| r.1.contains(Flags::COLLISION)).unwrap();
        // The residual of the step `r = 8 (1 - a^k)`, `a = exp(-2 pi 8 dt)`, crosses the
        // threshold after k ticks, plus the filter's 2 and the tick the torque shows in.
        let a = (-2.0 * std::f64::consts::PI * 8.0 * DT).exp();
        let rise = ((1.0 - th[1] / 8.0).ln() / a.ln()).ceil() as usize;
        assert!(hit > from && hit <= from + rise + 2 + 2, "{reaction:?}: {hit} vs {rise}");
        assert_eq!(rows.iter().filter(|r| r.1.contains(Flags::COLLISION)).count(), 1);
        assert_eq!(rows[hit].2, ServoState::Faulted(Fault::Collision), "{reaction:?}");
        assert_eq!(servo.state(), ServoState::Faulted(Fault::Collision), "latched");
        // No step above the rate, from the last law tick on.
        for w in rows[hit - 1..].windows(2) {
            let step = (V7::from(w[1].0) - V7::from(w[0].0)).amax();
            assert!(step <= RATE * DT + 1e-9, "{reaction:?}: step {step}");
        }
        assert!(rows[hit].1.contains(Flags::RATE_LIMITED), "{reaction:?}: the switch was limited");
        let q_hit = *servo.contact().as_ref().unwrap().reaction().unwrap().1;
        let moved = (arm.q - q_hit).amax();
        match reaction {
            // Held against the push, and back where it hit once the push is gone.
            Reaction::Stop => assert!(moved < 0.01, "stop moved {moved}"),
            // Yields to it.
            Reaction::Compliant => assert!(moved > 0.1, "compliant moved only {moved}"),
        }
        // A reset re-engages the law, and the monitor starts afresh.
        servo.reset();
        let again = run(&mut servo, &mut arm, 200, usize::MAX, &V7::zeros());
        assert!(again.iter().all(|r| r.2 == ServoState::Running), "{reaction:?}");
        assert!(again.iter().all(|r| !r.1.contains(Flags::COLLISION)), "{reaction:?}");
        assert!(servo.contact().as_ref().unwrap().detected().is_none());
    }
}

#[test]
fn bad_configurations_are_refused_with_a_clear_error() {
    let peak = V7::repeat(0.4);
    let th = V7::repeat(1.0);
    let rate = V7::repeat(RATE);
    let r = Reaction::Stop;
    let mut hz = [8.0; 7];
    hz[2] = 0.0;
    let e = CollisionConfig::new(DT, &hz, &th, 3, &peak, r, &rate).unwrap_err();
    assert_eq!(e, CollisionConfigError::Observer(ConfigError::Bandwidth(2)));
    assert!(e.to_string().contains("gain of joint 2 must be positive"), "{e}");
    hz[2] = -8.0;
    assert!(CollisionConfig::new(DT, &hz, &th, 3, &peak, r, &rate).is_err());
    let mut low = th;
    low[5] = 0.3;
    let e = CollisionConfig::new(DT, &[8.0; 7], &low, 3, &peak, r, &rate).unwrap_err();
    assert_eq!(e, CollisionConfigError::Detector(ConfigError::ThresholdBelowResidual(5)));
    assert!(e.to_string().contains("threshold of joint 5 is at or below the residual"), "{e}");
    let e = CollisionConfig::new(DT, &[8.0; 7], &th, 0, &peak, r, &rate).unwrap_err();
    assert_eq!(e, CollisionConfigError::Detector(ConfigError::Ticks));
    let mut bad_rate = rate;
    bad_rate[1] = 0.0;
    let e = CollisionConfig::new(DT, &[8.0; 7], &th, 3, &peak, r, &bad_rate).unwrap_err();
    assert_eq!(e, CollisionConfigError::TorqueRate(1));
    // A monitor for another period is refused by the loop.
    let other = CollisionConfig::new(0.001, &[8.0; 7], &th, 3, &peak, r, &rate).unwrap();
    let mut servo = loop_with(None);
    let e = servo.set_contact(Some(CollisionMonitor::new(other))).unwrap_err();
    assert_eq!(e, ServoConfigError::CollisionPeriod);
    let plain = ServoLoop::new(*servo.model(), JointPd(V7::repeat(1.0)), *servo.config());
    let e = plain.unwrap().with_contact(CollisionMonitor::new(other)).err().unwrap();
    assert_eq!(e, ServoConfigError::CollisionPeriod);
    assert!(e.to_string().contains("period"), "{e}");
}
