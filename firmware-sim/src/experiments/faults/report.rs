//! `faults.md` (setup, a summary of every scenario under every controller with the notes on
//! where a controller is held to less, the lossy link's table of the link-quality monitor,
//! one detailed table per controller, the definitions)
//! and the `taskspace-sim faults` command that writes it.
use super::link::LinkOutcome;
use super::outcome::{FaultOptions, Outcome, RECOVERY_SLACK};
use super::run::run_all;
use super::scenario::{Exception, Injection};
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use std::fmt::Write as _;
use taskspace_control::ControllerKind;
use taskspace_servo::Flags;

fn flag_names(f: Flags) -> String {
    let names: Vec<&str> =
        Flags::NAMED.iter().filter(|(g, _)| f.contains(*g)).map(|(_, n)| *n).collect();
    if names.is_empty() {
        "-".into()
    } else {
        names.join(", ")
    }
}

/// The controllers of `o` as text: `1-8` for all eight, else a list.
fn controller_list(o: &FaultOptions) -> String {
    if o.controllers == (1..=8).collect::<Vec<u8>>() {
        return "1-8".into();
    }
    let names: Vec<String> = o.controllers.iter().map(u8::to_string).collect();
    names.join(", ")
}

/// One cell of the summary: time to detect (ms), `-` (no flag expected) or `n/a`, then
/// `latched` and `FAIL` where they apply.
fn summary_cell(r: &Outcome) -> String {
    let mut cell = match (r.scenario.expect, r.exception, r.detect_time) {
        (None, _, _) => "-".to_string(),
        (Some(_), Some(Exception::NotApplicable(_)), _) => "n/a".to_string(),
        (Some(_), _, Some(t)) => format!("{:.0}", t * 1e3),
        (Some(_), _, None) => "not detected".to_string(),
    };
    if r.latched {
        cell.push_str(", latched");
    }
    if !r.passed() {
        cell.push_str(" FAIL");
    }
    cell
}

/// The summary: one row per scenario, one column per controller.
fn summary(s: &mut String, results: &[Outcome], controllers: &[u8]) {
    let _ = writeln!(s, "## Summary\n");
    let _ = writeln!(
        s,
        "Time to detect the expected flag (ms) per controller; `-`: no flag expected, `n/a`: \
         the scenario cannot apply to the controller (notes below), `latched`: the run ended \
         in a latched fault, `FAIL`: a requirement not met.\n"
    );
    let heads: Vec<String> = controllers.iter().map(u8::to_string).collect();
    let _ = writeln!(s, "| scenario | expected flag | deadline (ms) | {} |", heads.join(" | "));
    let _ = writeln!(s, "|---|---|---|{}", "---|".repeat(controllers.len()));
    let first = controllers.first().copied().unwrap_or(0);
    for r in results.iter().filter(|r| r.controller == first) {
        let sc = &r.scenario;
        let cells: Vec<String> = controllers
            .iter()
            .map(|&c| {
                results
                    .iter()
                    .find(|x| x.controller == c && x.scenario.name == sc.name)
                    .map_or("-".into(), summary_cell)
            })
            .collect();
        let deadline =
            if sc.expect.is_some() { format!("{:.0}", sc.deadline * 1e3) } else { "-".into() };
        let expect = sc.expect.map_or("-".into(), flag_names);
        let _ = writeln!(s, "| {} | {expect} | {deadline} | {} |", sc.name, cells.join(" | "));
    }
    let mut notes: Vec<(&str, Vec<u8>, &str)> = Vec::new();
    for r in results {
        if let Some(e) = r.exception {
            let what = match e {
                Exception::NotApplicable(_) => "n/a",
                Exception::MayLatchOutOfRange(_) => "may latch on out-of-range readings",
            };
            match notes.iter_mut().find(|(n, _, w)| *n == r.scenario.name && *w == what) {
                Some((_, cs, _)) => cs.push(r.controller),
                None => notes.push((r.scenario.name, vec![r.controller], what)),
            }
        }
    }
    if !notes.is_empty() {
        let _ = writeln!(s);
    }
    for (name, cs, what) in &notes {
        let reason = results
            .iter()
            .find(|r| r.scenario.name == *name && r.exception.is_some())
            .and_then(|r| r.exception)
            .map_or("", |e| e.reason());
        let cs: Vec<String> = cs.iter().map(u8::to_string).collect();
        let who = if cs.len() > 1 { "controllers" } else { "controller" };
        let _ = writeln!(s, "- {name}, {who} {}: {what}: {reason}.", cs.join(", "));
    }
}

/// The lossy-link scenario's table: per controller the monitor's thresholds, the pattern
/// and what the monitor did against what they require ([`super::link`]).
fn link_table(s: &mut String, results: &[Outcome]) {
    let runs: Vec<(u8, &LinkOutcome)> =
        results.iter().filter_map(|r| r.link.as_ref().map(|l| (r.controller, l))).collect();
    let Some((_, first)) = runs.first() else { return };
    let phase = first.link.phase_ticks();
    let _ = writeln!(s, "\n## Lossy link\n");
    let _ = writeln!(
        s,
        "The link-quality monitor's thresholds come from the delay margin `D` of the \
         controller's gains (extra servo ticks before the least phase margin is gone, \
         `taskspace_link::delay`): the link is poor below `E` good sensor frames of the last \
         `W` and good again at `X` (`taskspace_servo::link`). The link delivers, in three \
         phases of {phase} ticks, `E`, `E - 1` and `X - 1` good frames in every `W` (the losses \
         spread evenly, so that no gap reaches the watchdog's time), then every frame. \
         Required: no hold at `E`; the hold (flag `link-poor`) within one window below `E`; \
         no release at `X - 1`; the law running again within `max(W, recovery frames)` ticks \
         of the link being good (`firmware-sim/src/experiments/faults/link.rs`).\n"
    );
    let _ = writeln!(
        s,
        "| controller | D (ticks) | W | E | X | good per window | held at E (ticks) | hold after (ms) | deadline (ms) | released below X (ticks) | re-engaged after (ms) | deadline (ms) | pass |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let ms = |t: Option<f64>| t.map_or("-".to_string(), |t| format!("{:.0}", t * 1e3));
    for (c, l) in runs {
        let q = &l.link.quality;
        let good: Vec<String> = l.link.good_per_window().iter().map(u32::to_string).collect();
        let _ = writeln!(
            s,
            "| {c} | {:.2} | {} | {} | {} | {} | {} | {} | {:.0} | {} | {} | {:.0} | {} |",
            l.link.delay_margin,
            q.window,
            q.enter_below,
            q.exit_at,
            good.join(", "),
            l.held_at_entry,
            ms(l.hold),
            l.hold_deadline * 1e3,
            l.released,
            ms(l.engage),
            l.engage_deadline * 1e3,
            if l.passed() { "yes" } else { "NO" },
        );
    }
}

/// The detailed table of one controller.
fn detail(s: &mut String, results: &[Outcome], controller: u8) {
    let name = ControllerKind::from_number(controller).map_or("?", |k| k.name());
    let _ = writeln!(s, "\n## Controller {controller} ({name})\n");
    let _ = writeln!(
        s,
        "| scenario | expected flag | detected | time to detect (ms) | deadline (ms) | peak torque (N m) | peak / limit | max error (mm) | recovery (ms) | non-finite | flags seen | pass |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in results.iter().filter(|r| r.controller == controller) {
        let sc = &r.scenario;
        let not_applicable = matches!(r.exception, Some(Exception::NotApplicable(_)));
        let (expect, detected, dt) = match sc.expect {
            None => ("-".to_string(), "n/a".to_string(), "-".to_string()),
            Some(_) if not_applicable => ("n/a".into(), "n/a".into(), "-".into()),
            Some(f) => (
                flag_names(f),
                if r.detect_time.is_some() { "yes" } else { "NO" }.to_string(),
                r.detect_time.map_or("-".into(), |t| format!("{:.0}", t * 1e3)),
            ),
        };
        let recovery = if r.latched {
            "latched (reset)".to_string()
        } else if matches!(sc.injection, Injection::Payload(_)) {
            "n/a (persistent)".to_string()
        } else {
            r.recovery.map_or("not in run".into(), |t| format!("{:.0}", t * 1e3))
        };
        let deadline = if sc.expect.is_some() && !not_applicable {
            format!("{:.0}", sc.deadline * 1e3)
        } else {
            "-".into()
        };
        let _ = writeln!(
            s,
            "| {} | {expect} | {detected} | {dt} | {deadline} | {:.1} | {:.3} | {:.1} | {recovery} | {} | {} | {} |",
            sc.name,
            r.peak_torque,
            r.peak_ratio,
            r.max_error * 1e3,
            if r.non_finite { "YES" } else { "no" },
            flag_names(r.seen),
            if r.passed() { "yes" } else { "NO" },
        );
    }
}

/// The report: setup, the summary over the controllers, one table per controller, the
/// definitions.
pub fn markdown(o: &FaultOptions, results: &[Outcome]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Fault injection\n");
    let plural = if o.controllers.len() > 1 { "s" } else { "" };
    let _ = writeln!(
        s,
        "Controller{plural} {}, task {}, seed {}, the plant's own model, {} s of the pattern; \
         every fault starts at pattern time {} s. Generated by `cargo xtask faults{}`.\n",
        controller_list(o),
        o.task,
        o.seed,
        o.duration,
        o.inject_at,
        o.robot_flags
    );
    summary(&mut s, results, &o.controllers);
    link_table(&mut s, results);
    for &c in &o.controllers {
        detail(&mut s, results, c);
    }
    let _ = writeln!(
        s,
        "\nDetection: the expected flag raised within the deadline after the injection (0 ms: \
         the same tick). Peak torque: largest commanded `|tau_i|`; peak / limit: largest \
         `|tau_i| / tau_max_i` (at most 1). Max error: largest distance of the hand from the \
         undisturbed pattern after settling. Recovery: from the end of the injection until, for \
         the rest of the run, the servo runs, the scenario's flag is clear and the error is \
         within the fault-free run's peak + {:.0} mm; `latched`: the run ended in a latched \
         fault, until a reset: a sensor fault (more than `max_missed` rejected frames in a row: \
         lost, stuck or out of range) writes zero torque, a persistent overrun or a model fault \
         holds (damping, with gravity compensation unless the model failed) for 1 s and then \
         turns the torque off, a collision holds its reaction (gravity compensation and damping \
         here) until the reset. Collision detection (the servo's momentum observer, thresholds \
         over the residual of a contact-free run) is on in the collision scenario only. The \
         fault model is \
         documented in `crates/taskspace-servo/src/fault.rs`; the scenarios, and why a controller is \
         held to less in one, in `firmware-sim/src/experiments/faults/scenario.rs`.",
        RECOVERY_SLACK * 1e3
    );
    s
}

/// `taskspace-sim faults`: runs the scenarios, prints and writes `faults.md`; an error if any
/// scenario failed its requirements (the report is written first).
pub fn main<const N: usize>(
    o: &FaultOptions,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
) -> Result<(), String> {
    let results = run_all(o, cfg, arm)?;
    let md = markdown(o, &results);
    std::fs::create_dir_all(&o.out)
        .map_err(|e| format!("cannot create {}: {e}", o.out.display()))?;
    let p = o.out.join("faults.md");
    std::fs::write(&p, &md).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    println!("{md}");
    println!("wrote {}", p.display());
    let failed: Vec<String> = results
        .iter()
        .filter(|r| !r.passed())
        .map(|r| format!("{} (controller {})", r.scenario.name, r.controller))
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!("fault scenarios failed: {}", failed.join("; ")))
    }
}
