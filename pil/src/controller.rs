//! The two ends a processor-in-the-loop run can talk to: the firmware image in QEMU
//! ([`crate::qemu::Qemu`]) or the same `taskspace-link` node on the host ([`HostNode`], the
//! `f32` reference). Both take one bus cycle of bytes and answer with the command frame's
//! bytes, so the run loop cannot tell them apart.
use rbd_dynamics::{robots::SARCOS_MASTER_ARM, Model};
use taskspace_link::{Node, NodeConfig};
use taskspace_servo::{ServoConfig, Watchdog};
use taskspace_sim::emulator::config::{SimConfig, BUILTIN_N as N};
use taskspace_wire::MAX_WIRE;

/// The image's command watchdog (`firmware/src/link.rs`).
pub const WATCHDOG: Watchdog<f32> = Watchdog { time: 0.01, recovery_frames: 10 };
/// The image's torque-rate limit (N m/s).
pub const TORQUE_RATE: f32 = 1000.0;

/// A joint controller on the other end of the link.
pub trait Controller {
    /// Sends one bus cycle (`down`) and returns the reply's bytes (one frame and its
    /// delimiter).
    fn exchange(&mut self, down: &[u8]) -> Result<Vec<u8>, String>;
}

/// The node configuration both ends use: the built-in arm's model converted to `f32`
/// (what the image embeds), the start posture as rest posture, the servo settings of the
/// emulator, its encoder resolution, the image's watchdog, torque-rate limit and link-quality
/// monitor. Errors if
/// the model is rejected.
pub fn node_config(cfg: &SimConfig<N>) -> Result<NodeConfig<N>, String> {
    let model = Model::<f32, N>::new(&SARCOS_MASTER_ARM)
        .map_err(|e| format!("built-in arm rejected in f32: {e:?}"))?;
    let timing = cfg.loop_timing();
    Ok(NodeConfig {
        model,
        q_rest: cfg.start_posture.map(|x| x as f32),
        servo: ServoConfig {
            dt: cfg.servo_dt() as f32,
            velocity_cutoff_hz: cfg.velocity_cutoff_hz.map(|f| f as f32),
            tau_max: *model.tau_max(),
            limit_margin: cfg.limit_margin as f32,
            max_missed: cfg.max_missed,
        },
        rad_per_count: cfg.sensors.resolution as f32,
        watchdog: WATCHDOG,
        torque_rate: TORQUE_RATE,
        actuator_hz: timing.actuator_hz as f32,
        actuator_damping: timing.actuator_damping as f32,
        link_monitor: true,
    })
}

/// The node on the host, at task dimension `M`.
pub struct HostNode<const M: usize> {
    node: Box<Node<N, M>>,
}

impl<const M: usize> HostNode<M> {
    /// A node built like the image's.
    pub fn new(config: NodeConfig<N>) -> Self {
        Self { node: Box::new(Node::new(config)) }
    }

    /// The node (counters, servo loop).
    pub fn node(&self) -> &Node<N, M> {
        &self.node
    }
}

impl<const M: usize> Controller for HostNode<M> {
    fn exchange(&mut self, down: &[u8]) -> Result<Vec<u8>, String> {
        let mut out = [0u8; MAX_WIRE];
        let n = self.node.cycle(down, &mut out);
        Ok(out[..n].to_vec())
    }
}
