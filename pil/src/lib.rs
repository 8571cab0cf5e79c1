//! Processor in the loop: the emulated arm (`taskspace-sim`) on the host, the joint
//! controller's firmware in QEMU, lockstep over the framed serial link of
//! `taskspace-wire`, with seeded frame drops and corruption, each direction its own; and the
//! same run against the same `f32` node on the host, for comparison.
//!
//! | module | what |
//! |---|---|
//! | [`channel`] | the faulty line: deliver, drop or corrupt each frame (seeded) |
//! | [`controller`] | the two ends: [`controller::HostNode`] and [`qemu::Qemu`] |
//! | [`qemu`] | the image in `qemu-system-arm` on a socket, the instruction counts |
//! | [`run`] | one lockstep run and its checks |
//! | [`report`] | the console summary, `pil.md`, the per-tick CSV |
//! | [`cli`] | `taskspace-pil` arguments |
//! | [`faults`] | the link-fault table, `results/pil_faults.md` |
pub mod channel;
pub mod cli;
pub mod controller;
pub mod faults;
pub mod qemu;
pub mod report;
pub mod run;
