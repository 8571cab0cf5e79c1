//! The image driven by the link: bus cycles arrive on UART0 ([`crate::uart`]), each runs
//! one servo tick in a `taskspace-link` [`Node`] and is answered by one command frame.
//!
//! Loop: collect the bytes of one cycle (up to its second `0x00` delimiter; the crate
//! docs of `taskspace-link` say why the tick is bus-synchronous), open the probe window,
//! run [`Node::cycle`] (deframing, CRC, decoding, the servo tick, encoding the reply),
//! close the window, send the reply. The node and its servo loop live in the caller's
//! static slot. A valid setpoint with `taskspace_wire::SetpointFrame::END` as its mode ends the run:
//! the image prints its link counters and the stack high-water mark of the ticks after
//! the first (the first builds the servo loop), then exits.
//!
//! Output (semihosting, integers only):
//!
//! ```text
//! taskspace-firmware-link m=3
//! link cycles=7501 setpoint_good=.. setpoint_empty=.. setpoint_rejected=.. sensor_good=..
//!      sensor_empty=.. sensor_rejected=.. sensor_crc=.. refused=.. stack_tick=..
//! result ok
//! ```
use crate::{frames, probe, report::Out, stack, uart::Uart};
use core::mem::MaybeUninit;
use taskspace_link::{Node, NodeConfig, CYCLE_BYTES};
use taskspace_servo::{ServoConfig, Watchdog};
use taskspace_wire::MAX_WIRE;

/// Joints of the arm (of the test vector's model).
pub use crate::frames::N;
/// Encoder resolution: a 16-bit absolute encoder over a full turn (rad per count).
pub const RAD_PER_COUNT: f32 = core::f32::consts::TAU / 65536.0;

/// The command watchdog: 10 ms (5 periods) without an accepted sensor frame engage the
/// safe hold; 10 good frames in a row (20 ms) end it.
pub const WATCHDOG: Watchdog<f32> = Watchdog { time: 0.01, recovery_frames: 10 };
/// Torque-rate limit (N m/s), every joint: libfranka's published limit for the Panda's
/// joints (1000 N m/s, `kMaxTorqueRate`), for scale; 2 N m per 2 ms tick.
pub const TORQUE_RATE: f32 = 1000.0;

/// The emulated arm's torque-loop bandwidth (Hz), as the host node derives its gains with
/// (`taskspace_sim::SimConfig::builtin`'s actuators): the same gains on both ends.
pub const ACTUATOR_HZ: f32 = 60.0;

/// The node of an image at task dimension `M`.
pub type LinkNode<const M: usize> = Node<N, M>;

/// The embedded model and the servo settings of the test vector.
pub fn config() -> NodeConfig<N> {
    NodeConfig {
        model: frames::MODEL,
        q_rest: frames::Q_REST,
        servo: ServoConfig {
            dt: frames::DT,
            velocity_cutoff_hz: frames::VELOCITY_CUTOFF_HZ,
            tau_max: *frames::MODEL.tau_max(),
            limit_margin: frames::LIMIT_MARGIN,
            max_missed: frames::MAX_MISSED,
        },
        rad_per_count: RAD_PER_COUNT,
        watchdog: WATCHDOG,
        torque_rate: TORQUE_RATE,
        actuator_hz: ACTUATOR_HZ,
        actuator_damping: core::f32::consts::FRAC_1_SQRT_2,
        link_monitor: true,
    }
}

/// The bytes of one cycle: up to `CYCLE_BYTES` data bytes (the rest are dropped, which
/// the node then sees as a bad frame), delimiters always kept.
fn receive(uart: &mut Uart, buf: &mut [u8; CYCLE_BYTES + 2]) -> usize {
    let (mut len, mut delimiters) = (0, 0);
    while delimiters < 2 {
        let b = uart.read_byte();
        let room = if b == 0 { CYCLE_BYTES + 2 } else { CYCLE_BYTES };
        if len < room {
            if let Some(slot) = buf.get_mut(len) {
                *slot = b;
                len += 1;
            }
        }
        delimiters += u32::from(b == 0);
    }
    len
}

/// One cycle, out of line so that the probe window holds exactly it.
#[inline(never)]
fn cycle<const M: usize>(node: &mut LinkNode<M>, bytes: &[u8], reply: &mut [u8]) -> usize {
    node.cycle(bytes, reply)
}

/// Serves cycles until the end-of-run setpoint; whether the run ended that way.
pub fn run<const M: usize>(slot: &mut MaybeUninit<LinkNode<M>>) -> bool {
    let mut out = Out::new();
    out.str("taskspace-firmware-link").kv("m", M as u32).str("\n");
    // The node's address hidden from the optimiser, as in `replay::run_case`.
    let node = core::hint::black_box(slot).write(Node::new(config()));
    let mut uart = Uart::new();
    let mut buf = [0u8; CYCLE_BYTES + 2];
    let mut reply = [0u8; MAX_WIRE];
    let mut cycles = 0u32;
    let mut sp = 0;
    while !node.finished() {
        let len = receive(&mut uart, &mut buf);
        if cycles == 1 {
            sp = stack::paint_below_sp();
        }
        probe::probe_start();
        let n = cycle(node, buf.get(..len).unwrap_or(&[]), &mut reply);
        probe::probe_stop();
        uart.write_all(reply.get(..n).unwrap_or(&[]));
        cycles = cycles.wrapping_add(1);
    }
    let tick_stack = if sp == 0 { 0 } else { sp - stack::deepest(sp) };
    let (s, p) = (node.sensors, node.setpoints);
    out.str("link").kv("cycles", cycles);
    out.kv("setpoint_good", p.good).kv("setpoint_empty", p.empty);
    out.kv("setpoint_rejected", p.rejected()).kv("sensor_good", s.good);
    out.kv("sensor_empty", s.empty).kv("sensor_rejected", s.rejected()).kv("sensor_crc", s.crc);
    out.kv("refused", node.refused_setpoints).kv("stack_tick", tick_stack as u32).str("\n");
    out.str("result ok\n");
    true
}
