//! The node against a servo loop driven directly: same bytes in, same torques out; bad
//! frames are counted and never used as readings.
#![allow(clippy::unwrap_used, clippy::panic)]
use nalgebra::{SVector, Vector3};
use rbd_dynamics::{kinematics, robots::SARCOS_MASTER_ARM, Data, Model};
use taskspace_control::{Config, ControllerKind, Desired, LoopTiming, Quat, TaskController};
use taskspace_hal::{ActuatorError, Actuators, SensorError, Sensors};
use taskspace_link::*;
use taskspace_servo::{ServoConfig, ServoLoop, ServoState, Watchdog};
use taskspace_wire::{encode_frame, Deframer, MAX_PAYLOAD, MAX_WIRE};

const N: usize = 7;
const RES: f32 = core::f32::consts::TAU / 65536.0;

fn config() -> NodeConfig<N> {
    let model = Model::<f32, N>::new(&SARCOS_MASTER_ARM).unwrap();
    NodeConfig {
        model,
        q_rest: [0.5, 0.2, 0.0, 1.5, 0.0, 0.0, 0.0],
        servo: ServoConfig {
            dt: 0.002,
            velocity_cutoff_hz: Some(40.0),
            tau_max: *model.tau_max(),
            limit_margin: 0.2,
            max_missed: 5,
        },
        rad_per_count: RES,
        watchdog: Watchdog { time: 0.01, recovery_frames: 10 },
        torque_rate: 1e6,
        actuator_hz: 60.0,
        actuator_damping: core::f32::consts::FRAC_1_SQRT_2,
        link_monitor: false,
    }
}

fn wire(payload: &[u8]) -> Vec<u8> {
    let mut out = [0u8; MAX_WIRE];
    let n = encode_frame(payload, &mut out).unwrap();
    out[..n].to_vec()
}

struct Bus(SensorFrame<N>);
impl Sensors<f32, N> for Bus {
    fn read(&mut self) -> Result<taskspace_hal::SensorReading<f32, N>, SensorError> {
        Ok(taskspace_hal::SensorReading {
            q: self.0.counts.map(|c| c as f32 * RES),
            tau_measured: self.0.tau,
            has_torque: false,
            sequence: self.0.sequence,
            timestamp_us: 0,
            valid: [true; N],
        })
    }
}
struct Out([f32; N]);
impl Actuators<f32, N> for Out {
    fn write(&mut self, tau: &[f32; N]) -> Result<(), ActuatorError> {
        self.0 = *tau;
        Ok(())
    }
}

/// Cycles of a slowly moving setpoint near the rest posture.
fn frames(k: u32) -> (SetpointFrame, SensorFrame<N>) {
    let c = config();
    let mut data = Data::new();
    let q = SVector::<f32, N>::from(c.q_rest);
    kinematics::forward_kinematics(&c.model, &mut data, &q);
    let p = data.oX_ee.trans + Vector3::new(0.0, 0.0, 0.001 * k as f32);
    let s = SetpointFrame {
        sequence: k,
        mode: 5,
        p: [p.x, p.y, p.z],
        quat: [1.0, 0.0, 0.0, 0.0],
        ..SetpointFrame::default()
    };
    let counts = c.q_rest.map(|x| (x / RES).round() as i32 + k as i32);
    (s, SensorFrame { sequence: k + 1, counts, tau: [0.0; N], tau_applied: [0.0; N], status: 0x7f })
}

fn cycle_bytes(s: &SetpointFrame, f: &SensorFrame<N>, corrupt_sensor: bool) -> Vec<u8> {
    let mut p = [0u8; MAX_PAYLOAD];
    let n = s.encode(&mut p).unwrap();
    let mut bytes = wire(&p[..n]);
    let n = f.encode(&mut p).unwrap();
    let mut w = wire(&p[..n]);
    if corrupt_sensor {
        w[10] ^= if w[10] == 0x04 { 0x08 } else { 0x04 };
    }
    bytes.extend(w);
    bytes
}

fn command(bytes: &[u8]) -> CommandFrame<N> {
    let mut d = Deframer::<MAX_PAYLOAD>::new();
    for b in bytes {
        if let Some(r) = d.push(*b) {
            return CommandFrame::decode(r.unwrap()).unwrap();
        }
    }
    panic!("no frame in the reply")
}

#[test]
fn the_node_computes_what_the_servo_loop_computes_and_drops_bad_frames() {
    let c = config();
    let mut node = Node::<N, 3>::new(c);
    let law = TaskController::<f32, N, 3>::new(
        ControllerKind::C5,
        Config::high(&c.model, &SVector::from(c.q_rest), &LoopTiming::builtin_hydraulic()),
    )
    .unwrap();
    let mut direct = ServoLoop::new(c.model, law, c.servo).unwrap();
    let mut faults = *direct.faults();
    faults.watchdog = Some(c.watchdog);
    faults.torque_rate = Some(SVector::repeat(c.torque_rate));
    direct.set_faults(faults);
    let mut reply = [0u8; MAX_WIRE];
    let mut applied = [0.0; N];
    for k in 0..20u32 {
        let (s, mut f) = frames(k);
        // The drives report the command they took last.
        f.tau_applied = applied;
        let bad = k == 12;
        let n = node.cycle(&cycle_bytes(&s, &f, bad), &mut reply);
        let cmd = command(&reply[..n]);
        let d = Desired::hold(Vector3::new(s.p[0], s.p[1], s.p[2]), Quat::new(1.0, 0.0, 0.0, 0.0));
        let mut out = Out([0.0; N]);
        if bad {
            // The direct loop sees a failed read; the node must do exactly that.
            struct Fail;
            impl Sensors<f32, N> for Fail {
                fn read(&mut self) -> Result<taskspace_hal::SensorReading<f32, N>, SensorError> {
                    Err(SensorError::Bus)
                }
            }
            direct.tick(&mut Fail, &mut out, &d);
            assert_eq!(cmd.ack, 0);
            assert_eq!(cmd.state, ServoState::CODE_DEGRADED, "degraded: the last command held");
        } else {
            direct.set_applied(&f.tau_applied);
            direct.tick(&mut Bus(f), &mut out, &d);
            assert_eq!(cmd.ack, f.sequence);
            assert_eq!(cmd.bits & CommandFrame::<N>::ENABLE, CommandFrame::<N>::ENABLE);
        }
        assert_eq!(cmd.tau, out.0, "tick {k}");
        assert_eq!(cmd.sequence, k);
        applied = cmd.tau;
    }
    assert!(node.servo().is_some());
    assert_eq!((node.sensors.good, node.sensors.rejected(), node.setpoints.good), (19, 1, 20));
}

#[test]
fn no_controller_before_a_valid_setpoint_and_unknown_modes_are_refused() {
    let mut node = Node::<N, 3>::new(config());
    let mut reply = [0u8; MAX_WIRE];
    let (mut s, mut f) = frames(0);
    f.tau_applied = [1.0, -2.0, 3.0, 0.5, 0.0, -0.25, 4.0];
    s.mode = 9;
    let n = node.cycle(&cycle_bytes(&s, &f, false), &mut reply);
    let cmd = command(&reply[..n]);
    // No controller: the drives are told to keep the torque they report applying.
    let keep = CommandFrame::<N>::ENABLE | CommandFrame::<N>::HOLD;
    assert_eq!((cmd.tau, cmd.bits), (f.tau_applied, keep));
    assert_eq!(node.refused_setpoints, 1);
    assert!(node.servo().is_none());
    // A cycle with nothing in it: both slots empty, still answered.
    let n = node.cycle(&[0, 0], &mut reply);
    assert_eq!(command(&reply[..n]).sequence, 1);
    assert_eq!((node.setpoints.empty, node.sensors.empty), (1, 1));
    // The end of the run is not answered.
    s.mode = SetpointFrame::END;
    assert_eq!(node.cycle(&cycle_bytes(&s, &f, false), &mut reply), 0);
    assert!(node.finished());
}

#[test]
fn the_delay_margin_is_where_the_least_phase_margin_runs_out() {
    let c = config();
    let q = SVector::from(c.q_rest);
    let t = c.timing();
    let gains = Config::high(&c.model, &q, &t);
    let d = taskspace_link::delay::delay_margin(&gains, &c.model, &q, &t);
    // Between the whole ticks where the least margin is still positive and where it is not.
    let least = |extra: f32| {
        let mut tt = t;
        tt.delay_ticks += extra;
        let m = taskspace_control::margins(&gains, &c.model, &q, &tt).unwrap();
        m.loops.iter().flatten().map(|l| l.margin).fold(f32::INFINITY, f32::min)
    };
    let whole = d.floor();
    assert!(d > 0.0 && d < taskspace_link::delay::MAX_EXTRA as f32, "D = {d}");
    assert!(least(whole) > 0.0 && least(whole + 1.0) <= 0.0, "D = {d}");
}
