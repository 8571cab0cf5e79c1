//! The Cortex-M4F firmware image's library: the recorded test vector, the replay of its
//! sensor frames through the servo loop with every controller, and the instruments (probe
//! markers, stack painting) that `cargo xtask firmware` reads.
//!
//! | module | what |
//! |---|---|
//! | [`app`] | one image's run: every case, one line each, the verdict |
//! | [`frames`] | generated: sensor frames, desired states, the host's `f32` torques |
//! | `robot_arm` | generated: another arm's kinematics and dynamics (`cargo xtask firmware --robot`) |
//! | [`replay`] | one case (controller, `M`) through a `ServoLoop` on the `taskspace-hal` test doubles |
//! | [`single`] | one controller fixed at compile time (the single-controller image) |
//! | [`contact`] | controller 5 with the momentum observer and collision detection on (the contact image) |
//! | [`probe`] | `probe_start` / `probe_stop`, the markers around every measured tick |
//! | [`stack`] | stack painting and high-water marks |
//! | [`torque`] | the seven joint torque loops over recorded inputs (the torque-loop image) |
//! | [`torque_frames`] | generated: the torque loops' recorded inputs and the host's currents |
//! | [`report`] | integer-only text output over semihosting |
//! | [`link`] | the link-driven image: bus cycles on the UART through a `taskspace-link` node |
//! | [`uart`] | polled driver of the board's CMSDK APB UART0 |
//! | [`vectors`] | the board's 32 interrupt vectors |
//!
//! The binaries: `taskspace-firmware-m3` and `taskspace-firmware-m6`, one image per task dimension with
//! all eight controllers (a joint controller runs one task dimension; both in one image
//! would carry every controller twice); `taskspace-firmware-c5-m6`, controller 5 alone at
//! `M = 6`, shows what one law costs; `taskspace-firmware-c5-m6-contact`, the same with the
//! momentum observer and collision detection on, what they add; `taskspace-firmware-motion` probes the jerk-limited
//! motion generator (`taskspace-motion`, 6 axes: a plan, a sample, a re-plan);
//! `taskspace-firmware-torque`, the seven joint torque loops of `taskspace-torque` alone,
//! what the 5 kHz loop under the task controller costs. With the `panic-never` feature the images link
//! against a panic handler that does not exist, so the link fails if any panic path is
//! reachable anywhere in them; `cargo xtask firmware` builds them that way. Without it a
//! panic prints `result panic` and exits non-zero.
#![no_std]
#![warn(missing_docs)]

pub mod app;
pub mod contact;
// `cargo xtask firmware --robot` builds the images with the test vector of another arm and
// that arm's generated kinematics and dynamics (`codegen-model --dynamics`), both generated
// under `target/` (see `build.rs`).
#[rustfmt::skip]
#[cfg_attr(robot_frames, path = "../target/robot/frames.rs")]
pub mod frames;
#[cfg(robot_frames)]
#[rustfmt::skip]
#[path = "../target/robot/arm.rs"]
pub mod robot_arm;
pub mod link;
pub mod probe;
pub mod replay;
pub mod report;
pub mod single;
pub mod stack;
pub mod torque;
#[rustfmt::skip]
pub mod torque_frames;
pub mod uart;
pub mod vectors;

#[cfg(feature = "panic-never")]
use panic_never as _;

#[cfg(not(feature = "panic-never"))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    report::Out::new().str("result panic\n");
    app::exit(false)
}
