//! The link-fault table's report: `pil_faults.md` (one row per pattern, the monitor's
//! thresholds and the rule of the expectations) and `pil_faults.csv` (the same figures, one
//! line per pattern; the pattern quoted, its flags hold commas).
use super::Outcome;
use crate::report::Case;
use std::fmt::Write as _;
use taskspace_servo::{LinkQuality, ServoState};

fn diverged(c: &Case) -> &str {
    c.pil.diverged.as_deref().unwrap_or("no")
}

/// `pil_faults.md`; `command` produced it, `flash` is the image's, `q` the monitor's
/// thresholds.
pub fn markdown(
    rows: &[Outcome],
    command: &str,
    max_time: f64,
    flash: u64,
    q: Option<LinkQuality>,
) -> String {
    let mut s = String::from("# Processor in the loop under link faults\n\n");
    let _ = writeln!(
        s,
        "Written by `{command}`. Each row is `cargo xtask pil --controller 5 --task 1 \
         --max-time {max_time}` with the row's flags: the image `taskspace-firmware-link-m3` \
         ({flash} bytes of flash) in QEMU controls the emulated arm over the faulty line, \
         and the same node on the host is fed the same bytes (see `results/pil.md` for the \
         setup). Flags `--drop` and `--corrupt` apply to both directions, `-down` (arm to \
         controller: setpoint and sensor frames) and `-up` (controller to arm: commands) to \
         one; `--burst START,LENGTH` drops every frame both ways over the outage.\n"
    );
    if let Some(q) = q {
        let _ = writeln!(
            s,
            "Link-quality monitor (from the loop's delay margin): poor below {} good sensor \
             frames of the last {}, good again at {}. Expectation, from the fraction `f = 1 - \
             drop_down - corrupt_down` of good sensor frames: *hold* (LINK_POOR raised) if \
             `f` is below {:.3}, *track* (ends under the law: running, or degraded over a few rejected frames) at or above {:.3}, *either* between. \
             PASS: the expectation holds and every check of `cargo xtask pil` passes (RMS \
             within 1 % of host f32, every bad frame caught, torques finite and within \
             `tau_max`, the applied torque's rate within 1000 N m/s, no divergence, the \
             outage's watchdog engaged and recovered, stack within budget).\n",
            q.enter_below,
            q.window,
            q.exit_at,
            f64::from(q.enter_below) / f64::from(q.window),
            f64::from(q.exit_at) / f64::from(q.window)
        );
    }
    s.push_str("| pattern | RMS pil (mm) | RMS host f32 (mm) | diverged | watchdog ticks | link-poor ticks | hold ticks | largest torque rate (N m/s) | run stack (bytes) | final state | expectation | result |\n");
    s.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        let (c, p) = (&r.case, &r.case.pil);
        let _ = writeln!(
            s,
            "| `{}` | {:.3} | {:.3} | {} | {} | {} | {} | {:.0} | {} | {} | {} | {} |",
            r.flags,
            1e3 * p.rms_position,
            1e3 * c.host.rms_position,
            diverged(c),
            p.watchdog_ticks,
            p.link_poor_ticks,
            p.hold_ticks,
            p.max_rate,
            c.stack,
            state_name(p.last_state),
            r.expect.name(),
            if r.failed.is_empty() { "PASS" } else { "FAIL" }
        );
    }
    for r in rows.iter().filter(|r| !r.failed.is_empty()) {
        let _ = writeln!(s, "\n`{}` failed: {}.", r.flags, r.failed.join("; "));
    }
    s
}

fn state_name(code: u8) -> &'static str {
    match code {
        ServoState::CODE_RUNNING => "running",
        ServoState::CODE_DEGRADED => "degraded",
        ServoState::CODE_WATCHDOG => "watchdog hold",
        ServoState::CODE_FAULTED => "faulted",
        ServoState::CODE_INIT => "init",
        255 => "none accepted",
        _ => "other",
    }
}

/// `pil_faults.csv`.
pub fn csv(rows: &[Outcome]) -> String {
    let mut s = String::from(
        "pattern,seed,drop_down,drop_up,corrupt_down,corrupt_up,burst_start,burst_length,ticks,rms_pil_mm,rms_host_mm,diverged,watchdog_ticks,link_poor_ticks,hold_ticks,max_rate,stack,final_state,expect,result\n",
    );
    for r in rows {
        let (c, p) = (&r.case, &r.case.pil);
        let (b0, b1) = c
            .spec
            .burst
            .map_or((String::new(), String::new()), |(a, b)| (a.to_string(), b.to_string()));
        let _ = writeln!(
            s,
            "\"{}\",{},{},{},{},{},{b0},{b1},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.flags,
            c.spec.seed,
            c.spec.drop.down,
            c.spec.drop.up,
            c.spec.corrupt.down,
            c.spec.corrupt.up,
            p.ticks,
            1e3 * p.rms_position,
            1e3 * c.host.rms_position,
            p.diverged.is_some(),
            p.watchdog_ticks,
            p.link_poor_ticks,
            p.hold_ticks,
            p.max_rate,
            c.stack,
            p.last_state,
            r.expect.name(),
            if r.failed.is_empty() { "PASS" } else { "FAIL" }
        );
    }
    s
}
