//! What a set of runs reports: the console lines, `pil.md` (one row per run, the link's
//! figures, the checks) and the per-tick CSV.
use crate::cli::LINK_MAX_FLASH;
use crate::run::{PilResult, PilSpec, Row};
use std::fmt::Write as _;
use taskspace_servo::LinkQuality;

/// One controller's processor-in-the-loop run and its host `f32` twin.
#[derive(Clone, Debug)]
pub struct Case {
    /// The run.
    pub spec: PilSpec,
    /// Against the image in QEMU.
    pub pil: PilResult,
    /// Against the same node on the host.
    pub host: PilResult,
    /// Guest instructions per cycle, one per tick.
    pub insns: Vec<u64>,
    /// The image's link counters (`key=value` of its `link` line).
    pub guest: Vec<(String, u64)>,
    /// Stack of the ticks after the first (bytes), from the image.
    pub stack: u64,
    /// The link-quality monitor's thresholds of the host node's servo loop (`None`: no
    /// servo loop engaged, or no monitor).
    pub quality: Option<LinkQuality>,
}

impl Case {
    /// `|pil - host| / host` of the RMS position errors.
    pub fn rel_diff(&self) -> f64 {
        (self.pil.rms_position - self.host.rms_position).abs() / self.host.rms_position.max(1e-300)
    }

    /// (max, median) instructions per cycle.
    pub fn insns(&self) -> (u64, u64) {
        let mut v = self.insns.clone();
        v.sort_unstable();
        (v.last().copied().unwrap_or(0), v.get(v.len() / 2).copied().unwrap_or(0))
    }

    /// A guest counter.
    pub fn guest(&self, key: &str) -> u64 {
        self.guest.iter().find(|(k, _)| k == key).map_or(0, |(_, v)| *v)
    }
}

/// Link rate (bit/s) that `bytes` per cycle need at `rate_hz`, 10 bits per byte (8N1).
pub fn link_rate(bytes: usize, rate_hz: f64) -> f64 {
    bytes as f64 * 10.0 * rate_hz
}

/// The console lines of one case.
pub fn console(c: &Case, rate_hz: f64) -> String {
    let mut s = String::new();
    let (max, median) = c.insns();
    let p = &c.pil;
    let sent_down = 2 * p.ticks;
    let _ =
        writeln!(s, "controller {} task {} seed {}:", c.spec.controller, c.spec.task, c.spec.seed);
    let _ = writeln!(s, "rms position error: {:.4} mm (pil)", 1e3 * p.rms_position);
    let _ = writeln!(s, "rms position error: {:.4} mm (host f32)", 1e3 * c.host.rms_position);
    let _ = writeln!(s, "relative difference: {:.3e}", c.rel_diff());
    let _ = writeln!(
        s,
        "frames down (arm -> controller): sent {sent_down}, received {}, dropped {}, rejected {} (crc {})",
        c.guest("setpoint_good") + c.guest("sensor_good"),
        c.guest("setpoint_empty") + c.guest("sensor_empty"),
        c.guest("setpoint_rejected") + c.guest("sensor_rejected"),
        c.guest("sensor_crc")
    );
    let _ = writeln!(
        s,
        "frames up (controller -> arm): sent {}, received {}, dropped {}, rejected {} (crc {}), refused {}",
        p.ticks,
        p.arm_rx.good,
        p.arm_rx.empty,
        p.arm_rx.rejected(),
        p.arm_rx.crc,
        p.arm_refused
    );
    let (d, u) = p.wire_bytes;
    let _ = writeln!(
        s,
        "bytes per cycle: {d} down (setpoint + sensor), {u} up (command); at {rate_hz} Hz: {:.0} kbit/s down, {:.0} kbit/s up (8N1)",
        link_rate(d, rate_hz) / 1e3,
        link_rate(u, rate_hz) / 1e3
    );
    let _ = writeln!(s, "guest instructions per tick: max {max}, median {median}");
    let _ = writeln!(
        s,
        "torques: peak {:.3} of tau_max, largest applied rate {:.0} N m/s (commands {:.0}), non-finite {}; hold ticks {}, watchdog ticks {}, link-poor ticks {}",
        p.peak_ratio,
        p.max_rate,
        p.command_rate,
        p.non_finite,
        p.hold_ticks,
        p.watchdog_ticks,
        p.link_poor_ticks
    );
    if let Some(d) = &p.diverged {
        let _ = writeln!(s, "the arm {d}; the figures above are up to then");
    }
    s
}

/// `pil.md` for `cases`; `command` is the command line that produced it.
pub fn markdown(cases: &[Case], command: &str, rate_hz: f64, (m, flash): (usize, u64)) -> String {
    let mut s =
        String::from("# Processor in the loop: the firmware image controls the emulated arm\n\n");
    let _ = writeln!(
        s,
        "Written by `{command}`. The emulated arm (`taskspace-sim`) runs on the host; the \
         controller runs in the Cortex-M4F image `taskspace-firmware-link-m3`/`-m6` under \
         `qemu-system-arm -machine mps2-an386 -icount shift=0,align=off,sleep=off`, one bus \
         cycle per 2 ms servo period over UART0 (a setpoint and a sensor frame down, a \
         command frame up; `taskspace-wire`: COBS, CRC-32C). *Host f32* is the same run with \
         the same `taskspace-link` node compiled for the host, fed the same bytes. Both use \
         the built-in arm's model in `f32` (the one the image embeds), not the identified \
         model of the benchmark. Instructions: guest instructions per cycle (deframing, CRC, \
         decoding, servo tick, encoding the reply), counted by the TCG plugin between \
         `probe_start` and `probe_stop`.\n"
    );
    let _ = writeln!(
        s,
        "Image `taskspace-firmware-link-m{m}`: {flash} bytes of flash (budget {LINK_MAX_FLASH}).\n"
    );
    s.push_str("| controller | task | seed | drop | corrupt | RMS pil (mm) | RMS host f32 (mm) | relative difference | instructions per tick, max | median | tick stack (bytes) |\n");
    s.push_str("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for c in cases {
        let (max, median) = c.insns();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {:.4} | {:.4} | {:.2e} | {max} | {median} | {} |",
            c.spec.controller,
            c.spec.task,
            c.spec.seed,
            c.spec.drop,
            c.spec.corrupt,
            1e3 * c.pil.rms_position,
            1e3 * c.host.rms_position,
            c.rel_diff(),
            c.stack
        );
    }
    s.push_str("\n| controller | down: sent | received | dropped | rejected | up: sent | received | dropped | rejected | refused | hold ticks | watchdog ticks | peak torque / tau_max | largest torque rate (N m/s) | non-finite |\n");
    s.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for c in cases {
        let p = &c.pil;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.3} | {:.0} | {} |",
            c.spec.controller,
            2 * p.ticks,
            c.guest("setpoint_good") + c.guest("sensor_good"),
            c.guest("setpoint_empty") + c.guest("sensor_empty"),
            c.guest("setpoint_rejected") + c.guest("sensor_rejected"),
            p.ticks,
            p.arm_rx.good,
            p.arm_rx.empty,
            p.arm_rx.rejected(),
            p.arm_refused,
            p.hold_ticks,
            p.watchdog_ticks,
            p.peak_ratio,
            p.max_rate,
            p.non_finite
        );
    }
    for c in cases.iter().filter(|c| c.pil.diverged.is_some()) {
        let _ = writeln!(
            s,
            "\nController {}: the arm {}; the figures above are up to then.",
            c.spec.controller,
            c.pil.diverged.as_deref().unwrap_or_default()
        );
    }
    if let Some(c) = cases.first() {
        let (d, u) = c.pil.wire_bytes;
        let _ = writeln!(
            s,
            "\nBytes per cycle on the wire: {d} down (setpoint 89 + sensor 98), {u} up \
             (command). At {rate_hz} Hz with 10 bits per byte (8N1) the loop needs {:.0} kbit/s \
             down and {:.0} kbit/s up: a 1 Mbit/s UART (or a faster bus) carries it.",
            link_rate(d, rate_hz) / 1e3,
            link_rate(u, rate_hz) / 1e3
        );
    }
    s
}

/// The per-tick log as CSV.
pub fn log_csv(log: &[Row]) -> String {
    let mut s = String::from("t,e_p");
    for j in 1..=log.first().map_or(0, |r| r.tau.len()) {
        let _ = write!(s, ",tau{j}");
    }
    s.push_str(",state,bits,setpoint,sensor,command\n");
    for r in log {
        let _ = write!(s, "{},{}", r.t, r.e_p);
        for x in &r.tau {
            let _ = write!(s, ",{x}");
        }
        let _ = writeln!(s, ",{},{},{},{},{}", r.state, r.bits, r.fates[0], r.fates[1], r.fates[2]);
    }
    s
}
